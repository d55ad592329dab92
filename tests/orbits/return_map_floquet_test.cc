// Floquet multipliers of any differentiable hybrid system (return_map_floquet, orbits/floquet.h):
// the rimless wheel against its closed form by the saltation, Jet, central-difference and CVODES
// routes, CVODES against saltation on a closed-loop SWC orbit of the compass, and failures.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>

#include "swc/models/rimless_wheel.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once

namespace swc::orbits {
namespace {

TEST(ReturnMapFloquet, RimlessWheelThreeRoutesMatchClosedForm) {
  const RimlessWheel w{RimlessWheelParams{}};
  for (FloquetMethod m :
       {FloquetMethod::Saltation, FloquetMethod::Jet, FloquetMethod::CentralDifference}) {
    FloquetOptions o;
    o.method = m;
    const FloquetResult f = return_map_floquet(w, w.fixed_point(), 0, 1, o);
    ASSERT_TRUE(f.ok) << f.status_text() << ": " << f.message;
    ASSERT_EQ(f.multipliers.size(), 2u);
    EXPECT_EQ(f.trivial_index, 1);
    // Central differences: fourth order in fd_step = 1e-4 on a smooth map, ~1e-11 here.
    const double tol = m == FloquetMethod::CentralDifference ? 1e-9 : 1e-10;
    EXPECT_NEAR(std::abs(f.multipliers[0] - w.multiplier()), 0.0, tol) << to_string(m);
    EXPECT_LE(f.section_trivial, tol);
    EXPECT_EQ(f.classification, FloquetClass::Stable);
    EXPECT_NEAR(f.exponents[0].real(), std::log(w.multiplier()) / f.period, 1e-9);
    if (m == FloquetMethod::Saltation) {
      // Full-state monodromy: {1 (flow), c^2}, det = c^2 (rimless_wheel.h).
      EXPECT_NEAR(f.det_full, w.multiplier(), 1e-10);
      EXPECT_LE(f.full_trivial, 1e-10);
    }
  }
}

TEST(ReturnMapFloquet, CvodesIsTheFourthRouteForAnySystem) {
  // The rimless wheel: CVODES forward sensitivities of the return map against cos^2(2 alpha).
  const RimlessWheel w{RimlessWheelParams{}};
  FloquetOptions o;
  o.method = FloquetMethod::Cvodes;
  const FloquetResult f = return_map_floquet(w, w.fixed_point(), 0, 1, o);
  ASSERT_TRUE(f.ok) << f.status_text() << ": " << f.message;
  EXPECT_EQ(f.method, FloquetMethod::Cvodes);
  EXPECT_NEAR(std::abs(f.multipliers[0] - w.multiplier()), 0.0, 1e-9);
  EXPECT_LE(f.section_trivial, 1e-9);
  // The SWC closed loop (exact zeroing, ideal reset): CVODES against the saltation route.
  CompassSystemConfig cfg;
  cfg.controller = ControllerKind::SwcExact;
  cfg.reset = ResetKind::Ideal;
  const CompassSystem sys(cfg);
  const State4<double> x{0.3, -0.3, 2.5, -2.5};
  FloquetOptions so;
  const FloquetResult ref = return_map_floquet(sys, x, 0, 1, so);
  const FloquetResult cv = return_map_floquet(sys, x, 0, 1, o);
  ASSERT_TRUE(ref.ok && cv.ok) << cv.status_text() << " " << cv.message;
  ASSERT_EQ(ref.multipliers.size(), cv.multipliers.size());
  for (std::size_t i = 0; i < ref.multipliers.size(); ++i) {
    EXPECT_NEAR(std::abs(cv.multipliers[i] - ref.multipliers[i]), 0.0, 1e-8) << i;
  }
  EXPECT_EQ(to_string(FloquetMethod::Cvodes), std::string("cvodes"));
}

TEST(ReturnMapFloquet, FailuresAreReported) {
  const RimlessWheel w{RimlessWheelParams{}};
  auto x = w.fixed_point();
  x[1] *= 1.01;
  const FloquetResult f = return_map_floquet(w, x, 0, 1, FloquetOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_EQ(f.status, FloquetStatus::NotClosed);
  EXPECT_TRUE(f.multipliers.empty());
  EXPECT_THROW(return_map_floquet(w, x, 1, 1, FloquetOptions{}), InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
