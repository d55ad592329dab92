// swc/registry/five_link_swc_run.h — one run of the speed-controlled five-link SWC robot
// (hybrid/five_link_swc_system.h; in front of a wall, hybrid/five_link_swc_wall_system.h) as an
// io::RunRecord, for the one writer set of io/run_record.h, and its one-line report. What
// `swc simulate --controller swc-exact|swc-pd` and `swc scenario` write.
//
// Trajectory CSV, one row per recorded sample:
//   t,x,xdot,xdot_d,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,v,q5d,w5d,I,rho1,rho2,tau1,tau2,E,fn,ft,
//   y_max,Hz
//   x, xdot: the centre of mass, world horizontal [m, m/s], x absolute: the stance foot's world
//   position accumulated over the exchanges (it starts at 0; each exchange moves it to the old
//   swing foot) plus the CoM's offset from it; xdot_d the command [m/s]; q, qd the state; v, q5d,
//   w5d, I the controller states; rho1, rho2 [N], tau1, tau2 [N m] the controller's inputs;
//   E = five_link::energy [J] (V_g from the stance foot's height); fn, ft the stance-foot ground
//   reaction under those inputs [N]; y_max = max_i |y_i| of the output (18); Hz the reduced energy
//   [kg^2 m^4/s^2]. At an exchange both the state before and after are recorded, at the same t.
//   With the wall: fn, ft the ground reaction with the wall force; x the CoM from the state's
//   stance-foot x; then stance_x (the stance foot's world x [m]), wall_force (the wall's push on
//   the robot, >= 0, along -x [N]) and wall (1 while the wall stands, 0 after its removal).
//   (io::RunRecord: x, xdot, xdot_d are trajectory_leading_columns, the state columns are the
//   first 14 components, s and X left out.)
//
// Events CSV, one row per event, no state columns (io::EventStates::None):
//   t,guard,step_time,step_length,mean_step_speed,v,xdot_d,q5d,rho_hat,push_impulse_n,
//   push_impulse_t,push_in_friction_cone,impulse_n,impulse_t,impact_in_friction_cone,
//   trailing_foot_vn,swing_foot_height,E_minus,E_plus,Hz_minus,Hz_plus,x_foot
//   step_time = s at x- [s]; step_length = the swing foot's horizontal offset at x- [m] (the
//   stance foot's displacement); mean_step_speed = X / s (the CoM's displacement over the step
//   over its duration) [m/s]; rho_hat the push-off [N s] and its ground impulse (n, t) [N s] with
//   the cone check (1/0; nan without a push); impulse_n, impulse_t the heel strike's foot impulse
//   [N s]; x_foot the new stance foot's world x [m]. Terminal events ("fall", "torso_fall",
//   "lift_off", "slip") and the wall's ("wall_contact", "wall_removed") have nan in the exchange
//   columns; with the wall x_foot is the state's.
//
// Summary JSON (io::SummaryLayout::Flat, keys in name order): command, kind "five_link_swc",
// termination, message, t_final, x_final, exchanges, pushes_outside_friction_cone,
// impacts_outside_friction_cone, mean_step_speed_last5 (the mean step speed of the last five
// exchanges, null without one), x_foot_final, and at stopped_at_L+ accumulation_time and
// accumulation_state. With the wall also mu, wall_x, t_remove, wall_impact_t (the first contact),
// wall_remove_t, wall_contacts and "wall": {x, t_remove, stiffness, damping, hold_force} (null
// where there is none).
//
// Provenance (after the model): "controller: ...", "speed control: ...", "integrator: ..." and
// with the wall "wall: ...".
//
//   const registry::FiveLinkSwcRun run = registry::simulate_five_link_swc(sys, x0, opt);
//   io::write_run_trajectory_csv("traj.csv", run.record, command_line);
//   fmt::print(stderr, "{}\n", registry::five_link_swc_report(run, "swc simulate", {"traj.csv"}));
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "swc/hybrid/five_link_swc_system.h"
#include "swc/hybrid/five_link_swc_wall_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/run_record.h"

namespace swc::registry {

/// What a run's exchanges say, for the summary and the report line.
struct FiveLinkSwcTally {
  long exchanges = 0;
  long push_outside = 0;    ///< pushes (rho_hat > 0) whose ground impulse leaves the cone
  long impact_outside = 0;  ///< heel strikes whose foot impulse leaves the cone
  /// The mean step speed of the last (up to) 5 exchanges [m/s]; nan without an exchange.
  double last_speed = std::numeric_limits<double>::quiet_NaN();
};

/// One run as it is written (record) and reported (the rest).
struct FiveLinkSwcRun {
  io::RunRecord record;
  FiveLinkSwcTally tally;
  /// The robot's terminal guard that ended the run ("fall", "torso_fall", "lift_off", "slip"),
  /// else empty.
  std::string terminal_guard;
  /// The wall's first contact and its removal [s]; nan when there is none (or no wall).
  double wall_impact_t = std::numeric_limits<double>::quiet_NaN();
  double wall_remove_t = std::numeric_limits<double>::quiet_NaN();
};

/// The closed loop's state from the 10 mechanical ones q1..qd5 (what `swc simulate --x0` and the
/// walking scenarios start from): v = the CoM's horizontal velocity, q5d = q5 with torso control,
/// else q5d_fixed; w5d = I = s = X = 0.
FiveLinkSwcSystem::State<double> five_link_swc_state(const FiveLinkSwcSystem& sys,
                                                     const five_link::State10<double>& x10);

/// The provenance lines after the model: the controller, the speed control and the integrator
/// options (and the wall).
std::vector<std::string> five_link_swc_provenance(const FiveLinkSwcSystem& sys,
                                                  const IntegratorOptions& opt);
std::vector<std::string> five_link_swc_wall_provenance(const FiveLinkSwcWallSystem& sys,
                                                       const IntegratorOptions& opt);

/// Integrates the closed loop from x0 over `opt` (record_events is set; the trajectory is
/// recorded when opt.record_trajectory) and records the run. x0 is the caller's to validate
/// (require_initial_state).
FiveLinkSwcRun simulate_five_link_swc(const FiveLinkSwcSystem& sys,
                                      const FiveLinkSwcSystem::State<double>& x0,
                                      IntegratorOptions opt);
FiveLinkSwcRun simulate_five_link_swc_wall(const FiveLinkSwcWallSystem& sys,
                                           const FiveLinkSwcWallSystem::State<double>& x0,
                                           IntegratorOptions opt);

/// The record of a finished run from x0 at t = 0 with `opt` (what the simulate_* calls return).
/// @throws std::logic_error for an event whose guard index is out of range.
FiveLinkSwcRun five_link_swc_run(const FiveLinkSwcSystem& sys, const HybridRunResult<16>& r,
                                 const FiveLinkSwcSystem::State<double>& x0,
                                 const IntegratorOptions& opt);
FiveLinkSwcRun five_link_swc_wall_run(const FiveLinkSwcWallSystem& sys,
                                      const HybridRunResult<18>& r,
                                      const FiveLinkSwcWallSystem::State<double>& x0,
                                      const IntegratorOptions& opt);

/// The one-line report: "<tool>: <termination> at t=<t_final> after <n> exchanges (<steps>
/// steps)", then " (guard '<terminal guard>')", "; wall met at t=<T>", ", removed at t=<T>",
/// "; mean step speed <v> m/s", "; <n> pushes outside the friction cone", "; <n> heel strikes
/// outside the friction cone", ": <message>" for a numerical failure and "; wrote <files>",
/// each where it applies.
std::string five_link_swc_report(const FiveLinkSwcRun& run, const std::string& tool,
                                 const std::vector<std::string>& written);

}  // namespace swc::registry
