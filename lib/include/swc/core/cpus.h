// swc/core/cpus.h — how many CPUs this process may use.
//
//   const int n = swc::usable_cpus();   // what --threads 0 means (core/parallel.h)
//
// The count of the process's CPU affinity mask (sched_getaffinity): what taskset, an MPI
// launcher's binding (Open MPI binds each rank to one core by default when there are at most two
// ranks) or a batch system's allocation leave it; std::thread::hardware_concurrency() where the
// mask cannot be read. At least 1.
#pragma once

namespace swc {

int usable_cpus();

}  // namespace swc
