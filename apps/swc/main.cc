// swc — command line of the swc toolkit. One small file per subcommand (simulate.cc, ...);
// exit codes and shared flag handling in common.h.
#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <memory>
#include <string>

#include "batch.h"
#include "bench.h"
#include "common.h"
#include "continue.h"
#include "convergence.h"
#include "fix_surface.h"
#include "fixed_point.h"
#include "floquet.h"
#include "optimize.h"
#include "orbit.h"
#include "reduced.h"
#include "region.h"
#include "run_control.h"
#include "scenario.h"
#include "simulate.h"
#include "swc/core/error.h"
#include "swc/io/output_policy.h"
#include "swc/run/mpi_transport.h"
#include "sweep.h"
#include "verify.h"

int main(int argc, char** argv) {
  using namespace swc::cli;
  CLI::App app{
      "swc: hybrid periodic orbits of walking robots under symmetric walking control "
      "(Hyon & Emura). Units: kg, m, s, rad.",
      "swc"};
  app.set_version_flag("--version", std::string("swc ") + SWC_VERSION);
  app.set_help_all_flag("--help-all", "Print help for every subcommand and exit");
  // At most one subcommand; "none given" is checked after parsing so that an unknown option is
  // reported as such rather than as a missing subcommand.
  app.require_subcommand(0, 1);
  app.footer(
      "Run `swc <subcommand> --help` for its options.\n"
      "Exit codes: 0 success; 1 numerical failure; 2 bad input; 3 internal error.");

  const Context ctx{join_command_line(argc, argv)};
  // Under mpirun or srun: one process of a distributed run (run_control.h). Ranks other than 0
  // compute but write no files and print nothing (a failing rank still reports: mpi_transport.h).
  std::unique_ptr<swc::run::Transport> mpi;
  int saved_stderr = -1;
  if (swc::run::launched_by_mpi()) {
    if (!swc::run::mpi_available()) {
      if (swc::run::launched_world_size() > 1) {
        fmt::print(stderr,
                   "swc: error: started by an MPI launcher with {} processes, but this swc was "
                   "built without MPI (-DSWC_MPI=OFF): every process would write the same "
                   "output; run one process, or rebuild with MPI\n",
                   swc::run::launched_world_size());
        return kExitBadInput;
      }
    } else {
      try {
        mpi = swc::run::make_mpi_transport(&argc, &argv);
      } catch (const std::exception& e) {
        fmt::print(stderr, "swc: internal error: {}\n", e.what());
        return kExitInternal;
      }
      set_process_transport(mpi.get());
      if (mpi->rank() != 0) {
        swc::io::discard_outputs(true);
        saved_stderr = ::dup(2);
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) {
          ::dup2(null, 1);
          ::dup2(null, 2);
          ::close(null);
        }
      }
    }
  }
  int exit_code = kExitOk;
  add_simulate_command(app, ctx, &exit_code);
  add_fix_surface_command(app, ctx, &exit_code);
  add_orbit_command(app, ctx, &exit_code);
  add_batch_command(app, ctx, &exit_code);
  add_bench_command(app, ctx, &exit_code);
  add_region_command(app, ctx, &exit_code);
  add_convergence_command(app, ctx, &exit_code);
  add_sweep_command(app, ctx, &exit_code);
  add_optimize_command(app, ctx, &exit_code);
  add_continue_command(app, ctx, &exit_code);
  add_verify_command(app, ctx, &exit_code);
  add_reduced_command(app, ctx, &exit_code);
  add_fixed_point_command(app, ctx, &exit_code);
  add_floquet_command(app, ctx, &exit_code);
  add_scenario_command(app, ctx, &exit_code);

  std::string error;  // the error line, printed below
  const int code = [&]() -> int {
    try {
      app.parse(argc, argv);
      if (app.get_subcommands().empty()) {
        fmt::print(
            stderr,
            "swc: error: a subcommand is required: simulate, batch, region, sweep, optimize, "
            "verify, reduced, continue, fixed-point, floquet, scenario or bench (see swc "
            "--help)\n");
        return kExitBadInput;
      }
      return exit_code;
    } catch (...) {
      return exit_code_for(std::current_exception(), app, "swc --help", error);
    }
  }();
  if (!error.empty()) fmt::print(stderr, "{}", error);
  // A distributed run ends on every process at once. When every rank stopped with an error (the
  // same bad input), they return normally; a rank that stopped alone (bad input only it saw, an
  // output rank 0 could not write) would leave the others waiting for it: it says why and ends
  // the run.
  if (mpi && mpi->size() > 1 && (code == kExitBadInput || code == kExitInternal) &&
      !swc::run::all_stopped(3.0)) {
    if (mpi->rank() != 0) {
      const std::string line = fmt::format("swc: rank {} of {}: {}", mpi->rank(), mpi->size(),
                                           error.empty() ? "failed\n" : error);
      if (saved_stderr >= 0 && ::write(saved_stderr, line.data(), line.size()) < 0) {
      }
    }
    swc::run::abort_run(code);
  }
  return code;
}
