// The CVODES backend: event location against an analytic answer, agreement with DOP853 on the
// compass biped, a stiff closed loop, the error paths and resource ownership.
#include "swc/integrate/cvodes.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "common/canonical_systems.h"
#include "swc/core/error.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/cvodes_solver.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::NanFlow;
using testing::WallOscillator;

/// The ball of these tests bounces with restitution 0.5.
struct BouncingBall : testing::BouncingBall {
  BouncingBall() { e = 0.5; }
};

IntegratorOptions tight(double t_end) {
  IntegratorOptions o;
  o.backend = Backend::Cvodes;
  o.t_end = t_end;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return o;
}

CompassSystemConfig swc_pd(double kp, double kd) {
  CompassSystemConfig c;
  c.model = CompassParams{2.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcPd;
  c.reset = ResetKind::Impact;
  c.qbar = 0.3;
  c.gains = SwcGains{kp, kd};
  return c;
}

// (1) Event times of x = |cos t| against pi/2 + k pi.
TEST(Cvodes, WallOscillatorEventTimesMatchTheAnalyticAnswer) {
  const WallOscillator sys;
  const auto r = integrate_cvodes(sys, 0.0, {1.0, 0.0}, tight(20.0 * kPi));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 20u);
  double worst_t = 0.0, worst_g = 0.0;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const auto& e = r.events[k];
    EXPECT_EQ(e.guard, 0);
    worst_t = std::max(worst_t, std::abs(e.t - WallOscillator::reflect_event_time(int(k))));
    // Located to event_time_tol on the computed solution: |g(x_minus)| <= |dg/dt| tol + roundoff.
    worst_g = std::max(worst_g, std::abs(e.x_minus[0]));
    EXPECT_LE(e.x_minus[0], 0.0);           // on the firing side of the Falling guard (rule 1)
    EXPECT_NEAR(e.x_minus[1], -1.0, 1e-8);  // BDF damps the amplitude by ~1e-10 per event
    EXPECT_EQ(e.x_plus[1], -e.x_minus[1]);
  }
  std::printf(
      "[ measured ] rtol 1e-12: max |t_k - (pi/2 + k pi)| = %.2e over 20 events to t = "
      "%.1f; max |g(x_minus)| = %.2e; %ld steps, %ld f evaluations\n",
      worst_t, 20 * kPi, worst_g, r.steps, r.rhs_evaluations);
  EXPECT_LT(worst_t, 2e-10);
  EXPECT_LT(worst_g, 2e-13);
  EXPECT_NEAR(r.x_final[0], 1.0, 1e-8);  // |cos(20 pi)|
  EXPECT_GT(r.steps, 0);
  EXPECT_GE(r.rhs_evaluations, r.steps);
}

// The loop locates every crossing on CVODES' interpolant to event_time_tol (the bracket's width;
// |dg/dt| = 1 here), from the default 1e-13 to a coarse 1e-9, always on the firing side.
TEST(Cvodes, EventStateLiesWithinTheLocationTolerance) {
  const WallOscillator sys;
  IntegratorOptions coarse = tight(20.0 * kPi);
  coarse.event_time_tol = 1e-9;
  for (const IntegratorOptions& o : {tight(20.0 * kPi), coarse}) {
    const auto r = integrate_cvodes(sys, 0.0, {1.0, 0.0}, o);
    ASSERT_EQ(r.events.size(), 20u);
    double worst = 0.0;
    for (const auto& e : r.events) {
      EXPECT_LE(std::abs(e.x_minus[0]), o.event_time_tol + 4e-16) << "t = " << e.t;
      EXPECT_LE(e.x_minus[0], 0.0) << "t = " << e.t;  // the firing side of the Falling wall
      worst = std::max(worst, std::abs(e.x_minus[0]));
    }
    std::printf("[ measured ] event_time_tol %.0e: max |g(x_minus)| = %.2e (t up to 62.8)\n",
                o.event_time_tol, worst);
  }
}

TEST(Cvodes, InadmissibleCrossingIsSkipped) {
  WallOscillator sys;
  sys.t_admissible = 2.0;  // the crossing at pi/2 does not count; x = cos t runs on below zero
  const auto r = integrate_cvodes(sys, 0.0, {1.0, 0.0}, tight(9.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 2.5 * kPi, 1e-10);  // the next Falling crossing of cos t
}

TEST(Cvodes, SegmentStartRuleFiresAtOnce) {
  const WallOscillator sys;
  const auto r = integrate_cvodes(sys, 0.0, {0.0, -1.0}, tight(4.0));  // on the guard, outward
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].t, 0.0);
  EXPECT_NEAR(r.events[1].t, kPi, 1e-10);
}

TEST(Cvodes, TerminalGuardEndsTheRun) {
  WallOscillator sys;
  sys.t_stop = 2.0;
  const auto r = integrate_cvodes(sys, 0.0, {1.0, 0.0}, tight(10.0));
  EXPECT_EQ(r.termination, Termination::Fell) << r.message;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[1].guard, 1);
  EXPECT_NEAR(r.t_final, 2.0, 1e-13);
  EXPECT_EQ(r.events[1].x_plus, r.events[1].x_minus);
  EXPECT_NEAR(r.x_final[0], std::abs(std::cos(2.0)), 1e-10);
}

TEST(Cvodes, MaxEventsAndZeno) {
  IntegratorOptions o = tight(12.0);
  o.max_events = 3;
  const auto r = integrate_cvodes(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  EXPECT_EQ(r.termination, Termination::MaxEvents) << r.message;
  EXPECT_EQ(r.events.size(), 3u);
  EXPECT_NEAR(r.t_final, 3.5 * kPi, 1e-10);  // where the fourth would have fired

  IntegratorOptions z = tight(5.0);
  z.zeno_events = 8;
  z.accumulation_events = 0;  // rule 4 alone (rule 5: zeno_accumulation_test.cc)
  const auto b = integrate_cvodes(BouncingBall{}, 0.0, {1.0, 0.0}, z);
  EXPECT_EQ(b.termination, Termination::Zeno) << b.message;
  const double t_inf = std::sqrt(2.0 / 9.81) * 3.0;  // (1 + e) / (1 - e) times the first fall
  EXPECT_LT(b.t_final, t_inf);
  EXPECT_GT(b.t_final, t_inf - 0.02);
}

TEST(Cvodes, DenseOutputSamples) {
  IntegratorOptions o = tight(4.0);
  o.output_dt = 0.1;
  const auto r = integrate_cvodes(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.t.size(), 41u + 2u);  // 0, 0.1, ..., 4.0 and the two event states
  for (std::size_t k = 0; k < r.t.size(); ++k)
    EXPECT_NEAR(r.x[k][0], std::abs(std::cos(r.t[k])), 1e-10) << "t = " << r.t[k];
  EXPECT_TRUE(std::is_sorted(r.t.begin(), r.t.end()));
  EXPECT_EQ(r.t.back(), 4.0);
}

// (2) CVODES and DOP853 on the SWC-PD closed loop with impacts.
TEST(Cvodes, AgreesWithDop853OnTheSwcPdCompass) {
  const CompassSystem sys(swc_pd(400.0, 40.0));
  const std::array<double, 4> x0{-0.3, 0.3, 2.0, -2.0};
  IntegratorOptions o = tight(3.0);
  const auto c = integrate_cvodes(sys, 0.0, x0, o);
  o.backend = Backend::Dop853;
  const auto d = integrate_dop853(sys, 0.0, x0, o);
  ASSERT_EQ(c.termination, d.termination) << c.message << " / " << d.message;
  ASSERT_EQ(c.events.size(), d.events.size());
  ASSERT_GE(c.events.size(), 3u);
  double dt = 0.0, dx = 0.0;
  for (std::size_t k = 0; k < c.events.size(); ++k) {
    EXPECT_EQ(c.events[k].guard, d.events[k].guard) << "event " << k;
    dt = std::max(dt, std::abs(c.events[k].t - d.events[k].t));
  }
  for (int i = 0; i < 4; ++i) dx = std::max(dx, std::abs(c.x_final[i] - d.x_final[i]));
  std::printf(
      "[ measured ] SWC-PD, %zu events to t = 3: max |dt_event| = %.2e, max |dx_final| = "
      "%.2e; CVODES %ld steps / %ld f, DOP853 %ld steps / %ld f\n",
      c.events.size(), dt, dx, c.steps, c.rhs_evaluations, d.steps, d.rhs_evaluations);
  // Measured 2.6e-10 and 2.8e-9, nearly all of it CVODES' own global error: against DOP853 at
  // rtol 1e-14, DOP853 at rtol 1e-12 is off by 6e-13 (event times), CVODES by 2.6e-10.
  EXPECT_LT(dt, 2e-9);
  EXPECT_LT(dx, 2e-8);
}

// Every CVODES configuration (BDF or Adams, Newton or fixed-point iteration) is the same hybrid
// run to its tolerance: events, terminations and the final state against DOP853 at rtol 1e-13.
// Fixed-point iteration evaluates no Jacobian.
TEST(Cvodes, AdamsAndFixedPointIterationAgreeWithDop853) {
  const CompassSystem sys(swc_pd(400.0, 40.0));
  const std::array<double, 4> x0{-0.3, 0.3, 2.0, -2.0};
  IntegratorOptions o = tight(3.0);
  o.backend = Backend::Dop853;
  o.rtol = 1e-13;
  o.atol = 1e-15;
  const auto d = integrate_dop853(sys, 0.0, x0, o);
  o = tight(3.0);
  for (const CvodesSolver s : {CvodesSolver{CvodesMethod::Bdf, CvodesIteration::Newton},
                               CvodesSolver{CvodesMethod::Adams, CvodesIteration::Newton},
                               CvodesSolver{CvodesMethod::Adams, CvodesIteration::FixedPoint},
                               CvodesSolver{CvodesMethod::Bdf, CvodesIteration::FixedPoint}}) {
    const auto c = integrate_cvodes(sys, 0.0, x0, o, s);
    const std::string name = std::string(to_string(s.method)) + "/" + to_string(s.iteration);
    ASSERT_EQ(c.termination, d.termination) << name << ": " << c.message;
    ASSERT_EQ(c.events.size(), d.events.size()) << name;
    double dx = std::abs(c.t_final - d.t_final);
    for (int i = 0; i < 4; ++i) dx = std::max(dx, std::abs(c.x_final[i] - d.x_final[i]));
    for (std::size_t k = 0; k < c.events.size(); ++k) {
      EXPECT_EQ(c.events[k].guard, d.events[k].guard) << name << " event " << k;
      dx = std::max(dx, std::abs(c.events[k].t - d.events[k].t));
    }
    std::printf("[ measured ] %-18s rtol 1e-12: max error %.2e, %ld steps, %ld f\n", name.c_str(),
                dx, c.steps, c.rhs_evaluations);
    EXPECT_LT(dx, 2e-8) << name;
    EXPECT_GT(c.steps, 0);
  }
}

// (3) A stiff closed loop. With Kp = 1e5, Kd = 1e4 the output loop y = q1 + q2 has eigenvalues
// near -Kp/Kd = -10 /s and -c Kd ~ -2.5e5 /s (c = d(ydd)/d(tau)), so an explicit Runge-Kutta
// method, stable only for h |lambda| up to a few units, needs ~1e5 steps for 2.5 s. BDF needs a
// few thousand, most of them spent re-starting at order 1 after each of the impacts.
TEST(Cvodes, StiffHighGainLoopCompletesWithFewSteps) {
  const CompassSystem sys(swc_pd(1e5, 1e4));
  const std::array<double, 4> x0{-0.3, 0.3, 2.0, -2.0};
  Eigen::Matrix4d jac;
  erase(sys).jacobian(0.0, x0.data(), jac.data());  // column-major, as Eigen stores it
  const double lambda_max = jac.eigenvalues().cwiseAbs().maxCoeff();
  IntegratorOptions o;
  o.t_end = 2.5;  // the closed loop comes to rest in double support (Zeno) at t ~ 2.86
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.record_trajectory = false;
  const auto r = integrate_cvodes(sys, 0.0, x0, o);
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_GE(r.events.size(), 5u);
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const auto& e = r.events[k];
    EXPECT_EQ(e.guard, static_cast<int>(k % 2)) << "event " << k;  // rocking: exchange+, -, ...
    EXPECT_NEAR(std::abs(e.x_minus[0]), 0.3, 1e-9);                // on |q1| = qbar
    EXPECT_NEAR(e.x_minus[0] + e.x_minus[1], 0.0, 1e-3);           // the output is held at 0
    if (k > 0) {
      EXPECT_GT(e.t - r.events[k - 1].t, 0.05) << "event " << k;
    }
  }
  const double explicit_steps = o.t_end * lambda_max / 4.0;
  std::printf(
      "[ measured ] stiff SWC-PD (Kp 1e5, Kd 1e4): |lambda|max = %.2e /s; %zu events, "
      "%ld steps, %ld f evaluations to t = %.1f (explicit: ~%.0e steps)\n",
      lambda_max, r.events.size(), r.steps, r.rhs_evaluations, o.t_end, explicit_steps);
  EXPECT_GT(lambda_max, 1e5);
  EXPECT_LT(static_cast<double>(r.steps), explicit_steps / 20.0);
  const auto d = integrate_dop853(sys, 0.0, x0, o);  // the explicit method, for the record
  ASSERT_EQ(d.termination, Termination::ReachedTEnd) << d.message;
  ASSERT_EQ(d.events.size(), r.events.size());
  double dt = 0.0;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    EXPECT_EQ(d.events[k].guard, r.events[k].guard);
    dt = std::max(dt, std::abs(d.events[k].t - r.events[k].t));
  }
  std::printf(
      "[ measured ] stiff SWC-PD, DOP853: %ld steps, %ld f evaluations; max |dt_event| "
      "= %.2e at rtol 1e-8\n",
      d.steps, d.rhs_evaluations, dt);
  EXPECT_LT(10 * r.steps, d.steps);
  EXPECT_LT(dt, 1e-5);
}

// (4) A non-finite right-hand side ends the run with NonFiniteState and a message.
TEST(Cvodes, NanRightHandSideIsReportedNotFatal) {
  IntegratorOptions o = tight(2.0);
  const auto r = integrate_cvodes(NanFlow{}, 0.0, {0.0}, o);
  EXPECT_EQ(r.termination, Termination::NonFiniteState) << r.message;
  EXPECT_FALSE(r.physical());
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("CV_"), std::string::npos) << r.message;
  EXPECT_LE(r.x_final[0], 0.5 + 1e-12);
  EXPECT_GT(r.t_final, 0.3);

  NanFlow everywhere;
  everywhere.x_nan = -1.0;
  const auto s = integrate_cvodes(everywhere, 0.0, {0.0}, o);
  EXPECT_EQ(s.termination, Termination::NonFiniteState) << s.message;
  EXPECT_NE(s.message.find("CV_FIRST_RHSFUNC_ERR"), std::string::npos) << s.message;
  EXPECT_EQ(s.t_final, 0.0);
}

TEST(Cvodes, BadInputThrowsInvalidArgument) {
  IntegratorOptions o = tight(1.0);
  EXPECT_THROW(integrate_cvodes(WallOscillator{}, 2.0, {1.0, 0.0}, o), InvalidArgument);
  EXPECT_THROW(integrate_cvodes(WallOscillator{}, 0.0, {std::nan(""), 0.0}, o), InvalidArgument);
  o.h_max = 1e-15;  // below h_min
  EXPECT_THROW(integrate_cvodes(WallOscillator{}, 0.0, {1.0, 0.0}, o), InvalidArgument);
  o.rtol = -1.0;
  EXPECT_THROW(integrate_cvodes(WallOscillator{}, 0.0, {1.0, 0.0}, o), InvalidArgument);
}

/// x' = 1 below x = 1 and -1 above: a sliding mode no smooth step can follow.
struct SlidingFlow : NanFlow {
  template <class T>
  std::array<T, 1> rhs(const T&, const std::array<T, 1>& x) const {
    return {x[0] < T(1.0) ? T(1.0) : T(-1.0)};
  }
};

TEST(Cvodes, StepSizeUnderflowIsReported) {
  IntegratorOptions o = tight(3.0);
  o.h_min = 1e-8;
  const auto r = integrate_cvodes(SlidingFlow{}, 0.0, {0.0}, o);
  EXPECT_EQ(r.termination, Termination::StepSizeUnderflow) << r.message;
  EXPECT_NE(r.message.find("CV_"), std::string::npos) << r.message;
  EXPECT_NEAR(r.t_final, 1.0, 1e-3);
  EXPECT_NEAR(r.x_final[0], 1.0, 1e-3);
}

/// x' = 1; the rhs throws once t > 0.5.
struct ThrowingFlow : NanFlow {
  template <class T>
  std::array<T, 1> rhs(const T& t, const std::array<T, 1>&) const {
    if (t > T(0.5)) throw std::runtime_error("model failure");
    return {T(1.0)};
  }
};

TEST(Cvodes, ExceptionsFromTheSystemPropagate) {
  EXPECT_THROW(integrate_cvodes(ThrowingFlow{}, 0.0, {0.0}, tight(1.0)), std::runtime_error);
}

long resident_kib() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * 4;  // 4 KiB pages
}

// (5) Every SUNDIALS handle is owned: a thousand runs leave the resident size flat.
TEST(Cvodes, ThousandRunsDoNotLeak) {
  IntegratorOptions o;
  o.t_end = 2.0;
  o.rtol = 1e-6;
  o.atol = 1e-8;
  for (int k = 0; k < 50; ++k) integrate_cvodes(WallOscillator{}, 0.0, {1.0, 0.0}, o);
  const long before = resident_kib();
  int events = 0;
  for (int k = 0; k < 1000; ++k)
    events +=
        static_cast<int>(integrate_cvodes(WallOscillator{}, 0.0, {1.0, 0.0}, o).events.size());
  const long growth = resident_kib() - before;
  EXPECT_EQ(events, 1000);
#ifndef __SANITIZE_ADDRESS__  // ASan's quarantine holds freed memory; LeakSanitizer checks instead
  EXPECT_LT(growth, 1024) << "resident size grew by " << growth << " KiB over 1000 runs";
#endif
}

}  // namespace
}  // namespace swc
