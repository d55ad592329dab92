// Independent routes on a random 3-D tree (tests/multibody/random_tree.h): every quantity of the
// rigid-body layer is checked against another way of computing it.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "multibody/random_tree.h"
#include "swc/multibody/multibody.h"

namespace swc::multibody {
namespace {

using testing::kTreeN;
using testing::random_tree;
using testing::random_vector;
constexpr int N = kTreeN;
using Vec = Vector<double, N>;
using JetN = ceres::Jet<double, N>;
using Jet1 = ceres::Jet<double, 1>;

Vector<JetN, N> seeded(const Vec& q) {
  Vector<JetN, N> j;
  for (int i = 0; i < N; ++i) j[i] = JetN(q[i], i);
  return j;
}
template <class T>
Vector<T, N> constant(const Vec& x) {
  Vector<T, N> j;
  for (int i = 0; i < N; ++i) j[i] = T(x[i]);
  return j;
}
/// q + eps dir as a one-direction Jet.
Vector<Jet1, N> along(const Vec& q, const Vec& dir) {
  Vector<Jet1, N> j;
  for (int i = 0; i < N; ++i) {
    j[i] = Jet1(q[i]);
    j[i].v[0] = dir[i];
  }
  return j;
}
double scale_of(const Vec& v) {
  double s = 1.0;
  for (double x : v) s = std::max(s, std::abs(x));
  return s;
}

class MultibodyRoutes : public ::testing::Test {
 protected:
  const Model<double, N> model = random_tree();
  std::mt19937 rng{2024};
};

TEST_F(MultibodyRoutes, ModelIsValid) {
  EXPECT_NO_THROW(model.validate());
}

// 1/2 qd^T M qd against the kinetic energy summed body by body in world coordinates from the
// kinematics: 1/2 m |v_c|^2 + 1/2 w . (R Ic R^T) w.
TEST_F(MultibodyRoutes, MassMatrixQuadraticFormIsBodyByBodyKineticEnergy) {
  for (int trial = 0; trial < 5; ++trial) {
    const Vec q = random_vector(rng, 2.0), qd = random_vector(rng, 2.0);
    const auto M = mass_matrix(model, q);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) EXPECT_EQ(M[i][j], M[j][i]);
    const double quad = 0.5 * dot(qd, matvec(M, qd));
    Data<double, N> d;
    forward_kinematics(model, q, qd, d);
    double T = 0.0;
    for (int i = 0; i < N; ++i) {
      const Body<double>& b = model.bodies[i];
      const Vec3<double> vc = point_velocity(model, d, i, b.com);
      const Mat3<double> R = transpose(d.X0[i].E);
      const Vec3<double> w = R * d.v[i].w;
      T += 0.5 * b.mass * dot(vc, vc) + 0.5 * dot(w, (R * (b.inertia * transpose(R))) * w);
    }
    EXPECT_NEAR(quad, T, 1e-12 * std::max(1.0, T));
    EXPECT_NEAR(kinetic_energy(model, q, qd), T, 1e-12 * std::max(1.0, T));
  }
}

TEST_F(MultibodyRoutes, InverseDynamicsIsMassMatrixTimesQddPlusBias) {
  for (int trial = 0; trial < 5; ++trial) {
    const Vec q = random_vector(rng, 2.0), qd = random_vector(rng, 2.0),
              qdd = random_vector(rng, 3.0);
    const auto tau = inverse_dynamics(model, q, qd, qdd);
    const auto Mqdd = matvec(mass_matrix(model, q), qdd);
    const auto h = bias_forces(model, q, qd);
    for (int i = 0; i < N; ++i) EXPECT_NEAR(tau[i], Mqdd[i] + h[i], 1e-11 * scale_of(tau)) << i;
  }
}

// h = d/dt(dT/dqd) - dT/dq + dV/dq at qdd = 0. T is exactly quadratic in qd, so the momentum is
// p_i(q) = (T(q, qd + e_i) - T(q, qd - e_i)) / 2 without truncation error; its time derivative
// along q(t) = q + t qd is a one-direction Jet; dT/dq and dV/dq are N-direction Jets.
TEST_F(MultibodyRoutes, BiasForcesAreLagrangesEquations) {
  for (int trial = 0; trial < 5; ++trial) {
    const Vec q = random_vector(rng, 2.0), qd = random_vector(rng, 2.0);
    const auto h = bias_forces(model, q, qd);
    const JetN T = kinetic_energy(model, seeded(q), constant<JetN>(qd));
    const JetN V = gravity_potential(model, seeded(q));
    const auto g = gravity_forces(model, q);
    for (int i = 0; i < N; ++i) {
      Vec up = qd, down = qd;
      up[i] += 1.0;
      down[i] -= 1.0;
      const Jet1 p = 0.5 * (kinetic_energy(model, along(q, qd), constant<Jet1>(up)) -
                            kinetic_energy(model, along(q, qd), constant<Jet1>(down)));
      const double lagrange = p.v[0] - T.v[i] + V.v[i];
      EXPECT_NEAR(h[i], lagrange, 1e-10 * scale_of(h)) << "joint " << i;
      EXPECT_NEAR(g[i], V.v[i], 1e-11 * scale_of(g)) << "joint " << i;
    }
  }
}

TEST_F(MultibodyRoutes, PointJacobianIsDerivativeOfPointPosition) {
  const Vec3<double> p{0.3, -0.2, 0.5};
  for (int body = 0; body < N; ++body) {
    const Vec q = random_vector(rng, 2.0);
    const auto J = point_jacobian(model, q, body, p);
    Data<JetN, N> d;
    forward_kinematics(model, seeded(q), constant<JetN>(Vec{}), d);
    const Vec3<JetN> x = point_position(model, d, body, p);
    for (int j = 0; j < N; ++j) {
      EXPECT_NEAR(J[0][j], x.x.v[j], 1e-12) << body << " " << j;
      EXPECT_NEAR(J[1][j], x.y.v[j], 1e-12) << body << " " << j;
      EXPECT_NEAR(J[2][j], x.z.v[j], 1e-12) << body << " " << j;
    }
    // ... and the velocity of the point is J qd.
    const Vec qd = random_vector(rng, 2.0);
    Data<double, N> dd;
    forward_kinematics(model, q, qd, dd);
    const Vec3<double> v = point_velocity(model, dd, body, p);
    const auto Jqd = matvec(J, qd);
    EXPECT_NEAR(v.x, Jqd[0], 1e-12);
    EXPECT_NEAR(v.y, Jqd[1], 1e-12);
    EXPECT_NEAR(v.z, Jqd[2], 1e-12);
  }
}

// dJ/dt qd = d/dt [v(q(t), qd)] along q(t) = q + t qd (qdd = 0), a one-direction Jet.
TEST_F(MultibodyRoutes, PointBiasAccelerationIsTimeDerivativeOfPointVelocity) {
  const Vec3<double> p{-0.4, 0.1, 0.25};
  for (int body = 0; body < N; ++body) {
    const Vec q = random_vector(rng, 2.0), qd = random_vector(rng, 2.0);
    const Vec3<double> a = point_bias_acceleration(model, q, qd, body, p);
    Data<Jet1, N> d;
    forward_kinematics(model, along(q, qd), constant<Jet1>(qd), d);
    const Vec3<Jet1> v = point_velocity(model, d, body, p);
    const double s = std::max({1.0, std::abs(a.x), std::abs(a.y), std::abs(a.z)});
    EXPECT_NEAR(a.x, v.x.v[0], 1e-12 * s) << body;
    EXPECT_NEAR(a.y, v.y.v[0], 1e-12 * s) << body;
    EXPECT_NEAR(a.z, v.z.v[0], 1e-12 * s) << body;
  }
}

TEST_F(MultibodyRoutes, MomentaAreSumsOverBodies) {
  for (int trial = 0; trial < 3; ++trial) {
    const Vec q = random_vector(rng, 2.0), qd = random_vector(rng, 2.0);
    const Vec3<double> P{0.7, -0.3, 1.1};
    Data<double, N> d;
    forward_kinematics(model, q, qd, d);
    Vec3<double> L{0, 0, 0}, mc{0, 0, 0}, mv{0, 0, 0};
    double m = 0.0;
    for (int i = 0; i < N; ++i) {
      const Body<double>& b = model.bodies[i];
      const Vec3<double> c = point_position(model, d, i, b.com);
      const Vec3<double> vc = point_velocity(model, d, i, b.com);
      const Mat3<double> R = transpose(d.X0[i].E);
      const Vec3<double> w = R * d.v[i].w;
      L = L + cross(c - P, b.mass * vc) + (R * (b.inertia * transpose(R))) * w;
      mc = mc + b.mass * c;
      mv = mv + b.mass * vc;
      m += b.mass;
    }
    const Vec3<double> La = angular_momentum_about(model, q, qd, P);
    EXPECT_NEAR(La.x, L.x, 1e-12 * 10);
    EXPECT_NEAR(La.y, L.y, 1e-12 * 10);
    EXPECT_NEAR(La.z, L.z, 1e-12 * 10);
    EXPECT_DOUBLE_EQ(total_mass(model), m);
    const Vec3<double> c = center_of_mass(model, q), cd = com_velocity(model, q, qd),
                       p = linear_momentum(model, q, qd);
    EXPECT_NEAR(c.x, mc.x / m, 1e-14 * 10);
    EXPECT_NEAR(c.y, mc.y / m, 1e-14 * 10);
    EXPECT_NEAR(c.z, mc.z / m, 1e-14 * 10);
    EXPECT_NEAR(p.x, mv.x, 1e-12);
    EXPECT_NEAR(p.y, mv.y, 1e-12);
    EXPECT_NEAR(p.z, mv.z, 1e-12);
    // com velocity against the Jet time derivative of the centre of mass.
    const Vec3<Jet1> cj = center_of_mass(model, along(q, qd));
    EXPECT_NEAR(cd.x, cj.x.v[0], 1e-12);
    EXPECT_NEAR(cd.y, cj.y.v[0], 1e-12);
    EXPECT_NEAR(cd.z, cj.z.v[0], 1e-12);
  }
}

// p = M_total dc/dt (the two are computed by separate sums in the library).
TEST_F(MultibodyRoutes, LinearMomentumIsTotalMassTimesComVelocity) {
  const Vec q = random_vector(rng, 2.0), qd = random_vector(rng, 2.0);
  const Vec3<double> p = linear_momentum(model, q, qd), cd = com_velocity(model, q, qd);
  const double m = total_mass(model);
  EXPECT_NEAR(p.x, m * cd.x, 1e-12);
  EXPECT_NEAR(p.y, m * cd.y, 1e-12);
  EXPECT_NEAR(p.z, m * cd.z, 1e-12);
}

TEST_F(MultibodyRoutes, ForwardDynamicsInvertsInverseDynamics) {
  for (int trial = 0; trial < 5; ++trial) {
    const Vec q = random_vector(rng, 2.0), qd = random_vector(rng, 2.0),
              tau = random_vector(rng, 5.0);
    const Vec qdd = forward_dynamics(model, q, qd, tau);
    const Vec back = inverse_dynamics(model, q, qd, qdd);
    for (int i = 0; i < N; ++i) EXPECT_NEAR(back[i], tau[i], 1e-10 * scale_of(tau)) << i;
    // The tree-sparse factorisation and the dense Cholesky agree.
    const auto M = mass_matrix(model, q);
    const auto h = bias_forces(model, q, qd);
    Vec r;
    for (int i = 0; i < N; ++i) r[i] = tau[i] - h[i];
    const Vec dense = solve_spd(M, r);
    for (int i = 0; i < N; ++i) EXPECT_NEAR(qdd[i], dense[i], 1e-10 * scale_of(dense)) << i;
  }
}

// The tree-sparse factor has no fill-in: L_ij = 0 unless j is an ancestor of i, and L^T D L = M.
TEST_F(MultibodyRoutes, TreeFactorisationReproducesMassMatrix) {
  const Vec q = random_vector(rng, 2.0);
  const auto M = mass_matrix(model, q);
  auto F = M;
  ltdl_factor(model, F);
  auto is_ancestor = [&](int j, int i) {
    for (int k = model.bodies[i].parent; k >= 0; k = model.bodies[k].parent)
      if (k == j) return true;
    return false;
  };
  Matrix<double, N, N> L{};
  for (int i = 0; i < N; ++i) {
    L[i][i] = 1.0;
    for (int j = 0; j < i; ++j) {
      if (!is_ancestor(j, i)) {
        EXPECT_EQ(M[i][j], 0.0) << "M has no entry between branches";
      }
      L[i][j] = is_ancestor(j, i) ? F[i][j] : 0.0;
    }
  }
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      double s = 0.0;
      for (int k = 0; k < N; ++k) s += L[k][i] * F[k][k] * L[k][j];
      EXPECT_NEAR(s, M[i][j], 1e-12 * 10) << i << " " << j;
    }
}

// Energy along the passive flow qdd = forward_dynamics(q, qd, 0), classical RK4 with step h:
// the drift of E = T + V over a fixed time is O(h^4), so halving h divides it by about 16.
TEST_F(MultibodyRoutes, EnergyIsConservedAlongPassiveFlow) {
  const Vec q0 = random_vector(rng, 1.0), qd0 = random_vector(rng, 1.0);
  auto energy = [&](const Vec& q, const Vec& qd) {
    return kinetic_energy(model, q, qd) + gravity_potential(model, q);
  };
  auto drift = [&](int steps) {
    const double t_end = 0.5, h = t_end / steps;
    Vec q = q0, qd = qd0;
    const Vec zero{};
    auto f = [&](const Vec& x, const Vec& v) { return forward_dynamics(model, x, v, zero); };
    for (int s = 0; s < steps; ++s) {
      Vec q2, v2, q3, v3, q4, v4;
      const Vec a1 = f(q, qd);
      for (int i = 0; i < N; ++i) q2[i] = q[i] + 0.5 * h * qd[i], v2[i] = qd[i] + 0.5 * h * a1[i];
      const Vec a2 = f(q2, v2);
      for (int i = 0; i < N; ++i) q3[i] = q[i] + 0.5 * h * v2[i], v3[i] = qd[i] + 0.5 * h * a2[i];
      const Vec a3 = f(q3, v3);
      for (int i = 0; i < N; ++i) q4[i] = q[i] + h * v3[i], v4[i] = qd[i] + h * a3[i];
      const Vec a4 = f(q4, v4);
      for (int i = 0; i < N; ++i) {
        q[i] += h / 6.0 * (qd[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        qd[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
      }
    }
    return std::abs(energy(q, qd) - energy(q0, qd0));
  };
  const double d1 = drift(400), d2 = drift(800);
  const double E = std::abs(energy(q0, qd0)) + kinetic_energy(model, q0, qd0);
  EXPECT_LT(d1, 1e-6 * E);
  // Fourth order: the ratio is about 16 unless the drift is already at rounding level.
  if (d2 > 1e-12 * E) {
    EXPECT_GT(d1 / d2, 10.0) << d1 << " " << d2;
  }
}

// Coordinates q with theta = A q: the pulled-back mass matrix gives the same kinetic energy, the
// pulled-back forces the same power, and the maps invert each other.
TEST_F(MultibodyRoutes, CoordinateMapPullsBackMassMatrixAndForces) {
  Matrix<double, N, N> A{};
  for (int i = 0; i < N; ++i) {
    A[i][i] = 1.0;
    if (i > 0) A[i][i - 1] = -1.0;
  }
  A[0][3] = 0.5;
  const CoordinateMap<N> map(A);
  const Vec q = random_vector(rng, 1.0), qd = random_vector(rng, 1.0),
            qdd = random_vector(rng, 1.0);
  const Vec th = map.to_joint(q), thd = map.to_joint(qd), thdd = map.to_joint(qdd);
  const auto Mq = map.pull_back(mass_matrix(model, th));
  EXPECT_NEAR(0.5 * dot(qd, matvec(Mq, qd)), kinetic_energy(model, th, thd), 1e-12);
  const Vec tau_th = inverse_dynamics(model, th, thd, thdd);
  const Vec Qq = map.pull_back(tau_th);
  EXPECT_NEAR(dot(Qq, qd), dot(tau_th, thd), 1e-11);
  const Vec back = map.from_joint(th), tau_back = map.push_forward(Qq);
  for (int i = 0; i < N; ++i) {
    EXPECT_NEAR(back[i], q[i], 1e-14 * 10);
    EXPECT_NEAR(tau_back[i], tau_th[i], 1e-12 * scale_of(tau_th));
  }
  // M_q qdd + h_q = A^T tau_theta.
  const Vec hq = map.pull_back(bias_forces(model, th, thd));
  const Vec lhs = matvec(Mq, qdd);
  for (int i = 0; i < N; ++i) EXPECT_NEAR(lhs[i] + hq[i], Qq[i], 1e-11 * scale_of(Qq));
}

}  // namespace
}  // namespace swc::multibody
