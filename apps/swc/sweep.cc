#include "sweep.h"

#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "run_control.h"
#include "swc/analysis/sweep.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"

namespace swc::cli {
namespace {

struct SweepArgs {
  ModelArgs model;
  SwcGains gains;
  std::string controller = "swc-pd";
  std::string qbar_range = "0.1:0.5:5", q_frac = "-0.9:0.9:9", pc = "-3:3:13";
  analysis::SweepOptions o;
  std::string out;
};

int run(SweepArgs a, const Context& ctx) {
  const CompassParams P = load_model(a.model);
  require(std::isfinite(a.gains.kp) && a.gains.kp > 0.0, "kp", a.gains.kp, "kp > 0 [N m/rad]");
  require(std::isfinite(a.gains.kd) && a.gains.kd >= 0.0, "kd", a.gains.kd, "kd >= 0 [N m s/rad]");
  a.o.qbar = analysis::parse_axis(a.qbar_range, "--qbar-range");
  a.o.q_frac = analysis::parse_axis(a.q_frac, "--q-frac");
  a.o.pc = analysis::parse_axis(a.pc, "--pc");
  a.o.controller = a.controller == "swc-exact" ? ControllerKind::SwcExact : ControllerKind::SwcPd;
  a.o.validate();
  require_outputs({{"--out", a.out}}, {{"--model", a.model.file}});

  const auto pts = analysis::sweep_qbar(P, a.gains, a.o);
  std::vector<std::string> notes = {
      fmt::format("controller: {} (contraction_pd, dHc_pd, impact_loss_pd: swc-pd), reset: impact, "
                  "kp = {:.17g}, kd = {:.17g}, mu = {:.17g}, "
                  "tmax = {:.17g}",
                  a.controller, a.gains.kp, a.gains.kd, a.o.region.mu, a.o.region.tmax),
      fmt::format("reference state on the manifold: q0 = {:.17g} rad, pc0 = {:.17g} kg m^2/s; "
                  "class grid q = f qbar, f on {}, pc on {}",
                  a.o.q0, a.o.pc0, a.q_frac, a.pc),
      fmt::format("disturbance search: dpc in [0, {:.17g}], dy in [0, {:.17g}], {} points x {} "
                  "rounds; *_capped = 1: safe up to the end of the range",
                  a.o.dpc_max, a.o.dy_max, a.o.search_points, a.o.search_rounds)};
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(P), notes});
  std::vector<std::string> cols = {"qbar",
                                   "contraction_closed_form",
                                   "contraction_exact",
                                   "contraction_pd",
                                   "dHc_closed_form",
                                   "dHc_pd",
                                   "impact_loss_pd",
                                   "ref_class",
                                   "ref_forward_steps",
                                   "ref_stop_time",
                                   "ref_amplitude"};
  for (int c = 0; c < analysis::kNumRegionClasses; ++c)
    cols.push_back(std::string("frac_") +
                   analysis::to_string(static_cast<analysis::RegionClass>(c)));
  for (const char* s :
       {"safe_fraction", "grid_runs", "dpc_plus", "dpc_minus", "dy_plus", "dy_minus",
        "dpc_plus_capped", "dpc_minus_capped", "dy_plus_capped", "dy_minus_capped", "status"})
    cols.push_back(s);
  w.header(cols);
  int failures = 0;
  for (const auto& p : pts) {
    std::vector<io::CsvCell> cells = {p.qbar,
                                      p.contraction_closed_form,
                                      p.contraction_exact,
                                      p.contraction_pd,
                                      p.dHc_closed_form,
                                      p.dHc_pd,
                                      p.impact_loss_pd,
                                      analysis::to_string(p.reference.cls),
                                      p.reference.forward_steps,
                                      p.reference.time,
                                      p.reference.amplitude};
    for (int c = 0; c < analysis::kNumRegionClasses; ++c)
      cells.emplace_back(p.grid.fraction(static_cast<analysis::RegionClass>(c)));
    cells.emplace_back(p.grid.safe_fraction());
    cells.emplace_back(p.grid.total);
    for (double d : {p.dpc_plus, p.dpc_minus, p.dy_plus, p.dy_minus}) cells.emplace_back(d);
    for (bool b : p.capped) cells.emplace_back(b ? 1 : 0);
    std::string status = p.status;
    for (char& ch : status)
      if (ch == ',' || ch == '"' || ch == '\n') ch = ';';
    cells.emplace_back(status);
    w.row(cells);
    if (p.grid.n[int(analysis::RegionClass::NumericalFailure)] > 0 ||
        p.reference.cls == analysis::RegionClass::NumericalFailure || !p.exchange_found)
      ++failures;
    fmt::print(stderr,
               "swc sweep: qbar = {:.4f}: contraction {:.6f} (closed form {:.6f}, exact {:.6f}), "
               "dHc {:.4f} J, reference {} after {} steps at t = {:.3f} s, safe {:.3f}, dpc +{:.3f}"
               "/-{:.3f}, dy +{:.3f}/-{:.3f}\n",
               p.qbar, p.contraction_pd, p.contraction_closed_form, p.contraction_exact, p.dHc_pd,
               analysis::to_string(p.reference.cls), p.reference.forward_steps, p.reference.time,
               p.grid.safe_fraction(), p.dpc_plus, p.dpc_minus, p.dy_plus, p.dy_minus);
  }
  w.commit();
  fmt::print(stderr, "swc sweep: {} values of qbar; wrote {}\n", pts.size(), a.out);
  if (failures > 0) {
    fmt::print(stderr,
               "swc sweep: {} values with numerical failures or without an exchange (see status "
               "and the frac_numerical_failure column)\n",
               failures);
    return kExitNumerical;
  }
  return kExitOk;
}

}  // namespace

void add_sweep_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Sweep the switching angle qbar (full model, PD of eq. 22, impact R1): contraction of p_c "
      "per "
      "exchange against cos(2 qbar), energy lost per step, steps and time to stop, class fractions "
      "of a grid, largest safe disturbances in p_c and y.");
  cmd->footer(
      "Example: swc sweep --model data/models/fig3.json --qbar-range 0.1:0.5:5 --out sweep.csv\n"
      "One row per qbar; definitions in lib/include/swc/analysis/sweep.h.\n"
      "Exit codes: 0 done; 1 some runs failed numerically (rows kept); 2 bad input; 3 internal "
      "error.");
  add_model_options(*cmd, a->model);
  cmd->add_option("--controller", a->controller,
                  "Controller of the reference run, the class grid and the disturbance search: "
                  "swc-pd (PD of eq. 22) or swc-exact (exact output zeroing)")
      ->check(CLI::IsMember({"swc-pd", "swc-exact"}))
      ->capture_default_str();
  cmd->add_option("--kp", a->gains.kp, "Proportional gain [N m/rad]")->capture_default_str();
  cmd->add_option("--kd", a->gains.kd, "Derivative gain [N m s/rad]")->capture_default_str();
  cmd->add_option("--qbar-range", a->qbar_range, "Switching angles A:B:N [rad], 0 < qbar < pi/4")
      ->capture_default_str();
  cmd->add_option("--q0", a->o.q0, "Reference state: q [rad]")->capture_default_str();
  cmd->add_option("--pc0", a->o.pc0, "Reference state: p_c [kg m^2/s], > 0")->capture_default_str();
  cmd->add_option("--q-frac", a->q_frac, "Class grid: q = f qbar, f on A:B:N, |f| < 1")
      ->capture_default_str();
  cmd->add_option("--pc", a->pc, "Class grid: p_c on A:B:N [kg m^2/s]")->capture_default_str();
  cmd->add_option("--dpc-max", a->o.dpc_max, "Disturbance search range in p_c [kg m^2/s]")
      ->capture_default_str();
  cmd->add_option("--dy-max", a->o.dy_max, "Disturbance search range in y [rad]")
      ->capture_default_str();
  cmd->add_option("--search-points", a->o.search_points, "Points per search round, >= 3")
      ->capture_default_str();
  cmd->add_option("--search-rounds", a->o.search_rounds, "Search rounds, >= 1")
      ->capture_default_str();
  cmd->add_option("--mu", a->o.region.mu, "Friction coefficient, > 0")->capture_default_str();
  cmd->add_option("--tmax", a->o.region.tmax, "End time of every run [s]")->capture_default_str();
  cmd->add_option("--threads", a->o.region.threads, "Worker threads, 0 = all cores")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output CSV, one row per qbar")->required()->type_name("FILE");
  auto rc = std::make_shared<RunControl>();
  add_run_control_options(*cmd, *rc);
  cmd->callback([a, rc, cmd, &ctx, exit_code] {
    *exit_code = run_in_session(*cmd, *rc, a->out, [&] { return run(*a, ctx); });
  });
}

}  // namespace swc::cli
