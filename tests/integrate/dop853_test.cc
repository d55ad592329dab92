// DOP853: the stepper's order, its dense output and scalar types, then the hybrid loop against the
// closed-form answers of tests/common/canonical_systems.h and every termination path.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "common/canonical_systems.h"
#include "common/simd_widths.h"
#include "swc/core/simd.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/flow_map.h"

namespace swc {
namespace {

using testing::BouncingBall;
using testing::CeilingBall;
using testing::DoubleCrossing;
using testing::NanFlow;
using testing::TwoLevels;
using testing::WallOscillator;

constexpr double kPi = std::numbers::pi;

IntegratorOptions tight(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return o;
}

using testing::BlowUp;  // x' = x^2: from x(0) = 1 it blows up at t = 1

const auto kOscRhs = [](const auto& /*t*/, const auto& x) {
  return std::array<std::decay_t<decltype(x[0])>, 2>{x[1], -x[0]};
};

/// Global error at t = 2 pi of n fixed steps from (1, 0) on x'' = -x.
double fixed_step_error(int n) {
  auto f = kOscRhs;
  const double h = 2.0 * kPi / n;
  std::array<double, 2> y{1.0, 0.0};
  dop853::Workspace<double, 2> w;
  for (int i = 0; i < n; ++i) {
    w.k[0] = f(i * h, y);
    dop853::trial_step(f, i * h, h, y, w);
    y = w.y1;
  }
  return std::hypot(y[0] - 1.0, y[1]);
}

/// Largest error of the dense output of one step of length h from (1, 0), over 19 inner points.
double dense_error(double h, double* end_mismatch = nullptr) {
  auto f = kOscRhs;
  const std::array<double, 2> y0{1.0, 0.0};
  dop853::Workspace<double, 2> w;
  w.k[0] = f(0.0, y0);
  dop853::trial_step(f, 0.0, h, y0, w);
  w.k[12] = f(h, w.y1);
  dop853::DenseOutput<double, 2> d;
  dop853::build_dense(f, 0.0, h, y0, w, d);
  double worst = 0.0;
  for (int j = 1; j < 20; ++j) {
    const double s = j / 20.0;
    const auto y = d.at_theta(s);
    const auto ex = WallOscillator::flow(y0, s * h);
    worst = std::max(worst, std::hypot(y[0] - ex[0], y[1] - ex[1]));
  }
  if (end_mismatch != nullptr) {
    const auto a = d.at_theta(0.0), b = d.at_theta(1.0);
    *end_mismatch = std::max({std::abs(a[0] - y0[0]), std::abs(a[1] - y0[1]),
                              std::abs(b[0] - w.y1[0]), std::abs(b[1] - w.y1[1])});
  }
  return worst;
}

// ---------------------------------------------------------------------------------------------
// The stepper.

TEST(Dop853Stepper, TableauIsConsistent) {
  namespace tb = dop853::tableau;
  const auto sum = [](const auto& row) {
    double s = 0.0;
    for (const auto& term : row.t) s += term.a;
    return s;
  };
  // Rows hold coefficients up to |a| ~ 44, so their sums in double are exact to ~1e-14.
  const auto check = [&](const auto& row, int i) {
    EXPECT_NEAR(sum(row), tb::kC[i], 1e-13) << "row of k_" << i;
  };
  check(tb::kA1, 1), check(tb::kA2, 2), check(tb::kA3, 3), check(tb::kA4, 4);
  check(tb::kA5, 5), check(tb::kA6, 6), check(tb::kA7, 7), check(tb::kA8, 8);
  check(tb::kA9, 9), check(tb::kA10, 10), check(tb::kA11, 11), check(tb::kA13, 13);
  check(tb::kA14, 14), check(tb::kA15, 15);
  EXPECT_NEAR(sum(tb::kB), 1.0, 1e-13);    // consistency of y1
  EXPECT_NEAR(sum(tb::kBhh), 1.0, 1e-13);  // and of the 3rd-order solution
  EXPECT_NEAR(sum(tb::kE5), 0.0, 1e-13);   // error estimates vanish on y' = const
  EXPECT_NEAR(sum(tb::kE3), 0.0, 1e-13);
}

TEST(Dop853Stepper, GlobalErrorIsEighthOrder) {
  const double e8 = fixed_step_error(8), e16 = fixed_step_error(16), e32 = fixed_step_error(32);
  const double p1 = std::log2(e8 / e16), p2 = std::log2(e16 / e32);
  std::printf(
      "[ measured ] x''=-x over 2 pi: error %.2e / %.2e / %.2e with 8 / 16 / 32 steps; "
      "observed order %.2f, %.2f\n",
      e8, e16, e32, p1, p2);
  EXPECT_NEAR(p1, 8.0, 0.3);
  EXPECT_NEAR(p2, 8.0, 0.3);
  EXPECT_LT(e32, 2e-12);
}

TEST(Dop853Stepper, DenseOutputIsAccurateAndJoinsTheSteps) {
  double end = 1.0;
  const double e1 = dense_error(1.0, &end), e2 = dense_error(0.5), e4 = dense_error(0.25);
  std::printf(
      "[ measured ] dense output, one step from (1,0): max error %.2e / %.2e / %.2e for "
      "h = 1 / 0.5 / 0.25 (ratios 2^%.2f, 2^%.2f); ends reproduced to %.1e\n",
      e1, e2, e4, std::log2(e1 / e2), std::log2(e2 / e4), end);
  // Local error of the 7th-order interpolant: O(h^8).
  EXPECT_NEAR(std::log2(e1 / e2), 8.0, 0.5);
  EXPECT_NEAR(std::log2(e2 / e4), 8.0, 0.5);
  EXPECT_LT(e1, 5e-6);
  EXPECT_LE(end, 2e-16);
}

TEST(Dop853Stepper, ControllerFactorsAreClamped) {
  const dop853::ControllerParams p;
  EXPECT_DOUBLE_EQ(dop853::accept_factor(0.0, 1e-4, p), 6.0);  // error 0: grow by facmax
  EXPECT_DOUBLE_EQ(dop853::accept_factor(1.0, 1e-4, p), 0.9);  // at the limit: safety
  EXPECT_DOUBLE_EQ(dop853::reject_factor(1e30, p), 0.333);     // huge error: facmin
  EXPECT_NEAR(dop853::reject_factor(2.0, p), 0.9 / std::pow(2.0, 0.125), 1e-15);
  // error_norm: the 5th-order estimate, damped by the 3rd; zero error gives zero.
  const std::array<double, 2> z{0.0, 0.0}, y{1.0, 1.0}, e5{1e-10, 0.0};
  EXPECT_EQ(dop853::error_norm(y, y, z, z, 1e-6, 1e-8), 0.0);
  const double sk = 1e-8 + 1e-6;
  EXPECT_NEAR(dop853::error_norm(y, y, e5, z, 1e-6, 1e-8), (1e-10 / sk) / std::sqrt(2.0), 1e-15);
}

TEST(Dop853Stepper, JetStepCarriesTheDerivativeOfTheStep) {
  using J = ceres::Jet<double, 2>;
  auto f = kOscRhs;
  const double h = 0.3;
  const std::array<double, 2> y0{0.7, -0.2};
  const std::array<J, 2> yj{J(y0[0], 0), J(y0[1], 1)};
  dop853::Workspace<double, 2> w;
  dop853::Workspace<J, 2> wj;
  w.k[0] = f(0.0, y0);
  wj.k[0] = f(J(0.0), yj);
  dop853::trial_step(f, 0.0, h, y0, w);
  dop853::trial_step(f, 0.0, h, yj, wj);
  // The step of a linear ODE is linear in y0: its Jacobian is the step applied to unit vectors.
  std::array<std::array<double, 2>, 2> cols;
  for (int j = 0; j < 2; ++j) {
    std::array<double, 2> e{0.0, 0.0};
    e[j] = 1.0;
    dop853::Workspace<double, 2> we;
    we.k[0] = f(0.0, e);
    dop853::trial_step(f, 0.0, h, e, we);
    cols[j] = we.y1;
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(wj.y1[i].a, w.y1[i], 4e-16);  // Jet arithmetic may round differently
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(wj.y1[i].v[j], cols[j][i], 1e-15) << i << "," << j;
  }
}

TEST(Dop853Stepper, BatchLanesMatchTheScalarStepWidth4) {
  SWC_SKIP_UNLESS_WIDTH(4);
#if XSIMD_WITH_FMA3_AVX2
  using B = Batch<4>;
  auto f = kOscRhs;
  const std::array<double, 4> x0{1.0, 0.5, -0.3, 2.0}, v0{0.0, 0.4, 1.0, -1.0};
  const std::array<double, 4> hs{0.1, 0.2, 0.35, 0.05};
  const std::array<B, 2> yb{B::load_unaligned(x0.data()), B::load_unaligned(v0.data())};
  const B hb = B::load_unaligned(hs.data()), tb(0.0);
  dop853::Workspace<B, 2> wb;
  wb.k[0] = f(tb, yb);
  dop853::trial_step(f, tb, hb, yb, wb);
  const B eb = dop853::error_norm(yb, wb.y1, wb.err5, wb.err3, 1e-10, 1e-12);
  const B h0b = dop853::initial_step(f, tb, yb, wb.k[0], B(10.0), 1e-10, 1e-12, 1.0);
  const B fac = dop853::accept_factor(eb, B(1e-4), dop853::ControllerParams{});
  wb.k[12] = f(tb + hb, wb.y1);
  dop853::DenseOutput<B, 2, B> db;
  dop853::build_dense(f, tb, hb, yb, wb, db);
  const auto mid = db.at_theta(B(0.5));
  for (std::size_t lane = 0; lane < 4; ++lane) {
    const std::array<double, 2> y0{x0[lane], v0[lane]};
    dop853::Workspace<double, 2> w;
    w.k[0] = f(0.0, y0);
    dop853::trial_step(f, 0.0, hs[lane], y0, w);
    const double e = dop853::error_norm(y0, w.y1, w.err5, w.err3, 1e-10, 1e-12);
    const double h0 = dop853::initial_step(f, 0.0, y0, w.k[0], 10.0, 1e-10, 1e-12, 1.0);
    w.k[12] = f(hs[lane], w.y1);
    dop853::DenseOutput<double, 2> d;
    dop853::build_dense(f, 0.0, hs[lane], y0, w, d);
    const auto mid_d = d.at_theta(0.5);
    EXPECT_NEAR(fac.get(lane),
                dop853::accept_factor(eb.get(lane), 1e-4, dop853::ControllerParams{}), 1e-14);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(wb.y1[i].get(lane), w.y1[i], 4e-16) << "lane " << lane;
      EXPECT_NEAR(mid[i].get(lane), mid_d[i], 4e-16) << "lane " << lane;
    }
    EXPECT_NEAR(eb.get(lane), e, 1e-6 * e) << "lane " << lane;
    EXPECT_NEAR(h0b.get(lane), h0, 1e-12 * h0) << "lane " << lane;
  }
#endif
}

// ---------------------------------------------------------------------------------------------
// The hybrid loop against closed forms.

TEST(Dop853Hybrid, OscillatorEventTimesMatchTheClosedForm) {
  IntegratorOptions o = tight(20.0 * kPi);
  o.rtol = 1e-13;
  o.atol = 1e-15;
  o.event_time_tol = 1e-15;
  const auto r = integrate_dop853(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 20u);
  double worst_t = 0.0, worst_g = 0.0;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const auto& e = r.events[k];
    EXPECT_EQ(e.guard, 0);
    worst_t = std::max(worst_t, std::abs(e.t - WallOscillator::reflect_event_time(int(k))));
    worst_g = std::max(worst_g, std::abs(e.x_minus[0]));
    EXPECT_LE(e.x_minus[0], 0.0) << "event " << k << " not on the firing side";
    EXPECT_EQ(e.x_plus[1], -e.x_minus[1]);
  }
  std::printf(
      "[ measured ] wall oscillator, rtol 1e-13: max |t_k - (pi/2 + k pi)| = %.2e over "
      "20 events; max |g(x_minus)| = %.1e; %ld steps, %ld f\n",
      worst_t, worst_g, r.steps, r.rhs_evaluations);
  EXPECT_LE(worst_t, 1e-12);
  EXPECT_LE(worst_g, 1e-14);  // located to event_time_tol on the computed solution
  EXPECT_NEAR(r.x_final[0], 1.0, 1e-11);
  EXPECT_EQ(r.t_final, 20.0 * kPi);
}

TEST(Dop853Hybrid, BouncingBallImpactTimesMatchTheClosedForm) {
  const BouncingBall ball;           // e = 0.8, g = 9.81, from rest at 1 m
  IntegratorOptions o = tight(4.0);  // t_inf = 4.0637
  o.event_time_tol = 1e-15;
  const auto r = integrate_dop853(ball, 0.0, {1.0, 0.0}, o);
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_GE(r.events.size(), 15u);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.events.size(); ++k)
    worst = std::max(worst, std::abs(r.events[k].t - ball.impact_time(1.0, 0.0, int(k) + 1)));
  std::printf(
      "[ measured ] bouncing ball: %zu impacts before t = 4, max |t_k - closed form| = "
      "%.2e\n",
      r.events.size(), worst);
  EXPECT_LE(worst, 1e-12);
  // The impacts before t = 4 are exactly those whose closed-form time is below 4.
  EXPECT_LT(ball.impact_time(1.0, 0.0, int(r.events.size())), 4.0);
  EXPECT_GT(ball.impact_time(1.0, 0.0, int(r.events.size()) + 1), 4.0);
}

TEST(Dop853Hybrid, BouncingBallEndsInZenoBeforeTheAccumulationTime) {
  const BouncingBall ball;
  const double t_inf = ball.zeno_time(1.0, 0.0);
  IntegratorOptions o = tight(10.0);
  o.event_time_tol = 1e-15;
  o.accumulation_events = 0;  // rule 4 alone (rule 5: zeno_accumulation_test.cc)
  const auto r = integrate_dop853(ball, 0.0, {1.0, 0.0}, o);
  ASSERT_EQ(r.termination, Termination::Zeno) << r.message;
  EXPECT_TRUE(r.physical());
  // The 64 events in the window: t_n - t_{n-63} < 0.01 first holds for the n of the closed form.
  int n = o.zeno_events;
  while (ball.impact_time(1.0, 0.0, n) - ball.impact_time(1.0, 0.0, n - o.zeno_events + 1) >=
         o.zeno_window)
    ++n;
  std::printf(
      "[ measured ] Zeno after %zu impacts (closed form: %d) at t = %.12f, t_inf - t = "
      "%.2e; %ld steps\n",
      r.events.size(), n, r.t_final, t_inf - r.t_final, r.steps);
  EXPECT_EQ(static_cast<int>(r.events.size()), n);
  EXPECT_LT(r.t_final, t_inf);
  EXPECT_LT(t_inf - r.t_final, o.zeno_window);
  EXPECT_NEAR(r.t_final, ball.impact_time(1.0, 0.0, n), 1e-12);
  EXPECT_NE(r.message.find("zeno_window"), std::string::npos) << r.message;
}

TEST(Dop853Hybrid, TerminalGuardEndsTheRun) {
  const CeilingBall sys;  // ceiling at 3 m
  const double v0 = 10.0, tc = sys.ceiling_time(v0);
  const auto r = integrate_dop853(sys, 0.0, {0.0, v0}, tight(5.0));
  ASSERT_EQ(r.termination, Termination::Fell) << r.message;
  EXPECT_TRUE(r.physical());
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].guard, 0);
  EXPECT_NEAR(r.events[0].t, tc, 1e-13);
  EXPECT_EQ(r.events[1].guard, 1);
  EXPECT_NEAR(r.events[1].t, 2.0 * tc, 1e-13);
  EXPECT_EQ(r.events[1].x_plus, r.events[1].x_minus);
  EXPECT_EQ(r.t_final, r.events[1].t);
  EXPECT_NEAR(r.x_final[1], -v0, 1e-12);
  EXPECT_EQ(r.t.back(), r.t_final);
  EXPECT_NE(r.message.find("'floor'"), std::string::npos) << r.message;
}

TEST(Dop853Hybrid, SimultaneousGuardsTerminalWins) {
  TwoLevels sys;
  sys.l0 = sys.l1 = 1.0;  // the reset guard and the terminal guard at the same x
  const auto r = integrate_dop853(sys, 0.0, {0.0}, tight(5.0));
  ASSERT_EQ(r.termination, Termination::Fell) << r.message;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].guard, 1);
  EXPECT_NEAR(r.events[0].t, 1.0, 1e-13);
}

TEST(Dop853Hybrid, MaxEventsStopsBeforeTheNextEvent) {
  IntegratorOptions o = tight(20.0);
  o.max_events = 3;
  const auto r = integrate_dop853(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  EXPECT_EQ(r.termination, Termination::MaxEvents) << r.message;
  EXPECT_FALSE(r.physical());
  EXPECT_EQ(r.events.size(), 3u);
  EXPECT_NEAR(r.t_final, 3.5 * kPi, 1e-11);  // where the fourth would have fired
  EXPECT_NEAR(r.x_final[1], -1.0, 1e-10);    // its x_minus, not reset
  EXPECT_NE(r.message.find("max_events = 3"), std::string::npos) << r.message;
}

TEST(Dop853Hybrid, NonFiniteStateIsReported) {
  const auto r = integrate_dop853(NanFlow{}, 0.0, {0.0}, tight(2.0));
  EXPECT_EQ(r.termination, Termination::NonFiniteState) << r.message;
  EXPECT_FALSE(r.physical());
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
  EXPECT_LE(r.x_final[0], 0.5);
  EXPECT_GT(r.t_final, 0.5 - 1e-9);  // it crept up to where f stops being finite
  EXPECT_GT(r.rejected_steps, 0);

  NanFlow everywhere;
  everywhere.x_nan = -1.0;
  const auto s = integrate_dop853(everywhere, 0.0, {0.0}, tight(2.0));
  EXPECT_EQ(s.termination, Termination::NonFiniteState) << s.message;
  EXPECT_EQ(s.t_final, 0.0);
  EXPECT_EQ(s.steps, 0);
}

TEST(Dop853Hybrid, StepSizeUnderflowAndMaxSteps) {
  const auto r = integrate_dop853(BlowUp{}, 0.0, {1.0}, tight(2.0));
  EXPECT_EQ(r.termination, Termination::StepSizeUnderflow) << r.message;
  EXPECT_NEAR(r.t_final, 1.0, 1e-9);  // the blow-up time
  EXPECT_NE(r.message.find("h_min"), std::string::npos) << r.message;

  IntegratorOptions o = tight(10.0);
  o.max_steps = 5;
  const auto m = integrate_dop853(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  EXPECT_EQ(m.termination, Termination::MaxSteps) << m.message;
  EXPECT_EQ(m.steps + m.rejected_steps, 5);
  EXPECT_LT(m.t_final, 10.0);
}

TEST(Dop853Hybrid, ReachesTEndExactlyAndSamplesTheDenseOutput) {
  const double t_end = 1.2345678901234567;
  WallOscillator free_osc;
  free_osc.t_admissible = std::numeric_limits<double>::infinity();  // no events
  const auto r = integrate_dop853(free_osc, 0.0, {1.0, 0.0}, tight(t_end));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  EXPECT_EQ(r.t_final, t_end);
  EXPECT_EQ(r.t.back(), t_end);
  EXPECT_EQ(r.t.size(), static_cast<std::size_t>(r.steps) + 1);  // x0 and every step
  EXPECT_NEAR(r.x_final[0], std::cos(t_end), 1e-13);
  EXPECT_NEAR(r.x_final[1], -std::sin(t_end), 1e-13);
  EXPECT_GE(r.rhs_evaluations, 12 * r.steps);

  IntegratorOptions o = tight(4.0);
  o.output_dt = 0.1;
  const auto s = integrate_dop853(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  ASSERT_EQ(s.termination, Termination::ReachedTEnd) << s.message;
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.t.size(), 41u + 2u);  // 0, 0.1, ..., 4.0 and the two event states
  EXPECT_TRUE(std::is_sorted(s.t.begin(), s.t.end()));
  EXPECT_EQ(s.t.back(), 4.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    worst = std::max(worst, std::abs(s.x[k][0] - std::abs(std::cos(s.t[k]))));
  EXPECT_LT(worst, 1e-11);  // the global error at rtol 1e-12 (the interpolation adds less)
}

TEST(Dop853Hybrid, RisingGuardIgnoresFallingCrossings) {
  WallOscillator osc;
  osc.wall.direction = Direction::Rising;
  const auto r = integrate_dop853(osc, 0.0, {1.0, 0.0}, tight(5.0));
  ASSERT_GE(r.events.size(), 1u) << r.message;
  EXPECT_NEAR(r.events[0].t, 1.5 * kPi, 1e-11);  // x = cos t falls at pi/2, rises at 3 pi/2

  // One exact step of length 10 over both roots of (x - 1)(x - 3); only the rising one counts.
  IntegratorOptions o = tight(10.0);
  o.h_initial = 10.0;
  const auto s = integrate_dop853(DoubleCrossing{}, 0.0, {0.0}, o);
  ASSERT_EQ(s.termination, Termination::Fell) << s.message;
  EXPECT_EQ(s.steps, 1);
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_NEAR(s.events[0].t, 3.0, 1e-13);
}

TEST(Dop853Hybrid, TwoCrossingsInOneStepAreBothFound) {
  IntegratorOptions o = tight(10.0);
  o.h_initial = 10.0;  // the flows below are exact: the first step really is 10 s long
  // g = (x - 1)(x - 3) > 0 at both ends of the step [0, 10]: either root is seen inside it.
  DoubleCrossing either;
  either.spec.direction = Direction::Either;
  const auto a = integrate_dop853(either, 0.0, {0.0}, o);
  ASSERT_EQ(a.events.size(), 1u) << a.message;
  EXPECT_EQ(a.steps, 1);
  EXPECT_NEAR(a.events[0].t, 1.0, 1e-13);
  either.x_admissible = 2.0;  // the first is inadmissible: the search goes on in the same step
  const auto b = integrate_dop853(either, 0.0, {0.0}, o);
  ASSERT_EQ(b.events.size(), 1u) << b.message;
  EXPECT_EQ(b.steps, 1);
  EXPECT_NEAR(b.events[0].t, 3.0, 1e-13);
  // Two guards crossing in one step: the earlier fires, the later is found after the restart.
  const auto c = integrate_dop853(TwoLevels{}, 0.0, {0.0}, o);
  ASSERT_EQ(c.termination, Termination::Fell) << c.message;
  ASSERT_EQ(c.events.size(), 2u);
  EXPECT_EQ(c.events[0].guard, 0);
  EXPECT_NEAR(c.events[0].t, 1.0, 1e-13);
  EXPECT_NEAR(c.events[0].x_plus[0], 1.5, 1e-13);
  EXPECT_EQ(c.events[1].guard, 1);
  EXPECT_NEAR(c.events[1].t, 2.5, 1e-13);
}

TEST(Dop853Hybrid, InadmissibleCrossingIsSkipped) {
  WallOscillator osc;
  osc.t_admissible = 2.0;  // the crossing at pi/2 does not count
  const auto r = integrate_dop853(osc, 0.0, {1.0, 0.0}, tight(9.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 2.5 * kPi, 1e-11);  // the next falling crossing of cos t
}

TEST(Dop853Hybrid, SegmentStartRule) {
  // On the guard moving outward: fires at t0, then the reflected motion x = sin t comes back.
  const auto r = integrate_dop853(WallOscillator{}, 0.0, {0.0, -1.0}, tight(4.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].t, 0.0);
  EXPECT_NEAR(r.events[1].t, kPi, 1e-11);
  // On the guard moving inward: nothing at t0.
  const auto s = integrate_dop853(WallOscillator{}, 0.0, {0.0, 1.0}, tight(4.0));
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_NEAR(s.events[0].t, kPi, 1e-11);
  // A reset that leaves the state on its own guard moving outward does not fire that guard again
  // at the same instant (rule 2 excludes the guard that just fired): the identity reset at the
  // wall lets x = cos t pass through it, and the next falling crossing is at 5 pi / 2 > 4.
  WallOscillator identity;
  identity.reset_kind = WallOscillator::Reset::Identity;
  const auto z = integrate_dop853(identity, 0.0, {1.0, 0.0}, tight(4.0));
  EXPECT_EQ(z.termination, Termination::ReachedTEnd) << z.message;
  ASSERT_EQ(z.events.size(), 1u);
  EXPECT_NEAR(z.events[0].t, 0.5 * kPi, 1e-11);
  EXPECT_NEAR(z.x_final[0], std::cos(4.0), 1e-10);
}

TEST(Dop853Hybrid, BadInputThrowsInvalidArgument) {
  IntegratorOptions o = tight(1.0);
  EXPECT_THROW(integrate_dop853(WallOscillator{}, 2.0, {1.0, 0.0}, o), InvalidArgument);
  EXPECT_THROW(integrate_dop853(WallOscillator{}, 0.0, {std::nan(""), 0.0}, o), InvalidArgument);
  o.rtol = -1.0;
  EXPECT_THROW(integrate_dop853(WallOscillator{}, 0.0, {1.0, 0.0}, o), InvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// The smooth flow map.

TEST(Dop853Flow, JetFlowOfTheOscillatorIsTheRotation) {
  using J = ceres::Jet<double, 2>;
  WallOscillator osc;
  const IntegratorOptions o = tight(1.0);
  const std::array<J, 2> xj{J(0.3, 0), J(-0.8, 1)};
  FlowMapSummary sum;
  const double t1 = 2.5;
  const auto y = flow_map_dop853(osc, 0.0, xj, t1, o, &sum);
  ASSERT_TRUE(sum.ok()) << sum.message;
  const auto ex = WallOscillator::flow({0.3, -0.8}, t1);
  const double rot[2][2] = {{std::cos(t1), std::sin(t1)}, {-std::sin(t1), std::cos(t1)}};
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(y[i].a, ex[i], 1e-12);
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(y[i].v[j], rot[i][j], 1e-12) << i << "," << j;
  }
  // Backward from t1 returns to x0.
  const auto back = flow_map_dop853(osc, t1, std::array<double, 2>{y[0].a, y[1].a}, 0.0, o);
  EXPECT_NEAR(back[0], 0.3, 1e-12);
  EXPECT_NEAR(back[1], -0.8, 1e-12);
  // A failure throws without a summary and is reported with one.
  EXPECT_THROW(flow_map_dop853(BlowUp{}, 0.0, std::array<double, 1>{1.0}, 2.0, o), InternalError);
  flow_map_dop853(BlowUp{}, 0.0, std::array<double, 1>{1.0}, 2.0, o, &sum);
  EXPECT_EQ(sum.termination, Termination::StepSizeUnderflow) << sum.message;
}

}  // namespace
}  // namespace swc
