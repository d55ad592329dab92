// apps/swc/orbit.h — `swc orbit`: the time series of one symmetric orbit of the passive compass
// (paper Fig. 3(b)): z* = (q1*, -q1*, p1*, p2*) in Fix(F∘R) by shooting at the given q1* and family
// parameter p2*, then the flow from R(z*) back to z* over one period T.
//
// CSV columns t,q1,q2,p1,p2,qd1,qd2,H0, sampled every --dt seconds plus the end point z* at t = T.
// Exit codes: 0 converged; 1 the shooting did not converge (the file holds the header and the
// status in its comments); 2 bad input; 3 internal error.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_orbit_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
