// swc/orbits/section_map.h — the section (Poincaré) map of a guard of any hybrid system, on any
// scalar type (double or ceres::Jet), with the derivative through the event time.
//
// Hybrid-system concept: hybrid/compass_system.h (kDim, kMaxGuards, num_guards, guard, rhs,
// guards, admissible, reset; rhs, guards and reset templated on the scalar). Autonomous systems
// only (rhs, guards and resets may take t but must not depend on it).
//
// flow_to_event(sys, t0, x0, just_fired, opt): the flow of sys from (t0, x0) to its first event,
// by the one event driver of every swc run (integrate/hybrid_lane.h, HybridLane with
// stop_at_first_event and refine_event_time) on the scalar T, with the event rules of
// integrate/event_rules.h and their segment-start sides (integrate/event_search.h, StartSides):
//   * segment start: a guard on its surface (|g| <= kOnGuardTol) counts as being on the side its
//     rate points to until it leaves the surface; `just_fired` (the guard whose reset produced x0)
//     is excluded from rule 2; any other admissible guard on its surface moving in its firing
//     direction fires at once, as does an admissible constraint guard strictly beyond zero (status
//     EventAtStart);
//   * crossings are sampled at kGuardSubintervals points of each step's dense output, located by
//     false position on the value part to event_time_tol, skipped when inadmissible; the earliest
//     wins (terminal on ties); the last step is clipped at t0 + t_max (no event after it: status
//     NoEvent); h_min and max_steps (accepted + rejected) as in every integrator.
// The event time is refined by one Newton step in T arithmetic (HybridLane::refine_event),
//   theta* = theta_r - g(x(theta_r)) / (dg/dtheta)|value,   x_minus = x(theta*),
// checked (rate finite and nonzero, theta* inside the located bracket: status EventTimeFailure
// otherwise), so for T = Jet the derivative is d(x_minus)/d(x0) including dt*/dx0 (first order
// exact). `time_shift` is the derivative part of t0 (the previous event time's, for a Jet), so
// time-dependent systems get the derivative of their start time too.
//
// section_map(sys, x, guard, k, opt): x on guard `guard` BEFORE its reset. Applies the reset,
// flows to the next firing, and repeats k times; every firing must be of `guard` (status
// OtherGuard otherwise, Terminal for a terminal guard). Returns the state just before the k-th
// reset and the total flow time.
//
// chart_map(sys, chart, y, guard, k, opt, &y_out): the same map in the coordinates of a chart
// (orbits/chart.h), P_C(y) = C.to_chart(sys, P(C.to_state(sys, y))); the status and flow time
// are section_map's, y_out (written when ok) is in the chart's coordinates. The compass's stride
// map of canonical z (eq. 10 and its compositions with R and R1) is chart_map with
// CompassCanonicalChart on CompassSystem's touchdown guard (hybrid/compass_charts.h).
//
//   SectionResult<double, 4> r = section_map(sys, x, 0, 1, MapOptions{});
//   // with T = ceres::Jet<double, 4>, xj[k] = Jet(x[k], k): r.x[i].v[j] = dP_i / dx_j
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/orbits/map_options.h"

namespace swc::orbits {

enum class SectionStatus {
  Ok,                ///< the requested guard fired (k times)
  Terminal,          ///< a terminal guard fired first (e.g. "fall")
  OtherGuard,        ///< a different reset guard fired first
  EventAtStart,      ///< a guard other than the one just reset fires at the segment start
  NoEvent,           ///< t_max passed without an event
  StepFailure,       ///< non-finite state, step-size underflow or max_steps
  EventTimeFailure,  ///< the event-time refinement failed (grazing, non-finite)
};
/// "ok", "terminal", "other_guard", "event_at_start", "no_event", "step_failure",
/// "event_time_failure".
inline const char* to_string(SectionStatus s) {
  switch (s) {
    case SectionStatus::Ok: return "ok";
    case SectionStatus::Terminal: return "terminal";
    case SectionStatus::OtherGuard: return "other_guard";
    case SectionStatus::EventAtStart: return "event_at_start";
    case SectionStatus::NoEvent: return "no_event";
    case SectionStatus::StepFailure: return "step_failure";
    case SectionStatus::EventTimeFailure: return "event_time_failure";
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

/// The options of the one event driver for a flow of at most opt.t_max from t0 (nothing recorded,
/// no Zeno rules: a first-event flow applies no reset).
inline IntegratorOptions event_flow_options(const MapOptions& opt, double t0) {
  IntegratorOptions io;
  io.t_end = t0 + opt.t_max;
  io.rtol = opt.rtol;
  io.atol = opt.atol;
  io.h_min = opt.h_min;
  io.max_steps = opt.max_steps;
  io.event_time_tol = opt.event_time_tol;
  io.accumulation_events = 0;
  io.record_trajectory = false;
  io.record_events = false;
  return io;
}

/// See the top of this header.
template <class T, HybridSystem Sys>
EventFlowResult<T, Sys::kDim> flow_to_event(const Sys& sys, double t0,
                                            const std::array<T, Sys::kDim>& x0,
                                            std::optional<int> just_fired, const MapOptions& opt,
                                            const T& time_shift = T(0.0)) {
  opt.validate();
  require_finite("t0", t0);
  if (just_fired)
    require(*just_fired >= 0 && *just_fired < sys.num_guards(), "just_fired", *just_fired,
            "a guard index of the system");
  const IntegratorOptions io = event_flow_options(opt, t0);
  dop853::LaneControl<T> ctl;
  ctl.stop_at_first_event = true;
  ctl.refine_event_time = true;
  ctl.just_fired = just_fired;
  ctl.time_shift = time_shift;
  EventFlowResult<T, Sys::kDim> res;
  if (!dop853::all_finite(x0)) {
    res.status = SectionStatus::StepFailure;
    res.message = "flow_to_event: the initial state is not finite at t = " + format_double(t0);
    res.x = x0;
    res.t = T(t0) + time_shift;
    return res;
  }
  dop853::HybridLane<Sys, T> lane(sys, io, t0, x0, ctl);
  dop853::run_lane(lane, sys, io);
  const HybridRunResult<Sys::kDim> r = lane.take_result();
  res.steps = r.steps;
  res.rejected = r.rejected_steps;
  if (const auto& ev = lane.first_event()) {
    res.guard = ev->guard;
    res.x = ev->x;
    res.t = ev->t;
    const GuardSpec& spec = sys.guard(ev->guard);
    if (ev->at_start) {
      res.status = SectionStatus::EventAtStart;
      res.message = "flow_to_event: guard " + spec.name +
                    " fires at the segment start t = " + format_double(r.t_final);
    } else if (spec.action == GuardAction::Terminate) {
      res.status = SectionStatus::Terminal;
      res.message = "flow_to_event: terminal guard " + spec.name +
                    " fired at t = " + format_double(r.t_final);
    }
    return res;
  }
  res.x = lane.final_state();
  res.t = T(r.t_final) + time_shift;
  res.status = r.termination == Termination::ReachedTEnd        ? SectionStatus::NoEvent
               : r.termination == Termination::EventTimeFailure ? SectionStatus::EventTimeFailure
                                                                : SectionStatus::StepFailure;
  res.message = "flow_to_event: " +
                std::string(r.termination == Termination::ReachedTEnd
                                ? "no event before t_max = " + format_double(opt.t_max) + " s"
                                : r.message);
  return res;
}

/// See the top of this header. k >= 1; guard must be a reset guard of sys.
template <class T, HybridSystem Sys>
SectionResult<T, Sys::kDim> section_map(const Sys& sys, const std::array<T, Sys::kDim>& x,
                                        int guard, int k, const MapOptions& opt) {
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 events");
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  SectionResult<T, Sys::kDim> out;
  std::array<T, Sys::kDim> xc = x;
  T t_event = T(0.0);  // the time of the last event (with its derivative, for a Jet)
  for (int i = 0; i < k; ++i) {
    const double t = value_of(t_event);
    const std::array<T, Sys::kDim> xp = sys.reset(guard, t_event, xc);
    const auto ev = flow_to_event(sys, t, xp, std::optional<int>(guard), opt, t_event - T(t));
    out.steps += ev.steps;
    out.period = out.period + (ev.t - t_event);
    t_event = ev.t;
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

/// See the top of this header.
template <class T, HybridSystem Sys, class Chart>
SectionResult<T, Sys::kDim> chart_map(const Sys& sys, const Chart& chart,
                                      const std::array<T, Chart::kDim>& y, int guard, int k,
                                      const MapOptions& opt, std::array<T, Chart::kDim>* y_out) {
  auto s = section_map(sys, chart.to_state(sys, y), guard, k, opt);
  if (s.ok()) *y_out = chart.to_chart(sys, s.x);
  return s;
}

}  // namespace swc::orbits
