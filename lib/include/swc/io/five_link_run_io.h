// swc/io/five_link_run_io.h — the columns of one run of the passive five-link robot
// (hybrid/five_link_system.h), the kind's hooks into the one writer set of io/run_record.h (the
// five-link registration, lib/src/registry/kinds/five_link.cc, fills the RunRecord):
// Trajectory table, one row per recorded sample (HybridRunResult::t, ::x):
//   t,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,E,fn,ft
//   t [s]; q1, q2, q5 [rad]; q3, q4 [m]; qd [rad/s, m/s] (state order of models/five_link.h);
//   E = five_link::energy = T + V_g + V_s [J], V_g measured from the stance foot's height (on a
//   slope the datum moves down with each heel strike, so E jumps there by more than the impact's
//   kinetic-energy loss); fn, ft = five_link::ground_reaction on the stance foot with u = 0 [N]:
//   fn along the ground normal (> 0 pushes the robot up), ft along the ground (+x downhill).
//   At an event both the state before and after the reset are recorded, at the same t.
//
// Event table, one row per event (HybridRunResult::events):
//   t,guard,q1_minus,...,qd5_minus,q1_plus,...,qd5_plus,E_minus,E_plus,impulse_n,impulse_t,
//   lock_impulse_q3,lock_impulse_q4,in_friction_cone,trailing_foot_vn,liftoff,kinetic_energy_loss
//   guard = "heel_strike", "fall" or "torso_fall"; x_minus just before, x_plus just after the
//   reset (the heel strike's x_plus is relabelled: the new stance leg is the old swing leg;
//   terminal events have x_plus = x_minus). The impact columns describe five_link::impact at
//   x_minus (models/five_link_impact.h): the ground impulse on the striking foot along the normal
//   and the tangent [N s]; the generalised impulses that lock the leg lengths q3, q4 [N s];
//   in_friction_cone = 1 if impulse_n > 0 and |impulse_t| <= mu impulse_n, else 0;
//   trailing_foot_vn = the old stance foot's normal velocity after the impact [m/s]; liftoff = 1
//   if trailing_foot_vn > 0, else 0; kinetic_energy_loss = T- - T+ >= 0 [J]. For terminal
//   events the impact columns are nan.
//
// Summary JSON: io::system_run_summary_json (io/system_run_io.h, kind "five_link", state_names
// q1..qd5) with, in "counts", "heel_strikes", "impacts_outside_friction_cone" and
// "impacts_without_liftoff", and the energies "E0" (at x0) and "E_final" (at x_final) [J].
//
// Every file carries the provenance comments (command line, "# model: {...}", the controller and
// integrator lines of five_link_provenance) and is written atomically.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/csv_writer.h"

namespace swc::io {

/// "q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3", "qd4", "qd5".
const std::vector<std::string>& five_link_state_names();

/// The impact columns of one event (all nan unless it is a heel strike).
struct FiveLinkImpactColumns {
  double impulse_n, impulse_t;              ///< [N s]
  double lock_impulse_q3, lock_impulse_q4;  ///< [N s]
  double in_friction_cone;                  ///< 1, 0 or nan
  double trailing_foot_vn;                  ///< [m/s]
  double liftoff;                           ///< 1, 0 or nan
  double kinetic_energy_loss;               ///< [J]
};
FiveLinkImpactColumns five_link_impact_columns(const FiveLinkSystem& sys,
                                               const EventRecord<10>& ev);

/// Counts over a run's events.
struct FiveLinkEventCounts {
  long events = 0;
  long heel_strikes = 0;
  long outside_friction_cone = 0;  ///< heel strikes whose foot impulse is outside the cone
  long without_liftoff = 0;        ///< heel strikes after which the trailing foot does not lift
};
FiveLinkEventCounts count_five_link_events(const FiveLinkSystem& sys, const HybridRunResult<10>& r);

/// Provenance: the command line, the model and one line for the integrator options.
Provenance five_link_provenance(const FiveLinkSystem& sys, const IntegratorOptions& opt,
                                const std::string& command_line);

}  // namespace swc::io
