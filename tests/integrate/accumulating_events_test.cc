// Accumulating leg exchanges near L+ (Theorem 3.2): after every reset the other exchange guard
// sits on its surface and the state departs from it for an ever shorter excursion. Such a return
// must be seen even when the excursion lies inside the first sample interval of a step; a missed
// one lets the state run through the exchange surface and fall (an earlier bug).
#include <gtest/gtest.h>

#include <cmath>

#include "swc/hybrid/compass_system.h"
#include "swc/integrate/integrate.h"
#include "swc/models/compass.h"

namespace swc {
namespace {

CompassSystemConfig Fig5Exact() {
  CompassSystemConfig c;
  c.model = {5.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcExact;
  c.reset = ResetKind::Impact;
  c.qbar = 0.2;
  return c;
}

void CheckStopsAtLimitSet(Backend backend) {
  const CompassSystem sys(Fig5Exact());
  const State4<double> x0 = compass::to_velocity(sys.model(), State4<double>{0.2, -0.2, 1.2, -0.2});
  IntegratorOptions opt;
  opt.backend = backend;
  opt.t_end = 20.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.accumulation_events = 0;  // rule 4 alone, deep into the accumulation (rule 5:
                                // zeno_accumulation_test.cc)
  const auto r = integrate(sys, 0.0, x0, opt);
  ASSERT_EQ(r.termination, Termination::Zeno) << to_string(backend) << ": " << r.message;
  double max_q1 = 0.0;
  for (const auto& x : r.x) max_q1 = std::max(max_q1, std::abs(x[0]));
  EXPECT_LE(max_q1, 0.2 + 1e-9) << "the state crossed the exchange surface |q1| = qbar";
  // L+ = (+-qbar, -+qbar, 0, 0): H_c -> (m1 + 2 m2) g L cos(qbar).
  const double hc_lplus = sys.model().Gc() * std::cos(0.2);
  EXPECT_NEAR(compass::controlled_energy(sys.model(), r.x_final), hc_lplus, 1e-6);
  EXPECT_NEAR(std::abs(r.x_final[0]), 0.2, 1e-9);
  EXPECT_NEAR(r.x_final[0] + r.x_final[1], 0.0, 1e-9);
  EXPECT_LT(std::abs(r.x_final[2]), 1e-3);
}

TEST(AccumulatingEvents, ExactSwcWithImpactsStopsAtLPlusWithDop853) {
  CheckStopsAtLimitSet(Backend::Dop853);
}

TEST(AccumulatingEvents, ExactSwcWithImpactsStopsAtLPlusWithCvodes) {
  CheckStopsAtLimitSet(Backend::Cvodes);
}

}  // namespace
}  // namespace swc
