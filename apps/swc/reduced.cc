#include "reduced.h"

#include <fmt/format.h>

#include <map>
#include <memory>
#include <string>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/reduced_system.h"
#include "swc/integrate/integrate.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"

namespace swc::cli {
namespace {

struct ReducedArgs {
  ModelArgs model;
  double qbar = 0.3;
  std::string reset = "impact";
  double q0 = -0.3, p0 = 1.5;
  IntegrationArgs run;
  double dt = 0.002;
  std::string out;
};

int run(const ReducedArgs& a, const Context& ctx) {
  const CompassParams P = load_model(a.model);
  if (a.reset != "ideal" && a.reset != "impact")
    throw InvalidArgument("reset = " + a.reset + " is invalid: expected ideal or impact");
  const ReducedSystemConfig cfg{reduced::ReducedParams::from(P),
                                a.reset == "ideal" ? ResetKind::Ideal : ResetKind::Impact, a.qbar};
  cfg.validate();
  require(std::isfinite(a.q0) && std::abs(a.q0) <= a.qbar, "q0", a.q0,
          "|q0| <= qbar = " + format_double(a.qbar) + " [rad]");
  require_finite("p0", a.p0);
  require(std::isfinite(a.dt) && a.dt >= 0.0, "dt", a.dt, "dt >= 0 [s] (0 = every step)");
  require_sample_interval("dt", a.dt, a.run.tmax);
  IntegratorOptions o = integration_options(a.run);
  o.output_dt = a.dt;
  o.validate();
  require_outputs({{"--out", a.out}}, {{"--model", a.model.file}});

  const ReducedSystem sys(cfg);
  const auto r = swc::integrate(sys, 0.0, {a.q0, a.p0}, o);
  const auto& R = cfg.params;
  std::string end = fmt::format("termination: {} at t = {:.17g}: {}", to_string(r.termination),
                                r.t_final, r.message);
  std::string acc = "accumulation: none";
  if (r.termination == Termination::StoppedAtLimitSet)
    acc = fmt::format("accumulation: t_inf = {:.17g} s, ratio {:.17g}, x_inf = ({:.17g}, {:.17g})",
                      r.accumulation_time, r.accumulation_ratio, r.accumulation_state[0],
                      r.accumulation_state[1]);
  if (!a.out.empty()) {
    io::CsvWriter w(a.out,
                    {ctx.command_line,
                     io::to_json(P),
                     {fmt::format("reduced SWC model: Mc = {:.17g} kg m^2, G = {:.17g} N m, qbar "
                                  "= {:.17g} rad, reset {}, separatrix p^2 = 2 Mc G (1 - cos q)",
                                  R.Mc, R.G, a.qbar, a.reset),
                      end, acc, fmt::format("events: {}", r.events.size())}});
    w.header({"t", "q", "p", "Hc"});
    for (std::size_t k = 0; k < r.t.size(); ++k)
      w.row({r.t[k], r.x[k][0], r.x[k][1], reduced::hamiltonian(R, r.x[k][0], r.x[k][1])});
    w.commit();
  }
  fmt::print(stderr, "swc reduced: {} at t={:g} after {} exchanges{}{}{}\n",
             to_string(r.termination), r.t_final, r.events.size(),
             r.termination == Termination::StoppedAtLimitSet ? "; " + acc : "",
             a.out.empty() ? "" : "; wrote ", a.out);
  return r.physical() ? kExitOk : kExitNumerical;
}

}  // namespace

void add_reduced_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<ReducedArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reduced",
      "Integrate the reduced SWC model (Prop. 3.1) on (q, p_c) with the leg exchange at |q| = "
      "qbar and write the phase trajectory (paper Fig. 4).");
  cmd->footer(
      "Example (paper Fig. 4): swc reduced --model data/models/fig3.json --qbar 0.3 --q0 -0.3 "
      "--p0 1.5 --reset impact --out fig4.csv\n"
      "Columns: t [s],q [rad],p [kg m^2/s],Hc [J].\n"
      "Exit codes: 0 physical outcome (reached_t_end, stopped_at_L+, zeno); 1 numerical failure "
      "(file still written); 2 bad input; 3 internal error.");
  add_model_options(*cmd, a->model);
  cmd->add_option("--qbar", a->qbar, "Switching angle [rad], 0 < qbar < pi/2")
      ->capture_default_str();
  cmd->add_option("--reset", a->reset, "ideal (R; also spelled mirror) or impact (R1)")
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"mirror", "ideal"}}))
      ->capture_default_str();
  cmd->add_option("--q0", a->q0, "Initial q [rad], |q0| <= qbar")->capture_default_str();
  cmd->add_option("--p0", a->p0, "Initial p_c [kg m^2/s]")->capture_default_str();
  a->run.tmax = 10.0;
  add_integration_options(*cmd, a->run, /*with_integrator=*/true, [&] {
    cmd->add_option("--dt", a->dt, "Output sample interval [s]; 0 = every accepted step")
        ->capture_default_str();
  });
  cmd->add_option("--out", a->out, "Trajectory CSV")->type_name("FILE");
  cmd->callback([a, &ctx, exit_code] { *exit_code = run(*a, ctx); });
}

}  // namespace swc::cli
