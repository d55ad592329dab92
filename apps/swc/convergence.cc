#include "convergence.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_util.h"
#include "simulate_five_link_swc.h"
#include "swc/analysis/speed_convergence.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/validate.h"
#include "swc/integrate/batch.h"
#include "swc/io/atomic_file.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/io/number.h"
#include "swc/registry/five_link_swc_run.h"
#include "swc/registry/registry.h"

namespace swc::cli {
namespace {

using analysis::SpeedOutcome;
using Sys = FiveLinkSwcSystem;

struct ConvergenceArgs {
  ModelArgs model;
  std::string controller = "swc-exact";
  double qbar = 0.25, kp = 400.0, kd = 40.0;
  FiveLinkSwcArgs swc;
  std::string law = "all";
  long n = 10000;
  unsigned long long seed = 1;
  std::string mix = "0.2,0.4,0.4", rate_range;
  analysis::StartDistribution dist;
  analysis::ConvergenceOptions o;
  std::string out, summary_out;
};

/// Parses "a,b,c" into three finite numbers (the kind weights), naming --mix.
std::array<double, 3> parse_mix(const std::string& text) {
  const auto v = parse_state(text, "--mix", {"standstill", "forward", "backward"});
  return {v[0], v[1], v[2]};
}

/// Parses "A:B" (two finite numbers), naming the option.
std::array<double, 2> parse_range(const std::string& text, const std::string& option) {
  const auto c = text.find(':');
  const auto bad = [&] {
    return InvalidArgument(option + " = '" + text +
                           "' is invalid: expected MIN:MAX, two finite "
                           "numbers");
  };
  if (c == std::string::npos || text.find(':', c + 1) != std::string::npos) throw bad();
  const auto a = io::to_double(text.substr(0, c)), b = io::to_double(text.substr(c + 1));
  if (!a || !b || !std::isfinite(*a) || !std::isfinite(*b)) throw bad();
  return {*a, *b};
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

struct LawResult {
  std::string name;
  std::vector<analysis::ConvergenceRecord> records;
  analysis::ConvergenceSummary summary;
  analysis::ConvergenceRunInfo info;
  double wall = 0.0, cpu = 0.0;
  long integrated = 0;
};

/// Every law's closed loop and the starts, validated before anything runs.
struct Plan {
  std::vector<std::string> laws;
  std::vector<Sys> systems;  ///< one per law
  std::vector<analysis::ConvergenceStart> starts;
};

Plan plan(ConvergenceArgs& a, const io::ModelSpec& spec, const CLI::App& cmd) {
  registry::require_entry(registry::kind_of(spec), registry::Command::Convergence, a.controller);
  // Each law keeps a record (its final state included) per start: at most 1e6 starts.
  require(a.n >= 1 && a.n <= 1'000'000, "--n", static_cast<double>(a.n), "1 <= n <= 1e6 starts");
  require(std::isfinite(a.swc.speed) && a.swc.speed != 0.0, "--speed", a.swc.speed,
          "a finite commanded speed != 0 [m/s] (the settling criterion is relative to it)");
  Plan p;
  p.laws = a.law == "all" ? std::vector<std::string>{"torso", "leg", "both"}
                          : std::vector<std::string>{a.law};
  const auto mix = parse_mix(a.mix);
  a.dist.standstill_weight = mix[0];
  a.dist.forward_weight = mix[1];
  a.dist.backward_weight = mix[2];
  if (!a.rate_range.empty()) {
    const auto r = parse_range(a.rate_range, "--rate-range");
    a.dist.rate_min = r[0];
    a.dist.rate_max = r[1];
  }
  const FiveLinkSwcRunArgs ra{a.controller,      "",  a.model.file, a.qbar, a.kp, a.kd,
                              IntegrationArgs{}, 0.0, "",           "",     ""};
  for (const auto& law : p.laws) {
    FiveLinkSwcArgs s = a.swc;
    s.speed_control = law;
    p.systems.emplace_back(five_link_swc_config(s, ra, spec, cmd, "swc convergence"));
  }
  const auto& c0 = p.systems.front().config();
  a.dist.validate(c0.q5_max);
  a.o.validate();
  require_outputs({{"--out", a.out}, {"--summary-out", a.summary_out}},
                  {{"--model", a.model.file}});
  p.starts =
      analysis::sample_starts(a.dist, c0.shape.qbar, c0.q5_max, static_cast<std::size_t>(a.n),
                              static_cast<std::uint64_t>(a.seed));
  return p;
}

/// One law over every start, timed, with its one-line report.
LawResult run_law(const std::string& name, const Sys& sys,
                  const std::vector<analysis::ConvergenceStart>& starts,
                  const analysis::ConvergenceOptions& o) {
  using namespace bench_util;
  LawResult lr;
  lr.name = name;
  const auto t0 = Clock::now();
  const double c_start = process_cpu_seconds();
  lr.records = analysis::run_convergence(sys, starts, o, &lr.info);
  lr.wall = seconds_since(t0);
  lr.cpu = process_cpu_seconds() - c_start;
  lr.summary = analysis::summarise(lr.records, starts);
  for (const auto& r : lr.records) lr.integrated += r.integrated ? 1 : 0;
  const auto& s = lr.summary;
  std::string line = fmt::format("swc convergence: {} law, {} starts:", lr.name, s.n);
  for (int k = 0; k < analysis::kNumSpeedOutcomes; ++k)
    line += fmt::format(" {} {:.4f}", analysis::to_string(static_cast<SpeedOutcome>(k)),
                        s.fraction(static_cast<SpeedOutcome>(k)));
  line += fmt::format(
      "; settling time median {:.3g} s, 90% {:.3g} s, max {:.3g} s; {:.1f} s "
      "wall, {:.1f} s CPU (width {}, {} threads, {:.0f} runs/s)",
      s.settling_median, s.settling_p90, s.settling_max, lr.wall, lr.cpu, lr.info.width,
      lr.info.threads, static_cast<double>(lr.integrated) / std::max(lr.wall, 1e-9));
  fmt::print(stderr, "{}\n", line);
  return lr;
}

/// The provenance of the table: the first law's loop, the start distribution, the criterion.
io::Provenance provenance(const ConvergenceArgs& a, const Plan& p, const Context& ctx) {
  const Sys& sys = p.systems.front();
  io::Provenance prov{
      ctx.command_line, io::to_json(sys.config().model),
      registry::five_link_swc_provenance(sys, analysis::convergence_integrator_options(a.o))};
  prov.extra.push_back(fmt::format(
      "starts: n {}, seed {} (std::mt19937_64), kinds standstill:forward:backward = {}, "
      "standstill lean |q5| <= {} rad, walking |q1| <= {} qbar, |qd1| in [{}, {}] rad/s, "
      "leg disturbance {} m, torso disturbance {} rad",
      a.n, a.seed, a.mix, format_double(a.dist.standstill_lean), format_double(a.dist.q1_fraction),
      format_double(a.dist.rate_min), format_double(a.dist.rate_max),
      format_double(a.dist.leg_disturbance), format_double(a.dist.torso_disturbance)));
  prov.extra.push_back(fmt::format(
      "criterion: {} consecutive steps with |X/s - xdot_d| <= {} |xdot_d|, xdot_d = {} m/s; "
      "laws {} (the speed control line above is the first law's)",
      a.o.criterion.steps, format_double(a.o.criterion.rel_tol), format_double(a.swc.speed),
      fmt::format("{}", fmt::join(p.laws, ", "))));
  return prov;
}

/// The table: one row per law and start (see convergence.h for the columns).
void write_rows(io::CsvWriter& w, const Plan& p, const std::vector<LawResult>& results) {
  w.header({"index",
            "law",
            "kind",
            "outcome",
            "settling_time",
            "confirmed_time",
            "held",
            "termination",
            "last_guard",
            "t_final",
            "exchanges",
            "forward_exchanges",
            "backward_exchanges",
            "last_speed",
            "q1",
            "qd1",
            "lean",
            "d3",
            "d4",
            "d5",
            "E0",
            "xdot0",
            "q5d_final",
            "v_final"});
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Sys& sys = p.systems[k];
    for (std::size_t i = 0; i < p.starts.size(); ++i) {
      const auto& s = p.starts[i];
      const auto& r = results[k].records[i];
      const auto x0 = analysis::start_state(sys, s);
      const five_link::State10<double> x10{x0[0], x0[1], x0[2], x0[3], x0[4],
                                           x0[5], x0[6], x0[7], x0[8], x0[9]};
      const std::string guard = r.last_guard < 0 ? "" : sys.guard(r.last_guard).name;
      w.row({static_cast<long>(i),
             results[k].name,
             analysis::to_string(s.kind),
             analysis::to_string(r.outcome),
             r.settling_time,
             r.confirmed_time,
             r.held ? 1 : 0,
             to_string(r.termination),
             guard,
             r.t_final,
             r.exchanges,
             r.forward,
             r.backward,
             r.last_speed,
             s.q1,
             s.qd1,
             s.lean,
             s.d3,
             s.d4,
             s.d5,
             five_link::energy(sys.robot(), x10),
             x0[Sys::kV],
             r.x_final[Sys::kQ5d],
             r.x_final[Sys::kV]});
    }
  }
}

/// One law's part of the JSON summary.
nlohmann::json law_json(const LawResult& lr) {
  const auto& s = lr.summary;
  nlohmann::json l;
  l["n"] = s.n;
  nlohmann::json counts, fractions;
  for (int o = 0; o < analysis::kNumSpeedOutcomes; ++o) {
    const auto oc = static_cast<SpeedOutcome>(o);
    counts[analysis::to_string(oc)] = s.counts[o];
    fractions[analysis::to_string(oc)] = s.fraction(oc);
  }
  l["counts"] = counts;
  l["fractions"] = fractions;
  nlohmann::json by_kind;
  for (int kk = 0; kk < analysis::kNumStartKinds; ++kk) {
    const auto& bk = s.by_start_kind[static_cast<std::size_t>(kk)];
    nlohmann::json kj;
    kj["n"] = bk.n;
    for (int o = 0; o < analysis::kNumSpeedOutcomes; ++o)
      kj[analysis::to_string(static_cast<SpeedOutcome>(o))] = bk.counts[o];
    by_kind[analysis::to_string(static_cast<analysis::StartKind>(kk))] = kj;
  }
  l["by_start_kind"] = by_kind;
  l["held_at_tmax"] = s.held;
  l["settling_time"] = {{"median", finite_or_null(s.settling_median)},
                        {"p90", finite_or_null(s.settling_p90)},
                        {"max", finite_or_null(s.settling_max)}};
  l["integrated"] = lr.integrated;
  l["wall_seconds"] = lr.wall;
  l["cpu_seconds"] = lr.cpu;
  l["width"] = lr.info.width;
  l["threads"] = lr.info.threads;
  l["trajectories_per_second"] = static_cast<double>(lr.integrated) / std::max(lr.wall, 1e-9);
  return l;
}

/// The JSON summary (--summary-out).
nlohmann::json summary_json(const ConvergenceArgs& a, const Plan& p,
                            const std::vector<LawResult>& results, const std::string& load_start,
                            const std::string& load_end, const Context& ctx) {
  using namespace bench_util;
  const auto& c0 = p.systems.front().config();
  nlohmann::json j;
  j["kind"] = "speed_convergence";
  j["command"] = ctx.command_line;
  j["model"] = nlohmann::json::parse(io::to_json(c0.model));
  j["controller"] = a.controller;
  j["qbar"] = c0.shape.qbar;
  j["speed"] = a.swc.speed;
  j["push"] = a.swc.push;
  j["n"] = a.n;
  j["seed"] = a.seed;
  j["tmax"] = a.o.tmax;
  j["rtol"] = a.o.rtol;
  j["atol"] = a.o.atol;
  j["criterion"] = {{"rel_tol", a.o.criterion.rel_tol}, {"steps", a.o.criterion.steps}};
  j["distribution"] = {{"standstill_weight", a.dist.standstill_weight},
                       {"forward_weight", a.dist.forward_weight},
                       {"backward_weight", a.dist.backward_weight},
                       {"standstill_lean", a.dist.standstill_lean},
                       {"q1_fraction", a.dist.q1_fraction},
                       {"rate_min", a.dist.rate_min},
                       {"rate_max", a.dist.rate_max},
                       {"leg_disturbance", a.dist.leg_disturbance},
                       {"torso_disturbance", a.dist.torso_disturbance}};
  j["machine"] = {{"cpu", cpu_model()},
                  {"cores", resolve_threads(0)},
                  {"load_average_start", load_start},
                  {"load_average_end", load_end}};
  double total_wall = 0.0;
  for (const auto& lr : results) {
    j["laws"][lr.name] = law_json(lr);
    total_wall += lr.wall;
  }
  j["total_wall_seconds"] = total_wall;
  return j;
}

int run(ConvergenceArgs a, const CLI::App& cmd, const Context& ctx) {
  const io::ModelSpec spec = load_model_spec(a.model);
  const Plan p = plan(a, spec, cmd);
  const std::string load_start = bench_util::load_average();
  std::vector<LawResult> results;
  for (std::size_t k = 0; k < p.laws.size(); ++k)
    results.push_back(run_law(p.laws[k], p.systems[k], p.starts, a.o));
  const std::string load_end = bench_util::load_average();

  int failures = 0;
  for (const auto& lr : results)
    failures +=
        static_cast<int>(lr.summary.counts[static_cast<int>(SpeedOutcome::NumericalFailure)]);
  io::CsvWriter w(a.out, provenance(a, p, ctx));
  write_rows(w, p, results);
  nlohmann::json j;
  if (!a.summary_out.empty()) j = summary_json(a, p, results, load_start, load_end, ctx);
  w.commit();
  std::vector<std::string> written{a.out};
  if (!a.summary_out.empty()) {
    io::write_text_atomic(a.summary_out, j.dump(2) + "\n");
    written.push_back(a.summary_out);
  }
  fmt::print(stderr, "swc convergence: load average {} at start, {} at end; wrote {}\n", load_start,
             load_end, fmt::format("{}", fmt::join(written, ", ")));
  if (failures > 0) {
    fmt::print(stderr,
               "swc convergence: {} runs ended in a numerical failure (outcome numerical_failure, "
               "rows kept)\n",
               failures);
    return kExitNumerical;
  }
  return kExitOk;
}

}  // namespace

void add_convergence_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<ConvergenceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convergence",
      "Global convergence of the speed-controlled five-link robot (Hyon & Emura Sec. IV): from n "
      "random starts (standstill, walking forward and backward, legs and torso disturbed), per "
      "speed law, the fraction that reaches the commanded speed, falls, lifts off, slips, stops "
      "or does none of these by tmax, and the settling times (batched integrator).");
  cmd->footer(
      "Example: swc convergence --model data/models/skipper.json --controller swc-exact "
      "--speed-control all "
      "--speed 0.5 --n 10000 --tmax 20 --seed 1 --out speed_convergence.csv --summary-out "
      "convergence.json\n"
      "Reached: --steps consecutive steps (exchange to exchange) with mean speed X/s within "
      "--rel-tol "
      "of the command; settling_time = the exchange ending the first of them. The distribution, "
      "the outcomes and the columns: docs/speed-convergence.md, "
      "lib/include/swc/analysis/speed_convergence.h.\n"
      "Exit codes: 0 every run classified; 1 some runs failed numerically (rows kept, outcome "
      "numerical_failure); 2 bad input (nothing written); 3 internal error.");
  add_model_options(*cmd, a->model);
  cmd->add_option("--controller", a->controller,
                  "Five-link SWC law: swc-exact (exact output zeroing) or swc-pd (PD of eq. 22)")
      ->check(CLI::IsMember({"swc-exact", "swc-pd"}))
      ->capture_default_str();
  cmd->add_option("--kp", a->kp, "swc-exact output gain Kp [1/s^2]")->capture_default_str();
  cmd->add_option("--kd", a->kd, "swc-exact output gain Kd [1/s]")->capture_default_str();
  cmd->add_option("--qbar", a->qbar, "Switching angle of SWC, 0 < qbar < pi/2 [rad]")
      ->capture_default_str();
  add_five_link_swc_options(*cmd, a->swc);
  // The laws and the starts are this command's own: --speed-control takes "all" too (and is
  // also spelled --law), the distribution replaces --lean0, and the criterion needs one constant
  // --speed.
  for (const char* name : {"--speed-control", "--speed-profile", "--lean0"})
    cmd->remove_option(cmd->get_option(name));
  cmd->add_option("--speed-control,--law", a->law,
                  "Speed law, as in swc simulate: torso (lean, eq. 21), leg (push-off, eqs. "
                  "19-20), both, or all (the three, one after the other); also spelled --law")
      ->check(CLI::IsMember({"torso", "leg", "both", "all"}))
      ->capture_default_str();
  cmd->add_option("--n", a->n, "Random starts per law, 1 <= n <= 1e6")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the starts (std::mt19937_64)")->capture_default_str();
  cmd->add_option("--mix", a->mix,
                  "Weights of the start kinds standstill,forward,backward (>= 0, sum > 0)")
      ->capture_default_str();
  cmd->add_option("--standstill-lean", a->dist.standstill_lean,
                  "Standstill starts: torso lean uniform in [-L, L] [rad], 0 <= L < q5_max")
      ->capture_default_str();
  cmd->add_option("--q1-fraction", a->dist.q1_fraction,
                  "Walking starts: q1 uniform in [-f qbar, f qbar], 0 <= f < 1")
      ->capture_default_str();
  cmd->add_option("--rate-range", a->rate_range,
                  "Walking starts: |qd1| uniform in MIN:MAX [rad/s] (default 0.2:2.5)")
      ->type_name("MIN:MAX");
  cmd->add_option("--leg-disturbance", a->dist.leg_disturbance,
                  "Leg-length disturbance D: q3 = r0 + U(-D, D), swing leg shortened by up to D "
                  "(more if the stance leg is shortened) [m], 0 <= D <= 0.05")
      ->capture_default_str();
  cmd->add_option("--torso-disturbance", a->dist.torso_disturbance,
                  "Walking starts: torso angle q5 uniform in [-T, T] [rad], 0 <= T < q5_max")
      ->capture_default_str();
  cmd->add_option("--tmax", a->o.tmax, "End time of every run [s]")->capture_default_str();
  cmd->add_option("--rel-tol", a->o.criterion.rel_tol,
                  "Relative speed tolerance of a step on speed, 0 < tol < 1")
      ->capture_default_str();
  cmd->add_option("--steps", a->o.criterion.steps, "Consecutive steps on speed, >= 1")
      ->capture_default_str();
  cmd->add_option("--rtol", a->o.rtol, "Relative tolerance (DOP853)")->capture_default_str();
  cmd->add_option("--atol", a->o.atol, "Absolute tolerance (DOP853)")->capture_default_str();
  cmd->add_option("--max-events", a->o.max_events, "Event budget per run")->capture_default_str();
  cmd->add_option("--threads", a->o.threads, "Worker threads; 0 = all cores")
      ->capture_default_str();
  cmd->add_option("--width", a->o.width,
                  "SIMD lanes: 0 widest available, 1 scalar (= swc simulate), 4 AVX2, 8 AVX-512")
      ->check(CLI::IsMember({0, 1, 4, 8}))
      ->capture_default_str();
  cmd->add_option("--block", a->o.block, "Runs held in memory at once (their events), >= 1")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output CSV, one row per start and law")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--summary-out", a->summary_out,
                  "Summary JSON: per law the counts, fractions, settling-time quantiles, wall and "
                  "CPU time, width, threads, runs per second")
      ->type_name("FILE");
  cmd->callback([a, cmd, &ctx, exit_code] { *exit_code = run(*a, *cmd, ctx); });
}

}  // namespace swc::cli
