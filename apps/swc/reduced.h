// apps/swc/reduced.h — `swc reduced`: one run of the reduced SWC model (Proposition 3.1,
// hybrid/reduced_system.h) on (q, p_c), for phase portraits (paper Fig. 4).
//
// CSV (--out): t,q,p,Hc sampled every --dt seconds plus the states just before and after every
// exchange; comment lines give M_c, G, qbar, the reset, the termination and, for stopped_at_L+,
// the accumulation estimates. Exit codes: 0 physical outcome; 1 numerical failure (file still
// written); 2 bad input; 3 internal error.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_reduced_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
