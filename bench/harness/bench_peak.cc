#include "bench_peak.h"

#include <cstdio>

#include "bench_peak_loops.h"

namespace swc::cli::bench_peak {

Peak measure_peak_for(int width, int threads) {
#if XSIMD_WITH_AVX512F
  if (width == 8) return loops::measure_peak<Batch<8>>(threads);
#endif
#if XSIMD_WITH_FMA3_AVX2
  if (width == 4) return loops::measure_peak<Batch<4>>(threads);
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
