// apps/swc/simulate.h — `swc simulate`: one closed-loop run of the compass biped.
//
// Flags fill CompassSystemConfig and IntegratorOptions; everything is validated (model, gains,
// initial state, options, output directories) before the one swc::integrate call; then the
// trajectory CSV, the events CSV and the JSON summary are written (each only if asked for) and a
// one-line report goes to stderr. Exit codes: see common.h.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

/// Adds the `simulate` subcommand to app. When it is selected, its callback runs the simulation
/// and stores the exit code in *exit_code; bad input is thrown as swc::InvalidArgument.
void add_simulate_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
