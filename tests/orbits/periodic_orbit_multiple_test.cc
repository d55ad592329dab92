// Multiple shooting of the return map of any hybrid system (orbits/periodic_orbit_multiple.h):
// the rimless wheel's map omega -> sqrt(c^2 omega^2 + K) is increasing, so it has no orbit of
// period > 1; three segments started apart must all land on omega* = sqrt(K) / sin(2 alpha), with
// per-segment Jacobians carrying the multiplier c^2 = cos^2(2 alpha). k = 1 agrees with single
// shooting; failures are reported with their status.
#include "swc/orbits/periodic_orbit_multiple.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swc/models/rimless_wheel.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once

namespace swc::orbits {
namespace {

TEST(PeriodicOrbitMultiple, RimlessWheelThreeSegmentsLandOnTheClosedForm) {
  const RimlessWheel w{RimlessWheelParams{}};
  const auto xs = w.fixed_point();
  FixedPointOptions o;
  o.k = 3;
  const std::vector<std::array<double, 2>> guess{
      {xs[0], 0.9 * xs[1]}, {xs[0], 1.1 * xs[1]}, {xs[0], 1.2 * xs[1]}};
  const MultipleShootingResult<2> s = return_map_orbit(w, guess, 0, o);
  ASSERT_TRUE(s.converged()) << to_string(s.status) << ": " << s.message;
  std::printf("[rimless wheel, 3 segments] %s, %d iterations, residual %.2g\n",
              s.linear_solver.c_str(), s.iterations, s.residual);
  EXPECT_LE(s.residual, 1e-10);
  EXPECT_EQ(s.unknowns, 6);
  EXPECT_EQ(s.jacobian_rank, 6);
  ASSERT_EQ(s.jacobians.size(), 3u);
  double prod = 1.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.x[i][1], xs[1], 1e-10);
    EXPECT_NEAR(s.x[i][0], xs[0], 1e-12);
    EXPECT_NEAR(s.jacobians[i](1, 1), w.multiplier(), 1e-10);
    prod *= s.jacobians[i](1, 1);
  }
  EXPECT_NEAR(prod, std::pow(w.multiplier(), 3), 1e-10);
  EXPECT_NEAR(s.period, s.periods[0] + s.periods[1] + s.periods[2], 1e-15);
}

TEST(PeriodicOrbitMultiple, OneSegmentAgreesWithSingleShooting) {
  const RimlessWheel w{RimlessWheelParams{}};
  const std::array<double, 2> g{w.fixed_point()[0], 1.3 * w.fixed_point()[1]};
  const MultipleShootingResult<2> m = return_map_orbit(w, {g}, 0, {});
  const FixedPointSummary<2> s = return_map_fixed_point(w, g, 0, {});
  ASSERT_TRUE(m.converged() && s.converged());
  EXPECT_NEAR(m.x[0][1], s.x[1], 1e-12);
  EXPECT_EQ(m.linear_solver, "DENSE_QR");
  EXPECT_EQ(m.jacobian_rank, s.jacobian_rank);
}

TEST(PeriodicOrbitMultiple, FailuresAndBadInputAreReported) {
  const RimlessWheel w{RimlessWheelParams{}};
  const auto xs = w.fixed_point();
  FixedPointOptions o;
  o.k = 2;
  const MultipleShootingResult<2> s = return_map_orbit(w, {xs, {xs[0], 0.1}}, 0, o);
  EXPECT_EQ(s.status, FixedPointStatus::MapFailureAtStart);
  EXPECT_EQ(s.map_status, SectionStatus::Terminal);
  EXPECT_NE(s.message.find("segment 1"), std::string::npos) << s.message;
  EXPECT_THROW(return_map_orbit(w, {xs}, 0, o), InvalidArgument);  // one guess for k = 2
  o.k = 65;
  EXPECT_THROW(return_map_orbit(w, std::vector<std::array<double, 2>>(65, xs), 0, o),
               InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
