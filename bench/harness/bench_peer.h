// bench/harness/bench_peer.h — what every `swc bench` workload measures the same way: the timed
// batched runs, the error set and its reference, the CVODES sweep, and the peer chosen from it.
// Templates on the system; included only by the bench workloads (bench*.cc), the non-template
// part (the peer rule, the table rows, the CSV rows) is in bench_peer.cc.
//
// Error of a method on the error set (m trajectories spread over the workload, bench_util::spread):
//   err = max_j max(|x_final,j - x_ref,j|_inf, |t_final,j - t_ref,j|)   [state units and s]
// with the reference x_ref = scalar DOP853 at rtol 1e-13, atol 1e-15 (kReferenceRtol/Atol); a
// trajectory whose termination differs from the reference's is counted apart ("differ").
//
// The CVODES sweep: every configuration of cvodes_configs() (BDF + Newton with the exact Jet
// Jacobian, Adams–Moulton + Newton, Adams–Moulton + fixed-point iteration; integrate/
// cvodes_solver.h) under both atol rules of atol_rules() (atol = rtol / 100 and atol = rtol) at
// every rtol of sweep_rtols (1e-6, 1e-7, ..., 1e-13, or the one rtol given): 3 x 2 x 8 = 48 runs,
// or 6 at one rtol. Each is timed one trajectory at a time on one core over the error set, its
// error against the reference.
//
// The peer (choose_peer): the fastest of all those runs (wall time per trajectory on the error
// set) whose error is at most the batched one's with no termination differing ("matched"); when
// none is, the one with the fewest terminations differing and then the smallest error, flagged
// as not matched. One rule for every workload.
//
//   const auto es = bench_peer::make_error_set(sys, all, m, base);
//   Figure b = bench_peer::time_batch(sys, all, base, 0, 0, "batched_all_cores", es, &runs);
//   auto sweep = bench_peer::cvodes_sweep(sys, es, base, bench_peer::sweep_rtols(0.0));
//   const Peer p = bench_peer::choose_peer(sweep, b.err.max_abs);
#pragma once

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "bench_util.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/cvodes_solver.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/io/csv_writer.h"

namespace swc::cli::bench_peer {

inline constexpr double kReferenceRtol = 1e-13, kReferenceAtol = 1e-15;

/// An atol rule of the CVODES sweep: atol = atol_over_rtol * rtol.
struct AtolRule {
  double atol_over_rtol;
  const char* label;  ///< the report's atol column: "rtol/100", "rtol"
};
/// The sweep's two rules: atol = rtol / 100 (the ratio of the DOP853 runs, 1e-12 / 1e-10) and
/// atol = rtol. Neither is the kinder to CVODES on every workload: atol = rtol is cheaper on the
/// compass, but cannot reach the batched error where the robot comes to rest (rates -> 0) on the
/// SWC workload (docs/performance.md, "The atol rules"); so the sweep runs both.
std::span<const AtolRule> atol_rules();

/// The options of every bench run: t in [0, t_end], DOP853 at (rtol, atol), events recorded, no
/// trajectory.
IntegratorOptions run_options(double t_end, double rtol, double atol);
/// The five-link workloads' checks of their options (n >= 2, 2 <= cvodes_n <= n, cvodes_rtol 0 or
/// in (0, 1), 0 < t_end <= 100, the DOP853 options, the --out path), naming the first bad one
/// (swc::InvalidArgument); returns run_options(t_end, rtol, atol).
IntegratorOptions checked_options(long n, long cvodes_n, double cvodes_rtol, double t_end,
                                  double rtol, double atol, const std::string& out);

struct ErrorFigure {
  double max_abs = 0;   ///< see the top [state units, s]
  long mismatched = 0;  ///< trajectories whose termination differs from the reference's
};

/// err of runs against ref (same length, the same starts in the same order; see the top).
template <int N>
ErrorFigure final_state_error(std::span<const HybridRunResult<N>> runs,
                              std::span<const HybridRunResult<N>> ref) {
  ErrorFigure e;
  for (std::size_t j = 0; j < ref.size(); ++j) {
    if (runs[j].termination != ref[j].termination) ++e.mismatched;
    for (int k = 0; k < N; ++k)
      e.max_abs = std::max(e.max_abs, std::abs(runs[j].x_final[k] - ref[j].x_final[k]));
    e.max_abs = std::max(e.max_abs, std::abs(runs[j].t_final - ref[j].t_final));
  }
  return e;
}

/// A CVODES configuration and its CSV label (cvodes_configs() holds the three).
struct CvodesConfig {
  CvodesSolver solver;
  const char* label;  ///< "bdf_newton", "adams_newton", "adams_fixed_point"
};

/// One timed method: n trajectories, its time, counters and error.
struct Figure {
  std::string name;  ///< CSV-safe
  long n = 0;
  int threads = 1, width = 1;
  double rtol = 0, atol = 0;
  double seconds = 0, cpu_seconds = 0;  ///< wall; process CPU time of all threads
  long steps = 0, rhs = 0;              ///< accepted steps, rhs evaluations (sums over the n)
  ErrorFigure err;
  const CvodesConfig* cvodes = nullptr;  ///< CVODES figures: the configuration
  const AtolRule* atol_rule = nullptr;   ///< CVODES figures: the atol rule
  double per_traj() const { return seconds / static_cast<double>(n); }
  double cpu_per_traj() const { return cpu_seconds / static_cast<double>(n); }
  double traj_per_s() const { return static_cast<double>(n) / seconds; }
  double steps_per_s() const { return static_cast<double>(steps) / seconds; }
  double rhs_per_s() const { return static_cast<double>(rhs) / seconds; }
  bool matched(double target) const { return err.mismatched == 0 && err.max_abs <= target; }
};

template <class Runs>
void tally(Figure& f, const Runs& runs) {
  f.steps = 0;
  f.rhs = 0;
  for (const auto& r : runs) {
    f.steps += r.steps;
    f.rhs += r.rhs_evaluations;
  }
}

/// The error set: m starts spread over the workload and their reference runs.
template <int N>
struct ErrorSet {
  std::vector<std::size_t> idx;  ///< indices into the workload
  std::vector<std::array<double, N>> x0;
  std::vector<HybridRunResult<N>> ref;
  /// The runs of the error set out of a run of the whole workload.
  std::vector<HybridRunResult<N>> pick(const std::vector<HybridRunResult<N>>& all) const {
    std::vector<HybridRunResult<N>> s;
    s.reserve(idx.size());
    for (auto i : idx) s.push_back(all[i]);
    return s;
  }
};

/// The error set of m starts out of all, its reference from `base` (t_end, events, budgets) at
/// the reference tolerances.
template <class Sys>
ErrorSet<Sys::kDim> make_error_set(const Sys& sys,
                                   std::span<const std::array<double, Sys::kDim>> all, long m,
                                   IntegratorOptions base) {
  ErrorSet<Sys::kDim> es;
  es.idx = bench_util::spread(static_cast<long>(all.size()), m);
  base.backend = Backend::Dop853;
  base.rtol = kReferenceRtol;
  base.atol = kReferenceAtol;
  for (auto i : es.idx) {
    es.x0.push_back(all[i]);
    es.ref.push_back(integrate_dop853(sys, 0.0, all[i], base));
  }
  return es;
}

/// integrate_batch over all (DOP853 with o, `threads`, `width`, `chunk`), timed; its error on es.
/// The runs go to *keep when given.
template <class Sys>
Figure time_batch(const Sys& sys, std::span<const std::array<double, Sys::kDim>> all,
                  const IntegratorOptions& o, int threads, int width, std::string name,
                  const ErrorSet<Sys::kDim>& es, std::vector<HybridRunResult<Sys::kDim>>* keep,
                  std::size_t chunk = BatchOptions{}.chunk) {
  BatchOptions bo;
  bo.integrator = o;
  bo.integrator.backend = Backend::Dop853;
  bo.threads = threads;
  bo.width = width;
  bo.chunk = chunk;
  const auto t0 = bench_util::Clock::now();
  const double c0 = bench_util::process_cpu_seconds();
  auto r = integrate_batch(sys, 0.0, all, bo);
  Figure f;
  f.seconds = bench_util::seconds_since(t0);
  f.cpu_seconds = bench_util::process_cpu_seconds() - c0;
  f.name = std::move(name);
  f.n = static_cast<long>(all.size());
  f.threads = r.threads;
  f.width = r.width;
  f.rtol = o.rtol;
  f.atol = o.atol;
  tally(f, r.runs);
  const auto sub = es.pick(r.runs);
  f.err = final_state_error<Sys::kDim>(sub, es.ref);
  if (keep) *keep = std::move(r.runs);
  return f;
}

/// BDF + Newton, Adams + Newton, Adams + fixed point (see the top).
std::span<const CvodesConfig> cvodes_configs();
/// {cvodes_rtol} when it is > 0, else 1e-6, 1e-7, ..., 1e-13.
std::vector<double> sweep_rtols(double cvodes_rtol);
/// "cvodes_<label>_rtol_<rtol>_atol_<atol>", e.g. cvodes_adams_newton_rtol_1e-11_atol_1e-13
/// (atol = rtol / 100) and cvodes_adams_newton_rtol_1e-11_atol_1e-11 (atol = rtol).
std::string cvodes_name(const CvodesConfig& c, double rtol, double atol);

/// CVODES in configuration c at rtol, atol = rule.atol_over_rtol * rtol, from every start of
/// x0s, one at a time on this thread, timed; its error against ref when ref is given (else err
/// is left at zero).
template <class Sys>
Figure time_cvodes(const Sys& sys, std::span<const std::array<double, Sys::kDim>> x0s,
                   IntegratorOptions o, const CvodesConfig& c, const AtolRule& rule, double rtol,
                   const std::vector<HybridRunResult<Sys::kDim>>* ref) {
  Figure f;
  f.n = static_cast<long>(x0s.size());
  f.rtol = rtol;
  f.atol = rule.atol_over_rtol * rtol;
  f.name = cvodes_name(c, f.rtol, f.atol);
  f.cvodes = &c;
  f.atol_rule = &rule;
  o.backend = Backend::Cvodes;
  o.rtol = f.rtol;
  o.atol = f.atol;
  std::vector<HybridRunResult<Sys::kDim>> runs;
  runs.reserve(x0s.size());
  const auto t0 = bench_util::Clock::now();
  const double c0 = bench_util::process_cpu_seconds();
  for (const auto& x : x0s) runs.push_back(integrate_cvodes(sys, 0.0, x, o, c.solver));
  f.seconds = bench_util::seconds_since(t0);
  f.cpu_seconds = bench_util::process_cpu_seconds() - c0;
  tally(f, runs);
  if (ref) f.err = final_state_error<Sys::kDim>(runs, *ref);
  return f;
}

/// Prints the sweep's table head (print_row for each row).
void print_head();
/// One row of the method table: name, atol (the CVODES rule, e.g. "rtol/100"; the value for a
/// DOP853 row), n, threads, width, wall, wall/traj, CPU/traj, error, terminations differing,
/// steps/traj, rhs/traj.
void print_row(const Figure& f);

/// Every configuration under every atol rule at every rtol on the error set (see the top), each
/// row printed as it is measured (stdout, flushed: the sweep takes minutes).
template <class Sys>
std::vector<Figure> cvodes_sweep(const Sys& sys, const ErrorSet<Sys::kDim>& es,
                                 const IntegratorOptions& base, const std::vector<double>& rtols) {
  std::vector<Figure> out;
  const std::span<const std::array<double, Sys::kDim>> sub(es.x0);
  for (const auto& c : cvodes_configs())
    for (const auto& rule : atol_rules())
      for (double rt : rtols) {
        out.push_back(time_cvodes(sys, sub, base, c, rule, rt, &es.ref));
        print_row(out.back());
        std::fflush(stdout);
      }
  return out;
}

struct Peer {
  std::size_t index = 0;  ///< into the sweep
  bool matched = false;   ///< error <= the batched one's, no termination differing
};
/// The peer of a sweep for the batched error `target` (see the top). sweep must not be empty.
Peer choose_peer(std::span<const Figure> sweep, double target);
/// The rule that chose p, for the report.
const char* peer_rule(const Peer& p);

/// The per-trajectory time ratios of the peer over the batched runs: wall over all cores and over
/// one core, and CPU time x threads over all cores (the idle-machine estimate).
struct PeerRatios {
  double wall_all_cores = 0, wall_1_core = 0, cpu_all_cores = 0;
};
PeerRatios peer_ratios(const Figure& peer, const Figure& all_cores, const Figure& one_core);
/// The report's peer paragraph: which configuration, by which rule, its error and the ratios.
void print_peer(const Peer& p, const Figure& peer, const Figure& all_cores, const Figure& one_core);
/// The CSV rows peer (value 1 matched, 0 not), ratio_peer_over_batched_all_cores,
/// ratio_peer_over_batched_1_core, cpu_ratio_peer_over_batched_all_cores (n = the workload's).
void csv_peer_rows(io::CsvWriter& w, const Peer& p, const Figure& peer, const Figure& all_cores,
                   const Figure& one_core, long n);

/// The batched runs against the CVODES sweep on the error set, as the five-link workloads report
/// them: the accuracy paragraph (`states`: which states the error runs over), the table with the
/// two batched rows and every sweep row (printed as measured), the peer paragraph.
struct Comparison {
  std::vector<Figure> sweep;
  Peer peer;
  const Figure& peer_figure() const { return sweep[peer.index]; }
};
template <class Sys>
Comparison compare_with_cvodes(const Sys& sys, const ErrorSet<Sys::kDim>& es,
                               const IntegratorOptions& base, double cvodes_rtol,
                               const Figure& all_cores, const Figure& one_core,
                               const char* states) {
  std::printf(
      "\naccuracy: error = max over the %zu error-set trajectories (spread over the n) of "
      "max(|x_final - x_ref|_inf, |t_final - t_ref|)\n  over %s; reference = scalar DOP853 at "
      "rtol 1e-13, atol 1e-15.\n  CVODES runs one trajectory at a time on the same %zu (1 core), "
      "with atol = rtol/100 and with atol = rtol.\n\n",
      es.x0.size(), states, es.x0.size());
  print_head();
  print_row(all_cores);
  print_row(one_core);
  std::fflush(stdout);
  Comparison c;
  c.sweep = cvodes_sweep(sys, es, base, sweep_rtols(cvodes_rtol));
  std::printf("(differ: trajectories whose termination differs from the reference's)\n");
  c.peer = choose_peer(c.sweep, all_cores.err.max_abs);
  print_peer(c.peer, c.peer_figure(), all_cores, one_core);
  return c;
}

/// "machine: <cpu>, <cores> cores, SIMD width <w> (<isa>); load average at start <load>".
/// "AVX-512", "AVX2" or "none" for SIMD width 8, 4 or anything else.
const char* isa_name(int width);
void print_machine(int cores, int width);
/// The CSV provenance line of the machine.
std::string machine_provenance(int cores, int width);

/// The CSV rows of one figure, as every bench writes them: wall, cpu, per_trajectory,
/// final_state_error, terminations_differing, rtol, atol, ratio_over_batched_all_cores, and for
/// a CVODES figure atol_rule (value atol / rtol of its rule: 0.01 or 1, unit "atol/rtol").
void csv_rows(io::CsvWriter& w, const Figure& f, double batched_all_cores_per_traj);

}  // namespace swc::cli::bench_peer
