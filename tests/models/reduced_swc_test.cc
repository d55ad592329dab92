// The reduced SWC model (swc/models/reduced_swc.h, Proposition 3.1) against the full model under
// exact output zeroing, with the reduced momentum p_c taken as the Cartesian angular momentum about
// the stance foot (tests/common/mechanics_reference.h).
#include "swc/models/reduced_swc.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>

#include "common/mechanics_reference.h"
#include "swc/control/swc_controller.h"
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

/// Clockwise (increasing-q) angular momentum about the stance foot, from Cartesian data.
template <class T>
T pc_cartesian(const CompassParams& P, const State4<T>& x) {
  return -ref::angular_momentum(P, x[0], x[1], x[2], x[3], ref::V2<T>{T(0.0), T(0.0)});
}

/// Clockwise gravity torque about the stance foot, g sum m_i x_i.
double gravity_torque(const CompassParams& P, double q1, double q2) {
  const auto r = ref::positions(P, q1, q2);
  return P.g * (P.m1 * r.hip[0] + P.m2 * (r.stance_mass[0] + r.swing_mass[0]));
}

/// The manifold state built without swc: q2 = -q1, qd = (p / Mc, -p / Mc) with Mc from the
/// Cartesian angular momentum (p_c is linear in qd1 there).
State4<double> manifold_state(const CompassParams& P, double q, double p) {
  const double Mc = pc_cartesian(P, State4<double>{q, -q, 1.0, -1.0});
  return {q, -q, p / Mc, -p / Mc};
}

SwcGains gains(ref::Sampler& S) {
  return {S.uniform(0.0, 800.0), S.uniform(0.0, 80.0)};
}

// ------------------------------------------------------------------------------------------
// M_c and G.

// M_c = M11 - M22 = the moment of inertia about the stance foot on the manifold (angular momentum
// over qd1). The paper prints M_c = (m1 + m2) L^2 - 2 m2 b L, smaller by m2 L^2.
TEST(ReducedSwc, McIsInertiaAboutStanceFootOnTheManifoldAndThePaperValueDiffers) {
  ref::Sampler S(31);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = n == 0 ? CompassParams{} : S.params();
    const double q = S.uniform(-1.2, 1.2), w = S.uniform(0.1, 3.0);
    const Eigen::Matrix2d M = ref::mass_matrix_hessian(P, q, -q);
    const double inertia = pc_cartesian(P, State4<double>{q, -q, w, -w}) / w;
    const double Mc = P.Mc();
    ASSERT_NEAR(Mc, M(0, 0) - M(1, 1), 1e-14 * Mc);
    ASSERT_NEAR(Mc, inertia, 1e-14 * Mc) << "q " << q;
    ASSERT_EQ(reduced::ReducedParams::from(P).Mc, Mc);
    const double Mc_paper = (P.m1 + P.m2) * P.L * P.L - 2.0 * P.m2 * P.b * P.L;
    EXPECT_NEAR(Mc - Mc_paper, P.m2 * P.L * P.L, 1e-14 * Mc);
    EXPECT_GT((Mc - Mc_paper) / Mc, 0.02);  // >= m2 / (m1 + 2 m2) >= 3 % here
  }
  const CompassParams fig3;
  EXPECT_NEAR(fig3.Mc(), 0.512, 1e-15);  // paper's formula: 0.320
}

// G: p_c' = g sum m_i x_i = G sin q1 on q2 = -q1 (the swing mass sits at L sin q + b sin q).
TEST(ReducedSwc, GIsTheGravityTorqueCoefficientOnTheManifold) {
  ref::Sampler S(32);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const double q = S.uniform(-1.2, 1.2);
    const double G = P.Gc();
    ASSERT_NEAR(gravity_torque(P, q, -q), G * std::sin(q), 1e-14 * G);
    ASSERT_EQ(reduced::ReducedParams::from(P).G, G);
  }
}

// The hip torque is internal: along the full flow, for any state and any torque, p_c' is the
// gravity torque alone. (This is what makes M_c constant and Prop. 3.1 work.)
TEST(ReducedSwc, HipTorqueIsInternalToTheReducedMomentum) {
  ref::Sampler S(33);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const double tau = S.uniform(-50.0, 50.0);
    const State4<double> f = compass::flow(P, x, tau);
    State4<J1> xt;
    for (int i = 0; i < 4; ++i) {
      xt[i] = J1(x[i]);
      xt[i].v[0] = f[i];
    }
    const double rate = pc_cartesian(P, xt).v[0];
    const double expect = gravity_torque(P, x[0], x[1]);
    const double scale = ref::total_mass(P) * P.g * P.L + std::abs(tau);
    worst = std::max(worst, std::abs(rate - expect) / scale);
    ASSERT_LE(std::abs(rate - expect) / scale, 1e-12)
        << "x " << show(x) << " tau " << tau << ": dp_c/dt " << rate << " gravity torque "
        << expect;
  }
  report("dp_c/dt - gravity torque (any tau), rel", worst);
}

// ------------------------------------------------------------------------------------------
// The zero dynamics.

TEST(ReducedSwc, LiftAndProjectAreInverseOnTheManifold) {
  ref::Sampler S(34);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const double q = S.uniform(-1.2, 1.2), p = S.uniform(-5.0, 5.0);
    const State4<double> x = reduced::lift(P, q, p);
    const State4<double> xr = manifold_state(P, q, p);
    ASSERT_LE(ref::max_abs_diff(x, xr), 1e-14 * ref::max_abs(xr)) << show(x) << " vs " << show(xr);
    ASSERT_EQ(compass::output_y(x), 0.0);
    ASSERT_EQ(compass::output_ydot(x), 0.0);
    const auto s = reduced::project(P, x);
    ASSERT_EQ(s[0], q);
    ASSERT_NEAR(s[1], p, 1e-14 * std::abs(p) + 1e-300);
    ASSERT_NEAR(pc_cartesian(P, x), p, 1e-14 * std::abs(p) + 1e-300);
  }
}

// On the manifold the full exact-SWC flow's (q1, p_c)' equals reduced::flow, and the flow is
// tangent to the manifold (ydot' = ydd = 0).
TEST(ReducedSwc, FullExactSwcFlowProjectsOntoReducedFlow) {
  ref::Sampler S(35);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const SwcGains K = gains(S);
    const double q = S.uniform(-1.2, 1.2), p = S.uniform(-5.0, 5.0);
    const State4<double> x = manifold_state(P, q, p);
    const double tau = control::swc_exact_torque(P, K, x);
    const State4<double> f = compass::flow(P, x, tau);
    State4<J1> xt;
    for (int i = 0; i < 4; ++i) {
      xt[i] = J1(x[i]);
      xt[i].v[0] = f[i];
    }
    const std::array<double, 2> full{f[0], pc_cartesian(P, xt).v[0]};
    const auto red = reduced::flow(reduced::ReducedParams::from(P), std::array<double, 2>{q, p});
    const std::array<double, 2> scale{std::abs(x[2]) + 1e-300, P.Gc()};
    const double err =
        std::max(std::abs(full[0] - red[0]) / scale[0], std::abs(full[1] - red[1]) / scale[1]);
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-12) << "(q, p) = (" << q << ", " << p << ")\nfull (q1', p_c') " << show(full)
                          << "\nreduced " << show(red);
    ASSERT_EQ(f[0] + f[1], 0.0);  // ydot' = qd1 + qd2 = 0 exactly
    const double ydd = f[2] + f[3];
    ASSERT_LE(std::abs(ydd), 1e-12 * (std::abs(f[2]) + std::abs(f[3]) + P.g / P.L))
        << "ydd " << ydd;
  }
  report("full exact-SWC (q1, p_c)' vs reduced::flow, rel", worst);
}

// dH_c/dt = grad H_c . f = 0 on the manifold along the exact-SWC flow (Jets through
// compass::controlled_energy and through the Cartesian H_c), while H0 changes (the hip torque does
// work on the manifold), and off the manifold H_c is not conserved.
TEST(ReducedSwc, ControlledEnergyIsConservedAlongExactSwcFlowOnTheManifold) {
  ref::Sampler S(36);
  double worst = 0.0, worst_ref = 0.0;
  int h0_changes = 0, off_manifold_changes = 0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const SwcGains K = gains(S);
    const double q = S.uniform(-1.2, 1.2), p = S.uniform(-5.0, 5.0);
    auto rate_of = [&](const State4<double>& x, auto&& H) {
      const State4<double> f = compass::flow(P, x, control::swc_exact_torque(P, K, x));
      const State4<J4> xj{J4(x[0], 0), J4(x[1], 1), J4(x[2], 2), J4(x[3], 3)};
      const J4 h = H(xj);
      double rate = 0.0, scale = 0.0;
      for (int i = 0; i < 4; ++i) {
        rate += h.v[i] * f[i];
        scale += std::abs(h.v[i] * f[i]);
      }
      return std::array<double, 2>{rate, scale + 1e-300};
    };
    const State4<double> x = manifold_state(P, q, p);
    const auto r =
        rate_of(x, [&](const State4<J4>& xj) { return compass::controlled_energy(P, xj); });
    worst = std::max(worst, std::abs(r[0]) / r[1]);
    ASSERT_LE(std::abs(r[0]) / r[1], 1e-12) << "x " << show(x) << " dH_c/dt " << r[0];
    // H_c from Cartesian data: p_c = angular momentum, M_c = M11 - M22 of the Hessian, G from the
    // gravity torque.
    const Eigen::Matrix2d M = ref::mass_matrix_hessian(P, 0.3, -0.3);
    const double Mc = M(0, 0) - M(1, 1), G = gravity_torque(P, 0.5, -0.5) / std::sin(0.5);
    const auto rr = rate_of(x, [&](const State4<J4>& xj) {
      const J4 pc = pc_cartesian(P, xj);
      return pc * pc / J4(2.0 * Mc) + J4(G) * cos(xj[0]);
    });
    worst_ref = std::max(worst_ref, std::abs(rr[0]) / rr[1]);
    ASSERT_LE(std::abs(rr[0]) / rr[1], 1e-12) << "x " << show(x) << " Cartesian dH_c/dt " << rr[0];
    const auto r0 = rate_of(x, [&](const State4<J4>& xj) { return compass::energy(P, xj); });
    if (std::abs(r0[0]) > 1e-6 * r0[1]) ++h0_changes;
    // Off the manifold (qd2 != -qd1) the same controller does not conserve H_c.
    State4<double> off = x;
    off[3] += S.uniform(0.5, 2.0);
    const auto ro =
        rate_of(off, [&](const State4<J4>& xj) { return compass::controlled_energy(P, xj); });
    if (std::abs(ro[0]) > 1e-6 * ro[1]) ++off_manifold_changes;
  }
  EXPECT_GT(h0_changes, kSamples * 9 / 10);
  EXPECT_GT(off_manifold_changes, kSamples * 9 / 10);
  report("dH_c/dt on the manifold, rel to sum |terms|", worst);
  report("Cartesian dH_c/dt on the manifold, rel", worst_ref);
}

// ------------------------------------------------------------------------------------------
// The phase portrait.

TEST(ReducedSwc, OriginIsASaddleAndTheSeparatrixHasItsEnergy) {
  ref::Sampler S(37);
  for (int n = 0; n < 50; ++n) {
    const CompassParams P = n == 0 ? CompassParams{} : S.params();
    const auto R = reduced::ReducedParams::from(P);
    // Jacobian of the reduced flow at the origin by Jets: [[0, 1/Mc], [G, 0]], det < 0.
    const auto f = reduced::flow(R, std::array<J2, 2>{J2(0.0, 0), J2(0.0, 1)});
    ASSERT_EQ(f[0].a, 0.0);
    ASSERT_EQ(f[1].a, 0.0);
    const double det = f[0].v[0] * f[1].v[1] - f[0].v[1] * f[1].v[0];
    EXPECT_LT(det, 0.0) << "the origin must be a saddle";
    EXPECT_NEAR(-det, P.Gc() / P.Mc(), 1e-14 * P.Gc() / P.Mc());
    const double G0 = reduced::hamiltonian(R, 0.0, 0.0);
    ASSERT_NEAR(G0, R.G, 1e-15 * R.G);
    for (double q = -std::numbers::pi; q <= std::numbers::pi; q += 0.05) {
      const double ps = reduced::separatrix_momentum(R, q);
      ASSERT_NEAR(reduced::hamiltonian(R, q, ps), G0, 1e-14 * R.G) << "q " << q;
      ASSERT_NEAR(reduced::hamiltonian(R, q, -ps), G0, 1e-14 * R.G) << "q " << q;
      // The same with the Cartesian H_c on the lifted state.
      const State4<double> x = manifold_state(P, q, ps);
      const double pc = pc_cartesian(P, x);
      ASSERT_NEAR(
          pc * pc / (2.0 * P.Mc()) + gravity_torque(P, 0.5, -0.5) / std::sin(0.5) * std::cos(q), G0,
          1e-13 * R.G);
    }
    EXPECT_EQ(reduced::separatrix_momentum(R, 0.0), 0.0);
  }
}

// Theorem 3.1 prints the region boundary |p| = sqrt(2 M (m1 + 2 m2) g L (1 + cos q)). It does not
// pass through the saddle at the origin (p(0) = 2 sqrt(M G) != 0, for either the paper's or the
// corrected M), and H_c is not constant along it: it is not the separatrix.
TEST(ReducedSwc, PaperPrintedBoundaryMissesTheSaddle) {
  const CompassParams P;  // Fig. 3
  for (const double M : {P.Mc(), (P.m1 + P.m2) * P.L * P.L - 2.0 * P.m2 * P.b * P.L}) {
    const double G = P.Gc();
    auto paper = [&](double q) { return std::sqrt(2.0 * M * G * (1.0 + std::cos(q))); };
    EXPECT_GT(paper(0.0), 1.0) << "the printed curve is far from the saddle (0, 0)";
    EXPECT_NEAR(paper(0.0), 2.0 * std::sqrt(M * G), 1e-13);
    const reduced::ReducedParams R{M, G};
    // H_c along the printed curve is G (1 + 2 cos q): 3G at q = 0, not the saddle's G.
    EXPECT_NEAR(reduced::hamiltonian(R, 0.0, paper(0.0)), 3.0 * G, 1e-12 * G);
    EXPECT_GT(std::abs(reduced::hamiltonian(R, 0.3, paper(0.3)) -
                       reduced::hamiltonian(R, 0.0, paper(0.0))),
              0.01 * G);
  }
}

// Fig. 5's initial state (m1 = 5, q = (0.2, -0.2), p = (1.2, -0.2), qbar = 0.2): p_c = 1.0 lies
// below the separatrix at |q| = 0.2 with the derived M_c (1.0715), above it with the paper's
// (0.962). So with correct inertia the robot rocks back (region II/IV) instead of walking.
TEST(ReducedSwc, Fig5InitialStateIsBelowTheSeparatrixWithDerivedMc) {
  CompassParams P;
  P.m1 = 5.0;
  const State4<double> z{0.2, -0.2, 1.2, -0.2};
  const State4<double> x = compass::to_velocity(P, z);
  const double pc = pc_cartesian(P, x);
  EXPECT_NEAR(pc, 1.0, 1e-14);
  const double sep = reduced::separatrix_momentum(reduced::ReducedParams::from(P), 0.2);
  const double sep_paper = std::sqrt(2.0 * 0.8 * P.Gc() * (1.0 - std::cos(0.2)));
  EXPECT_NEAR(P.Mc(), 0.992, 1e-15);
  EXPECT_LT(pc, sep);
  EXPECT_GT(pc, sep_paper);
  std::cout << std::setprecision(6) << "[ measured ] Fig. 5: p_c " << pc << ", separatrix " << sep
            << " (paper M_c: " << sep_paper << "), qd1 " << x[2] << ", ydot " << x[2] + x[3]
            << "\n";
}

// ------------------------------------------------------------------------------------------
// Resets and reversibility of the reduced model.

TEST(ReducedSwc, ResetsAreTheFullResetsOnTheManifold) {
  ref::Sampler S(38);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const double qbar = S.uniform(0.02, 1.2), p = S.uniform(-5.0, 5.0);
    const double q = n % 2 == 0 ? qbar : -qbar;
    const State4<double> x = manifold_state(P, q, p);
    // Impact R1 followed by the exact controller's impulsive projection.
    const State4<double> y = control::exact_zeroing_projection(P, compass::impact_reset(P, x));
    const std::array<double, 2> full{y[0], pc_cartesian(P, y)};
    const auto red = reduced::impact_reset(std::array<double, 2>{q, p});
    const double err = std::abs(full[1] - red[1]) / (std::abs(p) + 1e-300);
    worst = std::max(worst, err);
    ASSERT_EQ(full[0], red[0]);
    ASSERT_LE(err, 1e-13) << "q " << q << " p " << p << ": full " << show(full) << " reduced "
                          << show(red);
    ASSERT_NEAR(red[1], std::cos(2.0 * qbar) * p, 1e-15 * std::abs(p) + 1e-300);
    // The ideal mirror.
    const State4<double> m = compass::mirror_reset(P, x);
    const auto redi = reduced::ideal_reset(std::array<double, 2>{q, p});
    ASSERT_EQ(m[0], redi[0]);
    ASSERT_NEAR(pc_cartesian(P, m), redi[1], 1e-14 * std::abs(p) + 1e-300);
  }
  report("reduced impact_reset vs full R1 + projection, rel", worst);
}

// The reduced flow is reversible under (q, p) -> (-q, p): f(Rs) = -DR f(s), DR = diag(-1, 1).
TEST(ReducedSwc, FlowIsReversibleUnderTheIdealReset) {
  ref::Sampler S(39);
  for (int n = 0; n < kSamples; ++n) {
    const auto R = reduced::ReducedParams::from(S.params());
    const std::array<double, 2> s{S.uniform(-1.5, 1.5), S.uniform(-5.0, 5.0)};
    const auto f = reduced::flow(R, s), fR = reduced::flow(R, reduced::ideal_reset(s));
    ASSERT_EQ(fR[0], f[0]);
    ASSERT_EQ(fR[1], -f[1]);
    ASSERT_NEAR(reduced::hamiltonian(R, -s[0], s[1]), reduced::hamiltonian(R, s[0], s[1]),
                1e-15 * R.G);
  }
}

}  // namespace
}  // namespace swc
