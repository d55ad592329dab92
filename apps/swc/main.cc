// swc — command line of the swc toolkit. One small file per subcommand (simulate.cc, ...);
// exit codes and shared flag handling in common.h.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>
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
#include "scenario.h"
#include "simulate.h"
#include "swc/core/error.h"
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

  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      fmt::print(stderr,
                 "swc: error: a subcommand is required: simulate, batch, region, sweep, optimize, "
                 "verify, reduced, continue, fixed-point, floquet, scenario or bench (see swc "
                 "--help)\n");
      return kExitBadInput;
    }
    return exit_code;
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --help-all, --version
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "swc: error: {} (see swc --help)\n", e.what());
    return kExitBadInput;
  } catch (const swc::InvalidArgument& e) {
    fmt::print(stderr, "swc: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "swc: internal error: {}\n", e.what());
    return kExitInternal;
  } catch (...) {
    fmt::print(stderr, "swc: internal error: unknown exception\n");
    return kExitInternal;
  }
}
