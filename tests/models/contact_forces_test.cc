// The stance-foot ground reaction (swc/models/contact_forces.h) against independent routes:
// the rate of the Cartesian linear momentum of tests/common/mechanics_reference.h (differentiated
// by a Jet along (qd, qdd), with qdd from the reference's Euler–Lagrange solve), the inverted
// point-pendulum limit, and the hand-derived contact-loss momentum at the top of the SWC manifold.
#include "swc/models/contact_forces.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/mechanics_reference.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"
#include "swc/models/reduced_swc.h"

namespace swc {
namespace {

using J1 = ceres::Jet<double, 1>;

// F = d/dt (sum m v) + (m1 + 2 m2) g e_y, rotated onto the ground axes, all from the reference.
TEST(ContactForces, MatchesRateOfLinearMomentumOfReference) {
  ref::Sampler S(71);
  double worst = 0.0;
  for (int n = 0; n < ref::kSamples; ++n) {
    const CompassParams P = S.params(/*with_slope=*/n % 2 == 1);
    const auto x = S.state();
    const double tau = S.uniform(-20.0, 20.0);
    const Eigen::Vector2d qdd = ref::accelerations(P, x, Eigen::Vector2d(-tau, tau));
    J1 q1(x[0]), q2(x[1]), qd1(x[2]), qd2(x[3]);
    q1.v[0] = x[2];
    q2.v[0] = x[3];
    qd1.v[0] = qdd[0];
    qd2.v[0] = qdd[1];
    const auto Pm = ref::linear_momentum(P, q1, q2, qd1, qd2);
    const double Fx = Pm[0].v[0], Fy = Pm[1].v[0] + ref::total_mass(P) * P.g;
    const double Fn = Fx * std::sin(P.slope) + Fy * std::cos(P.slope);
    const double Ft = Fx * std::cos(P.slope) - Fy * std::sin(P.slope);
    const auto f = compass::contact_force(P, x, tau);
    const double scale =
        ref::total_mass(P) * (P.g + P.L * (x[2] * x[2] + x[3] * x[3])) + std::abs(tau) / P.L;
    const double err = std::max(std::abs(f.normal - Fn), std::abs(f.tangent - Ft)) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-12) << "x = " << ref::show(x) << " tau = " << tau << " Fn " << f.normal
                          << " vs " << Fn << ", Ft " << f.tangent << " vs " << Ft;
    // Our own linear momentum agrees with the reference's.
    const auto lm = compass::linear_momentum(P, x);
    EXPECT_NEAR(lm[0], Pm[0].a, 1e-12 * scale);
    EXPECT_NEAR(lm[1], Pm[1].a, 1e-12 * scale);
  }
  ref::report("contact force rel err", worst);
}

// m2 -> 0, tau = 0: an inverted point pendulum of mass m1; F_n = m1 cos q (g cos q - L qd^2),
// F_t = m1 sin q (g cos q - L qd^2). The sign of F_n changes at L qd^2 = g cos q.
TEST(ContactForces, PointPendulumLimit) {
  CompassParams P;
  P.m1 = 3.0;
  P.m2 = 1e-9;
  P.L = 0.8;
  P.b = 0.4;
  for (double q : {-0.6, -0.2, 0.0, 0.3, 0.9}) {
    const double w_crit = std::sqrt(P.g * std::cos(q) / P.L);
    for (double w : {0.0, 0.5 * w_crit, 0.99 * w_crit, 1.01 * w_crit, 2.0 * w_crit}) {
      const State4<double> x{q, -q, w, -w};
      const auto f = compass::contact_force(P, x, 0.0);
      const double k = P.g * std::cos(q) - P.L * w * w;
      EXPECT_NEAR(f.normal, P.m1 * std::cos(q) * k, 1e-6) << "q " << q << " w " << w;
      EXPECT_NEAR(f.tangent, P.m1 * std::sin(q) * k, 1e-6) << "q " << q << " w " << w;
      EXPECT_EQ(f.normal<0.0, w> w_crit) << "q " << q << " w " << w;
    }
  }
}

// On the SWC manifold at q = 0: F_n = (m1 + 2 m2) g - [m1 L + 2 m2 (L - b)] w^2, whatever tau.
TEST(ContactForces, ContactLossMomentumAtTopOfManifold) {
  const CompassParams P;  // Fig. 3 parameters
  const double pc_star = compass::contact_loss_momentum_at_top(P);
  const double w_star = pc_star / P.Mc();
  EXPECT_NEAR(w_star * w_star, (P.m1 + 2 * P.m2) * P.g / (P.m1 * P.L + 2 * P.m2 * (P.L - P.b)),
              1e-12);
  for (double tau : {-30.0, 0.0, 12.0}) {
    const auto at = [&](double pc) {
      return compass::contact_force(P, reduced::lift(P, 0.0, pc), tau).normal;
    };
    EXPECT_NEAR(at(pc_star), 0.0, 1e-12);
    EXPECT_GT(at(0.999 * pc_star), 0.0);
    EXPECT_LT(at(1.001 * pc_star), 0.0);
    EXPECT_NEAR(at(0.0), (P.m1 + 2 * P.m2) * P.g, 1e-12);
  }
  // The reaction is along the vertical at the top of the manifold only for tau = 0 ... and the
  // tangential force is the horizontal momentum rate, which tau drives through qdd.
  EXPECT_NEAR(compass::contact_force(P, reduced::lift(P, 0.0, 1.0), 0.0).tangent, 0.0, 1e-12);
}

// The impulse of R1 is the jump of the total linear momentum, evaluated before (old stance foot
// pinned) and after (new stance foot pinned): linear_momentum against impact_report.
TEST(ContactForces, LinearMomentumJumpIsTheImpactImpulse) {
  ref::Sampler S(72);
  double worst = 0.0;
  for (int n = 0; n < ref::kSamples; ++n) {
    const CompassParams P = S.params(/*with_slope=*/n % 2 == 1);
    const double q = S.uniform(0.05, 0.6);
    const State4<double> xm{q + P.slope, -q + P.slope, S.uniform(-3, 3), S.uniform(-3, 3)};
    const auto ir = compass::impact_report(P, xm);
    const auto lm = compass::linear_momentum(P, xm);
    const auto lp = compass::linear_momentum(P, compass::impact_reset(P, xm));
    const double Ix = lp[0] - lm[0];
    const double Iy = lp[1] - lm[1];
    const double In = Ix * std::sin(P.slope) + Iy * std::cos(P.slope);
    const double It = Ix * std::cos(P.slope) - Iy * std::sin(P.slope);
    const double scale = ref::total_mass(P) * P.L * (std::abs(xm[2]) + std::abs(xm[3])) + 1e-300;
    const double err =
        std::max(std::abs(In - ir.impulse_normal), std::abs(It - ir.impulse_tangent)) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-13) << ref::show(xm);
  }
  ref::report("impulse via linear momentum rel err", worst);
}

TEST(ContactForces, CompilesOnJets) {
  const CompassParams P;
  const State4<ceres::Jet<double, 4>> x{
      ceres::Jet<double, 4>(0.1, 0), ceres::Jet<double, 4>(-0.2, 1), ceres::Jet<double, 4>(0.5, 2),
      ceres::Jet<double, 4>(-0.4, 3)};
  const auto f = compass::contact_force(P, x, ceres::Jet<double, 4>(1.0));
  EXPECT_TRUE(std::isfinite(f.normal.a));
  EXPECT_TRUE(std::isfinite(f.tangent.v[2]));
}

}  // namespace
}  // namespace swc
