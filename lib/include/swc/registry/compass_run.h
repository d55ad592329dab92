// swc/registry/compass_run.h — the compass biped's runs behind the registry (registry/registry.h,
// lib/src/registry/kinds/compass.cc): the closed loop of a request, one run as an io::RunRecord
// for the one writer set of io/run_record.h, and the batch tools of `swc batch`. What
// `swc simulate` and `swc batch` write for a model of kind compass.
//
// The state is x = (q1, q2, qd1, qd2) (velocity form); the canonical form z = (q1, q2, p1, p2),
// p = M(q) qd [kg m^2/s] (compass::to_canonical), is the second chart (--z0).
//
// Trajectory CSV, one row per recorded sample:
//   t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau
//   t [s]; q [rad]; p [kg m^2/s]; qd [rad/s]; H0 = compass::energy [J]; Hc =
//   compass::controlled_energy [J] (Prop. 3.1; constant between exchanges under exact SWC);
//   y = q1 + q2 [rad] (eq. 11); tau = the hip torque of the loop's controller at that state [N m]
//   (CompassSystem::torque). (io::RunRecord: q1, q2, p1, p2 are trajectory_leading_columns, the
//   state columns qd1, qd2, then the hook columns.)
//
// Events CSV, one row per event, no state columns (io::EventStates::None):
//   t,guard,q1_minus,q2_minus,p1_minus,p2_minus,q1_plus,q2_plus,p1_plus,p2_plus,Hc_minus,Hc_plus,
//   impulse_n,impulse_t,trailing_foot_vn,liftoff
//   guard = the guard's name ("touchdown", "exchange+", "exchange-", "fall"); minus / plus = just
//   before / after the reset, in canonical form (equal for terminal events). The last four
//   columns describe the heel-strike impact R1 at x_minus (compass::impact_report): the ground
//   impulse along the normal and the tangent [N s], the normal velocity of the trailing foot after
//   the impact [m/s], and liftoff = 1 when trailing_foot_vn > 0 and impulse_n > 0 (the impact
//   model's assumptions hold), else 0; nan for ideal resets and terminal events. Under swc-exact
//   the reset also applies the controller's impulsive projection after R1; the impact columns
//   describe R1 alone.
//
// Summary JSON (io::SummaryLayout::Entries):
//   {"swc_version", "command", "termination", "physical", "message", "t0", "t_final",
//    "x_final": [q1, q2, qd1, qd2], "z_final": [q1, q2, p1, p2], "x0", "z0",
//    "accumulation": {"time", "ratio", "state", "Hc"}  (null unless stopped_at_L+),
//    "counts": {"steps", "rejected_steps", "rhs_evaluations", "samples", "events", "resets",
//               "impacts", "impacts_without_liftoff", "events_by_guard": {"exchange+": 9, ...}},
//    "model": {"m1", "m2", "L", "b", "g", "slope"},
//    "controller", "reset", "qbar", "kp", "kd",
//    "integrator": {"backend", "t_end", "rtol", "atol", "h_initial", "h_max", "h_min",
//                   "max_steps", "max_events", "event_time_tol", "zeno_events", "zeno_window",
//                   "output_dt"},
//    "outputs": {"trajectory": "out.csv", ...}}
//   Numbers round-trip; a non-finite number is null.
//
// Provenance (after the model): "controller: ...", "reset: ...", "qbar: ... rad",
// "kp: ... N m/rad, kd: ... N m s/rad", "integrator: dop853, rtol ..., atol ..., t_end ... s,
// output_dt ... s". Report clauses: "k of n impacts without lift-off" and, at stopped_at_L+,
// "accumulation at t_inf=... (interval ratio ...), x_inf=(...)".
//
//   const CompassSystem sys(registry::compass_loop(P, request.loop));
//   const auto r = swc::integrate(sys, 0.0, x0, opt);
//   io::write_run_events_csv("events.csv", registry::compass_run_record(sys, r, x0, opt), cmd);
#pragma once

#include <map>
#include <string>
#include <vector>

#include "swc/hybrid/compass_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/run_record.h"
#include "swc/registry/registry.h"
#include "swc/registry/run_request.h"

namespace swc::registry {

/// The closed loop of `loop` on the model P, validated: 0 < qbar < pi/2 and finite gains even
/// when controller "none" ignores them (they are recorded), then CompassSystemConfig::validate.
/// Throws swc::InvalidArgument naming the parameter.
CompassSystemConfig compass_loop(const CompassParams& P, const LoopRequest& loop);

/// The start in velocity form: start.values as given (StateChart::State) or converted from the
/// canonical form (compass::to_velocity); refused beyond a guard of sys (require_initial_state,
/// naming start.what, "(as q1,q2,qd1,qd2)" added for a canonical start).
State4<double> compass_start(const CompassSystem& sys, const InitialState& start);

/// The impact columns of one event: all nan unless it is an R1 impact.
struct CompassImpactColumns {
  double impulse_n;
  double impulse_t;
  double trailing_foot_vn;
  double liftoff;  ///< 1, 0 or nan
};
CompassImpactColumns compass_impact_columns(const CompassSystem& sys, const EventRecord<4>& ev);

/// Counts over a run's events.
struct CompassEventCounts {
  long events = 0;
  long resets = 0;   ///< touchdowns / leg exchanges (walking steps)
  long impacts = 0;  ///< resets through R1
  long impacts_without_liftoff = 0;
  std::map<std::string, long> by_kind;  ///< per guard name
};
CompassEventCounts count_compass_events(const CompassSystem& sys, const HybridRunResult<4>& r);

/// The provenance lines after the model (see the top of this header).
std::vector<std::string> compass_provenance(const CompassSystem& sys, const IntegratorOptions& o);

/// The run r of sys from x0 (velocity form) under options o as it is written and reported (see
/// the top of this header).
io::RunRecord compass_run_record(const CompassSystem& sys, const HybridRunResult<4>& r,
                                 const State4<double>& x0, const IntegratorOptions& o);

/// Kind::simulate of the compass: the request's loop from its start.
io::RunRecord compass_simulate(const io::ModelSpec& spec, const RunRequest& request);

/// The compass's `swc batch` (--x0-csv or --grid with --manifold; the table index, termination,
/// t_final, q1, q2, qd1, qd2, events, steps, H0, Hc, the energies of the final state).
BatchTools compass_batch_tools();

}  // namespace swc::registry
