// swc/io/five_link_swc_wall_run_io.h — the output files of one run of the five-link SWC robot in
// front of a wall (hybrid/five_link_swc_wall_system.h). The same tables as
// io/five_link_swc_run_io.h, with:
//   trajectory: fn, ft the ground reaction with the wall force; x the CoM from the state's
//     stance-foot x; three more columns at the end: stance_x (the stance foot's world x [m]),
//     wall_force (the wall's push on the robot, >= 0, along -x [N]) and wall (1 while the wall
//     stands, 0 after its removal);
//   events: one row per event in time order, the exchanges as in io/five_link_swc_run_io.h, and
//     rows with guard "wall_contact" (a point of the robot meets the wall) and "wall_removed"
//     (nan in the exchange columns), and x_foot from the state.
//
//   io::write_five_link_swc_wall_trajectory_csv("traj.csv", sys, r, prov);
#pragma once

#include <string>
#include <vector>

#include "swc/hybrid/five_link_swc_wall_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/csv_writer.h"
#include "swc/io/five_link_swc_run_io.h"

namespace swc::io {

/// The event table of a wall run (one row per event, time order).
std::vector<FiveLinkSwcStep> five_link_swc_wall_steps(const FiveLinkSwcWallSystem& sys,
                                                      const HybridRunResult<18>& r);

Provenance five_link_swc_wall_provenance(const FiveLinkSwcWallSystem& sys,
                                         const IntegratorOptions& opt,
                                         const std::string& command_line);

void write_five_link_swc_wall_trajectory_csv(const std::string& path,
                                             const FiveLinkSwcWallSystem& sys,
                                             const HybridRunResult<18>& r,
                                             const Provenance& provenance);
void write_five_link_swc_wall_events_csv(const std::string& path, const FiveLinkSwcWallSystem& sys,
                                         const HybridRunResult<18>& r,
                                         const Provenance& provenance);

}  // namespace swc::io
