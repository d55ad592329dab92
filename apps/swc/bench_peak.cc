#include "bench_peak.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <type_traits>

#include "bench_util.h"
#include "swc/core/math.h"
#include "swc/core/parallel.h"
#include "swc/core/simd.h"

namespace swc::cli::bench_peak {
namespace {

using bench_util::Clock;
using bench_util::process_cpu_seconds;
using bench_util::seconds_since;

volatile double g_sink = 0.0;

template <class B>
double lane_sum(const B& v) {
  if constexpr (std::is_same_v<B, double>)
    return v;
  else
    return xsimd::hadd(v);
}
template <class B>
constexpr int lanes() {
  if constexpr (std::is_same_v<B, double>)
    return 1;
  else
    return static_cast<int>(B::size);
}

/// For double: keeps the K values in registers, one each, at the end of every iteration, so that
/// the loops stay scalar (GCC would otherwise pack independent scalar chains into vectors and
/// measure SIMD). A no-op for batches.
template <class B, std::size_t K>
[[gnu::always_inline]] inline void keep_scalar(std::array<B, K>& v) {
  if constexpr (std::is_same_v<B, double>) {
    static_assert(K == 8 || K == 12);
    if constexpr (K == 8)
      asm(""
          : "+x"(v[0]), "+x"(v[1]), "+x"(v[2]), "+x"(v[3]), "+x"(v[4]), "+x"(v[5]), "+x"(v[6]),
            "+x"(v[7]));
    else
      asm(""
          : "+x"(v[0]), "+x"(v[1]), "+x"(v[2]), "+x"(v[3]), "+x"(v[4]), "+x"(v[5]), "+x"(v[6]),
            "+x"(v[7]), "+x"(v[8]), "+x"(v[9]), "+x"(v[10]), "+x"(v[11]));
  }
}

/// K independent chains of m fused multiply-adds each, seeded by `seed`; their sum.
template <class B, int K>
[[gnu::noinline]] double fma_chains(long m, double seed) {
  std::array<B, K> acc;
#pragma GCC unroll 16
  for (int k = 0; k < K; ++k) acc[k] = B(1.0 + 0.01 * k + seed);
  const B a(0.999999), c(1e-6);
  for (long i = 0; i < m; ++i) {
#pragma GCC unroll 16
    for (int k = 0; k < K; ++k) acc[k] = math::detail::fma(acc[k], a, c);
    keep_scalar(acc);
  }
  B s(0.0);
  for (int k = 0; k < K; ++k) s += acc[k];
  return lane_sum(s);
}

/// Fused multiply-adds per second on all threads (lanes counted: one FMA on Batch<8> is 8).
template <class B>
Rate fma_lane_rate(int threads, long iters) {
  // Independent accumulators, enough to cover FMA latency x pipes. For double, 12: with 16 the
  // registers kept scalar (plus a and c) would spill.
  constexpr int K = std::is_same_v<B, double> ? 12 : 16;
  const auto t0 = Clock::now();
  const double c0 = process_cpu_seconds();
  parallel_for(static_cast<std::size_t>(threads), threads, [&](std::size_t task, int) {
    const double v = fma_chains<B, K>(iters, 0.001 * static_cast<double>(task));
    g_sink = g_sink + v;
  });
  const double dt = seconds_since(t0), dc = process_cpu_seconds() - c0;
  const double ops = static_cast<double>(threads) * iters * K * lanes<B>();
  return {ops / dt, ops / dc};
}

/// 8 independent chains x <- sin(x) / 2 + 0.3 of m steps each, G kernels at a time through
/// math::sincos_n (G = 1: one call after another, as math::sin; G > 1: interleaved); their sum.
template <class B, int G>
[[gnu::noinline]] double sin_chains(long m, double seed) {
  constexpr int K = 8;
  std::array<B, K> x;
#pragma GCC unroll 8
  for (int k = 0; k < K; ++k) x[k] = B(0.1 + 0.1 * k + seed);
  const B a(0.5), c(0.3);
  for (long i = 0; i < m; ++i) {
#pragma GCC unroll 8
    for (int g = 0; g < K; g += G) {
      std::array<B, G> y, s, co;
#pragma GCC unroll 8
      for (int j = 0; j < G; ++j) y[j] = x[g + j];
      math::sincos_n(y, s, co);
#pragma GCC unroll 8
      for (int j = 0; j < G; ++j) x[g + j] = math::detail::fma(s[j], a, c);
    }
    keep_scalar(x);
  }
  B s(0.0);
  for (int k = 0; k < K; ++k) s += x[k];
  return lane_sum(s);
}

/// swc::math's sin/cos kernel (core/math.h, the kernel the physics calls), sin only: lane
/// evaluations per second on all threads, G kernels at a time.
template <class B, int G>
Rate sin_lane_rate(int threads, long iters) {
  constexpr int K = 8;
  const auto t0 = Clock::now();
  const double c0 = process_cpu_seconds();
  parallel_for(static_cast<std::size_t>(threads), threads, [&](std::size_t task, int) {
    const double v = sin_chains<B, G>(iters, 0.01 * static_cast<double>(task));
    g_sink = g_sink + v;
  });
  const double dt = seconds_since(t0), dc = process_cpu_seconds() - c0;
  const double ops = static_cast<double>(threads) * iters * K * lanes<B>();
  return {ops / dt, ops / dc};
}

/// The kernel's peak: the best of one call after another and 2, 4 or 8 interleaved (its
/// throughput when it is given independent work), per wall and per CPU second each.
template <class B>
Rate sin_peak(int threads, long iters, Rate* sequential) {
  const Rate r1 = sin_lane_rate<B, 1>(threads, iters);
  if (sequential != nullptr) *sequential = r1;
  Rate best = r1;
  for (const Rate r : {sin_lane_rate<B, 2>(threads, iters), sin_lane_rate<B, 4>(threads, iters),
                       sin_lane_rate<B, 8>(threads, iters)}) {
    best.per_wall_s = std::max(best.per_wall_s, r.per_wall_s);
    best.per_cpu_s = std::max(best.per_cpu_s, r.per_cpu_s);
  }
  return best;
}

template <class B>
Peak measure_peak(int threads) {
  Peak p;
  (void)fma_lane_rate<B>(threads, 2'000'000);  // warm-up (clock ramp)
  p.fma = fma_lane_rate<B>(threads, 40'000'000);
  p.flops = {2.0 * p.fma.per_wall_s, 2.0 * p.fma.per_cpu_s};
  (void)sin_lane_rate<B, 1>(threads, 200'000);
  p.sin = sin_peak<B>(threads, 4'000'000, &p.sin_sequential);
  return p;
}

}  // namespace

Peak measure_peak_for(int width, int threads) {
#if XSIMD_WITH_AVX512F
  if (width == 8) return measure_peak<Batch<8>>(threads);
#endif
#if XSIMD_WITH_FMA3_AVX2
  if (width == 4) return measure_peak<Batch<4>>(threads);
#endif
  (void)width;
  (void)threads;
  return {};
}

Peak measure_scalar_peak() {
  return measure_peak<double>(1);
}

PeakFraction fraction_of_peak(const bench_count::OpCounts& ops, double E, double T, double C,
                              const Peak& p) {
  const double F = static_cast<double>(ops.flops()), S = static_cast<double>(ops.trig);
  PeakFraction f;
  f.arith = F * E / (T * p.flops.per_wall_s);
  f.trig = (F * E / p.flops.per_wall_s + S * E / p.sin.per_wall_s) / T;
  f.cpu_arith = F * E / (C * p.flops.per_cpu_s);
  f.cpu_trig = (F * E / p.flops.per_cpu_s + S * E / p.sin.per_cpu_s) / C;
  return f;
}

PeakReport report_fraction_of_peak(const char* what, const bench_count::OpCounts& ops, double E,
                                   double T, double C, int width, int threads) {
  const Peak p = measure_peak_for(width, threads);
  const PeakFraction f = fraction_of_peak(ops, E, T, C, p);
  std::printf(
      "\nfraction of peak (%s):\n"
      "  one rhs evaluation: F = %ld flops (%ld add/sub, %ld mul, %ld div, %ld sqrt), S = "
      "%ld sin/cos  [counted on a counting scalar type]\n"
      "  rhs evaluations E = %.4g (sum of HybridRunResult::rhs_evaluations), wall T = "
      "%.4f s, CPU C = %.4f s\n"
      "  measured peak on Batch<%d>, %d threads: %.4g FMA lanes/s = %.4g flop/s (FMA = 2 "
      "flops; per CPU second %.4g),\n    swc::math::sin %.4g lanes/s (per CPU second %.4g; "
      "the best of 1, 2, 4, 8 kernels interleaved; one after another %.4g)\n"
      "                                      wall       CPU-time\n"
      "  arithmetic  F*E / (T * peak_flops)  %8.4f   %8.4f\n"
      "  trig-weighted (F*E/peak_flops + S*E/peak_sin) / T\n"
      "                                      %8.4f   %8.4f\n"
      "  trig-weighted = the time the counted rhs work would take at the measured peak "
      "rates (each sin/cos\n  at swc::math::sin's throughput), over the run's time. Counts "
      "the rhs only: the Runge-Kutta combinations,\n  error norm, dense output, guard "
      "samples and the per-lane control logic are not counted.\n",
      what, ops.flops(), ops.add, ops.mul, ops.div, ops.sqrt, ops.trig, E, T, C, width, threads,
      p.fma.per_wall_s, p.flops.per_wall_s, p.flops.per_cpu_s, p.sin.per_wall_s, p.sin.per_cpu_s,
      p.sin_sequential.per_wall_s, f.arith, f.cpu_arith, f.trig, f.cpu_trig);
  return {ops, p, f};
}

LaneGain measure_lane_gain(int width) {
  LaneGain g;
  g.scalar = measure_scalar_peak();
  g.batch_1 = measure_peak_for(width, 1);
  if (g.scalar.fma.per_wall_s > 0) g.fma = g.batch_1.fma.per_wall_s / g.scalar.fma.per_wall_s;
  if (g.scalar.sin.per_wall_s > 0) g.sin = g.batch_1.sin.per_wall_s / g.scalar.sin.per_wall_s;
  return g;
}

void print_lane_gain(const LaneGain& g, int width) {
  std::printf(
      "\nthe machine's SIMD lane gain (peak rates on one thread, measured now):\n"
      "  double:    %.4g FMA/s = %.4g flop/s, swc::math::sin %.4g/s (one after another %.4g)\n"
      "  Batch<%d>: %.4g FMA lanes/s = %.4g flop/s, swc::math::sin %.4g lanes/s (one after "
      "another %.4g)\n"
      "  Batch<%d> over double: FMA %.2fx, sin %.2fx (a CPU that executes W lanes at full width "
      "gives about %dx)\n",
      g.scalar.fma.per_wall_s, g.scalar.flops.per_wall_s, g.scalar.sin.per_wall_s,
      g.scalar.sin_sequential.per_wall_s, width, g.batch_1.fma.per_wall_s,
      g.batch_1.flops.per_wall_s, g.batch_1.sin.per_wall_s, g.batch_1.sin_sequential.per_wall_s,
      width, g.fma, g.sin, width);
}

void csv_rows(io::CsvWriter& w, const LaneGain& g) {
  w.row({"peak_flops_scalar", "", 0L, g.scalar.flops.per_wall_s, "flop/s"});
  w.row({"peak_sin_scalar", "", 0L, g.scalar.sin.per_wall_s, "1/s"});
  w.row({"peak_flops_batch_1_thread", "", 0L, g.batch_1.flops.per_wall_s, "flop/s"});
  w.row({"peak_sin_batch_1_thread", "", 0L, g.batch_1.sin.per_wall_s, "1/s"});
  w.row({"simd_lane_gain_fma", "", 0L, g.fma, "x"});
  w.row({"simd_lane_gain_sin", "", 0L, g.sin, "x"});
}

void csv_rows(io::CsvWriter& w, long n, const PeakReport& r) {
  const bench_count::OpCounts& ops = r.ops;
  const Peak& p = r.peak;
  const PeakFraction& f = r.fraction;
  w.row({"rhs_flops", "", 1L, static_cast<double>(ops.flops()), "flop"});
  w.row({"rhs_trig", "", 1L, static_cast<double>(ops.trig), "calls"});
  w.row({"peak_flops", "", 0L, p.flops.per_wall_s, "flop/s"});
  w.row({"peak_sin", "", 0L, p.sin.per_wall_s, "1/s"});
  w.row({"peak_sin_one_after_another", "", 0L, p.sin_sequential.per_wall_s, "1/s"});
  w.row({"fraction_of_peak_arithmetic", "", n, f.arith, ""});
  w.row({"fraction_of_peak_trig_weighted", "", n, f.trig, ""});
  w.row({"cpu_fraction_of_peak_arithmetic", "", n, f.cpu_arith, ""});
  w.row({"cpu_fraction_of_peak_trig_weighted", "", n, f.cpu_trig, ""});
}

}  // namespace swc::cli::bench_peak
