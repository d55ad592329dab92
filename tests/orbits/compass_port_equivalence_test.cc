// The port of the compass-only orbit stack to the generic tools, old against new, to the last bit:
// the stride maps (orbits/stride_map.h) against section_map in the canonical chart, single and
// multiple shooting (orbits/shooting.h, multiple_shooting.h) against return_map_fixed_point and
// return_map_orbit with CompassCanonicalChart, stride_floquet and system_floquet against
// return_map_floquet, stride_jacobian_cvodes against section_jacobian_cvodes. Where the two do the
// same floating-point operations the results must be bitwise equal; where they cannot (named at
// each check: k > 1 strides, the k = 1 multiple-shooting linear solver, the CVODES seeding) the
// difference is bounded and printed instead. Deleted with the old stack.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/bitwise.h"
#include "common/compass_orbits.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/multiple_shooting.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/periodic_orbit_multiple.h"
#include "swc/orbits/section_sensitivity.h"
#include "swc/orbits/shooting.h"
#include "swc/orbits/stride_map.h"
#include "swc/orbits/stride_sensitivity.h"

namespace swc::orbits {
namespace {

using J4 = ceres::Jet<double, 4>;
using swc::testing::bits_text;
using swc::testing::same_bits;

const CompassParams kFig3{};                                     // level ground
const CompassParams kSlope{10.0, 5.0, 1.0, 0.5, 9.81, 0.05236};  // 3 degrees

ResetKind reset_of(StrideReset pre) {
  return pre == StrideReset::Mirror   ? ResetKind::Ideal
         : pre == StrideReset::Impact ? ResetKind::Impact
                                      : ResetKind::None;
}

std::string name_of(StrideReset pre) {
  return pre == StrideReset::Mirror ? "F∘R" : pre == StrideReset::Impact ? "F∘R1" : "F";
}

/// A symmetric point of Fix(F∘R) (Fig. 3), and the passive gait on 3 degrees (F∘R1), by the old
/// solver (only base points: the solvers are compared below).
State4<double> fig3_point() {
  const ShootingSummary s = symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70, ShootingOptions{});
  EXPECT_TRUE(s.converged);
  return s.z;
}
State4<double> slope_point(bool long_step = true) {
  ShootingOptions o;
  o.reset = StrideReset::Impact;
  o.free = {true, true, true, true};
  o.max_iterations = 50;
  const State4<double> x0 = long_step ? State4<double>{0.3234, -0.2187, 1.494, 1.806}
                                      : State4<double>{0.3094, -0.2047, 1.396, 0.0873};
  const ShootingSummary s = solve_fixed_point(kSlope, compass::to_canonical(kSlope, x0), o);
  EXPECT_TRUE(s.converged);
  return s.z;
}

struct MapCase {
  const char* what;
  CompassParams P;
  State4<double> z;
  StrideReset pre;
};

std::vector<MapCase> map_cases() {
  const State4<double> w = compass::to_canonical(kFig3, State4<double>{0.0, 0.0, 0.75, -5.5});
  State4<double> off = fig3_point();
  off[2] += 0.01;
  return {{"Fig. 3 symmetric point", kFig3, fig3_point(), StrideReset::Mirror},
          {"Fig. 3, p1 + 0.01", kFig3, off, StrideReset::Mirror},
          {"Fix(R) start, F alone", kFig3, w, StrideReset::None},
          {"3 degree gait", kSlope, slope_point(), StrideReset::Impact},
          {"3 degree short-step gait", kSlope, slope_point(false), StrideReset::Impact}};
}

TEST(CompassPortEquivalence, OneStrideIsBitwiseTheOldStrideMap) {
  for (const MapCase& c : map_cases()) {
    SCOPED_TRACE(std::string(c.what) + ", " + name_of(c.pre));
    const CompassSystem sys = testing::passive_compass(c.P, reset_of(c.pre));
    const StrideResult<double> a = stride_map(c.P, c.z, c.pre, MapOptions{});
    const SectionResult<double, 4> b = testing::canonical_stride(sys, c.z);
    ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
    EXPECT_TRUE(same_bits(a.z, b.x)) << bits_text(a.z) << " vs " << bits_text(b.x);
    EXPECT_TRUE(same_bits(a.period, b.period))
        << bits_text(a.period) << " vs " << bits_text(b.period);
    EXPECT_EQ(a.steps, b.steps);
    // On Jets: every derivative part.
    State4<J4> zj;
    for (int i = 0; i < 4; ++i) zj[i] = J4(c.z[i], i);
    const StrideResult<J4> aj = stride_map(c.P, zj, c.pre, MapOptions{});
    const SectionResult<J4, 4> bj = testing::canonical_stride(sys, zj);
    ASSERT_TRUE(aj.ok() && bj.ok());
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(same_bits(aj.z[i].a, bj.x[i].a)) << i;
      for (int j = 0; j < 4; ++j)
        EXPECT_TRUE(same_bits(aj.z[i].v[j], bj.x[i].v[j]))
            << "d" << i << "/d" << j << ": " << bits_text(aj.z[i].v[j]) << " vs "
            << bits_text(bj.x[i].v[j]);
    }
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(same_bits(aj.period.v[j], bj.period.v[j])) << j;
  }
}

TEST(CompassPortEquivalence, TwoStridesAgreeWithTheOldStrideMap) {
  // Not bitwise: the old map went back to canonical coordinates between strides and restarted
  // its clock at 0; the generic map keeps x and the absolute time. Bounded by a few roundings.
  for (const MapCase& c : map_cases()) {
    if (c.pre == StrideReset::None) continue;
    SCOPED_TRACE(std::string(c.what) + ", " + name_of(c.pre));
    const CompassSystem sys = testing::passive_compass(c.P, reset_of(c.pre));
    const StrideResult<double> a = stride_map(c.P, c.z, c.pre, MapOptions{}, 2);
    const SectionResult<double, 4> b = testing::canonical_stride(sys, c.z, 2);
    ASSERT_TRUE(a.ok() && b.ok());
    double d = 0.0;
    for (int i = 0; i < 4; ++i) d = std::max(d, std::abs(a.z[i] - b.x[i]));
    std::printf("  %s, %s, two strides: max |old - new| = %.3g, periods %s\n", c.what,
                name_of(c.pre).c_str(), d, same_bits(a.period, b.period) ? "bitwise" : "differ");
    EXPECT_LE(d, 1e-12);
    EXPECT_NEAR(a.period, b.period, 1e-12);
  }
}

TEST(CompassPortEquivalence, StridePointsAreBitwiseTheOldOnes) {
  const State4<double> z = slope_point();
  const std::vector<State4<double>> a = stride_orbit_points(kSlope, z, StrideReset::Impact, {}, 4);
  const std::vector<State4<double>> b =
      testing::canonical_orbit_points(testing::passive_compass(kSlope, ResetKind::Impact), z, 4);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_bits(a[i], b[i])) << i;
}

void expect_same_summary(const ShootingSummary& a, const FixedPointSummary<4>& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_TRUE(same_bits(a.z, b.x)) << bits_text(a.z) << " vs " << bits_text(b.x);
  EXPECT_TRUE(same_bits(a.residual, b.residual))
      << bits_text(a.residual) << " vs " << bits_text(b.residual);
  EXPECT_TRUE(same_bits(a.period, b.period));
  EXPECT_EQ(a.jacobian_rank, b.jacobian_rank);
}

TEST(CompassPortEquivalence, SingleShootingIsBitwiseTheOldSolve) {
  {
    SCOPED_TRACE("symmetric fixed point, q1 = 0.5, p2 = -0.047015");
    const ShootingSummary a = symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70, ShootingOptions{});
    const FixedPointSummary<4> b = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70);
    ASSERT_TRUE(a.converged && b.converged());
    expect_same_summary(a, b);
  }
  {
    SCOPED_TRACE("budget of one iteration");
    ShootingOptions o;
    o.max_iterations = 1;
    const ShootingSummary a = symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70, o);
    const FixedPointSummary<4> b = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70, 1);
    expect_same_summary(a, b);
  }
  for (int k : {1, 2}) {
    SCOPED_TRACE("3 degree gait, all free, k = " + std::to_string(k));
    ShootingOptions o;
    o.reset = StrideReset::Impact;
    o.free = {true, true, true, true};
    o.strides = k;
    o.max_iterations = 50;
    State4<double> g = slope_point();
    g[0] += 0.01;
    g[2] += 0.2;
    const ShootingSummary a = solve_fixed_point(kSlope, g, o);
    const FixedPointSummary<4> b = testing::canonical_fixed_point(
        testing::passive_compass(kSlope, ResetKind::Impact), g, {}, k, 50);
    ASSERT_TRUE(a.converged && b.converged());
    if (k == 1) {
      expect_same_summary(a, b);
    } else {
      // k = 2: the maps differ in the last bits (TwoStridesAgreeWithTheOldStrideMap).
      double d = 0.0;
      for (int i = 0; i < 4; ++i) d = std::max(d, std::abs(a.z[i] - b.x[i]));
      std::printf("  single shooting of S^2: max |old - new| = %.3g\n", d);
      EXPECT_LE(d, 1e-10);
    }
  }
}

TEST(CompassPortEquivalence, MultipleShootingMatchesTheOldSolve) {
  // k = 2 on the period-2 gait at 4.6 degrees (Goswami's model); the old solver at k = 1 used
  // SPARSE_NORMAL_CHOLESKY, the generic one DENSE_QR, so k = 1 is bounded, not bitwise.
  CompassParams P{10.0, 5.0, 1.0, 0.5, 9.81, 4.6 * std::numbers::pi / 180.0};
  State4<double> z{0.39, -0.23, 24.0, -0.77};
  for (int i = 0; i < 300; ++i) z = stride_map(P, z, StrideReset::Impact, MapOptions{}).z;
  for (int k : {1, 2}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    MultipleShootingOptions mo;
    mo.k = k;
    const std::vector<State4<double>> g =
        stride_orbit_points(P, z, StrideReset::Impact, MapOptions{}, k);
    const MultipleShootingSummary a = solve_periodic_orbit(P, g, mo);
    FixedPointOptions o;
    o.k = k;
    const MultipleShootingResult<4> b = return_map_orbit(
        testing::passive_compass(P, ResetKind::Impact), g, 0, o, CompassCanonicalChart{});
    ASSERT_TRUE(a.converged && b.converged());
    EXPECT_EQ(a.jacobian_rank, b.jacobian_rank);
    bool bitwise = a.iterations == b.iterations;
    double d = 0.0;
    for (int i = 0; i < k; ++i) {
      bitwise = bitwise && same_bits(a.z[i], b.x[i]);
      for (int n = 0; n < 4; ++n) d = std::max(d, std::abs(a.z[i][n] - b.x[i][n]));
    }
    std::printf(
        "  multiple shooting k = %d: %s (%s vs %s), iterations %d vs %d, max |old - new| "
        "= %.3g\n",
        k, bitwise ? "bitwise" : "not bitwise", a.linear_solver.c_str(), b.linear_solver.c_str(),
        a.iterations, b.iterations, d);
    if (a.linear_solver == b.linear_solver) {
      EXPECT_TRUE(bitwise);
      for (int i = 0; i < k; ++i)
        EXPECT_EQ((a.jacobians[i] - b.jacobians[i]).cwiseAbs().maxCoeff(), 0.0) << i;
    }
    EXPECT_LE(d, 1e-10);
  }
}

void expect_same_floquet(const FloquetResult& a, const FloquetResult& b) {
  ASSERT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.multipliers.size(), b.multipliers.size());
  for (std::size_t i = 0; i < a.multipliers.size(); ++i) {
    EXPECT_TRUE(same_bits(a.multipliers[i].real(), b.multipliers[i].real()) &&
                same_bits(a.multipliers[i].imag(), b.multipliers[i].imag()))
        << i << ": " << a.multipliers[i] << " vs " << b.multipliers[i];
  }
  EXPECT_EQ(Eigen::MatrixXd(a.jacobian - b.jacobian).cwiseAbs().maxCoeff(), 0.0)
      << a.jacobian << "\nvs\n"
      << b.jacobian;
  EXPECT_EQ(a.trivial_index, b.trivial_index);
  EXPECT_EQ(a.energy_index, b.energy_index);
  EXPECT_TRUE(same_bits(a.period, b.period));
  EXPECT_TRUE(same_bits(a.closure, b.closure));
  EXPECT_TRUE(same_bits(a.section_trivial, b.section_trivial));
  EXPECT_TRUE(same_bits(a.energy_trivial, b.energy_trivial));
  EXPECT_TRUE(same_bits(a.pair_defect, b.pair_defect));
  EXPECT_TRUE(same_bits(a.certificate, b.certificate));
  EXPECT_TRUE(same_bits(a.full_trivial, b.full_trivial));
  EXPECT_TRUE(same_bits(a.det_full, b.det_full) ||
              (std::isnan(a.det_full) && std::isnan(b.det_full)));
  EXPECT_EQ(a.classification, b.classification);
  EXPECT_EQ(a.conservative, b.conservative);
  EXPECT_EQ(a.status_text(), b.status_text());
  ASSERT_EQ(a.eigenvectors.size(), b.eigenvectors.size());
  if (a.ok) {
    EXPECT_EQ((a.eigenvectors - b.eigenvectors).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(CompassPortEquivalence, StrideFloquetIsBitwiseTheChartFloquet) {
  for (const MapCase& c : map_cases()) {
    if (c.pre == StrideReset::None || std::string(c.what) == "Fig. 3, p1 + 0.01") continue;
    const CompassSystem sys = testing::passive_compass(c.P, reset_of(c.pre));
    for (FloquetMethod m : {FloquetMethod::Saltation, FloquetMethod::Jet,
                            FloquetMethod::CentralDifference, FloquetMethod::Cvodes}) {
      SCOPED_TRACE(std::string(c.what) + ", " + to_string(m));
      FloquetOptions o;
      o.method = m;
      const FloquetResult a = stride_floquet(c.P, c.z, c.pre, 1, o);
      const FloquetResult b = return_map_floquet(sys, c.z, 0, 1, o, CompassCanonicalChart{});
      ASSERT_TRUE(a.ok && b.ok) << a.status_text() << " / " << b.status_text();
      if (m != FloquetMethod::Cvodes) {
        expect_same_floquet(a, b);
        continue;
      }
      // Cvodes: not bitwise. The old route integrated S from I after the reset and multiplied by
      // DR, D to_velocity and D to_canonical; the generic one integrates S from DR (for the heel
      // strike a different step sequence, S being in the error test) and returns D J_x D^-1.
      // Bounded by CVODES' accuracy (rtol = atol = 1e-12: J to about 1e-8).
      double dl = 0.0;
      for (std::size_t i = 0; i < a.multipliers.size(); ++i)
        dl = std::max(dl, std::abs(a.multipliers[i] - b.multipliers[i]));
      const double dj = Eigen::MatrixXd(a.jacobian - b.jacobian).cwiseAbs().maxCoeff();
      std::printf("  %s, cvodes: max |lambda_old - lambda_new| = %.3g, |J_old - J_new| = %.3g\n",
                  c.what, dl, dj);
      EXPECT_LE(dl, 1e-8);
      EXPECT_LE(dj, 1e-8 * std::max(1.0, a.jacobian.cwiseAbs().maxCoeff()));
      EXPECT_EQ(a.trivial_index, b.trivial_index);
      EXPECT_EQ(a.energy_index, b.energy_index);
      EXPECT_EQ(a.classification, b.classification);
      EXPECT_EQ(a.conservative, b.conservative);
      EXPECT_TRUE(same_bits(a.period, b.period));
      EXPECT_TRUE(same_bits(a.closure, b.closure));
    }
  }
}

TEST(CompassPortEquivalence, StrideFloquetFailuresAreTheChartFloquetFailures) {
  // The texts changed (one vocabulary: "section_<SectionStatus>"); the statuses correspond.
  const CompassSystem sys = testing::passive_compass(kFig3, ResetKind::Ideal);
  State4<double> z = fig3_point();
  z[2] += 0.01;
  const FloquetResult a = stride_floquet(kFig3, z, StrideReset::Mirror, 1, FloquetOptions{});
  const FloquetResult b =
      return_map_floquet(sys, z, 0, 1, FloquetOptions{}, CompassCanonicalChart{});
  EXPECT_EQ(a.status, FloquetStatus::NotClosed);
  EXPECT_EQ(b.status, FloquetStatus::NotClosed);
  EXPECT_TRUE(same_bits(a.closure, b.closure));
  const State4<double> fall{1.6, -1.6, 4.0, 0.5};
  const FloquetResult af = stride_floquet(kFig3, fall, StrideReset::Mirror, 1, FloquetOptions{});
  const FloquetResult bf =
      return_map_floquet(sys, fall, 0, 1, FloquetOptions{}, CompassCanonicalChart{});
  EXPECT_EQ(af.status_text(), "stride_fell");
  EXPECT_EQ(bf.status_text(), "section_terminal");
}

TEST(CompassPortEquivalence, SystemFloquetIsBitwiseTheGenericFloquet) {
  // The old CompassSystem overload against the one generic function, closed loop and passive.
  CompassSystemConfig swc;
  swc.controller = ControllerKind::SwcExact;
  swc.reset = ResetKind::Ideal;
  swc.qbar = 0.3;
  const State4<double> xs{0.3, -0.3, 2.5, -2.5};
  const CompassSystem passive = testing::passive_compass(kFig3, ResetKind::Ideal);
  const State4<double> xp = compass::to_velocity(kFig3, fig3_point());
  for (FloquetMethod m : {FloquetMethod::Saltation, FloquetMethod::Jet,
                          FloquetMethod::CentralDifference, FloquetMethod::Cvodes}) {
    SCOPED_TRACE(to_string(m));
    FloquetOptions o;
    o.method = m;
    expect_same_floquet(system_floquet(CompassSystem(swc), xs, 0, 1, o),
                        return_map_floquet(CompassSystem(swc), xs, 0, 1, o));
    expect_same_floquet(system_floquet(passive, xp, 0, 1, o),
                        return_map_floquet(passive, xp, 0, 1, o));
  }
}

TEST(CompassPortEquivalence, StrideCvodesJacobianMatchesTheGenericRoute) {
  for (const MapCase& c : map_cases()) {
    for (int k : {1, 2}) {
      if (c.pre == StrideReset::None && k == 2) continue;
      SCOPED_TRACE(std::string(c.what) + ", " + name_of(c.pre) + ", k = " + std::to_string(k));
      const CompassSystem sys = testing::passive_compass(c.P, reset_of(c.pre));
      const SensitivityResult a = stride_jacobian_cvodes(c.P, c.z, c.pre, k, {});
      const CompassCanonicalChart chart;
      const State4<double> x = chart.to_state(sys, c.z);
      const auto b = section_jacobian_cvodes(sys, x, 0, k, SensitivityOptions{});
      ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
      // The chain rule of the chart: dS/dz = D to_canonical(P(x)) dP/dx D to_velocity(z).
      const auto D = [&](const auto& f, const State4<double>& at) {
        State4<J4> v;
        for (int i = 0; i < 4; ++i) v[i] = J4(at[i], i);
        const State4<J4> y = f(v);
        Eigen::Matrix4d M;
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) M(i, j) = y[i].v[j];
        return M;
      };
      const Eigen::Matrix4d Jb = D([&](const auto& v) { return chart.to_chart(sys, v); }, b.x) *
                                 b.jacobian *
                                 D([&](const auto& v) { return chart.to_state(sys, v); }, c.z);
      const State4<double> zb = chart.to_chart(sys, b.x);
      const double dj = (a.jacobian - Jb).cwiseAbs().maxCoeff();
      double dz = 0.0;
      for (int i = 0; i < 4; ++i) dz = std::max(dz, std::abs(a.z[i] - zb[i]));
      std::printf(
          "  %s, %s, k = %d: |J_old - J_new| = %.3g, |z_old - z_new| = %.3g, steps %ld vs "
          "%ld\n",
          c.what, name_of(c.pre).c_str(), k, dj, dz, a.steps, b.steps);
      // Bitwise only where S0 = DR and S0 = I give the same CVODES steps (the mirror, k = 1:
      // DR = diag(-1, -1, 1, 1)); else bounded by CVODES' accuracy.
      if (k == 1 && c.pre != StrideReset::Impact) {
        EXPECT_TRUE(same_bits(a.z, zb)) << bits_text(a.z) << " vs " << bits_text(zb);
        EXPECT_EQ(dj, 0.0);
      }
      EXPECT_LE(dj, 1e-9 * std::max(1.0, a.jacobian.cwiseAbs().maxCoeff()));
      EXPECT_LE(dz, 1e-9);
    }
  }
}

}  // namespace
}  // namespace swc::orbits
