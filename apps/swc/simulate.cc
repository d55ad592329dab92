#include "simulate.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "dispatch.h"
#include "loop_request.h"
#include "simulate_five_link_swc.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/model_file.h"
#include "swc/io/run_record.h"
#include "swc/io/run_record_columns.h"
#include "swc/registry/run_request.h"

namespace swc::cli {
namespace {

struct SimulateArgs {
  LoopArgs loop;
  std::string x0, z0;
  IntegrationArgs run;
  double dt = 0.0;
  std::string out, events_out, summary_out;
  bool columns = false;  ///< --columns: print the files' columns, write nothing
  FiveLinkSwcArgs swc;   ///< kind five_link under SWC (simulate_five_link_swc.h)
};

/// The initial state of --x0 (the kind's state names) or --z0 (its canonical names), as given.
registry::InitialState initial_state(const SimulateArgs& a, const io::ModelSpec& spec,
                                     const registry::Kind& kind) {
  const std::vector<std::string> names = kind.state_names(spec);
  const std::vector<std::string> canonical =
      kind.canonical_names ? kind.canonical_names(spec) : std::vector<std::string>{};
  const auto list = [](const std::vector<std::string>& v) {
    return fmt::format("{}", fmt::join(v, ","));
  };
  if (a.x0.empty() && a.z0.empty())
    throw InvalidArgument("missing initial state: give --x0 " + list(names) +
                          (canonical.empty() ? "" : " or --z0 " + list(canonical)) +
                          (kind.state_help.empty() ? "" : " " + kind.state_help));
  if (!a.x0.empty() && !a.z0.empty())
    throw InvalidArgument("--x0 and --z0 given: expected exactly one of them");
  if (!a.x0.empty()) return {parse_state(a.x0, "--x0", names), registry::StateChart::State, "--x0"};
  if (canonical.empty())
    throw InvalidArgument("--z0 is not supported for kind " + kind.name + ": give --x0 " +
                          list(names));
  return {parse_state(a.z0, "--z0", canonical), registry::StateChart::Canonical, "--z0"};
}

/// Any kind on the generic route (its registration's simulate, registry/registry.h): the closed
/// loop of the flags, --x0 in its state names or --z0 in its canonical names, the files from the
/// one writer set of io/run_record.h. Everything is checked before the run: the loop, the start,
/// the integrator options, the outputs.
int run_generic(const SimulateArgs& a, const io::ModelSpec& spec, const registry::Kind& kind,
                const std::string& controller, const Context& ctx) {
  registry::RunRequest req;
  req.loop = loop_request(a.loop, controller);
  if (kind.check_loop) kind.check_loop(spec, req.loop);
  req.start = initial_state(a, spec, kind);
  if (kind.check_start) kind.check_start(spec, req.loop, req.start);
  IntegratorOptions& o = req.options;
  o = integration_options(a.run);
  require(std::isfinite(a.dt) && a.dt >= 0.0, "dt", a.dt, "dt >= 0 [s] (0 = every step)");
  require_sample_interval("dt", a.dt, a.run.tmax);
  o.output_dt = a.dt;
  o.record_trajectory = !a.out.empty();
  o.record_events = true;  // the summary counts them
  o.validate();
  require_outputs(
      {{"--out", a.out}, {"--events-out", a.events_out}, {"--summary-out", a.summary_out}},
      {{"--model", a.loop.model.file}});

  const io::RunRecord rec = kind.simulate(spec, req);
  if (a.columns) {
    fmt::print("{}", io::csv_columns_text(rec));
    return kExitOk;
  }
  std::vector<std::string> written;
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!a.out.empty()) {
    io::write_run_trajectory_csv(a.out, rec, ctx.command_line);
    written.push_back(a.out);
    outputs.emplace_back("trajectory", a.out);
  }
  if (!a.events_out.empty()) {
    io::write_run_events_csv(a.events_out, rec, ctx.command_line);
    written.push_back(a.events_out);
    outputs.emplace_back("events", a.events_out);
  }
  if (!a.summary_out.empty()) {
    outputs.emplace_back("summary", a.summary_out);
    io::write_text_atomic(a.summary_out, io::run_summary_json(rec, ctx.command_line, outputs));
    written.push_back(a.summary_out);
  }
  const io::RunView& r = rec.view;
  std::string line =
      fmt::format("swc simulate: {} at t={:g} after {} events ({} steps)", to_string(r.termination),
                  r.t_final, rec.reported_events(), r.steps);
  for (const std::string& note : rec.notes) line += "; " + note;
  if (!r.physical) line += ": " + (r.message.empty() ? "numerical failure" : r.message);
  if (!written.empty()) line += "; wrote " + fmt::format("{}", fmt::join(written, ", "));
  fmt::print(stderr, "{}\n", line);
  return r.physical ? kExitOk : kExitNumerical;
}

int run(const SimulateArgs& a, const CLI::App& cmd, const Context& ctx) {
  const io::ModelSpec spec = load_model_spec(a.loop.model);
  const Dispatch d = dispatch(spec, registry::Command::Simulate, cmd, a.loop.controller);
  if (d.route == registry::Route::FiveLinkSwc) {
    FiveLinkSwcRunArgs r{d.controller,
                         a.x0,
                         a.loop.model.file,
                         a.loop.qbar,
                         a.loop.gains.kp,
                         a.loop.gains.kd,
                         a.run,
                         a.dt,
                         a.out,
                         a.events_out,
                         a.summary_out,
                         a.columns};
    return run_five_link_swc(a.swc, r, spec, cmd, ctx);
  }
  refuse_flags(cmd, five_link_swc_flags(), d.kind->name,
               "speed control is for kind five_link with --controller swc-exact or swc-pd");
  if (d.route != registry::Route::Generic || !d.kind->simulate)
    throw InternalError(std::string("swc simulate has no route ") + registry::to_string(d.route));
  return run_generic(a, spec, *d.kind, d.controller, ctx);
}

}  // namespace

void add_simulate_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Integrate the compass biped under SWC (or passively), the rimless wheel or the passive "
      "five-link robot, from one initial state and write the trajectory, the events and a JSON "
      "summary.");
  cmd->footer(
      "Compass: q1 stance-leg and q2 swing-leg angle [rad] from the upward vertical, positive "
      "forward; qd = dq/dt [rad/s]; p = M(q) qd [kg m^2/s].\n"
      "Rimless wheel (kind rimless_wheel): --x0 phi,omega, phi the stance spoke's angle from the "
      "upward vertical [rad], positive downhill, slope - pi/spokes <= phi < slope + pi/spokes; "
      "omega = dphi/dt [rad/s]. No controller options and no --z0 (rollback ends the run as "
      "fell).\n"
      "Five-link robot (kind five_link, docs/models.md): --x0 q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5, "
      "q1, q2 the stance and swing leg angles and q5 the torso angle [rad] from the upward "
      "vertical, positive forward, q3, q4 the leg lengths [m] (> 0), then the rates; no --z0.\n"
      "Columns: each model kind, controller and option set writes its own (a tree its joint "
      "names); --columns prints those of the run as given, e.g. swc simulate --model "
      "data/models/skipper.json --controller swc-exact --x0 0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0 "
      "--tmax 0.01 --columns.\n"
      "Example (paper Fig. 5): swc simulate --model data/models/fig5.json --controller swc-pd "
      "--qbar 0.2 --z0 0.2,-0.2,1.2,-0.2 --out traj.csv --events-out events.csv --summary-out "
      "run.json\n"
      "Example (rimless wheel): swc simulate --model rw.json --x0=-0.3,1.2 --tmax 10 "
      "--events-out events.csv\n"
      "Example (five-link): swc simulate --model data/models/skipper.json --controller none "
      "--x0 0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0 --tmax 1 --out traj.csv --events-out ev.csv\n"
      "Exit codes: 0 physical outcome (reached_t_end, fell, zeno, stopped_at_L+); 1 numerical "
      "failure (files still written); 2 bad input (nothing written); 3 internal error.");

  // --help shows it; the default in effect is the kind's (dispatch.h): none for every kind.
  a->loop.controller = "none";
  add_loop_options(*cmd, a->loop);
  add_five_link_swc_options(*cmd, a->swc);
  auto* x0 =
      cmd->add_option("--x0", a->x0,
                      "Initial state in velocity form q1,q2,qd1,qd2 [rad, rad, rad/s, "
                      "rad/s]; exactly one of --x0, --z0 (rimless wheel: phi,omega; five-link: "
                      "q1,...,q5,qd1,...,qd5)")
          ->type_name("Q1,Q2,QD1,QD2");
  auto* z0 = cmd->add_option("--z0", a->z0,
                             "Initial state in canonical form q1,q2,p1,p2 [rad, rad, kg m^2/s, "
                             "kg m^2/s]")
                 ->type_name("Q1,Q2,P1,P2");
  x0->excludes(z0);
  add_integration_options(*cmd, a->run, /*with_integrator=*/true, [&] {
    cmd->add_option("--dt", a->dt,
                    "Output sample interval [s]; 0 = every accepted step (event states are "
                    "always recorded)")
        ->capture_default_str();
  });
  auto* out = cmd->add_option("--out", a->out,
                              "Trajectory CSV: t, then the state and the kind's columns (compass: "
                              "t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau [s, rad, kg m^2/s, rad/s, J, J, "
                              "rad, N m]; every kind: --columns)")
                  ->type_name("FILE");
  auto* events_out = cmd->add_option("--events-out", a->events_out,
                                     "Events CSV: t,guard, then the kind's columns (--columns "
                                     "prints them)")
                         ->type_name("FILE");
  auto* summary_out =
      cmd->add_option("--summary-out", a->summary_out,
                      "JSON summary: termination, final state, counts, model, controller, options")
          ->type_name("FILE");
  cmd->add_flag("--columns", a->columns,
                "Run as given, write nothing, and print the columns of the trajectory and events "
                "CSVs of this run (model kind, controller, options) on stdout")
      ->excludes(out)
      ->excludes(events_out)
      ->excludes(summary_out);

  cmd->callback([a, cmd, &ctx, exit_code] { *exit_code = run(*a, *cmd, ctx); });
}

}  // namespace swc::cli
