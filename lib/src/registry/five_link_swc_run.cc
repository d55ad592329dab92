#include "swc/registry/five_link_swc_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <type_traits>

#include "swc/core/validate.h"
#include "swc/integrate/integrate.h"
#include "swc/io/model_file.h"
#include "swc/io/system_run_io.h"

namespace swc::registry {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
using Sys = FiveLinkSwcSystem;
using Wall = FiveLinkSwcWallSystem;

/// One exchange or terminal event, as in the event table.
struct Step {
  double t;
  int guard;
  bool exchange;  ///< guard 0 or 1
  double step_time, step_length, mean_step_speed, v, xdot_d, q5d;
  double rho_hat, push_n, push_t, push_in_cone;
  double impulse_n, impulse_t, impact_in_cone, trailing_foot_vn, swing_foot_height;
  double E_minus, E_plus, Hz_minus, Hz_plus;
  double x_foot;  ///< world x of the stance foot after the event [m]
};

template <std::size_t N>
five_link::State10<double> mech(const std::array<double, N>& x) {
  return {x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]};
}

double cone(const five_link::GroundForce<double>& f) {
  return five_link::in_friction_cone(f) ? 1.0 : 0.0;
}

void check_guard(int guard, int num_guards) {
  if (guard < 0 || guard >= num_guards)
    throw std::logic_error("event with guard index " + std::to_string(guard) + " out of range");
}

/// The event table of a run of the closed loop (stance-foot positions accumulated from 0).
std::vector<Step> steps_of(const Sys& sys, const HybridRunResult<16>& r) {
  std::vector<Step> steps;
  steps.reserve(r.events.size());
  double x_foot = 0.0;
  for (const auto& ev : r.events) {
    check_guard(ev.guard, sys.num_guards());
    Step s{};
    s.t = ev.t;
    s.guard = ev.guard;
    s.exchange = ev.guard <= Sys::kExchangeBackward;
    const auto& xm = ev.x_minus;
    s.step_time = xm[Sys::kS];
    s.v = xm[Sys::kV];
    s.xdot_d = sys.config().speed_command(ev.t);
    s.q5d = xm[Sys::kQ5d];
    s.E_minus = five_link::energy(sys.robot(), mech(xm));
    s.Hz_minus = sys.reduced_energy(xm);
    if (s.exchange) {
      const auto e = sys.exchange(ev.guard, ev.t, xm);
      s.step_length = five_link::swing_foot_position(sys.robot(), Sys::q_of(xm))[0];
      s.mean_step_speed = s.step_time > 0.0 ? xm[Sys::kX] / s.step_time : kNan;
      s.rho_hat = e.rho_hat;
      const bool pushed = sys.config().push != PushLaw::None;
      s.push_n = pushed ? e.push_impulse.normal : kNan;
      s.push_t = pushed ? e.push_impulse.tangent : kNan;
      s.push_in_cone = pushed ? cone(e.push_impulse) : kNan;
      s.impulse_n = e.impact.foot_impulse.normal;
      s.impulse_t = e.impact.foot_impulse.tangent;
      s.impact_in_cone = cone(e.impact.foot_impulse);
      s.trailing_foot_vn = e.impact.trailing_foot_vn;
      s.swing_foot_height = e.swing_foot_height;
      s.E_plus = five_link::energy(sys.robot(), mech(ev.x_plus));
      s.Hz_plus = sys.reduced_energy(ev.x_plus);
      x_foot += s.step_length;
    } else {
      s.step_length = s.mean_step_speed = s.rho_hat = s.push_n = s.push_t = s.push_in_cone = kNan;
      s.impulse_n = s.impulse_t = s.impact_in_cone = s.trailing_foot_vn = kNan;
      s.swing_foot_height = five_link::swing_foot_height(sys.robot(), Sys::q_of(xm));
      s.E_plus = s.E_minus;
      s.Hz_plus = s.Hz_minus;
    }
    s.x_foot = x_foot;
    steps.push_back(s);
  }
  return steps;
}

/// The event table of a wall run: the robot's own events through steps_of, the wall's rows
/// merged in, x_foot from the state.
std::vector<Step> wall_steps_of(const Wall& sys, const HybridRunResult<18>& r) {
  HybridRunResult<16> rb;
  std::vector<std::size_t> own;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const auto& ev = r.events[k];
    check_guard(ev.guard, sys.num_guards());
    if (ev.guard >= Wall::kWallContact) continue;
    rb.events.push_back(
        {ev.t, ev.guard, Wall::base_state(ev.x_minus), Wall::base_state(ev.x_plus)});
    own.push_back(k);
  }
  const auto base_steps = steps_of(sys.base(), rb);
  std::vector<Step> steps;
  steps.reserve(r.events.size());
  std::size_t j = 0;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const auto& ev = r.events[k];
    if (j < own.size() && own[j] == k) {
      Step s = base_steps[j++];
      s.x_foot = ev.x_plus[Wall::kXFoot];
      steps.push_back(s);
      continue;
    }
    Step s{};
    const auto& xm = ev.x_minus;
    s.t = ev.t;
    s.guard = ev.guard;
    s.exchange = false;
    s.step_time = xm[Sys::kS];
    s.v = xm[Sys::kV];
    s.xdot_d = sys.config().speed_command(ev.t);
    s.q5d = xm[Sys::kQ5d];
    s.E_minus = five_link::energy(sys.robot(), mech(xm));
    s.E_plus = s.E_minus;
    s.Hz_minus = s.Hz_plus = sys.base().reduced_energy(Wall::base_state(xm));
    s.step_length = s.mean_step_speed = s.rho_hat = s.push_n = s.push_t = s.push_in_cone = kNan;
    s.impulse_n = s.impulse_t = s.impact_in_cone = s.trailing_foot_vn = kNan;
    s.swing_foot_height = five_link::swing_foot_height(sys.robot(), Wall::q_of(xm));
    s.x_foot = ev.x_plus[Wall::kXFoot];
    steps.push_back(s);
  }
  return steps;
}

FiveLinkSwcTally tally_of(const std::vector<Step>& steps) {
  FiveLinkSwcTally t;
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

const std::vector<std::string>& state_names16() {
  static const std::vector<std::string> n = {"q1",  "q2",  "q3", "q4",  "q5",  "qd1", "qd2", "qd3",
                                             "qd4", "qd5", "v",  "q5d", "w5d", "I",   "s",   "X"};
  return n;
}

/// What both records share: the system, the run, the layout, the event table, the summary.
template <class S, int N>
FiveLinkSwcRun record_of(const S& sys, const HybridRunResult<N>& r,
                         const std::type_identity_t<std::array<double, N>>& x0,
                         const IntegratorOptions& opt, std::vector<std::string> state_names,
                         const std::vector<Step>& steps, std::vector<std::string> provenance) {
  FiveLinkSwcRun run;
  io::RunRecord& rec = run.record;
  rec.info = io::system_run_info(sys, std::move(state_names), io::to_json(sys.config().model),
                                 "five_link_swc");
  rec.view = io::run_view(r, 0.0, x0, opt);
  rec.options = opt;
  rec.provenance = std::move(provenance);
  rec.trajectory_leading_columns = {"x", "xdot", "xdot_d"};
  for (int i = 0; i < 14; ++i) rec.trajectory_states.push_back(i);  // q, qd, v, q5d, w5d, I
  rec.trajectory_columns = {"rho1", "rho2", "tau1", "tau2", "E", "fn", "ft", "y_max", "Hz"};
  rec.event_states = io::EventStates::None;
  rec.event_columns = {"step_time",
                       "step_length",
                       "mean_step_speed",
                       "v",
                       "xdot_d",
                       "q5d",
                       "rho_hat",
                       "push_impulse_n",
                       "push_impulse_t",
                       "push_in_friction_cone",
                       "impulse_n",
                       "impulse_t",
                       "impact_in_friction_cone",
                       "trailing_foot_vn",
                       "swing_foot_height",
                       "E_minus",
                       "E_plus",
                       "Hz_minus",
                       "Hz_plus",
                       "x_foot"};
  for (const Step& s : steps)
    rec.event_values.insert(rec.event_values.end(), {s.step_time,
                                                     s.step_length,
                                                     s.mean_step_speed,
                                                     s.v,
                                                     s.xdot_d,
                                                     s.q5d,
                                                     s.rho_hat,
                                                     s.push_n,
                                                     s.push_t,
                                                     s.push_in_cone,
                                                     s.impulse_n,
                                                     s.impulse_t,
                                                     s.impact_in_cone,
                                                     s.trailing_foot_vn,
                                                     s.swing_foot_height,
                                                     s.E_minus,
                                                     s.E_plus,
                                                     s.Hz_minus,
                                                     s.Hz_plus,
                                                     s.x_foot});

  run.tally = tally_of(steps);
  rec.summary_layout = io::SummaryLayout::Flat;
  rec.summary_counts = {{"exchanges", run.tally.exchanges},
                        {"pushes_outside_friction_cone", run.tally.push_outside},
                        {"impacts_outside_friction_cone", run.tally.impact_outside}};
  rec.summary_fields = {{"mean_step_speed_last5", run.tally.last_speed}};
  if (r.termination == Termination::StoppedAtLimitSet) {
    rec.summary_fields.emplace_back("accumulation_time", r.accumulation_time);
    rec.summary_json.emplace_back("accumulation_state",
                                  nlohmann::json(r.accumulation_state).dump());
  }
  if (!r.events.empty() && r.events.back().guard > Sys::kExchangeBackward &&
      r.events.back().guard < Sys::kMaxGuards)
    run.terminal_guard = sys.guard(r.events.back().guard).name;
  return run;
}

/// The trajectory row's values around the state at (t, x) (its stance foot at world x_foot):
/// x, xdot, xdot_d, then rho1..Hz, under the closed loop cl with the ground reaction F.
void append_sample(const Sys& sys, double t, const Sys::State<double>& x, double x_foot,
                   const five_link_swc::ClosedLoop<double>& cl,
                   const five_link::GroundForce<double>& F, io::RunRecord& rec) {
  const auto q = Sys::q_of(x), qd = Sys::qd_of(x);
  const auto c = five_link::center_of_mass(sys.robot(), q);
  const auto cv = five_link::com_velocity(sys.robot(), q, qd);
  double ymax = 0.0;
  for (double yi : cl.out.y) ymax = std::max(ymax, std::abs(yi));
  rec.trajectory_leading_values.insert(rec.trajectory_leading_values.end(),
                                       {x_foot + c[0], cv[0], sys.config().speed_command(t)});
  rec.trajectory_values.insert(
      rec.trajectory_values.end(),
      {cl.u[0], cl.u[1], cl.u[2], cl.u[3], five_link::energy(sys.robot(), mech(x)), F.normal,
       F.tangent, ymax, sys.reduced_energy(x)});
}

}  // namespace

FiveLinkSwcSystem::State<double> five_link_swc_state(const FiveLinkSwcSystem& sys,
                                                     const five_link::State10<double>& x10) {
  Sys::State<double> x{};
  for (int i = 0; i < 10; ++i) x[i] = x10[i];
  x[Sys::kV] = five_link::com_velocity(sys.robot(), Sys::q_of(x), Sys::qd_of(x))[0];
  x[Sys::kQ5d] = sys.config().torso_control ? x[4] : sys.config().q5d_fixed;
  return x;
}

std::vector<std::string> five_link_swc_provenance(const FiveLinkSwcSystem& sys,
                                                  const IntegratorOptions& opt) {
  const auto& c = sys.config();
  std::string profile;
  for (const auto& b : c.speed_profile) {  // appended piece by piece: GCC 12 misreads
    if (!profile.empty()) profile += ',';  // "literal" + std::string (-Wstringop-overflow)
    profile += format_double(b.t);
    profile += ':';
    profile += format_double(b.speed);
  }
  return {std::string("controller: ") + to_string(c.law) + ", qbar " + format_double(c.shape.qbar) +
              ", retraction " + format_double(c.shape.retraction) + " m",
          std::string("speed control: torso ") + (c.torso_control ? "on" : "off") + " (gamma1 " +
              format_double(c.gamma1) + ", gamma_i " + format_double(c.gamma_i) + ", q5_max " +
              format_double(c.q5_max) + ", torso_omega " + format_double(c.torso_omega) +
              ", q5d_fixed " + format_double(c.q5d_fixed) + "), push " + to_string(c.push) +
              " (gamma_push " + format_double(c.gamma_push) + "), speed_filter_time " +
              format_double(c.speed_filter_time) + " s, speed profile " + profile,
          std::string("integrator: ") + to_string(opt.backend) + ", rtol " +
              format_double(opt.rtol) + ", atol " + format_double(opt.atol) + ", t_end " +
              format_double(opt.t_end) + " s, output_dt " + format_double(opt.output_dt) + " s"};
}

std::vector<std::string> five_link_swc_wall_provenance(const FiveLinkSwcWallSystem& sys,
                                                       const IntegratorOptions& opt) {
  std::vector<std::string> p = five_link_swc_provenance(sys.base(), opt);
  const auto& w = sys.wall_config();
  p.push_back(w.wall.present()
                  ? "wall: x " + format_double(w.wall.x) + " m, removed at t " +
                        format_double(w.t_remove) + " s, Hunt-Crossley stiffness " +
                        format_double(w.wall.stiffness) + " N/m^1.5, damping " +
                        format_double(w.wall.damping) + " s/m, anti-windup hold force " +
                        format_double(w.hold_force) + " N"
                  : std::string("wall: none"));
  return p;
}

FiveLinkSwcRun five_link_swc_run(const FiveLinkSwcSystem& sys, const HybridRunResult<16>& r,
                                 const FiveLinkSwcSystem::State<double>& x0,
                                 const IntegratorOptions& opt) {
  if (r.t.size() != r.x.size())
    throw std::logic_error("trajectory has " + std::to_string(r.t.size()) + " times but " +
                           std::to_string(r.x.size()) + " states");
  const std::vector<Step> steps = steps_of(sys, r);
  FiveLinkSwcRun run =
      record_of(sys, r, x0, opt, state_names16(), steps, five_link_swc_provenance(sys, opt));
  std::size_t k = 0;  // events applied
  double x_foot = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const auto& x = r.x[i];
    // Apply the exchanges before this sample: every event earlier than t, and one at t when this
    // sample is not its pre-reset state.
    while (k < r.events.size() &&
           (r.events[k].t < t || (r.events[k].t == t && x != r.events[k].x_minus))) {
      if (steps[k].exchange) x_foot = steps[k].x_foot;
      ++k;
    }
    const auto cl = sys.closed_loop(t, x);
    const auto F = five_link_swc::ground_reaction(sys.robot(), Sys::q_of(x), Sys::qd_of(x), cl.qdd);
    append_sample(sys, t, x, x_foot, cl, F, run.record);
  }
  run.record.summary_fields.emplace_back("x_foot_final", steps.empty() ? 0.0 : steps.back().x_foot);
  return run;
}

FiveLinkSwcRun five_link_swc_wall_run(const FiveLinkSwcWallSystem& sys,
                                      const HybridRunResult<18>& r,
                                      const FiveLinkSwcWallSystem::State<double>& x0,
                                      const IntegratorOptions& opt) {
  if (r.t.size() != r.x.size())
    throw std::logic_error("trajectory has " + std::to_string(r.t.size()) + " times but " +
                           std::to_string(r.x.size()) + " states");
  std::vector<std::string> names = state_names16();
  names.insert(names.end(), {"x_foot", "wall"});
  const std::vector<Step> steps = wall_steps_of(sys, r);
  FiveLinkSwcRun run =
      record_of(sys, r, x0, opt, std::move(names), steps, five_link_swc_wall_provenance(sys, opt));
  io::RunRecord& rec = run.record;
  rec.trajectory_columns.insert(rec.trajectory_columns.end(), {"stance_x", "wall_force", "wall"});
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const auto& x = r.x[i];
    const auto cl = sys.closed_loop(t, x);
    const auto k = sys.wall_contact(x);
    append_sample(sys.base(), t, Wall::base_state(x), x[Wall::kXFoot], cl,
                  sys.ground_reaction(x, cl, k), rec);
    rec.trajectory_values.insert(rec.trajectory_values.end(),
                                 {x[Wall::kXFoot], -k.force_x, x[Wall::kWall]});
  }

  long contacts = 0;
  for (const Step& s : steps) {
    if (s.guard == Wall::kWallContact) {
      ++contacts;
      if (!std::isfinite(run.wall_impact_t)) run.wall_impact_t = s.t;
    }
    if (s.guard == Wall::kWallRemoved) run.wall_remove_t = s.t;
  }
  const auto& wc = sys.wall_config();
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  rec.summary_fields.insert(rec.summary_fields.end(), {{"x_foot_final", r.x_final[Wall::kXFoot]},
                                                       {"mu", sys.robot().params.mu},
                                                       {"wall_x", wc.wall.x},
                                                       {"t_remove", wc.t_remove},
                                                       {"wall_impact_t", run.wall_impact_t},
                                                       {"wall_remove_t", run.wall_remove_t}});
  rec.summary_counts.emplace_back("wall_contacts", contacts);
  const nlohmann::json wall = {{"x", num(wc.wall.x)},
                               {"t_remove", num(wc.t_remove)},
                               {"stiffness", wc.wall.stiffness},
                               {"damping", wc.wall.damping},
                               {"hold_force", wc.hold_force}};
  rec.summary_json.emplace_back("wall", wall.dump());
  return run;
}

FiveLinkSwcRun simulate_five_link_swc(const FiveLinkSwcSystem& sys,
                                      const FiveLinkSwcSystem::State<double>& x0,
                                      IntegratorOptions opt) {
  opt.record_events = true;
  opt.validate();
  return five_link_swc_run(sys, swc::integrate(sys, 0.0, x0, opt), x0, opt);
}

FiveLinkSwcRun simulate_five_link_swc_wall(const FiveLinkSwcWallSystem& sys,
                                           const FiveLinkSwcWallSystem::State<double>& x0,
                                           IntegratorOptions opt) {
  opt.record_events = true;
  opt.validate();
  return five_link_swc_wall_run(sys, swc::integrate(sys, 0.0, x0, opt), x0, opt);
}

std::string five_link_swc_report(const FiveLinkSwcRun& run, const std::string& tool,
                                 const std::vector<std::string>& written) {
  const io::RunView& r = run.record.view;
  const FiveLinkSwcTally& st = run.tally;
  std::string line = fmt::format("{}: {} at t={:g} after {} exchanges ({} steps)", tool,
                                 to_string(r.termination), r.t_final, st.exchanges, r.steps);
  if (!run.terminal_guard.empty()) line += " (guard '" + run.terminal_guard + "')";
  if (std::isfinite(run.wall_impact_t))
    line += fmt::format("; wall met at t={:.4g}", run.wall_impact_t);
  if (std::isfinite(run.wall_remove_t))
    line += fmt::format(", removed at t={:.4g}", run.wall_remove_t);
  if (std::isfinite(st.last_speed))
    line += fmt::format("; mean step speed {:.4g} m/s", st.last_speed);
  if (st.push_outside > 0)
    line += fmt::format("; {} pushes outside the friction cone", st.push_outside);
  if (st.impact_outside > 0)
    line += fmt::format("; {} heel strikes outside the friction cone", st.impact_outside);
  if (!r.physical) line += ": " + (r.message.empty() ? "numerical failure" : r.message);
  if (!written.empty()) line += "; wrote " + fmt::format("{}", fmt::join(written, ", "));
  return line;
}

}  // namespace swc::registry
