// tests/integrate/event_driver_test.cc — the one event driver (integrate/hybrid_lane.h): the
// integrators and the orbit maps follow one rule set. Each test pins a rule that the orbit maps
// and the integrators used to apply differently (or not at all).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "common/canonical_systems.h"
#include "swc/core/error.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/cvodes.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/orbits/event_map.h"
#include "swc/orbits/section_map.h"

namespace swc {
namespace {

using orbits::MapOptions;
using orbits::SectionStatus;

/// x'' = -x with the guard g = x in either direction and the reset (x, v) -> (-x, v): the mirror
/// puts the state back on the guard surface with the rounding of x_minus reflected, so the
/// post-reset value of g has the sign of the side it came from while the motion departs to the
/// other side. From (1, 0): x = cos t until pi/2, then (after the mirror) x = -sin(t - pi/2)...:
/// |x| = |cos t| and the events are at pi/2 + k pi.
struct MirrorOscillator {
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 1;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const {
    static const GuardSpec s{"zero", Direction::Either, GuardAction::Reset, Termination::Fell};
    return s;
  }
  template <class T>
  std::array<T, 2> rhs(const T&, const std::array<T, 2>& x) const {
    return {x[1], -x[0]};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 2>& x) const {
    return {x[0]};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int, const T&, const std::array<T, 2>& x) const {
    return {-x[0], x[1]};
  }
};

/// x' = t, guard g = x - 1 Rising, reset x -> 0: a time-dependent flow. From x0 at t = 0 the
/// first event is at t1 = sqrt(2 (1 - x0)), the second (x = (t^2 - t1^2)/2 = 1) at
/// t2 = sqrt(2 + t1^2) = sqrt(4 - 2 x0): dt2/dx0 = -1 / sqrt(4 - 2 x0), through t1 alone.
struct RampClock {
  static constexpr int kDim = 1;
  static constexpr int kMaxGuards = 1;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const {
    static const GuardSpec s{"one", Direction::Rising, GuardAction::Reset, Termination::Fell};
    return s;
  }
  template <class T>
  std::array<T, 1> rhs(const T& t, const std::array<T, 1>&) const {
    return {t};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 1>& x) const {
    return {x[0] - T(1.0)};
  }
  bool admissible(int, double, const std::array<double, 1>&) const { return true; }
  template <class T>
  std::array<T, 1> reset(int, const T&, const std::array<T, 1>& x) const {
    return {T(0.0) * x[0]};
  }
};

/// x''' = 6 from (x, x', x'') = (-1, 3, -6): x = (t - 1)^3, with the terminal guard
/// g = x - level, Rising. For level = 0 the guard crosses zero at t = 1 with zero rate (an
/// inflection: a crossing, but not a transversal one); for other levels the crossing at
/// t = 1 + cbrt(level) is transversal.
struct Cubic {
  static constexpr int kDim = 3;
  static constexpr int kMaxGuards = 1;
  double level = 0.0;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const {
    static const GuardSpec s{"level", Direction::Rising, GuardAction::Terminate, Termination::Fell};
    return s;
  }
  template <class T>
  std::array<T, 3> rhs(const T&, const std::array<T, 3>& x) const {
    return {x[1], x[2], T(6.0)};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 3>& x) const {
    return {x[0] - T(level)};
  }
  bool admissible(int, double, const std::array<double, 3>&) const { return true; }
  template <class T>
  std::array<T, 3> reset(int, const T&, const std::array<T, 3>& x) const {
    return x;
  }
};

/// A ball under gravity (x'' = -1) that bounces at the floor x = 0 with restitution e, and a
/// terminal guard "too_fast" g = v - v_max (Rising): the ball must never move up faster than
/// v_max. Dropped from x0 = 1 it reaches the floor at t = sqrt(2) with v = -sqrt(2), and the
/// bounce gives v = e sqrt(2). With e sqrt(2) > v_max the bounce leaves the state beyond the
/// guard without a crossing (v only decreases in flight): as a constraint the guard ends the run
/// at the bounce; as a plain guard it never fires and the ball bounces on to t_end.
struct BallUnderALimit {
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 2;
  double e = 1.0, v_max = 1.2;
  bool constraint = true;
  bool misuse = false;  // the floor (a reset guard) marked as a constraint: refused
  int num_guards() const { return 2; }
  const GuardSpec& guard(int i) const {
    static const GuardSpec bad_floor{"floor", Direction::Falling, GuardAction::Reset,
                                     Termination::Fell, true};
    if (misuse && i == 0) return bad_floor;
    static const GuardSpec floor{"floor", Direction::Falling, GuardAction::Reset,
                                 Termination::Fell};
    static const GuardSpec limit{"too_fast", Direction::Rising, GuardAction::Terminate,
                                 Termination::Fell, true};
    static const GuardSpec plain{"too_fast", Direction::Rising, GuardAction::Terminate,
                                 Termination::Fell, false};
    return i == 0 ? floor : constraint ? limit : plain;
  }
  template <class T>
  std::array<T, 2> rhs(const T&, const std::array<T, 2>& x) const {
    return {x[1], T(-1.0)};
  }
  template <class T>
  std::array<T, 2> guards(const T&, const std::array<T, 2>& x) const {
    return {x[0], x[1] - T(v_max)};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int, const T&, const std::array<T, 2>& x) const {
    return {x[0], T(-e) * x[1]};
  }
};

static_assert(DifferentiableSystem<MirrorOscillator>);
static_assert(DifferentiableSystem<RampClock>);
static_assert(DifferentiableSystem<BallUnderALimit>);
static_assert(DifferentiableSystem<testing::BouncingBall>);

IntegratorOptions tight(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.accumulation_events = 0;
  return o;
}

MapOptions map_tight(double t_max) {
  MapOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.t_max = t_max;
  return o;
}

TEST(EventDriver, EitherGuardLeavingItsSurfaceAfterAResetFiresOncePerCrossing) {
  // The post-reset rounding of g is on the side the motion comes from: read as the start side
  // it would be a crossing at once (repeatedly: Zeno). The driver counts the start as the side
  // the rate points to.
  const auto r = integrate_dop853(MirrorOscillator{}, 0.0, {1.0, 0.0}, tight(10.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_EQ(r.events.size(), 3u);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(r.events[k].t, std::numbers::pi * (0.5 + k), 1e-10) << "event " << k;
  // The section map of the same guard: the same next event after a reset.
  const std::array<double, 2> x_minus = r.events[0].x_minus;
  const auto s = orbits::section_map(MirrorOscillator{}, x_minus, 0, 2, map_tight(10.0));
  ASSERT_EQ(s.status, SectionStatus::Ok) << s.message;
  EXPECT_NEAR(s.period, 2.0 * std::numbers::pi, 1e-10);
}

TEST(EventDriver, OrbitMapEventTimeEqualsTheIntegratorsToTheLocationTolerance) {
  // One driver: the first-event map and a hybrid run locate the same crossing (the map then
  // refines it by one Newton step on the same dense output).
  const testing::CeilingBall ball;
  const std::array<double, 2> x0{0.0, 10.0};
  const auto r = integrate_dop853(ball, 0.0, x0, tight(5.0));
  ASSERT_GE(r.events.size(), 1u) << r.message;
  const auto ev = orbits::flow_to_event(ball, 0.0, x0, std::nullopt, map_tight(5.0));
  ASSERT_EQ(ev.status, SectionStatus::Ok) << ev.message;
  EXPECT_EQ(ev.guard, r.events[0].guard);
  EXPECT_NEAR(ev.t, r.events[0].t, 2e-13);
  EXPECT_NEAR(ev.t, ball.ceiling_time(10.0), 1e-12);
}

TEST(EventDriver, OrbitMapsClipTheLastStepAtTMax) {
  // A ball dropped from 1 m reaches the floor at t1 = sqrt(2 / g); its flow is a polynomial, so
  // the steps grow fast and the step that passes t_max = 0.99 t1 would also pass t1. No event
  // after t_max is accepted.
  const testing::BouncingBall ball;
  const double t1 = std::sqrt(2.0 / ball.g);
  const std::array<double, 2> x0{1.0, 0.0};
  const auto before = orbits::flow_to_event(ball, 0.0, x0, std::nullopt, map_tight(0.99 * t1));
  EXPECT_EQ(before.status, SectionStatus::NoEvent) << before.message;
  const auto after = orbits::flow_to_event(ball, 0.0, x0, std::nullopt, map_tight(1.01 * t1));
  ASSERT_EQ(after.status, SectionStatus::Ok) << after.message;
  EXPECT_NEAR(after.t, t1, 1e-13);
}

TEST(EventDriver, OrbitMapsTakeHMinFromTheOptions) {
  const testing::BouncingBall ball;
  MapOptions o = map_tight(5.0);
  o.h_min = 0.5;  // larger than any step this flow can take
  const auto ev =
      orbits::flow_to_event(ball, 0.0, std::array<double, 2>{1.0, 0.0}, std::nullopt, o);
  EXPECT_EQ(ev.status, SectionStatus::StepFailure) << ev.message;
  EXPECT_NE(ev.message.find("h_min"), std::string::npos) << ev.message;
  o.h_min = 0.0;
  EXPECT_THROW(orbits::flow_to_event(ball, 0.0, std::array<double, 2>{1.0, 0.0}, std::nullopt, o),
               InvalidArgument);
}

TEST(EventDriver, JetEventTimeCarriesTheStartTimeOfATimeDependentFlow) {
  using J = ceres::Jet<double, 1>;
  const double x0 = 0.3;
  const std::array<J, 1> xj{J(x0, 0)};
  // The first flow from x0 at t = 0, then the second from the reset state at the (Jet) event time.
  const auto e1 = orbits::flow_to_event(RampClock{}, 0.0, xj, std::nullopt, map_tight(10.0));
  ASSERT_EQ(e1.status, SectionStatus::Ok) << e1.message;
  const double t1 = std::sqrt(2.0 * (1.0 - x0));
  EXPECT_NEAR(e1.t.a, t1, 1e-12);
  EXPECT_NEAR(e1.t.v[0], -1.0 / t1, 1e-9);  // dt1/dx0
  const auto e2 = orbits::flow_to_event(RampClock{}, e1.t.a, RampClock{}.reset(0, e1.t, e1.x),
                                        std::optional<int>(0), map_tight(10.0), e1.t - J(e1.t.a));
  ASSERT_EQ(e2.status, SectionStatus::Ok) << e2.message;
  EXPECT_NEAR(e2.t.a, std::sqrt(4.0 - 2.0 * x0), 1e-12);
  EXPECT_NEAR(e2.t.v[0], -1.0 / std::sqrt(4.0 - 2.0 * x0), 1e-9);  // dt2/dx0, through t1
  // Without the start time's derivative the second flow would not depend on x0 at all.
  const auto e2_fixed = orbits::flow_to_event(RampClock{}, e1.t.a, RampClock{}.reset(0, e1.t, e1.x),
                                              std::optional<int>(0), map_tight(10.0));
  EXPECT_NEAR(e2_fixed.t.v[0], 0.0, 1e-12);
}

TEST(EventDriver, NonTransversalCrossingFailsTheEventTimeCheckInsteadOfReturningGarbage) {
  using J = ceres::Jet<double, 3>;
  const std::array<J, 3> xj{J(-1.0, 0), J(3.0, 1), J(-6.0, 2)};  // x = (t - 1)^3
  // Transversal: level -0.125 is reached at t = 0.5 with rate 0.75; dt*/dx0 = -1 / 0.75.
  Cubic transversal;
  transversal.level = -0.125;
  const auto ok = orbits::flow_to_event(transversal, 0.0, xj, std::nullopt, map_tight(3.0));
  ASSERT_EQ(ok.status, SectionStatus::Terminal) << ok.message;
  EXPECT_NEAR(ok.t.a, 0.5, 1e-13);
  EXPECT_NEAR(ok.t.v[0], -1.0 / 0.75, 1e-9);
  // Level 0 at the inflection t = 1: the rate vanishes there, dt*/dx0 would be infinite. The
  // refinement refuses it with its own status.
  const Cubic inflection;
  const auto bad = orbits::flow_to_event(inflection, 0.0, xj, std::nullopt, map_tight(3.0));
  EXPECT_EQ(bad.status, SectionStatus::EventTimeFailure) << bad.message;
  EXPECT_NE(bad.message.find("not transversal"), std::string::npos) << bad.message;
  // The integrator (no refinement) fires the same guard near t = 1: one rule for where it fires.
  const auto run = integrate_dop853(inflection, 0.0, {-1.0, 3.0, -6.0}, tight(3.0));
  EXPECT_EQ(run.termination, Termination::Fell) << run.message;
  EXPECT_NEAR(run.t_final, 1.0, 1e-4);
}

TEST(EventDriver, TheEarliestEventWinsOverATerminalGuardCrossedLaterInTheSameStep) {
  // x' = 1 with a reset guard at x = 1 and a terminal one at x = 1.001: the flow is linear, so
  // both crossings fall into one step (and one subinterval). The orbit maps once checked the
  // terminal ("fall") guard at the step's samples before the touchdown crossing, so a gait whose
  // hip would pass below the ground just after touchdown counted as fallen; the one driver takes
  // the earliest event.
  testing::TwoLevels sys;
  sys.l0 = 1.0;
  sys.l1 = 1.001;
  const auto ev =
      orbits::flow_to_event(sys, 0.0, std::array<double, 1>{0.0}, std::nullopt, map_tight(5.0));
  ASSERT_EQ(ev.status, SectionStatus::Ok) << ev.message;
  EXPECT_EQ(ev.guard, 0);
  EXPECT_NEAR(ev.t, 1.0, 1e-14);
  sys.l1 = 0.999;  // now the terminal guard comes first
  const auto fell =
      orbits::flow_to_event(sys, 0.0, std::array<double, 1>{0.0}, std::nullopt, map_tight(5.0));
  EXPECT_EQ(fell.status, SectionStatus::Terminal) << fell.message;
  EXPECT_NEAR(fell.t, 0.999, 1e-14);
}

TEST(EventDriver, AConstraintGuardLeftViolatedByAResetEndsTheRunThere) {
  // Every backend: DOP853 (scalar, batched lanes), CVODES, and the orbit maps from a start
  // beyond the constraint. A reset guard beyond zero at a segment start is not affected.
  const std::array<double, 2> x0{1.0, 0.0};
  const double t_bounce = std::sqrt(2.0);
  BallUnderALimit sys;
  const auto check_ends = [&](const HybridRunResult<2>& r, const char* what) {
    EXPECT_EQ(r.termination, Termination::Fell) << what << ": " << r.message;
    ASSERT_EQ(r.events.size(), 2u) << what;
    EXPECT_EQ(r.events[0].guard, 0) << what;
    EXPECT_EQ(r.events[1].guard, 1) << what;
    EXPECT_NEAR(r.events[0].t, t_bounce, 1e-9) << what;
    EXPECT_EQ(r.events[1].t, r.events[0].t) << what;  // at the bounce, not later
    EXPECT_EQ(r.t_final, r.events[0].t) << what;
    EXPECT_NEAR(r.x_final[1], std::sqrt(2.0), 1e-9) << what;
  };
  check_ends(integrate_dop853(sys, 0.0, x0, tight(10.0)), "dop853");
  IntegratorOptions cv = tight(10.0);
  cv.rtol = 1e-10;
  cv.atol = 1e-12;
  check_ends(integrate_cvodes(sys, 0.0, x0, cv), "cvodes");
  // With sensitivities: the run ends where the bounce left it, x+ = (0, e sqrt(v0^2 + 2 h)) from
  // x0 = (h, v0), so dx+/dx0 = [[0, 0], [e / sqrt(2 h), 0]] at (1, 0): no saltation of the
  // constraint, which was not crossed.
  const auto sens = integrate_cvodes_sensitivity(sys, 0.0, x0, cv);
  check_ends(sens, "cvodes with sensitivities");
  EXPECT_TRUE(sens.sensitivity_ok) << sens.sensitivity_message;
  EXPECT_NEAR(sens.dx_dx0(0, 0), 0.0, 1e-7);
  EXPECT_NEAR(sens.dx_dx0(0, 1), 0.0, 1e-7);
  EXPECT_NEAR(sens.dx_dx0(1, 0), 1.0 / std::sqrt(2.0), 1e-7);
  EXPECT_NEAR(sens.dx_dx0(1, 1), 0.0, 1e-7);
  BatchOptions bo;
  bo.integrator = tight(10.0);
  bo.integrator.record_events = true;
  bo.threads = 1;
  const std::vector<std::array<double, 2>> many(5, x0);
  for (const int width : {1, 4}) {
    bo.width = width;
    for (const auto& r : integrate_batch(sys, 0.0, std::span(many), bo).runs)
      check_ends(r, width == 1 ? "batch, width 1" : "batch, width 4");
  }

  // The same guard as a plain (crossing) guard never fires: v only falls in flight.
  sys.constraint = false;
  const auto plain = integrate_dop853(sys, 0.0, x0, tight(10.0));
  EXPECT_EQ(plain.termination, Termination::ReachedTEnd) << plain.message;
  ASSERT_GE(plain.events.size(), 3u);
  for (const auto& e : plain.events) EXPECT_EQ(e.guard, 0);

  // A bounce that keeps the constraint (e sqrt(2) < v_max) is not stopped.
  sys.constraint = true;
  sys.e = 0.8;
  const auto kept = integrate_dop853(sys, 0.0, x0, tight(3.0));
  EXPECT_EQ(kept.termination, Termination::ReachedTEnd) << kept.message;
  for (const auto& e : kept.events) EXPECT_EQ(e.guard, 0);

  // A start beyond the constraint ends at t0, in the integrators and in the orbit maps.
  sys.e = 1.0;
  const std::array<double, 2> fast{1.0, 1.5};
  const auto at_start = integrate_dop853(sys, 0.0, fast, tight(10.0));
  EXPECT_EQ(at_start.termination, Termination::Fell) << at_start.message;
  EXPECT_EQ(at_start.t_final, 0.0);
  const auto ev = orbits::flow_to_event(sys, 0.0, fast, std::nullopt, map_tight(10.0));
  EXPECT_EQ(ev.status, SectionStatus::EventAtStart) << ev.message;
  EXPECT_EQ(ev.guard, 1);
  EXPECT_EQ(ev.t, 0.0);

  // A reset guard marked as a constraint is a mistake in the system: refused, naming the guard.
  sys.misuse = true;
  EXPECT_THROW(integrate_dop853(sys, 0.0, x0, tight(10.0)), InvalidArgument);
}

TEST(EventDriver, FirstEventMapValidatesItsOptionsAndGuard) {
  const testing::BouncingBall ball;
  orbits::EventMapOptions o;
  const std::array<double, 2> x0{1.0, 0.0};
  EXPECT_THROW(orbits::first_event_map(ball, x0, 1, o), InvalidArgument);
  EXPECT_THROW(orbits::first_event_map(ball, x0, -1, o), InvalidArgument);
  o.rtol = -1.0;
  EXPECT_THROW(orbits::first_event_map(ball, x0, 0, o), InvalidArgument);
  o = orbits::EventMapOptions{};
  o.t_max = 0.0;
  EXPECT_THROW(orbits::first_event_map(ball, x0, 0, o), InvalidArgument);
  o = orbits::EventMapOptions{};
  const auto r = orbits::first_event_map(ball, x0, 0, o);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.t, std::sqrt(2.0 / ball.g), 1e-13);
  EXPECT_NEAR(r.x[1], ball.e * std::sqrt(2.0 * ball.g), 1e-12);  // v+ = -e v-
}

}  // namespace
}  // namespace swc
