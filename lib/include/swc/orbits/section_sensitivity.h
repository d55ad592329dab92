// swc/orbits/section_sensitivity.h — Jacobians of event and return maps of any hybrid system by
// CVODES forward sensitivities: the CVODES route to the multipliers of a periodic orbit, next to
// the Jet derivative of orbits/section_map.h (DOP853) and the saltation products of floquet.h.
//
// Any system of the concept of hybrid/hybrid_system.h whose rhs, guards and resets run on
// ceres::Jet<double, N> and ceres::Jet<double, 1> (DifferentiableSystem) is accepted. The flow is
// integrated by the one CVODES event loop of swc (lib/src/integrate/cvodes_event_loop.h; the rules
// at the top of integrate/cvodes.h) together with S = dx/dx0:
//   dS/dt = Df(t, x) S,   S(t0) = S0,
// (CVodeSensInit, CV_STAGGERED, S in the error test with the state's tolerances). At the event of
// guard i at t* the event-time correction gives the derivative of the event state x-(t*(x0)):
//   dx-/dx0 = S - f (dg/dx S) / gdot,   gdot = dg/dx f + dg/dt   (d t*/dx0 = -(dg/dx S) / gdot).
//
// event_jacobian_cvodes(sys, t0, x0, just_fired, opt): from (t0, x0), flows to the first event
// (any guard; the reset is not applied) and returns x-, the event time and dx-/dx0 (N x N). x0 is
// the state of a segment start: just_fired names the guard whose reset produced it (rule 2 of
// integrate/event_rules.h excludes it), or -1.
//
// section_jacobian_cvodes(sys, x, guard, k, opt): the return map of `guard` taken k times, with x
// on the guard BEFORE its reset, exactly as orbits/section_map.h's section_map takes it: k times
// x+ = R(t, x), flow to the next event, which must be of `guard` (OtherGuard otherwise, Terminal
// for a terminal guard). Returns the state just before the k-th reset, the total flow time and
//   dP^k/dx = E_k DR_k ... E_1 DR_1,   E_j = dx-/dx+ of flow j,  DR_j = dR/dx at the j-th reset,
// the same map as section_map with T = ceres::Jet (autonomous systems: the resets' time argument
// is held, as there). Its eigenvalues are the orbit's multipliers on the section (one of them 0:
// the image lies on the guard).
//
// Budgets and tolerances per flow (one event each): t_max, max_steps (accepted + rejected steps),
// h_min (relative to max(1, |t|)), event_time_tol; rtol/atol bound the local error of x and S, so
// the Jacobian is tolerance-limited (about 1e-10 at rtol = atol = 1e-12 on the rimless wheel and
// the wall oscillator, 1e-8 on the compass; tests/orbits/section_sensitivity_test.cc), unlike the
// Jet route whose derivative is exact for its computed map.
//
//   RimlessWheel sys(RimlessWheelParams{});
//   auto r = section_jacobian_cvodes(sys, sys.fixed_point(), 0, 1, SensitivityOptions{});
//   if (r.ok()) use(r.jacobian);     // eigenvalues {cos^2(2 alpha), 0}
//
// @throws swc::InvalidArgument  invalid options, k < 1, a guard that is not a reset guard, a
//                               non-finite x.
// @throws swc::InternalError    a failed SUNDIALS call (names the function and the flag).
// Failures of the integration (no event before t_max, budgets, a grazing event, ...) are statuses.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "swc/integrate/cvodes.h"
#include "swc/integrate/erased_system.h"

namespace swc::orbits {

struct SensitivityOptions {
  double rtol = 1e-12;            ///< CVODES relative tolerance on x and S, 0 < rtol < 1
  double atol = 1e-12;            ///< absolute tolerance on x and S, > 0
  double t_max = 20.0;            ///< longest flow time to one event [s], > 0
  long max_steps = 500000;        ///< accepted + rejected CVODES steps per flow, > 0
  double h_min = 1e-14;           ///< smallest step relative to max(1, |t|), 0 < h_min < 1e-3
  double event_time_tol = 1e-14;  ///< crossing bracket width [s], 0 < event_time_tol < 1e-3
  CvodesMethod method = CvodesMethod::Adams;
  std::string invalid_reason() const;  ///< empty when valid, else names the option and its bound
  void validate() const;               ///< throws swc::InvalidArgument
};

enum class SensitivityStatus {
  Ok,                 ///< the event (k events of `guard`) reached
  Terminal,           ///< a terminal guard fired first
  OtherGuard,         ///< another reset guard fired first (section_jacobian_cvodes)
  EventAtStart,       ///< a guard fires at a segment start (rule 2)
  NoEvent,            ///< t_max passed without an event
  MaxSteps,           ///< the step budget was used up
  StepSizeUnderflow,  ///< the step size fell to h_min
  NonFinite,          ///< a state, derivative or reset was not finite
  Grazing,            ///< an event with gdot ~ 0: the derivative does not exist there
  SolverFailure,      ///< any other CVODES failure (the message names the flag)
};
/// "ok", "terminal", "other_guard", "event_at_start", "no_event", "max_steps",
/// "step_size_underflow", "non_finite", "grazing", "solver_failure".
const char* to_string(SensitivityStatus s);

template <int N>
struct EventJacobianResult {
  SensitivityStatus status = SensitivityStatus::Ok;
  std::string message;        ///< empty when ok
  int guard = -1;             ///< the guard of the last event reached, -1 if none
  std::array<double, N> x{};  ///< state just before the (k-th) event; the last state on failure
  double t = 0.0;             ///< time of that event (absolute) [s]
  double period = 0.0;        ///< total flow time [s]
  Eigen::Matrix<double, N, N> jacobian = Eigen::Matrix<double, N, N>::Zero();  ///< when ok()
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0, sens_rhs_evaluations = 0;
  int skipped_crossings = 0;  ///< inadmissible crossings skipped on the way
  bool ok() const { return status == SensitivityStatus::Ok; }
};

namespace sensitivity_detail {

/// EventJacobianResult with the runtime dimension n (jacobian n x n column-major).
struct Erased {
  SensitivityStatus status = SensitivityStatus::Ok;
  std::string message;
  int guard = -1;
  std::vector<double> x, jacobian;
  double t = 0.0, period = 0.0;
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0, sens_rhs_evaluations = 0;
  int skipped_crossings = 0;
};

/// The erased entry points (lib/src/orbits/section_sensitivity.cc). s0 may be null (identity).
Erased event_jacobian(const ErasedSystem& sys, double t0, const double* x0, int just_fired,
                      const double* s0, const SensitivityOptions& opt);
Erased section_jacobian(const ErasedSystem& sys, const double* x, int guard, int k,
                        const SensitivityOptions& opt);

template <int N>
EventJacobianResult<N> typed(Erased&& e) {
  EventJacobianResult<N> r;
  r.status = e.status;
  r.message = std::move(e.message);
  r.guard = e.guard;
  for (int k = 0; k < N && k < static_cast<int>(e.x.size()); ++k) r.x[k] = e.x[k];
  r.t = e.t;
  r.period = e.period;
  if (e.jacobian.size() == static_cast<std::size_t>(N) * N)
    r.jacobian = Eigen::Map<const Eigen::Matrix<double, N, N>>(e.jacobian.data());
  r.steps = e.steps;
  r.rejected_steps = e.rejected_steps;
  r.rhs_evaluations = e.rhs_evaluations;
  r.sens_rhs_evaluations = e.sens_rhs_evaluations;
  r.skipped_crossings = e.skipped_crossings;
  return r;
}

}  // namespace sensitivity_detail

/// The first event from (t0, x0) and dx-/dx0 (see the top of this header).
template <class Sys>
EventJacobianResult<Sys::kDim> event_jacobian_cvodes(const Sys& sys, double t0,
                                                     const std::array<double, Sys::kDim>& x0,
                                                     int just_fired,
                                                     const SensitivityOptions& opt) {
  return sensitivity_detail::typed<Sys::kDim>(
      sensitivity_detail::event_jacobian(erase(sys), t0, x0.data(), just_fired, nullptr, opt));
}

/// The k-fold return map of `guard` and its Jacobian (see the top of this header).
template <class Sys>
EventJacobianResult<Sys::kDim> section_jacobian_cvodes(const Sys& sys,
                                                       const std::array<double, Sys::kDim>& x,
                                                       int guard, int k,
                                                       const SensitivityOptions& opt) {
  return sensitivity_detail::typed<Sys::kDim>(
      sensitivity_detail::section_jacobian(erase(sys), x.data(), guard, k, opt));
}

}  // namespace swc::orbits
