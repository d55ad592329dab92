#include "swc/io/five_link_swc_wall_run_io.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::io {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
using Sys = FiveLinkSwcWallSystem;
using Base = FiveLinkSwcSystem;

five_link::State10<double> mech(const Sys::State<double>& x) {
  return {x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]};
}

}  // namespace

std::vector<FiveLinkSwcStep> five_link_swc_wall_steps(const FiveLinkSwcWallSystem& sys,
                                                      const HybridRunResult<18>& r) {
  // The robot's own events through the base system's table, then the wall's rows merged in.
  HybridRunResult<16> rb;
  std::vector<std::size_t> own;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const auto& ev = r.events[k];
    SWC_CHECK(ev.guard >= 0 && ev.guard < sys.num_guards(),
              "event with guard index " + std::to_string(ev.guard) + " out of range");
    if (ev.guard >= Sys::kWallContact) continue;
    rb.events.push_back({ev.t, ev.guard, Sys::base_state(ev.x_minus), Sys::base_state(ev.x_plus)});
    own.push_back(k);
  }
  const auto base_steps = five_link_swc_steps(sys.base(), rb);
  std::vector<FiveLinkSwcStep> steps;
  steps.reserve(r.events.size());
  std::size_t j = 0;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const auto& ev = r.events[k];
    if (j < own.size() && own[j] == k) {
      FiveLinkSwcStep s = base_steps[j++];
      s.x_foot = ev.x_plus[Sys::kXFoot];
      steps.push_back(s);
      continue;
    }
    FiveLinkSwcStep s{};
    const auto& xm = ev.x_minus;
    s.t = ev.t;
    s.guard = ev.guard;
    s.exchange = false;
    s.step_time = xm[Base::kS];
    s.v = xm[Base::kV];
    s.xdot_d = sys.config().speed_command(ev.t);
    s.q5d = xm[Base::kQ5d];
    s.E_minus = five_link::energy(sys.robot(), mech(xm));
    s.E_plus = s.E_minus;
    s.Hz_minus = s.Hz_plus = sys.base().reduced_energy(Sys::base_state(xm));
    s.step_length = s.mean_step_speed = s.rho_hat = s.push_n = s.push_t = s.push_in_cone = kNan;
    s.impulse_n = s.impulse_t = s.impact_in_cone = s.trailing_foot_vn = kNan;
    s.swing_foot_height = five_link::swing_foot_height(sys.robot(), Sys::q_of(xm));
    s.x_foot = ev.x_plus[Sys::kXFoot];
    steps.push_back(s);
  }
  return steps;
}

Provenance five_link_swc_wall_provenance(const FiveLinkSwcWallSystem& sys,
                                         const IntegratorOptions& opt,
                                         const std::string& command_line) {
  Provenance p = five_link_swc_provenance(sys.base(), opt, command_line);
  const auto& w = sys.wall_config();
  p.extra.push_back(w.wall.present()
                        ? "wall: x " + format_double(w.wall.x) + " m, removed at t " +
                              format_double(w.t_remove) + " s, Hunt-Crossley stiffness " +
                              format_double(w.wall.stiffness) + " N/m^1.5, damping " +
                              format_double(w.wall.damping) + " s/m, anti-windup hold force " +
                              format_double(w.hold_force) + " N"
                        : std::string("wall: none"));
  return p;
}

void write_five_link_swc_wall_trajectory_csv(const std::string& path,
                                             const FiveLinkSwcWallSystem& sys,
                                             const HybridRunResult<18>& r,
                                             const Provenance& provenance) {
  SWC_CHECK(r.t.size() == r.x.size(), "trajectory has " + std::to_string(r.t.size()) +
                                          " times but " + std::to_string(r.x.size()) + " states");
  CsvWriter w(path, provenance);
  w.header({"t",   "x",     "xdot", "xdot_d",   "q1",         "q2",   "q3", "q4",
            "q5",  "qd1",   "qd2",  "qd3",      "qd4",        "qd5",  "v",  "q5d",
            "w5d", "I",     "rho1", "rho2",     "tau1",       "tau2", "E",  "fn",
            "ft",  "y_max", "Hz",   "stance_x", "wall_force", "wall"});
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const auto& x = r.x[i];
    const auto cl = sys.closed_loop(t, x);
    const auto k = sys.wall_contact(x);
    auto row = five_link_swc_trajectory_cells(sys.base(), t, Sys::base_state(x), x[Sys::kXFoot], cl,
                                              sys.ground_reaction(x, cl, k));
    row.insert(row.end(), {x[Sys::kXFoot], -k.force_x, x[Sys::kWall]});
    w.row(row);
  }
  w.commit();
}

void write_five_link_swc_wall_events_csv(const std::string& path, const FiveLinkSwcWallSystem& sys,
                                         const HybridRunResult<18>& r,
                                         const Provenance& provenance) {
  std::vector<std::string> names;
  for (int g = 0; g < sys.num_guards(); ++g) names.push_back(sys.guard(g).name);
  write_five_link_swc_step_table(path, five_link_swc_wall_steps(sys, r), names, provenance);
}

}  // namespace swc::io
