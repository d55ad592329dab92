// swc/integrate/cvodes.h — the SUNDIALS CVODES backend: a hybrid run with variable-order BDF.
//
//   CompassSystem sys(config);
//   IntegratorOptions opt;  opt.t_end = 3.0;  opt.rtol = 1e-12;  opt.atol = 1e-14;
//   HybridRunResult<4> r = swc::integrate_cvodes(sys, 0.0, x0, opt);
//
// Flow. Between events dx/dt = f(t, x) is integrated by CVODES with BDF of orders 1..5
// (CV_BDF), Newton iteration with a dense SUNMatrix and the dense direct SUNLinearSolver, and the
// exact Jacobian df/dx from a ceres::Jet pass through the system's rhs. The error test is
// CVODES' weighted RMS norm with the scalar tolerances |e_k| <= rtol |x_k| + atol. Options used:
// rtol, atol, h_initial (first segment only; later segments choose their own first step), h_max,
// h_min (CVODES' minimum step, set to h_min max(1, |t|) at each segment start), max_steps (a
// budget over the whole run), t_end (the CVODES stop time: no step passes it).
//
// Events follow integrate/event_rules.h. Each guard is a CVODES root function with the root
// direction of its GuardSpec (Rising +1, Falling -1, Either 0). CVODES locates a crossing on its
// interpolating polynomial (the Nordsieck history) by the Illinois method to within
//   ttol = 100 U (|t| + |h|),   U = 2.2e-16,
// and reports the end of the final bracket, where the guard has crossed (so g(x_minus) lies on
// the firing side, as rule 1 asks). ttol is below the default event_time_tol = 1e-13 while
// |t| + |h| < 4.5 s; when it is larger, the bracket is narrowed further by bisection on the same
// polynomial until it is event_time_tol wide (or one ulp of t). The event time is thus exact to
// event_time_tol for the computed solution; against the true solution its error is the global
// error of x divided by |dg/dt| (5e-11 after 20 events at rtol = 1e-12 in cvodes_test.cc).
// Inadmissible crossings are skipped and integration goes on. At an accepted event the reset is
// applied and CVODES is re-initialised at the event time (CVodeReInit; the stop/modify/re-init
// pattern of SUNDIALS' cvDisc example), after the segment-start rule (rule 2) has been checked on
// the reset state. Guards reported by CVODES in the same final bracket are simultaneous (rule 3).
//
// Output (IntegratorOptions::output_dt): 0 records x0, every accepted CVODES step and the states
// just before and after every event; > 0 records samples at t0 + k output_dt from the CVODES
// interpolant (CVodeGetDky), the event states, and the final state. Counters: steps = accepted
// steps, rejected_steps = error-test failures + nonlinear-solver failures, rhs_evaluations =
// calls of f (none are spent on the Jacobian, which is exact).
//
// Terminations: ReachedTEnd, the terminal guard's reason (e.g. Fell), StoppedAtLimitSet (rule 5,
// the accumulation detector of zeno_accumulation.h, checked before Zeno), Zeno, MaxEvents (an event
// beyond max_events is not applied), MaxSteps, StepSizeUnderflow (CVODES failed with |h| at h_min
// or warned t + h = t), NonFiniteState (f, g, a reset or x was NaN or infinite; CVODES first
// retries a step whose f is non-finite with a smaller step), SolverFailure (any other CVODES
// failure; the message names the SUNDIALS flag, e.g. CV_CONV_FAILURE, and CVODES' own message).
// CVODES' error printing is redirected into these messages.
//
// @throws swc::InvalidArgument  invalid options, t_end <= t0, 0 < h_max < h_min max(1, |t0|),
//                               or a non-finite t0 or x0.
// @throws swc::InternalError    a failed SUNDIALS set-up call (names the function and the flag).
// Exceptions thrown by the system's functions propagate unchanged.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "swc/hybrid/guard.h"
#include "swc/integrate/erased_system.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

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

/// Rule 4, supplied by the typed caller: told of every accepted event (time, guard), it returns
/// true when the run must end with Termination::Zeno.
using ZenoRule = std::function<bool(double t, int guard)>;

/// The backend proper (lib/src/integrate/cvodes.cc). x0 has sys.dim entries.
RunResult run(const ErasedSystem& sys, double t0, const double* x0, const IntegratorOptions& opt,
              const ZenoRule& zeno);

}  // namespace cvodes_detail

/// A hybrid run of sys from (t0, x0) to opt.t_end with CVODES (see the top of this header).
template <class Sys>
HybridRunResult<Sys::kDim> integrate_cvodes(const Sys& sys, double t0,
                                            const std::array<double, Sys::kDim>& x0,
                                            const IntegratorOptions& opt) {
  constexpr int n = Sys::kDim;
  events::RecentEvents recent;  // rule 4
  const auto zeno = [&recent, &opt](double t, int /*guard*/) {
    recent.push(t);
    return recent.is_zeno(opt);
  };
  cvodes_detail::RunResult d = cvodes_detail::run(erase(sys), t0, x0.data(), opt, zeno);

  const auto to_array = [](const double* p) {
    std::array<double, n> a;
    for (int k = 0; k < n; ++k) a[k] = p[k];
    return a;
  };
  HybridRunResult<n> r;
  r.termination = d.termination;
  r.message = std::move(d.message);
  r.t_final = d.t_final;
  r.x_final = to_array(d.x_final.data());
  r.t = std::move(d.t);
  r.x.reserve(r.t.size());
  for (std::size_t k = 0; k < r.t.size(); ++k) r.x.push_back(to_array(d.x.data() + k * n));
  r.events.reserve(d.events.size());
  for (const auto& e : d.events)
    r.events.push_back({e.t, e.guard, to_array(e.x_minus.data()), to_array(e.x_plus.data())});
  r.steps = d.steps;
  r.rejected_steps = d.rejected_steps;
  r.rhs_evaluations = d.rhs_evaluations;
  r.accumulation_time = d.accumulation_time;
  r.accumulation_ratio = d.accumulation_ratio;
  if (d.accumulation_state.size() == static_cast<std::size_t>(n))
    r.accumulation_state = to_array(d.accumulation_state.data());
  return r;
}

}  // namespace swc
