// tests/integrate/event_conformance_test.cc — one event rule set, every backend: the same
// canonical systems (tests/common/canonical_systems.h, the compass of Fig. 5) run on scalar
// DOP853, the batched integrator at every SIMD width the machine runs, the DOP853 lane on
// ceres::Jet states (the arithmetic of the Jet maps), and CVODES (BDF, and Adams with
// fixed-point iteration). Every backend must fire the same guards in the same order, end the same
// way, and reach the closed-form event times and states within its own tolerance (DOP853 at
// rtol 1e-12: 1e-10; CVODES, whose global error is the larger: 1e-8). The cases: plain resets, a
// start on a guard surface (departing, firing at once, an Either guard that a reset leaves on
// its surface), simultaneous guards (rule 3), an inadmissible crossing skipped, a terminal
// guard, the Zeno accumulation at L+ (rule 5) of the bouncing ball and of the compass, and the
// one grazing threshold.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "common/canonical_systems.h"
#include "common/simd_widths.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/cvodes.h"
#include "swc/integrate/cvodes_solver.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/models/compass.h"
#include "swc/orbits/section_map.h"

namespace swc {
namespace {

constexpr double kPi = std::numbers::pi;
using testing::BouncingBall;
using testing::CeilingBall;
using testing::TwoLevels;
using testing::WallOscillator;

// ---------------------------------------------------------------------------------------------
// The backends. Each runs a hybrid system from (t0, x0) with the options given and returns the
// HybridRunResult of its values; `tol` is its tolerance on event times and states at the
// options of these tests (rtol 1e-12), `why_not` says why it cannot run here ("" when it can).

struct Dop853Scalar {
  static constexpr double kTol = 1e-10;
  static const char* why_not() { return ""; }
  template <class Sys>
  static HybridRunResult<Sys::kDim> run(const Sys& sys, const std::array<double, Sys::kDim>& x0,
                                        const IntegratorOptions& opt) {
    return integrate_dop853(sys, 0.0, x0, opt);
  }
};

/// The batched integrator at width W, the run in one lane beside lanes of other starts (the
/// same x0 with its first component shifted), so that the lane logic runs among neighbours.
template <int W>
struct Dop853Batch {
  static constexpr double kTol = 1e-10;
  static const char* why_not() {
    if (const char* w = testing::width_unavailable(W); *w != '\0') return w;
    return testing::cpu_width_unavailable(W);
  }
  template <class Sys>
  static HybridRunResult<Sys::kDim> run(const Sys& sys, const std::array<double, Sys::kDim>& x0,
                                        const IntegratorOptions& opt) {
    std::vector<std::array<double, Sys::kDim>> starts(W, x0);
    for (int l = 1; l < W; ++l) starts[l][0] += 1e-3 * l;
    BatchOptions bo;
    bo.integrator = opt;
    bo.width = W;
    bo.threads = 1;
    const auto r =
        integrate_batch(sys, 0.0, std::span<const std::array<double, Sys::kDim>>(starts), bo);
    EXPECT_EQ(r.width, W);
    return r.runs[0];
  }
};

/// The DOP853 lane on Jet states (the derivative routes' arithmetic; every decision on the value
/// part): the values of a full hybrid run, resets included.
struct Dop853Jet {
  static constexpr double kTol = 1e-10;
  static const char* why_not() { return ""; }
  template <class Sys>
  static HybridRunResult<Sys::kDim> run(const Sys& sys, const std::array<double, Sys::kDim>& x0,
                                        const IntegratorOptions& opt) {
    constexpr int n = Sys::kDim;
    using J = ceres::Jet<double, n>;
    std::array<J, n> xj;
    for (int k = 0; k < n; ++k) xj[k] = J(x0[k], k);
    opt.validate();
    dop853::HybridLane<Sys, J> lane(sys, opt, 0.0, xj);
    dop853::run_lane(lane, sys, opt);
    return lane.take_result();
  }
};

template <CvodesMethod kMethod, CvodesIteration kIteration>
struct Cvodes {
  static constexpr double kTol = 1e-8;
  static const char* why_not() { return ""; }
  template <class Sys>
  static HybridRunResult<Sys::kDim> run(const Sys& sys, const std::array<double, Sys::kDim>& x0,
                                        const IntegratorOptions& opt) {
    return integrate_cvodes(sys, 0.0, x0, opt, CvodesSolver{kMethod, kIteration});
  }
};

struct Names {
  template <class B>
  static std::string GetName(int) {
    if constexpr (std::is_same_v<B, Dop853Scalar>) return "Dop853Scalar";
    if constexpr (std::is_same_v<B, Dop853Batch<4>>) return "Dop853BatchWidth4";
    if constexpr (std::is_same_v<B, Dop853Batch<8>>) return "Dop853BatchWidth8";
    if constexpr (std::is_same_v<B, Dop853Jet>) return "Dop853Jet";
    if constexpr (std::is_same_v<B, Cvodes<CvodesMethod::Bdf, CvodesIteration::Newton>>)
      return "CvodesBdf";
    return "CvodesAdamsFixedPoint";
  }
};

using Backends = ::testing::Types<Dop853Scalar, Dop853Batch<4>, Dop853Batch<8>, Dop853Jet,
                                  Cvodes<CvodesMethod::Bdf, CvodesIteration::Newton>,
                                  Cvodes<CvodesMethod::Adams, CvodesIteration::FixedPoint>>;

template <class B>
class EventConformance : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* why = B::why_not(); *why != '\0') GTEST_SKIP() << why;
  }
};
TYPED_TEST_SUITE(EventConformance, Backends, Names);

IntegratorOptions tight(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return o;
}

/// The events of r are exactly `guards`, in order, at `times` within tol.
template <int N>
void ExpectEvents(const HybridRunResult<N>& r, const std::vector<int>& guards,
                  const std::vector<double>& times, double tol) {
  ASSERT_EQ(r.events.size(), guards.size()) << r.message;
  for (std::size_t k = 0; k < guards.size(); ++k) {
    EXPECT_EQ(r.events[k].guard, guards[k]) << "event " << k;
    EXPECT_NEAR(r.events[k].t, times[k], tol) << "event " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Resets and restarts.

// x'' = -x with an elastic wall at x = 0 (Falling): x = |cos t|, events at pi/2 + k pi, each
// leaving the state on the wall moving away from it (a restart on its surface, rule 2's sides).
TYPED_TEST(EventConformance, WallReflectionsAtTheClosedFormTimes) {
  const auto r = TypeParam::run(WallOscillator{}, {1.0, 0.0}, tight(10.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ExpectEvents(r, {0, 0, 0}, {kPi / 2, 3 * kPi / 2, 5 * kPi / 2}, TypeParam::kTol);
  for (const auto& e : r.events) {
    EXPECT_NEAR(e.x_minus[0], 0.0, TypeParam::kTol);
    EXPECT_NEAR(e.x_minus[1], -1.0, TypeParam::kTol);
    EXPECT_NEAR(e.x_plus[1], 1.0, TypeParam::kTol);
  }
  EXPECT_EQ(r.t_final, 10.0);
  EXPECT_NEAR(r.x_final[0], std::abs(std::cos(10.0)), TypeParam::kTol);
}

// Either direction: the reflection leaves g = x at +-1e-17 or 0 while the motion departs; the
// start counts as the side the rate points to, so every contact fires once, never twice.
TYPED_TEST(EventConformance, EitherGuardLeftOnItsSurfaceByAResetFiresOncePerContact) {
  WallOscillator sys;
  sys.wall.direction = Direction::Either;
  const auto r = TypeParam::run(sys, {1.0, 0.0}, tight(20.0 * kPi - 0.5));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  std::vector<int> guards(20, 0);
  std::vector<double> times;
  for (int k = 0; k < 20; ++k) times.push_back(WallOscillator::reflect_event_time(k));
  ExpectEvents(r, guards, times, 10 * TypeParam::kTol);  // 20 events: the global error grows
}

// A start on the guard surface moving towards its non-firing side: no event at t0, and the
// return at pi (x = sin t) is a crossing.
TYPED_TEST(EventConformance, StartOnTheSurfaceDepartingFiresAtTheReturn) {
  const auto r = TypeParam::run(WallOscillator{}, {0.0, 1.0}, tight(4.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ExpectEvents(r, {0}, {kPi}, TypeParam::kTol);
}

// A start on the surface moving in the firing direction fires at once (rule 2), whatever the sign
// of the rounded value (-1e-17 for a Rising guard); after the reflection the state departs.
TYPED_TEST(EventConformance, StartOnTheSurfaceMovingOutwardFiresAtOnce) {
  WallOscillator rising;
  rising.wall.direction = Direction::Rising;
  const auto r = TypeParam::run(rising, {-1e-17, 1.0}, tight(4.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ExpectEvents(r, {0, 0}, {0.0, kPi}, TypeParam::kTol);
  EXPECT_EQ(r.events[0].t, 0.0);
  EXPECT_EQ(r.events[0].x_plus[1], -1.0);
}

// A reset that leaves the state on its own guard moving on (the identity): the guard just reset
// is excluded from rule 2 and counts as departing, so the motion passes through: x = cos t with
// events at every downward zero, pi/2 + 2 k pi.
TYPED_TEST(EventConformance, IdentityResetPassesThroughItsGuard) {
  WallOscillator sys;
  sys.reset_kind = WallOscillator::Reset::Identity;
  const auto r = TypeParam::run(sys, {1.0, 0.0}, tight(10.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ExpectEvents(r, {0, 0}, {kPi / 2, 5 * kPi / 2}, TypeParam::kTol);
  EXPECT_NEAR(r.x_final[0], std::cos(10.0), TypeParam::kTol);
}

// ---------------------------------------------------------------------------------------------
// Rules 1 and 3.

// Two guards at the same time: the terminal one wins (rule 3), whichever index it has.
TYPED_TEST(EventConformance, SimultaneousGuardsTheTerminalOneWins) {
  TwoLevels levels;  // reset guard 0 and terminal guard 1 both at x = 2
  levels.l0 = levels.l1 = 2.0;
  const auto a = TypeParam::run(levels, {0.0}, tight(5.0));
  EXPECT_EQ(a.termination, Termination::Fell) << a.message;
  ExpectEvents(a, {1}, {2.0}, TypeParam::kTol);
  // The wall (reset, 0) and the stop (terminal, 1) both at pi/2: simultaneous to event_time_tol,
  // here 1e-9 (above every backend's error in the wall's crossing time).
  WallOscillator wall;
  wall.t_stop = kPi / 2;
  IntegratorOptions o = tight(5.0);
  o.event_time_tol = 1e-9;
  const auto b = TypeParam::run(wall, {1.0, 0.0}, o);
  EXPECT_EQ(b.termination, Termination::Fell) << b.message;
  ExpectEvents(b, {1}, {kPi / 2}, o.event_time_tol + TypeParam::kTol);
  EXPECT_NEAR(b.x_final[0], 0.0, o.event_time_tol + TypeParam::kTol);
}

// The earliest event wins over a terminal guard later in the run, and a reset moves the state off
// its guard (TwoLevels: the reset at x = 1 jumps by 0.5, the terminal level 3 at t = 2.5).
TYPED_TEST(EventConformance, ResetThenTerminalGuard) {
  const auto r = TypeParam::run(TwoLevels{}, {0.0}, tight(5.0));
  EXPECT_EQ(r.termination, Termination::Fell) << r.message;
  ExpectEvents(r, {0, 1}, {1.0, 2.5}, TypeParam::kTol);
  EXPECT_NEAR(r.x_final[0], 3.0, TypeParam::kTol);
}

// An inadmissible crossing is skipped: the wall counts only after t = 3, so x = cos t runs through
// it at pi/2 and the first event is the next downward zero, 5 pi/2.
TYPED_TEST(EventConformance, InadmissibleCrossingIsSkipped) {
  WallOscillator sys;
  sys.t_admissible = 3.0;
  const auto r = TypeParam::run(sys, {1.0, 0.0}, tight(9.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ExpectEvents(r, {0}, {5 * kPi / 2}, TypeParam::kTol);
}

// A terminal guard ends the run at its event, after a reset guard's event: the ball thrown up at
// 10 m/s hits the ceiling at 3 m, and by symmetry the floor at twice that time, with speed 10.
TYPED_TEST(EventConformance, TerminalGuardEndsTheRun) {
  const CeilingBall ball;
  const auto r = TypeParam::run(ball, {0.0, 10.0}, tight(5.0));
  EXPECT_EQ(r.termination, Termination::Fell) << r.message;
  const double tc = ball.ceiling_time(10.0);
  ExpectEvents(r, {0, 1}, {tc, 2 * tc}, TypeParam::kTol);
  EXPECT_NEAR(r.t_final, 2 * tc, TypeParam::kTol);
  EXPECT_NEAR(r.x_final[1], -10.0, 10 * TypeParam::kTol);
}

// ---------------------------------------------------------------------------------------------
// The accumulation at L+ (rule 5).

// The bouncing ball: the impacts at t_k of the closed form, and the run stops at L+ with the
// accumulation time t_inf. The extrapolation amplifies the event times' error by about
// 1 / (1 - e)^2 = 25 (zeno_accumulation_test.cc).
TYPED_TEST(EventConformance, BouncingBallStopsAtTheAccumulationTime) {
  const BouncingBall ball;
  IntegratorOptions o = tight(10.0);
  o.atol = 1e-12;
  const auto r = TypeParam::run(ball, {1.0, 0.0}, o);
  ASSERT_EQ(r.termination, Termination::StoppedAtLimitSet) << r.message;
  ASSERT_GE(r.events.size(), 9u);
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    EXPECT_EQ(r.events[k].guard, 0);
    EXPECT_NEAR(r.events[k].t, ball.impact_time(1.0, 0.0, static_cast<int>(k) + 1),
                10 * TypeParam::kTol)
        << "impact " << k + 1;
  }
  const double t_inf = ball.zeno_time(1.0, 0.0);
  EXPECT_NEAR(r.accumulation_time, t_inf, 25 * 10 * TypeParam::kTol);
  EXPECT_NEAR(r.accumulation_ratio, ball.e, 25 * 10 * TypeParam::kTol);
  EXPECT_LT(r.t_final, t_inf);
}

CompassSystem Fig5Exact() {
  CompassSystemConfig c;
  c.model = {5.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcExact;
  c.reset = ResetKind::Impact;
  c.qbar = 0.2;
  return CompassSystem(c);
}

// The compass of Fig. 5 under exact SWC with impacts (Theorem 3.2): it starts on the exchange
// surface moving outward (rule 2 fires the first exchange at t0), the exchanges accumulate near
// L+, each one leaving the other exchange guard on its surface (a restart departing from it),
// and the run stops at L+ (rule 5). Every backend: the same exchanges (guard by guard) up to the
// stop, and the same accumulation time as scalar DOP853 within the backend's tolerance; the
// accumulation state on L+ = (+-qbar, -+qbar, 0, 0).
TYPED_TEST(EventConformance, CompassExchangesAccumulateAtLPlus) {
  const CompassSystem sys = Fig5Exact();
  const auto x0 = compass::to_velocity(sys.model(), State4<double>{0.2, -0.2, 1.2, -0.2});
  IntegratorOptions o = tight(20.0);
  o.atol = 1e-12;
  const auto ref = integrate_dop853(sys, 0.0, x0, o);
  ASSERT_EQ(ref.termination, Termination::StoppedAtLimitSet) << ref.message;
  const auto r = TypeParam::run(sys, x0, o);
  ASSERT_EQ(r.termination, Termination::StoppedAtLimitSet) << r.message;
  EXPECT_EQ(r.events[0].t, 0.0);  // rule 2 at t0
  // The exchanges alternate between the two guards; near the stop the intervals shrink below
  // the backends' differences, so both runs are compared on the common prefix of events whose
  // interval is still above 1e-4 s.
  const std::size_t n = std::min(r.events.size(), ref.events.size());
  std::size_t compared = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0 && ref.events[k].t - ref.events[k - 1].t < 1e-4) break;
    EXPECT_EQ(r.events[k].guard, ref.events[k].guard) << "event " << k;
    EXPECT_NEAR(r.events[k].t, ref.events[k].t, 100 * TypeParam::kTol) << "event " << k;
    ++compared;
  }
  EXPECT_GE(compared, 10u);
  // The accumulation time: DOP853's and CVODES' differ by the global error of the event times
  // amplified by the extrapolation (zeno_accumulation_test.cc: 1e-6 between the backends).
  EXPECT_NEAR(r.accumulation_time, ref.accumulation_time,
              TypeParam::kTol == Dop853Scalar::kTol ? 1e-9 : 1e-6);
  EXPECT_NEAR(std::abs(r.accumulation_state[0]), 0.2, 1e-9);
  EXPECT_NEAR(r.accumulation_state[0] + r.accumulation_state[1], 0.0, 1e-9);
  EXPECT_NEAR(r.accumulation_state[2], 0.0, 1e-6);
  EXPECT_NEAR(r.accumulation_state[3], 0.0, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// The one grazing threshold (event_rules.h, kGrazingTol): where a derivative is taken through an
// event, DOP853's event-time refinement (the Jet maps) and CVODES' sensitivities make the same
// call on the same crossing.

/// x' = 1, y' = k: a flow at the angle atan(1 / k) to the guard surface x = 0.5 (g = x - 0.5,
/// Rising, terminal), crossed at t = 0.5 with gdot = 1 and |grad g| |f| = sqrt(1 + k^2): the
/// cosine 1 / sqrt(1 + k^2) against kGrazingTol = 1e-10. The flow is linear, so every backend
/// computes it exactly and the call cannot depend on a backend's error.
struct ShearFlow {
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 1;
  double k = 1.0;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const {
    static const GuardSpec s{"x_half", Direction::Rising, GuardAction::Terminate,
                             Termination::Fell};
    return s;
  }
  template <class T>
  std::array<T, 2> rhs(const T&, const std::array<T, 2>&) const {
    return {T(1.0), T(k)};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 2>& x) const {
    return {x[0] - T(0.5)};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int, const T&, const std::array<T, 2>& x) const {
    return x;
  }
};

TEST(EventConformanceGrazing, OneThresholdForTheJetMapsAndTheCvodesSensitivities) {
  using J = ceres::Jet<double, 2>;
  const std::array<J, 2> xj{J(0.0, 0), J(0.0, 1)};
  orbits::MapOptions so;
  so.t_max = 3.0;
  so.rtol = 1e-12;
  so.atol = 1e-14;
  for (const double k : {1e9, 1e11}) {  // cosine 1e-9 (transversal), 1e-11 (grazing)
    ShearFlow sys;
    sys.k = k;
    const bool grazing = k > 1e10;
    const auto map = orbits::flow_to_event(sys, 0.0, xj, std::nullopt, so);
    const auto sens = integrate_cvodes_sensitivity(sys, 0.0, {0.0, 0.0}, tight(3.0));
    ASSERT_EQ(sens.termination, Termination::Fell) << sens.message;
    EXPECT_NEAR(sens.t_final, 0.5, 1e-12);
    const auto cr = events::crossing_rate(sys, 0, 0.5, {0.5, 0.5 * k});
    EXPECT_EQ(cr.rate, 1.0);
    EXPECT_EQ(cr.scale, std::sqrt(1.0 + k * k));
    EXPECT_EQ(cr.transversal(), !grazing);
    if (grazing) {
      EXPECT_EQ(map.status, orbits::SectionStatus::EventTimeFailure) << map.message;
      EXPECT_NE(map.message.find("not transversal"), std::string::npos) << map.message;
      EXPECT_FALSE(sens.sensitivity_ok);
      EXPECT_NE(sens.sensitivity_message.find("tangentially"), std::string::npos)
          << sens.sensitivity_message;
    } else {
      ASSERT_EQ(map.status, orbits::SectionStatus::Terminal) << map.message;
      EXPECT_NEAR(map.t.a, 0.5, 1e-12);
      EXPECT_NEAR(map.t.v[0], -1.0, 1e-9);  // dt*/dx0 = -1 / gdot
      EXPECT_NEAR(map.t.v[1], 0.0, 1e-9);
      EXPECT_TRUE(sens.sensitivity_ok) << sens.sensitivity_message;
      // The derivative of x_final = x-(t*(x0)) along the event: dx/dx0 = 0, dy/dx0 = -k.
      EXPECT_NEAR(sens.dx_dx0(0, 0), 0.0, 1e-9);
      EXPECT_NEAR(sens.dx_dx0(1, 0) / k, -1.0, 1e-9);
    }
  }
  // The test itself at its threshold: transversal strictly above kGrazingTol times the scale.
  EXPECT_TRUE(events::is_transversal(2.0 * events::kGrazingTol, 1.0));
  EXPECT_FALSE(events::is_transversal(events::kGrazingTol, 1.0));
  EXPECT_FALSE(events::is_transversal(std::nan(""), 1.0));
}

}  // namespace
}  // namespace swc
