#include "bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_five_link.h"
#include "bench_util.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/simd.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/integrate.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"

namespace swc::cli {
namespace {

using bench_util::Clock;
using bench_util::cpu_model;
using bench_util::load_average;
using bench_util::peak_rss_kib;
using bench_util::process_cpu_seconds;
using bench_util::seconds_since;
using bench_util::spread;

// ---------------------------------------------------------------------------------------------
// A scalar type that counts its operations: instantiating sys.rhs on it gives the exact number of
// floating-point operations and transcendental calls of one rhs evaluation (the physics is a
// template on the scalar type, so the count is that of the code the batch runs).

struct OpCounts {
  long add = 0;   // + and - (binary and unary minus excluded: a sign flip is not arithmetic)
  long mul = 0;   // *
  long div = 0;   // /
  long trig = 0;  // sin, cos
  long sqrt = 0;  // sqrt
  long flops() const { return add + mul + div + sqrt; }
};
OpCounts g_ops;  // single-threaded use only (counting runs once, before any timing)

struct Counted {
  double v = 0.0;
  Counted() = default;
  Counted(double x) : v(x) {}  // NOLINT: T(c) constants
};
Counted operator+(Counted a, Counted b) {
  return ++g_ops.add, Counted(a.v + b.v);
}
Counted operator-(Counted a, Counted b) {
  return ++g_ops.add, Counted(a.v - b.v);
}
Counted operator*(Counted a, Counted b) {
  return ++g_ops.mul, Counted(a.v * b.v);
}
Counted operator/(Counted a, Counted b) {
  return ++g_ops.div, Counted(a.v / b.v);
}
Counted operator-(Counted a) {
  return Counted(-a.v);
}
Counted sin(Counted a) {
  return ++g_ops.trig, Counted(std::sin(a.v));
}
Counted cos(Counted a) {
  return ++g_ops.trig, Counted(std::cos(a.v));
}
[[maybe_unused]] Counted sqrt(Counted a) {
  return ++g_ops.sqrt, Counted(std::sqrt(a.v));
}

OpCounts count_rhs(const CompassSystem& sys, const std::array<double, 4>& x) {
  g_ops = {};
  const std::array<Counted, 4> xc{x[0], x[1], x[2], x[3]};
  const auto f = sys.rhs(Counted(0.0), xc);
  (void)f;
  return g_ops;
}

// ---------------------------------------------------------------------------------------------
// Peak rates of this machine, measured on Batch<W> on all cores.

volatile double g_sink = 0.0;

/// Fused multiply-adds per second on all threads (lanes counted: one FMA on Batch<8> is 8).
struct Rate {
  double per_wall_s = 0, per_cpu_s = 0;
};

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

/// xsimd::sin lane evaluations per second on all threads.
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
      for (int k = 0; k < K; ++k) x[k] = xsimd::fma(xsimd::sin(x[k]), a, c);
    B s(0.0);
    for (int k = 0; k < K; ++k) s += x[k];
    g_sink = g_sink + xsimd::hadd(s);
  });
  const double dt = seconds_since(t0), dc = process_cpu_seconds() - c0;
  const double ops = static_cast<double>(threads) * iters * K * W;
  return {ops / dt, ops / dc};
}

struct Peak {
  Rate fma;    // FMAs per second (lanes counted)
  Rate flops;  // 2 per lane FMA
  Rate sin;    // xsimd::sin lane evaluations per second
};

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

// ---------------------------------------------------------------------------------------------
// The workload and the methods.

struct BenchArgs {
  long n = 10000;
  double rtol = 1e-10;
  double atol = 1e-12;
  double cvodes_rtol = 0.0;  // 0: chosen in the run for matched accuracy
  long cvodes_n = 0;         // 0: the system's default (compass 200, five_link 40)
  int ref_n = 64;
  bool scaling = false;
  std::string out;
  std::string system = "compass";
  std::uint64_t seed = FiveLinkBenchArgs{}.seed;  // five_link only
  double t_end = FiveLinkBenchArgs{}.t_end;       // five_link only
};

CompassSystem bench_system() {
  CompassSystemConfig c;
  c.model.m1 = 2.0;
  c.model.m2 = 1.2;
  c.model.L = 0.4;
  c.model.b = 0.2;
  c.model.g = 9.81;
  c.model.slope = 0.0;
  c.controller = ControllerKind::SwcPd;
  c.reset = ResetKind::Impact;
  c.qbar = 0.3;
  c.gains.kp = 400.0;
  c.gains.kd = 40.0;
  return CompassSystem(c);
}

constexpr double kTEnd = 5.0;

std::vector<std::array<double, 4>> workload(long n, double qbar) {
  std::vector<std::array<double, 4>> x(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const double v = n == 1 ? 0.5 : 0.5 + 3.0 * static_cast<double>(i) / static_cast<double>(n - 1);
    x[static_cast<std::size_t>(i)] = {-qbar, qbar, v, -v};
  }
  return x;
}

IntegratorOptions run_options(double rtol, double atol, Backend backend = Backend::Dop853) {
  IntegratorOptions o;
  o.backend = backend;
  o.t_end = kTEnd;
  o.rtol = rtol;
  o.atol = atol;
  o.record_trajectory = false;
  o.record_events = true;
  return o;
}

struct Method {
  std::string name;
  long n = 0;
  int threads = 1;
  int width = 1;
  double seconds = 0;
  double cpu_seconds = 0;  // process CPU time, all threads
  long steps = 0;
  long rhs = 0;
  double err = NAN;     // max |x_final - x_ref| over the reference set
  long mismatched = 0;  // reference trajectories whose termination differs
  double per_traj() const { return seconds / static_cast<double>(n); }
  double cpu_per_traj() const { return cpu_seconds / static_cast<double>(n); }
  double traj_per_s() const { return static_cast<double>(n) / seconds; }
  double steps_per_s() const { return static_cast<double>(steps) / seconds; }
};

struct ErrorFigure {
  double max_abs = 0;
  long mismatched = 0;
};

ErrorFigure final_state_error(const std::vector<HybridRunResult<4>>& runs,
                              const std::vector<HybridRunResult<4>>& ref) {
  ErrorFigure e;
  for (std::size_t j = 0; j < ref.size(); ++j) {
    if (runs[j].termination != ref[j].termination) ++e.mismatched;
    for (int k = 0; k < 4; ++k)
      e.max_abs = std::max(e.max_abs, std::abs(runs[j].x_final[k] - ref[j].x_final[k]));
    e.max_abs = std::max(e.max_abs, std::abs(runs[j].t_final - ref[j].t_final));
  }
  return e;
}

template <class Runs>
void tally(Method& m, const Runs& runs) {
  m.steps = 0;
  m.rhs = 0;
  for (const auto& r : runs) {
    m.steps += r.steps;
    m.rhs += r.rhs_evaluations;
  }
}

/// Bytes held by one result: the struct plus the heap of its message, events and trajectory.
std::size_t result_bytes(const HybridRunResult<4>& r) {
  std::size_t b = sizeof(r);
  const char* p = r.message.data();
  const char* self = reinterpret_cast<const char*>(&r.message);
  const bool in_situ = p >= self && p < self + sizeof(r.message);
  if (!in_situ) b += r.message.capacity() + 1;
  b += r.events.capacity() * sizeof(EventRecord<4>);
  b += r.t.capacity() * sizeof(double) + r.x.capacity() * sizeof(std::array<double, 4>);
  return b;
}

int run(const BenchArgs& a, const Context& ctx) {
  require(a.n >= 2, "n", static_cast<double>(a.n), "n >= 2");
  require(a.cvodes_n >= 1, "cvodes-n", static_cast<double>(a.cvodes_n), "cvodes-n >= 1");
  require(a.ref_n >= 2 && a.ref_n <= a.n, "ref-n", a.ref_n, "2 <= ref-n <= n");
  require(a.cvodes_rtol >= 0.0 && a.cvodes_rtol < 1.0, "cvodes-rtol", a.cvodes_rtol,
          "0 (chosen for matched accuracy) or 0 < cvodes-rtol < 1");
  run_options(a.rtol, a.atol).validate();
  if (!a.out.empty()) require_outputs({{"--out", a.out}}, {});

  const CompassSystem sys = bench_system();
  const double qbar = sys.config().qbar;
  const auto x0 = workload(a.n, qbar);
  const std::span<const std::array<double, 4>> all(x0);
  const int cores = resolve_threads(0);
  BatchOptions probe;
  const int width = resolve_batch_width(probe.width);

  std::printf(
      "swc bench: SWC-PD compass (Fig. 3: m1=2 m2=1.2 L=0.4 b=0.2 g=9.81), qbar=0.3, "
      "Kp=400 Kd=40, impact reset,\n  x0 = (-qbar, qbar, v, -v), v evenly spaced over "
      "[0.5, 3.5], t in [0, 5] s; n = %ld; DOP853 rtol=%g atol=%g\n",
      a.n, a.rtol, a.atol);
  std::printf("machine: %s, %d cores, SIMD width %d (%s); load average at start %s\n",
              cpu_model().c_str(), cores, width,
              width == 8   ? "AVX-512"
              : width == 4 ? "AVX2"
                           : "none",
              load_average().c_str());
  std::fflush(stdout);

  // Reference: scalar DOP853 at rtol 1e-13, atol 1e-15 on ref_n trajectories spread over v.
  const auto ref_idx = spread(a.n, a.ref_n);
  std::vector<std::array<double, 4>> ref_x0;
  for (auto i : ref_idx) ref_x0.push_back(x0[i]);
  std::vector<HybridRunResult<4>> ref;
  for (const auto& x : ref_x0)
    ref.push_back(integrate_dop853(sys, 0.0, x, run_options(1e-13, 1e-15)));
  const auto pick = [&](const std::vector<HybridRunResult<4>>& runs) {
    std::vector<HybridRunResult<4>> s;
    for (auto i : ref_idx) s.push_back(runs[i]);
    return s;
  };

  std::vector<Method> methods;
  const auto batched = [&](const std::string& name, int threads, int w, Method* m_out,
                           std::vector<HybridRunResult<4>>* keep) {
    BatchOptions bo;
    bo.integrator = run_options(a.rtol, a.atol);
    bo.threads = threads;
    bo.width = w;
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    auto r = integrate_batch(sys, 0.0, all, bo);
    Method m;
    m.seconds = seconds_since(t0);
    m.cpu_seconds = process_cpu_seconds() - c0;
    m.name = name;
    m.n = a.n;
    m.threads = r.threads;
    m.width = r.width;
    tally(m, r.runs);
    const ErrorFigure e = final_state_error(pick(r.runs), ref);
    m.err = e.max_abs;
    m.mismatched = e.mismatched;
    *m_out = m;
    if (keep) *keep = std::move(r.runs);
  };

  Method all_cores, one_core, scalar, cvodes;
  std::vector<HybridRunResult<4>> all_runs;
  batched("batched, all cores", 0, 0, &all_cores, &all_runs);
  batched("batched, 1 core", 1, 0, &one_core, nullptr);
  batched("scalar DOP853 path, 1 core", 1, 1, &scalar, nullptr);

  // Agreement of the batched and scalar paths (all n).
  // CVODES tolerance for matched accuracy: the loosest rtol in 1e-6 .. 1e-12 (atol = rtol/100)
  // whose error on the reference set is <= the batched error; else the tightest tried.
  struct Trial {
    double rtol, atol, err;
    long mismatched;
  };
  std::vector<Trial> trials;
  const auto cvodes_error = [&](double rtol, double atol) {
    std::vector<HybridRunResult<4>> runs;
    for (const auto& x : ref_x0)
      runs.push_back(integrate_cvodes(sys, 0.0, x, run_options(rtol, atol, Backend::Cvodes)));
    const ErrorFigure e = final_state_error(runs, ref);
    trials.push_back({rtol, atol, e.max_abs, e.mismatched});
    return e;
  };
  double cv_rtol = a.cvodes_rtol, cv_atol = a.cvodes_rtol * 1e-2;
  ErrorFigure cv_err;
  if (cv_rtol > 0.0) {
    cv_err = cvodes_error(cv_rtol, cv_atol);
  } else {
    for (int e = 6; e <= 12; ++e) {
      cv_rtol = std::pow(10.0, -e);
      cv_atol = cv_rtol * 1e-2;
      cv_err = cvodes_error(cv_rtol, cv_atol);
      if (cv_err.max_abs <= all_cores.err && cv_err.mismatched == 0) break;
    }
  }
  {
    const auto idx = spread(a.n, a.cvodes_n);
    std::vector<HybridRunResult<4>> runs;
    runs.reserve(idx.size());
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    for (auto i : idx)
      runs.push_back(
          integrate_cvodes(sys, 0.0, x0[i], run_options(cv_rtol, cv_atol, Backend::Cvodes)));
    cvodes.seconds = seconds_since(t0);
    cvodes.cpu_seconds = process_cpu_seconds() - c0;
    cvodes.name = "CVODES one at a time, 1 core";
    cvodes.n = static_cast<long>(idx.size());
    tally(cvodes, runs);
    cvodes.err = cv_err.max_abs;
    cvodes.mismatched = cv_err.mismatched;
  }
  methods = {all_cores, one_core, scalar, cvodes};

  // Terminations of the workload.
  long n_end = 0, n_fell = 0, n_zeno = 0, n_other = 0, events = 0;
  std::size_t bytes = 0;
  for (const auto& r : all_runs) {
    switch (r.termination) {
      case Termination::ReachedTEnd: ++n_end; break;
      case Termination::Fell: ++n_fell; break;
      case Termination::Zeno: ++n_zeno; break;
      default: ++n_other;
    }
    events += static_cast<long>(r.events.size());
    bytes += result_bytes(r);
  }

  std::printf(
      "workload: %ld reached_t_end, %ld fell, %ld zeno, %ld other; %.1f events and %.0f "
      "accepted steps per trajectory\n",
      n_end, n_fell, n_zeno, n_other, static_cast<double>(events) / a.n,
      static_cast<double>(all_cores.steps) / a.n);
  std::printf(
      "\naccuracy: final-state error = max over %d reference trajectories (v spread over "
      "[0.5, 3.5]) of max(|x_final - x_ref|, |t_final - t_ref|); reference = scalar "
      "DOP853 at rtol 1e-13, atol 1e-15\n",
      a.ref_n);
  std::printf(
      "  CVODES tolerance for matched accuracy (%s):\n",
      a.cvodes_rtol > 0 ? "given by --cvodes-rtol" : "loosest rtol whose error <= batched error");
  for (const auto& t : trials)
    std::printf("    rtol %-7g atol %-7g error %.3g%s\n", t.rtol, t.atol, t.err,
                t.mismatched ? fmt::format(" ({} terminations differ)", t.mismatched).c_str() : "");
  std::printf("  chosen: CVODES rtol %g atol %g (DOP853 rtol %g atol %g)\n", cv_rtol, cv_atol,
              a.rtol, a.atol);

  std::printf("\n%-30s %7s %3s %2s %9s %11s %11s %10s %11s %9s\n", "method", "n", "thr", "W",
              "wall [s]", "wall/traj", "CPU/traj", "traj/s", "steps/s", "error");
  for (const auto& m : methods)
    std::printf("%-30s %7ld %3d %2d %9.3f %11.3e %11.3e %10.4g %11.4g %9.2g%s\n", m.name.c_str(),
                m.n, m.threads, m.width, m.seconds, m.per_traj(), m.cpu_per_traj(), m.traj_per_s(),
                m.steps_per_s(), m.err, m.mismatched ? "*" : "");
  std::printf(
      "(wall/traj and traj/s, steps/s from wall time; CPU/traj = process CPU time of all "
      "threads / n. CVODES runs on a deterministic subset of %ld trajectories spread over "
      "v, one at a time: compare per-trajectory figures)\n",
      cvodes.n);
  const double r_cv = cvodes.per_traj() / all_cores.per_traj();
  const double r_sc = scalar.per_traj() / all_cores.per_traj();
  const double r_1c = scalar.per_traj() / one_core.per_traj();
  const double r_th = one_core.per_traj() / all_cores.per_traj();
  // CPU-time ratios: what an idle machine would give if the threads scaled perfectly.
  const double c_cv = cvodes.cpu_per_traj() / all_cores.cpu_per_traj() * all_cores.threads;
  const double c_sc = scalar.cpu_per_traj() / all_cores.cpu_per_traj() * all_cores.threads;
  const double c_1c = scalar.cpu_per_traj() / one_core.cpu_per_traj();
  std::printf(
      "\nratios of per-trajectory time        wall     CPU-time x threads (idle-machine "
      "estimate)\n"
      "  batched all cores / CVODES    %8.1fx  %8.1fx   (target >= 100x)\n"
      "  batched all cores / scalar    %8.2fx  %8.2fx   (target >= 8x)\n"
      "  batched 1 core / scalar       %8.2fx  %8.2fx   (SIMD gain)\n"
      "  batched all cores / 1 core    %8.2fx         -    (thread gain, %d cores)\n",
      r_cv, c_cv, r_sc, c_sc, r_1c, c_1c, r_th, cores);

  const double mem_per_traj = static_cast<double>(bytes) / a.n;
  const long rss = peak_rss_kib();
  std::printf(
      "\nmemory per trajectory (batched, all cores; record_trajectory off, events kept): "
      "%.0f bytes = sizeof(HybridRunResult<4>) %zu + heap of message and %.1f events "
      "(%zu bytes each); process peak RSS %.1f MiB\n",
      mem_per_traj, sizeof(HybridRunResult<4>), static_cast<double>(events) / a.n,
      sizeof(EventRecord<4>), rss / 1024.0);

  // Fraction of peak.
  const OpCounts ops = count_rhs(sys, x0[0]);
  const Peak peak = measure_peak_for(width, cores);
  const double E = static_cast<double>(all_cores.rhs);
  const double T = all_cores.seconds;
  const double C = all_cores.cpu_seconds;
  const double F = static_cast<double>(ops.flops()), S = static_cast<double>(ops.trig);
  // Wall-based: counted work at the all-core peak over the wall time. CPU-based: the same with
  // rates and run time both in CPU seconds (robust to other load on the machine).
  const double frac_arith = F * E / (T * peak.flops.per_wall_s);
  const double frac_trig = (F * E / peak.flops.per_wall_s + S * E / peak.sin.per_wall_s) / T;
  const double cfrac_arith = F * E / (C * peak.flops.per_cpu_s);
  const double cfrac_trig = (F * E / peak.flops.per_cpu_s + S * E / peak.sin.per_cpu_s) / C;
  std::printf(
      "\nfraction of peak (batched, all cores):\n"
      "  one rhs evaluation: F = %ld flops (%ld add/sub, %ld mul, %ld div, %ld sqrt), S = "
      "%ld sin/cos  [counted on a counting scalar type]\n"
      "  rhs evaluations E = %.4g (sum of HybridRunResult::rhs_evaluations), wall T = "
      "%.4f s, CPU C = %.4f s\n"
      "  measured peak on Batch<%d>, %d threads: %.4g FMA lanes/s = %.4g flop/s (FMA = 2 "
      "flops; per CPU second %.4g), xsimd::sin %.4g lanes/s (per CPU second %.4g)\n"
      "                                      wall       CPU-time\n"
      "  arithmetic  F*E / (T * peak_flops)  %8.4f   %8.4f\n"
      "  trig-weighted (F*E/peak_flops + S*E/peak_sin) / T\n"
      "                                      %8.4f   %8.4f\n"
      "  trig-weighted = the time the counted rhs work would take at the measured peak "
      "rates (each sin/cos\n  at xsimd::sin's throughput), over the run's time. Counts "
      "the rhs only: the Runge-Kutta combinations,\n  error norm, dense output, guard "
      "samples and the per-lane control logic are not counted.\n",
      ops.flops(), ops.add, ops.mul, ops.div, ops.sqrt, ops.trig, E, T, C, width, cores,
      peak.fma.per_wall_s, peak.flops.per_wall_s, peak.flops.per_cpu_s, peak.sin.per_wall_s,
      peak.sin.per_cpu_s, frac_arith, cfrac_arith, frac_trig, cfrac_trig);
  std::fflush(stdout);

  struct Scale {
    long n;
    double seconds;
  };
  std::vector<Scale> scale;
  if (a.scaling) {
    std::printf(
        "\nscaling (batched, all cores, same tolerances; events not recorded and "
        "messages dropped, so that 10^6 results fit in memory):\n%10s %12s %16s %12s "
        "%12s\n",
        "n", "wall [s]", "per traj [s]", "traj/s", "bytes/traj");
    for (long n = 100; n <= 1'000'000; n *= 10) {
      const auto xs = workload(n, qbar);
      BatchOptions bo;
      bo.integrator = run_options(a.rtol, a.atol);
      bo.integrator.record_events = false;  // 10^6 runs x ~70 events x 80 bytes would be GBs
      bo.keep_messages = false;
      const auto t0 = Clock::now();
      auto r = integrate_batch(sys, 0.0, std::span<const std::array<double, 4>>(xs), bo);
      const double s = seconds_since(t0);
      std::size_t b = 0;
      for (const auto& run : r.runs) b += result_bytes(run);
      scale.push_back({n, s});
      std::printf("%10ld %12.4f %16.4e %12.4g %12.0f\n", n, s, s / n, n / s,
                  static_cast<double>(b) / n);
      std::fflush(stdout);
    }
    std::printf("process peak RSS after scaling: %.1f MiB\n", peak_rss_kib() / 1024.0);
  }
  std::printf("\nload average at end %s\n", load_average().c_str());

  if (!a.out.empty()) {
    io::CsvWriter w(a.out, {ctx.command_line,
                            io::to_json(sys.model()),
                            {"bench: swc-pd qbar=0.3 kp=400 kd=40 impact, t_end=5",
                             "machine: " + cpu_model() + ", " + std::to_string(cores) +
                                 " cores, SIMD width " + std::to_string(width)}});
    w.header({"figure", "method", "n", "value", "unit"});
    const auto id = [](std::string s) {  // a CSV-safe method name
      for (char& c : s)
        if (c == ',' || c == ' ') c = '_';
      return s;
    };
    for (const auto& mm : methods) {
      Method m = mm;
      m.name = id(m.name);
      w.row({"wall", m.name, m.n, m.seconds, "s"});
      w.row({"cpu", m.name, m.n, m.cpu_seconds, "s"});
      w.row({"per_trajectory", m.name, m.n, m.per_traj(), "s"});
      w.row({"trajectories_per_s", m.name, m.n, m.traj_per_s(), "1/s"});
      w.row({"steps_per_s", m.name, m.n, m.steps_per_s(), "1/s"});
      w.row({"final_state_error", m.name, m.n, m.err, "state units"});
    }
    w.row({"ratio_batched_all_cores_over_cvodes", "", a.n, r_cv, "x"});
    w.row({"ratio_batched_all_cores_over_scalar", "", a.n, r_sc, "x"});
    w.row({"ratio_batched_1_core_over_scalar", "", a.n, r_1c, "x"});
    w.row({"cpu_ratio_batched_all_cores_over_cvodes", "", a.n, c_cv, "x"});
    w.row({"cpu_ratio_batched_all_cores_over_scalar", "", a.n, c_sc, "x"});
    w.row({"cpu_ratio_batched_1_core_over_scalar", "", a.n, c_1c, "x"});
    w.row({"cvodes_rtol", "", a.n, cv_rtol, ""});
    w.row({"memory_per_trajectory", "", a.n, mem_per_traj, "B"});
    w.row({"peak_rss", "", a.n, rss * 1024.0, "B"});
    w.row({"rhs_flops", "", 1L, static_cast<double>(ops.flops()), "flop"});
    w.row({"rhs_trig", "", 1L, static_cast<double>(ops.trig), "calls"});
    w.row({"peak_flops", "", 0L, peak.flops.per_wall_s, "flop/s"});
    w.row({"peak_sin", "", 0L, peak.sin.per_wall_s, "1/s"});
    w.row({"fraction_of_peak_arithmetic", "", a.n, frac_arith, ""});
    w.row({"fraction_of_peak_trig_weighted", "", a.n, frac_trig, ""});
    w.row({"cpu_fraction_of_peak_arithmetic", "", a.n, cfrac_arith, ""});
    w.row({"cpu_fraction_of_peak_trig_weighted", "", a.n, cfrac_trig, ""});
    for (const auto& s : scale) {
      w.row({"scaling_wall", "batched_all_cores", s.n, s.seconds, "s"});
      w.row({"scaling_per_trajectory", "batched_all_cores", s.n, s.seconds / s.n, "s"});
    }
    w.commit();
    std::printf("wrote %s\n", a.out.c_str());
  }
  return kExitOk;
}

}  // namespace

void add_bench_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Throughput benchmark (issue 3): batched SIMD integrator on all cores and on one core, the "
      "scalar DOP853 path and CVODES, side by side at matched accuracy; memory and fraction of "
      "peak.");
  cmd->footer(
      "Workload: SWC-PD compass of Fig. 3, qbar=0.3, Kp=400, Kd=40, impact reset, "
      "x0=(-qbar,qbar,v,-v), v evenly spaced over [0.5,3.5], t_end=5 s. The report goes to "
      "stdout. Run on an idle machine: other load disturbs the timings.");
  cmd->add_option("--n", a->n, "Trajectories of the workload, >= 2")->capture_default_str();
  cmd->add_option("--rtol", a->rtol, "DOP853 relative tolerance (batched and scalar)")
      ->capture_default_str();
  cmd->add_option("--atol", a->atol, "DOP853 absolute tolerance")->capture_default_str();
  cmd->add_option("--cvodes-rtol", a->cvodes_rtol,
                  "CVODES relative tolerance (atol = rtol/100); 0 = the loosest of 1e-6..1e-12 "
                  "whose error matches the batched one")
      ->capture_default_str();
  cmd->add_option("--cvodes-n", a->cvodes_n,
                  "CVODES runs on this many trajectories spread over the workload (one at a "
                  "time); 0 = the system's default: 200 (compass), 40 (five_link)")
      ->capture_default_str();
  cmd->add_option("--ref-n", a->ref_n, "Reference trajectories for the error figures")
      ->capture_default_str();
  cmd->add_flag("--scaling", a->scaling,
                "Also time the batched all-core path for n = 1e2 .. 1e6 (minutes)");
  cmd->add_option("--out", a->out, "CSV of the figures (figure,method,n,value,unit)")
      ->type_name("FILE");
  cmd->add_option("--system", a->system,
                  "Workload: compass (the SWC-PD compass above) or five_link (the passive "
                  "five-link robot of data/models/skipper.json against CVODES BDF and Adams over "
                  "a range of tolerances, apps/swc/bench_five_link.h)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "five_link: seed of the initial-state distribution")
      ->capture_default_str();
  cmd->add_option("--t-end", a->t_end, "five_link: end time of every run [s]")
      ->capture_default_str();
  cmd->callback([a, cmd, &ctx, exit_code] {
    if (a->system == "five_link") {
      for (const char* f : {"--ref-n", "--scaling"})
        if (cmd->count(f) > 0)
          throw InvalidArgument(std::string(f) +
                                " is not supported with --system five_link: the error set is "
                                "the --cvodes-n trajectories; there is no scaling run");
      FiveLinkBenchArgs f;
      f.n = a->n;
      f.rtol = a->rtol;
      f.atol = a->atol;
      if (a->cvodes_n != 0) f.cvodes_n = a->cvodes_n;
      f.cvodes_rtol = a->cvodes_rtol;
      f.seed = a->seed;
      f.t_end = a->t_end;
      f.out = a->out;
      *exit_code = run_five_link_bench(f, ctx);
      return;
    }
    if (a->system != "compass")
      throw InvalidArgument("--system = " + a->system + ": expected compass or five_link");
    for (const char* f : {"--seed", "--t-end"})
      if (cmd->count(f) > 0)
        throw InvalidArgument(std::string(f) +
                              " is not supported with --system compass: its workload is fixed "
                              "(x0 = (-qbar, qbar, v, -v), t_end = 5 s)");
    BenchArgs c = *a;
    if (c.cvodes_n == 0) c.cvodes_n = 200;
    *exit_code = run(c, ctx);
  });
}

}  // namespace swc::cli
