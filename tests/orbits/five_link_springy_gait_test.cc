// A passive springy gait of the five-link robot (hybrid/five_link_system.h): the compass-reduction
// robot (docs/five-link-model.md §7) with leg springs k_l = 1e4 N/m on a 0.05 rad slope has a
// periodic gait of its stride map, found by return_map_fixed_point from a guess rounded to 6
// digits. The search that found it from the rigid-leg gait (37 iterations; other stiffnesses)
// takes minutes: DISABLED_SearchFromTheRigidLegGait below, run with
//   build/bin/swc_tests --gtest_filter='FiveLinkSpringyGait.*' --gtest_also_run_disabled_tests
// (docs/five-link-orbits.md §4). Unstable: a complex pair outside the unit circle.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <optional>
#include <vector>

#include "swc/hybrid/five_link_rigid_leg_system.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/section_map.h"

namespace swc {
namespace {

FiveLinkParams springy_reduction(double k_l) {
  FiveLinkParams P;  // the compass of data/models/compass_slope.json, with springs, at 0.05 rad
  P.m_u = 0.0;
  P.I_u = 0.0;
  P.I_l = 0.0;
  P.c = 0.0;
  P.m_t = 0.0;
  P.I_t = 0.1;
  P.m_h = 10.0;
  P.m_l = 5.0;
  P.d_l = 0.5;
  P.r0 = 1.0;
  P.slope = 0.05;
  P.k_l = k_l;
  return P;
}

TEST(FiveLinkSpringyGait, StiffSpringsHaveAnUnstablePassiveGait) {
  const auto t0 = std::chrono::steady_clock::now();
  const FiveLinkSystem sys(springy_reduction(1e4));
  // The guess, on the heel-strike guard before the reset (q5 = 0 and qd5 = 0: the torso at rest).
  const std::array<double, 10> guess{0.331622, -0.228590, 1.000698, 0.999825, 0.0,
                                     1.497729, 1.901373,  0.072599, 0.054964, 0.0};
  orbits::FixedPointOptions o;
  o.fixed = {4};  // q5: a free rotor, every angle gives the same gait
  const auto fp = orbits::return_map_fixed_point(sys, guess, 0, o);
  ASSERT_TRUE(fp.converged()) << to_string(fp.status) << ": " << fp.message;
  EXPECT_LE(fp.residual, 1e-10);
  EXPECT_EQ(fp.jacobian_rank, 9);
  // A walking gait: a heel strike with the foot ahead, the legs near r0.
  EXPECT_TRUE(sys.admissible(0, 0.0, fp.x));
  EXPECT_GT(fp.period, 0.5);
  // Multipliers by two routes: the saltation products, and eig of the fixed point's own DP
  // (a Jet run of the map).
  const auto fs = orbits::return_map_floquet(sys, fp.x, 0, 1, orbits::FloquetOptions{});
  ASSERT_TRUE(fs.ok) << fs.status_text() << " " << fs.message;
  ASSERT_EQ(fs.multipliers.size(), 10u);
  const auto jet = orbits::sorted_eigenvalues(fp.jacobian);
  double route = 0.0;
  for (int i = 0; i < 10; ++i) route = std::max(route, std::abs(fs.multipliers[i] - jet[i]));
  EXPECT_LE(route, 1e-6);  // the defective 1 of the torso limits the agreement (sqrt(eps))
  double route_pair = std::abs(fs.multipliers[0] - jet[0]);
  EXPECT_LE(route_pair, 1e-9);
  // Structure: J has rank 8 — after every impact qd3 = qd4 = 0, so the reset forgets the two
  // pre-impact velocity directions the locking impulses absorb — and the multiplier 0 three times
  // (those two and the guard's trivial 0: a zero eigenvalue of algebraic multiplicity 3,
  // geometric 2); the torso's defective pair at 1; one complex pair outside the unit circle.
  const Eigen::JacobiSVD<Eigen::Matrix<double, 10, 10>> svd(fs.jacobian);
  const auto& sv = svd.singularValues();
  EXPECT_GT(sv[7], 1e-6 * sv[0]);
  EXPECT_LT(sv[8], 1e-10 * sv[0]);
  int zeros = 0, ones = 0;
  for (const auto& l : fs.multipliers) {
    zeros += std::abs(l) < 1e-9;
    ones += std::abs(l - 1.0) < 1e-6;
  }
  EXPECT_EQ(zeros, 3);
  EXPECT_EQ(ones, 2);
  EXPECT_GT(std::abs(fs.multipliers[0]), 1.5);
  EXPECT_GT(std::abs(fs.multipliers[0].imag()), 0.1);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "springy five-link gait (k_l = 1e4, slope 0.05): T = %.9f s, |P(x) - x| = %.1e, %d "
      "iterations; x- = (",
      fp.period, fp.residual, fp.iterations);
  for (int i = 0; i < 10; ++i) std::printf("%s%.9f", i ? ", " : "", fp.x[i]);
  std::printf(")\n  multipliers (saltation):");
  for (const auto& l : fs.multipliers) std::printf(" %.9f%+.9fi", l.real(), l.imag());
  std::printf(
      "\n  singular values of J: %.2e ... s8 %.2e, s9 %.2e; max |saltation - jet| = %.1e "
      "(the leading pair %.1e); %.2f s\n",
      sv[0], sv[7], sv[8], route, route_pair, dt);
}

/// The search: from the rigid-leg gait of the same robot (hybrid/five_link_rigid_leg_system.h)
/// with the stance leg compressed and the swing leg stretched by their static loads, one stride,
/// then return_map_fixed_point, for four stiffnesses. Minutes; prints what happens.
TEST(FiveLinkSpringyGait, DISABLED_SearchFromTheRigidLegGait) {
  const FiveLinkRigidLegSystem rigid(springy_reduction(1e4));
  const std::array<double, 6> guess{-0.2, 0.3, 0.0, 1.0, 0.3, 0.0};
  const auto pre =
      orbits::flow_to_event(rigid, 0.0, guess, std::optional<int>(0), orbits::MapOptions{});
  ASSERT_TRUE(pre.ok()) << pre.message;
  orbits::FixedPointOptions ro;
  ro.fixed = {2};
  const auto rg = orbits::return_map_fixed_point(rigid, pre.x, 0, ro);
  ASSERT_TRUE(rg.converged()) << rg.message;
  std::printf("rigid-leg gait, slope 0.05: T %.6f s, x- = (%.6f, %.6f, %.6f, %.6f)\n", rg.period,
              rg.x[0], rg.x[1], rg.x[3], rg.x[4]);
  for (double k : {2e3, 1e4, 1e5, 1e6}) {
    const FiveLinkParams P = springy_reduction(k);
    const FiveLinkSystem sys(P);
    const double comp = (P.m_h + P.m_l) * P.g / k, ext = P.m_l * P.g / k;
    const std::array<double, 10> xm{rg.x[0], rg.x[1], P.r0 - comp, P.r0 + ext, 0.0,
                                    rg.x[3], rg.x[4], 0.0,         0.0,        0.0};
    const auto s1 = orbits::section_map(sys, xm, 0, 1, orbits::MapOptions{});
    std::printf("k_l %g: one stride from the rigid gait: %s, T %.4f %s\n", k,
                orbits::to_string(s1.status), s1.period, s1.message.c_str());
    if (!s1.ok()) continue;
    orbits::FixedPointOptions o;
    o.fixed = {4};
    o.max_iterations = 100;
    const auto s = orbits::return_map_fixed_point(sys, s1.x, 0, o);
    std::printf("  return_map_fixed_point: %s, |P(x) - x| = %.3g, T %.6f, %d iterations\n  x = (",
                to_string(s.status), s.residual, s.period, s.iterations);
    for (int i = 0; i < 10; ++i) std::printf("%s%.6f", i ? ", " : "", s.x[i]);
    std::printf(")\n");
    if (!s.converged()) continue;
    const auto f = orbits::return_map_floquet(sys, s.x, 0, 1, orbits::FloquetOptions{});
    std::printf("  multipliers (%s):", f.status_text().c_str());
    for (const auto& l : f.multipliers) std::printf(" %.6f%+.6fi", l.real(), l.imag());
    std::printf("\n");
  }
}

}  // namespace
}  // namespace swc
