#include "simulate_five_link_swc.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/integrate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/five_link_swc_run_io.h"
#include "swc/io/five_link_swc_wall_run_io.h"
#include "swc/io/model_file.h"
#include "swc/io/number.h"

namespace swc::cli {

void add_five_link_swc_options(CLI::App& cmd, FiveLinkSwcArgs& a) {
  auto* g = &cmd;
  g->add_option("--speed-control", a.speed_control,
                "Five-link SWC: none, torso (lean, eq. 21), leg (push-off, eqs. 19-20) or both")
      ->check(CLI::IsMember({"none", "torso", "leg", "both"}))
      ->capture_default_str();
  g->add_option("--push", a.push,
                "Five-link SWC push-off law with --speed-control leg|both: proportional (eq. 20) "
                "or exact (R2 of eq. 19, keeps the reduced energy)")
      ->check(CLI::IsMember({"proportional", "exact"}))
      ->capture_default_str();
  g->add_option("--speed", a.speed, "Five-link SWC: commanded speed xdot_d [m/s]")
      ->capture_default_str();
  g->add_option("--speed-profile", a.speed_profile,
                "Five-link SWC: piecewise-constant command t0:v0,t1:v1,... [s:m/s], times strictly "
                "increasing (replaces --speed)")
      ->type_name("T:V,...");
  g->add_option("--gamma1", a.gamma1, "Five-link SWC: torso gain Gamma1 [rad/(m/s)], >= 0")
      ->capture_default_str();
  g->add_option("--gamma-i", a.gamma_i, "Five-link SWC: integral gain Gamma_I [rad/m], >= 0")
      ->capture_default_str();
  g->add_option("--gamma-push", a.gamma_push,
                "Five-link SWC: push-off gain Gamma of eq. (20) [N s/(m/s)], >= 0")
      ->capture_default_str();
  g->add_option("--q5-max", a.q5_max, "Five-link SWC: torso limit, 0 < q5_max < pi/2 [rad]")
      ->capture_default_str();
  g->add_option("--torso-omega", a.torso_omega,
                "Five-link SWC: bandwidth of the torso command filter [rad/s], > 0")
      ->capture_default_str();
  g->add_option("--retraction", a.retraction,
                "Five-link SWC: swing-leg retraction at mid-swing [m], 0 <= . < r0 - d_l")
      ->capture_default_str();
  g->add_option("--speed-filter", a.speed_filter_time,
                "Five-link SWC: time constant of the speed estimate [s], > 0")
      ->capture_default_str();
  g->add_option("--q5d", a.q5d, "Five-link SWC: fixed torso command without torso control [rad]")
      ->capture_default_str();
  g->add_option("--lean0", a.lean0,
                "Five-link SWC: torso angle of the standstill start (no --x0) [rad]")
      ->capture_default_str();
  g->add_option("--wall", a.wall,
                "Five-link SWC: a vertical wall at world x = X [m] (the first stance foot at 0), "
                "removed at T_REMOVE [s] if given (compliant Hunt-Crossley contact on the hip and "
                "the torso CoM; docs/speed-control.md)")
      ->type_name("X[,T_REMOVE]");
  g->add_option("--wall-stiffness", a.wall_params.stiffness,
                "Five-link SWC wall: Hunt-Crossley stiffness k [N/m^1.5], > 0")
      ->capture_default_str();
  g->add_option("--wall-damping", a.wall_params.damping,
                "Five-link SWC wall: Hunt-Crossley damping alpha [s/m], >= 0")
      ->capture_default_str();
  g->add_option("--hold-force", a.hold_force,
                "Five-link SWC wall: anti-windup force F0 [N], >= 0 (dI/dt scaled by F0/(F0 + F); "
                "0: off)")
      ->capture_default_str();
}

FiveLinkSwcWallConfig parse_wall(const std::string& text) {
  FiveLinkSwcWallConfig w;
  const auto comma = text.find(',');
  const auto x = io::to_double(text.substr(0, comma));
  if (!x || !std::isfinite(*x))
    throw InvalidArgument("--wall = \"" + text +
                          "\" is invalid: expected X[,T_REMOVE], X a finite wall position [m]");
  w.wall.x = *x;
  if (comma != std::string::npos) {
    const auto t = io::to_double(text.substr(comma + 1));
    if (!t || !std::isfinite(*t))
      throw InvalidArgument("--wall = \"" + text +
                            "\" is invalid: expected X[,T_REMOVE], T_REMOVE a finite time [s]");
    w.t_remove = *t;
  }
  return w;
}

const std::vector<std::string>& five_link_swc_flags() {
  static const std::vector<std::string> f = {
      "--speed-control", "--push",       "--speed",  "--speed-profile", "--gamma1",
      "--gamma-i",       "--gamma-push", "--q5-max", "--torso-omega",   "--retraction",
      "--speed-filter",  "--q5d",        "--lean0",  "--wall",          "--wall-stiffness",
      "--wall-damping",  "--hold-force"};
  return f;
}

std::vector<SpeedBreakpoint> parse_speed_profile(const std::string& text) {
  std::vector<SpeedBreakpoint> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw InvalidArgument("--speed-profile = \"" + text +
                            "\" is invalid: expected t:v pairs "
                            "separated by commas, e.g. 0:0.5,10:-0.5 (\"" +
                            item + "\" has no ':')");
    SpeedBreakpoint b{};
    const auto t = io::to_double(item.substr(0, colon));
    const auto v = io::to_double(item.substr(colon + 1));
    if (!t || !v || !std::isfinite(*t) || !std::isfinite(*v))
      throw InvalidArgument("--speed-profile = \"" + text + "\" is invalid: \"" + item +
                            "\" is not a pair of finite numbers t:v");
    b.t = *t;
    b.speed = *v;
    if (!out.empty() && !(b.t > out.back().t))
      throw InvalidArgument("--speed-profile = \"" + text + "\" is invalid: time " +
                            format_double(b.t) + " does not come after " +
                            format_double(out.back().t) + " (times strictly increasing)");
    out.push_back(b);
  }
  if (out.empty())
    throw InvalidArgument("--speed-profile = \"" + text + "\" is invalid: expected t:v pairs");
  return out;
}

FiveLinkSwcConfig five_link_swc_config(const FiveLinkSwcArgs& a, const FiveLinkSwcRunArgs& ra,
                                       const io::ModelSpec& spec, const CLI::App& cmd,
                                       std::string_view command) {
  return five_link_swc_config(a, ra.controller, ra.qbar, ra.kp, ra.kd, spec.five_link(command),
                              cmd);
}

FiveLinkSwcConfig five_link_swc_config(const FiveLinkSwcArgs& a, const std::string& controller,
                                       double qbar, double kp, double kd,
                                       const FiveLinkParams& model, const CLI::App& cmd) {
  FiveLinkSwcConfig c;
  c.model = model;
  c.law = controller == "swc-exact" ? FiveLinkControlLaw::SwcExact : FiveLinkControlLaw::SwcPd;
  if (c.law == FiveLinkControlLaw::SwcPd && (cmd.count("--kp") > 0 || cmd.count("--kd") > 0))
    throw InvalidArgument(
        "--kp/--kd are not supported with --controller swc-pd for kind five_link: the PD law has "
        "one gain pair per output channel (docs/speed-control.md section 4)");
  c.gains.kp_exact = kp;
  c.gains.kd_exact = kd;
  c.shape.qbar = qbar;
  c.shape.retraction = a.retraction;
  c.speed_filter_time = a.speed_filter_time;
  c.torso_control = a.speed_control == "torso" || a.speed_control == "both";
  const bool leg = a.speed_control == "leg" || a.speed_control == "both";
  c.push = !leg ? PushLaw::None : a.push == "exact" ? PushLaw::Exact : PushLaw::Proportional;
  c.q5d_fixed = a.q5d;
  c.gamma1 = a.gamma1;
  c.gamma_i = a.gamma_i;
  c.q5_max = a.q5_max;
  c.torso_omega = a.torso_omega;
  c.gamma_push = a.gamma_push;
  require_finite("--speed", a.speed);
  if (!a.speed_profile.empty()) {
    if (cmd.count("--speed") > 0)
      throw InvalidArgument("--speed and --speed-profile given: expected at most one of them");
    c.speed_profile = parse_speed_profile(a.speed_profile);
  } else {
    c.speed_profile = {{0.0, a.speed}};
  }
  return c;
}

namespace {

/// What a run's step table says for its summary and report line.
struct StepTally {
  long exchanges = 0;
  long push_outside = 0;             ///< pushes (rho_hat > 0) whose ground impulse leaves the cone
  long impact_outside = 0;           ///< heel strikes whose foot impulse leaves the cone
  double last_speed = std::nan("");  ///< mean step speed of the last (up to) 5 exchanges
};

StepTally tally_steps(const std::vector<io::FiveLinkSwcStep>& steps) {
  StepTally t;
  for (const auto& s : steps) {
    if (!s.exchange) continue;
    ++t.exchanges;
    if (s.push_in_cone == 0.0 && s.rho_hat > 0.0) ++t.push_outside;  // a zero push is no push
    if (s.impact_in_cone == 0.0) ++t.impact_outside;
  }
  double sum = 0.0;
  int n = 0;
  for (auto it = steps.rbegin(); it != steps.rend() && n < 5; ++it)
    if (it->exchange) {
      sum += it->mean_step_speed;
      ++n;
    }
  if (n > 0) t.last_speed = sum / n;
  return t;
}

/// The summary fields every five-link SWC run writes.
template <int N>
nlohmann::json run_summary(const HybridRunResult<N>& r, const StepTally& st, const Context& ctx) {
  nlohmann::json j;
  j["kind"] = "five_link_swc";
  j["command"] = ctx.command_line;
  j["termination"] = to_string(r.termination);
  j["message"] = r.message;
  j["t_final"] = r.t_final;
  j["exchanges"] = st.exchanges;
  j["pushes_outside_friction_cone"] = st.push_outside;
  j["impacts_outside_friction_cone"] = st.impact_outside;
  j["mean_step_speed_last5"] =
      std::isfinite(st.last_speed) ? nlohmann::json(st.last_speed) : nullptr;
  j["x_final"] = r.x_final;
  if (r.termination == Termination::StoppedAtLimitSet) {
    j["accumulation_time"] = r.accumulation_time;
    j["accumulation_state"] = r.accumulation_state;
  }
  return j;
}

/// Ends the one-line report (speed, cone counts, failure, files), prints it; the exit code.
template <int N>
int finish_report(std::string line, const HybridRunResult<N>& r, const StepTally& st,
                  const std::vector<std::string>& written) {
  if (std::isfinite(st.last_speed))
    line += fmt::format("; mean step speed {:.4g} m/s", st.last_speed);
  if (st.push_outside > 0)
    line += fmt::format("; {} pushes outside the friction cone", st.push_outside);
  if (st.impact_outside > 0)
    line += fmt::format("; {} heel strikes outside the friction cone", st.impact_outside);
  if (!r.physical()) line += ": " + (r.message.empty() ? "numerical failure" : r.message);
  if (!written.empty()) line += "; wrote " + fmt::format("{}", fmt::join(written, ", "));
  fmt::print(stderr, "{}\n", line);
  return r.physical() ? kExitOk : kExitNumerical;
}

}  // namespace

int run_five_link_swc(const FiveLinkSwcArgs& a, const FiveLinkSwcRunArgs& ra,
                      const io::ModelSpec& spec, const CLI::App& cmd, const Context& ctx) {
  const FiveLinkSwcConfig c = five_link_swc_config(a, ra, spec, cmd, "swc simulate");
  const FiveLinkSwcSystem sys(c);  // validates (names the parameter)

  FiveLinkSwcSystem::State<double> x0{};
  if (ra.x0.empty()) {
    require(std::isfinite(a.lean0) && std::abs(a.lean0) < c.q5_max, "--lean0", a.lean0,
            "|lean0| < q5_max [rad]");
    x0 = sys.standstill(a.lean0);
  } else {
    // 16 values: the whole state (e.g. a limit cycle of `swc fixed-point --controller swc-*`);
    // else the 10 mechanical ones, the controller states from them below.
    const bool full = std::count(ra.x0.begin(), ra.x0.end(), ',') == 15;
    const std::vector<double> v =
        full ? parse_state(ra.x0, "--x0",
                           {"q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3", "qd4", "qd5", "v",
                            "q5d", "w5d", "I", "s", "X"})
             : parse_state(ra.x0, "--x0",
                           {"q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3", "qd4", "qd5"});
    for (std::size_t i = 0; i < v.size(); ++i) x0[i] = v[i];
    require(x0[2] > 0.0, "--x0 q3", x0[2], "q3 > 0 [m] (the stance-leg length)");
    require(x0[3] > 0.0, "--x0 q4", x0[3], "q4 > 0 [m] (the swing-leg length)");
    require(std::abs(x0[0]) <= c.shape.qbar, "--x0 q1", x0[0],
            "|q1| <= qbar = " + format_double(c.shape.qbar) + " [rad] (inside the exchanges)");
    const auto q = FiveLinkSwcSystem::q_of(x0), qd = FiveLinkSwcSystem::qd_of(x0);
    if (!full) {
      x0[FiveLinkSwcSystem::kV] = five_link::com_velocity(sys.robot(), q, qd)[0];
      x0[FiveLinkSwcSystem::kQ5d] = c.torso_control ? x0[4] : c.q5d_fixed;
    }
  }
  IntegratorOptions o = integration_options(ra.run);
  require(std::isfinite(ra.dt) && ra.dt >= 0.0, "dt", ra.dt, "dt >= 0 [s] (0 = every step)");
  require_sample_interval("dt", ra.dt, ra.run.tmax);
  o.output_dt = ra.dt;
  o.record_trajectory = !ra.out.empty();
  o.record_events = true;
  o.validate();
  require_outputs(
      {{"--out", ra.out}, {"--events-out", ra.events_out}, {"--summary-out", ra.summary_out}},
      {{"--model", ra.model_file}});
  require_initial_state(sys, 0.0, x0, ra.x0.empty() ? "the standstill state" : "--x0");
  if (!a.wall.empty()) {
    FiveLinkSwcWallConfig wc = parse_wall(a.wall);
    wc.wall.stiffness = a.wall_params.stiffness;
    wc.wall.damping = a.wall_params.damping;
    wc.hold_force = a.hold_force;
    const FiveLinkSwcWallSystem ws(c, wc);
    const auto xw = ws.extend(x0);
    const double front = ws.front_x(xw);
    if (!(ws.wall_config().wall.x > front))
      throw InvalidArgument("--wall = " + format_double(ws.wall_config().wall.x) +
                            " is invalid: expected a wall ahead of the robot's front point at the "
                            "start, X > " +
                            format_double(front) + " [m] (world x, the stance foot at 0)");
    return run_five_link_swc_wall(ws, xw, o, ra.out, ra.events_out, ra.summary_out, ctx,
                                  "swc simulate", nlohmann::json::object());
  }

  const HybridRunResult<16> r = swc::integrate(sys, 0.0, x0, o);
  const io::Provenance prov = io::five_link_swc_provenance(sys, o, ctx.command_line);
  const auto steps = io::five_link_swc_steps(sys, r);
  std::vector<std::string> written;
  if (!ra.out.empty()) {
    io::write_five_link_swc_trajectory_csv(ra.out, sys, r, prov);
    written.push_back(ra.out);
  }
  if (!ra.events_out.empty()) {
    io::write_five_link_swc_events_csv(ra.events_out, sys, r, prov);
    written.push_back(ra.events_out);
  }
  const StepTally st = tally_steps(steps);
  if (!ra.summary_out.empty()) {
    nlohmann::json j = run_summary(r, st, ctx);
    j["x_foot_final"] = steps.empty() ? 0.0 : steps.back().x_foot;
    io::write_text_atomic(ra.summary_out, j.dump(2) + "\n");
    written.push_back(ra.summary_out);
  }
  std::string line = fmt::format("swc simulate: {} at t={:g} after {} exchanges ({} steps)",
                                 to_string(r.termination), r.t_final, st.exchanges, r.steps);
  if (!r.events.empty() && r.events.back().guard > FiveLinkSwcSystem::kExchangeBackward)
    line += " (guard '" + sys.guard(r.events.back().guard).name + "')";
  return finish_report(line, r, st, written);
}

}  // namespace swc::cli

namespace swc::cli {

int run_five_link_swc_wall(const FiveLinkSwcWallSystem& sys,
                           const FiveLinkSwcWallSystem::State<double>& x0, IntegratorOptions o,
                           const std::string& out, const std::string& events_out,
                           const std::string& summary_out, const Context& ctx,
                           const std::string& tool, const nlohmann::json& extra) {
  using W = FiveLinkSwcWallSystem;
  o.record_trajectory = !out.empty();
  o.record_events = true;
  o.validate();
  const HybridRunResult<18> r = swc::integrate(sys, 0.0, x0, o);
  const io::Provenance prov = io::five_link_swc_wall_provenance(sys, o, ctx.command_line);
  const auto steps = io::five_link_swc_wall_steps(sys, r);
  std::vector<std::string> written;
  if (!out.empty()) {
    io::write_five_link_swc_wall_trajectory_csv(out, sys, r, prov);
    written.push_back(out);
  }
  if (!events_out.empty()) {
    io::write_five_link_swc_wall_events_csv(events_out, sys, r, prov);
    written.push_back(events_out);
  }
  const StepTally st = tally_steps(steps);
  long contacts = 0;
  double impact_t = std::nan(""), remove_t = std::nan("");
  for (const auto& s : steps) {
    if (s.guard == W::kWallContact) {
      ++contacts;
      if (!std::isfinite(impact_t)) impact_t = s.t;
    }
    if (s.guard == W::kWallRemoved) remove_t = s.t;
  }
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  if (!summary_out.empty()) {
    const auto& wc = sys.wall_config();
    nlohmann::json j = run_summary(r, st, ctx);
    j["x_foot_final"] = r.x_final[W::kXFoot];
    j["mu"] = sys.robot().params.mu;
    j["wall_x"] = num(wc.wall.x);
    j["t_remove"] = num(wc.t_remove);
    j["wall_impact_t"] = num(impact_t);
    j["wall_remove_t"] = num(remove_t);
    j["wall_contacts"] = contacts;
    j["wall"] = {{"x", num(wc.wall.x)},
                 {"t_remove", num(wc.t_remove)},
                 {"stiffness", wc.wall.stiffness},
                 {"damping", wc.wall.damping},
                 {"hold_force", wc.hold_force}};
    for (const auto& [k, v] : extra.items()) j[k] = v;
    io::write_text_atomic(summary_out, j.dump(2) + "\n");
    written.push_back(summary_out);
  }
  std::string line = fmt::format("{}: {} at t={:g} after {} exchanges ({} steps)", tool,
                                 to_string(r.termination), r.t_final, st.exchanges, r.steps);
  if (!r.events.empty() && r.events.back().guard > FiveLinkSwcSystem::kExchangeBackward &&
      r.events.back().guard < W::kWallContact)
    line += " (guard '" + sys.guard(r.events.back().guard).name + "')";
  if (std::isfinite(impact_t)) line += fmt::format("; wall met at t={:.4g}", impact_t);
  if (std::isfinite(remove_t)) line += fmt::format(", removed at t={:.4g}", remove_t);
  return finish_report(line, r, st, written);
}

}  // namespace swc::cli
