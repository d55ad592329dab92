// swc/integrate/dop853_flow.h — the smooth flow map x(t1) = phi_{t1 - t0}(x0) of dx/dt = f(t, x)
// by adaptive DOP853, on any scalar type, without guards or resets.
//
//   CompassSystem sys(config);
//   IntegratorOptions opt;  opt.rtol = 1e-12;  opt.atol = 1e-14;
//   std::array<ceres::Jet<double, 4>, 4> xj = ...;     // xj[k] = Jet(x0[k], k)
//   auto x1 = swc::flow_map_dop853(sys, 0.0, xj, 0.5, opt);   // x1[i].v[j] = d x1_i / d x0_j
//
// Only the system's rhs is used (its guards are ignored). t1 may lie before t0 (backward
// integration). The accept/reject decisions and the next step size are computed from the value
// part (value_of) by the same formulas as for double, so a Jet carries the derivative of the
// computed (discrete) map with the steps held fixed: dx(t1)/dx0 to about the integration
// tolerance. (The value part agrees with the double run to rounding: ceres divides by multiplying
// with the reciprocal.) The last step is clipped so that t1 is reached exactly.
//
// Options used: rtol, atol, h_initial, h_max (0: |t1 - t0|), h_min, max_steps; the rest is ignored.
// Failures (non-finite state or derivative, step-size underflow, max_steps) are reported in
// *summary when it is given (the returned state is then the last accepted one); without a summary
// they throw swc::InternalError with the same message.
// @throws swc::InvalidArgument  invalid options or non-finite t0, t1.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "swc/core/error.h"
#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

/// How a flow map ended (ReachedTEnd on success).
struct FlowMapSummary {
  Termination termination = Termination::ReachedTEnd;
  std::string message;
  double t_reached = 0.0;  ///< t1 on success, else the time of the last accepted step
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  bool ok() const { return termination == Termination::ReachedTEnd; }
};

namespace dop853 {

/// After a trial whose result was not finite the step is cut by this factor.
inline constexpr double kNonFiniteShrink = 0.1;

/// value_of of every component.
template <class T, std::size_t N>
Vec<double, N> values(const Vec<T, N>& x) {
  Vec<double, N> v;
  for (std::size_t n = 0; n < N; ++n) v[n] = value_of(x[n]);
  return v;
}

template <class T, std::size_t N>
bool all_finite(const Vec<T, N>& x) {
  for (std::size_t n = 0; n < N; ++n)
    if (!std::isfinite(value_of(x[n]))) return false;
  return true;
}

}  // namespace dop853

/// x(t1) of dx/dt = sys.rhs(t, x), x(t0) = x0 (see the top of this header).
template <class T, class Sys>
std::array<T, Sys::kDim> flow_map_dop853(const Sys& sys, double t0,
                                         const std::array<T, Sys::kDim>& x0, double t1,
                                         const IntegratorOptions& opt,
                                         FlowMapSummary* summary = nullptr) {
  constexpr int N = Sys::kDim;
  using dop853::Vec;
  opt.validate();
  require_finite("t0", t0);
  require_finite("t1", t1);
  FlowMapSummary s;
  s.t_reached = t0;
  Vec<T, N> x = x0;
  const auto fail = [&](Termination why, const std::string& what) {
    s.termination = why;
    s.message = "flow_map_dop853: " + what + " at t = " + format_double(s.t_reached) +
                " (integrating from " + format_double(t0) + " to " + format_double(t1) + ")";
    if (summary == nullptr) throw InternalError(s.message);
    *summary = s;
    return x;
  };
  if (t1 == t0) {
    if (summary != nullptr) *summary = s;
    return x;
  }
  const double dir = t1 > t0 ? 1.0 : -1.0;
  auto f = [&](const T& t, const Vec<T, N>& y) {
    ++s.rhs_evaluations;
    return sys.rhs(t, y);
  };
  auto fd = [&](double t, const Vec<double, N>& y) {
    ++s.rhs_evaluations;
    return sys.rhs(t, y);
  };
  const double h_max = opt.h_max > 0.0 ? opt.h_max : std::abs(t1 - t0);
  dop853::Workspace<T, N> w{};
  w.k[0] = f(T(t0), x);
  if (!dop853::all_finite(x) || !dop853::all_finite(w.k[0]))
    return fail(Termination::NonFiniteState, "the initial state or its derivative is not finite");
  double h = opt.h_initial > 0.0
                 ? opt.h_initial
                 : dop853::initial_step(fd, t0, dop853::values(x), dop853::values(w.k[0]), h_max,
                                        opt.rtol, opt.atol, dir);
  const dop853::ControllerParams ctrl;
  double err_old = 1e-4, t = t0;
  bool last_rejected = false, non_finite = false;
  for (;;) {
    if (s.steps + s.rejected_steps >= opt.max_steps)
      return fail(Termination::MaxSteps,
                  "max_steps = " + std::to_string(opt.max_steps) + " used up");
    h = std::min(h, h_max);
    bool last = false;
    if (dir * (t + dir * 1.01 * h - t1) >= 0.0) {
      h = std::abs(t1 - t);
      last = true;
    } else if (h < opt.h_min * std::max(1.0, std::abs(t))) {
      return non_finite ? fail(Termination::NonFiniteState,
                               "the state or its derivative is not finite beyond this point")
                        : fail(Termination::StepSizeUnderflow,
                               "step size " + format_double(h) + " below h_min max(1, |t|)");
    }
    dop853::trial_step(f, t, dir * h, x, w);
    const double err =
        dop853::error_norm(dop853::values(x), dop853::values(w.y1), dop853::values(w.err5),
                           dop853::values(w.err3), opt.rtol, opt.atol);
    const double t_new = last ? t1 : t + dir * h;
    bool finite = std::isfinite(err) && dop853::all_finite(w.y1);
    if (finite && err <= 1.0) {
      w.k[12] = f(T(t_new), w.y1);
      finite = dop853::all_finite(w.k[12]);
    }
    if (!finite) {
      ++s.rejected_steps;
      h *= dop853::kNonFiniteShrink;
      last_rejected = non_finite = true;
      continue;
    }
    if (err > 1.0) {
      ++s.rejected_steps;
      h *= dop853::reject_factor(err, ctrl);
      last_rejected = true;
      non_finite = false;
      continue;
    }
    double h_next = h * dop853::accept_factor(err, err_old, ctrl);
    if (last_rejected) h_next = std::min(h_next, h);
    err_old = std::max(err, 1e-4);
    last_rejected = non_finite = false;
    ++s.steps;
    t = t_new;
    s.t_reached = t;
    x = w.y1;
    w.k[0] = w.k[12];
    h = h_next;
    if (last) break;
  }
  if (summary != nullptr) *summary = s;
  return x;
}

}  // namespace swc
