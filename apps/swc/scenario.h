// apps/swc/scenario.h — `swc scenario fig7a|fig7b|fig9 --out DIR [--model FILE] [--tmax T]`:
// the presets of the paper's Figs. 7-10 for the speed-controlled five-link SWC robot
// (docs/speed-control.md section 11), each one run of the wall system
// (hybrid/five_link_swc_wall_system.h; without a wall for fig7a and fig7b):
//   fig7a  1.0 m/s from a standstill (both feet on the ground, at rest), integral action
//   fig7b  the command 0.5 -> -0.5 -> 0.5 m/s
//   fig9   a wall during steady walking at 0.5 m/s, removed later
// Writes into DIR (created if missing): traj.csv, events.csv, summary.json
// (registry/five_link_swc_run.h; the summary as `swc simulate --wall`, plus scenario and
// description). Exit codes as simulate: 0 physical outcome, 1 numerical failure, 2 bad input
// (nothing written, DIR not created), 3 internal error.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_scenario_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
