// Closed forms, derived by hand (Lagrange) in this file: a single pendulum, a mass on an inclined
// slider, a cart-pole (prismatic then revolute), and a 3-D pan-tilt arm whose two axes are
// perpendicular (z, then x).
#include <gtest/gtest.h>

#include <cmath>

#include "swc/core/error.h"
#include "swc/multibody/multibody.h"

namespace swc::multibody {
namespace {

constexpr double kG = 9.81;

// Pendulum about z, centre of mass at distance c below the pivot along -y, inertia I about it:
// M = I + m c^2, h = m g c sin q, V = -m g c cos q.
TEST(MultibodyClosedForm, SinglePendulum) {
  const double m = 0.9, c = 0.35, I = 0.02;
  Model<double, 1> model;
  model.bodies[0] = {"rod", -1, JointType::Revolute, {0, 0, 1}, identity_transform<double>(), m,
                     {0, -c, 0}, {{0.5, 0, 0, 0, 0.5, 0, 0, 0, I}}};
  model.gravity = {0, -kG, 0};
  model.validate();
  for (double q : {0.0, 0.3, -2.0}) {
    const double qd = 1.7;
    EXPECT_NEAR(mass_matrix(model, Vector<double, 1>{q})[0][0], I + m * c * c, 1e-15);
    EXPECT_NEAR(bias_forces(model, Vector<double, 1>{q}, Vector<double, 1>{qd})[0],
                m * kG * c * std::sin(q), 1e-14);
    EXPECT_NEAR(gravity_potential(model, Vector<double, 1>{q}), -m * kG * c * std::cos(q), 1e-14);
    EXPECT_NEAR(kinetic_energy(model, Vector<double, 1>{q}, Vector<double, 1>{qd}),
                0.5 * (I + m * c * c) * qd * qd, 1e-14);
    const Vector<double, 1> qdd = forward_dynamics(model, Vector<double, 1>{q},
                                                   Vector<double, 1>{qd}, Vector<double, 1>{0.0});
    EXPECT_NEAR(qdd[0], -m * kG * c * std::sin(q) / (I + m * c * c), 1e-14);
  }
}

// Mass m on a slider along (cos a, sin a, 0) from the world origin: M = m, h = m g sin a,
// V = m g (q sin a + com_y).
TEST(MultibodyClosedForm, MassOnInclinedSlider) {
  const double m = 2.5, a = 0.4;
  Model<double, 1> model;
  model.bodies[0] = {"slider", -1, JointType::Prismatic, {std::cos(a), std::sin(a), 0},
                     identity_transform<double>(), m, {0.1, 0.2, 0}, zero_mat3<double>()};
  model.gravity = {0, -kG, 0};
  model.validate();
  const Vector<double, 1> q{0.8}, qd{-1.2};
  EXPECT_NEAR(mass_matrix(model, q)[0][0], m, 1e-15);
  EXPECT_NEAR(bias_forces(model, q, qd)[0], m * kG * std::sin(a), 1e-14);
  EXPECT_NEAR(gravity_potential(model, q), m * kG * (0.8 * std::sin(a) + 0.2), 1e-14);
  EXPECT_NEAR(kinetic_energy(model, q, qd), 0.5 * m * 1.44, 1e-14);
  // The slider's point velocity is qd along the axis.
  Data<double, 1> d;
  forward_kinematics(model, q, qd, d);
  const Vec3<double> v = point_velocity(model, d, 0, Vec3<double>{0.1, 0.2, 0});
  EXPECT_NEAR(v.x, -1.2 * std::cos(a), 1e-15);
  EXPECT_NEAR(v.y, -1.2 * std::sin(a), 1e-15);
}

// Cart (mass m1) on a horizontal slider, pendulum (point mass m2 at length l, angle th from -y):
// M = [m1 + m2, m2 l cos th; m2 l cos th, m2 l^2], h = (-m2 l sin th thd^2, m2 g l sin th).
TEST(MultibodyClosedForm, CartPole) {
  const double m1 = 1.5, m2 = 0.4, l = 0.7;
  Model<double, 2> model;
  model.bodies[0] = {"cart", -1, JointType::Prismatic, {1, 0, 0}, identity_transform<double>(), m1,
                     {0, 0, 0}, zero_mat3<double>()};
  model.bodies[1] = {"pole", 0, JointType::Revolute, {0, 0, 1}, identity_transform<double>(), m2,
                     {0, -l, 0}, zero_mat3<double>()};
  model.gravity = {0, -kG, 0};
  model.validate();
  const Vector<double, 2> q{0.3, 0.9}, qd{-0.5, 2.0};
  const auto M = mass_matrix(model, q);
  const double c = std::cos(q[1]), s = std::sin(q[1]);
  EXPECT_NEAR(M[0][0], m1 + m2, 1e-15);
  EXPECT_NEAR(M[0][1], m2 * l * c, 1e-15);
  EXPECT_NEAR(M[1][0], m2 * l * c, 1e-15);
  EXPECT_NEAR(M[1][1], m2 * l * l, 1e-15);
  const auto h = bias_forces(model, q, qd);
  EXPECT_NEAR(h[0], -m2 * l * s * qd[1] * qd[1], 1e-14);
  EXPECT_NEAR(h[1], m2 * kG * l * s, 1e-14);
}

// Pan-tilt: joint 0 about world z, joint 1 about body-0 x at height d on the z axis; body 1 has a
// point-mass part m at (0, l, 0) and principal inertia diag(Ix, Iy, Iz) about it. With
// c = cos q1, s = sin q1, its angular velocity in body-1 axes is (q1d, q0d s, q0d c) and the mass
// point, at R_z(q0) (0, l c, d + l s), has speed^2 = l^2 (c^2 q0d^2 + q1d^2), so
//   M = diag(a(q1), m l^2 + Ix),  a = (m l^2 + Iz) c^2 + Iy s^2,
//   h = (a' q0d q1d, -a'/2 q0d^2) + (0, m g l c),  a' = 2 s c (Iy - m l^2 - Iz),
// with gravity along -z, V = m g (d + l s).
TEST(MultibodyClosedForm, PanTiltWithPerpendicularAxes) {
  const double m = 1.1, l = 0.6, d = 0.25, Ix = 0.03, Iy = 0.05, Iz = 0.07;
  Model<double, 2> model;
  model.bodies[0] = {"pan", -1, JointType::Revolute, {0, 0, 1}, identity_transform<double>(), 0.0,
                     {0, 0, 0}, zero_mat3<double>()};
  model.bodies[1] = {"tilt", 0, JointType::Revolute, {1, 0, 0}, translation<double>({0, 0, d}), m,
                     {0, l, 0}, {{Ix, 0, 0, 0, Iy, 0, 0, 0, Iz}}};
  model.gravity = {0, 0, -kG};
  model.validate();
  const Vector<double, 2> q{0.7, -0.4}, qd{1.3, -0.8};
  const double c = std::cos(q[1]), s = std::sin(q[1]);
  const double a = (m * l * l + Iz) * c * c + Iy * s * s;
  const double ap = 2 * s * c * (Iy - m * l * l - Iz);
  const auto M = mass_matrix(model, q);
  EXPECT_NEAR(M[0][0], a, 1e-15);
  EXPECT_NEAR(M[0][1], 0.0, 1e-15);
  EXPECT_NEAR(M[1][1], m * l * l + Ix, 1e-15);
  const auto h = bias_forces(model, q, qd);
  EXPECT_NEAR(h[0], ap * qd[0] * qd[1], 1e-14);
  EXPECT_NEAR(h[1], -0.5 * ap * qd[0] * qd[0] + m * kG * l * c, 1e-14);
  EXPECT_NEAR(gravity_potential(model, q), m * kG * (d + l * s), 1e-14);
  // The mass point: R_z(q0) (0, l c, d + l s).
  Data<double, 2> dd;
  forward_kinematics(model, q, qd, dd);
  const Vec3<double> x = point_position(model, dd, 1, Vec3<double>{0, l, 0});
  EXPECT_NEAR(x.x, -l * c * std::sin(q[0]), 1e-15);
  EXPECT_NEAR(x.y, l * c * std::cos(q[0]), 1e-15);
  EXPECT_NEAR(x.z, d + l * s, 1e-15);
}

TEST(MultibodyValidate, RejectsBadModelsNamingTheField) {
  auto good = [] {
    Model<double, 2> m;
    m.bodies[0] = {"a", -1, JointType::Revolute, {0, 0, 1}, identity_transform<double>(), 1.0,
                   {0, -1, 0}, zero_mat3<double>()};
    m.bodies[1] = {"b", 0, JointType::Revolute, {0, 0, 1}, translation<double>({0, -1, 0}), 1.0,
                   {0, -1, 0}, zero_mat3<double>()};
    return m;
  };
  EXPECT_NO_THROW(good().validate());
  auto expect_throw = [](const Model<double, 2>& m, const std::string& needle) {
    try {
      m.validate();
      ADD_FAILURE() << "no exception; expected one mentioning " << needle;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto m = good();
  m.bodies[1].parent = 1;
  expect_throw(m, "body 1 'b': parent = 1");
  m = good();
  m.bodies[0].parent = -2;
  expect_throw(m, "parent = -2");
  m = good();
  m.bodies[0].axis = {0, 0, 2};
  expect_throw(m, "axis");
  m = good();
  m.bodies[1].mass = -1.0;
  expect_throw(m, "mass = -1");
  m = good();
  m.bodies[1].mass = std::nan("");
  expect_throw(m, "mass = nan");
  m = good();
  m.bodies[1].placement.E = Mat3<double>{{1, 0, 0, 0, 1, 0, 0, 0, -1}};
  expect_throw(m, "placement.E");
  m = good();
  m.bodies[1].inertia = Mat3<double>{{1, 0.5, 0, 0, 1, 0, 0, 0, 1}};
  expect_throw(m, "not symmetric");
  m = good();
  m.bodies[1].inertia = Mat3<double>{{1, 0, 0, 0, -1, 0, 0, 0, 1}};
  expect_throw(m, "positive semi-definite");
  m = good();
  m.bodies[0].mass = m.bodies[1].mass = 0.0;
  expect_throw(m, "total mass");
  m = good();
  m.gravity = {0, INFINITY, 0};
  expect_throw(m, "gravity");
}

TEST(MultibodyValidate, CoordinateMapRejectsSingularMatrix) {
  EXPECT_THROW(CoordinateMap<2>(Matrix<double, 2, 2>{{{1, 2}, {2, 4}}}), InvalidArgument);
  EXPECT_THROW(CoordinateMap<2>(Matrix<double, 2, 2>{{{1, NAN}, {0, 1}}}), InvalidArgument);
  const CoordinateMap<2> map(Matrix<double, 2, 2>{{{0, 2}, {1, 1}}});
  const auto& B = map.A_inverse();
  EXPECT_DOUBLE_EQ(B[0][0], -0.5);
  EXPECT_DOUBLE_EQ(B[0][1], 1.0);
  EXPECT_DOUBLE_EQ(B[1][0], 0.5);
  EXPECT_DOUBLE_EQ(B[1][1], 0.0);
}

}  // namespace
}  // namespace swc::multibody
