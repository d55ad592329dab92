// swc/registry/run_request.h — what a front end asks of a kind's run (registry/registry.h:
// Kind::simulate, BatchTools): the closed loop in effect and its parameters, the initial state
// and the chart it is given in, and the integrator options.
//
// The request carries every loop parameter the shared option sets have (--controller, --reset,
// --qbar, --kp, --kd); a kind reads those it takes and refuses the others through its
// registration's refusals, before the request is made (registry::refuse_options). The passive
// robot is controller "none".
//
//   registry::RunRequest req;
//   req.loop.controller = "swc-pd";  // one of the kind's --controller values for the command
//   req.loop.qbar = 0.2;
//   req.start = {{0.2, -0.2, 1.2, -0.2}, registry::StateChart::Canonical, "--z0"};
//   req.options.t_end = 5.0;
//   req.options.record_events = true;
//   const io::RunRecord rec = kind.simulate(spec, req);
#pragma once

#include <string>
#include <vector>

#include "swc/integrate/hybrid_run.h"

namespace swc::registry {

/// The reset at the leg exchange of a closed loop that has one (--reset; the compass's).
enum class LoopReset {
  Ideal,   ///< the mirror R of eq. (9)
  Impact,  ///< the heel strike R1 of eq. (16)
};
/// "ideal", "impact" (the --reset values).
inline const char* to_string(LoopReset r) {
  return r == LoopReset::Ideal ? "ideal" : "impact";
}

/// The closed loop of a run, as given.
struct LoopRequest {
  /// The --controller in effect: one of the kind's values for the command (CommandEntry), "none"
  /// the passive robot, "swc-exact" and "swc-pd" symmetric walking control.
  std::string controller = "none";
  LoopReset reset = LoopReset::Impact;
  double qbar = 0.3;  ///< SWC's switching angle [rad], 0 < qbar < pi/2
  double kp = 400.0;  ///< proportional gain [N m/rad]
  double kd = 40.0;   ///< derivative gain [N m s/rad]
};

/// The coordinates an initial state is given in.
enum class StateChart {
  State,      ///< the kind's state names (Kind::state_names; --x0)
  Canonical,  ///< the kind's canonical coordinates (Kind::canonical_names; --z0)
};

/// An initial state, as given.
struct InitialState {
  std::vector<double> values;  ///< in the order of the chart's names
  StateChart chart = StateChart::State;
  /// What the messages call it, e.g. "--x0"; a kind converting from another chart says so
  /// ("--z0 (as q1,q2,qd1,qd2)").
  std::string what = "--x0";
};

/// One run: `swc simulate`'s request of Kind::simulate.
struct RunRequest {
  LoopRequest loop;
  InitialState start;
  /// The integrator options, validated by the caller: t_end, tolerances, budgets, output_dt (the
  /// sample interval: 0 = every accepted step) and what is recorded (record_trajectory,
  /// record_events).
  IntegratorOptions options;
};

}  // namespace swc::registry
