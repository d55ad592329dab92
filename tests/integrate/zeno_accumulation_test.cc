// Rule 5 (integrate/zeno_accumulation.h): a geometric accumulation of events is detected from the
// event times, the run ends with stopped_at_L+, and the accumulation time and point are estimated.
// Checked against closed forms: an exact geometric sequence, the bouncing ball (t_inf, point
// (0, 0), ratio e) and the reduced SWC model with R1 (the quadrature series of
// analysis/theorems.h); batched and scalar runs agree bitwise; CVODES detects it too.
#include "swc/integrate/zeno_accumulation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "../common/bitwise.h"
#include "../common/canonical_systems.h"
#include "../common/simd_widths.h"
#include "swc/analysis/theorems.h"
#include "swc/core/error.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/reduced_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/integrate.h"

namespace swc {
namespace {

using testing::BouncingBall;

IntegratorOptions Tight(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  return o;
}

TEST(ZenoAccumulation, DetectorIsExactOnAGeometricSequence) {
  // t_k = 1 - r^k (t_inf = 1), x_k = (r^k, -r^k) (x_inf = 0): fires at the first k where the
  // remaining time r^k <= window, with both estimates exact to rounding.
  const double r = 0.8;
  IntegratorOptions o;
  events::AccumulationDetector d(2);
  int fired_at = -1;
  for (int k = 0; k < 200 && fired_at < 0; ++k) {
    const double rk = std::pow(r, k);
    const std::array<double, 2> x{rk, -rk};
    if (d.push(1.0 - rk, x.data(), o)) fired_at = k;
  }
  int expected = 0;
  while (std::pow(r, expected) > o.accumulation_window) ++expected;
  expected = std::max(expected, o.accumulation_events - 1);
  ASSERT_EQ(fired_at, expected);
  EXPECT_NEAR(d.time(), 1.0, 1e-14);
  EXPECT_NEAR(d.ratio(), r, 1e-12);
  EXPECT_NEAR(d.state()[0], 0.0, 1e-14);
  EXPECT_NEAR(d.state()[1], 0.0, 1e-14);
}

TEST(ZenoAccumulation, DetectorIgnoresGaitsDivergingAndUnconvergedSequences) {
  IntegratorOptions o;
  const std::array<double, 1> x{0.0};
  events::AccumulationDetector periodic(1), slowing(1), converging(1), noisy(1), off(1);
  IntegratorOptions no = o;
  no.accumulation_events = 0;
  double t_slow = 0.0, t_conv = 0.0, t_noisy = 0.0, d_noisy = 1e-3;
  for (int k = 0; k < 500; ++k) {
    EXPECT_FALSE(periodic.push(1e-4 * k, x.data(), o)) << k;  // constant intervals (a gait)
    t_slow += 1e-4 * std::pow(1.01, k);
    EXPECT_FALSE(slowing.push(t_slow, x.data(), o)) << k;  // ratio > 1
    // A walker converging to its gait: d_k = T (1 + 0.5 * 0.9^k), ratios -> 1 from below.
    t_conv += 1e-3 * (1.0 + 0.5 * std::pow(0.9, k));
    EXPECT_FALSE(converging.push(t_conv, x.data(), o)) << k;
    // Shrinking, but the interval ratios cycle through 0.5, 0.9, 0.7: not a converged geometric
    // sequence (stride-2 ratios 0.45, 0.63, 0.35).
    t_noisy += d_noisy;
    d_noisy *= k % 3 == 0 ? 0.5 : k % 3 == 1 ? 0.9 : 0.7;
    EXPECT_FALSE(noisy.push(t_noisy, x.data(), o)) << k;
    EXPECT_FALSE(off.push(1.0 - std::pow(0.5, k), x.data(), no)) << k;
  }
}

TEST(ZenoAccumulation, OptionsAreValidated) {
  IntegratorOptions o;
  o.accumulation_events = 5;
  EXPECT_NE(o.invalid_reason().find("accumulation_events"), std::string::npos);
  o.accumulation_events = 0;
  EXPECT_EQ(o.invalid_reason(), "");
  o.accumulation_window = -1.0;
  EXPECT_NE(o.invalid_reason().find("accumulation_window"), std::string::npos);
  o.accumulation_window = 1e-2;
  o.accumulation_ratio_tol = 0.0;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

void CheckBall(Backend backend, double tol) {
  const BouncingBall ball;
  IntegratorOptions o = Tight(10.0);
  o.backend = backend;
  const auto r = integrate(ball, 0.0, {1.0, 0.0}, o);
  ASSERT_EQ(r.termination, Termination::StoppedAtLimitSet) << r.message;
  EXPECT_TRUE(r.physical());
  const double t_inf = ball.zeno_time(1.0, 0.0);
  std::printf(
      "[ measured ] %s ball: stopped_at_L+ after %zu impacts at t = %.15f; t_inf estimate "
      "%.15f, closed form %.15f, error %.2e; ratio %.15f (e = 0.8); x_inf = (%.2e, %.2e)\n",
      to_string(backend), r.events.size(), r.t_final, r.accumulation_time, t_inf,
      r.accumulation_time - t_inf, r.accumulation_ratio, r.accumulation_state[0],
      r.accumulation_state[1]);
  EXPECT_NEAR(r.accumulation_time, t_inf, tol);
  EXPECT_NEAR(r.accumulation_ratio, ball.e, tol);
  EXPECT_NEAR(r.accumulation_state[0], 0.0, tol);
  EXPECT_NEAR(r.accumulation_state[1], 0.0, tol);
  EXPECT_LT(r.t_final, t_inf);
  EXPECT_LE(t_inf - r.t_final, o.accumulation_window + tol);
  // It stops long before rule 4 (64 events within 1e-2 s) would.
  EXPECT_LT(static_cast<int>(r.events.size()), 40);
  EXPECT_NE(r.message.find("accumulate"), std::string::npos) << r.message;
}

TEST(ZenoAccumulation, BouncingBallAccumulationTimeAndPointWithDop853) {
  CheckBall(Backend::Dop853, 1e-10);
}

TEST(ZenoAccumulation, BouncingBallAccumulationTimeAndPointWithCvodes) {
  // CVODES locates the impacts to ~1e-10 s (cvodes.h); the extrapolation amplifies that error
  // by about 1 / (1 - e)^2 = 25.
  CheckBall(Backend::Cvodes, 1e-7);
}

TEST(ZenoAccumulation, ReducedSwcMatchesTheClosedFormSeries) {
  // From the exchange surface (-qbar, P0): excursions T(c^k P0), c = cos(2 qbar), accumulating at
  // sum_k T(c^k P0) (quadrature, analysis/theorems.h) at the point (+-qbar, 0) of L+.
  const CompassParams P{2.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  const auto R = reduced::ReducedParams::from(P);
  for (const double qbar : {0.1, 0.3, 0.6}) {
    const ReducedSystem sys({R, ResetKind::Impact, qbar});
    const double ps = reduced::separatrix_momentum(R, qbar);
    for (const double f : {0.05, 0.5, 0.95}) {
      const double P0 = f * ps;
      const auto r = integrate(sys, 0.0, {-qbar, P0}, Tight(100.0));
      ASSERT_EQ(r.termination, Termination::StoppedAtLimitSet) << r.message;
      const double t_inf = analysis::accumulation_time_closed_form(R, qbar, P0);
      std::printf(
          "[ measured ] reduced qbar %.1f P0 %.2f p_s: %zu exchanges, t_inf %.12f vs closed "
          "form %.12f (error %.1e), ratio %.9f vs cos(2 qbar) %.9f, x_inf (%.12f, %.1e)\n",
          qbar, f, r.events.size(), r.accumulation_time, t_inf, r.accumulation_time - t_inf,
          r.accumulation_ratio, std::cos(2 * qbar), r.accumulation_state[0],
          r.accumulation_state[1]);
      // The events up to the stop are those of the series: t_n = sum_{k<n} T(c^k P0).
      double t = 0.0, Pk = P0;
      for (std::size_t k = 0; k < r.events.size(); ++k) {
        t += analysis::excursion_time(R, qbar, Pk);
        Pk *= std::cos(2 * qbar);
      }
      const double est_err = (r.accumulation_time - r.t_final) - (t_inf - t);
      std::printf("[ measured ]   t_n - series %.1e s; extrapolated remainder error %.1e s\n",
                  r.t_final - t, est_err);
      // Global error of the integrated event times: rtol 1e-12 over up to ~400 exchanges, 20 s.
      const double drift_tol = 2e-9 * std::max(1.0, t);
      EXPECT_NEAR(r.t_final, t, drift_tol);
      // The detector's own error: its remainder t_inf - t_n against the series' remainder. The
      // event times' errors (a few 1e-12 s) enter Aitken's extrapolation amplified by about
      // 1 / (1 - r)^2 (2500 at qbar = 0.1, where r = cos 0.2 = 0.98).
      const double c = std::cos(2 * qbar), rem_tol = 1e-10 + 5e-12 / ((1 - c) * (1 - c));
      EXPECT_LT(std::abs(est_err), rem_tol);
      EXPECT_NEAR(r.accumulation_time, t_inf, drift_tol + rem_tol);
      EXPECT_NEAR(std::abs(r.accumulation_state[0]), qbar, 1e-12);
      EXPECT_NEAR(r.accumulation_state[1], 0.0, 1e-9);
      EXPECT_NEAR(r.accumulation_ratio, std::cos(2 * qbar), 1e-4);
    }
  }
}

TEST(ZenoAccumulation, Fig5ExactSwcWithImpactsStopsAtLPlusOnBothBackends) {
  CompassSystemConfig c;
  c.model = {5.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcExact;
  c.reset = ResetKind::Impact;
  c.qbar = 0.2;
  const CompassSystem sys(c);
  const State4<double> x0 = compass::to_velocity(sys.model(), State4<double>{0.2, -0.2, 1.2, -0.2});
  std::array<double, 2> t_inf{};
  for (const Backend b : {Backend::Dop853, Backend::Cvodes}) {
    IntegratorOptions o = Tight(20.0);
    o.backend = b;
    const auto r = integrate(sys, 0.0, x0, o);
    ASSERT_EQ(r.termination, Termination::StoppedAtLimitSet) << to_string(b) << r.message;
    const double hc = compass::controlled_energy(sys.model(), r.accumulation_state);
    std::printf(
        "[ measured ] Fig. 5 exact SWC + R1, %s: stopped_at_L+ after %zu events at t = %.9f, "
        "t_inf = %.9f, ratio %.6f (cos 0.4 = %.6f), x_inf = (%.9f, %.9f, %.1e, %.1e), H_c(x_inf) "
        "- G cos qbar = %.1e J\n",
        to_string(b), r.events.size(), r.t_final, r.accumulation_time, r.accumulation_ratio,
        std::cos(0.4), r.accumulation_state[0], r.accumulation_state[1], r.accumulation_state[2],
        r.accumulation_state[3], hc - sys.model().Gc() * std::cos(0.2));
    EXPECT_NEAR(std::abs(r.accumulation_state[0]), 0.2, 1e-9);
    EXPECT_NEAR(r.accumulation_state[0] + r.accumulation_state[1], 0.0, 1e-9);
    EXPECT_NEAR(r.accumulation_state[2], 0.0, 1e-6);
    EXPECT_NEAR(r.accumulation_state[3], 0.0, 1e-6);
    EXPECT_NEAR(hc, sys.model().Gc() * std::cos(0.2), 1e-9);
    EXPECT_NEAR(r.accumulation_ratio, std::cos(0.4), 1e-3);
    t_inf[b == Backend::Cvodes] = r.accumulation_time;
  }
  EXPECT_NEAR(t_inf[0], t_inf[1], 1e-6);
}

/// Bouncing balls and exact-SWC compasses with impacts, mixed with runs that reach t_end, batched
/// at `width`: every run is bitwise its scalar run (integrate_dop853), accumulation estimates
/// included.
void ExpectBatchedBitwiseScalar(int width) {
  const BouncingBall ball;
  std::vector<std::array<double, 2>> b0;
  for (int i = 0; i < 21; ++i) b0.push_back({0.05 + 0.4 * i, 0.3 - 0.05 * i});
  CompassSystemConfig c;
  c.model = {2.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcExact;
  c.reset = ResetKind::Impact;
  c.qbar = 0.3;
  const CompassSystem sys(c);
  std::vector<std::array<double, 4>> c0;
  for (int i = 0; i < 13; ++i) c0.push_back(reduced::lift(sys.model(), 0.25 - 0.04 * i, 0.2 * i));
  BatchOptions bo;
  bo.width = width;
  bo.threads = 2;
  bo.chunk = 5;
  bo.integrator = Tight(3.0);
  const auto rb = integrate_batch(ball, 0.0, std::span<const std::array<double, 2>>(b0), bo);
  const auto rc = integrate_batch(sys, 0.0, std::span<const std::array<double, 4>>(c0), bo);
  ASSERT_EQ(rb.width, width);
  int stopped = 0, reached = 0;
  for (std::size_t i = 0; i < b0.size(); ++i) {
    const auto s = integrate_dop853(ball, 0.0, b0[i], bo.integrator);
    EXPECT_TRUE(swc::testing::BitwiseEqual(rb.runs[i], s)) << "ball " << i;
    stopped += s.termination == Termination::StoppedAtLimitSet;
    reached += s.termination == Termination::ReachedTEnd;
  }
  for (std::size_t i = 0; i < c0.size(); ++i) {
    const auto s = integrate_dop853(sys, 0.0, c0[i], bo.integrator);
    EXPECT_TRUE(swc::testing::BitwiseEqual(rc.runs[i], s)) << "compass " << i;
    stopped += s.termination == Termination::StoppedAtLimitSet;
    reached += s.termination == Termination::ReachedTEnd;
  }
  EXPECT_GT(stopped, 0) << width;
  EXPECT_GT(reached, 0) << width;
}

TEST(ZenoAccumulation, BatchedAndScalarRunsAgreeBitwiseWidth1) {
  ExpectBatchedBitwiseScalar(1);
}

TEST(ZenoAccumulation, BatchedAndScalarRunsAgreeBitwiseWidth4) {
  SWC_SKIP_UNLESS_WIDTH(4);
  ExpectBatchedBitwiseScalar(4);
}

TEST(ZenoAccumulation, BatchedAndScalarRunsAgreeBitwiseWidth8) {
  SWC_SKIP_UNLESS_WIDTH(8);
  ExpectBatchedBitwiseScalar(8);
}

}  // namespace
}  // namespace swc
