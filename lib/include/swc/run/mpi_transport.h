// swc/run/mpi_transport.h — the MPI work-sharing transport of run/session.h.
//
//   if (run::launched_by_mpi()) transport = run::make_mpi_transport(&argc, &argv);
//   run::Session s(options, transport.get());
//
// Protocol (MPI_COMM_WORLD, messages of bytes). Rank 0 keeps the queue of blocks; it computes
// blocks itself in a second thread while its main thread serves the other ranks: each of them
// sends a request (carrying the result of its previous block, if any), rank 0 records the result
// and answers with the next block from the queue, or with "no more". A rank thus asks for work
// as soon as it is idle: fast and slow blocks balance themselves. Only the main thread of each
// process calls MPI (MPI_THREAD_FUNNELED). Waits poll with short sleeps instead of spinning, so
// an idle rank does not take a core from the ranks still computing.
//
// Failure. A process whose compute throws writes "swc: rank R failed: <what>" to its original
// stderr and calls MPI_Abort with exit code 3 (2 for swc::InvalidArgument): the launcher ends
// every process, and rank 0 never commits its output. A process killed outright (SIGKILL, OOM)
// is detected by the launcher, which ends the others the same way.
//
// Built only when swc is configured with MPI (SWC_MPI, on when CMake finds MPI); otherwise
// mpi_available() is false and make_mpi_transport throws std::runtime_error.
#pragma once

#include <memory>

#include "swc/run/session.h"

namespace swc::run {

/// True when swc was built with MPI.
bool mpi_available();

/// True when an MPI launcher started this process: mpirun/mpiexec of Open MPI
/// (OMPI_COMM_WORLD_SIZE) or a PMI/PMIx launcher such as Slurm's srun (PMIX_RANK, PMI_RANK).
bool launched_by_mpi();

/// The number of processes the launcher started, from its environment (1 if none is known).
int launched_world_size();

/// Initializes MPI (MPI_Init_thread, funneled) and returns the transport over MPI_COMM_WORLD;
/// destroying it calls MPI_Finalize. At most one per process.
std::unique_ptr<Transport> make_mpi_transport(int* argc, char*** argv);

/// For a process that stops with an error: true when every process of the run reaches this call
/// within timeout_s seconds (they all stopped, e.g. on the same bad input: each may then return
/// normally); false when some process does not (it is still computing, or waits for this one),
/// in which case the caller must end the run with abort_run. Without MPI, true.
bool all_stopped(double timeout_s);

/// Ends every process of the run now with exit status `code` (MPI_Abort on MPI_COMM_WORLD);
/// without MPI, std::exit(code).
[[noreturn]] void abort_run(int code);

}  // namespace swc::run
