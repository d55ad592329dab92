// Saltation monodromy on systems with closed-form answers (the rimless wheel, the reflecting
// oscillator) and against the Jet derivative of the generic section map on the compass.
#include "swc/orbits/monodromy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "../common/canonical_systems.h"
#include "../common/compass_orbits.h"
#include "swc/hybrid/compass_system.h"
#include "swc/models/rimless_wheel.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/periodic_schur.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {
namespace {

RimlessWheelParams wheel_params() {
  RimlessWheelParams p;
  p.l = 1.0;
  p.alpha = std::numbers::pi / 8.0;  // 8 spokes
  p.gamma = 0.08;
  p.g = 9.81;
  return p;
}

/// T = int_{gamma-alpha}^{gamma+alpha} dphi / omega(phi) by composite Simpson (n = 20000).
double wheel_period(const RimlessWheel& w) {
  const auto& p = w.params();
  const double c = std::cos(2.0 * p.alpha), ws = w.fixed_point_omega();
  const double a = p.gamma - p.alpha, b = p.gamma + p.alpha;
  const auto f = [&](double phi) {
    return 1.0 / std::sqrt(c * c * ws * ws + 2.0 * p.g / p.l * (std::cos(a) - std::cos(phi)));
  };
  const int n = 20000;
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 == 1 ? 4.0 : 2.0);
  return s * h / 3.0;
}

TEST(Monodromy, RimlessWheelMatchesTheClosedForm) {
  const RimlessWheel w(wheel_params());
  ASSERT_TRUE(w.gait_exists());
  const auto x0 = w.fixed_point();
  const MonodromyResult<2> m = hybrid_monodromy(w, x0, 0, 1, MapOptions{});
  ASSERT_TRUE(m.ok) << m.status_text() << ": " << m.message;
  const double c2 = w.multiplier();
  const auto full = sorted_eigenvalues(m.full());
  const auto sec = sorted_eigenvalues(m.section());
  const auto factors = m.full_factors();
  std::vector<Eigen::MatrixXd> ff(factors.begin(), factors.end());
  const auto pqr = periodic_eigenvalues(ff);
  std::vector<std::complex<double>> fp = pqr.eigenvalues;
  sort_by_modulus(fp, nullptr);
  const double T = wheel_period(w);
  const double e_full = std::max(std::abs(full[0] - 1.0), std::abs(full[1] - c2));
  const double e_pqr = std::max(std::abs(fp[0] - 1.0), std::abs(fp[1] - c2));
  const double e_sec = std::max(std::abs(sec[0] - c2), std::abs(sec[1]));
  const double e_det = std::abs(m.full().determinant() - c2);
  std::printf(
      "[rimless wheel alpha = pi/8, gamma = 0.08] omega* = %.15g, cos^2(2 alpha) = %.15g\n"
      "  full {%.15g, %.15g} err %.2g (periodic QR err %.2g), section {%.15g, %.3g} err "
      "%.2g, det err %.2g, closure %.2g, T = %.15g vs quadrature %.15g\n",
      x0[1], c2, full[0].real(), full[1].real(), e_full, e_pqr, sec[0].real(), sec[1].real(), e_sec,
      e_det, m.closure, m.period, T);
  EXPECT_LE(m.closure, 1e-10);
  EXPECT_LE(e_full, 1e-10);
  EXPECT_LE(e_pqr, 1e-10);
  EXPECT_LE(e_sec, 1e-10);
  EXPECT_LE(e_det, 1e-10);
  EXPECT_NEAR(m.period, T, 1e-10);
  // The Jet derivative of the generic section map gives the same 2x2 Jacobian.
  using J2 = ceres::Jet<double, 2>;
  const std::array<J2, 2> xj{J2(x0[0], 0), J2(x0[1], 1)};
  const auto sj = section_map(w, xj, 0, 1, MapOptions{});
  ASSERT_TRUE(sj.ok()) << sj.message;
  const Eigen::Matrix2d S = m.section();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(sj.x[i].v[j], S(i, j), 1e-10) << i << j;
  EXPECT_NEAR(sj.x[1].v[1], c2, 1e-10);  // dP/domega = cos^2(2 alpha) at the fixed point
}

TEST(Monodromy, RimlessWheelSectionMapFixedPointAndPeriodTwo) {
  const RimlessWheel w(wheel_params());
  const auto x0 = w.fixed_point();
  const auto s = section_map(w, x0, 0, 3, MapOptions{});
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s.x[0], x0[0], 1e-12);
  EXPECT_NEAR(s.x[1], x0[1], 1e-11);
  const MonodromyResult<2> m3 = hybrid_monodromy(w, x0, 0, 3, MapOptions{});
  ASSERT_TRUE(m3.ok);
  const auto l = sorted_eigenvalues(m3.full());
  EXPECT_NEAR(l[0].real(), 1.0, 1e-10);
  EXPECT_NEAR(l[1].real(), std::pow(w.multiplier(), 3), 1e-10);
  EXPECT_EQ(m3.events.size(), 4u);
  EXPECT_EQ(m3.flows.size(), 3u);
}

TEST(Monodromy, RimlessWheelRollingBackIsReported) {
  const RimlessWheel w(wheel_params());
  // Far too slow to pass the vertical after impact: the trailing spoke touches down again.
  const MonodromyResult<2> m = hybrid_monodromy(w, {w.fixed_point()[0], 0.5}, 0, 1, MapOptions{});
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.status, MonodromyStatus::SectionFailure);
  EXPECT_EQ(m.section_status, SectionStatus::Terminal);
  EXPECT_EQ(m.status_text(), "terminal");
  const MonodromyResult<2> off = hybrid_monodromy(w, {0.0, 2.0}, 0, 1, MapOptions{});
  EXPECT_FALSE(off.ok);
  EXPECT_EQ(off.status, MonodromyStatus::NotOnGuard);
  EXPECT_THROW(hybrid_monodromy(w, w.fixed_point(), 1, 1, MapOptions{}), std::invalid_argument);
  EXPECT_THROW(hybrid_monodromy(w, w.fixed_point(), 0, 0, MapOptions{}), std::invalid_argument);
  RimlessWheelParams bad = wheel_params();
  bad.alpha = -0.1;
  EXPECT_THROW(RimlessWheel{bad}, std::invalid_argument);
}

TEST(Monodromy, ReflectingOscillatorIsTheIdentity) {
  // x'' = -x with v -> -v at x = 0 (falling): from (0, -1) before the reset, x = sin t returns at
  // t = pi. Phi(pi) = -I and S = -I, so M = I; the section map is diag(0, 1).
  const testing::WallOscillator osc;
  const MonodromyResult<2> m = hybrid_monodromy(osc, {0.0, -1.0}, 0, 1, MapOptions{});
  ASSERT_TRUE(m.ok) << m.status_text() << ": " << m.message;
  EXPECT_NEAR(m.period, std::numbers::pi, 1e-12);
  EXPECT_LE((m.full() - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-10) << m.full();
  EXPECT_LE((m.events[0].S + Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((m.flows[0] + Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::Matrix2d J;
  J << 0.0, 0.0, 0.0, 1.0;
  EXPECT_LE((m.section() - J).cwiseAbs().maxCoeff(), 1e-10) << m.section();
}

TEST(Monodromy, CompassSectionMatrixMatchesJetOfTheSectionMap) {
  // The passive compass with the mirror reset (a symmetric orbit of Fig. 3), as a CompassSystem.
  const CompassParams P{};
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(P, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(s.converged());
  CompassSystemConfig cfg;
  cfg.model = P;
  cfg.reset = ResetKind::Ideal;
  const CompassSystem sys(cfg);
  const State4<double> x = compass::to_velocity(P, s.x);
  const MonodromyResult<4> m = hybrid_monodromy(sys, x, 0, 1, MapOptions{});
  ASSERT_TRUE(m.ok) << m.status_text() << ": " << m.message;
  using J4 = ceres::Jet<double, 4>;
  std::array<J4, 4> xj;
  for (int i = 0; i < 4; ++i) xj[i] = J4(x[i], i);
  const auto sj = section_map(sys, xj, 0, 1, MapOptions{});
  ASSERT_TRUE(sj.ok()) << sj.message;
  const Eigen::Matrix4d S = m.section();
  double d = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) d = std::max(d, std::abs(sj.x[i].v[j] - S(i, j)));
  std::printf("[compass section Jacobian] max |saltation - Jet| = %.3g (max entry %.3g)\n", d,
              S.cwiseAbs().maxCoeff());
  EXPECT_LE(d, 1e-8);
  // n^T J = 0 (the image lies on the guard) and M f = f (the flow direction).
  const Eigen::Vector4d n(1.0, 1.0, 0.0, 0.0);
  EXPECT_LE((n.transpose() * S).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector4d f = m.events[0].f_minus;
  EXPECT_LE((m.full() * f - f).norm() / f.norm(), 1e-9);
}

}  // namespace
}  // namespace swc::orbits
