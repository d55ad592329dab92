#include "simulate_tree.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/hybrid/tree_system.h"
#include "swc/integrate/integrate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/io/system_run_io.h"
#include "swc/io/tree_model_file.h"

namespace swc::cli {
namespace {

std::vector<std::string> state_names(const TreeRobotSpec& s) {
  std::vector<std::string> n = s.joint_names();
  for (const auto& j : s.joint_names()) n.push_back(j + "_dot");
  return n;
}

struct Counts {
  int heel_strikes = 0, outside_cone = 0, without_liftoff = 0;
};

template <int N>
int run_n(const io::ModelSpec& spec, const Context& ctx, const TreeSimulateArgs& a) {
  const TreeRobotSpec& ts = spec.tree("swc simulate");
  const TreeSystem<N> sys(ts);
  const TreeRobot<N>& R = sys.robot();
  const std::vector<std::string> names = state_names(ts);
  const std::vector<double> v = parse_state(a.x0, "--x0", names);
  std::array<double, 2 * N> x0{};
  std::copy(v.begin(), v.end(), x0.begin());
  IntegratorOptions o = integration_options(a.run);
  require(std::isfinite(a.dt) && a.dt >= 0.0, "dt", a.dt, "dt >= 0 [s] (0 = every step)");
  require_sample_interval("dt", a.dt, a.run.tmax);
  o.output_dt = a.dt;
  o.record_trajectory = !a.out.empty();
  o.record_events = true;
  o.validate();
  require_outputs(
      {{"--out", a.out}, {"--events-out", a.events_out}, {"--summary-out", a.summary_out}},
      {{"--model", a.model_file}});
  require_initial_state(sys, 0.0, x0, "--x0");

  const HybridRunResult<2 * N> r = swc::integrate(sys, 0.0, x0, o);
  const std::string model_json = io::to_json(spec);
  const io::Provenance prov{ctx.command_line,
                            model_json,
                            {std::string("integrator: ") + to_string(o.backend),
                             "controller: none (passive: joint springs and dampers only)"}};
  const tree_robot::Vec<double, N> u0 = tree_robot::zero<double, N>();
  auto energy = [&](const std::array<double, 2 * N>& x) { return tree_robot::energy(R, x); };
  std::vector<std::string> written;
  std::vector<std::pair<std::string, std::string>> outputs;

  if (!a.out.empty()) {
    // The state columns, then E and the ground reaction, through the generic writer.
    std::vector<std::string> cols = names;
    cols.insert(cols.end(), {"E", "fn", "ft"});
    if (!ts.planar) cols.push_back("fl");
    io::SystemRunInfo info = io::system_run_info(sys, cols, model_json, "tree");
    io::RunView view = io::run_view(r, 0.0, x0, o);
    view.x.clear();
    for (const auto& x : r.x) {
      view.x.insert(view.x.end(), x.begin(), x.end());
      const auto q = tree_robot::positions<double, N>(x), qd = tree_robot::rates<double, N>(x);
      const auto f = tree_robot::ground_reaction(R, q, qd, u0);
      view.x.insert(view.x.end(), {energy(x), f.normal, f.tangent});
      if (!ts.planar) view.x.push_back(f.lateral);
    }
    io::write_system_trajectory_csv(a.out, info, view, prov);
    written.push_back(a.out);
    outputs.emplace_back("trajectory", a.out);
  }

  Counts n;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> impact_cells;  // per event
  for (const auto& e : r.events) {
    std::vector<double> c;
    if (e.guard == TreeSystem<N>::kHeelStrike) {
      const auto imp = tree_robot::impact(R, e.x_minus);
      ++n.heel_strikes;
      const bool cone = imp.foot_impulse.normal > 0.0 &&
                        tree_robot::friction_margin(ts.mu, imp.foot_impulse) >= 0.0;
      if (!cone) ++n.outside_cone;
      if (!(imp.trailing_foot_vn > 0.0)) ++n.without_liftoff;
      c = {imp.foot_impulse.normal, imp.foot_impulse.tangent};
      if (!ts.planar) c.push_back(imp.foot_impulse.lateral);
      for (int j : ts.impact_locked) c.push_back(imp.lock_impulse[j]);
      c.insert(c.end(), {cone ? 1.0 : 0.0, imp.trailing_foot_vn,
                         imp.trailing_foot_vn > 0.0 ? 1.0 : 0.0, imp.kinetic_energy_loss});
    } else {
      const std::size_t k = 2 + (ts.planar ? 0 : 1) + ts.impact_locked.size() + 4;
      c.assign(k, nan);
    }
    impact_cells.push_back(std::move(c));
  }

  if (!a.events_out.empty()) {
    io::CsvWriter w(a.events_out, prov);
    std::vector<std::string> head{"t", "guard"};
    for (const auto& s : names) head.push_back(s + "_minus");
    for (const auto& s : names) head.push_back(s + "_plus");
    head.insert(head.end(), {"E_minus", "E_plus", "impulse_n", "impulse_t"});
    if (!ts.planar) head.push_back("impulse_lateral");
    for (int j : ts.impact_locked) head.push_back("lock_impulse_" + ts.bodies[j].joint_name);
    head.insert(head.end(),
                {"in_friction_cone", "trailing_foot_vn", "liftoff", "kinetic_energy_loss"});
    w.header(head);
    std::vector<std::string> guard_names;
    for (const auto& e : r.events) guard_names.push_back(sys.guard(e.guard).name);
    std::vector<io::CsvCell> cells;
    for (std::size_t k = 0; k < r.events.size(); ++k) {
      const auto& e = r.events[k];
      const bool terminal = sys.guard(e.guard).action == GuardAction::Terminate;
      cells.clear();
      cells.emplace_back(e.t);
      cells.emplace_back(guard_names[k]);
      for (double x : e.x_minus) cells.emplace_back(x);
      for (double x : e.x_plus) cells.emplace_back(x);
      cells.emplace_back(energy(e.x_minus));
      cells.emplace_back(terminal ? nan : energy(e.x_plus));
      for (double x : impact_cells[k]) cells.emplace_back(x);
      w.row(cells);
    }
    w.commit();
    written.push_back(a.events_out);
    outputs.emplace_back("events", a.events_out);
  }

  if (!a.summary_out.empty()) {
    outputs.emplace_back("summary", a.summary_out);
    const io::SystemRunInfo info = io::system_run_info(sys, names, model_json, "tree");
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(
        io::system_run_summary_json(info, io::run_view(r, 0.0, x0, o), ctx.command_line, outputs));
    auto num = [](double x) {
      return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
    };
    j["E0"] = num(energy(x0));
    j["E_final"] = num(energy(r.x_final));
    j["counts"]["heel_strikes"] = n.heel_strikes;
    j["counts"]["impacts_outside_friction_cone"] = n.outside_cone;
    j["counts"]["impacts_without_liftoff"] = n.without_liftoff;
    io::write_text_atomic(a.summary_out, j.dump(2) + "\n");
    written.push_back(a.summary_out);
  }

  std::string line = fmt::format("swc simulate: {} at t={:g} after {} events ({} steps)",
                                 to_string(r.termination), r.t_final, r.events.size(), r.steps);
  if (!sys.robot().has_relabel && !r.events.empty() && r.events.back().guard == 0)
    line += "; stopped at the heel strike (the file has no impact.relabel)";
  if (n.outside_cone > 0)
    line += fmt::format("; {} of {} heel strikes outside the friction cone", n.outside_cone,
                        n.heel_strikes);
  if (n.without_liftoff > 0)
    line +=
        fmt::format("; {} of {} heel strikes without lift-off", n.without_liftoff, n.heel_strikes);
  if (!r.physical()) line += ": " + (r.message.empty() ? "numerical failure" : r.message);
  if (!written.empty()) line += "; wrote " + fmt::format("{}", fmt::join(written, ", "));
  fmt::print(stderr, "{}\n", line);
  return r.physical() ? kExitOk : kExitNumerical;
}

}  // namespace

int run_tree_simulate(const io::ModelSpec& spec, const Context& ctx, const TreeSimulateArgs& a) {
  const TreeRobotSpec& ts = spec.tree("swc simulate");
  if (a.x0.empty()) {
    std::string list;
    for (const auto& s : state_names(ts)) list += (list.empty() ? "" : ",") + s;
    throw InvalidArgument("missing initial state: give --x0 " + list +
                          " (the joint coordinates [rad or m] and their rates, in the file's "
                          "body order)");
  }
  return with_tree_dof(ts.dof(), [&](auto N) { return run_n<decltype(N)::value>(spec, ctx, a); });
}

}  // namespace swc::cli
