// Floquet multipliers of compass orbits on the generic tools (return_map_floquet: the stride maps
// in the canonical chart, tests/common/compass_orbits.h; closed-loop orbits in velocity form) by
// three independent routes (saltation + periodic QR, Jet derivative of the return map, central
// differences), the structure of the conservative (symmetric) orbits, the passive gait on a slope,
// a closed-loop SWC orbit, and failures.
#include "swc/orbits/floquet.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "common/compass_orbits.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::orbits {
namespace {

using C = std::complex<double>;
const CompassParams kFig3{};  // m1 2, m2 1.2, L 0.4, b 0.2, g 9.81, level ground
const CompassParams kSlope{10.0, 5.0, 1.0, 0.5, 9.81, 0.05236};
const CompassSystem kFig3Mirror = testing::passive_compass(kFig3, ResetKind::Ideal);     // F∘R
const CompassSystem kSlopeImpact = testing::passive_compass(kSlope, ResetKind::Impact);  // F∘R1

/// The multipliers of the period-k orbit of the stride map of sys through z (canonical).
FloquetResult canonical_floquet(const CompassSystem& sys, const State4<double>& z, int k,
                                const FloquetOptions& o) {
  return return_map_floquet(sys, z, 0, k, o, CompassCanonicalChart{});
}

/// min over permutations of max_i |a_i - b_pi(i)| (the lists are short).
double set_distance(const std::vector<C>& a, const std::vector<C>& b) {
  EXPECT_EQ(a.size(), b.size());
  std::vector<int> p(b.size());
  std::iota(p.begin(), p.end(), 0);
  double best = 1e300;
  do {
    double d = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[p[i]]));
    best = std::min(best, d);
  } while (std::next_permutation(p.begin(), p.end()));
  return best;
}

FloquetOptions with(FloquetMethod m) {
  FloquetOptions o;
  o.method = m;
  return o;
}

std::string show(const std::vector<C>& l) {
  std::string s;
  for (const auto& v : l) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " (%.15g%+.3gi)", v.real(), v.imag());
    s += buf;
  }
  return s;
}

/// Runs the three routes on a stride orbit and returns the largest pairwise distances.
struct Routes {
  FloquetResult salt, jet, cd;
  double salt_jet = 0.0, salt_cd = 0.0, jet_cd = 0.0;
};
Routes stride_routes(const CompassSystem& sys, const State4<double>& z, int k) {
  Routes r;
  r.salt = canonical_floquet(sys, z, k, with(FloquetMethod::Saltation));
  r.jet = canonical_floquet(sys, z, k, with(FloquetMethod::Jet));
  r.cd = canonical_floquet(sys, z, k, with(FloquetMethod::CentralDifference));
  EXPECT_TRUE(r.salt.ok) << r.salt.status_text() << ": " << r.salt.message;
  EXPECT_TRUE(r.jet.ok) << r.jet.status_text() << ": " << r.jet.message;
  EXPECT_TRUE(r.cd.ok) << r.cd.status_text() << ": " << r.cd.message;
  if (r.salt.ok && r.jet.ok && r.cd.ok) {
    r.salt_jet = set_distance(r.salt.multipliers, r.jet.multipliers);
    r.salt_cd = set_distance(r.salt.multipliers, r.cd.multipliers);
    r.jet_cd = set_distance(r.jet.multipliers, r.cd.multipliers);
  }
  return r;
}

TEST(Floquet, SymmetricOrbitThreeRoutesAgree) {
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(s.converged()) << to_string(s.status);
  const Routes r = stride_routes(kFig3Mirror, s.x, 1);
  std::printf(
      "[Fig. 3 symmetric orbit q1* = 0.5, T = %.12g] saltation%s\n  |salt-jet| %.3g "
      "|salt-cd| %.3g |jet-cd| %.3g\n",
      r.salt.period, show(r.salt.multipliers).c_str(), r.salt_jet, r.salt_cd, r.jet_cd);
  EXPECT_LE(r.salt_jet, 1e-7);
  EXPECT_LE(r.salt_cd, 1e-7);
  EXPECT_LE(r.jet_cd, 1e-7);
  EXPECT_NEAR(r.salt.period, s.period, 1e-10);
  // The Jacobians themselves agree (not only their eigenvalues).
  EXPECT_LE((r.salt.jacobian - r.jet.jacobian).cwiseAbs().maxCoeff(), 1e-8)
      << r.salt.jacobian << "\n\n"
      << r.jet.jacobian;
}

TEST(Floquet, SymmetricOrbitsAreParabolicWithAntiSymplecticPair) {
  // Fix(F∘R) points from the Fix(R) route at several q1*, and the shooting point q1* = 0.5.
  std::vector<State4<double>> orbits;
  orbits.push_back(testing::symmetric_fixed_point(kFig3, 0.5, 0.1, 1.62).x);
  for (const auto& qd : {std::array<double, 2>{0.75, -5.5}, {-1.0, -12.0}, {2.0, -3.0}}) {
    const State4<double> w = compass::to_canonical(kFig3, State4<double>{0.0, 0.0, qd[0], qd[1]});
    const SurfacePoint f = fixr_point(kFig3, {w[2], w[3]}, MapOptions{}, 1e-10);
    ASSERT_TRUE(f.converged) << f.status_text();
    orbits.push_back(f.z);
  }
  for (const auto& z : orbits) {
    const FloquetResult r = canonical_floquet(kFig3Mirror, z, 1, FloquetOptions{});
    ASSERT_TRUE(r.ok) << r.status_text() << ": " << r.message;
    std::printf(
        "[symmetric q1* = %.4f] multipliers%s\n  section |l0| %.2g, |lE - 1| %.2g, "
        "|la lb + 1| %.2g, det M + 1 = %.2g, full |l - 1| %.2g, class %s\n",
        z[0], show(r.multipliers).c_str(), r.section_trivial, r.energy_trivial, r.pair_defect,
        r.det_full + 1.0, r.full_trivial, to_string(r.classification));
    EXPECT_TRUE(r.conservative);
    EXPECT_LE(r.section_trivial, 1e-10);
    EXPECT_LE(r.energy_trivial, 1e-9);
    EXPECT_LE(r.pair_defect, 1e-9);  // lambda_a lambda_b = -1 (R is anti-symplectic)
    EXPECT_NEAR(r.det_full, -1.0, 1e-9);
    EXPECT_LE(r.certificate, 1e-9);
    for (int i = 0; i < 4; ++i) {
      if (i != r.trivial_index) {
        EXPECT_NEAR(std::abs(r.multipliers[i]), 1.0, 1e-9) << i;
      }
    }
    EXPECT_EQ(r.classification, FloquetClass::Parabolic);
  }
}

TEST(Floquet, SymmetricOrbitIsConservativeInVelocityCoordinatesToo) {
  // The same orbit in the system's own coordinates (the identity chart, x = (q, qd)): the energy
  // certificate is taken there (H0 is a function of x), the multipliers do not depend on the
  // coordinates.
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(s.converged());
  const FloquetResult c = canonical_floquet(kFig3Mirror, s.x, 1, FloquetOptions{});
  const FloquetResult v =
      return_map_floquet(kFig3Mirror, compass::to_velocity(kFig3, s.x), 0, 1, FloquetOptions{});
  ASSERT_TRUE(c.ok && v.ok) << v.status_text() << ": " << v.message;
  EXPECT_TRUE(v.conservative);
  EXPECT_LE(set_distance(c.multipliers, v.multipliers), 1e-10) << show(v.multipliers);
  EXPECT_LE(v.energy_trivial, 1e-9);
  EXPECT_LE(v.pair_defect, 1e-9);
  EXPECT_LE(v.certificate, 1e-9);
  EXPECT_EQ(v.classification, FloquetClass::Parabolic);
  EXPECT_EQ(v.period, c.period);
}

TEST(Floquet, TwoStridesGiveSquaredMultipliers) {
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(s.converged());
  const FloquetResult r1 = canonical_floquet(kFig3Mirror, s.x, 1, FloquetOptions{});
  const FloquetResult r2 = canonical_floquet(kFig3Mirror, s.x, 2, FloquetOptions{});
  ASSERT_TRUE(r1.ok && r2.ok) << r2.status_text();
  std::vector<C> sq;
  for (const auto& l : r1.multipliers) sq.push_back(l * l);
  EXPECT_LE(set_distance(sq, r2.multipliers), 1e-9) << show(r2.multipliers);
  EXPECT_NEAR(r2.period, 2.0 * r1.period, 1e-10);
}

/// The passive compass gaits on a 3 degree slope (Goswami et al.'s model) from rounded guesses
/// of the pre-impact state (q, qd): the long step (Goswami's stable gait, q = (0.3234, -0.2187))
/// and the short one.
FixedPointSummary<4> slope_gait(bool long_step) {
  const State4<double> x0 = long_step ? State4<double>{0.3234, -0.2187, 1.494, 1.806}
                                      : State4<double>{0.3094, -0.2047, 1.396, 0.0873};
  return testing::canonical_fixed_point(kSlopeImpact, compass::to_canonical(kSlope, x0), {}, 1, 50);
}

TEST(Floquet, PassiveGaitsOnASlopeThreeRoutesAgree) {
  for (const bool long_step : {true, false}) {
    const FixedPointSummary<4> s = slope_gait(long_step);
    ASSERT_TRUE(s.converged()) << to_string(s.status) << ": " << s.message;
    const State4<double> x = compass::to_velocity(kSlope, s.x);
    const Routes r = stride_routes(kSlopeImpact, s.x, 1);
    std::printf(
        "[passive gait, slope 0.05236, %s step] pre-impact x* = (%.10f, %.10f, %.10f, "
        "%.10f), z* = (%.10f, %.10f, %.10f, %.10f), T = %.10f, residual %.2g\n  "
        "saltation%s\n  jet%s\n  cd%s\n  |salt-jet| %.3g |salt-cd| %.3g |jet-cd| %.3g, "
        "|l0| %.2g, full |l - 1| %.2g, class %s\n",
        long_step ? "long" : "short", x[0], x[1], x[2], x[3], s.x[0], s.x[1], s.x[2], s.x[3],
        s.period, s.residual, show(r.salt.multipliers).c_str(), show(r.jet.multipliers).c_str(),
        show(r.cd.multipliers).c_str(), r.salt_jet, r.salt_cd, r.jet_cd, r.salt.section_trivial,
        r.salt.full_trivial, to_string(r.salt.classification));
    EXPECT_LE(r.salt_jet, 1e-7);
    EXPECT_LE(r.salt_cd, 1e-7);
    EXPECT_LE(r.jet_cd, 1e-7);
    EXPECT_FALSE(r.salt.conservative);
    EXPECT_LE(r.salt.section_trivial, 1e-10);
    EXPECT_LE(r.salt.full_trivial, 1e-9);
    EXPECT_EQ(r.salt.classification, long_step ? FloquetClass::Stable : FloquetClass::Unstable);
    // Touchdown with the swing foot ahead.
    EXPECT_NEAR(x[0] + x[1], 2.0 * kSlope.slope, 1e-12);
    EXPECT_GT(x[0] - x[1], 0.3);
    EXPECT_LT(x[0] - x[1], 0.6);
  }
}

TEST(Floquet, ClosedLoopSwcOrbitThreeRoutesAgree) {
  // Exact output zeroing with the ideal reset: by Theorem 3.1 every state of M_i1 lies on a
  // period-one orbit. Pre-exchange state on guard 0 (q1 = qbar), y = ydot = 0.
  CompassSystemConfig cfg;
  cfg.model = kFig3;
  cfg.controller = ControllerKind::SwcExact;
  cfg.reset = ResetKind::Ideal;
  cfg.qbar = 0.3;
  const CompassSystem sys(cfg);
  const State4<double> x{0.3, -0.3, 2.5, -2.5};
  const FloquetResult a = return_map_floquet(sys, x, 0, 1, with(FloquetMethod::Saltation));
  const FloquetResult b = return_map_floquet(sys, x, 0, 1, with(FloquetMethod::Jet));
  const FloquetResult c = return_map_floquet(sys, x, 0, 1, with(FloquetMethod::CentralDifference));
  ASSERT_TRUE(a.ok) << a.status_text() << ": " << a.message;
  ASSERT_TRUE(b.ok) << b.status_text() << ": " << b.message;
  ASSERT_TRUE(c.ok) << c.status_text() << ": " << c.message;
  const double ab = set_distance(a.multipliers, b.multipliers),
               ac = set_distance(a.multipliers, c.multipliers),
               bc = set_distance(b.multipliers, c.multipliers);
  std::printf(
      "[SWC exact, ideal reset, qbar 0.3, qd1 2.5: T = %.10f, closure %.2g]\n  saltation%s\n"
      "  |salt-jet| %.3g |salt-cd| %.3g |jet-cd| %.3g, |l0| %.2g, full |l - 1| %.2g, "
      "class %s\n",
      a.period, a.closure, show(a.multipliers).c_str(), ab, ac, bc, a.section_trivial,
      a.full_trivial, to_string(a.classification));
  EXPECT_LE(ab, 1e-7);
  EXPECT_LE(ac, 1e-7);
  EXPECT_LE(bc, 1e-7);
  EXPECT_LE(a.closure, 1e-10);
  // Closed form: 1 along the family on M_i1 (neighbouring states are periodic too); the output
  // y = q1 + q2 obeys ydd = -kp y - kd ydot exactly (critically damped, w = sqrt(kp) = kd / 2 =
  // 20), R flips its sign and the projection zeroes ydot, so y -> -(1 + w T) e^(-w T) y; 0 for
  // ydot (the projection) and the section's trivial 0.
  const double wT = 20.0 * a.period, ly = -(1.0 + wT) * std::exp(-wT);
  std::printf("  closed form: {1, %.15g, 0, 0}\n", ly);
  EXPECT_NEAR(std::abs(a.multipliers[0] - 1.0), 0.0, 1e-9);
  EXPECT_NEAR(a.multipliers[1].real(), ly, 1e-9);
  EXPECT_NEAR(a.multipliers[1].imag(), 0.0, 1e-12);
  EXPECT_LE(std::abs(a.multipliers[2]), 1e-12);
  EXPECT_LE(std::abs(a.multipliers[3]), 1e-12);
  EXPECT_EQ(a.classification, FloquetClass::Undetermined);  // neutral along the family
}

TEST(Floquet, PeriodicQrAndFormedProductAgreeOnWellConditionedOrbits) {
  const FixedPointSummary<4> s = slope_gait(true);
  ASSERT_TRUE(s.converged());
  FloquetOptions o;
  const FloquetResult a = canonical_floquet(kSlopeImpact, s.x, 1, o);
  o.periodic_qr = false;
  const FloquetResult b = canonical_floquet(kSlopeImpact, s.x, 1, o);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_LE(set_distance(a.multipliers, b.multipliers), 1e-12);
}

TEST(Floquet, ClassifyCoversEveryClass) {
  const double tol = 1e-6;
  EXPECT_EQ(classify({std::polar(1.0, 0.5), std::polar(1.0, -0.5)}, true, tol),
            FloquetClass::Elliptic);
  EXPECT_EQ(classify({C(2.0), C(0.5)}, true, tol), FloquetClass::Hyperbolic);
  EXPECT_EQ(classify({C(1.0), C(-1.0)}, true, tol), FloquetClass::Parabolic);
  EXPECT_EQ(classify({C(0.5), C(0.1, 0.2)}, false, tol), FloquetClass::Stable);
  EXPECT_EQ(classify({C(1.01), C(0.1)}, false, tol), FloquetClass::Unstable);
  EXPECT_EQ(classify({C(1.0 - 1e-8), C(0.1)}, false, tol), FloquetClass::Undetermined);
  EXPECT_EQ(classify({}, false, tol), FloquetClass::Undetermined);
  EXPECT_STREQ(to_string(FloquetClass::Parabolic), "parabolic");
  EXPECT_STREQ(to_string(FloquetMethod::CentralDifference), "central_difference");
}

TEST(Floquet, FailuresAreReportedNotDropped) {
  // Not a fixed point: a symmetric one with p1 moved by 0.01.
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(s.converged());
  State4<double> z = s.x;
  z[2] += 0.01;
  const FloquetResult r = canonical_floquet(kFig3Mirror, z, 1, FloquetOptions{});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, FloquetStatus::NotClosed);
  EXPECT_TRUE(r.multipliers.empty());
  EXPECT_GT(r.closure, 1e-7);
  // A stride that falls: q1 = 1.6 > pi/2 after R (the fall guard ends the return map).
  const FloquetResult f =
      canonical_floquet(kFig3Mirror, {1.6, -1.6, 4.0, 0.5}, 1, FloquetOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_EQ(f.status, FloquetStatus::SectionFailure);
  EXPECT_EQ(f.status_text(), "section_terminal");
}

TEST(Floquet, RejectsBadInput) {
  const State4<double> z{0.5, -0.5, 1.7, 0.0};
  FloquetOptions o;
  o.unit_tol = 0.0;
  EXPECT_THROW(canonical_floquet(kFig3Mirror, z, 1, o), std::invalid_argument);
  o = FloquetOptions{};
  o.fd_step = -1.0;
  EXPECT_THROW(canonical_floquet(kFig3Mirror, z, 1, o), std::invalid_argument);
  o = FloquetOptions{};
  o.map.rtol = 0.0;
  EXPECT_THROW(canonical_floquet(kFig3Mirror, z, 1, o), std::invalid_argument);
  EXPECT_THROW(canonical_floquet(kFig3Mirror, z, 0, FloquetOptions{}), std::invalid_argument);
  EXPECT_THROW(canonical_floquet(kFig3Mirror, {0.5, std::nan(""), 1.7, 0.0}, 1, FloquetOptions{}),
               std::invalid_argument);
  CompassParams bad = kFig3;
  bad.m1 = -1.0;
  EXPECT_THROW(testing::passive_compass(bad, ResetKind::Ideal), std::invalid_argument);
  CompassSystemConfig cfg;
  cfg.model = kFig3;
  const CompassSystem sys(cfg);
  EXPECT_THROW(return_map_floquet(sys, z, 1, 1, FloquetOptions{}),
               std::invalid_argument);  // terminal
  EXPECT_THROW(return_map_floquet(sys, z, 7, 1, FloquetOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace swc::orbits
