#include "bench_five_link_swc.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "bench_count.h"
#include "bench_peak.h"
#include "bench_peer.h"
#include "bench_util.h"
#include "simulate_five_link_swc.h"
#include "swc/analysis/speed_convergence.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/validate.h"
#include "swc/hybrid/five_link_swc_system.h"
#include "swc/hybrid/initial_state.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/registry/five_link_swc_run.h"

namespace swc::cli {
namespace {

using Sys = FiveLinkSwcSystem;
constexpr int N = Sys::kDim;
using X = std::array<double, N>;
using Run = HybridRunResult<N>;
using bench_peer::Figure;

constexpr double kQbar = 0.25, kKp = 400.0, kKd = 40.0, kSpeed = 0.5;

/// The closed loop of the workload (see the header), through the one flags-to-config mapping.
FiveLinkSwcConfig bench_config(const CLI::App& cmd) {
  FiveLinkSwcArgs s;
  s.speed_control = "torso";
  s.speed = kSpeed;
  return five_link_swc_config(s, "swc-exact", kQbar, kKp, kKd, FiveLinkParams{}, cmd);
}

analysis::StartDistribution bench_distribution() {
  analysis::StartDistribution d;
  d.standstill_weight = 0.0;
  d.forward_weight = 1.0;
  d.backward_weight = 0.0;
  d.rate_min = 0.2;
  d.rate_max = 1.0;
  d.torso_disturbance = 0.05;
  return d;
}

/// The first n starts of the distribution that lie on the near side of every terminal guard
/// (the distribution's starts are a prefix-stable stream: drawing more keeps the first ones).
std::vector<X> workload(const Sys& sys, long n, std::uint64_t seed) {
  const auto& c = sys.config();
  const analysis::StartDistribution d = bench_distribution();
  for (std::size_t m = static_cast<std::size_t>(n);; m *= 2) {
    const auto starts = analysis::sample_starts(d, c.shape.qbar, c.q5_max, m, seed);
    std::vector<X> xs;
    for (const auto& s : starts) {
      const X x = analysis::start_state(sys, s);
      if (guard_beyond(sys, 0.0, x, GuardsChecked::TerminalOnly) >= 0) continue;
      require_initial_state(sys, 0.0, x, "a bench start");
      xs.push_back(x);
      if (static_cast<long>(xs.size()) == n) return xs;
    }
    SWC_CHECK(m < (std::size_t{1} << 30), "the bench's starts are nearly all beyond a guard");
  }
}

}  // namespace

int run_five_link_swc_bench(const FiveLinkBenchArgs& a, const CLI::App& cmd, const Context& ctx) {
  const IntegratorOptions base =
      bench_peer::checked_options(a.n, a.cvodes_n, a.cvodes_rtol, a.t_end, a.rtol, a.atol, a.out);

  const Sys sys(bench_config(cmd));  // validates
  const auto x0 = workload(sys, a.n, a.seed);
  const std::span<const X> all(x0);
  const int cores = resolve_threads(0);
  const int width = resolve_batch_width(0);
  const analysis::StartDistribution d = bench_distribution();

  std::printf(
      "swc bench --system five_link_swc: the five-link robot (data/models/skipper.json = "
      "FiveLinkParams{}) under SWC,\n  exact output zeroing Kp=%g Kd=%g, qbar=%g, torso speed "
      "law with integral action (Gamma1=%g, Gamma_I=%g), xdot_d=%g m/s;\n  starts: walking "
      "forward on the zero manifold, |q1| <= %g qbar, |qd1| in [%g, %g] rad/s, torso |d5| <= "
      "%g rad,\n  legs D=%g m (analysis/speed_convergence.h, std::mt19937_64 seed %llu; starts "
      "beyond a terminal guard skipped);\n  t in [0, %g] s; n = %ld; DOP853 rtol=%g atol=%g\n",
      kKp, kKd, kQbar, sys.config().gamma1, sys.config().gamma_i, kSpeed, d.q1_fraction, d.rate_min,
      d.rate_max, d.torso_disturbance, d.leg_disturbance, static_cast<unsigned long long>(a.seed),
      a.t_end, a.n, a.rtol, a.atol);
  bench_peer::print_machine(cores, width);
  std::fflush(stdout);

  // The error set: cvodes_n starts spread over the n, and their reference.
  const auto es = bench_peer::make_error_set(sys, all, a.cvodes_n, base);
  std::vector<Run> runs_all;
  const Figure all_cores =
      bench_peer::time_batch(sys, all, base, 0, 0, "batched_all_cores", es, &runs_all);
  const Figure one_core =
      bench_peer::time_batch(sys, all, base, 1, 0, "batched_1_core", es, nullptr);

  // What the runs did (the convergence study's classification).
  const analysis::SettlingCriterion crit;
  std::array<long, analysis::kNumSpeedOutcomes> outcomes{};
  long exchanges = 0;
  double t_sum = 0;
  for (const auto& r : runs_all) {
    const auto rec = analysis::classify_speed_run(r, kSpeed, crit);
    ++outcomes[static_cast<int>(rec.outcome)];
    exchanges += rec.exchanges;
    t_sum += r.t_final;
  }
  std::string outcome_line;
  for (int o = 0; o < analysis::kNumSpeedOutcomes; ++o)
    if (outcomes[o] > 0)
      outcome_line += fmt::format("{}{} {}", outcome_line.empty() ? "" : ", ", outcomes[o],
                                  analysis::to_string(static_cast<analysis::SpeedOutcome>(o)));
  const double nd = static_cast<double>(a.n);
  std::printf(
      "workload: %s (%d steps within %g%% of xdot_d); %.1f exchanges, %.0f accepted steps and "
      "%.3f s simulated per trajectory\n",
      outcome_line.c_str(), crit.steps, 100.0 * crit.rel_tol, static_cast<double>(exchanges) / nd,
      static_cast<double>(all_cores.steps) / nd, t_sum / nd);
  const bench_peer::Comparison cmp =
      bench_peer::compare_with_cvodes(sys, es, base, a.cvodes_rtol, all_cores, one_core,
                                      "all 16 states (controller states included)");
  const Figure& peer = cmp.peer_figure();

  // Rates and fraction of peak of the batched all-core run.
  std::printf(
      "\nrates (batched, all cores): %.4g accepted steps/s, %.4g rhs evaluations/s (1 core: "
      "%.4g, %.4g)\n",
      all_cores.steps_per_s(), all_cores.rhs_per_s(), one_core.steps_per_s(), one_core.rhs_per_s());
  const bench_peak::PeakReport pk = bench_peak::report_fraction_of_peak(
      "batched, all cores", bench_count::count_rhs(sys, x0[0]), static_cast<double>(all_cores.rhs),
      all_cores.seconds, all_cores.cpu_seconds, width, cores);
  const double r_peer = bench_peer::peer_ratios(peer, all_cores, one_core).wall_all_cores;
  const double ceil_peer = bench_peak::cvodes_ratio_ceiling(r_peer, pk.fraction);
  std::printf(
      "  peer / batched all cores ceiling: %.1fx (the ratio %.1fx / the trig-weighted fraction: "
      "the batched run's\n  counted rhs work at the measured peak, nothing else costing time)\n",
      ceil_peer, r_peer);
  std::printf("\nload average at end %s\n", bench_util::load_average().c_str());

  if (!a.out.empty()) {
    io::Provenance prov{ctx.command_line, io::to_json(sys.config().model),
                        registry::five_link_swc_provenance(sys, base)};
    prov.extra.push_back(fmt::format(
        "bench: five_link_swc, torso law, xdot_d={}, forward starts |qd1| in [{}, {}], seed {}, "
        "t_end={}",
        kSpeed, d.rate_min, d.rate_max, a.seed, a.t_end));
    prov.extra.push_back(bench_peer::machine_provenance(cores, width));
    io::CsvWriter w(a.out, prov);
    w.header({"figure", "method", "n", "value", "unit"});
    for (const Figure* f : {&all_cores, &one_core}) {
      bench_peer::csv_rows(w, *f, all_cores.per_traj());
      w.row({"steps_per_s", f->name, f->n, f->steps_per_s(), "1/s"});
      w.row({"rhs_per_s", f->name, f->n, f->rhs_per_s(), "1/s"});
    }
    for (const auto& f : cmp.sweep) bench_peer::csv_rows(w, f, all_cores.per_traj());
    bench_peer::csv_peer_rows(w, cmp.peer, peer, all_cores, one_core, a.n);
    for (int o = 0; o < analysis::kNumSpeedOutcomes; ++o)
      w.row({fmt::format("outcome_{}", analysis::to_string(static_cast<analysis::SpeedOutcome>(o))),
             "batched_all_cores", a.n, static_cast<double>(outcomes[o]), "runs"});
    w.row({"exchanges_per_trajectory", "batched_all_cores", a.n,
           static_cast<double>(exchanges) / nd, ""});
    bench_peak::csv_rows(w, a.n, pk);
    w.row({"ceiling_ratio_peer_over_batched_all_cores", peer.name, a.n, ceil_peer, "x"});
    w.commit();
    std::printf("wrote %s\n", a.out.c_str());
  }
  return kExitOk;
}

}  // namespace swc::cli
