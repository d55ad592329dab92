// bench/harness/bench_peak.h — the machine's peak rates and the "fraction of peak" of a batched
// run, for `swc bench`.
//
// Peak, measured on Batch<W> (the run's lane width) on `threads` threads: fused multiply-adds with
// 16 independent accumulators (peak_flops = 2 flops per lane per FMA) and swc::math's sin/cos
// kernel (core/math.h, the kernel the physics calls), sin only, on 8 independent chains, at its
// best of one call after another and 2, 4 or 8 interleaved (math::sincos_n) (peak_sin, lane
// evaluations per second), both per wall second and per process-CPU second. (One call after
// another the kernel is latency-bound: each is a chain of dependent multiply-adds; the rate
// that way is reported too.) With F flops and S sin/cos per rhs
// evaluation (bench_count.h), E rhs evaluations in the run and its time T (wall) or C (CPU):
//   arithmetic fraction     = F E / (T peak_flops)
//   trig-weighted fraction  = (F E / peak_flops + S E / peak_sin) / T
// (the same with C and the per-CPU-second peaks). The second is the time the counted rhs work
// would take at the measured peak rates, over the run's time. Counts the rhs only: the
// Runge-Kutta combinations, error norm, dense output, guard samples and the per-lane control
// logic are not counted.
//
// The CVODES-ratio ceiling: ratio / trig-weighted fraction, the batched/CVODES ratio if the
// batched run's counted rhs work ran at the peak and nothing else (the Runge-Kutta combinations,
// the lane logic) cost time: no engine running this integrator (its rhs evaluations) with this
// sin/cos kernel on this machine gets beyond it.
//
// The SIMD lane gain (measure_lane_gain): the peak rates of Batch<W> on one thread over those of
// double on one thread. About W on a CPU that executes W lanes at full width; less where wide
// instructions are split (AMD Zen 1 runs 256-bit instructions as two 128-bit halves).
//
//   const PeakReport r = report_fraction_of_peak("batched, all cores", ops, E, T, C, width, cores);
//   const LaneGain g = measure_lane_gain(width);
#pragma once

#include "bench_count.h"
#include "swc/io/csv_writer.h"

namespace swc::cli::bench_peak {

struct Rate {
  double per_wall_s = 0, per_cpu_s = 0;
};

struct Peak {
  Rate fma;             ///< FMAs per second (lanes counted: one FMA on Batch<8> is 8)
  Rate flops;           ///< 2 per lane FMA
  Rate sin;             ///< swc::math's kernel, sin only: lane evaluations per second, at its best
                        ///< (one call after another or 2, 4, 8 interleaved through math::sincos_n)
  Rate sin_sequential;  ///< the same, one call after another (as math::sin)
};

/// The peak of Batch<width> on `threads` threads (zeros for a width without a batch type here).
Peak measure_peak_for(int width, int threads);

struct PeakFraction {
  double arith = 0, trig = 0;          ///< wall-based
  double cpu_arith = 0, cpu_trig = 0;  ///< CPU-based
};

/// The peak of double (the scalar path) on one thread. Its loops are kept scalar (no
/// auto-vectorisation), as the scalar integrator's rhs is.
Peak measure_scalar_peak();

/// See the top: E rhs evaluations, T wall and C CPU seconds of the run.
PeakFraction fraction_of_peak(const bench_count::OpCounts& ops, double E, double T, double C,
                              const Peak& p);

struct PeakReport {
  bench_count::OpCounts ops;
  Peak peak;
  PeakFraction fraction;
};
/// Measures the peak of Batch<width> on `threads` threads, the fractions of the run `what` (e.g.
/// "batched, all cores": E rhs evaluations, T wall and C CPU seconds) and prints the report's
/// "fraction of peak" block.
PeakReport report_fraction_of_peak(const char* what, const bench_count::OpCounts& ops, double E,
                                   double T, double C, int width, int threads);

/// The SIMD lane gain of the top: peaks of double and of Batch<width>, one thread each.
struct LaneGain {
  Peak scalar, batch_1;
  double fma = 0, sin = 0;  ///< Batch<width> lane rate over double's
};
LaneGain measure_lane_gain(int width);
/// The report's lines, and the CSV rows peak_flops_scalar, peak_sin_scalar,
/// peak_flops_batch_1_thread, peak_sin_batch_1_thread, simd_lane_gain_fma, simd_lane_gain_sin.
void print_lane_gain(const LaneGain& g, int width);
void csv_rows(io::CsvWriter& w, const LaneGain& g);
/// ratio / the trig-weighted fraction (wall): the CVODES-ratio ceiling of the top.
inline double cvodes_ratio_ceiling(double ratio, const PeakFraction& f) {
  return f.trig > 0 ? ratio / f.trig : 0.0;
}

/// The CSV rows rhs_flops, rhs_trig, peak_flops, peak_sin, fraction_of_peak_arithmetic,
/// fraction_of_peak_trig_weighted, cpu_fraction_of_peak_arithmetic,
/// cpu_fraction_of_peak_trig_weighted (n = the run's trajectories).
void csv_rows(io::CsvWriter& w, long n, const PeakReport& r);

}  // namespace swc::cli::bench_peak
