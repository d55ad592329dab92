// swc-bench — the throughput benchmark of swc (bench_command.h), an executable of its own beside
// swc; `swc bench ARGS` execs `swc-bench ARGS` (apps/swc/bench.h). Exit codes and error lines are
// swc's (apps/swc/common.h): 0 success, 2 bad input (one "swc: error: " line on stderr, nothing
// written), 3 internal error.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <string>

#include "bench_command.h"
#include "common.h"
#include "swc/core/error.h"

int main(int argc, char** argv) {
  using namespace swc::cli;
  // Named as the command users type: its usage line reads "swc bench [OPTIONS]" either way.
  CLI::App app{"", "swc bench"};
  const Context ctx{join_command_line(argc, argv)};
  int exit_code = kExitOk;
  add_bench_options(app, ctx, &exit_code);

  std::string error;  // the error line, printed below
  const int code = [&]() -> int {
    try {
      app.parse(argc, argv);
      return exit_code;
    } catch (...) {
      return exit_code_for(std::current_exception(), app, "swc bench --help", error);
    }
  }();
  if (!error.empty()) fmt::print(stderr, "{}", error);
  return code;
}
