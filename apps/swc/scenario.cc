#include "scenario.h"

#include <filesystem>
#include <memory>
#include <string>

#include "common.h"
#include "simulate_five_link_swc.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/io/model_file.h"
#include "swc/registry/five_link_swc_run.h"
#include "swc/registry/load_model.h"

namespace swc::cli {
namespace {

struct ScenarioArgs {
  std::string name;
  std::string out;
  std::string model;  // empty: the shipped data/models/skipper.json (shipped_data_file)
  double tmax = 0.0;  // 0: the preset's
};

struct Preset {
  std::string description;
  FiveLinkSwcConfig c;
  FiveLinkSwcWallConfig w;
  bool standstill = false;  // else the walking start below
  std::array<double, 10> x0{0.0, 0.0, 0.4, 0.36, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0};
  double tmax = 30.0;
};

/// The presets (docs/speed-control.md section 11 explains each choice).
Preset preset(const std::string& name, const FiveLinkParams& model) {
  Preset p;
  p.c.model = model;
  p.c.law = FiveLinkControlLaw::SwcExact;
  p.c.shape.qbar = 0.25;
  p.c.torso_control = true;
  p.c.gamma1 = 1.0;
  p.c.gamma_i = 0.5;
  if (name == "fig7a") {
    p.description =
        "1.0 m/s from a standstill (both feet on the ground, at rest), torso lean "
        "with integral action and the proportional push-off";
    p.c.push = PushLaw::Proportional;
    p.c.speed_profile = {{0.0, 1.0}};
    p.standstill = true;
    p.tmax = 30.0;
  } else if (name == "fig7b") {
    p.description =
        "the command 0.5 -> -0.5 -> 0.5 m/s (switches at 15 s and 30 s), torso lean "
        "with integral action";
    p.c.speed_profile = {{0.0, 0.5}, {15.0, -0.5}, {30.0, 0.5}};
    p.tmax = 45.0;
  } else if (name == "fig9") {
    p.description =
        "a wall at x = 4.65 m during steady walking at 0.5 m/s, removed at 16 s; "
        "torso lean with integral action (anti-windup at the wall)";
    p.c.speed_profile = {{0.0, 0.5}};
    p.w.wall.x = 4.65;
    p.w.t_remove = 16.0;
    p.tmax = 30.0;
  } else {
    throw InvalidArgument("scenario = \"" + name + "\" is invalid: expected fig7a, fig7b or fig9");
  }
  return p;
}

int run(const ScenarioArgs& args, const CLI::App& cmd, const Context& ctx) {
  ScenarioArgs a = args;
  if (a.model.empty()) a.model = shipped_data_file("models/skipper.json");
  const io::ModelSpec spec = registry::load_model_spec(a.model, {});
  Preset p = preset(a.name, spec.five_link("swc scenario"));
  if (cmd.count("--tmax") > 0) {
    require(std::isfinite(a.tmax) && a.tmax > 0.0, "--tmax", a.tmax, "tmax > 0 [s]");
    p.tmax = a.tmax;
  }
  const FiveLinkSwcWallSystem sys(p.c, p.w);
  const auto x0 = sys.extend(p.standstill ? sys.base().standstill(0.0)
                                          : registry::five_link_swc_state(sys.base(), p.x0));
  require_initial_state(sys, 0.0, x0, "the scenario's start");
  if (p.w.wall.present())
    SWC_CHECK(p.w.wall.x > sys.front_x(x0), "the preset's wall is behind the robot");
  IntegrationArgs ia;
  ia.tmax = p.tmax;
  ia.rtol = 1e-9;
  ia.atol = 1e-11;
  IntegratorOptions o = integration_options(ia);
  o.output_dt = 0.01;
  o.record_trajectory = true;
  o.validate();
  namespace fs = std::filesystem;
  require(!a.out.empty(), "--out", 0.0, "a directory");
  if (fs::exists(a.out) && !fs::is_directory(a.out))
    throw InvalidArgument("--out = \"" + a.out + "\" is invalid: it exists and is not a directory");
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec)
    throw InvalidArgument("--out = \"" + a.out + "\" is invalid: cannot create it (" +
                          ec.message() + ")");
  const std::string d = a.out + "/";
  require_outputs({{"--out traj.csv", d + "traj.csv"},
                   {"--out events.csv", d + "events.csv"},
                   {"--out summary.json", d + "summary.json"}},
                  {{"--model", a.model}});
  nlohmann::json extra;
  extra["scenario"] = a.name;
  extra["description"] = p.description;
  return run_five_link_swc_wall(sys, x0, o, d + "traj.csv", d + "events.csv", d + "summary.json",
                                ctx, "swc scenario " + a.name, extra);
}

}  // namespace

void add_scenario_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<ScenarioArgs>();
  CLI::App* cmd = app.add_subcommand(
      "scenario",
      "The paper's Figs. 7-10 for the speed-controlled five-link SWC robot: fig7a (1.0 m/s from "
      "a standstill), fig7b (0.5 -> -0.5 -> 0.5 m/s), fig9 (a wall at 0.5 m/s, then removed).");
  cmd->footer(
      "Examples:\n"
      "  swc scenario fig7a --out speed_fig7a\n"
      "  swc scenario fig9 --out speed_fig9 --tmax 20\n"
      "Writes DIR/traj.csv, DIR/events.csv, DIR/summary.json (docs/speed-control.md).\n"
      "Exit codes: 0 physical outcome (also a fall); 1 numerical failure; 2 bad input (nothing "
      "written); 3 internal error.");
  cmd->add_option("name", a->name, "fig7a, fig7b or fig9")->required();
  cmd->add_option("--out", a->out, "Output directory (created if missing)")->required();
  cmd->add_option("--model", a->model,
                  "Five-link model file (kind five_link); default: the shipped "
                  "data/models/skipper.json (of the installation, else of the source tree)");
  cmd->add_option("--tmax", a->tmax, "End time [s] (default: the preset's)");
  cmd->callback([a, cmd, &ctx, exit_code] { *exit_code = run(*a, *cmd, ctx); });
}

}  // namespace swc::cli
