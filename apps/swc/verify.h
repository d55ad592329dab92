// apps/swc/verify.h — `swc verify`: Theorems 3.1 and 3.2 checked numerically on random states of
// the reduced and/or the full model (analysis/theorems.h), with a report.
//
// CSV (--out): one row per check: theorem,model,claim,samples,passed,failed_runs,max_value,
// tolerance,ok,events,worst; the checks' wall times in the comment line "seconds per check (row
// order): ...". Exit codes: 0 every check passed; 1 some check failed (the file is still
// written); 2 bad input; 3 internal error.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_verify_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
