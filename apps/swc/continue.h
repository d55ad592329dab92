// apps/swc/continue.h — `swc continue`: pseudo-arclength continuation of periodic gaits in one
// parameter (orbits/continuation.h; the problems of orbits/return_map_problem.h and, for the
// compass's symmetric families, orbits/symmetric_family.h), with the special points (fold, branch
// point, period doubling, Neimark–Sacker) located and optionally branch switching onto the
// period-2 branch at period doublings and along the second branch at branch points.
//
//   --param m1|m2|L|b|g|slope   fixed points of (F∘pre)^k, pre = R1 (--reset impact) or R
//                               (--reset mirror), section (q1, p1, p2) at touchdown;
//   --param q1|H0               the symmetric families of F∘R on level ground (mirror reset):
//                               along q1* at fixed H0 (--fixed, default H0 of the start) or
//                               along H0 at fixed q1* (--fixed, default q1 of the start).
//   --controller swc-exact|swc-pd  the SWC closed loop's orbits on its exchange guard (q1 = qbar,
//                               reset of --reset), in m1, m2, L, b, g, slope, qbar, kp or kd
//                               (orbits/return_map_problem.h);
//   kind rimless_wheel          the wheel's gait on its heel strike, in slope, l or g.
// The start is --x0 (a guess just AFTER the reset, as in fixed-point and floquet: it is flowed to
// the reset guard first; --before-reset: --x0 is the state on the guard, before the reset;
// --after-reset is accepted and changes nothing), corrected at mu = --from, or --orbit FILE (the
// first converged row of a fixed-point CSV, after the reset, or of a continue branch CSV, at
// touchdown). The rimless wheel needs no start: the default guess is its closed form.
//
// Output --out: one row per branch point (branch, index, param, the state before the reset, e.g.
// q1, q2, p1, p2, then period (strides), T, residual, map_residual, iterations, stability, type,
// status, lambda<i>_re/_im for the section multipliers, and a route's extra columns);
// --bifurcations-out: one row per special point (param, type, branch, the state, period, T, the
// crossing multiplier(s), symmetry, symmetry_breaking, accuracy, located, residual, map_residual,
// the stability before and after). `--columns` prints both headers for a model and options.
// Exit codes: 0 at least one point converged on every branch started (a branch that ends in a
// corrector failure keeps its failure row); 1 no point converged; 2 bad input; 3 internal.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_continue_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
