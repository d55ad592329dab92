// bench/harness/bench_peak_loops.h — the loops that measure the machine's peak rates
// (bench_peak.h), for one lane type B (double or a Batch<W>): fused multiply-adds on independent
// accumulators and swc::math's sin/cos kernel on independent chains, one call after another or
// interleaved.
// Included by bench_peak.cc (the batches) and bench_peak_scalar.cc (double, compiled without
// auto-vectorisation so that its loops measure scalar arithmetic, not SIMD).
#pragma once

#include <algorithm>
#include <array>
#include <type_traits>

#include "bench_peak.h"
#include "bench_util.h"
#include "swc/core/math.h"
#include "swc/core/parallel.h"
#include "swc/core/simd.h"

namespace swc::cli::bench_peak::loops {
// Internal linkage: the two files that include this one compile it with different flags.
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
  }
  B s(0.0);
  for (int k = 0; k < K; ++k) s += acc[k];
  return lane_sum(s);
}

/// Runs chains(task) once on each of `threads` threads (each does `ops` lane operations) and
/// returns the operations per wall second and per process-CPU second.
template <class Chains>
Rate lane_rate(int threads, double ops, Chains chains) {
  const auto t0 = Clock::now();
  const double c0 = process_cpu_seconds();
  parallel_for(static_cast<std::size_t>(threads), threads, [&](std::size_t task, int) {
    const double v = chains(static_cast<double>(task));
    g_sink = g_sink + v;
  });
  const double dt = seconds_since(t0), dc = process_cpu_seconds() - c0;
  const double total = static_cast<double>(threads) * ops;
  return {total / dt, total / dc};
}

/// Fused multiply-adds per second on all threads (lanes counted: one FMA on Batch<8> is 8).
template <class B>
Rate fma_lane_rate(int threads, long iters) {
  // Independent accumulators, enough to cover FMA latency x pipes. For double, 12: with 16 the
  // accumulators (plus a and c) would not fit in the 16 registers.
  constexpr int K = std::is_same_v<B, double> ? 12 : 16;
  return lane_rate(threads, static_cast<double>(iters) * K * lanes<B>(),
                   [&](double task) { return fma_chains<B, K>(iters, 0.001 * task); });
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
  }
  B s(0.0);
  for (int k = 0; k < K; ++k) s += x[k];
  return lane_sum(s);
}

/// swc::math's sin/cos kernel (core/math.h, the kernel the physics calls), sin only: lane
/// evaluations per second on all threads, G kernels at a time.
template <class B, int G>
Rate sin_lane_rate(int threads, long iters) {
  return lane_rate(threads, static_cast<double>(iters) * 8 * lanes<B>(),
                   [&](double task) { return sin_chains<B, G>(iters, 0.01 * task); });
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

/// The peak of B on `threads` threads (bench_peak.h).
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
}  // namespace swc::cli::bench_peak::loops
