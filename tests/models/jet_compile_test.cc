// The physics is written once for every scalar type: instantiate it on double and ceres::Jet.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "swc/hybrid/compass_system.h"
#include "swc/models/reduced_swc.h"

namespace swc {
namespace {

using Jet4 = ceres::Jet<double, 4>;

TEST(ScalarTypes, CompassSystemInstantiatesOnDoubleAndJet) {
  CompassSystemConfig c;
  c.controller = ControllerKind::SwcExact;
  const CompassSystem sys(c);
  const State4<double> x{-0.2, 0.2, 1.0, -1.0};
  State4<Jet4> xj;
  for (int i = 0; i < 4; ++i) xj[i] = Jet4(x[i], i);
  const auto fd = sys.rhs(0.0, x);
  const auto fj = sys.rhs(Jet4(0.0), xj);
  const auto gd = sys.guards(0.0, x);
  const auto gj = sys.guards(Jet4(0.0), xj);
  const auto rd = sys.reset(0, 0.0, x);
  const auto rj = sys.reset(0, Jet4(0.0), xj);
  // The value parts agree to rounding: sin/cos are the same kernel (core/math.h), but ceres
  // divides a Jet by multiplying with the reciprocal, a few ulps from double's division.
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(fd[i], fj[i].a, 1e-14 * std::max(1.0, std::abs(fd[i])));
    EXPECT_NEAR(rd[i], rj[i].a, 1e-14 * std::max(1.0, std::abs(rd[i])));
  }
  for (int i = 0; i < CompassSystem::kMaxGuards; ++i) EXPECT_DOUBLE_EQ(gd[i], gj[i].a);
  const reduced::ReducedParams R = reduced::ReducedParams::from(c.model);
  const auto fr = reduced::flow(R, std::array<Jet4, 2>{xj[0], xj[2]});
  EXPECT_DOUBLE_EQ(fr[0].a, x[2] / R.Mc);
}

}  // namespace
}  // namespace swc

#include "swc/integrate/event_rules.h"

namespace swc {
namespace {
TEST(EventRules, GuardRateIsDirectionalDerivative) {
  CompassSystemConfig c;
  c.controller = ControllerKind::SwcPd;
  const CompassSystem sys(c);
  const State4<double> x{0.3, -0.3, 1.5, -1.5};
  const auto r = events::guard_rates(sys, 0.0, x);
  EXPECT_DOUBLE_EQ(r[0], 1.5);   // d(q1 - qbar)/dt = qd1
  EXPECT_DOUBLE_EQ(r[1], -1.5);  // d(-q1 - qbar)/dt
  ASSERT_TRUE(events::fires_at_segment_start(sys, 0.0, x).has_value());
  EXPECT_EQ(*events::fires_at_segment_start(sys, 0.0, x), 0);
  const State4<double> inward{0.3, -0.3, -1.5, 1.5};
  EXPECT_FALSE(events::fires_at_segment_start(sys, 0.0, inward).has_value());
}
}  // namespace
}  // namespace swc
