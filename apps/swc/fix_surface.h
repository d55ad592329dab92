// apps/swc/fix_surface.h — `swc fix-surface`: the surface Fix(F∘R) of symmetric orbits of the
// passive compass (paper Sec. III-A, Fig. 3(a)) by shooting over a grid of (q1*, p2*), with
// Fix(R)-route cross-checks (orbits/symmetric_surface.h).
//
// Writes one CSV row per point, columns q1,q2,p1,p2,qd1,qd2,T,H0,family,residual,method,status,...:
// first the n_q1 x n_family grid points (method shooting, column by column), then the cross-check
// pairs (a fixR row followed by its shooting row). Non-converged points keep their row with the
// reason in `status`. Then lambda1_re..lambda3_im,classification,certificate,floquet_status: the
// multipliers of F∘R on the section at every converged grid point (orbits/floquet.h, route
// --floquet-method, Jet by default; NaN / "not_computed" elsewhere; --no-multipliers skips them).
// Exit codes: 0 when the run completed (whatever the points' statuses); 2 bad
// input; 3 internal error.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_fix_surface_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
