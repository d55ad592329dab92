// apps/swc/convergence.h — `swc convergence`: global convergence of the speed-controlled
// five-link robot from random starts, per speed law (lib/include/swc/analysis/speed_convergence.h,
// docs/speed-convergence.md):
//   swc convergence --model data/models/skipper.json --controller swc-exact --speed-control all
//                   --speed 0.5 --n 10000 --tmax 20 --seed 1 --out speed_convergence.csv
//                   --summary-out convergence.json
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_convergence_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
