// lib/src/registry/tree_simulate.h (private) — one run of a tree robot (TreeSystem<N>) as an
// io::RunRecord: the state columns, then E (tree_robot::energy) and the stance foot's ground
// reaction fn, ft (and fl when not planar) with u = 0 in the trajectory; in the events the
// energies before and after, and at every heel strike the impact's foot impulse, lock impulses
// of the locked joints, friction-cone flag, trailing-foot velocity, lift-off flag and kinetic
// energy loss (nan for other events). Compiled per joint count in tree_ops_n.cc.in.
#pragma once

#include <fmt/format.h>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "swc/hybrid/initial_state.h"
#include "swc/hybrid/tree_system.h"
#include "swc/integrate/integrate.h"
#include "swc/io/run_record.h"
#include "swc/registry/tree_ops.h"
#include "tree_family.h"

namespace swc::registry {

template <int N>
io::RunRecord simulate_tree(const TreeRobotSpec& ts, const std::string& model_json,
                            const std::vector<double>& v, const IntegratorOptions& o,
                            const std::string& what) {
  // Integrated as the orbit tools' TreeFamily<N> (the same flow, guards and reset), so that the
  // integrator is compiled once per joint count for both.
  const TreeFamily<N> family(ts);
  const TreeSystem<N>& sys = family.system();
  const TreeRobot<N>& R = sys.robot();
  std::array<double, 2 * N> x0{};
  std::copy(v.begin(), v.end(), x0.begin());
  require_initial_state(sys, 0.0, x0, what);
  const HybridRunResult<2 * N> r = swc::integrate(family, 0.0, x0, o);

  io::RunRecord rec;
  rec.info = io::system_run_info(sys, tree_state_names(ts), model_json, "tree");
  rec.view = io::run_view(r, 0.0, x0, o);
  rec.options = o;
  rec.provenance = {std::string("integrator: ") + to_string(o.backend),
                    "controller: none (passive: joint springs and dampers only)"};
  const auto energy = [&](const std::array<double, 2 * N>& x) { return tree_robot::energy(R, x); };
  const double nan = std::numeric_limits<double>::quiet_NaN();

  rec.trajectory_columns = {"E", "fn", "ft"};
  if (!ts.planar) rec.trajectory_columns.push_back("fl");
  const tree_robot::Vec<double, N> u0 = tree_robot::zero<double, N>();
  for (const auto& x : r.x) {
    const auto q = tree_robot::positions<double, N>(x), qd = tree_robot::rates<double, N>(x);
    const auto f = tree_robot::ground_reaction(R, q, qd, u0);
    rec.trajectory_values.insert(rec.trajectory_values.end(), {energy(x), f.normal, f.tangent});
    if (!ts.planar) rec.trajectory_values.push_back(f.lateral);
  }

  rec.event_columns = {"E_minus", "E_plus", "impulse_n", "impulse_t"};
  if (!ts.planar) rec.event_columns.push_back("impulse_lateral");
  for (int j : ts.impact_locked)
    rec.event_columns.push_back("lock_impulse_" + ts.bodies[j].joint_name);
  rec.event_columns.insert(rec.event_columns.end(), {"in_friction_cone", "trailing_foot_vn",
                                                     "liftoff", "kinetic_energy_loss"});
  long heel_strikes = 0, outside_cone = 0, without_liftoff = 0;
  for (const auto& e : r.events) {
    const bool terminal = sys.guard(e.guard).action == GuardAction::Terminate;
    std::vector<double>& c = rec.event_values;
    c.insert(c.end(), {energy(e.x_minus), terminal ? nan : energy(e.x_plus)});
    if (e.guard == TreeSystem<N>::kHeelStrike) {
      const auto imp = tree_robot::impact(R, e.x_minus);
      ++heel_strikes;
      const bool cone = imp.foot_impulse.normal > 0.0 &&
                        tree_robot::friction_margin(ts.mu, imp.foot_impulse) >= 0.0;
      if (!cone) ++outside_cone;
      if (!(imp.trailing_foot_vn > 0.0)) ++without_liftoff;
      c.insert(c.end(), {imp.foot_impulse.normal, imp.foot_impulse.tangent});
      if (!ts.planar) c.push_back(imp.foot_impulse.lateral);
      for (int j : ts.impact_locked) c.push_back(imp.lock_impulse[j]);
      c.insert(c.end(), {cone ? 1.0 : 0.0, imp.trailing_foot_vn,
                         imp.trailing_foot_vn > 0.0 ? 1.0 : 0.0, imp.kinetic_energy_loss});
    } else {
      c.insert(c.end(), rec.event_columns.size() - 2, nan);
    }
  }

  rec.summary_fields = {{"E0", energy(x0)}, {"E_final", energy(r.x_final)}};
  rec.summary_counts = {{"heel_strikes", heel_strikes},
                        {"impacts_outside_friction_cone", outside_cone},
                        {"impacts_without_liftoff", without_liftoff}};
  if (!R.has_relabel && !r.events.empty() && r.events.back().guard == TreeSystem<N>::kHeelStrike)
    rec.notes.push_back("stopped at the heel strike (the file has no impact.relabel)");
  if (outside_cone > 0)
    rec.notes.push_back(
        fmt::format("{} of {} heel strikes outside the friction cone", outside_cone, heel_strikes));
  if (without_liftoff > 0)
    rec.notes.push_back(
        fmt::format("{} of {} heel strikes without lift-off", without_liftoff, heel_strikes));
  return rec;
}

}  // namespace swc::registry
