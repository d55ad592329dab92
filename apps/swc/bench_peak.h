// apps/swc/bench_peak.h — the machine's peak rates and the "fraction of peak" of a batched run,
// for `swc bench`.
//
// Peak, measured on Batch<W> (the run's lane width) on `threads` threads: fused multiply-adds with
// 16 independent accumulators (peak_flops = 2 flops per lane per FMA) and swc::math::sin
// (core/math.h, the kernel the physics calls) with 8 independent chains (peak_sin, lane evaluations
// per second), both per wall second and per process-CPU second. With F flops and S sin/cos per rhs
// evaluation (bench_count.h), E rhs evaluations in the run and its time T (wall) or C (CPU):
//   arithmetic fraction     = F E / (T peak_flops)
//   trig-weighted fraction  = (F E / peak_flops + S E / peak_sin) / T
// (the same with C and the per-CPU-second peaks). The second is the time the counted rhs work
// would take at the measured peak rates, over the run's time. Counts the rhs only: the
// Runge-Kutta combinations, error norm, dense output, guard samples and the per-lane control
// logic are not counted.
//
//   const PeakReport r = report_fraction_of_peak("batched, all cores", ops, E, T, C, width, cores);
#pragma once

#include "bench_count.h"
#include "swc/io/csv_writer.h"

namespace swc::cli::bench_peak {

struct Rate {
  double per_wall_s = 0, per_cpu_s = 0;
};

struct Peak {
  Rate fma;    ///< FMAs per second (lanes counted: one FMA on Batch<8> is 8)
  Rate flops;  ///< 2 per lane FMA
  Rate sin;    ///< swc::math::sin lane evaluations per second
};

/// The peak of Batch<width> on `threads` threads (zeros for a width without a batch type here).
Peak measure_peak_for(int width, int threads);

struct PeakFraction {
  double arith = 0, trig = 0;          ///< wall-based
  double cpu_arith = 0, cpu_trig = 0;  ///< CPU-based
};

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

/// The CSV rows rhs_flops, rhs_trig, peak_flops, peak_sin, fraction_of_peak_arithmetic,
/// fraction_of_peak_trig_weighted, cpu_fraction_of_peak_arithmetic,
/// cpu_fraction_of_peak_trig_weighted (n = the run's trajectories).
void csv_rows(io::CsvWriter& w, long n, const PeakReport& r);

}  // namespace swc::cli::bench_peak
