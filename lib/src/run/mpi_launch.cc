// The launcher environment (run/mpi_transport.h), built with and without MPI.
#include <cstdlib>
#include <string>

#include "swc/run/mpi_transport.h"

namespace swc::run {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

int launched_world_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"})
    if (const char* s = std::getenv(v)) {
      try {
        const int n = std::stoi(s);
        if (n >= 1) return n;
      } catch (...) {
      }
    }
  return 1;
}

}  // namespace swc::run
