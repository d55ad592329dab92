#include "simulate.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/integrate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/model_file.h"
#include "swc/io/run_summary.h"
#include "swc/io/trajectory_io.h"

namespace swc::cli {
namespace {

struct SimulateArgs {
  ModelArgs model;
  std::string controller = "swc-pd";
  SwcGains gains;  // kp 400, kd 40
  std::string reset = "impact";
  double qbar = 0.3;
  std::string x0, z0;
  double tmax = 5.0;
  std::string integrator = "dop853";
  IntegratorOptions defaults;  // the source of the rtol, atol, max-events defaults
  double rtol = defaults.rtol;
  double atol = defaults.atol;
  double dt = 0.0;
  int max_events = defaults.max_events;
  std::string out, events_out, summary_out;
};

ControllerKind controller_kind(const std::string& s) {
  if (s == "none") return ControllerKind::None;
  if (s == "swc-exact") return ControllerKind::SwcExact;
  return ControllerKind::SwcPd;
}

/// Everything the run needs, validated.
struct Plan {
  CompassSystemConfig config;
  IntegratorOptions options;
  State4<double> x0{};
  std::vector<std::pair<std::string, std::string>> outputs;  // (option, path)
};

Plan plan(const SimulateArgs& a) {
  Plan p;
  p.config.model = load_model(a.model);
  p.config.controller = controller_kind(a.controller);
  p.config.reset = a.reset == "ideal" ? ResetKind::Ideal : ResetKind::Impact;
  p.config.qbar = a.qbar;
  p.config.gains = a.gains;
  // qbar and the gains are recorded even when --controller none ignores them: keep them sane.
  require(a.qbar > 0.0 && a.qbar < std::numbers::pi / 2, "qbar", a.qbar, "0 < qbar < pi/2 [rad]");
  require_finite("kp", a.gains.kp);
  require_finite("kd", a.gains.kd);
  p.config.validate();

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

  IntegratorOptions& o = p.options;
  o.backend = a.integrator == "cvodes" ? Backend::Cvodes : Backend::Dop853;
  require(std::isfinite(a.tmax) && a.tmax > 0.0, "tmax", a.tmax, "tmax > 0 [s]");
  require(std::isfinite(a.dt) && a.dt >= 0.0, "dt", a.dt, "dt >= 0 [s] (0 = every step)");
  require(a.max_events > 0, "max-events", a.max_events, "max-events > 0");
  o.t_end = a.tmax;
  o.rtol = a.rtol;
  o.atol = a.atol;
  o.output_dt = a.dt;
  o.max_events = a.max_events;
  o.record_trajectory = !a.out.empty();
  o.record_events = true;  // the summary counts them
  o.validate();

  p.outputs = {{"--out", a.out}, {"--events-out", a.events_out}, {"--summary-out", a.summary_out}};
  require_outputs(p.outputs);
  return p;
}

int run(const SimulateArgs& a, const Context& ctx) {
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
      "Integrate the compass biped under SWC (or passively) from one initial state and write the "
      "trajectory, the events and a JSON summary.");
  cmd->footer(
      "State: q1 stance-leg and q2 swing-leg angle [rad] from the upward vertical, positive "
      "forward; qd = dq/dt [rad/s]; p = M(q) qd [kg m^2/s].\n"
      "Example (paper Fig. 5): swc simulate --model data/models/fig5.json --qbar 0.2 "
      "--z0 0.2,-0.2,1.2,-0.2 --out traj.csv --events-out events.csv --summary-out run.json\n"
      "Exit codes: 0 physical outcome (reached_t_end, fell, zeno); 1 numerical failure (files "
      "still written); 2 bad input (nothing written); 3 internal error.");

  add_model_options(*cmd, a->model);
  cmd->add_option("--controller", a->controller,
                  "Hip controller: none (passive), swc-exact (model-based output zeroing of "
                  "y = q1 + q2), swc-pd (PD of eq. 22, tau = -kp y - kd ydot)")
      ->check(CLI::IsMember({"none", "swc-exact", "swc-pd"}))
      ->capture_default_str();
  cmd->add_option("--kp", a->gains.kp, "Proportional gain [N m/rad]")->capture_default_str();
  cmd->add_option("--kd", a->gains.kd, "Derivative gain [N m s/rad]")->capture_default_str();
  cmd->add_option("--reset", a->reset,
                  "Reset at leg exchange: ideal (mirror R, eq. 9) or impact (heel strike R1, "
                  "eq. 16)")
      ->check(CLI::IsMember({"ideal", "impact"}))
      ->capture_default_str();
  cmd->add_option("--qbar", a->qbar, "Switching angle of SWC, 0 < qbar < pi/2 [rad]")
      ->capture_default_str();
  auto* x0 = cmd->add_option("--x0", a->x0,
                             "Initial state in velocity form q1,q2,qd1,qd2 [rad, rad, rad/s, "
                             "rad/s]; exactly one of --x0, --z0")
                 ->type_name("Q1,Q2,QD1,QD2");
  auto* z0 = cmd->add_option("--z0", a->z0,
                             "Initial state in canonical form q1,q2,p1,p2 [rad, rad, kg m^2/s, "
                             "kg m^2/s]")
                 ->type_name("Q1,Q2,P1,P2");
  x0->excludes(z0);
  cmd->add_option("--tmax", a->tmax, "End time [s] (the run starts at t = 0)")
      ->capture_default_str();
  cmd->add_option("--integrator", a->integrator,
                  "dop853 (explicit Dormand-Prince 8(5,3)) or cvodes (SUNDIALS BDF, for stiff "
                  "loops)")
      ->check(CLI::IsMember({"dop853", "cvodes"}))
      ->capture_default_str();
  cmd->add_option("--rtol", a->rtol, "Relative tolerance, 0 < rtol < 1")->capture_default_str();
  cmd->add_option("--atol", a->atol, "Absolute tolerance, > 0 [state units]")
      ->capture_default_str();
  cmd->add_option("--dt", a->dt,
                  "Output sample interval [s]; 0 = every accepted step (event states are always "
                  "recorded)")
      ->capture_default_str();
  cmd->add_option("--max-events", a->max_events,
                  "Event budget; the run ends with max_events (exit 1) when it is used up")
      ->capture_default_str();
  cmd->add_option("--out", a->out,
                  "Trajectory CSV: t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau [s, rad, kg m^2/s, rad/s, J, "
                  "J, rad, N m]")
      ->type_name("FILE");
  cmd->add_option("--events-out", a->events_out,
                  "Events CSV: t,kind,x_minus and x_plus in canonical form, Hc before/after, "
                  "impulse_n,impulse_t [N s],trailing_foot_vn [m/s],liftoff")
      ->type_name("FILE");
  cmd->add_option("--summary-out", a->summary_out,
                  "JSON summary: termination, final state, counts, model, controller, options")
      ->type_name("FILE");

  cmd->callback([a, &ctx, exit_code] { *exit_code = run(*a, ctx); });
}

}  // namespace swc::cli
