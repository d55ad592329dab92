#include "optimize.h"

#include <fmt/format.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "swc/analysis/design.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/io/number.h"

namespace swc::cli {
namespace {

struct OptimizeArgs {
  ModelArgs model;
  std::string qbar_bounds = "0.1:0.5", kp_bounds = "5:800", kd_bounds = "0.2:80",
              start = "0.3,100,4", q_frac = "-0.8:0.8:5", pc = "-2.5:2.5:7";
  analysis::DesignOptions o;
  std::string algorithm = "cobyla";  ///< --algorithm, parsed once into o.algorithm
  std::string out, history_out;
};

std::vector<double> parse_list(const std::string& text, char sep, std::size_t n,
                               const std::string& option, const std::string& form) {
  std::vector<double> v;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t e = text.find(sep, pos);
    const std::string s = text.substr(pos, e == std::string::npos ? std::string::npos : e - pos);
    const auto x = io::to_double(s);
    if (!x)
      throw InvalidArgument(option + " = '" + text + "' is invalid: expected " + form +
                            " with finite numbers");
    v.push_back(*x);
    if (e == std::string::npos) break;
    pos = e + 1;
  }
  if (v.size() != n)
    throw InvalidArgument(option + " = '" + text + "' is invalid: expected " + form);
  return v;
}

int run(OptimizeArgs a, const Context& ctx) {
  const CompassParams P = load_model(a.model);
  const auto alg = analysis::parse_design_algorithm(a.algorithm);
  if (!alg)
    throw InvalidArgument("--algorithm = " + a.algorithm + ": expected cobyla, bobyqa or sbplx");
  a.o.algorithm = *alg;
  const auto qb = parse_list(a.qbar_bounds, ':', 2, "--qbar-bounds", "LO:HI");
  const auto kp = parse_list(a.kp_bounds, ':', 2, "--kp-bounds", "LO:HI");
  const auto kd = parse_list(a.kd_bounds, ':', 2, "--kd-bounds", "LO:HI");
  const auto st = parse_list(a.start, ',', 3, "--start", "QBAR,KP,KD");
  a.o.lower = {qb[0], kp[0], kd[0]};
  a.o.upper = {qb[1], kp[1], kd[1]};
  a.o.start = {st[0], st[1], st[2]};
  a.o.q_frac = analysis::parse_axis(a.q_frac, "--q-frac");
  a.o.pc = analysis::parse_axis(a.pc, "--pc");
  a.o.validate();
  require_outputs({{"--out", a.out}, {"--history-out", a.history_out}},
                  {{"--model", a.model.file}});

  const analysis::DesignResult r = analysis::optimize_design(P, a.o);
  const std::vector<std::string> notes = {
      fmt::format("maximise the safe fraction of the grid q = f qbar (f on {}), p_c on {}, "
                  "subject to max |tau| <= tau_max = {:.17g} N m; algorithm {}, {} evaluations at "
                  "most; mu = {:.17g}, tmax = {:.17g}",
                  a.q_frac, a.pc, a.o.tau_max, analysis::to_string(a.o.algorithm),
                  a.o.max_evaluations, a.o.region.mu, a.o.region.tmax),
      fmt::format("bounds qbar [{}], kp [{}], kd [{}], start ({})", a.qbar_bounds, a.kp_bounds,
                  a.kd_bounds, a.start)};
  const std::vector<std::string> eval_cols = {"qbar",          "kp",          "kd",
                                              "safe_fraction", "max_abs_tau", "feasible"};
  if (!a.history_out.empty()) {
    io::CsvWriter h(a.history_out, {ctx.command_line, io::to_json(P), notes});
    std::vector<std::string> cols = {"evaluation"};
    cols.insert(cols.end(), eval_cols.begin(), eval_cols.end());
    cols.push_back("objective");
    for (int c = 0; c < analysis::kNumRegionClasses; ++c)
      cols.push_back(std::string("n_") +
                     analysis::to_string(static_cast<analysis::RegionClass>(c)));
    h.header(cols);
    for (const auto& e : r.history) {
      std::vector<io::CsvCell> cells = {
          e.index,    e.qbar, e.kp, e.kd, e.safe_fraction, e.max_abs_tau, e.feasible ? 1 : 0,
          e.objective};
      for (int c = 0; c < analysis::kNumRegionClasses; ++c) cells.emplace_back(e.counts.n[c]);
      h.row(cells);
    }
    h.commit();
  }
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(P), notes});
  std::vector<std::string> cols = eval_cols;
  for (const char* s : {"evaluations", "nlopt_code", "status", "ok"}) cols.push_back(s);
  w.header(cols);
  w.row({r.qbar, r.kp, r.kd, r.safe_fraction, r.max_abs_tau, r.found_feasible ? 1 : 0,
         static_cast<int>(r.history.size()), r.nlopt_code, r.status, r.ok ? 1 : 0});
  w.commit();
  fmt::print(stderr,
             "swc optimize: {} after {} evaluations: qbar = {:.4f}, kp = {:.1f}, kd = {:.2f}, safe "
             "fraction {:.4f}, max |tau| {:.2f} N m ({}feasible); wrote {}{}\n",
             r.status, r.history.size(), r.qbar, r.kp, r.kd, r.safe_fraction, r.max_abs_tau,
             r.found_feasible ? "" : "not ", a.out,
             a.history_out.empty() ? "" : " and " + a.history_out);
  return r.ok ? kExitOk : kExitNumerical;
}

}  // namespace

void add_optimize_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<OptimizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "optimize",
      "Choose qbar, kp and kd of SWC with the PD of eq. (22) to maximise the safe (no fall, no "
      "contact loss, no slip) fraction of a grid of initial states under a torque bound, with a "
      "derivative-free NLopt method.");
  cmd->footer(
      "Example: swc optimize --model data/models/fig3.json --tau-max 40 --max-evals 20 --out "
      "design.csv --history-out design_history.csv\n"
      "Result columns: qbar,kp,kd,safe_fraction,max_abs_tau,feasible,evaluations,nlopt_code,status,"
      "ok. History: one row per evaluation. Definitions: lib/include/swc/analysis/design.h.\n"
      "Exit codes: 0 NLopt finished and a feasible design was found; 1 NLopt failed or no "
      "evaluated design met the torque bound (files still written); 2 bad input; 3 internal "
      "error.");
  add_model_options(*cmd, a->model);
  cmd->add_option("--qbar-bounds", a->qbar_bounds, "LO:HI [rad], 0 < LO < HI < pi/4")
      ->capture_default_str();
  cmd->add_option("--kp-bounds", a->kp_bounds, "LO:HI [N m/rad], 0 < LO < HI")
      ->capture_default_str();
  cmd->add_option("--kd-bounds", a->kd_bounds, "LO:HI [N m s/rad], 0 < LO < HI")
      ->capture_default_str();
  cmd->add_option("--start", a->start, "QBAR,KP,KD starting point inside the bounds")
      ->capture_default_str();
  cmd->add_option("--tau-max", a->o.tau_max, "Torque bound on max |tau| along the runs [N m]")
      ->capture_default_str();
  cmd->add_option("--algorithm", a->algorithm,
                  "cobyla (torque bound as a constraint), bobyqa or sbplx (as a penalty)")
      ->check(CLI::IsMember({"cobyla", "bobyqa", "sbplx"}))
      ->capture_default_str();
  cmd->add_option("--max-evals", a->o.max_evaluations, "Evaluations at most, >= 1")
      ->capture_default_str();
  cmd->add_option("--penalty", a->o.penalty, "Weight of the torque excess (bobyqa, sbplx)")
      ->capture_default_str();
  cmd->add_option("--q-frac", a->q_frac, "Design grid: q = f qbar, f on A:B:N")
      ->capture_default_str();
  cmd->add_option("--pc", a->pc, "Design grid: p_c on A:B:N [kg m^2/s]")->capture_default_str();
  cmd->add_option("--mu", a->o.region.mu, "Friction coefficient, > 0")->capture_default_str();
  cmd->add_option("--tmax", a->o.region.tmax, "End time of every run [s]")->capture_default_str();
  cmd->add_option("--threads", a->o.region.threads, "Worker threads, 0 = all cores")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Result CSV (one row)")->required()->type_name("FILE");
  cmd->add_option("--history-out", a->history_out, "History CSV, one row per evaluation")
      ->type_name("FILE");
  cmd->callback([a, &ctx, exit_code] { *exit_code = run(*a, ctx); });
}

}  // namespace swc::cli
