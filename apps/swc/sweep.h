// apps/swc/sweep.h — `swc sweep` (see the command's --help and lib/include/swc/analysis/).
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_sweep_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
