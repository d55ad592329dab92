// The compass's stride maps F (eq. 10), F∘R and F∘R1 as the return map of the touchdown guard in
// the canonical chart (tests/common/compass_orbits.h: section_map of the passive CompassSystem with
// reset None, Ideal or Impact, through CompassCanonicalChart): derivatives from Jets against
// central differences, including the event time's dependence on the initial state; involution
// structure; failure statuses.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "common/compass_orbits.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {
namespace {

using J = ceres::Jet<double, 4>;
using testing::canonical_stride;
using testing::passive_compass;

CompassParams fig3() {
  return CompassParams{};
}  // m1 2, m2 1.2, L 0.4, b 0.2, g 9.81, level

// A point of Fix(F∘R) near q1* = 0.5 (from the Fix(R) route; used only as a base point).
State4<double> symmetric_guess(const CompassParams& P) {
  const State4<double> w = compass::to_canonical(P, State4<double>{0.0, 0.0, 0.75, -5.5});
  return canonical_stride(passive_compass(P, ResetKind::None), w).x;
}

std::string matrix_diff(const double a[4][4], const double b[4][4]) {
  std::ostringstream s;
  s.precision(6);
  s << std::scientific << "row: jet | central difference | diff (columns d/dz1..d/dz4)\n";
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) s << a[i][j] << " ";
    s << "| ";
    for (int j = 0; j < 4; ++j) s << b[i][j] << " ";
    s << "| ";
    for (int j = 0; j < 4; ++j) s << a[i][j] - b[i][j] << " ";
    s << "\n";
  }
  return s.str();
}

// Jacobian of (z, T) -> (S(z), T(z)) by Jets and by central differences with step h.
void check_derivatives(const CompassParams& P, const State4<double>& z0, ResetKind pre,
                       double tol) {
  const CompassSystem sys = passive_compass(P, pre);
  State4<J> zj;
  for (int k = 0; k < 4; ++k) zj[k] = J(z0[k], k);
  const SectionResult<J, 4> rj = canonical_stride(sys, zj);
  ASSERT_TRUE(rj.ok()) << rj.message;
  const SectionResult<double, 4> rd = canonical_stride(sys, z0);
  ASSERT_TRUE(rd.ok()) << rd.message;
  double jet[4][4], fd[4][4];
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(rj.x[k].a, rd.x[k], 1e-13) << "value part differs from the double run";
  }
  const double h = 1e-6;
  for (int j = 0; j < 4; ++j) {
    State4<double> zp = z0, zm = z0;
    zp[j] += h;
    zm[j] -= h;
    const auto a = canonical_stride(sys, zp), b = canonical_stride(sys, zm);
    ASSERT_TRUE(a.ok() && b.ok());
    for (int i = 0; i < 4; ++i) {
      jet[i][j] = rj.x[i].v[j];
      fd[i][j] = (a.x[i] - b.x[i]) / (2 * h);
    }
    const double dT_fd = (a.period - b.period) / (2 * h);
    EXPECT_NEAR(rj.period.v[j], dT_fd, tol * std::max(1.0, std::abs(dT_fd)))
        << "dT/dz" << j + 1 << ": jet " << rj.period.v[j] << " vs central difference " << dT_fd;
  }
  double worst = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      worst = std::max(worst, std::abs(jet[i][j] - fd[i][j]) / std::max(1.0, std::abs(fd[i][j])));
  EXPECT_LE(worst, tol) << matrix_diff(jet, fd);
  // The event time matters: without dT/dz the Jacobian would be off by f dT/dz, which is large.
  double dT = 0.0;
  for (int j = 0; j < 4; ++j) dT = std::max(dT, std::abs(rj.period.v[j]));
  EXPECT_GT(dT, 1e-2) << "the event time should depend on the initial state";
}

TEST(StrideMap, JetDerivativesOfFRMatchCentralDifferences) {
  const CompassParams P = fig3();
  State4<double> z = symmetric_guess(P);
  z[2] += 0.01;  // off the fixed point: a generic state on the touchdown surface
  check_derivatives(P, z, ResetKind::Ideal, 2e-6);
}

TEST(StrideMap, JetDerivativesOfFMatchCentralDifferencesOffTheSurface) {
  const CompassParams P = fig3();
  // A generic state off the touchdown surface: R(z*) of a symmetric orbit with q shifted.
  const State4<double> zs = symmetric_guess(P);
  const State4<double> z{-zs[0] + 0.02, -zs[1] + 0.01, zs[2] + 0.01, zs[3] - 0.01};
  check_derivatives(P, z, ResetKind::None, 2e-6);
}

TEST(StrideMap, JetDerivativesOfFR1MatchCentralDifferences) {
  const CompassParams P = fig3();
  const CompassSystem F = passive_compass(P, ResetKind::None);
  const CompassSystem FR1 = passive_compass(P, ResetKind::Impact);
  // R1 removes energy: start from fast symmetric gaits until one still touches down after it.
  for (const auto& qd :
       {std::array<double, 2>{0.4, -1.1}, {0.85, -1.2}, {2.6, -2.7}, {3.85, -3.9}, {4.0, -4.8}}) {
    const State4<double> w = compass::to_canonical(P, State4<double>{0.0, 0.0, qd[0], qd[1]});
    const State4<double> z = canonical_stride(F, w).x;
    if (!canonical_stride(FR1, z).ok()) continue;
    check_derivatives(P, z, ResetKind::Impact, 2e-6);
    return;
  }
  FAIL() << "no test state touches down after R1";
}

TEST(StrideMap, EndsOnTheTouchdownSurfaceWithSwingFootAhead) {
  const CompassParams P = fig3();
  const State4<double> z = symmetric_guess(P);
  const SectionResult<double, 4> r = canonical_stride(passive_compass(P, ResetKind::Ideal), z);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.x[0] + r.x[1], 0.0, 1e-14);
  EXPECT_GT(r.x[0] - r.x[1], 0.0);
  // The start after R lies on the touchdown surface (the guard just reset): it never fires, so
  // the stride is a whole step, not an event at t = 0.
  EXPECT_GT(r.period, 1e-3);
}

TEST(StrideMap, FixRRouteLandsInFixFR) {
  // Flowing from q = 0 (Fix(R)) to touchdown gives z with F(R(z)) = z (Sec. II).
  const CompassParams P = fig3();
  const CompassSystem F = passive_compass(P, ResetKind::None);
  const CompassSystem FR = passive_compass(P, ResetKind::Ideal);
  for (const auto& qd : {std::array<double, 2>{0.75, -5.5}, {1.75, -4.5}, {-1.0, -12.0}}) {
    const State4<double> w = compass::to_canonical(P, State4<double>{0.0, 0.0, qd[0], qd[1]});
    const SectionResult<double, 4> a = canonical_stride(F, w);
    ASSERT_TRUE(a.ok()) << a.message;
    const SectionResult<double, 4> b = canonical_stride(FR, a.x);
    ASSERT_TRUE(b.ok()) << b.message;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(b.x[k], a.x[k], 1e-10) << "component " << k;
    EXPECT_NEAR(b.period, 2.0 * a.period, 1e-10);
    // Energy is conserved by the flow and by R.
    EXPECT_NEAR(compass::energy(P, compass::to_velocity(P, b.x)),
                compass::energy(P, compass::to_velocity(P, w)), 1e-10);
  }
}

TEST(StrideMap, KFoldCompositionAddsPeriods) {
  const CompassParams P = fig3();
  const CompassSystem FR = passive_compass(P, ResetKind::Ideal);
  const State4<double> z = symmetric_guess(P);
  const auto one = canonical_stride(FR, z);
  const auto two = canonical_stride(FR, z, 2);
  ASSERT_TRUE(one.ok() && two.ok());
  const auto again = canonical_stride(FR, one.x);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(two.x[k], again.x[k], 1e-12);
  EXPECT_NEAR(two.period, one.period + again.period, 1e-12);
}

TEST(StrideMap, ReportsFallingAndBadOptions) {
  const CompassParams P = fig3();
  const CompassSystem FR = passive_compass(P, ResetKind::Ideal);
  // Far too little momentum to swing over: the robot falls back.
  const SectionResult<double, 4> r = canonical_stride(FR, State4<double>{0.5, -0.5, 0.3, 0.0});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status, SectionStatus::Ok);
  EXPECT_FALSE(r.message.empty());
  MapOptions bad;
  bad.rtol = 0.0;
  EXPECT_THROW(canonical_stride(FR, State4<double>{0.5, -0.5, 1.7, 0.0}, 1, bad),
               std::invalid_argument);
  EXPECT_THROW(canonical_stride(FR, State4<double>{0.5, -0.5, 1.7, 0.0}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace swc::orbits
