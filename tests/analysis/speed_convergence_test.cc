// Global convergence statistics (swc/analysis/speed_convergence.h): the classification on
// hand-made event lists (steps, the 5-step criterion, precedence of the outcomes), the quantiles,
// the start distribution (determinism, ranges, the swing foot never below the ground through the
// model's own kinematics), and the batched runs bitwise equal to integrate_dop853 run by run.
#include "swc/analysis/speed_convergence.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include "io/expect_invalid.h"
#include "swc/core/error.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc::analysis {
namespace {

using Sys = FiveLinkSwcSystem;
using SpeedRun = HybridRunResult<Sys::kDim>;

/// An exchange event at time t that ends a step of duration s with CoM displacement X.
EventRecord<Sys::kDim> exchange(double t, double s, double X, int guard = Sys::kExchangeForward) {
  EventRecord<Sys::kDim> e{};
  e.t = t;
  e.guard = guard;
  e.x_minus[Sys::kS] = s;
  e.x_minus[Sys::kX] = X;
  return e;
}

/// A run whose exchanges end steps of 0.4 s with the given mean speeds (the first event ends
/// the partial segment from t = 0, speed 9, which must not count).
SpeedRun run_with_speeds(const std::vector<double>& speeds,
                         Termination term = Termination::ReachedTEnd) {
  SpeedRun r;
  r.termination = term;
  double t = 0.1;
  r.events.push_back(exchange(t, 0.1, 0.9));
  for (double v : speeds) {
    t += 0.4;
    r.events.push_back(
        exchange(t, 0.4, 0.4 * v, v >= 0 ? Sys::kExchangeForward : Sys::kExchangeBackward));
  }
  r.t_final = t + 0.2;
  return r;
}

TEST(SpeedConvergence, FiveConsecutiveStepsWithinFivePercentReach) {
  const SettlingCriterion c;  // 5 steps, 5 %
  // steps 1..8 (times 0.5, 0.9, ...): the 3rd step breaks a streak, the streak from step 4 on
  // (t = 1.7) has 5 steps on speed by step 8 (t = 3.3).
  const auto r =
      classify_speed_run(run_with_speeds({0.5, 0.51, 0.6, 0.49, 0.52, 0.5, 0.48, 0.5}), 0.5, c);
  EXPECT_EQ(r.outcome, SpeedOutcome::Reached);
  EXPECT_DOUBLE_EQ(r.settling_time, 1.7);
  EXPECT_DOUBLE_EQ(r.confirmed_time, 3.3);
  EXPECT_EQ(r.exchanges, 9);
  EXPECT_EQ(r.forward, 9);
  EXPECT_TRUE(r.held);
  EXPECT_NEAR(r.last_speed, (0.49 + 0.52 + 0.5 + 0.48 + 0.5) / 5, 1e-15);
  // Four on speed is not enough; 0.53 and 0.47 are outside 5 % of 0.5.
  EXPECT_EQ(
      classify_speed_run(run_with_speeds({0.5, 0.5, 0.5, 0.5, 0.53, 0.5, 0.5, 0.5, 0.5}), 0.5, c)
          .outcome,
      SpeedOutcome::NotReached);
  EXPECT_EQ(
      classify_speed_run(run_with_speeds({0.5, 0.5, 0.47, 0.5, 0.5, 0.5, 0.5}), 0.5, c).outcome,
      SpeedOutcome::NotReached);
  // The partial first segment (speed 9 here) is not a step: with a command of 9 nothing counts.
  EXPECT_EQ(classify_speed_run(run_with_speeds({9, 9, 9, 9}), 9.0, c).outcome,
            SpeedOutcome::NotReached);
  EXPECT_EQ(classify_speed_run(run_with_speeds({9, 9, 9, 9, 9}), 9.0, c).outcome,
            SpeedOutcome::Reached);
  // A looser criterion: 2 steps within 30 %.
  const SettlingCriterion loose{0.3, 2};
  const auto l = classify_speed_run(run_with_speeds({0.2, 0.6, 0.4, 0.1}), 0.5, loose);
  EXPECT_EQ(l.outcome, SpeedOutcome::Reached);
  EXPECT_DOUBLE_EQ(l.settling_time, 0.9);
  EXPECT_FALSE(l.held);  // the last step (0.1) is off speed
}

TEST(SpeedConvergence, BackwardCommandCountsBackwardSteps) {
  const auto r = classify_speed_run(run_with_speeds({0.5, -0.3, -0.5, -0.5, -0.51, -0.49, -0.5}),
                                    -0.5, SettlingCriterion{});
  EXPECT_EQ(r.outcome, SpeedOutcome::Reached);
  EXPECT_DOUBLE_EQ(r.settling_time, 1.3);
  EXPECT_EQ(r.backward, 6);
  EXPECT_EQ(r.forward, 2);  // the partial segment's and the first step's
}

TEST(SpeedConvergence, AZeroLengthStepIsNotOnSpeed) {
  SpeedRun r = run_with_speeds({0.5, 0.5});
  r.events.push_back(exchange(r.t_final, 0.0, 0.0));  // X/s = NaN
  for (int k = 0; k < 3; ++k) r.events.push_back(exchange(r.t_final + 0.4 * (k + 1), 0.4, 0.2));
  EXPECT_EQ(classify_speed_run(r, 0.5, SettlingCriterion{}).outcome, SpeedOutcome::NotReached);
}

TEST(SpeedConvergence, TerminalGuardsWinAndFailuresAreKept) {
  const SettlingCriterion c;
  const std::vector<double> on(6, 0.5);
  const auto ended = [&](int guard) {
    SpeedRun r = run_with_speeds(on, guard == Sys::kSlip      ? Termination::Slipped
                                     : guard == Sys::kLiftOff ? Termination::LiftedOff
                                                              : Termination::Fell);
    EventRecord<Sys::kDim> e{};
    e.t = r.t_final;
    e.guard = guard;
    r.events.push_back(e);
    return classify_speed_run(r, 0.5, c);
  };
  const auto fell = ended(Sys::kFall);
  EXPECT_EQ(fell.outcome, SpeedOutcome::Fell);
  EXPECT_DOUBLE_EQ(fell.settling_time, 0.5);  // it had reached the command first
  EXPECT_FALSE(fell.held);
  EXPECT_EQ(fell.last_guard, Sys::kFall);
  EXPECT_EQ(ended(Sys::kTorsoFall).outcome, SpeedOutcome::Fell);
  EXPECT_EQ(ended(Sys::kLiftOff).outcome, SpeedOutcome::LiftOff);
  EXPECT_EQ(ended(Sys::kSlip).outcome, SpeedOutcome::Slip);
  EXPECT_EQ(classify_speed_run(run_with_speeds(on, Termination::MaxSteps), 0.5, c).outcome,
            SpeedOutcome::NumericalFailure);
  EXPECT_EQ(classify_speed_run(run_with_speeds({0.1, 0.05}, Termination::StoppedAtLimitSet), 0.5, c)
                .outcome,
            SpeedOutcome::Stopped);
  EXPECT_EQ(classify_speed_run(run_with_speeds({0.1}, Termination::Zeno), 0.5, c).outcome,
            SpeedOutcome::Stopped);
  // Reached, then the exchanges accumulated: it did reach the command.
  EXPECT_EQ(classify_speed_run(run_with_speeds(on, Termination::StoppedAtLimitSet), 0.5, c).outcome,
            SpeedOutcome::Reached);
  SpeedRun none;
  none.t_final = 40.0;
  const auto n = classify_speed_run(none, 0.5, c);
  EXPECT_EQ(n.outcome, SpeedOutcome::NotReached);
  EXPECT_EQ(n.last_guard, -1);
  EXPECT_TRUE(std::isnan(n.last_speed));
  EXPECT_INVALID(classify_speed_run(none, 0.0, c), "speed");
  EXPECT_INVALID(classify_speed_run(none, 0.5, SettlingCriterion{0.05, 0}), "steps");
}

TEST(SpeedConvergence, NearestRankQuantilesAndSummary) {
  EXPECT_EQ(nearest_rank_quantile({5, 1, 4, 2, 3}, 0.5), 3);
  EXPECT_EQ(nearest_rank_quantile({5, 1, 4, 2, 3}, 0.9), 5);
  std::vector<double> ten;
  for (int k = 10; k >= 1; --k) ten.push_back(k);
  EXPECT_EQ(nearest_rank_quantile(ten, 0.5), 5);
  EXPECT_EQ(nearest_rank_quantile(ten, 0.9), 9);
  EXPECT_EQ(nearest_rank_quantile(ten, 1.0), 10);
  EXPECT_TRUE(std::isnan(nearest_rank_quantile({}, 0.5)));
  std::vector<ConvergenceRecord> recs(4);
  recs[0].outcome = SpeedOutcome::Reached;
  recs[0].settling_time = 7.0;
  recs[0].held = true;
  recs[1].outcome = SpeedOutcome::Reached;
  recs[1].settling_time = 3.0;
  recs[2].outcome = SpeedOutcome::Fell;
  recs[2].settling_time = 1.0;  // not a reached record: not in the quantiles
  recs[3].outcome = SpeedOutcome::Stopped;
  const auto s = summarise(recs);
  EXPECT_EQ(s.n, 4u);
  EXPECT_EQ(s.counts[static_cast<int>(SpeedOutcome::Reached)], 2u);
  EXPECT_DOUBLE_EQ(s.fraction(SpeedOutcome::Fell), 0.25);
  EXPECT_EQ(s.held, 1u);
  EXPECT_EQ(s.settling_median, 3.0);
  EXPECT_EQ(s.settling_p90, 7.0);
  EXPECT_EQ(s.settling_max, 7.0);
}

TEST(SpeedConvergence, StartsAreDeterministicInRangeAndPhysical) {
  StartDistribution d;
  const double qbar = 0.25, q5_max = 1.2;
  const auto a = sample_starts(d, qbar, q5_max, 4000, 7);
  const auto b = sample_starts(d, qbar, q5_max, 100, 7);
  const auto c = sample_starts(d, qbar, q5_max, 100, 8);
  for (std::size_t i = 0; i < b.size(); ++i) {  // the first 100 of 4000 are the 100
    EXPECT_EQ(a[i].kind, b[i].kind) << i;
    for (auto m : {&ConvergenceStart::q1, &ConvergenceStart::qd1, &ConvergenceStart::lean,
                   &ConvergenceStart::d3, &ConvergenceStart::d4, &ConvergenceStart::d5})
      EXPECT_EQ(a[i].*m, b[i].*m) << i;
  }
  int same = 0;
  for (std::size_t i = 0; i < c.size(); ++i) same += (c[i].q1 == b[i].q1 && c[i].d3 == b[i].d3);
  EXPECT_LT(same, 5);
  // Start 0 from the documented transform of the generator's first six words.
  std::mt19937_64 gen(7);
  double u[6];
  for (double& x : u) x = static_cast<double>(gen() >> 11) * 0x1p-53;
  EXPECT_EQ(a[0].d3, (2.0 * u[4] - 1.0) * d.leg_disturbance);
  EXPECT_EQ(a[0].d4, std::max(0.0, -a[0].d3) + d.leg_disturbance * u[5]);
  const double pick = u[0] * 1.0;
  const StartKind k0 = pick < 0.2   ? StartKind::Standstill
                       : pick < 0.6 ? StartKind::Forward
                                    : StartKind::Backward;
  EXPECT_EQ(a[0].kind, k0);

  FiveLinkSwcConfig cfg;
  cfg.shape.qbar = qbar;
  cfg.torso_control = true;
  const Sys torso(cfg);
  cfg.torso_control = false;
  cfg.push = PushLaw::Proportional;
  cfg.q5d_fixed = 0.05;
  const Sys leg(cfg);
  std::array<int, 3> kinds{};
  for (const auto& s : a) {
    ++kinds[static_cast<int>(s.kind)];
    EXPECT_LE(std::abs(s.d3), d.leg_disturbance);
    EXPECT_GE(s.d4, 0.0);
    EXPECT_LE(s.d4, 2 * d.leg_disturbance);
    if (s.kind == StartKind::Standstill) {
      EXPECT_EQ(s.qd1, 0.0);
      EXPECT_LE(std::abs(s.lean), d.standstill_lean);
      EXPECT_EQ(s.d5, 0.0);
    } else {
      EXPECT_LE(std::abs(s.q1), d.q1_fraction * qbar);
      EXPECT_GE(std::abs(s.qd1), d.rate_min);
      EXPECT_LE(std::abs(s.qd1), d.rate_max);
      EXPECT_EQ(s.qd1 > 0, s.kind == StartKind::Forward);
      EXPECT_LE(std::abs(s.d5), d.torso_disturbance);
    }
    const auto xt = start_state(torso, s), xl = start_state(leg, s);
    for (int i = 0; i < 10; ++i) ASSERT_EQ(xt[i], xl[i]);  // the same physical state
    EXPECT_EQ(xt[Sys::kQ5d], s.lean);
    EXPECT_EQ(xl[Sys::kQ5d], 0.05);
    const auto q = Sys::q_of(xt);
    // Through the tree's kinematics: the swing foot's height, d3 cos q1 + d4 cos q2 above the
    // manifold's (0 at the standstill, r0 - r_d >= 0 walking), never below the ground.
    const auto qm = Sys::q_of(s.kind == StartKind::Standstill ? torso.standstill(0.0)
                                                              : torso.on_manifold(s.q1, s.qd1));
    const double h = five_link::swing_foot_height(torso.robot(), q);
    const double hm = five_link::swing_foot_height(torso.robot(), qm);
    EXPECT_NEAR(h - hm, s.d3 * std::cos(q[0]) + s.d4 * std::cos(q[1]), 1e-15);
    EXPECT_GE(h, -1e-12);
    EXPECT_NEAR(xt[Sys::kV], five_link::com_velocity(torso.robot(), q, Sys::qd_of(xt))[0], 0.0);
    EXPECT_EQ(q[4], s.lean + s.d5);
  }
  EXPECT_NEAR(kinds[0] / 4000.0, 0.2, 0.02);
  EXPECT_NEAR(kinds[1] / 4000.0, 0.4, 0.025);
  EXPECT_NEAR(kinds[2] / 4000.0, 0.4, 0.025);

  StartDistribution bad;
  bad.rate_max = 0.1;  // below rate_min
  EXPECT_INVALID(sample_starts(bad, qbar, q5_max, 1, 1), "rate_max");
  bad = StartDistribution{};
  bad.standstill_lean = 1.3;
  EXPECT_INVALID(sample_starts(bad, qbar, q5_max, 1, 1), "standstill_lean");
  bad = StartDistribution{};
  bad.standstill_weight = bad.forward_weight = bad.backward_weight = 0.0;
  EXPECT_INVALID(sample_starts(bad, qbar, q5_max, 1, 1), "weight");
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

TEST(SpeedConvergence, BatchedRunsEqualTheScalarIntegratorBitwise) {
  FiveLinkSwcConfig cfg;
  cfg.shape.qbar = 0.25;
  cfg.torso_control = true;
  cfg.push = PushLaw::Proportional;
  const Sys sys(cfg);
  StartDistribution d;
  auto starts = sample_starts(d, 0.25, cfg.q5_max, 5, 3);
  // A torso-only-like standstill that stops and a start far too fast for the stance foot.
  ConvergenceStart stand;
  stand.q1 = -0.25 + Sys::kStandstillInset;
  starts.push_back(stand);
  ConvergenceStart fast;
  fast.kind = StartKind::Forward;
  fast.qd1 = 8.0;
  starts.push_back(fast);
  ConvergenceOptions o;
  o.tmax = 1.5;
  o.rtol = 1e-7;
  o.atol = 1e-9;
  o.block = 3;  // several blocks
  ConvergenceRunInfo info;
  const auto recs = run_convergence(sys, starts, o, &info);
  ASSERT_EQ(recs.size(), starts.size());
  EXPECT_EQ(info.width, resolve_batch_width(0));
  const auto opt = convergence_integrator_options(o);
  int integrated = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto x0 = start_state(sys, starts[i]);
    if (!recs[i].integrated) {
      EXPECT_EQ(recs[i].t_final, 0.0);
      continue;
    }
    ++integrated;
    const SpeedRun ref = integrate_dop853(sys, 0.0, x0, opt);
    const auto c = classify_speed_run(ref, 0.5, o.criterion);
    EXPECT_EQ(recs[i].outcome, c.outcome) << i;
    EXPECT_EQ(recs[i].termination, ref.termination) << i;
    int exchanges = 0;
    for (const auto& e : ref.events) exchanges += e.guard <= Sys::kExchangeBackward ? 1 : 0;
    EXPECT_EQ(recs[i].exchanges, exchanges) << i;
    EXPECT_TRUE(same_bits(recs[i].t_final, ref.t_final)) << i;
    for (int k = 0; k < Sys::kDim; ++k)
      EXPECT_TRUE(same_bits(recs[i].x_final[k], ref.x_final[k])) << i << " " << k;
    EXPECT_TRUE(same_bits(recs[i].last_speed, c.last_speed)) << i;
  }
  EXPECT_GE(integrated, 5);
  // The fast start is beyond 'lift_off' at t = 0: classified there, not integrated.
  EXPECT_FALSE(recs.back().integrated);
  EXPECT_EQ(recs.back().outcome, SpeedOutcome::LiftOff);
  EXPECT_GT(sys.guards(0.0, start_state(sys, fast))[Sys::kLiftOff], 0.0);
  // Width 1 (the scalar driver) gives the same records.
  o.width = 1;
  o.threads = 1;
  const auto scalar = run_convergence(sys, starts, o);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    EXPECT_EQ(scalar[i].outcome, recs[i].outcome);
    for (int k = 0; k < Sys::kDim; ++k)
      EXPECT_TRUE(same_bits(scalar[i].x_final[k], recs[i].x_final[k]));
  }
}

TEST(SpeedConvergence, RunConvergenceRefusesAProfileAndAZeroCommand) {
  FiveLinkSwcConfig cfg;
  cfg.torso_control = true;
  cfg.speed_profile = {{0.0, 0.5}, {5.0, -0.5}};
  const std::vector<ConvergenceStart> one(1);
  EXPECT_INVALID(run_convergence(Sys(cfg), one, ConvergenceOptions{}), "speed_profile");
  cfg.speed_profile = {{0.0, 0.0}};
  EXPECT_INVALID(run_convergence(Sys(cfg), one, ConvergenceOptions{}), "speed");
  ConvergenceOptions o;
  o.tmax = 0.0;
  cfg.speed_profile = {{0.0, 0.5}};
  EXPECT_INVALID(run_convergence(Sys(cfg), one, o), "tmax");
}

}  // namespace
}  // namespace swc::analysis
