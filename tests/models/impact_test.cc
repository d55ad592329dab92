// The resets of the compass biped (swc/models/compass_impact.h): the heel-strike impact R1 against
// conservation laws computed from Cartesian positions and velocities, against an independent
// extended-coordinate (floating-base) impulse solve, and the mirror R.
//
// Pre-impact states lie on the touchdown surface q1 + q2 = 2 s with the swing foot ahead
// (q1 - q2 > 0); velocities are arbitrary unless said otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "common/mechanics_reference.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"

namespace swc {
namespace {

using ref::show;
using V2 = ref::V2<double>;

using ref::kSamples;
using ref::report;

/// A pre-impact state on q1 + q2 = 2 s with q1 - q2 = 2 alpha, alpha in (0.02, 1.2).
State4<double> touchdown_state(ref::Sampler& S, const CompassParams& P) {
  const double alpha = S.uniform(0.02, 1.2);
  return {P.slope + alpha, P.slope - alpha, S.uniform(-4.0, 4.0), S.uniform(-4.0, 4.0)};
}

/// Clockwise angular momentum (the sense of increasing q) of the robot about o, stance frame.
double ang_mom_cw(const CompassParams& P, const State4<double>& x, const V2& o) {
  return -ref::angular_momentum(P, x[0], x[1], x[2], x[3], o);
}

/// sum_i m_i |r_i - o| |v_i|: the scale of an angular momentum about o.
double ang_mom_scale(const CompassParams& P, const State4<double>& x, const V2& o) {
  const auto r = ref::positions(P, x[0], x[1]);
  const auto v = ref::velocities(P, x[0], x[1], x[2], x[3]);
  auto nrm = [](const V2& a) { return std::hypot(a[0], a[1]); };
  return P.m1 * nrm(ref::sub(r.hip, o)) * nrm(v.hip) +
         P.m2 * nrm(ref::sub(r.stance_mass, o)) * nrm(v.stance_mass) +
         P.m2 * nrm(ref::sub(r.swing_mass, o)) * nrm(v.swing_mass) + 1e-300;
}

// ------------------------------------------------------------------------------------------
// The conservation laws R1 is built from, recomputed from Cartesian data, on level ground and on
// slopes. (a) the whole robot about the new contact; (b) the trailing leg about the hip.

void check_conservation(bool slope, std::uint64_t seed) {
  ref::Sampler S(seed);
  double worst_a = 0.0, worst_b = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params(slope);
    const State4<double> xm = touchdown_state(S, P);
    const State4<double> xp = compass::impact_reset(P, xm);
    ASSERT_EQ(xp[0], xm[1]);
    ASSERT_EQ(xp[1], xm[0]);
    const auto rm = ref::positions(P, xm[0], xm[1]);
    const V2 C = rm.swing_foot;  // the new contact, in the old stance frame
    // (a) About C: before, positions relative to C in the old frame; after, the new stance foot
    // is C and the post-impact positions are already relative to it.
    const double Am = ang_mom_cw(P, xm, C);
    const double Ap = ang_mom_cw(P, xp, V2{0.0, 0.0});
    const double sa = ang_mom_scale(P, xm, C);
    worst_a = std::max(worst_a, std::abs(Ap - Am) / sa);
    ASSERT_LE(std::abs(Ap - Am) / sa, 1e-12)
        << "pre " << show(xm) << " post " << show(xp) << "\nH_C- " << Am << " H_C+ " << Ap;
    // (b) The trailing (old stance) leg about the hip, absolute velocities. Before it is the
    // stance-leg mass; after, relabelled, it is the swing-leg mass.
    const auto vm = ref::velocities(P, xm[0], xm[1], xm[2], xm[3]);
    const auto rp = ref::positions(P, xp[0], xp[1]);
    const auto vp = ref::velocities(P, xp[0], xp[1], xp[2], xp[3]);
    const double Lm = -P.m2 * ref::cross(ref::sub(rm.stance_mass, rm.hip), vm.stance_mass);
    const double Lp = -P.m2 * ref::cross(ref::sub(rp.swing_mass, rp.hip), vp.swing_mass);
    const double sb = P.m2 * P.b *
                          (std::hypot(vm.stance_mass[0], vm.stance_mass[1]) +
                           std::hypot(vp.swing_mass[0], vp.swing_mass[1])) +
                      1e-300;
    worst_b = std::max(worst_b, std::abs(Lp - Lm) / sb);
    ASSERT_LE(std::abs(Lp - Lm) / sb, 1e-12) << "pre " << show(xm) << " post " << show(xp)
                                             << "\ntrailing leg about hip: " << Lm << " -> " << Lp;
    // The configuration is continuous: the hip does not jump (post positions + C = pre ones).
    ASSERT_LE(ref::max_abs_diff(ref::add(rp.hip, C), rm.hip), 1e-14 * P.L);
    ASSERT_LE(ref::max_abs_diff(ref::add(rp.swing_mass, C), rm.stance_mass), 1e-14 * P.L);
    ASSERT_LE(ref::max_abs_diff(ref::add(rp.stance_mass, C), rm.swing_mass), 1e-14 * P.L);
  }
  report(slope ? "slope: H about contact, rel" : "level: H about contact, rel", worst_a);
  report(slope ? "slope: trailing leg H about hip, rel" : "level: trailing leg H about hip, rel",
         worst_b);
}

TEST(Impact, ConservesAngularMomentaAboutContactAndTrailingLegAboutHip) {
  check_conservation(false, 21);
}
TEST(ImpactSlope, ConservesAngularMomentaAboutContactAndTrailingLegAboutHip) {
  check_conservation(true, 22);
}

// ------------------------------------------------------------------------------------------
// (c) The extended-coordinate impulse solve: q_e = (x_f, y_f, q1, q2), D_e (qd_e+ - qd_e-) =
// J^T Lambda, J qd_e+ = 0 at the swing foot. After relabelling (new q1 = old q2) it must give
// impact_reset's velocities, impact_report's impulse (normal (sin s, cos s), tangent
// (cos s, -sin s)) and the old stance foot's post-impact normal velocity.

void check_extended(bool slope, std::uint64_t seed) {
  ref::Sampler S(seed);
  double worst_v = 0.0, worst_l = 0.0, worst_f = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params(slope);
    const State4<double> xm = touchdown_state(S, P);
    const ref::ExtendedImpact E = ref::extended_impact(P, {xm[0], xm[1], xm[2], xm[3]});
    const State4<double> xp = compass::impact_reset(P, xm);
    const auto rep = compass::impact_report(P, xm);
    // Velocities: the old swing leg (index 3 of q_e) is the new stance leg.
    const std::array<double, 2> v_ext{E.qde_plus[3], E.qde_plus[2]};
    const std::array<double, 2> v_swc{xp[2], xp[3]};
    const double sv = std::max({std::abs(xm[2]), std::abs(xm[3]), ref::max_abs(v_ext)}) + 1e-300;
    const double ev = ref::max_abs_diff(v_swc, v_ext) / sv;
    worst_v = std::max(worst_v, ev);
    ASSERT_LE(ev, 1e-12) << "pre " << show(xm) << "\nimpact_reset qd+ " << show(v_swc)
                         << "\nextended qd+ " << show(v_ext);
    // Impulse.
    const V2 n_g{std::sin(P.slope), std::cos(P.slope)}, t_g{std::cos(P.slope), -std::sin(P.slope)};
    const V2 lam{E.impulse[0], E.impulse[1]};
    const std::array<double, 2> l_ext{ref::dot(lam, n_g), ref::dot(lam, t_g)};
    const std::array<double, 2> l_swc{rep.impulse_normal, rep.impulse_tangent};
    const double sl = ref::total_mass(P) * P.L * sv;  // momentum scale
    const double el = ref::max_abs_diff(l_swc, l_ext) / sl;
    worst_l = std::max(worst_l, el);
    ASSERT_LE(el, 1e-12) << "pre " << show(xm) << "\nimpact_report (In, It) " << show(l_swc)
                         << "\nextended (In, It) " << show(l_ext);
    // The old stance foot's velocity after the impact, along the normal.
    const double vn_ext = ref::dot(V2{E.qde_plus[0], E.qde_plus[1]}, n_g);
    const double ef = std::abs(rep.trailing_foot_vn - vn_ext) / (P.L * sv);
    worst_f = std::max(worst_f, ef);
    ASSERT_LE(ef, 1e-12) << "trailing_foot_vn " << rep.trailing_foot_vn << " extended " << vn_ext;
    // And the Cartesian impulse equals the jump of the total linear momentum.
    const V2 pm = ref::linear_momentum(P, xm[0], xm[1], xm[2], xm[3]);
    const V2 pp = ref::linear_momentum(P, xp[0], xp[1], xp[2], xp[3]);
    ASSERT_LE(ref::max_abs_diff(ref::sub(pp, pm), lam) / sl, 1e-12);
  }
  report(slope ? "slope: qd+ vs extended solve, rel" : "level: qd+ vs extended solve, rel",
         worst_v);
  report(slope ? "slope: impulse vs extended, rel" : "level: impulse vs extended, rel", worst_l);
  report(slope ? "slope: trailing foot vn vs extended, rel"
               : "level: trailing foot vn vs extended, rel",
         worst_f);
}

TEST(Impact, MatchesExtendedCoordinateImpulseSolve) {
  check_extended(false, 23);
}
TEST(ImpactSlope, MatchesExtendedCoordinateImpulseSolve) {
  check_extended(true, 24);
}

// ------------------------------------------------------------------------------------------
// (d) Energy. A plastic impact dissipates kinetic energy (Carnot): T+ <= T- with
// T- - T+ = 1/2 (qd_e- - qd_e+)^T D_e (qd_e- - qd_e+) >= 0. On level ground U is continuous through
// the relabelling (U is even and q+ = -q-), so H0+ <= H0-.

TEST(Impact, NeverIncreasesEnergyOnLevelGround) {
  ref::Sampler S(25);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const CompassParams P = S.params();
    const State4<double> xm = touchdown_state(S, P);
    const State4<double> xp = compass::impact_reset(P, xm);
    const double Hm = ref::kinetic(P, xm[0], xm[1], xm[2], xm[3]) + ref::potential(P, xm[0], xm[1]);
    const double Hp = ref::kinetic(P, xp[0], xp[1], xp[2], xp[3]) + ref::potential(P, xp[0], xp[1]);
    const double Tm = ref::kinetic(P, xm[0], xm[1], xm[2], xm[3]);
    const double scale = Tm + ref::total_mass(P) * P.g * P.L;
    ASSERT_LE(Hp, Hm + 1e-14 * scale)
        << "pre " << show(xm) << " post " << show(xp) << "\nH0- " << Hm << " H0+ " << Hp;
    const auto rep = compass::impact_report(P, xm);
    ASSERT_NEAR(rep.energy_loss, Hm - Hp, 1e-13 * scale);
    ASSERT_GE(rep.energy_loss, -1e-14 * scale);
    worst = std::max(worst, std::abs(rep.energy_loss - (Hm - Hp)) / scale);
  }
  report("energy_loss vs Cartesian H0- - H0+, rel", worst);
}

// On a slope the kinetic energy still never increases (Carnot), and since the configuration is
// continuous the energy dissipated in a fixed frame is T- - T+ >= 0.
TEST(ImpactSlope, KineticEnergyNeverIncreases) {
  ref::Sampler S(26);
  for (int n = 0; n < 2000; ++n) {
    const CompassParams P = S.params(true);
    const State4<double> xm = touchdown_state(S, P);
    const State4<double> xp = compass::impact_reset(P, xm);
    const double Tm = ref::kinetic(P, xm[0], xm[1], xm[2], xm[3]);
    const double Tp = ref::kinetic(P, xp[0], xp[1], xp[2], xp[3]);
    const double scale = Tm + ref::total_mass(P) * P.g * P.L;
    ASSERT_LE(Tp, Tm + 1e-14 * scale) << "pre " << show(xm) << " T- " << Tm << " T+ " << Tp;
  }
}

// ImpactReport::energy_loss is the energy the impact dissipates, T- - T+ >= 0. It is NOT
// H0- - H0+ on a slope: H0 is measured from the current stance foot, so the relabelling moves the
// potential's datum to the new contact C and
//   H0- - H0+ = (T- - T+) + (m1 + 2 m2) g y_C,   y_C = height of C in the old frame,
// which is negative for many downhill steps (y_C < 0). On level ground (y_C = 0) the two agree.
// (An earlier header returned H0- - H0+ while documenting ">= 0"; this test caught it.)
TEST(ImpactSlope, EnergyLossIsTheDissipatedEnergyAndNonNegative) {
  ref::Sampler S(30);
  int violations = 0, negative = 0;
  std::string example;
  for (int n = 0; n < 2000; ++n) {
    const CompassParams P = S.params(true);
    const State4<double> xm = touchdown_state(S, P);
    const State4<double> xp = compass::impact_reset(P, xm);
    const double Tm = ref::kinetic(P, xm[0], xm[1], xm[2], xm[3]);
    const double Tp = ref::kinetic(P, xp[0], xp[1], xp[2], xp[3]);
    const double scale = Tm + ref::total_mass(P) * P.g * P.L;
    const double yC = ref::positions(P, xm[0], xm[1]).swing_foot[1];
    const auto rep = compass::impact_report(P, xm);
    if (rep.energy_loss < -1e-14 * scale) ++negative;
    if (std::abs(rep.energy_loss - (Tm - Tp)) > 1e-13 * scale) {
      if (violations++ == 0) {
        std::ostringstream os;
        os << std::setprecision(17) << "slope " << P.slope << " pre " << show(xm)
           << ": energy_loss " << rep.energy_loss << ", dissipated T- - T+ " << Tm - Tp
           << ", datum shift (m1 + 2 m2) g y_C " << ref::total_mass(P) * P.g * yC << " (sum "
           << Tm - Tp + ref::total_mass(P) * P.g * yC << ")";
        example = os.str();
      }
    }
  }
  EXPECT_EQ(violations, 0) << violations
                           << " of 2000 slope impacts report an energy_loss that is not "
                           << "the dissipated energy (" << negative
                           << " of them negative); first: " << example;
  EXPECT_EQ(negative, 0);
}

// ------------------------------------------------------------------------------------------
// (e) Lift-off. On level ground, with q+ = (-alpha, alpha), the old stance foot's post-impact
// vertical velocity is L sin(alpha) (qd1+ + qd2+): it lifts off iff ydot+ > 0.

TEST(Impact, TypicalForwardStepLiftsOffWithPositiveNormalImpulse) {
  const CompassParams P;  // Fig. 3's parameters
  // A forward SWC step at qbar = 0.3 (qd2 = -qd1, stance leg rotating forward) and a passive-
  // gait-like one (swing leg swinging forward faster than the stance leg rotates).
  for (const State4<double>& xm :
       {State4<double>{0.3, -0.3, 1.2, -1.2}, State4<double>{0.2, -0.2, 0.8, -0.5},
        State4<double>{0.1, -0.1, 1.0, -1.0}}) {
    const auto rep = compass::impact_report(P, xm);
    EXPECT_GT(rep.trailing_foot_vn, 0.0) << show(xm);
    EXPECT_GT(rep.impulse_normal, 0.0) << show(xm);
    EXPECT_GT(rep.energy_loss, 0.0) << show(xm);
    const auto E = ref::extended_impact(P, {xm[0], xm[1], xm[2], xm[3]});
    EXPECT_GT(E.qde_plus[1], 0.0) << "extended solve: the old stance foot moves up";
    EXPECT_GT(E.impulse[1], 0.0) << "extended solve: the ground pushes up";
    const State4<double> xp = compass::impact_reset(P, xm);
    EXPECT_NEAR(rep.trailing_foot_vn, P.L * std::sin(xm[0]) * (xp[2] + xp[3]), 1e-15);
  }
}

// On the SWC manifold (qd2 = -qd1 = -w, w > 0) lift-off fails beyond some step angle: the impact
// leaves ydot+ < 0 and the old stance foot would be driven into the ground. Search the exchange
// angle for the first failure with Fig. 3's parameters and check that impact_report flags it,
// with the extended solve agreeing.
TEST(Impact, LiftOffFailureIsReportedOnWideSwcSteps) {
  const CompassParams P;
  double alpha_fail = -1.0;
  for (double alpha = 0.01; alpha < 1.2; alpha += 0.01) {
    const State4<double> xm{alpha, -alpha, 1.0, -1.0};
    if (compass::impact_report(P, xm).trailing_foot_vn <= 0.0) {
      alpha_fail = alpha;
      break;
    }
  }
  ASSERT_GT(alpha_fail, 0.0) << "no lift-off failure found";
  std::cout << "[ measured ] first SWC lift-off failure (w = 1) at alpha = " << alpha_fail << "\n";
  // It fails for every wider step on the grid; the speed w only scales the velocities.
  for (double w : {0.3, 1.0, 3.0}) {
    const State4<double> xm{alpha_fail + 0.05, -alpha_fail - 0.05, w, -w};
    const auto rep = compass::impact_report(P, xm);
    EXPECT_LT(rep.trailing_foot_vn, 0.0) << show(xm);
    EXPECT_GT(rep.impulse_normal, 0.0) << show(xm);  // the contact itself is compressive
    const auto E = ref::extended_impact(P, {xm[0], xm[1], xm[2], xm[3]});
    EXPECT_LT(E.qde_plus[1], 0.0) << "extended solve: the old stance foot moves down";
    const State4<double> xp = compass::impact_reset(P, xm);
    EXPECT_LT(xp[2] + xp[3], 0.0);
  }
  // A narrower step lifts off.
  const auto ok =
      compass::impact_report(P, State4<double>{alpha_fail - 0.05, 0.05 - alpha_fail, 1.0, -1.0});
  EXPECT_GT(ok.trailing_foot_vn, 0.0);
  // A contact that would pull the robot down (negative normal impulse) is also reported: the
  // stance leg rotating backwards at touchdown.
  const auto pull = compass::impact_report(P, State4<double>{0.3, -0.3, -1.0, 1.0});
  EXPECT_LT(pull.impulse_normal, 0.0);
  const auto Ep = ref::extended_impact(P, {0.3, -0.3, -1.0, 1.0});
  EXPECT_LT(Ep.impulse[1], 0.0);
}

// ------------------------------------------------------------------------------------------
// (f) On the SWC manifold (qd2- = -qd1-), p_c+ = cos(q1- - q2-) p_c-, with p_c the angular
// momentum about the stance foot computed from Cartesian data before and after. Holds on slopes
// too (the impact law does not involve gravity).

TEST(Impact, OnSwcManifoldReducedMomentumScalesByCosine) {
  ref::Sampler S(27);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params(n % 2 == 1);
    State4<double> xm = touchdown_state(S, P);
    xm[3] = -xm[2];
    const State4<double> xp = compass::impact_reset(P, xm);
    const double pcm = ang_mom_cw(P, xm, V2{0.0, 0.0});
    const double pcp = ang_mom_cw(P, xp, V2{0.0, 0.0});
    const double expect = std::cos(xm[0] - xm[1]) * pcm;
    const double scale = std::abs(pcm) + 1e-300;
    worst = std::max(worst, std::abs(pcp - expect) / scale);
    ASSERT_LE(std::abs(pcp - expect) / scale, 1e-12)
        << "pre " << show(xm) << ": p_c- " << pcm << " p_c+ " << pcp << " cos * p_c- " << expect;
    ASSERT_NEAR(compass::reduced_momentum(P, xp), pcp, 1e-13 * scale);
  }
  report("p_c+ vs cos(q1-q2) p_c-, rel", worst);
  // Off the manifold the relation fails (the test discriminates).
  const CompassParams P;
  const State4<double> off{0.3, -0.3, 1.0, 0.5};
  const double pcm = ang_mom_cw(P, off, V2{0.0, 0.0});
  const double pcp = ang_mom_cw(P, compass::impact_reset(P, off), V2{0.0, 0.0});
  EXPECT_GT(std::abs(pcp - std::cos(0.6) * pcm), 1e-3 * std::abs(pcm));
}

// ------------------------------------------------------------------------------------------
// 5. The mirror R.

TEST(ImpactMirror, IsAnInvolutionAndRelabelsTheLegsOnTheTouchdownSurface) {
  ref::Sampler S(28);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params(n % 2 == 1);
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const State4<double> RRx = compass::mirror_reset(P, compass::mirror_reset(P, x));
    ASSERT_LE(ref::max_abs_diff(RRx, x), 4e-16 * (1.0 + ref::max_abs(x)))
        << show(RRx) << " " << show(x);
    // M(2 s - q) = M(q): p unchanged <=> qd unchanged.
    const State4<double> Rx = compass::mirror_reset(P, x);
    const auto pm = ref::momenta(P, x[0], x[1], x[2], x[3]);
    const auto pR = ref::momenta(P, Rx[0], Rx[1], Rx[2], Rx[3]);
    ASSERT_LE(ref::max_abs_diff(pm, pR), 1e-14 * (ref::max_abs(pm) + 1e-300));
  }
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params(n % 2 == 1);
    const State4<double> xm = touchdown_state(S, P);
    const State4<double> Rx = compass::mirror_reset(P, xm);
    // Stays on the touchdown surface, legs swapped.
    ASSERT_NEAR(Rx[0] + Rx[1], 2.0 * P.slope, 1e-15);
    ASSERT_NEAR(Rx[0], xm[1], 1e-15);
    ASSERT_NEAR(Rx[1], xm[0], 1e-15);
    // The same physical configuration seen from the other foot.
    const auto rm = ref::positions(P, xm[0], xm[1]);
    const auto rR = ref::positions(P, Rx[0], Rx[1]);
    const V2 C = rm.swing_foot;
    ASSERT_LE(ref::max_abs_diff(ref::add(rR.hip, C), rm.hip), 1e-14 * P.L);
    ASSERT_LE(ref::max_abs_diff(ref::add(rR.swing_mass, C), rm.stance_mass), 1e-14 * P.L);
    ASSERT_LE(ref::max_abs_diff(ref::add(rR.stance_mass, C), rm.swing_mass), 1e-14 * P.L);
    ASSERT_LE(ref::max_abs_diff(ref::add(rR.swing_foot, C), V2{0.0, 0.0}), 1e-14 * P.L);
  }
}

TEST(ImpactMirror, PreservesH0OnLevelGroundButNotOnSlopes) {
  ref::Sampler S(29);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const State4<double> Rx = compass::mirror_reset(P, x);
    const double H = ref::kinetic(P, x[0], x[1], x[2], x[3]) + ref::potential(P, x[0], x[1]);
    const double HR = ref::kinetic(P, Rx[0], Rx[1], Rx[2], Rx[3]) + ref::potential(P, Rx[0], Rx[1]);
    const double scale =
        std::abs(ref::kinetic(P, x[0], x[1], x[2], x[3])) + ref::total_mass(P) * P.g * P.L;
    worst = std::max(worst, std::abs(HR - H) / scale);
    ASSERT_LE(std::abs(HR - H) / scale, 1e-15 * 4) << show(x);
  }
  report("H0(Rx) - H0(x), rel", worst);
  // On a slope R mirrors about the slope normal while gravity stays vertical: U changes.
  CompassParams P;
  P.slope = 0.1;
  const State4<double> x{0.3, -0.1, 0.0, 0.0};
  const State4<double> Rx = compass::mirror_reset(P, x);
  EXPECT_GT(std::abs(ref::potential(P, Rx[0], Rx[1]) - ref::potential(P, x[0], x[1])), 1e-3);
}

}  // namespace
}  // namespace swc
