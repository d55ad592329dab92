#include "swc/io/five_link_swc_run_io.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/model_file.h"

namespace swc::io {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
using Sys = FiveLinkSwcSystem;

five_link::State10<double> mech(const Sys::State<double>& x) {
  return {x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]};
}

double cone(const five_link::GroundForce<double>& f) {
  return five_link::in_friction_cone(f) ? 1.0 : 0.0;
}

}  // namespace

std::vector<FiveLinkSwcStep> five_link_swc_steps(const FiveLinkSwcSystem& sys,
                                                 const HybridRunResult<16>& r, double x_foot0) {
  std::vector<FiveLinkSwcStep> steps;
  steps.reserve(r.events.size());
  double x_foot = x_foot0;
  for (const auto& ev : r.events) {
    SWC_CHECK(ev.guard >= 0 && ev.guard < sys.num_guards(),
              "event with guard index " + std::to_string(ev.guard) + " out of range");
    FiveLinkSwcStep s{};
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

Provenance five_link_swc_provenance(const FiveLinkSwcSystem& sys, const IntegratorOptions& opt,
                                    const std::string& command_line) {
  const auto& c = sys.config();
  Provenance p;
  p.command_line = command_line;
  p.model_json = to_json(c.model);
  std::string profile;
  for (const auto& b : c.speed_profile) {  // appended piece by piece: GCC 12 misreads
    if (!profile.empty()) profile += ',';  // "literal" + std::string (-Wstringop-overflow)
    profile += format_double(b.t);
    profile += ':';
    profile += format_double(b.speed);
  }
  p.extra = {std::string("controller: ") + to_string(c.law) + ", qbar " +
                 format_double(c.shape.qbar) + ", retraction " + format_double(c.shape.retraction) +
                 " m",
             std::string("speed control: torso ") + (c.torso_control ? "on" : "off") + " (gamma1 " +
                 format_double(c.gamma1) + ", gamma_i " + format_double(c.gamma_i) + ", q5_max " +
                 format_double(c.q5_max) + ", torso_omega " + format_double(c.torso_omega) +
                 ", q5d_fixed " + format_double(c.q5d_fixed) + "), push " + to_string(c.push) +
                 " (gamma_push " + format_double(c.gamma_push) + "), speed_filter_time " +
                 format_double(c.speed_filter_time) + " s, speed profile " + profile,
             std::string("integrator: ") + to_string(opt.backend) + ", rtol " +
                 format_double(opt.rtol) + ", atol " + format_double(opt.atol) + ", t_end " +
                 format_double(opt.t_end) + " s, output_dt " + format_double(opt.output_dt) + " s"};
  return p;
}

std::vector<CsvCell> five_link_swc_trajectory_cells(const FiveLinkSwcSystem& sys, double t,
                                                    const std::array<double, 16>& x, double x_foot,
                                                    const five_link_swc::ClosedLoop<double>& cl,
                                                    const five_link::GroundForce<double>& F) {
  const auto q = Sys::q_of(x), qd = Sys::qd_of(x);
  const auto c = five_link::center_of_mass(sys.robot(), q);
  const auto cv = five_link::com_velocity(sys.robot(), q, qd);
  double ymax = 0.0;
  for (double yi : cl.out.y) ymax = std::max(ymax, std::abs(yi));
  return {t,
          x_foot + c[0],
          cv[0],
          sys.config().speed_command(t),
          x[0],
          x[1],
          x[2],
          x[3],
          x[4],
          x[5],
          x[6],
          x[7],
          x[8],
          x[9],
          x[Sys::kV],
          x[Sys::kQ5d],
          x[Sys::kW5d],
          x[Sys::kI],
          cl.u[0],
          cl.u[1],
          cl.u[2],
          cl.u[3],
          five_link::energy(sys.robot(), mech(x)),
          F.normal,
          F.tangent,
          ymax,
          sys.reduced_energy(x)};
}

void write_five_link_swc_trajectory_csv(const std::string& path, const FiveLinkSwcSystem& sys,
                                        const HybridRunResult<16>& r,
                                        const Provenance& provenance) {
  SWC_CHECK(r.t.size() == r.x.size(), "trajectory has " + std::to_string(r.t.size()) +
                                          " times but " + std::to_string(r.x.size()) + " states");
  const auto steps = five_link_swc_steps(sys, r);
  CsvWriter w(path, provenance);
  w.header({"t",    "x",    "xdot", "xdot_d", "q1",  "q2", "q3",  "q4",    "q5",
            "qd1",  "qd2",  "qd3",  "qd4",    "qd5", "v",  "q5d", "w5d",   "I",
            "rho1", "rho2", "tau1", "tau2",   "E",   "fn", "ft",  "y_max", "Hz"});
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
    w.row(five_link_swc_trajectory_cells(sys, t, x, x_foot, cl, F));
  }
  w.commit();
}

void write_five_link_swc_step_table(const std::string& path,
                                    const std::vector<FiveLinkSwcStep>& steps,
                                    const std::vector<std::string>& guard_names,
                                    const Provenance& provenance) {
  CsvWriter w(path, provenance);
  w.header({"t",
            "guard",
            "step_time",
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
            "x_foot"});
  for (const auto& s : steps)
    w.row({s.t,
           guard_names.at(static_cast<std::size_t>(s.guard)),
           s.step_time,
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
  w.commit();
}

void write_five_link_swc_events_csv(const std::string& path, const FiveLinkSwcSystem& sys,
                                    const HybridRunResult<16>& r, const Provenance& provenance) {
  std::vector<std::string> names;
  for (int g = 0; g < sys.num_guards(); ++g) names.push_back(sys.guard(g).name);
  write_five_link_swc_step_table(path, five_link_swc_steps(sys, r), names, provenance);
}

}  // namespace swc::io
