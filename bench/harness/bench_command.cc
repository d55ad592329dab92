#include "bench_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench_compare.h"
#include "bench_count.h"
#include "bench_five_link.h"
#include "bench_five_link_swc.h"
#include "bench_peak.h"
#include "bench_peer.h"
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

using bench_peer::Figure;
using bench_util::Clock;
using bench_util::cpu_model;
using bench_util::load_average;
using bench_util::peak_rss_kib;
using bench_util::process_cpu_seconds;
using bench_util::seconds_since;
using bench_util::spread;

// ---------------------------------------------------------------------------------------------
// The workload and the methods.

struct BenchArgs {
  long n = 10000;
  double rtol = 1e-10;
  double atol = 1e-12;
  double cvodes_rtol = 0.0;  // 0: the sweep 1e-6 .. 1e-13
  long cvodes_n = 0;         // 0: the system's default (compass 200, five_link 40, five_link_swc 8)
  int ref_n = 64;
  bool scaling = false;
  std::string out;
  std::string system = "compass";
  std::uint64_t seed = FiveLinkBenchArgs{}.seed;  // five_link, five_link_swc
  double t_end = 0.0;  // five_link, five_link_swc; when not given, the system's default (2 s, 10 s)
  std::string compare_binary;  // another swc build (a portable one) run on the same workload
  bool batched_only = false;   // hidden: the batched all-core run only (what --compare-binary runs)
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

IntegratorOptions run_options(double rtol, double atol) {
  return bench_peer::run_options(kTEnd, rtol, atol);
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

/// `swc bench --batched-only`: the batched all-core run of the workload only, timed, with the
/// digest of its results (bench_compare.h): what `--compare-binary` runs in the other build.
int run_batched_only(const BenchArgs& a, const Context& ctx) {
  require(a.n >= 2, "n", static_cast<double>(a.n), "n >= 2");
  run_options(a.rtol, a.atol).validate();
  if (a.out.empty()) throw InvalidArgument("--batched-only needs --out FILE");
  require_outputs({{"--out", a.out}}, {});
  const CompassSystem sys = bench_system();
  const auto x0 = workload(a.n, sys.config().qbar);
  const int cores = resolve_threads(0);
  const int width = resolve_batch_width(BatchOptions{}.width);
  bench_peer::print_machine(cores, width);
  std::vector<HybridRunResult<4>> runs;
  const Figure f = bench_peer::time_batch(sys, std::span<const std::array<double, 4>>(x0),
                                          run_options(a.rtol, a.atol), 0, 0, "batched, all cores",
                                          bench_peer::ErrorSet<4>{}, &runs);
  const std::uint64_t d = bench_compare::digest(runs);
  std::printf(
      "batched, all cores: n = %ld, %d threads, W = %d, %.3f s wall, %.3f s CPU, digest %016llx\n",
      f.n, f.threads, f.width, f.seconds, f.cpu_seconds, static_cast<unsigned long long>(d));
  io::CsvWriter w(a.out, {ctx.command_line, "", {bench_peer::machine_provenance(cores, width)}});
  w.header({"figure", "method", "n", "value", "unit"});
  w.row({"wall", "batched_all_cores", f.n, f.seconds, "s"});
  w.row({"cpu", "batched_all_cores", f.n, f.cpu_seconds, "s"});
  w.row({"threads", "batched_all_cores", f.n, static_cast<double>(f.threads), ""});
  w.row({"width", "batched_all_cores", f.n, static_cast<double>(f.width), "lanes"});
  const std::string hex = fmt::format("{:016x}", d);
  w.row({"digest", hex, f.n, 0.0, "fnv1a64"});
  w.commit();
  return kExitOk;
}

int run(const BenchArgs& a, const Context& ctx) {
  if (a.batched_only) return run_batched_only(a, ctx);
  require(a.n >= 2, "n", static_cast<double>(a.n), "n >= 2");
  require(a.cvodes_n >= 1 && a.cvodes_n <= a.n, "cvodes-n", static_cast<double>(a.cvodes_n),
          "1 <= cvodes-n <= n");
  require(a.ref_n >= 2 && a.ref_n <= a.n, "ref-n", a.ref_n, "2 <= ref-n <= n");
  require(a.cvodes_rtol >= 0.0 && a.cvodes_rtol < 1.0, "cvodes-rtol", a.cvodes_rtol,
          "0 (the sweep 1e-6 .. 1e-13) or 0 < cvodes-rtol < 1");
  run_options(a.rtol, a.atol).validate();
  if (!a.out.empty()) require_outputs({{"--out", a.out}}, {});
  if (!a.compare_binary.empty()) bench_compare::require_executable(a.compare_binary);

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
  bench_peer::print_machine(cores, width);
  std::fflush(stdout);

  // The error set: ref_n trajectories spread over v, and their reference.
  const IntegratorOptions base = run_options(a.rtol, a.atol);
  const auto es = bench_peer::make_error_set(sys, all, a.ref_n, base);

  std::vector<HybridRunResult<4>> all_runs;
  Figure all_cores =
      bench_peer::time_batch(sys, all, base, 0, 0, "batched, all cores", es, &all_runs);
  // The other build (--compare-binary) on the same workload, right after this one's run.
  std::optional<Figure> other;
  bool other_same_bits = false;
  if (!a.compare_binary.empty()) {
    std::printf("running %s bench --batched-only on the same workload ...\n",
                a.compare_binary.c_str());
    std::fflush(stdout);
    const bench_compare::Other o = bench_compare::run_other(
        a.compare_binary, {"--n", std::to_string(a.n), "--rtol", fmt::format("{:.17g}", a.rtol),
                           "--atol", fmt::format("{:.17g}", a.atol)});
    const std::uint64_t own_digest = bench_compare::digest(all_runs);
    other_same_bits = o.digest == own_digest && o.n == a.n;
    Figure f;
    f.name = "batched, all cores, other build";
    f.n = o.n;
    f.threads = o.threads;
    f.width = o.width;
    f.rtol = a.rtol;
    f.atol = a.atol;
    f.seconds = o.seconds;
    f.cpu_seconds = o.cpu_seconds;
    if (other_same_bits) {  // the same runs: the same steps and error
      f.steps = all_cores.steps;
      f.err = all_cores.err;
    } else {  // unknown here
      f.err.max_abs = std::numeric_limits<double>::quiet_NaN();
    }
    std::printf(
        "other build (%s): %d threads, W = %d (%s); results digest %016llx, this build's "
        "%016llx: %s\n",
        a.compare_binary.c_str(), o.threads, o.width, bench_peer::isa_name(o.width),
        static_cast<unsigned long long>(o.digest), static_cast<unsigned long long>(own_digest),
        other_same_bits ? "bit-identical results" : "RESULTS DIFFER");
    other = f;
  }
  Figure one_core = bench_peer::time_batch(sys, all, base, 1, 0, "batched, 1 core", es, nullptr);
  Figure scalar =
      bench_peer::time_batch(sys, all, base, 1, 1, "scalar DOP853 path, 1 core", es, nullptr);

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
      "\naccuracy: final-state error = max over the error set, %d trajectories (v spread over "
      "[0.5, 3.5]), of max(|x_final - x_ref|, |t_final - t_ref|);\n  reference = scalar "
      "DOP853 at rtol 1e-13, atol 1e-15. Batched error %.3g.\n",
      a.ref_n, all_cores.err.max_abs);

  // The CVODES sweep on the error set, the peer chosen from it, then the peer timed on the
  // cvodes_n trajectories (the figures of the method table).
  std::printf(
      "\nCVODES sweep: BDF + Newton, Adams + Newton, Adams + fixed point at rtol %s, each with "
      "atol = rtol/100\n  and with atol = rtol, one trajectory at a time (1 core), timed on the "
      "%d error-set trajectories:\n",
      a.cvodes_rtol > 0 ? fmt::format("{:g} (--cvodes-rtol)", a.cvodes_rtol).c_str()
                        : "1e-6 .. 1e-13",
      a.ref_n);
  bench_peer::print_head();
  const auto sweep =
      bench_peer::cvodes_sweep(sys, es, base, bench_peer::sweep_rtols(a.cvodes_rtol));
  std::printf("(differ: trajectories whose termination differs from the reference's)\n");
  const bench_peer::Peer peer_choice = bench_peer::choose_peer(sweep, all_cores.err.max_abs);
  const Figure& peer = sweep[peer_choice.index];
  std::printf("peer at matched accuracy: %s (%s); error %.3g vs batched %.3g\n", peer.name.c_str(),
              bench_peer::peer_rule(peer_choice), peer.err.max_abs, all_cores.err.max_abs);
  std::fflush(stdout);

  const auto cv_idx = spread(a.n, a.cvodes_n);
  std::vector<std::array<double, 4>> cv_x0;
  for (auto i : cv_idx) cv_x0.push_back(x0[i]);
  Figure cvodes = bench_peer::time_cvodes(sys, std::span<const std::array<double, 4>>(cv_x0), base,
                                          *peer.cvodes, *peer.atol_rule, peer.rtol, nullptr);
  cvodes.name = "CVODES one at a time, 1 core";
  cvodes.err = peer.err;  // measured on the error set (the sweep)
  std::vector<Figure> methods = {all_cores, one_core, scalar, cvodes};
  if (other) methods.insert(methods.begin() + 1, *other);

  std::printf("\n%-30s %7s %3s %2s %9s %11s %11s %10s %11s %9s\n", "method", "n", "thr", "W",
              "wall [s]", "wall/traj", "CPU/traj", "traj/s", "steps/s", "error");
  for (const auto& m : methods)
    std::printf("%-30s %7ld %3d %2d %9.3f %11.3e %11.3e %10.4g %11.4g %9.2g%s\n", m.name.c_str(),
                m.n, m.threads, m.width, m.seconds, m.per_traj(), m.cpu_per_traj(), m.traj_per_s(),
                m.steps_per_s(), m.err.max_abs, m.err.mismatched ? "*" : "");
  std::printf(
      "(wall/traj and traj/s, steps/s from wall time; CPU/traj = process CPU time of all "
      "threads / n. CVODES = the peer, %s, timed again on a deterministic subset of %ld "
      "trajectories spread over v, one at a time: compare per-trajectory figures; every error "
      "is on the %d error-set trajectories%s)\n",
      peer.name.c_str(), cvodes.n, a.ref_n,
      cvodes.err.mismatched ? "; * = some terminations differ from the reference's" : "");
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
      "  batched all cores / CVODES    %8.1fx  %8.1fx   (CVODES = the peer%s)\n"
      "  batched all cores / scalar    %8.2fx  %8.2fx\n"
      "  batched 1 core / scalar       %8.2fx  %8.2fx   (SIMD gain, W = %d, %s)\n"
      "  batched all cores / 1 core    %8.2fx         -    (thread gain, %d cores)\n",
      r_cv, c_cv, peer_choice.matched ? "" : ", NOT at matched accuracy", r_sc, c_sc, r_1c, c_1c,
      width, bench_peer::isa_name(width), r_th, cores);
  double r_other = 0;
  if (other) {
    r_other = other->per_traj() / all_cores.per_traj();
    std::printf(
        "  other build / this build, batched all cores: %.3f (per-trajectory wall; CPU %.3f); "
        "%s\n",
        r_other, other->cpu_per_traj() / all_cores.cpu_per_traj(),
        other_same_bits ? "bit-identical results" : "RESULTS DIFFER");
  }

  const double mem_per_traj = static_cast<double>(bytes) / a.n;
  const long rss = peak_rss_kib();
  std::printf(
      "\nmemory per trajectory (batched, all cores; record_trajectory off, events kept): "
      "%.0f bytes = sizeof(HybridRunResult<4>) %zu + heap of message and %.1f events "
      "(%zu bytes each); process peak RSS %.1f MiB\n",
      mem_per_traj, sizeof(HybridRunResult<4>), static_cast<double>(events) / a.n,
      sizeof(EventRecord<4>), rss / 1024.0);

  // Fraction of peak.
  const bench_peak::PeakReport peak = bench_peak::report_fraction_of_peak(
      "batched, all cores", bench_count::count_rhs(sys, x0[0]), static_cast<double>(all_cores.rhs),
      all_cores.seconds, all_cores.cpu_seconds, width, cores);
  const double ceil_cv = bench_peak::cvodes_ratio_ceiling(r_cv, peak.fraction);
  std::printf(
      "  batched all cores / CVODES ceiling: %.1fx = the ratio / the trig-weighted fraction (the "
      "batched run's\n  counted rhs work at the measured peak, nothing else costing time); "
      "measured: %.0f%% of it\n",
      ceil_cv, 100.0 * r_cv / ceil_cv);
  const bench_peak::LaneGain gain = bench_peak::measure_lane_gain(width);
  bench_peak::print_lane_gain(gain, width);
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
                             bench_peer::machine_provenance(cores, width)}});
    w.header({"figure", "method", "n", "value", "unit"});
    const auto id = [](std::string s) {  // a CSV-safe method name
      for (char& c : s)
        if (c == ',' || c == ' ') c = '_';
      return s;
    };
    for (const auto& mm : methods) {
      Figure m = mm;
      m.name = id(m.name);
      w.row({"wall", m.name, m.n, m.seconds, "s"});
      w.row({"cpu", m.name, m.n, m.cpu_seconds, "s"});
      w.row({"per_trajectory", m.name, m.n, m.per_traj(), "s"});
      w.row({"trajectories_per_s", m.name, m.n, m.traj_per_s(), "1/s"});
      w.row({"steps_per_s", m.name, m.n, m.steps_per_s(), "1/s"});
      w.row({"final_state_error", m.name, m.n, m.err.max_abs, "state units"});
    }
    // The sweep, every configuration at every rtol, timed on the error set.
    for (const auto& f : sweep) bench_peer::csv_rows(w, f, all_cores.per_traj());
    w.row({"peer", peer.name, peer.n, peer_choice.matched ? 1.0 : 0.0, "matched"});
    w.row({"ratio_batched_all_cores_over_cvodes", peer.name, a.n, r_cv, "x"});
    w.row({"ratio_batched_all_cores_over_scalar", "", a.n, r_sc, "x"});
    w.row({"ratio_batched_1_core_over_scalar", "", a.n, r_1c, "x"});
    w.row({"cpu_ratio_batched_all_cores_over_cvodes", peer.name, a.n, c_cv, "x"});
    w.row({"cpu_ratio_batched_all_cores_over_scalar", "", a.n, c_sc, "x"});
    w.row({"cpu_ratio_batched_1_core_over_scalar", "", a.n, c_1c, "x"});
    w.row({"cvodes_rtol", peer.name, a.n, peer.rtol, ""});
    w.row({"cvodes_atol", peer.name, a.n, peer.atol, ""});
    w.row({"memory_per_trajectory", "", a.n, mem_per_traj, "B"});
    w.row({"peak_rss", "", a.n, rss * 1024.0, "B"});
    bench_peak::csv_rows(w, a.n, peak);
    bench_peak::csv_rows(w, gain);
    w.row({"ceiling_batched_all_cores_over_cvodes", peer.name, a.n, ceil_cv, "x"});
    if (other) {
      w.row({"ratio_other_build_over_this_build", "batched_all_cores", a.n, r_other, "x"});
      w.row(
          {"other_build_bit_identical", "batched_all_cores", a.n, other_same_bits ? 1.0 : 0.0, ""});
      w.row({"other_build_width", "batched_all_cores", a.n, static_cast<double>(other->width),
             "lanes"});
    }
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

void add_bench_options(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = &app;
  cmd->description(kBenchDescription);
  cmd->footer(
      "Workload: SWC-PD compass of Fig. 3, qbar=0.3, Kp=400, Kd=40, impact reset, "
      "x0=(-qbar,qbar,v,-v), v evenly spaced over [0.5,3.5], t_end=5 s. CVODES: BDF + Newton, "
      "Adams + Newton and Adams + fixed point at rtol 1e-6..1e-13, each with atol = rtol/100 and "
      "with atol = rtol, timed on the --ref-n error set; the peer = the fastest of them whose "
      "error <= the batched error (no termination differing), else the most accurate (flagged), "
      "timed again on --cvodes-n trajectories (compass). The report goes to stdout. Run on an "
      "idle machine: other load disturbs the timings. `swc bench ARGS` runs `swc-bench ARGS`, "
      "the executable beside swc.");
  cmd->add_option("--n", a->n, "Trajectories of the workload, >= 2 (five_link_swc: default 1000)")
      ->capture_default_str();
  cmd->add_option("--rtol", a->rtol, "DOP853 relative tolerance (batched and scalar)")
      ->capture_default_str();
  cmd->add_option("--atol", a->atol, "DOP853 absolute tolerance")->capture_default_str();
  cmd->add_option("--cvodes-rtol", a->cvodes_rtol,
                  "Restrict the CVODES sweep to this relative tolerance (every configuration, "
                  "with atol = rtol/100 and with atol = rtol); 0 = the sweep 1e-6..1e-13")
      ->capture_default_str();
  cmd->add_option("--cvodes-n", a->cvodes_n,
                  "CVODES runs on this many trajectories spread over the workload (one at a "
                  "time); 0 = the system's default: 200 (compass: the peer only), 40 (five_link), "
                  "8 (five_link_swc)")
      ->capture_default_str();
  cmd->add_option("--ref-n", a->ref_n,
                  "compass: the error set (reference trajectories, on which the CVODES sweep is "
                  "timed)")
      ->capture_default_str();
  cmd->add_flag("--scaling", a->scaling,
                "Also time the batched all-core path for n = 1e2 .. 1e6 (minutes)");
  cmd->add_option("--out", a->out, "CSV of the figures (figure,method,n,value,unit)")
      ->type_name("FILE");
  cmd->add_option("--compare-binary", a->compare_binary,
                  "compass: also run the batched all-core workload with this other swc build "
                  "(e.g. a portable one, build-portable/bin/swc) right after this one's, and put "
                  "its row in the table, with whether its results are bit-identical")
      ->type_name("PATH");
  cmd->add_flag("--batched-only", a->batched_only,
                "The batched all-core run only, timed, with a digest of its results, to --out "
                "(what --compare-binary runs)")
      ->group("");
  cmd->add_option("--system", a->system,
                  "Workload: compass (the SWC-PD compass above), five_link (the passive "
                  "five-link robot of data/models/skipper.json, bench/harness/bench_five_link.h) "
                  "or five_link_swc (that robot under SWC with the torso speed law at 0.5 m/s, "
                  "walking starts, bench/harness/bench_five_link_swc.h)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "five_link, five_link_swc: seed of the initial states")
      ->capture_default_str();
  cmd->add_option("--t-end", a->t_end,
                  "five_link, five_link_swc: end time of every run [s] (default 2 for five_link, "
                  "10 for five_link_swc)");
  cmd->callback([a, cmd, &ctx, exit_code] {
    const bool five_link = a->system == "five_link", swc_loop = a->system == "five_link_swc";
    if (five_link || swc_loop) {
      for (const char* f : {"--ref-n", "--scaling"})
        if (cmd->count(f) > 0)
          throw InvalidArgument(std::string(f) + " is not supported with --system " + a->system +
                                ": the error set is the --cvodes-n trajectories; there is no "
                                "scaling run");
      for (const char* f : {"--compare-binary", "--batched-only"})
        if (cmd->count(f) > 0)
          throw InvalidArgument(std::string(f) + " is not supported with --system " + a->system +
                                ": it runs the compass workload only");
    }
    // The five-link workloads: the options given replace the workload's defaults.
    const auto given = [&](auto& f) {
      if (cmd->count("--n") > 0) f.n = a->n;
      f.rtol = a->rtol;
      f.atol = a->atol;
      if (a->cvodes_n != 0) f.cvodes_n = a->cvodes_n;
      f.cvodes_rtol = a->cvodes_rtol;
      f.seed = a->seed;
      if (cmd->count("--t-end") > 0) f.t_end = a->t_end;
      f.out = a->out;
      return f;
    };
    if (five_link) {
      FiveLinkBenchArgs f;
      *exit_code = run_five_link_bench(given(f), ctx);
      return;
    }
    if (swc_loop) {
      FiveLinkBenchArgs f = five_link_swc_bench_defaults();
      *exit_code = run_five_link_swc_bench(given(f), *cmd, ctx);
      return;
    }
    if (a->system != "compass")
      throw InvalidArgument("--system = " + a->system +
                            ": expected compass, five_link or five_link_swc");
    for (const char* f : {"--seed", "--t-end"})
      if (cmd->count(f) > 0)
        throw InvalidArgument(std::string(f) +
                              " is not supported with --system compass: its workload is fixed "
                              "(x0 = (-qbar, qbar, v, -v), t_end = 5 s)");
    BenchArgs c = *a;
    if (c.cvodes_n == 0) c.cvodes_n = std::min(200L, c.n);  // the default, at most n
    *exit_code = run(c, ctx);
  });
}

}  // namespace swc::cli
