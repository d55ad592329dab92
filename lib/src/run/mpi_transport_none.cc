// run/mpi_transport.h when swc is built without MPI (-DSWC_MPI=OFF).
#include <cstdlib>
#include <stdexcept>

#include "swc/run/mpi_transport.h"

namespace swc::run {

bool mpi_available() {
  return false;
}

bool all_stopped(double) {
  return true;
}

void abort_run(int code) {
  std::exit(code);
}

std::unique_ptr<Transport> make_mpi_transport(int*, char***) {
  throw std::runtime_error("swc was built without MPI (configured with -DSWC_MPI=OFF)");
}

}  // namespace swc::run
