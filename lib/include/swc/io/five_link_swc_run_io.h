// swc/io/five_link_swc_run_io.h — the output files of one run of the speed-controlled five-link
// SWC robot (hybrid/five_link_swc_system.h): trajectory CSV and events CSV (one row per
// exchange), and the per-step table both are made from.
//
// Trajectory table, one row per recorded sample:
//   t,x,xdot,xdot_d,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,v,q5d,w5d,I,rho1,rho2,tau1,tau2,E,fn,ft,
//   y_max,Hz
//   x, xdot: the centre of mass, world horizontal [m, m/s], x absolute: the stance foot's world
//   position accumulated over the exchanges (it starts at 0; each exchange moves it to the old
//   swing foot) plus the CoM's offset from it; xdot_d the command [m/s]; q, qd the state; v, q5d,
//   w5d, I the controller states; rho1, rho2 [N], tau1, tau2 [N m] the controller's inputs;
//   E = five_link::energy [J] (V_g from the stance foot's height); fn, ft the stance-foot ground
//   reaction under those inputs [N]; y_max = max_i |y_i| of the output (18); Hz the reduced energy
//   [kg^2 m^4/s^2]. At an exchange both the state before and after are recorded, at the same t.
//
// Event table, one row per event:
//   t,guard,step_time,step_length,mean_step_speed,v,xdot_d,q5d,rho_hat,push_impulse_n,
//   push_impulse_t,push_in_friction_cone,impulse_n,impulse_t,impact_in_friction_cone,
//   trailing_foot_vn,swing_foot_height,E_minus,E_plus,Hz_minus,Hz_plus,x_foot
//   step_time = s at x- [s]; step_length = the swing foot's horizontal offset at x- [m] (the
//   stance foot's displacement); mean_step_speed = X / s (the CoM's displacement over the step
//   over its duration) [m/s]; rho_hat the push-off [N s] and its ground impulse (n, t) [N s] with
//   the cone check (1/0; nan without a push); impulse_n, impulse_t the heel strike's foot impulse
//   [N s]; x_foot the new stance foot's world x [m]. Terminal events ("fall", "torso_fall",
//   "lift_off", "slip") have nan in the exchange columns.
//
//   const auto r = swc::integrate(sys, 0.0, x0, opt);
//   io::write_five_link_swc_trajectory_csv("traj.csv", sys, r, prov);
#pragma once

#include <string>
#include <vector>

#include "swc/hybrid/five_link_swc_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/csv_writer.h"

namespace swc::io {

/// One exchange or terminal event, as in the event table.
struct FiveLinkSwcStep {
  double t;
  int guard;
  bool exchange;  ///< guard 0 or 1
  double step_time, step_length, mean_step_speed, v, xdot_d, q5d;
  double rho_hat, push_n, push_t, push_in_cone;
  double impulse_n, impulse_t, impact_in_cone, trailing_foot_vn, swing_foot_height;
  double E_minus, E_plus, Hz_minus, Hz_plus;
  double x_foot;  ///< world x of the stance foot after the event [m]
};

/// The event table of a run (stance-foot positions accumulated from x_foot0).
std::vector<FiveLinkSwcStep> five_link_swc_steps(const FiveLinkSwcSystem& sys,
                                                 const HybridRunResult<16>& r,
                                                 double x_foot0 = 0.0);

Provenance five_link_swc_provenance(const FiveLinkSwcSystem& sys, const IntegratorOptions& opt,
                                    const std::string& command_line);

/// The cells of one trajectory row (the table above, y_max and Hz included) at (t, x), the stance
/// foot at world x_foot, with the closed loop cl and the ground reaction F at that state.
std::vector<CsvCell> five_link_swc_trajectory_cells(const FiveLinkSwcSystem& sys, double t,
                                                    const std::array<double, 16>& x, double x_foot,
                                                    const five_link_swc::ClosedLoop<double>& cl,
                                                    const five_link::GroundForce<double>& F);

/// Throw swc::InvalidArgument for a failed write (see CsvWriter).
void write_five_link_swc_trajectory_csv(const std::string& path, const FiveLinkSwcSystem& sys,
                                        const HybridRunResult<16>& r, const Provenance& provenance);
void write_five_link_swc_events_csv(const std::string& path, const FiveLinkSwcSystem& sys,
                                    const HybridRunResult<16>& r, const Provenance& provenance);
/// The event table of any step list (the columns above); guard_names[i] names guard i.
void write_five_link_swc_step_table(const std::string& path,
                                    const std::vector<FiveLinkSwcStep>& steps,
                                    const std::vector<std::string>& guard_names,
                                    const Provenance& provenance);

}  // namespace swc::io
