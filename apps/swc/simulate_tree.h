// apps/swc/simulate_tree.h — `swc simulate` on a model file of kind "tree" (io/tree_model_file.h):
// one passive run of hybrid/tree_system.h from --x0 (the joint coordinates and their rates, by
// the joint names of the file), written as trajectory, events and summary.
//
// Trajectory CSV: t, <joint>..., <joint>_dot..., E, fn, ft (and fl for a non-planar tree):
//   E = T + V_g + V_s [J]; fn, ft, fl [N] the stance foot's ground reaction along the ground
//   normal, the ground tangent (+x downhill) and z.
// Events CSV: t, guard, <state>_minus..., <state>_plus..., E_minus, E_plus, impulse_n, impulse_t,
//   [impulse_lateral,] lock_impulse_<joint> (one per locked joint), in_friction_cone,
//   trailing_foot_vn, liftoff, kinetic_energy_loss. For a heel strike the impact columns describe
//   its impulse (also when the heel strike is terminal: the impulse that would follow); for a
//   fall they are nan.
// Summary JSON: as every kind (io/system_run_io.h), plus E0, E_final, heel_strikes,
//   impacts_outside_friction_cone, impacts_without_liftoff.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "common.h"

namespace swc::cli {

/// What `swc simulate` passes on for a tree model.
struct TreeSimulateArgs {
  std::string x0;
  IntegrationArgs run;
  double dt = 0.0;
  std::string out, events_out, summary_out;
  std::string model_file;
};

/// Runs the tree model of spec (kind tree); throws swc::InvalidArgument on bad input before
/// anything is written. Returns the exit code.
int run_tree_simulate(const io::ModelSpec& spec, const Context& ctx, const TreeSimulateArgs& a);

}  // namespace swc::cli
