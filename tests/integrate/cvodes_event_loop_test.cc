// The rules of the one CVODES event loop (lib/src/integrate/cvodes_event_loop.h, stated in
// swc/integrate/cvodes.h) that the loop shares with DOP853: the segment-start sides of guards on
// their surface (Either included), max_steps counted as accepted + rejected steps, h_min relative
// to max(1, |t|), no event after t_end; and the forward sensitivities of a run through resets
// against the closed form.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/canonical_systems.h"
#include "swc/integrate/cvodes.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc {
namespace {

constexpr double kPi = std::numbers::pi;
using testing::BlowUp;
using testing::TwoLevels;
using testing::WallOscillator;

IntegratorOptions tight(double t_end) {
  IntegratorOptions o;
  o.backend = Backend::Cvodes;
  o.t_end = t_end;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return o;
}

// Rule (a) with an Either guard: after each reflection the state lies on the wall (x = -1e-17,
// 0 or +1e-17) moving away from it. The start counts as the side the rate points to, so the
// wall fires once per contact: x = |cos t|, events at pi/2 + k pi, never twice at one contact.
TEST(CvodesEventLoop, EitherGuardOnItsSurfaceAfterAResetFiresOncePerContact) {
  WallOscillator sys;
  sys.wall.direction = Direction::Either;
  const auto r = integrate_cvodes(sys, 0.0, {1.0, 0.0}, tight(20.0 * kPi - 0.5));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 20u);
  double worst = 0.0, min_gap = 1e300;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    worst = std::max(worst, std::abs(r.events[k].t - WallOscillator::reflect_event_time(int(k))));
    if (k > 0) min_gap = std::min(min_gap, r.events[k].t - r.events[k - 1].t);
  }
  std::printf(
      "[ measured ] Either wall: %zu events, max |t_k - (pi/2 + k pi)| = %.2e, "
      "smallest gap %.6f\n",
      r.events.size(), worst, min_gap);
  EXPECT_LT(worst, 2e-10);
  EXPECT_NEAR(min_gap, kPi, 1e-9);
}

// Rule (a) at t0 with an Either guard that starts on its surface moving up: no event at t0
// (rule 2 would need a firing direction, and Either is not excluded), and the return at t = pi
// is a crossing. Rule (b): the same start with a Falling guard moving down fires at once.
TEST(CvodesEventLoop, GuardsOnTheirSurfaceAtT0) {
  WallOscillator either;
  either.wall.direction = Direction::Either;
  // x = sin t from (0, 1): on the wall moving up; Either fires at once by rule 2 (any rate).
  const auto a = integrate_cvodes(either, 0.0, {0.0, 1.0}, tight(4.0));
  ASSERT_EQ(a.termination, Termination::ReachedTEnd) << a.message;
  ASSERT_EQ(a.events.size(), 2u);  // at 0 (rule 2), then the return at pi
  EXPECT_EQ(a.events[0].t, 0.0);
  EXPECT_NEAR(a.events[1].t, kPi, 1e-10);
  // A Falling wall from (0, +1): moving towards its non-firing side; the return at pi fires.
  const WallOscillator falling;
  const auto b = integrate_cvodes(falling, 0.0, {0.0, 1.0}, tight(4.0));
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_NEAR(b.events[0].t, kPi, 1e-10);
  // A Rising wall from (-1e-17, +1): on its surface moving in its firing direction: fires at t0
  // (rule 2), whatever the sign of the rounded value.
  WallOscillator rising;
  rising.wall.direction = Direction::Rising;
  const auto c = integrate_cvodes(rising, 0.0, {-1e-17, 1.0}, tight(1.0));
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].t, 0.0);
}

// max_steps counts accepted + rejected steps, as DOP853 does. A first step of 0.5 s at rtol
// 1e-12 is rejected several times before CVODES settles; those attempts use up the budget.
TEST(CvodesEventLoop, MaxStepsCountsRejectedStepsAsDop853Does) {
  IntegratorOptions o = tight(10.0);
  o.h_initial = 0.5;
  o.max_steps = 40;
  const auto c = integrate_cvodes(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  o.backend = Backend::Dop853;
  const auto d = integrate_dop853(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  std::printf("[ measured ] max_steps = 40: CVODES %ld accepted + %ld rejected, DOP853 %ld + %ld\n",
              c.steps, c.rejected_steps, d.steps, d.rejected_steps);
  EXPECT_EQ(c.termination, Termination::MaxSteps) << c.message;
  EXPECT_EQ(d.termination, Termination::MaxSteps) << d.message;
  EXPECT_EQ(d.steps + d.rejected_steps, 40);
  ASSERT_GT(c.rejected_steps, 0);
  EXPECT_GE(c.steps + c.rejected_steps, 40);
  EXPECT_LT(c.steps, 40);  // the rejected attempts count
  // Only the retries inside the last CVODES step can pass the budget (CVODES' maxnef = 7).
  EXPECT_LE(c.steps + c.rejected_steps, 40 + 7);
}

// h_min is relative to max(1, |t|) at the current time (not at the segment start): near the
// blow-up at t = 500 no step is shorter than 500 h_min, and the run ends with
// StepSizeUnderflow before it, as DOP853's does.
TEST(CvodesEventLoop, HminIsRelativeToTheCurrentTime) {
  const double t_b = 500.0;
  IntegratorOptions o;
  o.backend = Backend::Cvodes;
  o.t_end = 600.0;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.h_min = 1e-7;
  const auto c = integrate_cvodes(BlowUp{}, 0.0, {1.0 / t_b}, o);
  ASSERT_EQ(c.termination, Termination::StepSizeUnderflow) << c.message;
  EXPECT_LT(c.t_final, t_b);
  double worst = 1e300;  // min over steps of h / (h_min max(1, |t|))
  for (std::size_t k = 1; k < c.t.size(); ++k)
    worst = std::min(worst, (c.t[k] - c.t[k - 1]) / (o.h_min * std::max(1.0, c.t[k - 1])));
  o.backend = Backend::Dop853;
  const auto d = integrate_dop853(BlowUp{}, 0.0, {1.0 / t_b}, o);
  std::printf(
      "[ measured ] x' = x^2, h_min 1e-7: CVODES stops at t = %.9f (%zu steps, smallest "
      "h / (h_min max(1,|t|)) = %.3f), DOP853 at t = %.9f; closed form blow-up at %.1f\n",
      c.t_final, c.t.size() - 1, worst, d.t_final, t_b);
  EXPECT_GE(worst, 1.0);
  EXPECT_EQ(d.termination, Termination::StepSizeUnderflow) << d.message;
  // Both stop within 1 s of the blow-up, where the steps they need approach 500 h_min = 5e-5 s
  // (the global error there is large: x(t) is unstable, so no claim on x_final is made).
  EXPECT_GT(c.t_final, t_b - 1.0);
  EXPECT_GT(d.t_final, t_b - 1.0);
}

// No event after t_end: a crossing 1e-9 s after t_end is not accepted (the last step is clipped
// at t_end, CVODES' stop time); one 1e-9 s before it is.
TEST(CvodesEventLoop, NoEventAfterTEnd) {
  TwoLevels after;
  after.l0 = 1.0 + 1e-9;
  const auto a = integrate_cvodes(after, 0.0, {0.0}, tight(1.0));
  EXPECT_EQ(a.termination, Termination::ReachedTEnd) << a.message;
  EXPECT_TRUE(a.events.empty());
  EXPECT_EQ(a.t_final, 1.0);
  EXPECT_NEAR(a.x_final[0], 1.0, 1e-12);
  TwoLevels before;
  before.l0 = 1.0 - 1e-9;
  const auto b = integrate_cvodes(before, 0.0, {0.0}, tight(1.0));
  EXPECT_EQ(b.termination, Termination::ReachedTEnd) << b.message;
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_NEAR(b.events[0].t, 1.0 - 1e-9, 1e-12);
  EXPECT_LE(b.events[0].t, 1.0);
}

// Sensitivities through resets: for x'' = -x with the elastic wall x = 0 (v -> -v), the
// saltation at each reflection is -I (f- = (v, 0), f+ = (-v, 0), DR = diag(1, -1)), so
//   dx(T)/dx0 = (-1)^k [cos T, sin T; -sin T, cos T]     after k reflections.
TEST(CvodesEventLoop, SensitivitiesThroughResetsMatchTheClosedForm) {
  const WallOscillator sys;
  const double T = 10.0;  // reflections at pi/2, 3 pi/2, 5 pi/2
  for (const CvodesMethod m : {CvodesMethod::Bdf, CvodesMethod::Adams}) {
    const auto r = integrate_cvodes_sensitivity(sys, 0.0, {1.0, 0.0}, tight(T), m);
    ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
    ASSERT_TRUE(r.sensitivity_ok) << r.sensitivity_message;
    ASSERT_EQ(r.events.size(), 3u);
    Eigen::Matrix2d expected;
    expected << std::cos(T), std::sin(T), -std::sin(T), std::cos(T);
    expected *= -1.0;
    const double err = (r.dx_dx0 - expected).cwiseAbs().maxCoeff();
    std::printf("[ measured ] %s: max |dx(10)/dx0 - closed form| = %.2e (%ld steps)\n",
                m == CvodesMethod::Bdf ? "BDF" : "Adams", err, r.steps);
    EXPECT_LT(err, 1e-9) << "cvodes:\n" << r.dx_dx0 << "\nclosed form:\n" << expected;
    // The same run without sensitivities takes the same events.
    const auto p = integrate_cvodes(sys, 0.0, {1.0, 0.0}, tight(T));
    ASSERT_EQ(p.events.size(), 3u);
  }
  // A terminal guard depending on t (stop at t = 9): tau = 0, so the derivative is S(9).
  WallOscillator stop = sys;
  stop.t_stop = 9.0;
  const auto r = integrate_cvodes_sensitivity(stop, 0.0, {1.0, 0.0}, tight(T));
  ASSERT_EQ(r.termination, Termination::Fell) << r.message;
  Eigen::Matrix2d expected;
  expected << std::cos(9.0), std::sin(9.0), -std::sin(9.0), std::cos(9.0);
  EXPECT_LT((r.dx_dx0 + expected).cwiseAbs().maxCoeff(), 1e-9) << r.dx_dx0;
}

}  // namespace
}  // namespace swc
