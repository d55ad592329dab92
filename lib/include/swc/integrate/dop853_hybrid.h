// swc/integrate/dop853_hybrid.h — a hybrid run with DOP853: adaptive 8(5,3) steps, guard
// crossings located on the 7th-order dense output, resets, and the event rules of
// integrate/event_rules.h.
//
//   CompassSystem sys(config);
//   IntegratorOptions opt;  opt.t_end = 3.0;  opt.rtol = 1e-12;  opt.atol = 1e-14;
//   HybridRunResult<4> r = swc::integrate_dop853(sys, 0.0, x0, opt);
//
// Flow. Between events dx/dt = f(t, x) is integrated by the stepper of integrate/dop853.h with
// Hairer's error norm and step-size controller (safety 0.9, h_new/h in [0.333, 6], no PI term),
// Hairer's initial step at every segment start (opt.h_initial, when > 0, for the first segment
// only), steps no longer than h_max (0: t_end - t0), and the last step clipped to end exactly at
// t_end (a step that would end within 1% of its length before t_end is stretched to it).
//
// Events (event_rules.h). On every accepted step [t_a, t_b] the guards are evaluated at the two
// ends and at kGuardSubintervals - 1 interior points of the dense output, so that a guard that
// crosses and re-crosses inside one step is seen unless both crossings fall into one quarter of
// the step. In each subinterval where a guard crosses in its direction, the crossing is located
// on the dense output by the Anderson–Björck (Illinois-type) false position with a bisection
// safeguard until the bracket is opt.event_time_tol wide (or one ulp of t); the event time is the
// bracket's end on the firing side, so g(x_minus) lies on the firing side (rule 1). The state
// there is the dense output's: its error against the computed solution is the interpolation error
// (O(h^8)), and the event time's error against the exact solution is about the global error of x
// divided by |dg/dt|. An inadmissible crossing is skipped and the search goes on in the later
// subintervals. Among the guards' earliest admissible crossings the earliest wins; crossings
// within event_time_tol of it are simultaneous (rule 3: terminal first, then the smallest index).
// After a reset the integration restarts at the event time from x_plus: rule 2 (segment start) is
// checked there and at t0, then a new first step is chosen.
//
// Terminations: ReachedTEnd; a terminal guard's termination (the event is recorded with
// x_plus = x_minus); StoppedAtLimitSet (rule 5, the accumulation detector of
// zeno_accumulation.h, after the reset, with accumulation_time/state in the result); Zeno (rule 4,
// on the applied resets, after the reset); MaxEvents (when
// max_events resets have been applied and another guard fires: that event is not applied and the
// run ends at its time with x_final = x_minus); MaxSteps (accepted + rejected steps reach
// max_steps); StepSizeUnderflow (the controller asks for h < h_min max(1, |t|) short of t_end);
// NonFiniteState (f(t0, x0), a reset, or a step that stays non-finite down to that minimum step;
// a non-finite trial step is retried with h / 10). The message says what happened, where and
// after how many steps.
//
// Output (IntegratorOptions): output_dt = 0 records x0 and every accepted step; output_dt > 0
// records samples at t0 + k output_dt from the dense output; both record the states just before
// and after every event and the final state. Counters: steps = accepted steps, rejected_steps =
// error-test and non-finite rejections, rhs_evaluations = every call of f (12 per accepted step
// plus 3 for the dense output when the system has guards or output_dt > 0, 11 per rejected step,
// 2 per segment start, 1 when opt.h_initial gives the first step).
//
// @throws swc::InvalidArgument  invalid options, t_end <= t0 or a non-finite t0 or x0.
// Exceptions thrown by the system's functions propagate unchanged.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

namespace dop853 {

/// The scalar driver's arithmetic for one StepRequest of a HybridLane: the trial step, and for an
/// acceptable one k12, the dense output and the guard samples (hybrid_lane.h, StepOutcome). T is
/// the lane's scalar: double, or a ceres::Jet (the decisions then use the value part: error norm
/// and guard samples on values; f is evaluated at t + shift, the segment's derivative-carrying
/// time, see LaneControl::time_shift).
template <class Sys, class T>
void compute_step(const Sys& sys, const IntegratorOptions& opt, const StepRequest<Sys::kDim, T>& rq,
                  const T& shift, Workspace<T, Sys::kDim>& w,
                  StepOutcome<Sys::kDim, Sys::kMaxGuards, T>& out) {
  constexpr int M = kGuardSubintervals;
  constexpr bool kIsDouble = std::is_same_v<T, double>;
  long evals = 0;
  const auto f = [&](const T& t, const std::array<T, Sys::kDim>& x) {
    ++evals;
    if constexpr (kIsDouble)
      return sys.rhs(t, x);
    else
      return sys.rhs(t + shift, x);
  };
  w.k[0] = rq.k0;
  trial_step(f, rq.t, rq.h, rq.x, w);
  if constexpr (kIsDouble)
    out.err = error_norm(rq.x, w.y1, w.err5, w.err3, opt.rtol, opt.atol);
  else
    out.err =
        error_norm(values(rq.x), values(w.y1), values(w.err5), values(w.err3), opt.rtol, opt.atol);
  out.finite = std::isfinite(out.err) && all_finite(w.y1);
  const ControllerParams ctrl;
  if (out.finite)
    out.h_factor =
        out.err <= 1.0 ? accept_factor(out.err, rq.err_old, ctrl) : reject_factor(out.err, ctrl);
  if (out.finite && out.err <= 1.0) {
    w.k[12] = f(T(rq.t_new), w.y1);
    out.finite = all_finite(w.k[12]);
    if (out.finite) {
      out.y1 = w.y1;
      out.k12 = w.k[12];
      // The dense output serves the guard samples, event location and output samples only.
      if (Sys::kMaxGuards == 0 && opt.output_dt <= 0.0) {
        out.rhs_evaluations = evals;
        return;
      }
      build_dense(f, rq.t, rq.h, rq.x, w, out.dense);
      if constexpr (!kIsDouble) {
        out.dense_value.t0 = out.dense.t0;
        out.dense_value.h = out.dense.h;
        for (int i = 0; i < 8; ++i) out.dense_value.r[i] = values(out.dense.r[i]);
      }
      const DenseOutput<double, Sys::kDim>& dv = out.value_dense();
      for (int j = 1; j < M; ++j) {
        const double th = static_cast<double>(j) / M;
        out.g[j - 1] = sys.guards(rq.t + rq.h * th, dv.at_theta(th));
      }
      if constexpr (kIsDouble)
        out.g[M - 1] = sys.guards(rq.t_new, w.y1);
      else
        out.g[M - 1] = sys.guards(rq.t_new, values(w.y1));
    }
  }
  out.rhs_evaluations = evals;
}

/// Drives a lane to its end with the scalar arithmetic of compute_step: the one loop of every
/// scalar hybrid run (integrate_dop853) and of every orbit map (orbits/section_map.h).
template <class Sys, class T>
void run_lane(HybridLane<Sys, T>& lane, const Sys& sys, const IntegratorOptions& opt) {
  StepRequest<Sys::kDim, T> rq;
  Workspace<T, Sys::kDim> w{};
  StepOutcome<Sys::kDim, Sys::kMaxGuards, T> out;
  while (lane.begin_step(rq)) {
    compute_step(sys, opt, rq, lane.time_shift(), w, out);
    lane.end_step(rq, out);
  }
}

}  // namespace dop853

/// A hybrid run of sys from (t0, x0) to opt.t_end with DOP853 (see the top of this header).
template <HybridSystem Sys>
HybridRunResult<Sys::kDim> integrate_dop853(const Sys& sys, double t0,
                                            const std::array<double, Sys::kDim>& x0,
                                            const IntegratorOptions& opt) {
  opt.validate();
  require_finite("t0", t0);
  require(opt.t_end > t0, "t_end", opt.t_end, "t_end > t0 = " + format_double(t0));
  for (int k = 0; k < Sys::kDim; ++k) require_finite("x0[" + std::to_string(k) + "]", x0[k]);
  dop853::HybridLane<Sys> lane(sys, opt, t0, x0);
  dop853::run_lane(lane, sys, opt);
  return lane.take_result();
}

}  // namespace swc
