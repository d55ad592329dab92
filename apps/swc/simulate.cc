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
#include "simulate_five_link_swc.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/integrate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/model_file.h"
#include "swc/io/run_record.h"
#include "swc/io/run_summary.h"
#include "swc/io/trajectory_io.h"

namespace swc::cli {
namespace {

struct SimulateArgs {
  LoopArgs loop;
  std::string x0, z0;
  IntegrationArgs run;
  double dt = 0.0;
  std::string out, events_out, summary_out;
  FiveLinkSwcArgs swc;  ///< kind five_link under SWC (simulate_five_link_swc.h)
};

/// Everything the run needs, validated.
struct Plan {
  CompassSystemConfig config;
  IntegratorOptions options;
  State4<double> x0{};
  std::vector<std::pair<std::string, std::string>> outputs;  // (option, path)
};

Plan plan(const SimulateArgs& a) {
  Plan p;
  p.config = loop_config(a.loop);

  if (a.x0.empty() == a.z0.empty())
    throw InvalidArgument(a.x0.empty() ? "missing initial state: give --x0 q1,q2,qd1,qd2 or "
                                         "--z0 q1,q2,p1,p2"
                                       : "--x0 and --z0 given: expected exactly one of them");
  if (!a.x0.empty()) {
    p.x0 = parse_state4(a.x0, "--x0", {"q1", "q2", "qd1", "qd2"});
  } else {
    const auto z = parse_state4(a.z0, "--z0", {"q1", "q2", "p1", "p2"});
    p.x0 = compass::to_velocity(p.config.model, z);
  }
  require_initial_state(CompassSystem(p.config), 0.0, p.x0,
                        a.x0.empty() ? "--z0 (as q1,q2,qd1,qd2)" : "--x0");

  p.options = integration_options(a.run);
  IntegratorOptions& o = p.options;
  require(std::isfinite(a.dt) && a.dt >= 0.0, "dt", a.dt, "dt >= 0 [s] (0 = every step)");
  require_sample_interval("dt", a.dt, a.run.tmax);
  o.output_dt = a.dt;
  o.record_trajectory = !a.out.empty();
  o.record_events = true;  // the summary counts them
  o.validate();

  p.outputs = {{"--out", a.out}, {"--events-out", a.events_out}, {"--summary-out", a.summary_out}};
  require_outputs(p.outputs, {{"--model", a.loop.model.file}});
  return p;
}

/// Any kind on the generic route (its registration's simulate, registry/registry.h): --x0 in its
/// state names, the files from the one writer set of io/run_record.h.
int run_generic(const SimulateArgs& a, const io::ModelSpec& spec, const registry::Kind& kind,
                const Context& ctx) {
  const std::vector<std::string> names = kind.state_names(spec);
  if (a.x0.empty()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
    throw InvalidArgument("missing initial state: give --x0 " + list +
                          (kind.state_help.empty() ? "" : " " + kind.state_help));
  }
  const std::vector<double> x0 = parse_state(a.x0, "--x0", names);
  IntegratorOptions o = integration_options(a.run);
  require(std::isfinite(a.dt) && a.dt >= 0.0, "dt", a.dt, "dt >= 0 [s] (0 = every step)");
  require_sample_interval("dt", a.dt, a.run.tmax);
  o.output_dt = a.dt;
  o.record_trajectory = !a.out.empty();
  o.record_events = true;  // the summary counts them
  o.validate();
  require_outputs(
      {{"--out", a.out}, {"--events-out", a.events_out}, {"--summary-out", a.summary_out}},
      {{"--model", a.loop.model.file}});

  const io::RunRecord rec = kind.simulate(spec, x0, o, "--x0");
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
                         a.summary_out};
    return run_five_link_swc(a.swc, r, spec, cmd, ctx);
  }
  refuse_flags(cmd, five_link_swc_flags(), d.kind->name,
               "speed control is for kind five_link with --controller swc-exact or swc-pd");
  switch (d.route) {
    case registry::Route::Generic: return run_generic(a, spec, *d.kind, ctx);
    case registry::Route::Compass: break;
    default:
      throw InternalError(std::string("swc simulate has no route ") + registry::to_string(d.route));
  }
  const Plan p = plan(a);  // throws on bad input before anything is computed or written
  const CompassSystem sys(p.config);
  const HybridRunResult<4> r = swc::integrate(sys, 0.0, p.x0, p.options);

  const io::Provenance prov = io::run_provenance(sys, p.options, ctx.command_line);
  std::vector<std::string> written;
  if (!a.out.empty()) {
    io::write_trajectory_csv(a.out, sys, r, prov);
    written.push_back(a.out);
  }
  if (!a.events_out.empty()) {
    io::write_events_csv(a.events_out, sys, r, prov);
    written.push_back(a.events_out);
  }
  if (!a.summary_out.empty()) {
    io::RunContext rc{ctx.command_line, 0.0, p.x0, {}};
    if (!a.out.empty()) rc.outputs.emplace_back("trajectory", a.out);
    if (!a.events_out.empty()) rc.outputs.emplace_back("events", a.events_out);
    rc.outputs.emplace_back("summary", a.summary_out);
    io::write_text_atomic(a.summary_out, io::run_summary_json(sys, p.options, r, rc));
    written.push_back(a.summary_out);
  }

  const io::EventCounts n = io::count_events(sys, r);
  std::string line = fmt::format("swc simulate: {} at t={:g} after {} events ({} steps)",
                                 to_string(r.termination), r.t_final, n.events, r.steps);
  if (n.impacts_without_liftoff > 0)
    line +=
        fmt::format("; {} of {} impacts without lift-off", n.impacts_without_liftoff, n.impacts);
  if (r.termination == Termination::StoppedAtLimitSet)
    line += fmt::format(
        "; accumulation at t_inf={:.12g} (interval ratio {:.9g}), x_inf=({:.9g}, "
        "{:.9g}, {:.3g}, {:.3g})",
        r.accumulation_time, r.accumulation_ratio, r.accumulation_state[0], r.accumulation_state[1],
        r.accumulation_state[2], r.accumulation_state[3]);
  if (!r.physical()) line += ": " + (r.message.empty() ? "numerical failure" : r.message);
  if (!written.empty()) line += "; wrote " + fmt::format("{}", fmt::join(written, ", "));
  fmt::print(stderr, "{}\n", line);
  return r.physical() ? kExitOk : kExitNumerical;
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
      "omega = dphi/dt [rad/s]. No controller options and no --z0; trajectory columns t,phi,omega; "
      "events t,guard,phi_minus,omega_minus,phi_plus,omega_plus (heelstrike resets, rollback "
      "ends the run as fell).\n"
      "Five-link robot (kind five_link, docs/models.md): --x0 q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5, "
      "q1, q2 the stance and swing leg angles and q5 the torso angle [rad] from the upward "
      "vertical, positive forward, q3, q4 the leg lengths [m] (> 0), then the rates; passive "
      "(--controller none or omitted), no --z0; trajectory columns t,q1..q5,qd1..qd5,E,fn,ft; "
      "events t,guard,x_minus,x_plus,E_minus,E_plus,impulse_n,impulse_t,lock_impulse_q3,"
      "lock_impulse_q4,in_friction_cone,trailing_foot_vn,liftoff,kinetic_energy_loss.\n"
      "Example (paper Fig. 5): swc simulate --model data/models/fig5.json --qbar 0.2 "
      "--z0 0.2,-0.2,1.2,-0.2 --out traj.csv --events-out events.csv --summary-out run.json\n"
      "Example (rimless wheel): swc simulate --model rw.json --x0=-0.3,1.2 --tmax 10 "
      "--events-out events.csv\n"
      "Example (five-link): swc simulate --model data/models/skipper.json --controller none "
      "--x0 0.12,-0.08,0.4,0.38,0.05,0.3,0,0,0,0 --tmax 1 --out traj.csv --events-out ev.csv\n"
      "Exit codes: 0 physical outcome (reached_t_end, fell, zeno, stopped_at_L+); 1 numerical "
      "failure (files still written); 2 bad input (nothing written); 3 internal error.");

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
  cmd->add_option("--out", a->out,
                  "Trajectory CSV: t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau [s, rad, kg m^2/s, rad/s, J, "
                  "J, rad, N m]")
      ->type_name("FILE");
  cmd->add_option("--events-out", a->events_out,
                  "Events CSV: t,guard,x_minus and x_plus in canonical form, Hc before/after, "
                  "impulse_n,impulse_t [N s],trailing_foot_vn [m/s],liftoff")
      ->type_name("FILE");
  cmd->add_option("--summary-out", a->summary_out,
                  "JSON summary: termination, final state, counts, model, controller, options")
      ->type_name("FILE");

  cmd->callback([a, cmd, &ctx, exit_code] { *exit_code = run(*a, *cmd, ctx); });
}

}  // namespace swc::cli
