// apps/swc/simulate_five_link_swc.h — `swc simulate` for kind five_link under symmetric walking
// control with speed control (hybrid/five_link_swc_system.h, docs/speed-control.md):
//   swc simulate --model data/models/skipper.json --controller swc-exact|swc-pd
//                --speed-control none|torso|leg|both [--push proportional|exact] --speed 0.5
//                [--speed-profile 0:0.5,10:-0.5] --qbar Q [--x0 q1,..,qd5] --out traj.csv
//                --events-out events.csv --summary-out run.json [--wall X[,T_REMOVE]]
// --x0: the 10 mechanical states (then v = the CoM's horizontal velocity, q5d = q5 with torso
// control, else q5d_fixed, w5d = I = s = X = 0) or all 16 (FiveLinkSwcSystem's layout).
// --wall puts a vertical wall at world x = X [m] (the first stance foot at 0), removed at
// T_REMOVE [s] (hybrid/five_link_swc_wall_system.h); a wall at or behind the robot's front point
// (hip, torso CoM) at the start is refused.
// Without --x0 the run starts from the standstill at L+ (q1 = -qbar, q2 = qbar, q3 = q4 = r0,
// at rest) with the torso at --lean0. Bad input exits 2 with a message naming the option and
// nothing written (common.h).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "common.h"
#include "swc/hybrid/five_link_swc_system.h"
#include "swc/hybrid/five_link_swc_wall_system.h"
#include "swc/io/model_file.h"

namespace swc::cli {

struct FiveLinkSwcArgs {
  std::string speed_control = "none";
  std::string push = "proportional";
  double speed = 0.5;
  std::string speed_profile;
  double gamma1 = 1.0, gamma_i = 0.5, gamma_push = 2.0, q5_max = 1.2, torso_omega = 5.0;
  double retraction = 0.04, speed_filter_time = 0.4, q5d = 0.0, lean0 = 0.0;
  std::string wall;         ///< --wall X[,T_REMOVE] (empty: no wall)
  WallParams wall_params;   ///< --wall-stiffness, --wall-damping (x from --wall)
  double hold_force = 0.1;  ///< --hold-force (anti-windup at the wall) [N]
};

/// What the run takes from the shared simulate options.
struct FiveLinkSwcRunArgs {
  std::string controller, x0, model_file;
  double qbar = 0.3, kp = 400.0, kd = 40.0;
  IntegrationArgs run;
  double dt = 0.0;
  std::string out, events_out, summary_out;
  bool columns = false;  ///< --columns: print the files' columns, write nothing
};

/// The options this run adds to `swc simulate` (all refused for other kinds and controllers).
void add_five_link_swc_options(CLI::App& cmd, FiveLinkSwcArgs& a);
/// Their flag names, for refuse_flags.
const std::vector<std::string>& five_link_swc_flags();

/// Parses "t0:v0,t1:v1,..." (times strictly increasing); names --speed-profile in its messages.
std::vector<SpeedBreakpoint> parse_speed_profile(const std::string& text);

/// The closed loop that the options describe (the one mapping of the flags onto
/// FiveLinkSwcConfig, shared by `swc simulate` and `swc convergence`); not yet validated (the
/// FiveLinkSwcSystem constructor validates, naming the parameter). `command` (e.g. "swc simulate")
/// names the command in the model's messages. @throws swc::InvalidArgument for bad options.
FiveLinkSwcConfig five_link_swc_config(const FiveLinkSwcArgs& a, const FiveLinkSwcRunArgs& r,
                                       const io::ModelSpec& spec, const CLI::App& cmd,
                                       std::string_view command);
/// The same mapping for a given robot and controller (--controller swc-exact|swc-pd, --qbar,
/// --kp, --kd): what the orbit commands share with `swc simulate`.
FiveLinkSwcConfig five_link_swc_config(const FiveLinkSwcArgs& a, const std::string& controller,
                                       double qbar, double kp, double kd,
                                       const FiveLinkParams& model, const CLI::App& cmd);

/// Parses --wall "X[,T_REMOVE]" (X finite [m], T_REMOVE finite [s]; without it the wall stays).
FiveLinkSwcWallConfig parse_wall(const std::string& text);

/// Runs the wall system from x0 (registry/five_link_swc_run.h) and writes the files whose paths
/// are non-empty with io/run_record.h's writers: the trajectory and events CSV and the summary
/// JSON (simulate's fields, and wall_x, t_remove, wall_impact_t, wall_remove_t, "wall": {x,
/// t_remove, stiffness, damping, hold_force}, null where there is none; `extra` merged in).
/// Prints the one-line report as `tool`. Returns the exit code (0 physical outcome, 1 numerical
/// failure).
int run_five_link_swc_wall(const FiveLinkSwcWallSystem& sys,
                           const FiveLinkSwcWallSystem::State<double>& x0, IntegratorOptions o,
                           const std::string& out, const std::string& events_out,
                           const std::string& summary_out, const Context& ctx,
                           const std::string& tool, const nlohmann::json& extra,
                           bool columns = false);

int run_five_link_swc(const FiveLinkSwcArgs& a, const FiveLinkSwcRunArgs& r,
                      const io::ModelSpec& spec, const CLI::App& cmd, const Context& ctx);

}  // namespace swc::cli
