// The saltation route takes the state flow's events (orbits/monodromy.h, "Events are the state
// flow's"): at an orbit whose event decision turns on rounding, the variational lane (whose steps
// differ from the state's: its error control includes Phi) must still linearise the orbit of the
// section map, and say so when it cannot.
//
// The orbit: the symmetric orbit of the passive compass (Fig. 3 parameters, mirror reset) at
// q1* = 0.0159, p2* = 0.4757 of `swc fix-surface` (T = 2.17 s, the swing leg passing the stance leg
// three times). It crosses Fix(R) = {q = 0} at T/2 with the touchdown guard q1 + q2 rising, i.e.
// exactly on the boundary of its admissibility q1 - q2 > 0 (swing foot ahead), so whether the
// touchdown fires at T/2 is decided by rounding. The state flow skips it; the variational lane
// took it, linearised the half stride (period 1.09 s) and reported section multipliers 2.93,
// 1.017, -0.339 with status "ok", where the Jet route gives -1, 1, 1; so did CVODES.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <optional>

#include "common/compass_orbits.h"
#include "swc/hybrid/compass_charts.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/monodromy.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {
namespace {

const CompassParams kFig3{};  // m1 2, m2 1.2, L 0.4, b 0.2, g 9.81, level ground
// The fix-surface row (data/models/fig3.json, q1* column 0, p2* = 0.4757): z* = (q1, q2, p1, p2).
const State4<double> kFastSwing{0.015901819760011329, -0.015901819760011329, -0.2614735209194563,
                                0.47572355984625597};

/// Prints the events, the per-segment factors of the section product and the state flow's event.
void print_monodromy(const MonodromyResult<4>& m, const EventFlowResult<double, 4>& state) {
  std::printf("  monodromy %s, period %.17g, closure %.3g, retried segments %d\n",
              m.status_text().c_str(), m.period, m.closure, m.retried_segments);
  for (std::size_t j = 0; j < m.events.size(); ++j) {
    const auto& e = m.events[j];
    std::printf("  event %zu: t = %.17g, x- = (%.9g, %.9g, %.9g, %.9g), gdot = %.6g\n", j, e.t,
                e.x_minus[0], e.x_minus[1], e.x_minus[2], e.x_minus[3], e.gdot);
  }
  const auto f = m.section_factors();
  for (std::size_t j = 0; j < f.size(); ++j) {
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(f[j]);
    const auto& s = svd.singularValues();
    std::printf("  factor %zu: singular values %.6g %.6g %.6g %.3g, det %.6g\n", j, s(0), s(1),
                s(2), s(3), f[j].determinant());
  }
  std::printf("  state flow: %s, guard %d, t = %.17g\n", to_string(state.status), state.guard,
              state.t);
}

TEST(SaltationEvents, FastSwingOrbitLinearisesTheStateFlowsEvents) {
  const CompassSystem sys = testing::passive_compass(kFig3, ResetKind::Ideal);
  const CompassCanonicalChart chart;
  const State4<double> x = chart.to_state(sys, kFastSwing);
  const MapOptions mo;
  const SectionResult<double, 4> s = section_map(sys, x, 0, 1, mo);
  ASSERT_TRUE(s.ok()) << s.message;
  const auto state = flow_to_event(sys, 0.0, sys.reset(0, 0.0, x), std::optional<int>(0), mo);
  const MonodromyResult<4> m = hybrid_monodromy(sys, x, 0, 1, mo);
  print_monodromy(m, state);
  ASSERT_TRUE(m.ok) << m.status_text() << ": " << m.message;
  // The monodromy is of the section map's orbit: the same event, and it closes.
  EXPECT_NEAR(m.period, s.period, 1e-9);
  EXPECT_NEAR(m.period, 2.1731150238604733, 1e-9);
  EXPECT_LE(m.closure, 1e-7);
  // Its variational lane first took another event (the mid-stride crossing at T/2).
  EXPECT_EQ(m.retried_segments, 1);

  FloquetOptions fo;
  const FloquetResult salt = return_map_floquet(sys, kFastSwing, 0, 1, fo, chart);
  fo.method = FloquetMethod::Jet;
  const FloquetResult jet = return_map_floquet(sys, kFastSwing, 0, 1, fo, chart);
  ASSERT_TRUE(salt.ok) << salt.status_text() << ": " << salt.message;
  ASSERT_TRUE(jet.ok) << jet.status_text() << ": " << jet.message;
  std::printf("  saltation: certificate %.3g, %s; jet: certificate %.3g, %s\n", salt.certificate,
              to_string(salt.classification), jet.certificate, to_string(jet.classification));
  ASSERT_EQ(salt.multipliers.size(), jet.multipliers.size());
  for (std::size_t i = 0; i < salt.multipliers.size(); ++i) {
    if (static_cast<int>(i) == salt.trivial_index) continue;
    std::printf("  lambda %zu: saltation %.12f%+.2gi, jet %.12f%+.2gi\n", i,
                salt.multipliers[i].real(), salt.multipliers[i].imag(), jet.multipliers[i].real(),
                jet.multipliers[i].imag());
    // Parabolic {-1, 1, 1}: each nontrivial multiplier on the unit circle at +-1.
    EXPECT_NEAR(std::abs(std::abs(salt.multipliers[i].real()) - 1.0), 0.0, 1e-5);
    EXPECT_NEAR(salt.multipliers[i].imag(), 0.0, 1e-5);
  }
  EXPECT_LE(salt.certificate, 1e-5);
  EXPECT_EQ(salt.classification, jet.classification);
  EXPECT_NEAR(salt.period, jet.period, 1e-12);

  // CVODES takes the mid-stride crossing too (its steps are its own): its flow time is the half
  // stride's, so the route says it is not of this orbit instead of giving its multipliers.
  fo.method = FloquetMethod::Cvodes;
  const FloquetResult cv = return_map_floquet(sys, kFastSwing, 0, 1, fo, chart);
  std::printf("  cvodes: %s: %s\n", cv.status_text().c_str(), cv.message.c_str());
  EXPECT_FALSE(cv.ok);
  EXPECT_EQ(cv.status, FloquetStatus::EventMismatch);
  EXPECT_EQ(cv.status_text(), "event_mismatch");
  EXPECT_TRUE(cv.multipliers.empty());
}

TEST(SaltationEvents, OrdinaryOrbitNeedsNoRetry) {
  // A Fig. 3 symmetric orbit whose mid-stride crossing is falling (the usual case): both lanes
  // take the same event, and the monodromy is the one of before (no re-run).
  const CompassSystem sys = testing::passive_compass(kFig3, ResetKind::Ideal);
  const CompassCanonicalChart chart;
  const auto fp =
      symmetric_fixed_point(kFig3, 0.5, -0.047015, 1.70, SurfaceOptions::default_shooting());
  ASSERT_TRUE(fp.converged());
  const MonodromyResult<4> m = hybrid_monodromy(sys, chart.to_state(sys, fp.x), 0, 2, MapOptions{});
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_EQ(m.retried_segments, 0);
  EXPECT_LE(m.closure, 1e-9);
}

}  // namespace
}  // namespace swc::orbits
