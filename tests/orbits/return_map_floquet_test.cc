// Floquet multipliers of any differentiable hybrid system (return_map_floquet, orbits/floquet.h):
// the rimless wheel against its closed form by the three routes, and the CompassSystem overload
// system_floquet giving the same numbers as the generic template on a closed-loop SWC orbit.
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
    const HybridFloquetResult<2> f = return_map_floquet(w, w.fixed_point(), 0, 1, o);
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

TEST(ReturnMapFloquet, CompassOverloadGivesTheGenericNumbers) {
  CompassSystemConfig cfg;
  cfg.controller = ControllerKind::SwcExact;
  cfg.reset = ResetKind::Ideal;
  cfg.qbar = 0.3;
  const CompassSystem sys(cfg);
  const State4<double> x{0.3, -0.3, 2.5, -2.5};
  for (FloquetMethod m :
       {FloquetMethod::Saltation, FloquetMethod::Jet, FloquetMethod::CentralDifference}) {
    FloquetOptions o;
    o.method = m;
    const FloquetResult a = system_floquet(sys, x, 0, 1, o);
    const HybridFloquetResult<4> b = return_map_floquet(sys, x, 0, 1, o);
    ASSERT_TRUE(a.ok && b.ok);
    ASSERT_EQ(a.multipliers.size(), b.multipliers.size());
    for (std::size_t i = 0; i < a.multipliers.size(); ++i)
      EXPECT_EQ(a.multipliers[i], b.multipliers[i]) << to_string(m) << " " << i;
    EXPECT_EQ(a.period, b.period);
    EXPECT_EQ(a.trivial_index, b.trivial_index);
    EXPECT_EQ((a.jacobian - b.jacobian).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(ReturnMapFloquet, CvodesIsTheFourthRouteForAnySystem) {
  // The rimless wheel: CVODES forward sensitivities of the return map against cos^2(2 alpha).
  const RimlessWheel w{RimlessWheelParams{}};
  FloquetOptions o;
  o.method = FloquetMethod::Cvodes;
  const HybridFloquetResult<2> f = return_map_floquet(w, w.fixed_point(), 0, 1, o);
  ASSERT_TRUE(f.ok) << f.status_text() << ": " << f.message;
  EXPECT_EQ(f.method, FloquetMethod::Cvodes);
  EXPECT_NEAR(std::abs(f.multipliers[0] - w.multiplier()), 0.0, 1e-9);
  EXPECT_LE(f.section_trivial, 1e-9);
  // The SWC closed loop (exact zeroing, ideal reset): CVODES against the saltation route, and
  // the CompassSystem overload takes the same route.
  CompassSystemConfig cfg;
  cfg.controller = ControllerKind::SwcExact;
  cfg.reset = ResetKind::Ideal;
  const CompassSystem sys(cfg);
  const State4<double> x{0.3, -0.3, 2.5, -2.5};
  FloquetOptions so;
  const HybridFloquetResult<4> ref = return_map_floquet(sys, x, 0, 1, so);
  const HybridFloquetResult<4> cv = return_map_floquet(sys, x, 0, 1, o);
  const FloquetResult cs = system_floquet(sys, x, 0, 1, o);
  ASSERT_TRUE(ref.ok && cv.ok && cs.ok) << cv.status_text() << " " << cv.message;
  ASSERT_EQ(ref.multipliers.size(), cv.multipliers.size());
  for (std::size_t i = 0; i < ref.multipliers.size(); ++i) {
    EXPECT_NEAR(std::abs(cv.multipliers[i] - ref.multipliers[i]), 0.0, 1e-8) << i;
    EXPECT_EQ(cs.multipliers[i], cv.multipliers[i]) << i;
  }
  EXPECT_EQ(to_string(FloquetMethod::Cvodes), std::string("cvodes"));
}

TEST(ReturnMapFloquet, FailuresAreReported) {
  const RimlessWheel w{RimlessWheelParams{}};
  auto x = w.fixed_point();
  x[1] *= 1.01;
  const HybridFloquetResult<2> f = return_map_floquet(w, x, 0, 1, FloquetOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_EQ(f.status, FloquetStatus::NotClosed);
  EXPECT_TRUE(f.multipliers.empty());
  EXPECT_THROW(return_map_floquet(w, x, 1, 1, FloquetOptions{}), InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
