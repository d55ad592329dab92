// apps/swc/common.h — what every swc subcommand shares: exit codes, the recorded command line,
// the model options (--model, --set), state parsing and output-path checks.
//
// Exit codes of the swc command line:
//   0  success: the run ended in a physical outcome (reached_t_end, fell, zeno, stopped_at_L+);
//      the outcome is in the summary.
//   1  numerical failure (non-finite state, step-size underflow, step or event budget, solver
//      failure); the output files are still written, the termination is recorded in them.
//   2  bad input: an invalid parameter, file or option. One line "swc: error: <message>" on
//      stderr and no output file.
//   3  internal error (a broken invariant, a failed write).
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <exception>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/model_file.h"
#include "swc/models/compass.h"

namespace swc::cli {

enum ExitCode : int { kExitOk = 0, kExitNumerical = 1, kExitBadInput = 2, kExitInternal = 3 };

/// Shared by all subcommands of one invocation.
struct Context {
  std::string command_line;  ///< argv joined and shell-quoted, for provenance
};

/// argv as one line that a POSIX shell would split back into the same words.
std::string join_command_line(int argc, const char* const* argv);

struct ModelArgs {
  std::string file;
  std::vector<std::string> sets;
  std::string command;  ///< "swc <subcommand>", for messages (set by add_model_options)
};
/// Adds --model FILE (required) and --set KEY=VALUE (repeatable) to cmd.
void add_model_options(CLI::App& cmd, ModelArgs& args);
/// Reads the model file (any kind), applies the overrides and validates (throws
/// swc::InvalidArgument).
io::ModelSpec load_model_spec(const ModelArgs& args);
/// load_model_spec for a subcommand that needs a compass: another kind is refused with
/// "swc <subcommand> needs a compass model (kind compass); FILE is kind ...".
CompassParams load_model(const ModelArgs& args);
/// Throws swc::InvalidArgument "<flag> is not supported for kind <kind>: <why>" for the first of
/// `flags` given on cmd's command line.
/// The exit code for the exception `e` that parsing or running `app` threw, and in `error` the
/// line to print (empty for --help, which app.exit prints): a parse error or swc::InvalidArgument
/// is bad input (2; a parse error's line ends "(see HELP)"), anything else an internal error (3).
int exit_code_for(std::exception_ptr e, const CLI::App& app, std::string_view help,
                  std::string& error);

void refuse_flags(const CLI::App& cmd, const std::vector<std::string>& flags, std::string_view kind,
                  std::string_view why);

/// The closed loop of one run: model, controller, gains, reset, switching angle.
struct LoopArgs {
  ModelArgs model;
  std::string controller = "swc-pd";
  SwcGains gains;  // kp 400, kd 40
  std::string reset = "impact";
  double qbar = 0.3;
};
/// Adds --model, --set, --controller, --kp, --kd, --reset, --qbar to cmd.
void add_loop_options(CLI::App& cmd, LoopArgs& args);
/// The validated configuration (throws swc::InvalidArgument naming the parameter).
CompassSystemConfig loop_config(const LoopArgs& args);

/// End time, integrator, tolerances and event budget of a run.
struct IntegrationArgs {
  double tmax = 5.0;
  std::string integrator = "dop853";
  IntegratorOptions defaults;  // the source of the rtol, atol, max-events defaults
  double rtol = defaults.rtol;
  double atol = defaults.atol;
  int max_events = defaults.max_events;
};
/// Adds --tmax, --integrator (only if with_integrator), --rtol, --atol and --max-events to cmd;
/// options_after_tolerances (may be null) is called between --atol and --max-events so that a
/// subcommand can place its own options there.
void add_integration_options(CLI::App& cmd, IntegrationArgs& args, bool with_integrator,
                             const std::function<void()>& options_after_tolerances = {});
/// IntegratorOptions with backend, t_end, rtol, atol and max_events from args (the rest at their
/// defaults); validates tmax and max-events (throws swc::InvalidArgument). The caller sets the
/// recording options and calls validate().
IntegratorOptions integration_options(const IntegrationArgs& args);

/// Parses "a,b,..." into names.size() finite numbers; `option` (e.g. "--x0") and the names (e.g.
/// {"phi", "omega"}) appear in the messages of swc::InvalidArgument.
std::vector<double> parse_state(const std::string& text, std::string_view option,
                                const std::vector<std::string>& names);

/// Parses "a,b,c,d" into 4 finite numbers. `option` (e.g. "--x0") and `names` (e.g.
/// {"q1", "q2", "qd1", "qd2"}) appear in the messages of swc::InvalidArgument.
std::array<double, 4> parse_state4(const std::string& text, std::string_view option,
                                   const std::array<const char*, 4>& names);

/// Refuses an output sample interval dt > 0 that would record more than kMaxSamples (1e7) rows
/// over tmax seconds: dt = 0 (every step) or dt >= tmax / 1e7. Names `option` (e.g. "dt").
void require_sample_interval(std::string_view option, double dt, double tmax);

/// Refuses a state x = (q1, q2, qd1, qd2) of the passive compass P (the orbit commands) that
/// lies beyond one of its guards (hybrid/initial_state.h); `what` names it, e.g. "--x0".
void require_passive_state(const CompassParams& P, const State4<double>& x, std::string_view what,
                           GuardsChecked which = GuardsChecked::All);

/// The path of a file swc ships under data/ (e.g. "models/skipper.json"), wherever the command is
/// run from: <prefix>/share/swc/<relative> beside an installed swc (<prefix>/bin/swc), else the
/// source tree's data/<relative> that this build was configured from. Throws
/// swc::InvalidArgument naming the places looked at when neither exists.
std::string shipped_data_file(const std::string& relative);

/// (option, path) of a file a command reads or writes, e.g. {"--model", "m.json"}.
using FileOption = std::pair<std::string, std::string>;

/// Checks the output files of a command against each other and against its input files, before
/// anything is computed. Every output with a non-empty path: its directory exists and is
/// writable; it is not the same file as an input; no two outputs are the same file. "The same
/// file" is decided after resolving the spelling: relative or absolute, "./", "..", repeated
/// separators and symbolic links (also a link to a file that does not exist yet), and, for files
/// that exist, hard links (same device and inode). Inputs with an empty path are ignored. Throws
/// swc::InvalidArgument naming both options and paths; writes nothing. Every subcommand calls it
/// with all its inputs (--model and the files it reads).
void require_outputs(const std::vector<FileOption>& outputs, const std::vector<FileOption>& inputs);

}  // namespace swc::cli
