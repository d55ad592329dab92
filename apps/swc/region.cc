#include "region.h"

#include <fmt/format.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "run_control.h"
#include "swc/analysis/region.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/io/number.h"

namespace swc::cli {
namespace {

struct RegionArgs {
  LoopArgs loop;
  std::string q, pc = "-3:3:13", y, ydot, at = "0,1";
  analysis::RegionOptions o;
  std::string out;
};

/// CSV-safe text: commas become semicolons, line breaks spaces.
std::string csv_text(std::string s) {
  for (char& c : s)
    if (c == ',')
      c = ';';
    else if (c == '\n' || c == '\r' || c == '"')
      c = ' ';
  return s;
}

/// One initial state of the grid and where it came from.
struct Row {
  const char* grid;
  double q, pc, y, ydot;
};

/// Parses --at Q,PC (two finite numbers).
std::array<double, 2> parse_at(const std::string& at) {
  const auto c = at.find(',');
  if (c == std::string::npos || at.find(',', c + 1) != std::string::npos)
    throw InvalidArgument("--at = '" + at + "' is invalid: expected Q,PC");
  const auto num = [&](const std::string& s) {
    const auto v = io::to_double(s);
    if (!v)
      throw InvalidArgument("--at = '" + at + "' is invalid: expected two finite numbers Q,PC");
    return *v;
  };
  return {num(at.substr(0, c)), num(at.substr(c + 1))};
}

/// The grid of initial states (--q x --pc on the manifold y = ydot = 0, then --y x --ydot off it
/// at --at), validated; throws swc::InvalidArgument naming the option.
struct Grid {
  std::vector<Row> rows;
  std::vector<State4<double>> x0s;  ///< one per row
};
Grid grid(const RegionArgs& a, const CompassSystemConfig& cfg) {
  const CompassParams& P = cfg.model;
  const double qb = cfg.qbar;
  const analysis::GridAxis qa =
      a.q.empty() ? analysis::GridAxis{-0.9 * qb, 0.9 * qb, 11} : analysis::parse_axis(a.q, "--q");
  const analysis::GridAxis pa = analysis::parse_axis(a.pc, "--pc");
  for (double v : {qa.min, qa.max})
    require(std::abs(v) < qb, "--q", v, "|q| < qbar = " + format_double(qb) + " [rad]");
  const bool offsets = !a.y.empty() || !a.ydot.empty();
  const analysis::GridAxis ya =
      a.y.empty() ? analysis::GridAxis{} : analysis::parse_axis(a.y, "--y");
  const analysis::GridAxis yda =
      a.ydot.empty() ? analysis::GridAxis{} : analysis::parse_axis(a.ydot, "--ydot");
  const std::array<double, 2> at = parse_at(a.at);
  if (offsets) require(std::abs(at[0]) < qb, "--at q", at[0], "|q| < qbar = " + format_double(qb));
  const double points =
      static_cast<double>(qa.n) * pa.n + (offsets ? static_cast<double>(ya.n) * yda.n : 0.0);
  require(points <= kMaxGridPoints, "grid size", points,
          "--q n x --pc n (+ --y n x --ydot n) <= 1e7 initial states");
  Grid g;
  for (int i = 0; i < qa.n; ++i)
    for (int j = 0; j < pa.n; ++j) {
      g.rows.push_back({"manifold", qa.at(i), pa.at(j), 0.0, 0.0});
      g.x0s.push_back(analysis::state_from(P, qa.at(i), pa.at(j)));
    }
  if (offsets)
    for (int i = 0; i < ya.n; ++i)
      for (int j = 0; j < yda.n; ++j) {
        g.rows.push_back({"offset", at[0], at[1], ya.at(i), yda.at(j)});
        g.x0s.push_back(analysis::state_from(P, at[0], at[1], ya.at(i), yda.at(j)));
      }
  return g;
}

/// The table (see region.h for the columns); the number of numerical failures.
int write_table(io::CsvWriter& w, const std::vector<Row>& rows,
                const std::vector<analysis::RegionOutcome>& res) {
  w.header({"grid",
            "q",
            "pc",
            "y",
            "ydot",
            "q1",
            "q2",
            "qd1",
            "qd2",
            "class",
            "termination",
            "forward_steps",
            "backward_steps",
            "rocking_exchanges",
            "time",
            "t_final",
            "Hc_final",
            "amplitude",
            "t_first_violation",
            "min_normal_force",
            "max_friction_ratio",
            "max_abs_tau",
            "detail"});
  int failures = 0;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const auto& r = res[k];
    const auto& s = rows[k];
    if (r.cls == analysis::RegionClass::NumericalFailure) ++failures;
    const std::string detail = csv_text(r.detail);
    w.row({s.grid,
           s.q,
           s.pc,
           s.y,
           s.ydot,
           r.x0[0],
           r.x0[1],
           r.x0[2],
           r.x0[3],
           analysis::to_string(r.cls),
           to_string(r.termination),
           r.forward_steps,
           r.backward_steps,
           r.rocking_exchanges,
           r.time,
           r.t_final,
           r.Hc_final,
           r.amplitude,
           r.t_first_violation,
           r.min_normal_force,
           r.max_friction_ratio,
           r.max_abs_tau,
           detail});
  }
  return failures;
}

int run(const RegionArgs& a, const Context& ctx) {
  const CompassSystemConfig cfg = loop_config(a.loop);
  if (cfg.controller == ControllerKind::None)
    throw InvalidArgument("controller = none is invalid: expected swc-pd or swc-exact");
  a.o.validate();
  const CompassParams& P = cfg.model;
  const Grid g = grid(a, cfg);
  require_outputs({{"--out", a.out}}, {{"--model", a.loop.model.file}});

  analysis::RegionOptions o = a.o;
  o.results_everywhere = false;  // rank 0 writes the table; the other ranks need no copy
  const auto res = analysis::classify_states(cfg, g.x0s, o);
  const auto counts = analysis::count_classes(res);
  std::vector<std::string> notes = {
      fmt::format("controller: {}, reset: {}, qbar = {:.17g}, kp = {:.17g}, kd = {:.17g}",
                  to_string(cfg.controller), to_string(cfg.reset), cfg.qbar, cfg.gains.kp,
                  cfg.gains.kd),
      fmt::format("mu = {:.17g}, tmax = {:.17g}, sample_dt = {:.17g}, stop_amplitude = {:.17g}, "
                  "rtol = {:.3g}, atol = {:.3g}",
                  a.o.mu, a.o.tmax, a.o.sample_dt, a.o.stop_amplitude, a.o.rtol, a.o.atol)};
  std::string summary = "classes:";
  for (int c = 0; c < analysis::kNumRegionClasses; ++c)
    summary += fmt::format(" {}={}", analysis::to_string(static_cast<analysis::RegionClass>(c)),
                           counts.n[c]);
  notes.push_back(summary);
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(P), notes});
  const int failures = write_table(w, g.rows, res);
  w.commit();
  fmt::print(stderr, "swc region: {} initial states, {}; safe fraction {:.4f}; wrote {}\n",
             res.size(), summary, counts.safe_fraction(), a.out);
  if (failures > 0) {
    fmt::print(stderr,
               "swc region: {} runs ended in a numerical failure (class numerical_failure)\n",
               failures);
    return kExitNumerical;
  }
  return kExitOk;
}

}  // namespace

void add_region_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<RegionArgs>();
  CLI::App* cmd = app.add_subcommand(
      "region",
      "Classify a grid of initial states of the SWC closed loop (full model, PD of eq. 22, impact "
      "R1): stopped near L+ after steps or after rocking, walks backward, falls, contact lost, "
      "slips, did not finish.");
  cmd->footer(
      "Example: swc region --model data/models/fig3.json --qbar 0.3 --q -0.27:0.27:11 --pc "
      "-3:3:13 --out region.csv\n"
      "Grids: --q and --pc on the manifold y = ydot = 0 (q [rad], p_c = p1 + p2 [kg m^2/s]); "
      "--y and --ydot off it at --at Q,PC (q1 and p_c kept).\n"
      "Columns: grid,q,pc,y,ydot,q1,q2,qd1,qd2,class,termination,forward_steps,backward_steps,"
      "rocking_exchanges,time [s] (stop time; time of the violation; or t_final),t_final,Hc_final "
      "[J],amplitude [rad],t_first_violation [s],min_normal_force [N],max_friction_ratio,"
      "max_abs_tau [N m],detail. Classes and criteria: lib/include/swc/analysis/region.h.\n"
      "Exit codes: 0 every run classified; 1 some runs failed numerically (rows kept, class "
      "numerical_failure); 2 bad input; 3 internal error.");
  add_loop_options(*cmd, a->loop);
  cmd->get_option("--controller")
      ->description(
          "Hip controller: swc-pd (PD of eq. 22, tau = -kp y - kd ydot; the default) or "
          "swc-exact (model-based output zeroing of y = q1 + q2). The passive robot (none, the "
          "default of simulate and batch) is refused: a region of attraction is the closed loop's");
  cmd->add_option("--q", a->q,
                  "Manifold grid in q, A:B:N [rad], |q| < qbar (default -0.9 qbar:0.9 qbar:11)");
  cmd->add_option("--pc", a->pc, "Manifold grid in p_c, A:B:N [kg m^2/s]")->capture_default_str();
  cmd->add_option("--y", a->y,
                  "Offset grid in y = q1 + q2, A:B:N [rad] (default 0:0:1 when --ydot is given)");
  cmd->add_option("--ydot", a->ydot,
                  "Offset grid in ydot, A:B:N [rad/s] (default 0:0:1 when --y is given)");
  cmd->add_option("--at", a->at, "Q,PC of the offset grid [rad, kg m^2/s]")->capture_default_str();
  cmd->add_option("--mu", a->o.mu, "Friction coefficient at the stance foot, > 0")
      ->capture_default_str();
  cmd->add_option("--tmax", a->o.tmax, "End time of every run [s]")->capture_default_str();
  cmd->add_option("--sample-dt", a->o.sample_dt, "Interval of the contact and friction checks [s]")
      ->capture_default_str();
  cmd->add_option("--stop-amplitude", a->o.stop_amplitude,
                  "Rocking amplitude that counts as stopped near L+ [rad]")
      ->capture_default_str();
  cmd->add_option("--rtol", a->o.rtol, "Relative tolerance")->capture_default_str();
  cmd->add_option("--atol", a->o.atol, "Absolute tolerance")->capture_default_str();
  cmd->add_option("--threads", a->o.threads, "Worker threads, 0 = all cores")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output CSV, one row per initial state")
      ->required()
      ->type_name("FILE");
  auto rc = std::make_shared<RunControl>();
  add_run_control_options(*cmd, *rc);
  cmd->callback([a, rc, cmd, &ctx, exit_code] {
    *exit_code = run_in_session(*cmd, *rc, a->out, [&] { return run(*a, ctx); });
  });
}

}  // namespace swc::cli
