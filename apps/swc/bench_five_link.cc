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

IntegratorOptions run_options(double t_end, double rtol, double atol) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = rtol;
  o.atol = atol;
  o.record_trajectory = false;
  o.record_events = true;
  return o;
}

struct ErrorFigure {
  double max_abs = 0;
  long mismatched = 0;
};

/// max over j of max(|x_final - x_ref|_inf, |t_final - t_ref|), and the terminations that differ.
ErrorFigure final_state_error(const std::vector<Run>& runs, const std::vector<Run>& ref) {
  ErrorFigure e;
  for (std::size_t j = 0; j < ref.size(); ++j) {
    if (runs[j].termination != ref[j].termination) ++e.mismatched;
    for (int k = 0; k < N; ++k)
      e.max_abs = std::max(e.max_abs, std::abs(runs[j].x_final[k] - ref[j].x_final[k]));
    e.max_abs = std::max(e.max_abs, std::abs(runs[j].t_final - ref[j].t_final));
  }
  return e;
}

struct Figure {
  std::string name;  // CSV-safe
  long n = 0;
  int threads = 1, width = 1;
  double rtol = 0, atol = 0;
  double seconds = 0, cpu_seconds = 0;
  long steps = 0, rhs = 0;
  ErrorFigure err;
  double per_traj() const { return seconds / static_cast<double>(n); }
  double cpu_per_traj() const { return cpu_seconds / static_cast<double>(n); }
  bool matched(double target) const { return err.mismatched == 0 && err.max_abs <= target; }
};

template <class Runs>
void tally(Figure& f, const Runs& runs) {
  for (const auto& r : runs) {
    f.steps += r.steps;
    f.rhs += r.rhs_evaluations;
  }
}

}  // namespace

int run_five_link_bench(const FiveLinkBenchArgs& a, const Context& ctx) {
  require(a.n >= 2, "n", static_cast<double>(a.n), "n >= 2");
  require(a.cvodes_n >= 2 && a.cvodes_n <= a.n, "cvodes-n", static_cast<double>(a.cvodes_n),
          "2 <= cvodes-n <= n");
  require(a.cvodes_rtol >= 0.0 && a.cvodes_rtol < 1.0, "cvodes-rtol", a.cvodes_rtol,
          "0 (the sweep 1e-6 .. 1e-13) or 0 < cvodes-rtol < 1");
  require(std::isfinite(a.t_end) && a.t_end > 0.0 && a.t_end <= 100.0, "t-end", a.t_end,
          "0 < t-end <= 100 [s]");
  run_options(a.t_end, a.rtol, a.atol).validate();
  if (!a.out.empty()) require_outputs({{"--out", a.out}}, {});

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
  std::printf("machine: %s, %d cores, SIMD width %d (%s); load average at start %s\n",
              cpu_model().c_str(), cores, width,
              width == 8   ? "AVX-512"
              : width == 4 ? "AVX2"
                           : "none",
              load_average().c_str());
  std::fflush(stdout);

  // The error set: cvodes_n trajectories spread over the n, and their reference.
  const auto idx = spread(a.n, a.cvodes_n);
  std::vector<X> sub;
  for (auto i : idx) sub.push_back(x0[i]);
  std::vector<Run> ref;
  for (const auto& x : sub)
    ref.push_back(integrate_dop853(sys, 0.0, x, run_options(a.t_end, 1e-13, 1e-15)));
  const auto pick = [&](const std::vector<Run>& runs) {
    std::vector<Run> s;
    for (auto i : idx) s.push_back(runs[i]);
    return s;
  };

  const auto batched = [&](const std::string& name, int threads, std::vector<Run>* keep) {
    BatchOptions bo;
    bo.integrator = run_options(a.t_end, a.rtol, a.atol);
    bo.threads = threads;
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    auto r = integrate_batch(sys, 0.0, all, bo);
    Figure f;
    f.seconds = seconds_since(t0);
    f.cpu_seconds = process_cpu_seconds() - c0;
    f.name = name;
    f.n = a.n;
    f.threads = r.threads;
    f.width = r.width;
    f.rtol = a.rtol;
    f.atol = a.atol;
    tally(f, r.runs);
    f.err = final_state_error(pick(r.runs), ref);
    if (keep) *keep = std::move(r.runs);
    return f;
  };
  std::vector<Run> runs_all;
  const Figure all_cores = batched("batched_all_cores", 0, &runs_all);
  const Figure one_core = batched("batched_1_core", 1, nullptr);

  // CVODES: every configuration at every tolerance, timed on the error set.
  struct Config {
    CvodesSolver solver;
    const char* label;
  };
  const Config configs[] = {
      {{CvodesMethod::Bdf, CvodesIteration::Newton}, "bdf_newton"},
      {{CvodesMethod::Adams, CvodesIteration::Newton}, "adams_newton"},
      {{CvodesMethod::Adams, CvodesIteration::FixedPoint}, "adams_fixed_point"},
  };
  std::vector<double> rtols;
  if (a.cvodes_rtol > 0.0)
    rtols = {a.cvodes_rtol};
  else
    for (int e = 6; e <= 13; ++e) rtols.push_back(std::pow(10.0, -e));
  std::vector<Figure> cv;
  for (const auto& c : configs)
    for (double rt : rtols) {
      Figure f;
      f.name = fmt::format("cvodes_{}_rtol_{:g}", c.label, rt);
      f.n = static_cast<long>(sub.size());
      f.rtol = rt;
      f.atol = rt * 1e-2;
      IntegratorOptions o = run_options(a.t_end, f.rtol, f.atol);
      o.backend = Backend::Cvodes;
      std::vector<Run> runs;
      runs.reserve(sub.size());
      const auto t0 = Clock::now();
      const double c0 = process_cpu_seconds();
      for (const auto& x : sub) runs.push_back(integrate_cvodes(sys, 0.0, x, o, c.solver));
      f.seconds = seconds_since(t0);
      f.cpu_seconds = process_cpu_seconds() - c0;
      tally(f, runs);
      f.err = final_state_error(runs, ref);
      cv.push_back(f);
    }
  // The peer: the fastest configuration at least as accurate as the batched run (no termination
  // differing); else the most accurate.
  const double target = all_cores.err.max_abs;
  const Figure* peer = nullptr;
  for (const auto& f : cv)
    if (f.matched(target) && (!peer || f.per_traj() < peer->per_traj())) peer = &f;
  const bool matched = peer != nullptr;
  if (!matched)
    for (const auto& f : cv)
      if (!peer || f.err.mismatched < peer->err.mismatched ||
          (f.err.mismatched == peer->err.mismatched && f.err.max_abs < peer->err.max_abs))
        peer = &f;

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
  std::printf(
      "\naccuracy: error = max over %zu trajectories spread over the n of max(|x_final - "
      "x_ref|_inf, |t_final - t_ref|);\n  reference = scalar DOP853 at rtol 1e-13, atol 1e-15. "
      "CVODES runs one trajectory at a time on the same %zu (1 core), atol = rtol/100.\n",
      sub.size(), sub.size());

  std::printf("\n%-36s %6s %3s %2s %9s %11s %11s %9s %6s %10s\n", "method", "n", "thr", "W",
              "wall [s]", "wall/traj", "CPU/traj", "error", "differ", "steps/traj");
  const auto line = [&](const Figure& f) {
    std::printf("%-36s %6ld %3d %2d %9.3f %11.3e %11.3e %9.2e %6ld %10.0f\n", f.name.c_str(), f.n,
                f.threads, f.width, f.seconds, f.per_traj(), f.cpu_per_traj(), f.err.max_abs,
                f.err.mismatched, static_cast<double>(f.steps) / f.n);
  };
  line(all_cores);
  line(one_core);
  for (const auto& f : cv) line(f);
  std::printf("(differ: trajectories whose termination differs from the reference's)\n");

  const double r_peer = peer->per_traj() / all_cores.per_traj();
  const double r_peer_1c = peer->per_traj() / one_core.per_traj();
  const double c_peer = peer->cpu_per_traj() / all_cores.cpu_per_traj() * all_cores.threads;
  std::printf(
      "\npeer at matched accuracy: %s (%s)\n"
      "  error %.2e vs batched %.2e; %.3e s per trajectory vs %.3e s (all cores), %.3e s (1 "
      "core)\n"
      "ratios of per-trajectory time: peer / batched all cores %.1fx (CPU-time x threads "
      "%.1fx), peer / batched 1 core %.1fx\n",
      peer->name.c_str(),
      matched ? "the fastest configuration whose error <= the batched error"
              : "NO configuration reaches the batched error: the most accurate one",
      peer->err.max_abs, target, peer->per_traj(), all_cores.per_traj(), one_core.per_traj(),
      r_peer, c_peer, r_peer_1c);
  std::printf("\nload average at end %s\n", load_average().c_str());

  if (!a.out.empty()) {
    io::CsvWriter w(
        a.out, {ctx.command_line,
                io::to_json(sys.params()),
                {fmt::format("bench: five_link passive, seed {}, t_end={}", a.seed, a.t_end),
                 "machine: " + cpu_model() + ", " + std::to_string(cores) + " cores, SIMD width " +
                     std::to_string(width)}});
    w.header({"figure", "method", "n", "value", "unit"});
    const auto rows = [&](const Figure& f) {
      w.row({"wall", f.name, f.n, f.seconds, "s"});
      w.row({"cpu", f.name, f.n, f.cpu_seconds, "s"});
      w.row({"per_trajectory", f.name, f.n, f.per_traj(), "s"});
      w.row({"final_state_error", f.name, f.n, f.err.max_abs, "state units"});
      w.row({"terminations_differing", f.name, f.n, static_cast<double>(f.err.mismatched), ""});
      w.row({"rtol", f.name, f.n, f.rtol, ""});
      w.row(
          {"ratio_over_batched_all_cores", f.name, f.n, f.per_traj() / all_cores.per_traj(), "x"});
    };
    rows(all_cores);
    rows(one_core);
    for (const auto& f : cv) rows(f);
    w.row({"peer", peer->name, peer->n, matched ? 1.0 : 0.0, "matched"});
    w.row({"ratio_peer_over_batched_all_cores", peer->name, a.n, r_peer, "x"});
    w.row({"ratio_peer_over_batched_1_core", peer->name, a.n, r_peer_1c, "x"});
    w.row({"cpu_ratio_peer_over_batched_all_cores", peer->name, a.n, c_peer, "x"});
    w.row({"heel_strikes_per_trajectory", "batched_all_cores", a.n,
           static_cast<double>(strikes) / a.n, ""});
    w.commit();
    std::printf("wrote %s\n", a.out.c_str());
  }
  return kExitOk;
}

}  // namespace swc::cli
