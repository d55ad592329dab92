// TreeSystem (hybrid/tree_system.h) on data/models/skipper_tree.json against FiveLinkSystem
// (hybrid/five_link_system.h), through the map theta = A q of models/five_link.h: the flow, the
// guards, admissibility and the reset at random states, and one passive run through heel strikes.
// Also: a tree without a relabelling stops at heel strike; Jet and batch instantiation.
#include "swc/hybrid/tree_system.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "swc/core/simd.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/integrate.h"
#include "swc/io/tree_model_file.h"

namespace swc {
namespace {

TreeRobotSpec skipper_spec() {
  return io::read_tree_model(SWC_SOURCE_DIR "/data/models/skipper_tree.json");
}

std::array<double, 10> to_tree(const FiveLinkModel& R, const std::array<double, 10>& xq) {
  const auto th = R.map.to_joint(five_link::positions(xq));
  const auto thd = R.map.to_joint(five_link::rates(xq));
  return tree_robot::state<double, 5>(th, thd);
}
std::array<double, 10> to_paper(const FiveLinkModel& R, const std::array<double, 10>& xt) {
  const auto q = R.map.from_joint(tree_robot::positions<double, 5>(xt));
  const auto qd = R.map.from_joint(tree_robot::rates<double, 5>(xt));
  return {q[0], q[1], q[2], q[3], q[4], qd[0], qd[1], qd[2], qd[3], qd[4]};
}

static_assert(HybridSystem<TreeSystem<5>>);
static_assert(DifferentiableSystem<TreeSystem<5>>);
static_assert(BatchableSystem<TreeSystem<5>, Batch<4>>);

TEST(TreeSystem, FlowGuardsAndResetEqualFiveLinkSystem) {
  const FiveLinkSystem five;
  const TreeSystem<5> tree(skipper_spec());
  ASSERT_EQ(tree.num_guards(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(tree.guard(i).name, five.guard(i).name);
    EXPECT_EQ(tree.guard(i).direction, five.guard(i).direction);
    EXPECT_EQ(tree.guard(i).action, five.guard(i).action);
    if (five.guard(i).action == GuardAction::Terminate) {
      EXPECT_EQ(tree.guard(i).termination, five.guard(i).termination);
    }
  }
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), len(0.3, 0.5), rate(-2.0, 2.0);
  for (int k = 0; k < 20; ++k) {
    const std::array<double, 10> xq{ang(rng),  ang(rng),  len(rng),  len(rng),  ang(rng),
                                    rate(rng), rate(rng), rate(rng), rate(rng), rate(rng)};
    const auto xt = to_tree(five.robot(), xq);
    // dx/dt maps by the same A (positions and rates alike).
    const auto ft = to_paper(five.robot(), tree.rhs(0.0, xt));
    const auto ff = five.rhs(0.0, xq);
    for (int i = 0; i < 10; ++i)
      EXPECT_NEAR(ft[i], ff[i], 1e-10 * std::max(1.0, std::abs(ff[i]))) << "rhs[" << i << "]";
    const auto gt = tree.guards(0.0, xt);
    const auto gf = five.guards(0.0, xq);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(gt[i], gf[i], 1e-12) << "guard " << i;
    for (int i = 3; i < TreeSystem<5>::kMaxGuards; ++i) EXPECT_EQ(gt[i], -1.0);
    EXPECT_EQ(tree.admissible(0, 0.0, xt), five.admissible(0, 0.0, xq));
    const auto rt = to_paper(five.robot(), tree.reset(0, 0.0, xt));
    const auto rf = five.reset(0, 0.0, xq);
    for (int i = 0; i < 10; ++i)
      EXPECT_NEAR(rt[i], rf[i], 1e-11 * std::max(1.0, std::abs(rf[i]))) << "reset[" << i << "]";
  }
}

TEST(TreeSystem, PassiveRunEqualsFiveLinkSystemsThroughHeelStrikes) {
  // The docs/models.md example: two heel strikes, then the torso falls.
  const FiveLinkSystem five;
  const TreeSystem<5> tree(skipper_spec());
  const std::array<double, 10> xq0{0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0, 0, 0, 0};
  IntegratorOptions o;
  o.t_end = 1.0;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  o.record_events = true;
  const auto rf = swc::integrate(five, 0.0, xq0, o);
  const auto rt = swc::integrate(tree, 0.0, to_tree(five.robot(), xq0), o);
  EXPECT_EQ(rt.termination, rf.termination);
  ASSERT_EQ(rt.events.size(), rf.events.size());
  ASSERT_GE(rf.events.size(), 2u);
  for (std::size_t e = 0; e < rf.events.size(); ++e) {
    EXPECT_EQ(rt.events[e].guard, rf.events[e].guard);
    EXPECT_NEAR(rt.events[e].t, rf.events[e].t, 1e-9) << "event " << e;
  }
  EXPECT_NEAR(rt.t_final, rf.t_final, 1e-9);
  const auto xf = to_paper(five.robot(), rt.x_final);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(xf[i], rf.x_final[i], 1e-7) << "x_final[" << i << "]";
}

TEST(TreeSystem, WithoutRelabellingHeelStrikeEndsTheRun) {
  TreeRobotSpec spec = skipper_spec();
  spec.relabel.reset();
  const TreeSystem<5> tree(spec);
  EXPECT_EQ(tree.guard(0).action, GuardAction::Terminate);
  const FiveLinkSystem five;
  const std::array<double, 10> xq0{0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0, 0, 0, 0};
  IntegratorOptions o;
  o.t_end = 1.0;
  o.record_events = true;
  const auto r = swc::integrate(tree, 0.0, to_tree(five.robot(), xq0), o);
  EXPECT_EQ(r.termination, Termination::ReachedTEnd);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].guard, 0);
  EXPECT_LT(r.t_final, 0.1);  // the first heel strike is at t = 0.0197 s
  EXPECT_NEAR(tree.guards(r.t_final, r.x_final)[0], 0.0, 1e-10);
}

TEST(TreeSystem, JetFlowAndBatchLanes) {
  const TreeSystem<5> tree(skipper_spec());
  const std::array<double, 10> x{0.1, 0.4, -0.2, -0.3, 0.38, 0.5, -0.2, 0.3, 1.0, 0.1};
  using J = ceres::Jet<double, 10>;
  std::array<J, 10> xj;
  for (int i = 0; i < 10; ++i) xj[i] = J(x[i], i);
  const auto fj = tree.rhs(J(0.0), xj);
  const auto fd = tree.rhs(0.0, x);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(fj[i].a, fd[i], 1e-12 * std::max(1.0, std::abs(fd[i])));
  // Central differences of the flow against the Jet derivative, one column.
  const double h = 1e-6;
  auto xp = x, xm = x;
  xp[2] += h;
  xm[2] -= h;
  const auto fp = tree.rhs(0.0, xp), fm = tree.rhs(0.0, xm);
  for (int i = 0; i < 10; ++i)
    EXPECT_NEAR(fj[i].v[2], (fp[i] - fm[i]) / (2 * h), 1e-6 * std::max(1.0, std::abs(fj[i].v[2])));
  std::array<Batch<4>, 10> xb;
  for (int i = 0; i < 10; ++i) xb[i] = Batch<4>(x[i]);
  const auto fb = tree.rhs(Batch<4>(0.0), xb);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(fb[i].get(2), fd[i]);
}

}  // namespace
}  // namespace swc
