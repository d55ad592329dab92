#include "simulate_five_link_swc.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/io/atomic_file.h"
#include "swc/io/model_file.h"
#include "swc/io/number.h"
#include "swc/io/run_record.h"
#include "swc/io/run_record_columns.h"
#include "swc/registry/five_link_swc_run.h"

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

/// Writes the run's files whose paths are non-empty (io/run_record.h's writers) and prints its
/// one-line report as `tool`. Returns the exit code (0 physical outcome, 1 numerical failure).
int write_and_report(const registry::FiveLinkSwcRun& run, const std::string& out,
                     const std::string& events_out, const std::string& summary_out,
                     const Context& ctx, const std::string& tool, bool columns) {
  if (columns) {
    fmt::print("{}", io::csv_columns_text(run.record));
    return kExitOk;
  }
  std::vector<std::string> written;
  if (!out.empty()) {
    io::write_run_trajectory_csv(out, run.record, ctx.command_line);
    written.push_back(out);
  }
  if (!events_out.empty()) {
    io::write_run_events_csv(events_out, run.record, ctx.command_line);
    written.push_back(events_out);
  }
  if (!summary_out.empty()) {
    io::write_text_atomic(summary_out, io::run_summary_json(run.record, ctx.command_line, {}));
    written.push_back(summary_out);
  }
  fmt::print(stderr, "{}\n", registry::five_link_swc_report(run, tool, written));
  return run.record.view.physical ? kExitOk : kExitNumerical;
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
    if (!full)
      x0 = registry::five_link_swc_state(
          sys, {x0[0], x0[1], x0[2], x0[3], x0[4], x0[5], x0[6], x0[7], x0[8], x0[9]});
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
                                  "swc simulate", nlohmann::json::object(), ra.columns);
  }

  return write_and_report(registry::simulate_five_link_swc(sys, x0, o), ra.out, ra.events_out,
                          ra.summary_out, ctx, "swc simulate", ra.columns);
}

int run_five_link_swc_wall(const FiveLinkSwcWallSystem& sys,
                           const FiveLinkSwcWallSystem::State<double>& x0, IntegratorOptions o,
                           const std::string& out, const std::string& events_out,
                           const std::string& summary_out, const Context& ctx,
                           const std::string& tool, const nlohmann::json& extra, bool columns) {
  o.record_trajectory = !out.empty();
  registry::FiveLinkSwcRun run = registry::simulate_five_link_swc_wall(sys, x0, o);
  for (const auto& [k, v] : extra.items()) run.record.summary_json.emplace_back(k, v.dump());
  return write_and_report(run, out, events_out, summary_out, ctx, tool, columns);
}

}  // namespace swc::cli
