// swc/orbits/event_map.h — the first-event map of any system of the hybrid-system concept
// (hybrid/compass_system.h) on any scalar type, with the derivative through the event time: the
// generic counterpart of orbits/stride_map.h, used for return maps of test systems (e.g. the
// bouncing ball on a vibrating table of tests/common/canonical_systems.h).
//
// P(x0) = reset_i(phi_t*(x0)): the flow of sys.rhs from x0 (t = 0) to the first admissible
// crossing of guard `guard` in its direction, then that guard's reset (when apply_reset). The
// flow is DOP853 (integrate/dop853.h) with Hairer's controller, the guard sampled at
// kGuardSubintervals points per step on the value part of the dense output; a crossing right at
// the start (|g| <= kOnGuardTol with g moving out of the firing side) does not fire. As in
// stride_map, every decision is taken on the value part and the event time is differentiated
// by one Newton correction in T arithmetic,
//   theta* = theta_r - g(x(theta_r)) / (dg/dtheta)|value,
// so for T = ceres::Jet the derivative is that of the computed map (dt*/dx0 = -(dg . dx/dx0) /
// (dg/dt), the saltation of the event) to first order exactly. Other guards are ignored.
// Intended for autonomous systems (t enters rhs and guards as a double value only).
//
//   EventMapOptions o;
//   auto r = first_event_map(sys, x0, 0, o);        // T = double or ceres::Jet<double, N>
//   if (r.ok) use(r.x, r.t);
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_lane.h"

namespace swc::orbits {

struct EventMapOptions {
  double rtol = 1e-13, atol = 1e-13;  ///< DOP853 tolerances, > 0
  double t_max = 100.0;               ///< longest flow [time units], > 0
  long max_steps = 200000;            ///< accepted + rejected steps, > 0
  double event_time_tol = 1e-14;      ///< crossing bracket on the value part, > 0
  bool apply_reset = true;            ///< apply the guard's reset at the event
  std::string invalid_reason() const {
    if (!(rtol > 0.0 && rtol < 1.0))
      return "rtol = " + format_double(rtol) + " is invalid: expected 0 < rtol < 1";
    if (!(atol > 0.0)) return "atol = " + format_double(atol) + " is invalid: expected atol > 0";
    if (!(t_max > 0.0))
      return "t_max = " + format_double(t_max) + " is invalid: expected t_max > 0";
    if (max_steps < 1)
      return "max_steps = " + std::to_string(max_steps) + " is invalid: expected >= 1";
    if (!(event_time_tol > 0.0))
      return "event_time_tol = " + format_double(event_time_tol) + " is invalid: expected > 0";
    return {};
  }
};

template <class T, std::size_t N>
struct EventMapResult {
  bool ok = false;
  std::array<T, N> x{};  ///< the state after the event (before it when !apply_reset)
  T t = T(0.0);          ///< the event time
  long steps = 0;
  std::string message;  ///< why not ok
};

template <class Sys, class T>
EventMapResult<T, Sys::kDim> first_event_map(const Sys& sys, const std::array<T, Sys::kDim>& x0,
                                             int guard, const EventMapOptions& opt) {
  constexpr std::size_t N = Sys::kDim;
  constexpr int M = dop853::kGuardSubintervals;
  using dop853::Vec;
  EventMapResult<T, N> res;
  const Direction dir = sys.guard(guard).direction;
  const auto f = [&](const T& t, const Vec<T, N>& x) { return sys.rhs(t, x); };
  const auto fd = [&](double t, const Vec<double, N>& x) { return sys.rhs(t, x); };
  const auto gval = [&](double t, const Vec<double, N>& x) { return sys.guards(t, x)[guard]; };
  Vec<T, N> x = x0;
  dop853::Workspace<T, N> w{};
  w.k[0] = f(T(0.0), x);
  if (!dop853::all_finite(x) || !dop853::all_finite(w.k[0])) {
    res.message = "non-finite initial state";
    return res;
  }
  double h = dop853::initial_step(fd, 0.0, dop853::values(x), dop853::values(w.k[0]), opt.t_max,
                                  opt.rtol, opt.atol, 1.0);
  const dop853::ControllerParams ctrl;
  double err_old = 1e-4, t = 0.0;
  bool last_rejected = false;
  long rejected = 0;
  double g_start = gval(0.0, dop853::values(x));
  if (std::abs(g_start) <= events::kOnGuardTol) {
    // On the guard at the start (just after its reset): start on the non-firing side, so that
    // the start itself never fires (for Either: the side the guard is moving away from).
    double side = dir == Direction::Falling ? 1.0 : -1.0;
    if (dir == Direction::Either)
      side = events::guard_rates(sys, 0.0, dop853::values(x))[guard] > 0.0 ? -1.0 : 1.0;
    g_start = side * (std::abs(g_start) + 1e-300);
  }
  for (;;) {
    if (res.steps + rejected >= opt.max_steps) {
      res.message = "max_steps used up";
      return res;
    }
    if (t >= opt.t_max) {
      res.message = "no event before t_max";
      return res;
    }
    h = std::min(h, opt.t_max);
    if (h < 1e-14 * std::max(1.0, t)) {
      res.message = "step size underflow";
      return res;
    }
    dop853::trial_step(f, t, h, x, w);
    const double err =
        dop853::error_norm(dop853::values(x), dop853::values(w.y1), dop853::values(w.err5),
                           dop853::values(w.err3), opt.rtol, opt.atol);
    bool fin = std::isfinite(err) && dop853::all_finite(w.y1);
    if (fin && err <= 1.0) {
      w.k[12] = f(T(t + h), w.y1);
      fin = dop853::all_finite(w.k[12]);
    }
    if (!fin || err > 1.0) {
      ++rejected;
      h *= fin ? dop853::reject_factor(err, ctrl) : dop853::kNonFiniteShrink;
      last_rejected = true;
      continue;
    }
    dop853::DenseOutput<T, N, double> dense;
    dop853::build_dense(f, t, h, x, w, dense);
    dop853::DenseOutput<double, N, double> dv;
    dv.t0 = dense.t0;
    dv.h = dense.h;
    for (int i = 0; i < 8; ++i) dv.r[i] = dop853::values(dense.r[i]);
    ++res.steps;
    double ga = g_start, tha = 0.0;
    for (int j = 1; j <= M; ++j) {
      const double thb = static_cast<double>(j) / M;
      const Vec<double, N> xb = j == M ? dop853::values(w.y1) : dv.at_theta(thb);
      const double gb = gval(t + thb * h, xb);
      if (events::crosses(dir, ga, gb)) {
        const auto gth = [&](double th) { return gval(t + th * h, dv.at_theta(th)); };
        const double thr =
            dop853::locate_crossing(gth, dir, tha, ga, thb, gb, opt.event_time_tol / h);
        const Vec<double, N> xr = dv.at_theta(thr);
        if (sys.admissible(guard, t + thr * h, xr)) {
          const double gdot_theta = events::guard_rates(sys, t + thr * h, xr)[guard] * h;
          const auto xj = dense.at_theta(thr);
          const T gj = sys.guards(T(t + thr * h), xj)[guard];
          const T theta = T(thr) - gj / T(gdot_theta);
          const auto xs = dense.at_theta(theta);
          Vec<T, N> xe;
          for (std::size_t n = 0; n < N; ++n) xe[n] = xs[n];
          res.t = T(t) + theta * T(h);
          res.x = opt.apply_reset ? sys.reset(guard, res.t, xe) : xe;
          res.ok = true;
          return res;
        }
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
    g_start = gval(t, dop853::values(x));
    h = h_next;
  }
}

}  // namespace swc::orbits
