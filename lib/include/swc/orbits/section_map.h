// swc/orbits/section_map.h — the section (Poincaré) map of a guard of any hybrid system, on any
// scalar type (double or ceres::Jet), with the derivative through the event time.
//
// Hybrid-system concept: hybrid/compass_system.h (kDim, kMaxGuards, num_guards, guard, rhs,
// guards, admissible, reset; rhs, guards and reset templated on the scalar). Autonomous systems
// only (rhs, guards and resets may take t but must not depend on it).
//
// flow_to_event(sys, t0, x0, just_fired, opt): integrates dx/dt = rhs(x) from x0 by DOP853
// (integrate/dop853.h, Hairer's controller, rtol/atol/t_max/max_steps/event_time_tol of
// StrideOptions) until the first guard fires, with the event rules of integrate/event_rules.h:
//   * segment start: a guard on its surface (|g| <= kOnGuardTol) whose rate points in its firing
//     direction counts as already crossed when it is `just_fired` (the reset that produced x0);
//     any other such admissible guard fires at once (status EventAtStart);
//   * crossings are sampled at kGuardSubintervals points of each step's dense output, located by
//     false position on the value part, skipped when inadmissible; the earliest wins (terminal on
//     ties).
// The event time is differentiated as in orbits/stride_map.h: one Newton correction of theta in T
// arithmetic, theta* = theta_r - g(x(theta_r)) / (dg/dtheta)|value, and x_minus = x(theta*), so
// for T = Jet the derivative is d(x_minus)/d(x0) including dt*/dx0 (first order exact).
//
// section_map(sys, x, guard, k, opt): x on guard `guard` BEFORE its reset. Applies the reset,
// flows to the next firing, and repeats k times; every firing must be of `guard` (status
// OtherGuard otherwise, Terminal for a terminal guard). Returns the state just before the k-th
// reset and the total flow time.
//
//   SectionResult<double, 4> r = section_map(sys, x, 0, 1, StrideOptions{});
//   // with T = ceres::Jet<double, 4>, xj[k] = Jet(x[k], k): r.x[i].v[j] = dP_i / dx_j
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/orbits/stride_map.h"

namespace swc::orbits {

enum class SectionStatus {
  Ok,            ///< the requested guard fired (k times)
  Terminal,      ///< a terminal guard fired first (e.g. "fall")
  OtherGuard,    ///< a different reset guard fired first
  EventAtStart,  ///< a guard other than the one just reset fires at the segment start
  NoEvent,       ///< t_max passed without an event
  StepFailure,   ///< non-finite state, step-size underflow or max_steps
};
/// "ok", "terminal", "other_guard", "event_at_start", "no_event", "step_failure".
inline const char* to_string(SectionStatus s) {
  switch (s) {
    case SectionStatus::Ok: return "ok";
    case SectionStatus::Terminal: return "terminal";
    case SectionStatus::OtherGuard: return "other_guard";
    case SectionStatus::EventAtStart: return "event_at_start";
    case SectionStatus::NoEvent: return "no_event";
    case SectionStatus::StepFailure: return "step_failure";
  }
  return "unknown";
}

template <class T, int N>
struct EventFlowResult {
  SectionStatus status = SectionStatus::Ok;
  int guard = -1;        ///< the guard that fired (-1 if none)
  std::array<T, N> x{};  ///< state just before the event (the last state on failure)
  T t = T(0.0);          ///< event time (absolute)
  long steps = 0, rejected = 0;
  std::string message;
  bool ok() const { return status == SectionStatus::Ok; }
};

template <class T, int N>
struct SectionResult {
  SectionStatus status = SectionStatus::Ok;
  std::array<T, N> x{};  ///< state just before the k-th reset
  T period = T(0.0);     ///< total flow time [s]
  long steps = 0;
  std::string message;
  bool ok() const { return status == SectionStatus::Ok; }
};

/// See the top of this header.
template <class T, class Sys>
EventFlowResult<T, Sys::kDim> flow_to_event(const Sys& sys, double t0,
                                            const std::array<T, Sys::kDim>& x0,
                                            std::optional<int> just_fired,
                                            const StrideOptions& opt) {
  constexpr std::size_t N = Sys::kDim;
  constexpr int M = dop853::kGuardSubintervals;
  constexpr int G = Sys::kMaxGuards;
  using dop853::Vec;
  EventFlowResult<T, Sys::kDim> res;
  const auto f = [&](const T& t, const Vec<T, N>& x) { return sys.rhs(t, x); };
  const auto fd = [&](double t, const Vec<double, N>& x) { return sys.rhs(t, x); };
  const int ng = sys.num_guards();
  Vec<T, N> x = x0;
  double t = t0;
  const auto fail = [&](SectionStatus st, const std::string& why) {
    res.status = st;
    res.message = std::string("flow_to_event: ") + why + " at t = " + format_double(t);
    res.x = x;
    res.t = T(t);
    return res;
  };
  if (const auto at = events::fires_at_segment_start(sys, t, dop853::values(x), just_fired)) {
    res.guard = *at;
    return fail(SectionStatus::EventAtStart,
                "guard " + sys.guard(*at).name + " fires at the segment start");
  }
  dop853::Workspace<T, N> w{};
  w.k[0] = f(T(t), x);
  if (!dop853::all_finite(x) || !dop853::all_finite(w.k[0]))
    return fail(SectionStatus::StepFailure, "non-finite initial state or derivative");
  const double t_end = t0 + opt.t_max;
  double h = dop853::initial_step(fd, t, dop853::values(x), dop853::values(w.k[0]), opt.t_max,
                                  opt.rtol, opt.atol, 1.0);
  const dop853::ControllerParams ctrl;
  double err_old = 1e-4;
  bool last_rejected = false;
  // Guard values at the start of the current step; a guard starting on its surface and moving
  // into its firing direction counts as already crossed (set on the firing side).
  std::array<double, G> ga{};
  {
    const auto xv = dop853::values(x);
    const auto g0 = sys.guards(t, xv);
    const auto r0 = events::guard_rates(sys, t, xv);
    for (int i = 0; i < ng; ++i) {
      ga[i] = g0[i];
      if (std::abs(g0[i]) <= events::kOnGuardTol) {
        const Direction d = sys.guard(i).direction;
        const bool up = d == Direction::Rising || (d == Direction::Either && r0[i] > 0.0);
        const bool outward = up ? r0[i] > 0.0 : r0[i] < 0.0;
        // outward: on the firing side; inward: on the non-firing side.
        ga[i] = (outward == up) ? std::abs(g0[i]) + 1e-300 : -std::abs(g0[i]) - 1e-300;
      }
    }
  }
  for (;;) {
    if (res.steps + res.rejected >= opt.max_steps)
      return fail(SectionStatus::StepFailure, "max_steps used up");
    if (t >= t_end) return fail(SectionStatus::NoEvent, "no event before t_max");
    h = std::min(h, opt.t_max);
    if (h < 1e-14 * std::max(1.0, std::abs(t)))
      return fail(SectionStatus::StepFailure, "step size underflow");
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
      ++res.rejected;
      h *= dop853::kNonFiniteShrink;
      last_rejected = true;
      continue;
    }
    if (err > 1.0) {
      ++res.rejected;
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
    double tha = 0.0;
    for (int j = 1; j <= M; ++j) {
      const double thb = static_cast<double>(j) / M;
      const Vec<double, N> xb = j == M ? dop853::values(w.y1) : dv.at_theta(thb);
      const auto gb = sys.guards(t + thb * h, xb);
      int best = -1;
      double th_best = 2.0;
      for (int i = 0; i < ng; ++i) {
        const Direction d = sys.guard(i).direction;
        if (!events::crosses(d, ga[i], gb[i])) continue;
        const auto gth = [&](double th) { return sys.guards(t + th * h, dv.at_theta(th))[i]; };
        const double thr =
            dop853::locate_crossing(gth, d, tha, ga[i], thb, gb[i], opt.event_time_tol / h);
        if (!sys.admissible(i, t + thr * h, dv.at_theta(thr))) continue;
        const bool terminal = sys.guard(i).action == GuardAction::Terminate;
        const bool tie = best >= 0 && std::abs(thr - th_best) * h <= opt.event_time_tol;
        if (best < 0 || (thr < th_best && !tie) ||
            (tie && terminal && sys.guard(best).action != GuardAction::Terminate)) {
          best = i;
          th_best = thr;
        }
      }
      if (best >= 0) {
        // Implicit function theorem: one Newton correction of theta in T arithmetic.
        const Vec<double, N> xr = dv.at_theta(th_best);
        const double rate = events::guard_rates(sys, t + th_best * h, xr)[best] * h;
        const auto xj = dense.at_theta(th_best);
        const T gj = sys.guards(T(t + th_best * h), xj)[best];
        const T theta = T(th_best) - gj / T(rate);
        const auto xs = dense.at_theta(theta);
        for (std::size_t n = 0; n < N; ++n) res.x[n] = xs[n];
        res.t = T(t) + theta * T(h);
        res.guard = best;
        if (sys.guard(best).action == GuardAction::Terminate) {
          res.status = SectionStatus::Terminal;
          res.message = "flow_to_event: terminal guard " + sys.guard(best).name +
                        " fired at t = " + format_double(t + th_best * h);
        }
        return res;
      }
      for (int i = 0; i < ng; ++i) ga[i] = gb[i];
      tha = thb;
    }
    double h_next = h * dop853::accept_factor(err, err_old, ctrl);
    if (last_rejected) h_next = std::min(h_next, h);
    err_old = std::max(err, 1e-4);
    last_rejected = false;
    t += h;
    x = w.y1;
    w.k[0] = w.k[12];
    h = h_next;
  }
}

/// See the top of this header. k >= 1; guard must be a reset guard of sys.
template <class T, class Sys>
SectionResult<T, Sys::kDim> section_map(const Sys& sys, const std::array<T, Sys::kDim>& x,
                                        int guard, int k, const StrideOptions& opt) {
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 events");
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  SectionResult<T, Sys::kDim> out;
  std::array<T, Sys::kDim> xc = x;
  double t = 0.0;
  for (int i = 0; i < k; ++i) {
    const std::array<T, Sys::kDim> xp = sys.reset(guard, T(t), xc);
    const auto ev = flow_to_event(sys, t, xp, std::optional<int>(guard), opt);
    out.steps += ev.steps;
    out.period = out.period + (ev.t - T(t));
    t = value_of(ev.t);
    xc = ev.x;
    if (ev.ok() && ev.guard != guard) {
      out.status = SectionStatus::OtherGuard;
      out.message = "section_map: guard " + sys.guard(ev.guard).name + " fired instead of " +
                    sys.guard(guard).name;
    } else if (!ev.ok()) {
      out.status = ev.status;
      out.message = ev.message;
    }
    if (!out.ok()) {
      if (k > 1)
        out.message += " (event " + std::to_string(i + 1) + " of " + std::to_string(k) + ")";
      out.x = xc;
      return out;
    }
  }
  out.x = xc;
  return out;
}

}  // namespace swc::orbits
