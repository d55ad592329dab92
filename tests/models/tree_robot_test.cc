// A robot described as a tree (models/tree_robot.h, data/models/*_tree.json) against the models
// written for it by hand: the five-link robot of models/five_link.h (its own tree, built in code)
// and the closed-form compass of models/compass.h. The tree's joint coordinates theta are mapped
// to the paper's q by the constant theta = A q (multibody/coordinates.h): M_q = A^T M_theta A,
// h_q = A^T h_theta, Q_theta = A^-T Q_q.
#include "swc/models/tree_robot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "swc/io/tree_model_file.h"
#include "swc/models/compass.h"
#include "swc/models/five_link.h"
#include "swc/models/five_link_impact.h"

namespace swc {
namespace {

using multibody::Matrix;
using multibody::Vector;

TreeRobotSpec skipper_spec() {
  return io::read_tree_model(SWC_SOURCE_DIR "/data/models/skipper_tree.json");
}

// |a - b| <= 1e-12 max(1, |a|, |b|).
void expect_near12(double a, double b, const std::string& what) {
  EXPECT_LE(std::abs(a - b), 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}))
      << what << ": " << a << " vs " << b;
}

struct Sample {
  five_link::State10<double> xq;  // paper coordinates
  five_link::Input4<double> u;
};

std::vector<Sample> samples(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), len(0.3, 0.5), rate(-2.0, 2.0),
      force(-20.0, 20.0);
  std::vector<Sample> s(n);
  for (auto& p : s) {
    p.xq = {ang(rng),  ang(rng),  len(rng),  len(rng),  ang(rng),
            rate(rng), rate(rng), rate(rng), rate(rng), rate(rng)};
    p.u = {force(rng), force(rng), force(rng), force(rng)};
  }
  return s;
}

class TreeFiveLink : public ::testing::TestWithParam<double> {};  // the slope

TEST_P(TreeFiveLink, MassMatrixBiasEnergyGroundReactionImpactEqualTheFiveLinkKind) {
  const double slope = GetParam();
  FiveLinkParams P;
  P.slope = slope;
  const FiveLinkModel five(P);
  TreeRobotSpec spec = skipper_spec();
  spec.slope = slope;
  const TreeRobot<5> tree(spec);
  const auto& map = five.map;  // theta = A q, A of models/five_link.h
  for (const Sample& s : samples(20, 12u)) {
    const auto q = five_link::positions(s.xq), qd = five_link::rates(s.xq);
    const auto th = map.to_joint(q), thd = map.to_joint(qd);
    const auto xth = tree_robot::state<double, 5>(th, thd);
    // M and h.
    const auto Mq = map.pull_back(tree_robot::mass_matrix(tree, th));
    const auto Mf = five_link::mass_matrix(five, q);
    const auto hq = map.pull_back(tree_robot::bias_forces(tree, th, thd));
    const auto hf = five_link::bias_forces(five, q, qd);
    for (int i = 0; i < 5; ++i) {
      expect_near12(hq[i], hf[i], "h[" + std::to_string(i) + "]");
      for (int j = 0; j < 5; ++j)
        expect_near12(Mq[i][j], Mf[i][j],
                      "M[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
    // Springs and energy.
    const auto Qs = map.pull_back(tree_robot::spring_forces(tree, th, thd));
    const auto Qf = five_link::spring_forces(five, q, qd);
    for (int i = 0; i < 5; ++i) expect_near12(Qs[i], Qf[i], "Q_spring");
    expect_near12(tree_robot::energy(tree, xth), five_link::energy(five, s.xq), "E");
    // Inputs: the five-link u = (rho1, rho2, tau1, tau2) are the joint forces
    // Q_theta = A^-T B u on (stance_leg, swing_leg, torso_hip, swing_hip).
    const auto Qth = map.push_forward(five_link::input_forces(s.u));
    const Vector<double, 5> ut{Qth[1], Qth[4], Qth[2], Qth[3], 0.0};
    EXPECT_NEAR(Qth[0], 0.0, 1e-12);  // no ankle torque at the point foot
    expect_near12(ut[0], s.u[0], "rho1 on stance_leg");
    expect_near12(ut[1], s.u[1], "rho2 on swing_leg");
    expect_near12(ut[2], -(s.u[2] + s.u[3]), "-(tau1 + tau2) on torso_hip");
    expect_near12(ut[3], s.u[3], "tau2 on swing_hip");
    const auto a_th = tree_robot::accelerations(tree, th, thd, ut);
    const auto a_q = map.from_joint(a_th);
    const auto a_f = five_link::accelerations(five, q, qd, s.u);
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(a_q[i], a_f[i], 1e-10 * std::max(1.0, std::abs(a_f[i])));
    // Ground reaction.
    const auto gr = tree_robot::ground_reaction(tree, th, thd, ut);
    const auto gf = five_link::ground_reaction(five, q, qd, s.u);
    EXPECT_NEAR(gr.normal, gf.normal, 1e-10 * std::max(1.0, std::abs(gf.normal)));
    EXPECT_NEAR(gr.tangent, gf.tangent, 1e-10 * std::max(1.0, std::abs(gf.tangent)));
    EXPECT_NEAR(gr.lateral, 0.0, 1e-12);
    // Guards' heights.
    expect_near12(tree_robot::swing_foot_height(tree, th), five_link::swing_foot_height(five, q),
                  "swing foot height");
    expect_near12(tree_robot::fall_point_height(tree, th, 0), five_link::hip_height(five, q),
                  "hip");
    expect_near12(tree_robot::fall_point_height(tree, th, 1), five_link::torso_com_height(five, q),
                  "torso CoM");
    // The heel strike and the relabelling.
    const auto it = tree_robot::impact(tree, xth);
    const auto fi = five_link::impact(five, s.xq);
    const auto qp = map.from_joint(tree_robot::positions<double, 5>(it.x_plus));
    const auto qdp = map.from_joint(tree_robot::rates<double, 5>(it.x_plus));
    for (int i = 0; i < 5; ++i) {
      expect_near12(qp[i], fi.x_plus[i], "q+[" + std::to_string(i) + "]");
      EXPECT_NEAR(qdp[i], fi.x_plus[5 + i], 1e-11 * std::max(1.0, std::abs(fi.x_plus[5 + i])))
          << "qd+[" << i << "]";
    }
    EXPECT_NEAR(it.foot_impulse.normal, fi.foot_impulse.normal, 1e-11);
    EXPECT_NEAR(it.foot_impulse.tangent, fi.foot_impulse.tangent, 1e-11);
    EXPECT_NEAR(it.foot_impulse.lateral, 0.0, 1e-12);
    EXPECT_NEAR(it.lock_impulse[1], fi.lock_impulse[0], 1e-11);  // q3 = theta1
    EXPECT_NEAR(it.lock_impulse[4], fi.lock_impulse[1], 1e-11);  // q4 = theta4
    EXPECT_EQ(it.lock_impulse[0], 0.0);
    EXPECT_NEAR(it.trailing_foot_vn, fi.trailing_foot_vn, 1e-11);
    EXPECT_NEAR(it.kinetic_energy_loss, fi.kinetic_energy_loss, 1e-11);
    EXPECT_GE(it.kinetic_energy_loss, 0.0);
    EXPECT_EQ(tree_robot::admissible(tree, it), five_link::admissible(fi));
  }
}

INSTANTIATE_TEST_SUITE_P(Slopes, TreeFiveLink, ::testing::Values(0.0, 0.07));

TEST(TreeCompass, MassMatrixBiasAndEnergyEqualTheCompassClosedForm) {
  const CompassParams P{5.0, 1.2, 0.4, 0.2, 9.81, 0.0};  // data/models/fig5.json
  const TreeRobot<2> tree(io::read_tree_model(SWC_SOURCE_DIR "/data/models/compass_tree.json"));
  const multibody::CoordinateMap<2> map(Matrix<double, 2, 2>{{{1, 0}, {-1, 1}}});  // (q1, q2 - q1)
  std::mt19937 rng(3u);
  std::uniform_real_distribution<double> ang(-0.8, 0.8), rate(-3.0, 3.0);
  for (int k = 0; k < 20; ++k) {
    const State4<double> x{ang(rng), ang(rng), rate(rng), rate(rng)};
    const Vector<double, 2> q{x[0], x[1]}, qd{x[2], x[3]};
    const auto th = map.to_joint(q), thd = map.to_joint(qd);
    const auto M = map.pull_back(tree_robot::mass_matrix(tree, th));
    const auto Mc = compass::mass_matrix(P, x[0], x[1]);
    expect_near12(M[0][0], Mc.m11, "M11");
    expect_near12(M[0][1], Mc.m12, "M12");
    expect_near12(M[1][0], Mc.m12, "M21");
    expect_near12(M[1][1], Mc.m22, "M22");
    const auto h = map.pull_back(tree_robot::bias_forces(tree, th, thd));
    const auto hc = compass::bias_forces(P, x);
    expect_near12(h[0], hc[0], "h1");
    expect_near12(h[1], hc[1], "h2");
    expect_near12(tree_robot::energy(tree, tree_robot::state<double, 2>(th, thd)),
                  compass::energy(P, x), "E");
    // Swing-foot height: hip - L (sin q2, cos q2), level ground.
    expect_near12(tree_robot::swing_foot_height(tree, th), P.L * (std::cos(x[0]) - std::cos(x[1])),
                  "swing foot height");
  }
}

TEST(TreeDispatch, RuntimeDofReachesTheCompileTimeSize) {
  for (int n = 1; n <= kMaxTreeJoints; ++n)
    EXPECT_EQ(with_tree_dof(n, [](auto N) { return N(); }), n);
  EXPECT_THROW(with_tree_dof(0, [](auto N) { return N(); }), InvalidArgument);
  EXPECT_THROW(with_tree_dof(kMaxTreeJoints + 1, [](auto N) { return N(); }), InvalidArgument);
}

}  // namespace
}  // namespace swc
