// The compass model (swc/models/compass.h) against an independent Cartesian reference
// (tests/common/mechanics_reference.h): mass matrix, potential, Euler–Lagrange, canonical form,
// power balance, mirror reversibility, heights, and parameter validation.
//
// Tolerances are relative to the natural scale of each quantity (stated per test); the measured
// maxima are printed so that a regression in accuracy is visible before it fails.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <string>

#include "common/mechanics_reference.h"
#include "swc/core/error.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"

namespace swc {
namespace {

using ref::show;
using J1 = ceres::Jet<double, 1>;
using J2 = ceres::Jet<double, 2>;
using J4 = ceres::Jet<double, 4>;

using ref::kSamples;
using ref::report;

// ------------------------------------------------------------------------------------------
// The reference itself: its hand-written Jacobians against Jets of its positions.

TEST(CompassReference, HandJacobiansMatchJetsOfPositions) {
  ref::Sampler S(11);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto x = S.state();
    // Positions along the time direction: q(t) = q + qd t.
    J1 q1(x[0]), q2(x[1]);
    q1.v[0] = x[2];
    q2.v[0] = x[3];
    const auto r = ref::positions(P, q1, q2);
    const auto v = ref::velocities(P, x[0], x[1], x[2], x[3]);
    const std::array<double, 8> jet{
        r.hip[0].v[0],        r.hip[1].v[0],        r.stance_mass[0].v[0], r.stance_mass[1].v[0],
        r.swing_mass[0].v[0], r.swing_mass[1].v[0], r.swing_foot[0].v[0],  r.swing_foot[1].v[0]};
    const std::array<double, 8> hand{v.hip[0],         v.hip[1],        v.stance_mass[0],
                                     v.stance_mass[1], v.swing_mass[0], v.swing_mass[1],
                                     v.swing_foot[0],  v.swing_foot[1]};
    const double scale = P.L * (std::abs(x[2]) + std::abs(x[3])) + 1e-300;
    const double err = ref::max_abs_diff(jet, hand) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-15) << "jet " << show(jet) << "\nhand " << show(hand);
  }
  report("Jacobian rel err", worst);
}

// ------------------------------------------------------------------------------------------
// 1. Mass matrix and potential.

TEST(CompassModel, MassMatrixIsHessianOfCartesianKineticEnergy) {
  ref::Sampler S(1);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto x = S.state();
    const Eigen::Matrix2d H = ref::mass_matrix_hessian(P, x[0], x[1]);
    const Eigen::Matrix2d Jm = ref::mass_matrix_jacobian(P, x[0], x[1]);
    const Mass2<double> M = compass::mass_matrix(P, x[0], x[1]);
    Eigen::Matrix2d Mm;
    Mm << M.m11, M.m12, M.m12, M.m22;
    const double scale = H.cwiseAbs().maxCoeff();
    const double err = (Mm - H).cwiseAbs().maxCoeff() / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-14) << "swc M:" << show(Eigen::MatrixXd(Mm))
                          << "\nHessian of T:" << show(Eigen::MatrixXd(H));
    ASSERT_LE((Jm - H).cwiseAbs().maxCoeff() / scale, 1e-14) << "the two reference routes differ";
    // Kinetic energy itself.
    const double T = ref::kinetic(P, x[0], x[1], x[2], x[3]);
    const double Tm = compass::kinetic_energy(P, State4<double>{x[0], x[1], x[2], x[3]});
    ASSERT_NEAR(Tm, T, 1e-14 * scale * (x[2] * x[2] + x[3] * x[3]) + 1e-300);
  }
  report("M(q) vs Hessian of Cartesian T, rel", worst);
}

// The paper (Sec. III-A) prints M11 = (m1 + 2 m2) L^2 + m2 (L - b)^2. The Cartesian kinetic energy
// gives (m1 + m2) L^2 + m2 (L - b)^2: the printed value is larger by exactly m2 L^2.
TEST(CompassModel, PaperPrintedM11DiffersFromPhysicsByM2L2) {
  ref::Sampler S(2);
  for (int n = 0; n < 50; ++n) {
    const CompassParams P = n == 0 ? CompassParams{} : S.params();  // n = 0: Fig. 3's parameters
    const double q1 = S.uniform(-1.0, 1.0), q2 = S.uniform(-1.0, 1.0);
    const double M11_physics = ref::mass_matrix_hessian(P, q1, q2)(0, 0);
    const double M11_paper = (P.m1 + 2.0 * P.m2) * P.L * P.L + P.m2 * (P.L - P.b) * (P.L - P.b);
    const double M11_swc = compass::mass_matrix(P, q1, q2).m11;
    EXPECT_NEAR(M11_swc, M11_physics, 1e-14 * M11_physics);
    EXPECT_NEAR(M11_paper - M11_physics, P.m2 * P.L * P.L, 1e-13 * M11_physics);
    // The discrepancy is real, not rounding: m2 L^2 / M11 >= m2 / (m1 + 2 m2) >= 3 % here.
    EXPECT_GT((M11_paper - M11_physics) / M11_physics, 0.02);
  }
  const CompassParams fig3;  // m1 = 2, m2 = 1.2, L = 0.4, b = 0.2
  EXPECT_NEAR(ref::mass_matrix_hessian(fig3, 0.1, -0.1)(0, 0), 0.56, 1e-15);  // paper: 0.752
}

TEST(CompassModel, PotentialIsSumOfMassHeightsAndGradientMatchesJets) {
  ref::Sampler S(3);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto x = S.state();
    const double scale = ref::total_mass(P) * P.g * P.L;
    const double U = ref::potential(P, x[0], x[1]);
    const double Um = compass::potential(P, x[0], x[1]);
    worst = std::max(worst, std::abs(U - Um) / scale);
    ASSERT_NEAR(Um, U, 1e-14 * scale);
    const J2 Uj = ref::potential(P, J2(x[0], 0), J2(x[1], 1));
    const auto dU = compass::potential_gradient(P, x[0], x[1]);
    ASSERT_NEAR(dU[0], Uj.v[0], 1e-14 * scale);
    ASSERT_NEAR(dU[1], Uj.v[1], 1e-14 * scale);
  }
  report("U vs sum m g y, rel", worst);
}

TEST(CompassModel, CanonicalMomentaAreDerivativeOfCartesianLagrangian) {
  ref::Sampler S(4);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const auto p = ref::momenta(P, x[0], x[1], x[2], x[3]);
    const State4<double> z = compass::to_canonical(P, x);
    const double scale = ref::max_abs(p) + 1e-300;
    ASSERT_LE(ref::max_abs_diff(std::array<double, 2>{z[2], z[3]}, p) / scale, 1e-14)
        << "swc p " << show(z) << "\nref p " << show(p);
    EXPECT_EQ(z[0], x[0]);
    EXPECT_EQ(z[1], x[1]);
    const State4<double> back = compass::to_velocity(P, z);
    ASSERT_LE(ref::max_abs_diff(back, x) / ref::max_abs(x), 1e-13)
        << show(back) << " vs " << show(x);
  }
}

// ------------------------------------------------------------------------------------------
// 2. Equations of motion.

TEST(CompassModel, VelocityFlowMatchesJetEulerLagrange) {
  ref::Sampler S(5);
  double worst = 0.0, worst_residual = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const double tau = n % 4 == 0 ? 0.0 : S.uniform(-30.0, 30.0);
    const Eigen::Vector2d Q(-tau, tau);  // hip torque on the swing leg, reaction on the stance leg
    const Eigen::Vector2d qdd_ref = ref::accelerations(P, a, Q);
    const State4<double> f = compass::flow(P, x, tau);
    EXPECT_EQ(f[0], x[2]);
    EXPECT_EQ(f[1], x[3]);
    const std::array<double, 2> qdd{f[2], f[3]};
    const double scale = std::max(qdd_ref.cwiseAbs().maxCoeff(), P.g / P.L);
    const double err = ref::max_abs_diff(qdd, qdd_ref) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-12) << "state " << show(x) << " tau " << tau << "\nswc qdd " << show(qdd)
                          << "\nEuler-Lagrange qdd " << show(qdd_ref);
    // The residual of Euler–Lagrange at swc's accelerations, relative to the generalised forces'
    // scale (M qdd).
    const Eigen::Vector2d E = ref::euler_lagrange_residual(P, a, Eigen::Vector2d(f[2], f[3]), Q);
    const double fscale = ref::mass_matrix_hessian(P, x[0], x[1]).cwiseAbs().maxCoeff() * scale;
    worst_residual = std::max(worst_residual, E.cwiseAbs().maxCoeff() / fscale);
    ASSERT_LE(E.cwiseAbs().maxCoeff() / fscale, 1e-12) << "E-L residual " << E.transpose();
  }
  report("qdd vs Jet Euler-Lagrange, rel", worst);
  report("Euler-Lagrange residual at swc qdd, rel", worst_residual);
}

// The hip torque's generalised force, derived from force couples by virtual work (no reference to
// the model's sign convention), is (-tau, +tau); and the flow applies exactly that.
TEST(CompassModel, HipTorqueGeneralisedForceFromForceCouples) {
  ref::Sampler S(6);
  for (int n = 0; n < 100; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const double tau = S.uniform(-30.0, 30.0);
    const Eigen::Vector2d Q = ref::hip_torque_generalised_force(P, a[0], a[1], tau);
    ASSERT_NEAR(Q[0], -tau, 1e-13 * std::abs(tau)) << Q.transpose();
    ASSERT_NEAR(Q[1], tau, 1e-13 * std::abs(tau)) << Q.transpose();
    // M (qdd(tau) - qdd(0)) = Q.
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const auto f1 = compass::flow(P, x, tau), f0 = compass::flow(P, x, 0.0);
    const Eigen::Vector2d dQ =
        ref::mass_matrix_hessian(P, a[0], a[1]) * Eigen::Vector2d(f1[2] - f0[2], f1[3] - f0[3]);
    const double scale = std::max({std::abs(tau), ref::max_abs(f0) * P.m2 * P.L * P.L, 1e-300});
    ASSERT_LE((dQ - Q).cwiseAbs().maxCoeff() / scale, 1e-12)
        << dQ.transpose() << " vs " << Q.transpose();
  }
}

// Canonical flow (q, p)' against the velocity flow transformed by p = dL/dqd: q' = qd and
// p' = d/dt p(q, qd) along the velocity flow, by a Jet carrying the time direction.
TEST(CompassModel, CanonicalFlowMatchesVelocityFlow) {
  ref::Sampler S(7);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const double tau = n % 4 == 0 ? 0.0 : S.uniform(-30.0, 30.0);
    const State4<double> f = compass::flow(P, x, tau);
    J1 q1(x[0]), q2(x[1]), qd1(x[2]), qd2(x[3]);
    q1.v[0] = f[0];
    q2.v[0] = f[1];
    qd1.v[0] = f[2];
    qd2.v[0] = f[3];
    const auto p = ref::momenta(P, q1, q2, qd1, qd2);
    const State4<double> z{x[0], x[1], p[0].a, p[1].a};
    const State4<double> g = compass::flow_canonical(P, z, tau);
    const State4<double> expect{x[2], x[3], p[0].v[0], p[1].v[0]};
    // Scale: the size of the momentum rates, or the gravity torque m g L if these are small.
    const double scale =
        std::max({ref::max_abs(expect), ref::total_mass(P) * P.g * P.L, std::abs(tau)});
    const double err = ref::max_abs_diff(g, expect) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-12) << "z " << show(z) << " tau " << tau << "\nflow_canonical " << show(g)
                          << "\nd/dt (q, M qd) " << show(expect);
  }
  report("flow_canonical vs transformed velocity flow, rel", worst);
}

// dH0/dt = grad H0 . f = tau (qd2 - qd1): the hip actuator's power, Q . qd with Q = (-tau, tau).
// H0 from the Cartesian reference with Jets (velocity form), and in canonical form
// H0(q, p) = 1/2 p^T M(q)^-1 p + U(q) with the reference M.
TEST(CompassModel, EnergyRateIsHipTorquePower) {
  ref::Sampler S(8);
  double worst_passive = 0.0, worst_forced = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const double tau = n % 2 == 0 ? 0.0 : S.uniform(-30.0, 30.0);
    const State4<double> f = compass::flow(P, x, tau);
    const J4 E = ref::kinetic(P, J4(x[0], 0), J4(x[1], 1), J4(x[2], 2), J4(x[3], 3)) +
                 ref::potential(P, J4(x[0], 0), J4(x[1], 1));
    double rate = 0.0, scale = 0.0;
    for (int i = 0; i < 4; ++i) {
      rate += E.v[i] * f[i];
      scale += std::abs(E.v[i] * f[i]);
    }
    const double power = tau * (x[3] - x[2]);
    scale = std::max(scale, 1e-300);
    const double err = std::abs(rate - power) / scale;
    double& worst = tau == 0.0 ? worst_passive : worst_forced;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-12) << "x " << show(x) << " tau " << tau << ": dH0/dt " << rate
                          << " vs tau (qd2 - qd1) " << power;
    // The opposite sign would be wrong whenever the power is not negligible.
    if (std::abs(power) > 1e-3 * scale) {
      EXPECT_GT(std::abs(rate + power), 1e-6 * scale);
    }
    // swc's own energy() has the same gradient along f.
    const J4 Em =
        compass::energy(P, State4<J4>{J4(x[0], 0), J4(x[1], 1), J4(x[2], 2), J4(x[3], 3)});
    double rate_m = 0.0;
    for (int i = 0; i < 4; ++i) rate_m += Em.v[i] * f[i];
    ASSERT_LE(std::abs(rate_m - power) / scale, 1e-12);
    // Canonical form.
    const auto p = ref::momenta(P, x[0], x[1], x[2], x[3]);
    const State4<double> z{x[0], x[1], p[0], p[1]};
    const State4<J4> zj{J4(z[0], 0), J4(z[1], 1), J4(z[2], 2), J4(z[3], 3)};
    const Eigen::Matrix<J4, 2, 2> M = ref::mass_matrix_jacobian(P, zj[0], zj[1]);
    const J4 det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
    const J4 Tc =
        J4(0.5) *
        (M(1, 1) * zj[2] * zj[2] - J4(2.0) * M(0, 1) * zj[2] * zj[3] + M(0, 0) * zj[3] * zj[3]) /
        det;
    const J4 Hc = Tc + ref::potential(P, zj[0], zj[1]);
    const State4<double> g = compass::flow_canonical(P, z, tau);
    double rate_c = 0.0, scale_c = 0.0;
    for (int i = 0; i < 4; ++i) {
      rate_c += Hc.v[i] * g[i];
      scale_c += std::abs(Hc.v[i] * g[i]);
    }
    ASSERT_LE(std::abs(rate_c - power) / std::max(scale_c, 1e-300), 1e-12)
        << "canonical dH0/dt " << rate_c << " vs " << power;
  }
  report("dH0/dt (tau = 0), rel to sum |terms|", worst_passive);
  report("dH0/dt - tau (qd2 - qd1), rel", worst_forced);
}

// ------------------------------------------------------------------------------------------
// 3. Reversibility under the mirror on level ground.
//
// Canonical form: R(q, p) = (-q, p), DR = diag(-1, -1, 1, 1). R is a reversing symmetry of
// z' = F(z) iff F(R z) = -DR F(z) (then t -> R z(-t) is again a solution). Check: the q-part of
// F(Rz) is M(-q)^-1 p = M(q)^-1 p = q', and -DR gives +q'; the p-part is -dH0/dq at -q, which is
// +dH0/dq(q) = -p' since H0 is even in q; -DR gives -p'.
//
// Velocity form: R(q, qd) = (-q, qd) (M(-q) = M(q), so p unchanged <=> qd unchanged). With
// f(x) = (qd, a(q, qd)): t -> (-q(-t), qd(-t)) solves the same ODE iff its derivative
// (q'(-t), -qd'(-t)) = (qd(-t), -a(q(-t), qd(-t))) equals f at (-q(-t), qd(-t)) = (qd, a(-q, qd)).
// So the identity is the same one, f(R x) = -DR f(x): first block qd = qd (trivial), second block
// a(-q, qd) = -a(q, qd). (Not f(Rx) = DR f(x), which would demand a(-q, qd) = a(q, qd) and
// qd = -qd.) With a hip torque the closed loop is reversible iff tau(Rx) = -tau(x).
TEST(CompassModel, VectorFieldIsReversibleUnderMirrorOnLevelGround) {
  ref::Sampler S(9);
  const std::array<double, 4> DR{-1.0, -1.0, 1.0, 1.0};
  double worst = 0.0;
  int wrong_identity_fails = 0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const State4<double> Rx = compass::mirror_reset(P, x);
    ASSERT_EQ(Rx[0], -x[0]);
    ASSERT_EQ(Rx[1], -x[1]);
    ASSERT_EQ(Rx[2], x[2]);
    ASSERT_EQ(Rx[3], x[3]);
    const State4<double> f = compass::flow(P, x, 0.0), fR = compass::flow(P, Rx, 0.0);
    State4<double> expect;
    for (int i = 0; i < 4; ++i) expect[i] = -DR[i] * f[i];
    const double scale = std::max(ref::max_abs(f), P.g / P.L);
    const double err = ref::max_abs_diff(fR, expect) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-13) << "f(Rx) " << show(fR) << "\n-DR f(x) " << show(expect);
    State4<double> wrong;
    for (int i = 0; i < 4; ++i) wrong[i] = DR[i] * f[i];
    if (ref::max_abs_diff(fR, wrong) > 1e-3 * scale) ++wrong_identity_fails;
    // Canonical form, same identity.
    const State4<double> z = compass::to_canonical(P, x);
    const State4<double> Rz{-z[0], -z[1], z[2], z[3]};
    const State4<double> g = compass::flow_canonical(P, z, 0.0),
                         gR = compass::flow_canonical(P, Rz, 0.0);
    State4<double> expect_c;
    for (int i = 0; i < 4; ++i) expect_c[i] = -DR[i] * g[i];
    ASSERT_LE(
        ref::max_abs_diff(gR, expect_c) / std::max(ref::max_abs(g), ref::total_mass(P) * P.g * P.L),
        1e-13)
        << "F(Rz) " << show(gR) << "\n-DR F(z) " << show(expect_c);
    // A torque odd under R keeps the identity (Lemma 3.1's controllers with Kd = 0 are of this
    // kind); tau = -Kp (q1 + q2) is one.
    const double kp = S.uniform(1.0, 500.0);
    const State4<double> fc = compass::flow(P, x, -kp * (x[0] + x[1]));
    const State4<double> fcR = compass::flow(P, Rx, -kp * (Rx[0] + Rx[1]));
    for (int i = 0; i < 4; ++i) expect[i] = -DR[i] * fc[i];
    ASSERT_LE(ref::max_abs_diff(fcR, expect) / std::max(ref::max_abs(fc), P.g / P.L), 1e-13);
  }
  EXPECT_GT(wrong_identity_fails, kSamples / 2) << "the test does not discriminate";
  report("mirror reversibility f(Rx) + DR f(x), rel", worst);
}

// ------------------------------------------------------------------------------------------
// Heights, outputs, reduced momentum: against Cartesian positions and angular momentum.

TEST(CompassModel, FootAndHipHeightsAlongGroundNormal) {
  ref::Sampler S(10);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params(/*with_slope=*/true);
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const auto r = ref::positions(P, x[0], x[1]);
    const ref::V2<double> normal{std::sin(P.slope), std::cos(P.slope)};
    ASSERT_NEAR(compass::swing_foot_height(P, x), ref::dot(r.swing_foot, normal), 1e-15 * 4 * P.L);
    ASSERT_NEAR(compass::hip_height(P, x), ref::dot(r.hip, normal), 1e-15 * 2 * P.L);
  }
  // On the touchdown surface q1 + q2 = 2 s the swing foot is on the ground.
  for (int n = 0; n < 100; ++n) {
    const CompassParams P = S.params(true);
    const double q1 = S.uniform(-1.0, 1.0);
    const State4<double> x{q1, 2.0 * P.slope - q1, 0.0, 0.0};
    ASSERT_NEAR(ref::dot(ref::positions(P, x[0], x[1]).swing_foot,
                         ref::V2<double>{std::sin(P.slope), std::cos(P.slope)}),
                0.0, 1e-15 * 4 * P.L);
    ASSERT_NEAR(compass::swing_foot_height(P, x), 0.0, 1e-15 * 4 * P.L);
  }
}

TEST(CompassModel, ReducedMomentumIsAngularMomentumAboutStanceFoot) {
  ref::Sampler S(12);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    // Angles grow clockwise (towards +x from the upward vertical); the cross product is
    // counter-clockwise positive, hence the sign.
    const double A = -ref::angular_momentum(P, x[0], x[1], x[2], x[3], ref::V2<double>{0.0, 0.0});
    const double scale =
        ref::total_mass(P) * P.L * P.L * (std::abs(x[2]) + std::abs(x[3])) + 1e-300;
    ASSERT_NEAR(compass::reduced_momentum(P, x), A, 1e-14 * scale);
    // H_c = p_c^2 / (2 M_c) + G cos q1 on any state, with M_c = M11 - M22 (Hessian of T) and G
    // from the gravity torque on q2 = -q1, both from Cartesian data.
    const Eigen::Matrix2d M = ref::mass_matrix_hessian(P, x[0], x[1]);
    const auto r = ref::positions(P, 0.5, -0.5);
    const double G =
        P.g * (P.m1 * r.hip[0] + P.m2 * (r.stance_mass[0] + r.swing_mass[0])) / std::sin(0.5);
    const double Hc = A * A / (2.0 * (M(0, 0) - M(1, 1))) + G * std::cos(x[0]);
    ASSERT_NEAR(compass::controlled_energy(P, x), Hc, 1e-13 * (std::abs(Hc) + G)) << show(x);
    EXPECT_EQ(compass::output_y(x), x[0] + x[1]);
    EXPECT_EQ(compass::output_ydot(x), x[2] + x[3]);
  }
}

// ------------------------------------------------------------------------------------------
// 8. Validation of CompassParams.

// Expects validate() to throw InvalidArgument whose message contains "<name> = <value>" and
// "expected".
void expect_rejected(const CompassParams& P, const std::string& name_eq_value) {
  try {
    P.validate();
    ADD_FAILURE() << "accepted, expected rejection: " << name_eq_value;
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(name_eq_value), std::string::npos) << "message: " << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << "message: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

TEST(CompassValidation, ParamsRejectOutOfRangeWithNameValueAndExpected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(CompassParams{}.validate());
  auto with = [](auto f) {
    CompassParams P;
    f(P);
    return P;
  };
  expect_rejected(with([](CompassParams& P) { P.m1 = 0.0; }), "m1 = 0");
  expect_rejected(with([](CompassParams& P) { P.m1 = -1.5; }), "m1 = -1.5");
  expect_rejected(with([](CompassParams& P) { P.m2 = 0.0; }), "m2 = 0");
  expect_rejected(with([](CompassParams& P) { P.m2 = -2.0; }), "m2 = -2");
  expect_rejected(with([](CompassParams& P) { P.L = 0.0; }), "L = 0");
  expect_rejected(with([](CompassParams& P) { P.L = -0.25; }), "L = -0.25");
  expect_rejected(with([](CompassParams& P) { P.b = -0.125; }), "b = -0.125");
  expect_rejected(with([](CompassParams& P) { P.b = 0.5; }), "b = 0.5");  // L = 0.4
  expect_rejected(with([](CompassParams& P) { P.g = 0.0; }), "g = 0");
  expect_rejected(with([](CompassParams& P) { P.slope = 1.0; }), "slope = 1");
  expect_rejected(with([&](CompassParams& P) { P.m1 = nan; }), "m1 = nan");
  expect_rejected(with([&](CompassParams& P) { P.m2 = inf; }), "m2 = inf");
  expect_rejected(with([&](CompassParams& P) { P.L = -inf; }), "L = -inf");
  expect_rejected(with([&](CompassParams& P) { P.b = nan; }), "b = nan");
  expect_rejected(with([&](CompassParams& P) { P.g = nan; }), "g = nan");
  expect_rejected(with([&](CompassParams& P) { P.slope = nan; }), "slope = nan");
  // b = 0 makes M(q) singular (m22 = m2 b^2 = 0): rejected by the model check itself, so that
  // every command that reads a model refuses it, not only those that build a CompassSystem.
  expect_rejected(with([](CompassParams& P) { P.b = 0.0; }), "b = 0");
  // The boundary that is valid: b = L.
  EXPECT_NO_THROW(with([](CompassParams& P) { P.b = P.L; }).validate());
  // b > L names the bound it was compared with.
  try {
    with([](CompassParams& P) { P.b = 0.5; }).validate();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("L = 0.4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swc
