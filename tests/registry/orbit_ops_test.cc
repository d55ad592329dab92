// The orbit tools behind the run-time-sized interface (registry/orbit_ops.h): the same bits as the
// templates they wrap (the passive five-link robot), states of another size refused, and a tree's
// tools (registry/tree_ops.h) against the same robot written in code: the compass of
// compass_slope.json as a tree (data/models/compass_slope_tree.json) against the compass
// reduction of the locked-leg five-link robot (docs/five-link-model.md §7).
#include "swc/registry/orbit_ops.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "common/five_link_reduction.h"
#include "io/expect_invalid.h"
#include "swc/hybrid/five_link_rigid_leg_system.h"
#include "swc/io/model_file.h"
#include "swc/io/tree_model_file.h"
#include "swc/orbits/instances.h"
#include "swc/orbits/post_reset.h"
#include "swc/registry/five_link_ops.h"
#include "swc/registry/load_model.h"
#include "swc/registry/tree_ops.h"

namespace swc::registry {
namespace {

const std::string kTree = SWC_SOURCE_DIR "/data/models/compass_slope_tree.json";

/// The locked five-link robot that is the compass of compass_slope.json.
FiveLinkParams compass_reduction() {
  return testing::five_link_reduction(
      read_model_file(SWC_SOURCE_DIR "/data/models/compass_slope.json"));
}

orbits::FixedPointOptions solve_options(std::vector<int> fixed = {}) {
  orbits::FixedPointOptions o;
  o.fixed = std::move(fixed);
  return o;
}

double max_modulus(const FloquetX& f) {
  double m = 0.0;
  for (int i = 0; i < static_cast<int>(f.multipliers.size()); ++i)
    if (i != f.trivial_index && std::abs(std::abs(f.multipliers[i]) - 1.0) > 1e-6)
      m = std::max(m, std::abs(f.multipliers[i]));  // (the locked torso's pair at 1 left out)
  return m;
}

TEST(OrbitOps, FiveLinkOpsGiveTheBitsOfTheTemplates) {
  const FiveLinkParams P = compass_reduction();
  const OrbitOps ops = five_link_orbit_ops(P, true);
  ASSERT_EQ(ops.state_names, (std::vector<std::string>{"q1", "q2", "q5", "qd1", "qd2", "qd5"}));
  EXPECT_EQ(ops.guard_name, "heel_strike");
  const std::vector<double> guess{-0.2, 0.3, 0.0, 1.0, 0.3, 0.0};
  const auto o = solve_options({2, 5});  // the free rotor held, as --hold auto does
  const PostResetOrbitX a = ops.solve_from_post(guess, o);
  const auto b =
      orbits::solve_from_post(FiveLinkRigidLegSystem(P), {-0.2, 0.3, 0.0, 1.0, 0.3, 0.0}, 0, o);
  ASSERT_TRUE(a.converged) << a.status << " " << a.solve.message;
  ASSERT_TRUE(b.converged);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(a.x_post[i], b.x_post[i]) << i;
    EXPECT_EQ(a.x_pre[i], b.x_pre[i]) << i;
  }
  EXPECT_EQ(a.solve.residual, b.solve.residual);
  EXPECT_EQ(a.solve.period, b.solve.period);
  orbits::FloquetOptions fo;
  const FloquetX fa = ops.floquet(a.x_pre, 1, fo);
  const auto fb = orbits::return_map_floquet(FiveLinkRigidLegSystem(P), b.x_pre, 0, 1, fo);
  ASSERT_TRUE(fa.ok) << fa.status_text();
  ASSERT_EQ(fa.multipliers.size(), fb.multipliers.size());
  for (std::size_t i = 0; i < fa.multipliers.size(); ++i)
    EXPECT_EQ(fa.multipliers[i], fb.multipliers[i]);
  EXPECT_EQ(fa.trivial_index, fb.trivial_index);
  EXPECT_EQ(fa.jacobian, Eigen::MatrixXd(fb.jacobian));
}

TEST(OrbitOps, StatesOfAnotherSizeAreRefused) {
  const OrbitOps ops = five_link_orbit_ops(compass_reduction(), true);
  EXPECT_INVALID(ops.solve_from_post({0.1, 0.2, 0.3}, solve_options()),
                 "x_post has 3 components: expected 6");
  EXPECT_INVALID(ops.floquet({0.1, 0.2}, 1, orbits::FloquetOptions{}),
                 "x_pre has 2 components: expected 6");
}

TEST(TreeOps, CompassTreeWalksTheGaitOfTheCompassReduction) {
  const OrbitOps ops = tree_orbit_ops(io::read_tree_model(kTree));
  ASSERT_EQ(ops.state_names,
            (std::vector<std::string>{"stance_angle", "hip", "stance_angle_dot", "hip_dot"}));
  const PostResetOrbitX t = ops.solve_from_post({-0.2, 0.5, 1.0, -0.7}, solve_options());
  ASSERT_TRUE(t.converged) << t.status << " " << t.solve.message;
  const OrbitOps five = five_link_orbit_ops(compass_reduction(), true);
  const PostResetOrbitX f =
      five.solve_from_post({-0.2, 0.3, 0.0, 1.0, 0.3, 0.0}, solve_options({2, 5}));
  ASSERT_TRUE(f.converged);
  // theta = (q1, q2 - q1): two independent models of one robot, each solved to 1e-10.
  EXPECT_NEAR(t.solve.period, f.solve.period, 1e-10);
  EXPECT_NEAR(t.x_post[0], f.x_post[0], 1e-9);
  EXPECT_NEAR(t.x_post[1], f.x_post[1] - f.x_post[0], 1e-9);
  EXPECT_NEAR(t.x_post[2], f.x_post[3], 1e-9);
  EXPECT_NEAR(t.x_post[3], f.x_post[4] - f.x_post[3], 1e-9);
  orbits::FloquetOptions fo;
  const FloquetX ft = ops.floquet(t.x_pre, 1, fo);
  const FloquetX ff = five.floquet(f.x_pre, 1, fo);
  ASSERT_TRUE(ft.ok && ff.ok);
  EXPECT_NEAR(max_modulus(ft), max_modulus(ff), 1e-9);
  fo.method = orbits::FloquetMethod::Cvodes;  // a second route on the tree
  const FloquetX fc = ops.floquet(t.x_pre, 1, fo);
  ASSERT_TRUE(fc.ok) << fc.status_text() << " " << fc.message;
  EXPECT_NEAR(max_modulus(fc), max_modulus(ft), 1e-8);
}

TEST(TreeOps, NamedParametersAreContinuationParametersAndBadTreesAreRefused) {
  const TreeRobotSpec spec = io::read_tree_model(kTree);
  const OrbitOps ops = tree_orbit_ops(spec);
  EXPECT_EQ(ops.parameter_names,
            (std::vector<std::string>{"g", "slope", "mu", "L", "b", "m1", "m2"}));
  const PostResetOrbitX t = ops.solve_from_post({-0.2, 0.5, 1.0, -0.7}, solve_options());
  ASSERT_TRUE(t.converged);
  orbits::ReturnMapProblemOptions po;
  const orbits::ContinuationProblem p = ops.problem("b", 0.5, t.x_pre, po);
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(t.x_pre.data(), 4);
  const orbits::ContinuationEval at = p.eval(x, 0.5);  // the gait itself: G = S(x) - x = 0
  ASSERT_TRUE(at.ok()) << at.failure;
  EXPECT_LE(at.G.norm(), 1e-9);
  const orbits::ContinuationEval off = p.eval(x, 0.45);  // b changed: no longer a fixed point
  ASSERT_TRUE(off.ok()) << off.failure;
  EXPECT_GT(off.G.norm(), 1e-4);
  EXPECT_GT(off.Gmu.norm(), 1e-3);
  EXPECT_INVALID(ops.problem("c", 1.0, t.x_pre, po), "parameter c is not one of the tree's",
                 "g, slope, mu, L, b, m1, m2");
  TreeRobotSpec bare = spec;
  bare.relabel.reset();
  EXPECT_INVALID(tree_orbit_ops(bare), "the tree has no impact.relabel");
}

}  // namespace
}  // namespace swc::registry
