// swc/io/trajectory_io.h — one run of the compass biped (CompassSystem) as two CSV tables.
//
// Trajectory table, one row per recorded sample (HybridRunResult::t, ::x):
//   t,q1,q2,p1,p2,qd1,qd2,H0,Hc,y,tau
//   t [s]; q [rad]; p = M(q) qd [kg m^2/s] (compass::to_canonical); qd [rad/s];
//   H0 = compass::energy [J]; Hc = compass::controlled_energy [J] (Prop. 3.1; constant between
//   exchanges under exact SWC); y = q1 + q2 [rad] (eq. 11); tau = hip torque of the configured
//   controller at that state [N m] (CompassSystem::torque).
//
// Event table, one row per event (HybridRunResult::events):
//   t,guard,q1_minus,q2_minus,p1_minus,p2_minus,q1_plus,q2_plus,p1_plus,p2_plus,Hc_minus,Hc_plus,
//   impulse_n,impulse_t,trailing_foot_vn,liftoff
//   guard = the guard's name ("touchdown", "exchange+", "exchange-", "fall"); "minus"/"plus" =
//   just before / after the reset (equal for terminal events). The last four columns describe the
//   heel-strike impact R1 at x_minus (compass::impact_report): ground impulse along the normal
//   and the tangent [N s], normal velocity of the trailing foot after impact [m/s], and
//   liftoff = 1 when trailing_foot_vn > 0 and impulse_n > 0 (the impact model's assumptions
//   hold), else 0. For ideal resets and terminal events they are nan.
//   Under swc-exact the reset also applies the controller's impulsive projection after R1; the
//   impact columns describe R1 alone.
//
// Both files carry the provenance comments of run_provenance() and are written atomically.
#pragma once

#include <map>
#include <string>

#include "swc/hybrid/compass_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/csv_writer.h"

namespace swc::io {

/// The impact columns of one event (all nan unless it is an R1 impact).
struct ImpactColumns {
  double impulse_n;
  double impulse_t;
  double trailing_foot_vn;
  double liftoff;  ///< 1, 0 or nan
};
ImpactColumns impact_columns(const CompassSystem& sys, const EventRecord<4>& ev);

/// Counts over a run's events.
struct EventCounts {
  long events = 0;
  long resets = 0;   ///< touchdowns / leg exchanges (walking steps)
  long impacts = 0;  ///< resets through R1
  long impacts_without_liftoff = 0;
  std::map<std::string, long> by_kind;
};
EventCounts count_events(const CompassSystem& sys, const HybridRunResult<4>& r);

/// Provenance of a run's files: command line, model, and one comment line each for controller,
/// reset, qbar, gains and the integrator options.
Provenance run_provenance(const CompassSystem& sys, const IntegratorOptions& opt,
                          const std::string& command_line);

void write_trajectory_csv(const std::string& path, const CompassSystem& sys,
                          const HybridRunResult<4>& r, const Provenance& provenance);

void write_events_csv(const std::string& path, const CompassSystem& sys,
                      const HybridRunResult<4>& r, const Provenance& provenance);

}  // namespace swc::io
