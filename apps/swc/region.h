// apps/swc/region.h — `swc region` (see the command's --help and lib/include/swc/analysis/).
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_region_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
