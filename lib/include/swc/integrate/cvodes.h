// swc/integrate/cvodes.h — the SUNDIALS CVODES backend: a hybrid run with variable-order BDF.
//
//   CompassSystem sys(config);
//   IntegratorOptions opt;  opt.t_end = 3.0;  opt.rtol = 1e-12;  opt.atol = 1e-14;
//   HybridRunResult<4> r = swc::integrate_cvodes(sys, 0.0, x0, opt);
//
// One loop. integrate_cvodes, integrate_cvodes_sensitivity and the CVODES sensitivity routes of
// orbits/section_sensitivity.h all run the one CVODES event loop
// of lib/src/integrate/cvodes_event_loop.h; sensitivities are an option of it.
//
// Flow. Between events dx/dt = f(t, x) is integrated by CVODES with BDF of orders 1..5
// (CV_BDF; the sensitivity routes use Adams by default), Newton iteration with a dense SUNMatrix
// and the dense direct SUNLinearSolver, and the exact Jacobian df/dx from a ceres::Jet pass
// through the system's rhs. The error test is CVODES' weighted RMS norm with the scalar
// tolerances |e_k| <= rtol |x_k| + atol. Options used: rtol, atol, h_initial (first segment only;
// later segments choose their own first step), h_max, h_min, max_steps, t_end, event_time_tol,
// max_events, the Zeno options, output_dt and the record flags.
//
// Budgets, counted as DOP853 counts them (integrate/hybrid_lane.h):
//   * max_steps: before every CVODES step, accepted + rejected steps (error-test and nonlinear-
//     solver failures, of the state and, with sensitivities, of S) over the whole run >=
//     max_steps ends the run with MaxSteps. CVODES retries a failed step inside one CVode call,
//     so the count can pass max_steps by the retries of the last step (at most a few).
//   * h_min: CVODES' minimum step is set to h_min max(1, |t|) before every step (t the current
//     time, so the bound grows with |t| as in DOP853): no step is shorter (CVODES clamps a
//     smaller one, e.g. its own first-step estimate, at the bound), and a step that fails there
//     ends the run with StepSizeUnderflow at the last accepted state. Unlike DOP853, which ends
//     the run when its controller proposes a shorter step, CVODES tries the bound once. The last
//     step, clipped at t_end, is exempt. h_max < h_min max(1, |t|) ends the run the same way.
//   * t_end is CVODES' stop time: no step passes it, the last one ends exactly there, and no
//     event after t_end is accepted.
//
// Events follow integrate/event_rules.h, by the code the DOP853 driver runs too. After every
// accepted CVODES step [t_a, t_b] the guards are sampled at t_a + j (t_b - t_a) / M, j = 0..M
// (M = dop853::kGuardSubintervals, as DOP853), on CVODES' interpolating polynomial (the Nordsieck
// history, CVodeGetDky), and events::earliest_event (integrate/event_search.h) searches the step
// on that polynomial: crossings in a guard's direction located by events::locate_crossing to
// event_time_tol (the end of the final bracket, where the guard has crossed, is the event, so
// g(x_minus) lies on the firing side), inadmissible crossings skipped, the earliest admissible
// one taken, ties within event_time_tol by rule 3, and the segment-start sides: every guard on
// its surface at a segment start counts as being on the side its rate points to until it has
// left the surface (events::StartSides). Rule 2 (a guard on its surface moving in its firing
// direction, admissible, and not the one just reset, fires at once) is
// events::fires_at_segment_start, and an event is applied by events::apply_event
// (integrate/event_application.h). CVODES' own rootfinder (CVodeRootInit) is not used: it takes a
// guard's side at a segment start from its rounded value (1e-17 of either sign after a reset)
// and masks exact zeros by a rule of its own, so it cannot state the segment-start sides.
// At an accepted event the reset is applied and CVODES is re-initialised at the event time
// (CVodeReInit, and CVodeSensReInit with the saltation-corrected S; the stop/modify/re-init
// pattern of SUNDIALS' cvDisc example). The event time is exact to event_time_tol for the
// computed solution; against the true solution its error is the global error of x divided by
// |dg/dt| (about 1e-10 after 20 events at rtol = 1e-12 in cvodes_test.cc).
//
// Output (IntegratorOptions::output_dt): 0 records x0, every accepted CVODES step and the states
// just before and after every event; > 0 records samples at t0 + k output_dt from the CVODES
// interpolant (CVodeGetDky), the event states, and the final state. Counters: steps = accepted
// steps, rejected_steps = error-test failures + nonlinear-solver failures, rhs_evaluations =
// calls of f (none are spent on the Jacobian, which is exact).
//
// Terminations: ReachedTEnd, the terminal guard's reason (e.g. Fell), StoppedAtLimitSet (rule 5,
// the accumulation detector of zeno_accumulation.h, checked before Zeno), Zeno, MaxEvents (an event
// beyond max_events is not applied), MaxSteps, StepSizeUnderflow (see Budgets; also CVODES failed
// with |h| at h_min or warned t + h = t, or h_max < h_min max(1, |t|)), NonFiniteState (f, g, a
// reset or x was NaN or infinite; CVODES first retries a step whose f is non-finite with a smaller
// step), SolverFailure (any other CVODES failure; the message names the SUNDIALS flag, e.g.
// CV_CONV_FAILURE, and CVODES' own message). CVODES' error printing is redirected into these
// messages.
//
// @throws swc::InvalidArgument  invalid options, t_end <= t0, 0 < h_max < h_min max(1, |t0|),
//                               or a non-finite t0 or x0.
// @throws swc::InternalError    a failed SUNDIALS set-up call (names the function and the flag).
// Exceptions thrown by the system's functions propagate unchanged.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "swc/hybrid/guard.h"
#include "swc/integrate/erased_system.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

/// CVODES' linear multistep family: BDF (orders 1..5, for stiff flows; integrate_cvodes) or
/// Adams–Moulton (orders 1..12, non-stiff; the default of the sensitivity routes).
enum class CvodesMethod { Bdf, Adams };

namespace cvodes_detail {

/// An event with states of the runtime dimension.
struct Event {
  double t = 0.0;
  int guard = -1;
  std::vector<double> x_minus, x_plus;
};

/// HybridRunResult with runtime dimension n: x_final has n entries, x holds the recorded states
/// row by row (record k is x[k n .. k n + n - 1]).
struct RunResult {
  Termination termination = Termination::ReachedTEnd;
  std::string message;
  double t_final = 0.0;
  std::vector<double> x_final;
  std::vector<double> t;
  std::vector<double> x;
  std::vector<Event> events;
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  double accumulation_time = std::numeric_limits<double>::quiet_NaN();  ///< see HybridRunResult
  double accumulation_ratio = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> accumulation_state;  ///< empty unless StoppedAtLimitSet
};

/// The backend proper (lib/src/integrate/cvodes_event_loop.cc). x0 has sys.dim entries.
RunResult run(const ErasedSystem& sys, double t0, const double* x0, const IntegratorOptions& opt);

/// A run with sensitivities: RunResult and dx_final/dx0 (n x n column-major).
struct SensitivityRun : RunResult {
  std::vector<double> sensitivity;
  bool sensitivity_ok = true;
  std::string sensitivity_message;
};
SensitivityRun run_sensitivity(const ErasedSystem& sys, double t0, const double* x0,
                               const IntegratorOptions& opt, CvodesMethod method);

template <int N>
HybridRunResult<N> typed_run(RunResult&& d) {
  const auto to_array = [](const double* p) {
    std::array<double, N> a;
    for (int k = 0; k < N; ++k) a[k] = p[k];
    return a;
  };
  HybridRunResult<N> r;
  r.termination = d.termination;
  r.message = std::move(d.message);
  r.t_final = d.t_final;
  r.x_final = to_array(d.x_final.data());
  r.t = std::move(d.t);
  r.x.reserve(r.t.size());
  for (std::size_t k = 0; k < r.t.size(); ++k) r.x.push_back(to_array(d.x.data() + k * N));
  r.events.reserve(d.events.size());
  for (const auto& e : d.events)
    r.events.push_back({e.t, e.guard, to_array(e.x_minus.data()), to_array(e.x_plus.data())});
  r.steps = d.steps;
  r.rejected_steps = d.rejected_steps;
  r.rhs_evaluations = d.rhs_evaluations;
  r.accumulation_time = d.accumulation_time;
  r.accumulation_ratio = d.accumulation_ratio;
  if (d.accumulation_state.size() == static_cast<std::size_t>(N))
    r.accumulation_state = to_array(d.accumulation_state.data());
  return r;
}

}  // namespace cvodes_detail

/// A hybrid run of sys from (t0, x0) to opt.t_end with CVODES (see the top of this header).
template <class Sys>
HybridRunResult<Sys::kDim> integrate_cvodes(const Sys& sys, double t0,
                                            const std::array<double, Sys::kDim>& x0,
                                            const IntegratorOptions& opt) {
  return cvodes_detail::typed_run<Sys::kDim>(cvodes_detail::run(erase(sys), t0, x0.data(), opt));
}

/// A hybrid run with forward sensitivities: the run of integrate_cvodes (same rules, same
/// result) and dx_dx0 = d x_final / d x0, N x N, through every event by the saltation
/// S+ = dR/dx (S- + f- tau) + dR/dt tau - f+ tau, tau = -(dg/dx S-) / gdot (see the top of
/// lib/src/integrate/cvodes_event_loop.h); where the run ends at a terminal guard, dx_dx0 is the
/// derivative of the event state x-(t*(x0)). sensitivity_ok is false after a grazing event
/// (gdot ~ 0), where the derivative does not exist; the message says where.
template <int N>
struct SensitivityRunResult : HybridRunResult<N> {
  Eigen::Matrix<double, N, N> dx_dx0 = Eigen::Matrix<double, N, N>::Zero();
  bool sensitivity_ok = true;
  std::string sensitivity_message;
};

template <class Sys>
SensitivityRunResult<Sys::kDim> integrate_cvodes_sensitivity(
    const Sys& sys, double t0, const std::array<double, Sys::kDim>& x0,
    const IntegratorOptions& opt, CvodesMethod method = CvodesMethod::Bdf) {
  constexpr int n = Sys::kDim;
  cvodes_detail::SensitivityRun d =
      cvodes_detail::run_sensitivity(erase(sys), t0, x0.data(), opt, method);
  SensitivityRunResult<n> r;
  static_cast<HybridRunResult<n>&>(r) =
      cvodes_detail::typed_run<n>(std::move(static_cast<cvodes_detail::RunResult&>(d)));
  if (d.sensitivity.size() == static_cast<std::size_t>(n) * n)
    r.dx_dx0 = Eigen::Map<const Eigen::Matrix<double, n, n>>(d.sensitivity.data());
  r.sensitivity_ok = d.sensitivity_ok;
  r.sensitivity_message = std::move(d.sensitivity_message);
  return r;
}

}  // namespace swc
