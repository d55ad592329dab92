// Single shooting for Fix(F∘R) on the generic tools (orbits::symmetric_fixed_point and
// return_map_fixed_point in the compass's canonical chart, tests/common/compass_orbits.h):
// residuals of converged points, rank of the fixed-point Jacobian, agreement with the Fix(R)
// route, and non-convergent cases reported with a status.
#include <gtest/gtest.h>

#include <cmath>

#include "common/compass_orbits.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::orbits {
namespace {

const CompassParams kFig3{};  // m1 2, m2 1.2, L 0.4, b 0.2, g 9.81, level ground
const CompassSystem kMirror = testing::passive_compass(kFig3, ResetKind::Ideal);  // S = F∘R

double dist(const State4<double>& a, const State4<double>& b) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s);
}

TEST(Shooting, ConvergedSymmetricPointHasTinyResidualAndRankOne) {
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(s.converged()) << to_string(s.status) << ": " << s.message;
  EXPECT_EQ(s.status, FixedPointStatus::Converged);
  EXPECT_LE(s.residual, 1e-10);
  EXPECT_NEAR(s.x[0], 0.5, 0.0);
  EXPECT_NEAR(s.x[1], -0.5, 0.0);
  EXPECT_NEAR(s.x[3], -0.047015, 0.0);
  EXPECT_GT(s.period, 0.0);
  EXPECT_EQ(s.unknowns, 1);
  EXPECT_EQ(s.jacobian_rank, 1);
  EXPECT_GE(s.iterations, 1);
  // Independent check of the residual with the stride map.
  const SectionResult<double, 4> r = testing::canonical_stride(kMirror, s.x);
  ASSERT_TRUE(r.ok());
  EXPECT_LE(dist(r.x, s.x), 1e-10);
}

TEST(Shooting, FamilyIsOneDimensionalForFixedQ1) {
  // With p1 and p2 both free the residual's Jacobian has rank 1 at a fixed point: the solutions
  // for fixed q1* form a curve, so one family parameter must be fixed.
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 0.5, 0.1, 1.62);
  ASSERT_TRUE(s.converged()) << to_string(s.status);
  const FixedPointSummary<4> both = testing::canonical_fixed_point(kMirror, s.x, {0, 1});
  EXPECT_TRUE(both.converged()) << to_string(both.status);
  EXPECT_EQ(both.jacobian_rank, 1);
}

TEST(Shooting, AgreesWithTheFixRRoute) {
  const MapOptions so;
  for (const auto& qd :
       {std::array<double, 2>{0.75, -5.5}, {-1.0, -12.0}, {2.0, -3.0}, {0.3, -1.5}}) {
    const State4<double> w = compass::to_canonical(kFig3, State4<double>{0.0, 0.0, qd[0], qd[1]});
    const SurfacePoint f = fixr_point(kFig3, {w[2], w[3]}, so, 1e-10);
    ASSERT_TRUE(f.converged) << f.status_text();
    EXPECT_LE(f.residual, 1e-10);
    const FixedPointSummary<4> s =
        testing::symmetric_fixed_point(kFig3, f.z[0], f.z[3], f.z[2] + 0.01);
    ASSERT_TRUE(s.converged()) << to_string(s.status);
    EXPECT_LE(dist(s.x, f.z), 1e-8) << "q1* = " << f.z[0];
    EXPECT_NEAR(s.period, f.period, 1e-8);
  }
}

TEST(Shooting, BatchedFixRRouteMatchesScalar) {
  std::vector<std::array<double, 2>> p;
  for (const auto& qd :
       {std::array<double, 2>{0.75, -5.5}, {1.75, -4.5}, {5.0, 1.0}, {9.0, -30.0}}) {
    const State4<double> w = compass::to_canonical(kFig3, State4<double>{0.0, 0.0, qd[0], qd[1]});
    p.push_back({w[2], w[3]});
  }
  const auto pts = fixr_points(kFig3, p, MapOptions{}, 1e-10, 1);
  ASSERT_EQ(pts.size(), 4u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(pts[i].converged) << pts[i].status_text();
    const SurfacePoint f = fixr_point(kFig3, p[i], MapOptions{}, 1e-10);
    EXPECT_LE(dist(pts[i].z, f.z), 1e-9);
  }
  EXPECT_EQ(pts[2].status, SurfaceStatus::FixRStartRising);  // qd1 + qd2 > 0: kept, flagged
  EXPECT_FALSE(pts[3].converged);                            // falls: kept, flagged
  EXPECT_EQ(pts[3].method, "fixR");
}

TEST(Shooting, IterationBudgetOfOneIsReportedNotDropped) {
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70, 1);
  EXPECT_FALSE(s.converged());
  EXPECT_EQ(s.status, FixedPointStatus::NoConvergence);
  EXPECT_EQ(s.termination, "NO_CONVERGENCE");
  EXPECT_GT(s.residual, 1e-10);
  EXPECT_TRUE(std::isfinite(s.residual));
}

TEST(Shooting, Q1OutsideTheSurfaceIsReported) {
  // q1* = 1.6 > pi/2: after R the hip is already below the ground, the fall guard ends the map.
  const FixedPointSummary<4> s = testing::symmetric_fixed_point(kFig3, 1.6, 0.5, 4.0);
  EXPECT_FALSE(s.converged());
  EXPECT_EQ(s.status, FixedPointStatus::MapFailureAtStart);
  EXPECT_EQ(s.map_status, SectionStatus::Terminal) << to_string(s.map_status);
  EXPECT_EQ(s.termination, "NOT_STARTED");
  EXPECT_NE(s.message.find("fall"), std::string::npos) << s.message;
}

TEST(Shooting, RejectsBadOptions) {
  // No unknown left.
  EXPECT_THROW(testing::canonical_fixed_point(kMirror, {0.5, -0.5, 1.7, 0.0}, {0, 1, 2, 3}),
               std::invalid_argument);
  FixedPointOptions o = SurfaceOptions::default_shooting();
  o.residual_tol = 0.0;
  EXPECT_THROW(symmetric_fixed_point(kFig3, 0.5, 0.0, 1.7, o), std::invalid_argument);
  EXPECT_THROW(testing::symmetric_fixed_point(kFig3, std::nan(""), 0.0, 1.7),
               std::invalid_argument);
}

TEST(SymmetricSurface, SmallGridConvergesAndRoutesAgree) {
  SurfaceOptions o;
  o.scan_n1 = 41;
  o.scan_n2 = 81;
  o.n_q1 = 4;
  o.n_family = 5;
  o.n_cross_checks = 6;
  const SurfaceResult r = symmetric_surface(kFig3, o);
  ASSERT_EQ(r.grid.size(), 20u);  // every grid point keeps its row
  EXPECT_GT(r.scan_valid, 10);
  EXPECT_GE(r.grid_converged, 10);
  for (const SurfacePoint& p : r.grid) {
    EXPECT_EQ(p.method, "shooting");
    EXPECT_EQ(p.converged, p.status == SurfaceStatus::Converged) << p.status_text();
    if (!p.converged) continue;
    EXPECT_LE(p.residual, 1e-10);
    EXPECT_NEAR(p.z[1], -p.z[0], 1e-15);
    EXPECT_EQ(p.jacobian_rank, 1);
  }
  EXPECT_GT(r.cross_converged, 3);
  EXPECT_LE(r.max_route_difference, 1e-8);
  EXPECT_LE(r.max_residual, 1e-10);
}

TEST(SymmetricSurface, RejectsSlopeAndBadOptions) {
  CompassParams P;
  P.slope = 0.05;
  EXPECT_THROW(symmetric_surface(P, SurfaceOptions{}), std::invalid_argument);
  SurfaceOptions o;
  o.n_family = 0;
  EXPECT_THROW(symmetric_surface(kFig3, o), std::invalid_argument);
}

}  // namespace
}  // namespace swc::orbits
