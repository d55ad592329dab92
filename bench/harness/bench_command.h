// bench/harness/bench_command.h — `swc-bench` (what `swc bench` runs): the standard throughput
// workload, every method side by side in one run.
//
// Workload: the SWC-PD compass of paper Fig. 3 (m1 = 2, m2 = 1.2, L = 0.4, b = 0.2, g = 9.81),
// qbar = 0.3, Kp = 400, Kd = 40, impact reset; initial states x0_i = (-qbar, qbar, v_i, -v_i)
// with v_i evenly spaced over [0.5, 3.5] (i = 0..n-1); t in [0, 5] s.
//
// Methods: integrate_batch on all cores and on one core (widest SIMD), the scalar DOP853 path
// (integrate_batch width 1 = integrate_dop853, one core) and CVODES one trajectory at a time
// (one core). For each: wall time, trajectories/s, accepted steps/s, final-state error against a
// tight reference (scalar DOP853, rtol 1e-13, atol 1e-15) on the error set, --ref-n (64)
// trajectories spread over the range. CVODES: the sweep of bench_peer.h (BDF + Newton, Adams +
// Newton, Adams + fixed point, each at rtol 1e-6 .. 1e-13 with atol = rtol/100 and with
// atol = rtol; --cvodes-rtol restricts it to one rtol, both atol rules) timed on the error set;
// the peer = the fastest of them whose error is at most the batched one's with no termination
// differing, else the most accurate (flagged); the peer alone is then timed again on --cvodes-n
// (200) trajectories spread over the range, and that time is the CVODES row and the headline
// ratio. Every configuration's row goes to the report and the CSV. Then memory per trajectory,
// peak RSS, and the fraction of the machine's SIMD peak (bench_peak.h, README "Performance").
// Output goes to stdout (the report) and optionally a CSV of the figures (--out).
// --system five_link runs the passive five-link workload instead (bench_five_link.h),
// --system five_link_swc the speed-controlled five-link robot (bench_five_link_swc.h): the batched
// integrator against the same CVODES sweep and peer rule.
//
// The options are those `swc bench` has always taken: `swc bench ARGS` execs `swc-bench ARGS`
// (apps/swc/bench.h), so the two print and write the same.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

/// The one-line description of swc-bench (its --help, and `swc --help`'s line for bench).
inline constexpr const char* kBenchDescription =
    "Throughput benchmark: batched SIMD integrator on all cores and on one core, the scalar "
    "DOP853 path and CVODES, side by side at matched accuracy; memory and fraction of peak.";

/// Gives app (swc-bench's command line) the bench's description, options and callback; the
/// callback runs the workload and stores the exit code in *exit_code. ctx must outlive the parse.
void add_bench_options(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
