#include "verify.h"

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <string>

#include "run_control.h"
#include "swc/analysis/theorems.h"
#include "swc/core/error.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"

namespace swc::cli {
namespace {

struct VerifyArgs {
  ModelArgs model;
  analysis::TheoremOptions o;
  std::string dynamics = "both";
  std::string out;
};

int run(VerifyArgs a, const Context& ctx) {
  a.o.model = load_model(a.model);
  if (a.dynamics != "both" && a.dynamics != "reduced" && a.dynamics != "full")
    throw InvalidArgument("dynamics = " + a.dynamics +
                          " is invalid: expected reduced, full or both");
  a.o.reduced = a.dynamics != "full";
  a.o.full = a.dynamics != "reduced";
  a.o.validate();
  require_outputs({{"--out", a.out}}, {{"--model", a.model.file}});

  const auto t0 = std::chrono::steady_clock::now();
  const analysis::TheoremReport rep = analysis::verify_theorems(a.o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!a.out.empty()) {
    io::CsvWriter w(a.out, {ctx.command_line,
                            io::to_json(a.o.model),
                            {fmt::format("qbar: {:.17g}", a.o.qbar),
                             fmt::format("samples: {} per region, seed {}", a.o.samples, a.o.seed),
                             fmt::format("rtol: {:.3g}, atol: {:.3g}", a.o.rtol, a.o.atol)}});
    // The wall time of each check is not a result (it differs between any two runs): it goes
    // into the provenance, so that the data rows of any two runs with the same arguments are
    // byte-identical (resumed, or on any number of processes).
    std::string times;
    for (const auto& c : rep.checks)
      times += fmt::format("{}{:.3f}", times.empty() ? "" : ",", c.seconds);
    w.comment("seconds per check (row order): " + times);
    w.header({"theorem", "model", "claim", "samples", "passed", "failed_runs", "max_value",
              "tolerance", "ok", "events", "worst"});
    for (const auto& c : rep.checks)
      w.row({c.theorem, c.model, c.claim, c.samples, c.passed, c.failed_runs, c.max_value,
             c.tolerance, c.ok() ? 1 : 0, c.events, c.worst});
    w.commit();
  }
  for (const auto& c : rep.checks)
    fmt::print(stderr, "swc verify: Theorem {} {:7} {:34} {:>5}/{:<5} {} max {:.3e} (tol {:.0e})\n",
               c.theorem, c.model, c.claim, c.passed, c.samples, c.ok() ? "pass" : "FAIL",
               c.max_value, c.tolerance);
  int failed = 0;
  for (const auto& c : rep.checks) failed += !c.ok();
  fmt::print(stderr, "swc verify: {} of {} checks passed in {:.2f} s{}{}\n",
             static_cast<int>(rep.checks.size()) - failed, rep.checks.size(), secs,
             a.out.empty() ? "" : "; wrote ", a.out);
  for (const auto& c : rep.checks)
    if (!c.ok())
      fmt::print(stderr, "swc verify: FAILED Theorem {} {} {}: worst {}\n", c.theorem, c.model,
                 c.claim, c.worst);
  return rep.all_passed() ? kExitOk : kExitNumerical;
}

}  // namespace

void add_verify_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Check Theorems 3.1 (ideal reset: M_i1 returns after one exchange, M_i2 after two) and 3.2 "
      "(impact: H_c piecewise constant and non-increasing, convergence to L+, accumulation time) "
      "on random states of the reduced and the full model under exact SWC.");
  cmd->footer(
      "Example: swc verify --model data/models/fig3.json --qbar 0.3 --samples 1000 --out "
      "verify.csv\n"
      "Regions (derived): M_i1 = {|q| <= qbar, H_c > G}, M_i2 = {|q| <= qbar, H_c < G}, "
      "separatrix p_c^2 = 2 M_c G (1 - cos q).\n"
      "Columns: theorem,model,claim,samples,passed,failed_runs,max_value,tolerance,ok,events,"
      "worst; the time of each check is the comment line '# seconds per check (row order): "
      "...'.\n"
      "Exit codes: 0 every check passed; 1 some check failed (file still written); 2 bad input; "
      "3 internal error.");
  add_model_options(*cmd, a->model);
  auto& o = a->o;
  cmd->add_option("--qbar", o.qbar, "Switching angle [rad], 0 < qbar < pi/4")
      ->capture_default_str();
  cmd->add_option("--samples", o.samples, "Random states per region and check (>= 1)")
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "Random seed (std::mt19937_64)")->capture_default_str();
  cmd->add_option("--dynamics", a->dynamics, "Which model: reduced, full or both")
      ->capture_default_str();
  cmd->add_option("--margin", o.margin,
                  "Relative distance of the samples from the separatrix, L+ and turning points")
      ->capture_default_str();
  cmd->add_option("--return-tol", o.return_tol, "Theorem 3.1 return residual tolerance")
      ->capture_default_str();
  cmd->add_option("--energy-tol", o.energy_tol, "Theorem 3.2 H_c tolerance (relative to G)")
      ->capture_default_str();
  cmd->add_option("--limit-tol", o.limit_tol, "Theorem 3.2 distance to L+ tolerance")
      ->capture_default_str();
  cmd->add_option("--accumulation-tol", o.accumulation_tol,
                  "Theorem 3.2 accumulation time tolerance [s]")
      ->capture_default_str();
  cmd->add_option("--tmax", o.t_max, "Time budget per run [s]")->capture_default_str();
  cmd->add_option("--rtol", o.rtol, "Relative tolerance")->capture_default_str();
  cmd->add_option("--atol", o.atol, "Absolute tolerance")->capture_default_str();
  cmd->add_option("--threads", o.threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--out", a->out, "Output CSV (one row per check)")->type_name("FILE");
  auto rc = std::make_shared<RunControl>();
  add_run_control_options(*cmd, *rc);
  cmd->callback([a, rc, cmd, &ctx, exit_code] {
    *exit_code = run_in_session(*cmd, *rc, a->out, [&] { return run(*a, ctx); });
  });
}

}  // namespace swc::cli
