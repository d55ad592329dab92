#include "bench_peak.h"

#include <cstdio>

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

/// Fused multiply-adds per second on all threads (lanes counted: one FMA on Batch<8> is 8).
template <int W>
Rate fma_lane_rate(int threads, long iters) {
  using B = Batch<W>;
  constexpr int K = 16;  // independent accumulators: covers FMA latency x pipes
  const auto t0 = Clock::now();
  const double c0 = process_cpu_seconds();
  parallel_for(static_cast<std::size_t>(threads), threads, [&](std::size_t task, int) {
    B acc[K];
    for (int k = 0; k < K; ++k) acc[k] = B(1.0 + 0.01 * k + 0.001 * static_cast<double>(task));
    const B a(0.999999), c(1e-6);
    for (long i = 0; i < iters; ++i)
      for (int k = 0; k < K; ++k) acc[k] = xsimd::fma(acc[k], a, c);
    B s(0.0);
    for (int k = 0; k < K; ++k) s += acc[k];
    g_sink = g_sink + xsimd::hadd(s);
  });
  const double dt = seconds_since(t0), dc = process_cpu_seconds() - c0;
  const double ops = static_cast<double>(threads) * iters * K * W;
  return {ops / dt, ops / dc};
}

/// swc::math::sin lane evaluations per second on all threads: the kernel the physics calls
/// (core/math.h), whose sin-only form is its cheapest (so the trig-weighted fraction is not
/// flattered by a slow reference).
template <int W>
Rate sin_lane_rate(int threads, long iters) {
  using B = Batch<W>;
  constexpr int K = 8;
  const auto t0 = Clock::now();
  const double c0 = process_cpu_seconds();
  parallel_for(static_cast<std::size_t>(threads), threads, [&](std::size_t task, int) {
    B x[K];
    for (int k = 0; k < K; ++k) x[k] = B(0.1 + 0.1 * k + 0.01 * static_cast<double>(task));
    const B a(0.5), c(0.3);
    for (long i = 0; i < iters; ++i)
      for (int k = 0; k < K; ++k) x[k] = xsimd::fma(math::sin(x[k]), a, c);
    B s(0.0);
    for (int k = 0; k < K; ++k) s += x[k];
    g_sink = g_sink + xsimd::hadd(s);
  });
  const double dt = seconds_since(t0), dc = process_cpu_seconds() - c0;
  const double ops = static_cast<double>(threads) * iters * K * W;
  return {ops / dt, ops / dc};
}

template <int W>
Peak measure_peak(int threads) {
  Peak p;
  (void)fma_lane_rate<W>(threads, 2'000'000);  // warm-up (clock ramp)
  p.fma = fma_lane_rate<W>(threads, 40'000'000);
  p.flops = {2.0 * p.fma.per_wall_s, 2.0 * p.fma.per_cpu_s};
  (void)sin_lane_rate<W>(threads, 200'000);
  p.sin = sin_lane_rate<W>(threads, 4'000'000);
  return p;
}

}  // namespace

Peak measure_peak_for(int width, int threads) {
#if XSIMD_WITH_AVX512F
  if (width == 8) return measure_peak<8>(threads);
#endif
#if XSIMD_WITH_FMA3_AVX2
  if (width == 4) return measure_peak<4>(threads);
#endif
  (void)width;
  (void)threads;
  return {};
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
      "flops; per CPU second %.4g), swc::math::sin %.4g lanes/s (per CPU second %.4g)\n"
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
      f.arith, f.cpu_arith, f.trig, f.cpu_trig);
  return {ops, p, f};
}

void csv_rows(io::CsvWriter& w, long n, const PeakReport& r) {
  const bench_count::OpCounts& ops = r.ops;
  const Peak& p = r.peak;
  const PeakFraction& f = r.fraction;
  w.row({"rhs_flops", "", 1L, static_cast<double>(ops.flops()), "flop"});
  w.row({"rhs_trig", "", 1L, static_cast<double>(ops.trig), "calls"});
  w.row({"peak_flops", "", 0L, p.flops.per_wall_s, "flop/s"});
  w.row({"peak_sin", "", 0L, p.sin.per_wall_s, "1/s"});
  w.row({"fraction_of_peak_arithmetic", "", n, f.arith, ""});
  w.row({"fraction_of_peak_trig_weighted", "", n, f.trig, ""});
  w.row({"cpu_fraction_of_peak_arithmetic", "", n, f.cpu_arith, ""});
  w.row({"cpu_fraction_of_peak_trig_weighted", "", n, f.cpu_trig, ""});
}

}  // namespace swc::cli::bench_peak
