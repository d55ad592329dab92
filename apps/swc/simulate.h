// apps/swc/simulate.h — `swc simulate`: one run of a robot from one initial state (the compass
// under SWC or passive, the rimless wheel, the five-link robot, a tree).
//
// Flags fill a registry::RunRequest (the closed loop, the initial state in --x0's or --z0's
// chart, the integrator options); everything is validated (model, loop, initial state, options,
// output directories) before the kind's simulate runs (registry/registry.h; the five-link robot
// under SWC with speed control: simulate_five_link_swc.h); then the trajectory CSV, the events
// CSV and the JSON summary are written by io/run_record.h (each only if asked for) and a one-line
// report goes to stderr. Exit codes: see common.h.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

/// Adds the `simulate` subcommand to app. When it is selected, its callback runs the simulation
/// and stores the exit code in *exit_code; bad input is thrown as swc::InvalidArgument.
void add_simulate_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
