// swc/integrate/flow_map.h — the smooth flow map x(t1) = phi_{t1 - t0}(x0) of dx/dt = f(t, x)
// by adaptive DOP853, on any scalar type, without guards or resets.
//
//   CompassSystem sys(config);
//   IntegratorOptions opt;  opt.rtol = 1e-12;  opt.atol = 1e-14;
//   std::array<ceres::Jet<double, 4>, 4> xj = ...;     // xj[k] = Jet(x0[k], k)
//   auto x1 = swc::flow_map_dop853(sys, 0.0, xj, 0.5, opt);   // x1[i].v[j] = d x1_i / d x0_j
//
// Only the system's kDim and rhs are used (its guards are ignored): the flow is the one event
// driver (integrate/hybrid_lane.h) run on SmoothFlow<Sys>, the system without guards, so the step
// control is exactly that of every hybrid run (Hairer's controller, the last step clipped so that
// t1 is reached exactly). t1 may lie before t0: backward integration runs SmoothFlow forward in
// the reversed time tau = 2 t0 - t, dy/dtau = -f(2 t0 - tau, y). The accept/reject decisions and
// the next step size are computed from the value part (value_of), so a Jet carries the
// derivative of the computed (discrete) map with the steps held fixed: dx(t1)/dx0 to about the
// integration tolerance.
//
// Options used: rtol, atol, h_initial, h_max (0: |t1 - t0|), h_min, max_steps; the rest is ignored.
// Failures (non-finite state or derivative, step-size underflow, max_steps) are reported in
// *summary when it is given (the returned state is then the last accepted one); without a summary
// they throw swc::InternalError with the same message.
// @throws swc::InvalidArgument  invalid options or non-finite t0, t1.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "swc/core/error.h"
#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

namespace flow_detail {

/// Sys without guards, forward (dir = +1) or in reversed time about t0 (dir = -1).
template <class Sys>
struct SmoothFlow {
  static constexpr int kDim = Sys::kDim;
  static constexpr int kMaxGuards = 0;
  const Sys* sys;
  double dir = 1.0, t0 = 0.0;
  int num_guards() const { return 0; }
  const GuardSpec& guard(int /*i*/) const {
    static const GuardSpec none{"none"};
    return none;
  }
  template <class T>
  std::array<T, kDim> rhs(const T& tau, const std::array<T, kDim>& x) const {
    if (dir > 0.0) return sys->rhs(tau, x);
    std::array<T, kDim> f = sys->rhs(T(2.0 * t0) - tau, x);
    for (auto& v : f) v = -v;
    return f;
  }
  template <class T>
  std::array<T, 0> guards(const T& /*t*/, const std::array<T, kDim>& /*x*/) const {
    return {};
  }
  bool admissible(int, double, const std::array<double, kDim>&) const { return false; }
  template <class T>
  std::array<T, kDim> reset(int /*i*/, const T& /*t*/, const std::array<T, kDim>& x) const {
    return x;
  }
};

}  // namespace flow_detail

/// x(t1) of dx/dt = sys.rhs(t, x), x(t0) = x0 (see the top of this header).
template <class T, class Sys>
std::array<T, Sys::kDim> flow_map_dop853(const Sys& sys, double t0,
                                         const std::array<T, Sys::kDim>& x0, double t1,
                                         const IntegratorOptions& opt,
                                         FlowMapSummary* summary = nullptr) {
  opt.validate();
  require_finite("t0", t0);
  require_finite("t1", t1);
  FlowMapSummary s;
  s.t_reached = t0;
  if (t1 == t0) {
    if (summary != nullptr) *summary = s;
    return x0;
  }
  const double dir = t1 > t0 ? 1.0 : -1.0;
  const flow_detail::SmoothFlow<Sys> flow{&sys, dir, t0};
  IntegratorOptions io = opt;
  io.t_end = t0 + std::abs(t1 - t0);
  io.accumulation_events = 0;
  io.output_dt = 0.0;
  io.record_trajectory = false;
  io.record_events = false;
  const auto fail = [&](Termination why, const std::string& what) {
    s.termination = why;
    s.message = "flow_map_dop853: " + what + " (integrating from " + format_double(t0) + " to " +
                format_double(t1) + ")";
    if (summary == nullptr) throw InternalError(s.message);
    *summary = s;
  };
  if (!dop853::all_finite(x0)) {
    fail(Termination::NonFiniteState,
         "the initial state is not finite at t = " + format_double(t0));
    return x0;
  }
  dop853::HybridLane<flow_detail::SmoothFlow<Sys>, T> lane(flow, io, t0, x0);
  dop853::run_lane(lane, flow, io);
  const HybridRunResult<Sys::kDim> r = lane.take_result();
  s.steps = r.steps;
  s.rejected_steps = r.rejected_steps;
  s.rhs_evaluations = r.rhs_evaluations;
  s.t_reached = t0 + dir * (r.t_final - t0);
  if (r.termination != Termination::ReachedTEnd) {
    fail(r.termination, r.message);
    return lane.final_state();
  }
  s.t_reached = t1;
  if (summary != nullptr) *summary = s;
  return lane.final_state();
}

}  // namespace swc
