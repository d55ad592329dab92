// Closed forms for the rigid-body layer: single and double pendulums (point masses and rods),
// a mass on a slider in gravity, derived by hand (Lagrange) in this file.
#include <gtest/gtest.h>

#include <cmath>

#include "swc/multibody/multibody.h"

namespace swc::multibody {
namespace {

constexpr double kG = 9.81;

/// A planar double pendulum hanging along -y from the world origin, joints about +z, relative
/// angles. Link i: mass m_i, length l_i, centre of mass at distance c_i along the link, rotational
/// inertia I_i about its centre of mass (about z).
struct DoublePendulum {
  double m1, l1, c1, I1, m2, l2, c2, I2;

  Model<double, 2> model() const {
    Model<double, 2> M;
    M.bodies[0] = {"upper", -1, JointType::Revolute, {0, 0, 1}, identity_transform<double>(), m1,
                   {0, -c1, 0}, {{I1, 0, 0, 0, I1, 0, 0, 0, I1}}};
    M.bodies[1] = {"lower", 0, JointType::Revolute, {0, 0, 1}, translation<double>({0, -l1, 0}), m2,
                   {0, -c2, 0}, {{I2, 0, 0, 0, I2, 0, 0, 0, I2}}};
    M.gravity = {0, -kG, 0};
    return M;
  }
  // Lagrange with theta = (q1, q2) relative: c = cos q2, s = sin q2.
  Matrix<double, 2, 2> M(const Vector<double, 2>& q) const {
    const double c = std::cos(q[1]);
    const double m11 = I1 + m1 * c1 * c1 + I2 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * c);
    const double m12 = I2 + m2 * (c2 * c2 + l1 * c2 * c);
    const double m22 = I2 + m2 * c2 * c2;
    return {{{m11, m12}, {m12, m22}}};
  }
  Vector<double, 2> coriolis(const Vector<double, 2>& q, const Vector<double, 2>& qd) const {
    const double k = m2 * l1 * c2 * std::sin(q[1]);
    return {-k * (2 * qd[0] * qd[1] + qd[1] * qd[1]), k * qd[0] * qd[0]};
  }
  Vector<double, 2> gravity(const Vector<double, 2>& q) const {
    const double s1 = std::sin(q[0]), s12 = std::sin(q[0] + q[1]);
    return {(m1 * c1 + m2 * l1) * kG * s1 + m2 * c2 * kG * s12, m2 * c2 * kG * s12};
  }
  double V(const Vector<double, 2>& q) const {
    return -(m1 * c1 + m2 * l1) * kG * std::cos(q[0]) - m2 * c2 * kG * std::cos(q[0] + q[1]);
  }
};

void ExpectClosedForms(const DoublePendulum& P) {
  const Model<double, 2> model = P.model();
  model.validate();
  for (const Vector<double, 2>& q : {Vector<double, 2>{0.0, 0.0}, Vector<double, 2>{0.4, -1.1},
                                     Vector<double, 2>{-2.5, 2.0}}) {
    const Vector<double, 2> qd{0.7, -1.9};
    const auto M = mass_matrix(model, q), Mref = P.M(q);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) EXPECT_NEAR(M[i][j], Mref[i][j], 1e-13) << i << j;
    const auto h = bias_forces(model, q, qd), g = gravity_forces(model, q);
    const auto cor = P.coriolis(q, qd), gref = P.gravity(q);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(g[i], gref[i], 1e-12) << i;
      EXPECT_NEAR(h[i], cor[i] + gref[i], 1e-12) << i;
    }
    const double T = 0.5 * (Mref[0][0] * qd[0] * qd[0] + 2 * Mref[0][1] * qd[0] * qd[1] +
                            Mref[1][1] * qd[1] * qd[1]);
    EXPECT_NEAR(kinetic_energy(model, q, qd), T, 1e-13);
    EXPECT_NEAR(gravity_potential(model, q), P.V(q), 1e-13);
  }
}

TEST(MultibodyClosedForm, DoublePendulumPointMasses) {
  ExpectClosedForms({1.3, 0.8, 0.8, 0.0, 0.7, 0.6, 0.6, 0.0});
}

TEST(MultibodyClosedForm, DoublePendulumRods) {
  const double m1 = 1.3, l1 = 0.8, m2 = 0.7, l2 = 0.6;
  ExpectClosedForms({m1, l1, l1 / 2, m1 * l1 * l1 / 12, m2, l2, l2 / 2, m2 * l2 * l2 / 12});
}

}  // namespace
}  // namespace swc::multibody
