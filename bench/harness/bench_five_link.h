// bench/harness/bench_five_link.h — `swc bench --system five_link`: the batched integrator
// against CVODES in its strongest configuration, at matched accuracy, on passive five-link
// trajectories.
//
// Workload: the passive five-link robot (hybrid/five_link_system.h) with the parameters of
// data/models/skipper.json (= FiveLinkParams{}: r0 0.4, m_h 1, m_t 3, c 0.2, I_t 0.04, m_u 0.8,
// b_u 0.1, I_u 0.004, m_l 0.4, d_l 0.15, I_l 0.002, k_l 2000, c_l 0, mu 0.7, g 9.81, slope 0),
// n initial states x0_i = x_nom + D u_i, u_i uniform in [-1, 1]^10 from a SplitMix64 stream of
// --seed (u = 2 k 2^-53 - 1, k the top 53 bits of a word: the same on every platform), around
// the leaning start of tests/hybrid/five_link_system_test.cc,
//   x_nom = (q1, q2, q3, q4, q5, qd1, qd2, qd3, qd4, qd5)
//         = (0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0, 0, 0, 0),
// the hip ahead of the stance foot and moving forward, the swing leg ahead and retracted (its
// spring extends it onto the ground: the first heel strike), with half-widths
//   D = (0.02, 0.02, 0.005, 0.005, 0.05, 0.1, 0.1, 0.05, 0.05, 0.1)
// (every start has its swing foot above the ground); t in [0, --t-end]. This robot has no passive
// gait (its torso is an inverted pendulum on the hip, docs/five-link-orbits.md §4): the runs are
// the first steps of a walk, heel strikes with both springs oscillating, and end at the fall
// guard or at t_end.
// Methods: integrate_batch at the widest SIMD width on all cores and on one core (DOP853 at
// --rtol/--atol), and the CVODES sweep of bench_peer.h (BDF + Newton with the exact Jacobian,
// Adams + Newton, Adams + fixed-point iteration, each at rtol = 1e-6 .. 1e-13 with
// atol = rtol / 100 and with atol = rtol; --cvodes-rtol gives one rtol instead) one trajectory at
// a time on --cvodes-n trajectories spread over the n. Error of every method = max over those
// cvodes-n trajectories of max(|x_final - x_ref|_inf, |t_final - t_ref|), reference = scalar
// DOP853 at rtol 1e-13, atol 1e-15; a trajectory whose termination differs from the reference's
// is counted (and marks the configuration as not matched). The peer (bench_peer.h) is the
// fastest CVODES configuration, over both atol rules, whose error is at most the batched one's
// with no termination differing; when none reaches it, the most accurate one, and the report
// says so.
#pragma once

#include <cstdint>
#include <string>

#include "common.h"

namespace swc::cli {

struct FiveLinkBenchArgs {
  long n = 10000;
  double rtol = 1e-10;
  double atol = 1e-12;
  long cvodes_n = 40;
  double cvodes_rtol = 0.0;  ///< 0: the sweep 1e-6 .. 1e-13
  std::uint64_t seed = 1;
  double t_end = 2.0;
  std::string out;
};

/// Runs the five-link bench (see the top of this header); the report goes to stdout, the
/// figures to a.out (CSV figure,method,n,value,unit) when given. @throws swc::InvalidArgument.
int run_five_link_bench(const FiveLinkBenchArgs& a, const Context& ctx);

}  // namespace swc::cli
