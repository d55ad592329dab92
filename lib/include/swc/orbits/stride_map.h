// swc/orbits/stride_map.h — the stride map F of eq. (10) and its compositions F∘R, F∘R1, (F∘R)^k,
// on any scalar type (double or ceres::Jet), with the derivative through the event time.
//
// F (eq. 10). z = (q1, q2, p1, p2) in canonical form (p = M(q) qd). F(z) = phi_T(z): the passive
// flow (no hip torque) of compass.h from z until the touchdown guard
//   g(x) = q1 + q2 - 2 slope   crosses zero Rising  with  q1 - q2 > 0  (swing foot ahead),
// i.e. guard 0 "touchdown" of CompassSystem with controller None. Rising crossings with
// q1 - q2 <= 0 (the crossing at the start of a stride after R, and any other swing-behind one) are
// skipped and counted; falling crossings (the mid-stance legs-together passage) never fire.
// T = T(z) > 0 is the touchdown time. The run ends without a touchdown when |q1 - slope| reaches
// pi/2 (the hip hits the ground: status Fell), when t exceeds t_max (NoTouchdown), or on a
// numerical failure (StepFailure).
//
// Compositions (pre = the reset applied before each flow):
//   F∘R   : z -> F(R(z)),   R(q, p) = (2 slope - q, p)          (eq. 9, compass::mirror_reset)
//   F∘R1  : z -> F(R1(z)),  R1 the heel-strike impact (eq. 16, compass::impact_reset)
//   k-fold: (F∘pre)^k, the period is the sum of the k flow times.
//
// Derivatives. The integrator is DOP853 (integrate/dop853.h) with Hairer's controller; every
// decision (accept/reject, step size, which subinterval holds the crossing, its location by
// false position) is taken on the value part, so for T = ceres::Jet the derivative is that of the
// computed map with the step sequence frozen (exact to about the integration tolerance). The event
// time is differentiated by the implicit function theorem: with theta_r the crossing located on
// the value part of the step's dense output x(theta) (Jet coefficients), one Newton correction in
// Jet arithmetic,
//   theta* = theta_r - g(x(theta_r)) / (dg/dtheta)|value,   t* = t0 + theta* h,
// and the end state is the dense output at the Jet theta*, x(theta*). This gives
//   dt*/dx0 = -(dg/dx . dx/dx0) / (dg/dt)   and   dx(t*)/dx0 = dx/dx0 + f dt*/dx0
// to first order exactly (the correction is O(g(x(theta_r))) ~ 1e-16 on the value).
//
//   StrideOptions opt;                                   // rtol = atol = 1e-13
//   auto r = swc::orbits::stride_map(P, z, StrideReset::Mirror, opt);   // F(R(z))
//   if (r.ok()) { r.z; r.period; }
//   // with T = ceres::Jet<double, 4>, zj[k] = Jet(z[k], k): r.z[i].v[j] = d(F∘R)_i / dz_j
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"

namespace swc::orbits {

enum class StrideStatus {
  Ok,           ///< touchdown reached
  Fell,         ///< |q1 - slope| reached pi/2 before touchdown
  NoTouchdown,  ///< t_max passed without an admissible touchdown
  StepFailure,  ///< non-finite state, step-size underflow or max_steps
};
/// "ok", "fell", "no_touchdown", "step_failure".
const char* to_string(StrideStatus s);

enum class StrideReset { None, Mirror, Impact };

struct StrideOptions {
  double rtol = 1e-13;            ///< DOP853 relative tolerance, 0 < rtol < 1
  double atol = 1e-13;            ///< absolute tolerance, > 0
  double t_max = 20.0;            ///< longest flow time of one stride [s], > 0
  long max_steps = 200000;        ///< accepted + rejected steps per stride, > 0
  double event_time_tol = 1e-14;  ///< crossing bracket width on the value part [s], > 0
  /// Empty when valid, else what is wrong (names the option, the value and the expectation).
  std::string invalid_reason() const;
  /// Throws swc::InvalidArgument with invalid_reason().
  void validate() const;
};

template <class T>
struct StrideResult {
  StrideStatus status = StrideStatus::Ok;
  State4<T> z{};              ///< end state, canonical form (the last state reached on failure)
  T period = T(0.0);          ///< total flow time [s] (sum over the k strides)
  long steps = 0;             ///< accepted steps
  int skipped_crossings = 0;  ///< rising crossings with q1 - q2 <= 0 that were skipped
  std::string message;        ///< empty when ok
  bool ok() const { return status == StrideStatus::Ok; }
};

namespace detail {

inline bool touchdown_admissible(double q1, double q2) {
  return q1 - q2 > 0.0;
}

/// F on the velocity form x = (q1, q2, qd1, qd2): flow to the first admissible rising crossing.
template <class T>
StrideResult<T> flow_to_touchdown(const CompassParams& P, const State4<T>& x0,
                                  const StrideOptions& opt) {
  constexpr std::size_t N = 4;
  constexpr int M = dop853::kGuardSubintervals;
  using dop853::Vec;
  StrideResult<T> res;
  const auto f = [&](const T& /*t*/, const Vec<T, N>& x) { return compass::flow(P, x, T(0.0)); };
  const auto fd = [&](double /*t*/, const Vec<double, N>& x) { return compass::flow(P, x, 0.0); };
  const double s2 = 2.0 * P.slope;
  const auto gval = [&](const Vec<double, N>& x) { return x[0] + x[1] - s2; };
  const auto fallen = [&](const Vec<double, N>& x) { return std::cos(x[0] - P.slope) <= 0.0; };

  Vec<T, N> x = x0;
  const auto fail = [&](StrideStatus st, const std::string& why, double t) {
    res.status = st;
    res.message = std::string("stride: ") + why + " at t = " + format_double(t);
    res.z = x;  // velocity form here; the caller converts
    res.period = T(t);
    return res;
  };
  dop853::Workspace<T, N> w{};
  w.k[0] = f(T(0.0), x);
  if (!dop853::all_finite(x) || !dop853::all_finite(w.k[0]))
    return fail(StrideStatus::StepFailure, "non-finite initial state or derivative", 0.0);
  double h = dop853::initial_step(fd, 0.0, dop853::values(x), dop853::values(w.k[0]), opt.t_max,
                                  opt.rtol, opt.atol, 1.0);
  const dop853::ControllerParams ctrl;
  double err_old = 1e-4, t = 0.0;
  bool last_rejected = false;
  long rejected = 0;
  // The guard at the start of the current step counts as "non-firing side" when it starts on the
  // surface (|g| tiny) moving away from it, so the start of a stride after R never fires.
  double g_start = gval(dop853::values(x));
  if (std::abs(g_start) <= events::kOnGuardTol) {
    const auto v = dop853::values(w.k[0]);
    g_start = (v[0] + v[1]) > 0.0 ? 0.0 : -std::abs(g_start) - 1e-300;
  }
  for (;;) {
    if (res.steps + rejected >= opt.max_steps)
      return fail(StrideStatus::StepFailure, "max_steps used up", t);
    if (t >= opt.t_max) return fail(StrideStatus::NoTouchdown, "no touchdown before t_max", t);
    h = std::min(h, opt.t_max);
    if (h < 1e-14 * std::max(1.0, t))
      return fail(StrideStatus::StepFailure, "step size underflow", t);
    dop853::trial_step(f, t, h, x, w);
    const double err =
        dop853::error_norm(dop853::values(x), dop853::values(w.y1), dop853::values(w.err5),
                           dop853::values(w.err3), opt.rtol, opt.atol);
    bool finite = std::isfinite(err) && dop853::all_finite(w.y1);
    if (finite && err <= 1.0) {
      w.k[12] = f(T(t + h), w.y1);
      finite = dop853::all_finite(w.k[12]);
    }
    if (!finite) {
      ++rejected;
      h *= dop853::kNonFiniteShrink;
      last_rejected = true;
      continue;
    }
    if (err > 1.0) {
      ++rejected;
      h *= dop853::reject_factor(err, ctrl);
      last_rejected = true;
      continue;
    }
    dop853::DenseOutput<T, N, double> dense;
    dop853::build_dense(f, t, h, x, w, dense);
    dop853::DenseOutput<double, N, double> dv;  // value part, for the decisions
    dv.t0 = dense.t0;
    dv.h = dense.h;
    for (int i = 0; i < 8; ++i) dv.r[i] = dop853::values(dense.r[i]);
    ++res.steps;
    // Guard samples at theta = j / M.
    double ga = g_start, tha = 0.0;
    for (int j = 1; j <= M; ++j) {
      const double thb = static_cast<double>(j) / M;
      const Vec<double, N> xb = j == M ? dop853::values(w.y1) : dv.at_theta(thb);
      if (fallen(xb)) return fail(StrideStatus::Fell, "the hip reached the ground", t + thb * h);
      const double gb = gval(xb);
      if (events::crosses(Direction::Rising, ga, gb)) {
        const auto gth = [&](double th) { return gval(dv.at_theta(th)); };
        const double thr = dop853::locate_crossing(gth, Direction::Rising, tha, ga, thb, gb,
                                                   opt.event_time_tol / h);
        const Vec<double, N> xr = dv.at_theta(thr);
        if (touchdown_admissible(xr[0] - P.slope, xr[1] - P.slope)) {
          // Implicit function theorem: one Newton correction of theta in Jet arithmetic.
          const Vec<double, N> fr = fd(t + thr * h, xr);
          const double gdot_theta = (fr[0] + fr[1]) * h;
          const auto xj = dense.at_theta(thr);  // Jet coefficients at a double theta
          const T gj = xj[0] + xj[1] - T(s2);
          const T theta = T(thr) - gj / T(gdot_theta);
          const auto xs = dense.at_theta(theta);
          for (std::size_t n = 0; n < N; ++n) res.z[n] = xs[n];
          res.period = T(t) + theta * T(h);
          res.status = StrideStatus::Ok;
          return res;
        }
        ++res.skipped_crossings;
      }
      ga = gb;
      tha = thb;
    }
    double h_next = h * dop853::accept_factor(err, err_old, ctrl);
    if (last_rejected) h_next = std::min(h_next, h);
    err_old = std::max(err, 1e-4);
    last_rejected = false;
    t += h;
    x = w.y1;
    w.k[0] = w.k[12];
    g_start = gval(dop853::values(x));
    h = h_next;
  }
}

}  // namespace detail

/// (F∘pre)^k(z), z canonical (see the top of this header). k >= 1. Throws swc::InvalidArgument
/// for invalid options or k < 1; a failing stride is reported in the status, not thrown.
template <class T>
StrideResult<T> stride_map(const CompassParams& P, const State4<T>& z, StrideReset pre,
                           const StrideOptions& opt, int k = 1) {
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 strides");
  StrideResult<T> total;
  State4<T> zc = z;
  for (int i = 0; i < k; ++i) {
    State4<T> x = compass::to_velocity(P, zc);
    if (pre == StrideReset::Mirror) x = compass::mirror_reset(P, x);
    if (pre == StrideReset::Impact) x = compass::impact_reset(P, x);
    StrideResult<T> r = detail::flow_to_touchdown(P, x, opt);
    total.steps += r.steps;
    total.skipped_crossings += r.skipped_crossings;
    total.period = total.period + r.period;
    zc = compass::to_canonical(P, r.z);
    if (!r.ok()) {
      total.status = r.status;
      total.message = r.message + (k > 1 ? " (stride " + std::to_string(i + 1) + " of " +
                                               std::to_string(k) + ")"
                                         : std::string());
      total.z = zc;
      return total;
    }
  }
  total.z = zc;
  return total;
}

/// F(z) = stride_map(P, z, StrideReset::None, opt).
template <class T>
StrideResult<T> stride_F(const CompassParams& P, const State4<T>& z, const StrideOptions& opt) {
  return stride_map(P, z, StrideReset::None, opt);
}
/// F(R(z)), eq. (9)-(10).
template <class T>
StrideResult<T> stride_FR(const CompassParams& P, const State4<T>& z, const StrideOptions& opt,
                          int k = 1) {
  return stride_map(P, z, StrideReset::Mirror, opt, k);
}
/// F(R1(z)), eq. (16).
template <class T>
StrideResult<T> stride_FR1(const CompassParams& P, const State4<T>& z, const StrideOptions& opt,
                           int k = 1) {
  return stride_map(P, z, StrideReset::Impact, opt, k);
}

}  // namespace swc::orbits
