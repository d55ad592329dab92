// Speed control of the five-link SWC robot (hybrid/five_link_swc_system.h): the torso law's sign
// and bound, the speed profile, the fixed-lean gait against the reduced model's closed form, the
// exact push-off R2 keeping the reduced energy, the proportional push law's one-sidedness, and
// walking from a standstill.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "swc/hybrid/five_link_swc_system.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc {
namespace {

using Sys = FiveLinkSwcSystem;
using X16 = Sys::State<double>;

TEST(FiveLinkSpeedControl, ASlowerRobotLeansForwardAndTheLeanIsBounded) {
  FiveLinkSwcConfig c;
  c.torso_control = true;
  c.gamma1 = 2.0;
  c.q5_max = 1.0;
  c.speed_profile = {{0.0, 0.5}};
  const Sys sys(c);
  X16 x{};
  x[Sys::kV] = 0.2;  // slower than commanded
  EXPECT_GT(sys.torso_command(0.0, x)[0], 0.0);
  x[Sys::kV] = 0.8;  // faster
  EXPECT_LT(sys.torso_command(0.0, x)[0], 0.0);
  x[Sys::kV] = 0.5;
  EXPECT_EQ(sys.torso_command(0.0, x)[0], 0.0);
  // Proportional near zero error: slope Gamma1 (sat(z) = z - z^3 / (2 q5_max^2) + ..., so the
  // difference from Gamma1 e is 4e-12 at z = 2e-4); bounded by q5_max for any error.
  x[Sys::kV] = 0.5 - 1e-4;
  EXPECT_NEAR(sys.torso_command(0.0, x)[0], 2.0e-4, 5e-12);
  for (double v : {-100.0, 100.0}) {
    x[Sys::kV] = v;
    EXPECT_LT(std::abs(sys.torso_command(0.0, x)[0]), c.q5_max);
    EXPECT_GT(std::abs(sys.torso_command(0.0, x)[0]), 0.99 * c.q5_max);
  }
  // Integral action: dI/dt = Gamma_I (xdot_d - v); I adds to the lean.
  FiveLinkSwcConfig ci = c;
  ci.gamma_i = 0.7;
  const Sys si(ci);
  x[Sys::kV] = 0.3;
  EXPECT_NEAR(si.torso_command(0.0, x)[2], 0.7 * 0.2, 1e-15);
  x[Sys::kV] = 0.5;
  x[Sys::kI] = 0.1;
  EXPECT_GT(si.torso_command(0.0, x)[0], 0.0);
}

TEST(FiveLinkSpeedControl, SpeedProfileIsPiecewiseConstantOnEveryScalar) {
  FiveLinkSwcConfig c;
  c.speed_profile = {{0.0, 0.5}, {10.0, -0.5}, {20.0, 0.25}};
  const Sys sys(c);
  EXPECT_EQ(sys.speed_command(-1.0), 0.5);
  EXPECT_EQ(sys.speed_command(9.999), 0.5);
  EXPECT_EQ(sys.speed_command(10.0), -0.5);
  EXPECT_EQ(sys.speed_command(25.0), 0.25);
  for (double t : {-1.0, 3.0, 10.0, 15.0, 21.0}) {
    EXPECT_EQ(sys.speed_command(t), c.speed_command(t));
    const auto j = sys.speed_command(ceres::Jet<double, 2>(t, 0));
    EXPECT_EQ(j.a, c.speed_command(t));
    EXPECT_EQ(j.v[0], 0.0);
  }
}

TEST(FiveLinkSpeedControl, ExactPushOffKeepsTheReducedEnergyThroughTheExchange) {
  for (double q5d : {0.0, 0.2}) {
    for (double c_torso : {0.0, 0.2}) {
      FiveLinkSwcConfig c;
      c.model.c = c_torso;
      c.push = PushLaw::Exact;
      c.q5d_fixed = q5d;
      const Sys sys(c);
      for (double qd1 : {0.6, 1.2}) {
        for (int dir : {1, -1}) {
          const double qb = c.shape.qbar;
          const X16 xm = sys.on_manifold(dir * qb, dir * qd1);
          const int guard = dir > 0 ? Sys::kExchangeForward : Sys::kExchangeBackward;
          const auto e = sys.exchange(guard, 0.0, xm);
          const double Hm = sys.reduced_energy(xm), Hp = sys.reduced_energy(e.x_plus);
          std::printf(
              "c = %.1f q5d = %.1f qd1 = %+.1f: rho_hat = %.6f N s, H_z %.12f -> %.12f, "
              "push impulse (n, t) = (%.4f, %.4f)\n",
              c_torso, q5d, dir * qd1, e.rho_hat, Hm, Hp, e.push_impulse.normal,
              e.push_impulse.tangent);
          // R2 needs p+^2 = p-^2 + 2 (W(q1-) - W(q1+)) >= 0; a lean can make that negative
          // for a slow forward step (the next stance's potential is too high): then no push
          // reaches it and R2 stops the robot (p+ = 0).
          const double rad = e.momentum_minus * e.momentum_minus +
                             2.0 * five_link_swc::zero_dynamics_potential_difference(
                                       sys.robot(), c.shape, xm[1], xm[0], q5d);
          if (rad <= 0.0) {
            EXPECT_NEAR(e.momentum_plus, 0.0, 1e-12);
            continue;
          }
          EXPECT_NEAR(Hp, Hm, 1e-12 * std::abs(Hm));
          // For the mirror-symmetric robot (no lean, or no torso offset: W even) the exchange
          // without push loses reduced energy and R2 restores it by a push, not a pull. (With a
          // lean W(-qbar) != W(qbar) and R2 may have to pull; then rho_hat < 0.)
          if (q5d == 0.0 || c_torso == 0.0) {
            EXPECT_GT(e.rho_hat, 0.0);
            EXPECT_NEAR(std::abs(e.momentum_plus), std::abs(e.momentum_minus),
                        1e-12 * std::abs(e.momentum_minus));
            FiveLinkSwcConfig c0 = c;
            c0.push = PushLaw::None;
            const Sys s0(c0);
            EXPECT_LT(s0.reduced_energy(s0.exchange(guard, 0.0, xm).x_plus), Hm);
          }
        }
      }
    }
  }
}

TEST(FiveLinkSpeedControl, ProportionalPushOnlyWhileSlowerThanCommandedInTheStepDirection) {
  FiveLinkSwcConfig c;
  c.push = PushLaw::Proportional;
  c.gamma_push = 3.0;
  c.speed_profile = {{0.0, 0.5}, {10.0, -0.5}};
  const Sys sys(c);
  const double qb = c.shape.qbar;
  X16 xf = sys.on_manifold(qb, 1.0), xb = sys.on_manifold(-qb, -1.0);
  xf[Sys::kV] = 0.3;
  EXPECT_NEAR(sys.exchange(Sys::kExchangeForward, 1.0, xf).rho_hat, 3.0 * 0.2, 1e-15);
  xf[Sys::kV] = 0.7;
  EXPECT_EQ(sys.exchange(Sys::kExchangeForward, 1.0, xf).rho_hat, 0.0);
  // Forward command, backward step: no push. Backward command, slow backward step: push.
  xb[Sys::kV] = -0.3;
  EXPECT_EQ(sys.exchange(Sys::kExchangeBackward, 1.0, xb).rho_hat, 0.0);
  EXPECT_NEAR(sys.exchange(Sys::kExchangeBackward, 11.0, xb).rho_hat, 3.0 * 0.2, 1e-15);
  xb[Sys::kV] = -0.8;
  EXPECT_EQ(sys.exchange(Sys::kExchangeBackward, 11.0, xb).rho_hat, 0.0);
  // The push adds the impulse rho_hat e3 to M qd with the foot pinned: momentum about the foot
  // changes by the ground's impulse only; the state after is the impact of the pushed rates.
  xf[Sys::kV] = 0.3;
  const auto e = sys.exchange(Sys::kExchangeForward, 1.0, xf);
  auto qd = Sys::qd_of(xf);
  const auto d = five_link_swc::push_direction(sys.robot(), Sys::q_of(xf));
  const auto M = five_link::mass_matrix(sys.robot(), Sys::q_of(xf));
  for (int i = 0; i < 5; ++i) qd[i] += e.rho_hat * d[i];
  const auto Mq = multibody::matvec(M, d);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(Mq[i], i == 2 ? 1.0 : 0.0, 1e-12);
  const auto imp =
      five_link::impact(sys.robot(), five_link::State10<double>{xf[0], xf[1], xf[2], xf[3], xf[4],
                                                                qd[0], qd[1], qd[2], qd[3], qd[4]});
  EXPECT_EQ(imp.foot_impulse.normal, e.impact.foot_impulse.normal);
}

/// Forward exchanges, terminal events and the mean speed of the last three steps of a run.
struct WalkSummary {
  int forward = 0, backward = 0, terminal = 0;
  double last_speed = 0.0;
};
WalkSummary summarise(const Sys& sys, const HybridRunResult<16>& r) {
  WalkSummary w;
  std::vector<double> speeds;
  for (const auto& ev : r.events) {
    if (ev.guard == Sys::kExchangeForward) ++w.forward;
    if (ev.guard == Sys::kExchangeBackward) ++w.backward;
    if (ev.guard > Sys::kExchangeBackward) ++w.terminal;
    if (ev.guard <= Sys::kExchangeBackward && ev.x_minus[Sys::kS] > 0.0)
      speeds.push_back(ev.x_minus[Sys::kX] / ev.x_minus[Sys::kS]);
  }
  const std::size_t n = std::min<std::size_t>(3, speeds.size());
  for (std::size_t k = speeds.size() - n; k < speeds.size(); ++k) w.last_speed += speeds[k] / n;
  std::printf(
      "%s at t = %.3f: %d forward, %d backward exchanges, %d terminal; mean step speed "
      "of the last 3 steps %.4f m/s, q5d %.4f\n",
      to_string(r.termination), r.t_final, w.forward, w.backward, w.terminal, w.last_speed,
      r.x_final[Sys::kQ5d]);
  (void)sys;
  return w;
}

IntegratorOptions walk_options(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-9;
  o.atol = 1e-10;
  o.record_trajectory = false;
  return o;
}

TEST(FiveLinkSpeedControl, FromALeaningStandstillTheTorsoLawAloneStartsTheWalk) {
  // Torso law alone: SWC has no double-support phase, so the upright standstill is a Zeno point
  // (the exchanges accumulate before the torso can lean). Released with the torso leaning far
  // enough that the CoM is ahead of the front (stance) foot, x_com = -r0 sin qbar
  // + (m_t c / m_tot) sin q5 > 0, the robot tips forward and walks.
  FiveLinkSwcConfig c;
  c.torso_control = true;
  c.shape.qbar = 0.15;
  c.gamma1 = 1.0;
  c.gamma_i = 0.0;
  c.speed_profile = {{0.0, 0.5}};
  const Sys sys(c);
  const double lean = 0.8;
  const auto x0 = sys.standstill(lean);
  ASSERT_GT(five_link::center_of_mass(sys.robot(), Sys::q_of(x0))[0], 0.0);
  const auto r = integrate_dop853(sys, 0.0, x0, walk_options(8.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  const auto w = summarise(sys, r);
  EXPECT_EQ(w.terminal, 0);
  EXPECT_GE(w.forward, 10);
  EXPECT_GT(w.last_speed, 0.2);
  // Upright, the same robot does not get going: the exchanges accumulate at L+.
  const auto r0 = integrate_dop853(sys, 0.0, sys.standstill(0.0), walk_options(8.0));
  EXPECT_NE(r0.termination, Termination::ReachedTEnd) << r0.message;
  EXPECT_LE(r0.t_final, 1.0);
}

TEST(FiveLinkSpeedControl, WithIntegralActionTheTorsoLawSettlesAtTheCommandedSpeed) {
  FiveLinkSwcConfig c;
  c.torso_control = true;
  c.gamma1 = 1.0;
  c.gamma_i = 0.5;
  c.speed_profile = {{0.0, 0.5}};
  const Sys sys(c);
  const auto r = integrate_dop853(sys, 0.0, sys.on_manifold(0.0, 1.0, 0.3), walk_options(40.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  const auto w = summarise(sys, r);
  EXPECT_EQ(w.terminal, 0);
  EXPECT_NEAR(w.last_speed, 0.5, 0.005);
  const auto& last = r.events.back();
  std::printf("gait at 0.5 m/s: period %.4f s, step %.4f m, q5d %.5f rad, I %.5f\n",
              last.x_minus[Sys::kS], last.x_minus[Sys::kX], last.x_minus[Sys::kQ5d],
              last.x_minus[Sys::kI]);
}

TEST(FiveLinkSpeedControl, AFixedLeanGivesTheReducedModelsSteadyGait) {
  // q5d = beta fixed, exact law: per step p+ = kappa p- at the exchange and p-^2 = p+^2 + 2 dE
  // (H_z conserved), so p+ -> p* with p*^2 = 2 kappa^2 dE / (1 - kappa^2), dE = W(-qbar) - W(qbar).
  FiveLinkSwcConfig c;
  c.q5d_fixed = 0.15;
  const Sys sys(c);
  const double qb = c.shape.qbar;
  const auto xm = sys.on_manifold(qb, 1.0);
  const auto e = sys.exchange(Sys::kExchangeForward, 0.0, xm);
  const double kappa = e.momentum_plus / e.momentum_minus;
  const double dE =
      five_link_swc::zero_dynamics_potential_difference(sys.robot(), c.shape, qb, -qb, c.q5d_fixed);
  const double p_star = std::sqrt(2.0 * kappa * kappa * dE / (1.0 - kappa * kappa));
  const auto r = integrate_dop853(sys, 0.0, sys.on_manifold(0.0, 1.0), walk_options(30.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_GE(r.events.size(), 20u);
  const auto& last = r.events.back();
  const double p_plus =
      five_link_swc::stance_momentum(sys.robot(), Sys::q_of(last.x_plus), Sys::qd_of(last.x_plus));
  std::printf(
      "fixed lean %.2f: kappa = %.9f, dE = %.6f, p* = %.9f, simulated p+ = %.9f, step "
      "speed %.4f m/s\n",
      c.q5d_fixed, kappa, dE, p_star, p_plus, last.x_minus[Sys::kX] / last.x_minus[Sys::kS]);
  EXPECT_NEAR(p_plus, p_star, 1e-6 * p_star);
}

}  // namespace
}  // namespace swc
