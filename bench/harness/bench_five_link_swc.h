// bench/harness/bench_five_link_swc.h — `swc bench --system five_link_swc`: the batched
// integrator against CVODES on the speed-controlled five-link robot, at matched accuracy.
//
// Workload: the five-link robot of data/models/skipper.json (= FiveLinkParams{}) under symmetric
// walking control with the exact output-zeroing law (Kp = 400, Kd = 40, qbar = 0.25, the
// defaults of `swc convergence`) and the torso speed law with integral action (eq. 21: Gamma1 = 1,
// Gamma_I = 0.5, q5_max = 1.2; no push-off), command xdot_d = 0.5 m/s; the closed loop is built by
// five_link_swc_config (simulate_five_link_swc.h), the one mapping of the SWC flags, at its
// defaults with --speed-control torso --speed 0.5. Starts: the first n of the convergence study's
// distribution (analysis/speed_convergence.h, std::mt19937_64 seeded with --seed) restricted to
// slow forward walking starts: kinds 0:1:0 (forward only), |qd1| in [0.2, 1] rad/s, torso
// disturbance |d5| <= 0.05 rad, leg disturbance 0.01 m, on the zero manifold at |q1| <= 0.9 qbar;
// a start beyond a terminal guard at t = 0 (which run_convergence classifies without integrating)
// is skipped. (The standstill itself is no workload for a benchmark: under the torso law alone it
// slips within 0.4 s, docs/speed-convergence.md, and the first rocks from q1 = -qbar + 1e-9 are
// an event chatter that CVODES and DOP853 resolve differently.) Every run: t in [0, --t-end]
// (10 s), events recorded, no trajectory.
// Methods: integrate_batch at the widest SIMD width on all cores and on one core (DOP853 at
// --rtol/--atol), and the CVODES sweep of bench_peer.h (three configurations, each with
// atol = rtol/100 and with atol = rtol, at rtol 1e-6 .. 1e-13) one trajectory at a time on
// --cvodes-n starts spread over the n: that set is the error set too (reference scalar DOP853 at
// 1e-13/1e-15), and the peer is chosen on it by the rule of bench_peer.h. Also: each run classified
// by the convergence study's criterion (5 steps within 5 % of the command), the rhs counted on a
// counting scalar (bench_count.h) and the fraction of the measured peak (bench_peak.h), accepted
// steps and rhs evaluations per second.
#pragma once

#include <CLI/CLI.hpp>

#include "bench_five_link.h"
#include "common.h"

namespace swc::cli {

/// The options of the five-link benches (bench_five_link.h) at this workload's defaults: n 1000,
/// cvodes_n 8, t_end 10 s (rtol 1e-10, atol 1e-12, seed 1, the sweep).
inline FiveLinkBenchArgs five_link_swc_bench_defaults() {
  FiveLinkBenchArgs a;
  a.n = 1000;
  a.cvodes_n = 8;
  a.t_end = 10.0;
  return a;
}

/// Runs the bench (see the top); the report goes to stdout, the figures to a.out (CSV
/// figure,method,n,value,unit) when given. cmd: the bench command (five_link_swc_config reads
/// which flags it was given). @throws swc::InvalidArgument.
int run_five_link_swc_bench(const FiveLinkBenchArgs& a, const CLI::App& cmd, const Context& ctx);

}  // namespace swc::cli
