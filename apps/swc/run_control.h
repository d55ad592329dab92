// run_control.h — how the long subcommands (batch, region, sweep, fix-surface, verify) run:
// over MPI ranks when started by mpirun or srun, journaled beside their output for --resume, with
// a progress line on stderr (lib/include/swc/run/session.h has the model).
//
//   RunControl rc;  add_run_control_options(*cmd, rc);                  // --resume --progress
//   --quiet cmd->callback([&] { *exit_code = run_in_session(*cmd, rc, a.out, [&] { return run(a,
//   ctx); }); });
//
// The journal is "<out>.journal". Its identity (the header a resumed journal must match) is the
// swc version, a hash of the swc executable, the subcommand, every option given except those that
// cannot change a result (--threads, --width, --out, --resume, --progress, --quiet), and a hash
// of the content of each input file named by an option (--model, --x0-csv).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace swc::run {
class Transport;
}

namespace swc::cli {

struct RunControl {
  bool resume = false;
  bool progress = false;
  bool quiet = false;
};

/// Adds --resume, --progress and --quiet to cmd.
void add_run_control_options(CLI::App& cmd, RunControl& rc);

/// The transport of this process (main.cc): the MPI one under an MPI launcher, else nullptr.
void set_process_transport(run::Transport* t);
run::Transport* process_transport();

/// Runs body inside a run::Session for cmd: the process transport, the journal "<out>.journal"
/// (none when out is empty; then --resume is refused), the progress mode from rc. The journal is
/// deleted when body returns kExitOk or kExitNumerical (its output written). Returns body's code.
int run_in_session(const CLI::App& cmd, const RunControl& rc, const std::string& out,
                   const std::function<int()>& body);

/// The journal identity of cmd's arguments (see above), a JSON object.
std::string run_identity(const CLI::App& cmd);

}  // namespace swc::cli
