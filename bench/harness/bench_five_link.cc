#include "bench_five_link.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "bench_peer.h"
#include "bench_util.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/validate.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/cvodes.h"
#include "swc/integrate/cvodes_solver.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"

namespace swc::cli {
namespace {

using namespace bench_util;
constexpr int N = FiveLinkSystem::kDim;
using X = std::array<double, N>;
using Run = HybridRunResult<N>;
using bench_peer::Figure;

constexpr X kNominal{0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0.0, 0.0, 0.0, 0.0};
constexpr X kHalfWidth{0.02, 0.02, 0.005, 0.005, 0.05, 0.1, 0.1, 0.05, 0.05, 0.1};

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", 2014):
/// a fixed, portable stream of 64-bit words.
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [-1, 1): 2 k 2^-53 - 1 with k the top 53 bits.
  double symmetric() { return 2.0 * std::ldexp(static_cast<double>(next() >> 11), -53) - 1.0; }
};

std::vector<X> workload(long n, std::uint64_t seed) {
  SplitMix64 rng{seed};
  std::vector<X> xs(static_cast<std::size_t>(n));
  for (auto& x : xs)
    for (int k = 0; k < N; ++k) x[k] = kNominal[k] + kHalfWidth[k] * rng.symmetric();
  return xs;
}

}  // namespace

int run_five_link_bench(const FiveLinkBenchArgs& a, const Context& ctx) {
  const IntegratorOptions base =
      bench_peer::checked_options(a.n, a.cvodes_n, a.cvodes_rtol, a.t_end, a.rtol, a.atol, a.out);

  const FiveLinkSystem sys{FiveLinkParams{}};
  const auto x0 = workload(a.n, a.seed);
  const std::span<const X> all(x0);
  const int cores = resolve_threads(0);
  const int width = resolve_batch_width(0);

  std::printf(
      "swc bench --system five_link: the passive five-link robot (data/models/skipper.json = "
      "FiveLinkParams{}),\n  x0 = x_nom + D u, u uniform in [-1, 1]^10 (SplitMix64, seed "
      "%llu), x_nom = (%g",
      static_cast<unsigned long long>(a.seed), kNominal[0]);
  for (int k = 1; k < N; ++k) std::printf(", %g", kNominal[k]);
  std::printf("),\n  D = (%g", kHalfWidth[0]);
  for (int k = 1; k < N; ++k) std::printf(", %g", kHalfWidth[k]);
  std::printf("); t in [0, %g] s; n = %ld; DOP853 rtol=%g atol=%g\n", a.t_end, a.n, a.rtol, a.atol);
  bench_peer::print_machine(cores, width);
  std::fflush(stdout);

  // The error set: cvodes_n trajectories spread over the n, and their reference.
  const auto es = bench_peer::make_error_set(sys, all, a.cvodes_n, base);
  std::vector<Run> runs_all;
  const Figure all_cores =
      bench_peer::time_batch(sys, all, base, 0, 0, "batched_all_cores", es, &runs_all);
  const Figure one_core =
      bench_peer::time_batch(sys, all, base, 1, 0, "batched_1_core", es, nullptr);

  long n_end = 0, n_fell = 0, n_other = 0, strikes = 0;
  for (const auto& r : runs_all) {
    if (r.termination == Termination::ReachedTEnd)
      ++n_end;
    else if (r.termination == Termination::Fell)
      ++n_fell;
    else
      ++n_other;
    for (const auto& e : r.events) strikes += e.guard == FiveLinkSystem::kHeelStrike ? 1 : 0;
  }
  double t_sum = 0;
  for (const auto& r : runs_all) t_sum += r.t_final;
  std::printf(
      "workload: %ld reached_t_end, %ld fell, %ld other; %.2f heel strikes, %.0f accepted steps "
      "and %.3f s simulated per trajectory\n",
      n_end, n_fell, n_other, static_cast<double>(strikes) / a.n,
      static_cast<double>(all_cores.steps) / a.n, t_sum / a.n);
  const bench_peer::Comparison cmp = bench_peer::compare_with_cvodes(
      sys, es, base, a.cvodes_rtol, all_cores, one_core, "the 10 states");
  const Figure& peer = cmp.peer_figure();
  std::printf("\nload average at end %s\n", load_average().c_str());

  if (!a.out.empty()) {
    io::CsvWriter w(a.out,
                    {ctx.command_line,
                     io::to_json(sys.params()),
                     {fmt::format("bench: five_link passive, seed {}, t_end={}", a.seed, a.t_end),
                      bench_peer::machine_provenance(cores, width)}});
    w.header({"figure", "method", "n", "value", "unit"});
    for (const Figure* f : {&all_cores, &one_core})
      bench_peer::csv_rows(w, *f, all_cores.per_traj());
    for (const auto& f : cmp.sweep) bench_peer::csv_rows(w, f, all_cores.per_traj());
    bench_peer::csv_peer_rows(w, cmp.peer, peer, all_cores, one_core, a.n);
    w.row({"heel_strikes_per_trajectory", "batched_all_cores", a.n,
           static_cast<double>(strikes) / a.n, ""});
    w.commit();
    std::printf("wrote %s\n", a.out.c_str());
  }
  return kExitOk;
}

}  // namespace swc::cli
