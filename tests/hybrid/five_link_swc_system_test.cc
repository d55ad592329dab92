// SWC on the five-link robot (control/five_link_swc.h, hybrid/five_link_swc_system.h): the swing
// schedule, exact output zeroing against the model's own forward dynamics, the impulsive
// projection (momentum about the stance foot kept), the zero dynamics against a direct simulation,
// the reduced energy constant between exchanges, and rest at L+ with no energy input.
#include "swc/hybrid/five_link_swc_system.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "swc/core/simd.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc {
namespace {

using Sys = FiveLinkSwcSystem;
using X16 = Sys::State<double>;

#if XSIMD_WITH_FMA3_AVX2
static_assert(BatchableSystem<FiveLinkSwcSystem, Batch<4>>);
#endif

FiveLinkSwcConfig exact_config() {
  FiveLinkSwcConfig c;
  c.law = FiveLinkControlLaw::SwcExact;
  c.shape.qbar = 0.25;
  c.shape.retraction = 0.04;
  return c;
}

/// A state near the zero manifold, off it in every output, with controller states.
X16 random_state(const Sys& sys, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double qb = sys.config().shape.qbar, r0 = sys.config().model.r0;
  X16 x{};
  x[0] = 0.9 * qb * U(rng);
  x[1] = -x[0] + 0.05 * U(rng);
  x[2] = r0 + 0.01 * U(rng);
  x[3] = r0 - 0.02 + 0.01 * U(rng);
  x[4] = 0.2 * U(rng);
  for (int i = 5; i < 10; ++i) x[i] = 0.5 * U(rng);
  x[Sys::kV] = 0.3 + 0.2 * U(rng);
  x[Sys::kQ5d] = 0.2 * U(rng);
  x[Sys::kW5d] = 0.3 * U(rng);
  x[Sys::kI] = 0.1 * U(rng);
  x[Sys::kS] = 0.2;
  x[Sys::kX] = 0.05;
  return x;
}

double max_abs4(const std::array<double, 4>& a) {
  double m = 0.0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

TEST(FiveLinkSwc, SwingScheduleMeetsTheGroundFlatAtQbarAndClearsMidSwing) {
  const FiveLinkSwcShape s{0.25, 0.04};
  const double r0 = 0.4;
  for (double sgn : {-1.0, 1.0}) {
    const auto e = five_link_swc::swing_schedule(s, r0, sgn * s.qbar);
    EXPECT_EQ(e.r, r0);
    EXPECT_EQ(e.dr, 0.0);
    EXPECT_EQ(e.ddr, 0.0);
  }
  EXPECT_NEAR(five_link_swc::swing_schedule(s, r0, 0.0).r, r0 - s.retraction, 1e-15);
  // Derivatives against fourth-order central differences of the schedule itself (h = 1e-3:
  // truncation ~ h^4 |f^(5)| / 30 < 1e-10 for this polynomial, rounding ~ 1e-16 / h).
  for (double q2 : {-0.2, -0.07, 0.03, 0.18, 0.245}) {
    const double h = 1e-3;
    const auto at = [&](double d) { return five_link_swc::swing_schedule(s, r0, q2 + d); };
    const auto a = at(0.0), p1 = at(h), m1 = at(-h), p2 = at(2 * h), m2 = at(-2 * h);
    EXPECT_NEAR(a.dr, (-p2.r + 8 * p1.r - 8 * m1.r + m2.r) / (12 * h), 1e-9) << q2;
    EXPECT_NEAR(a.ddr, (-p2.dr + 8 * p1.dr - 8 * m1.dr + m2.dr) / (12 * h), 1e-8) << q2;
  }
  // On the manifold the swing foot is above level ground strictly inside |q1| < qbar.
  const FiveLinkModel robot;
  for (double q1 = -0.24; q1 <= 0.24; q1 += 0.02) {
    const auto q = five_link_swc::manifold_point(s, r0, q1, 0.1);
    EXPECT_GT(five_link::swing_foot_height(robot, q), 0.0) << q1;
  }
  EXPECT_NEAR(five_link::swing_foot_height(robot, five_link_swc::manifold_point(s, r0, 0.0, 0.0)),
              s.retraction, 1e-15);
}

TEST(FiveLinkSwc, ExactZeroingImposesTheCommandedOutputAccelerationThroughTheModel) {
  for (bool torso : {false, true}) {
    FiveLinkSwcConfig c = exact_config();
    c.torso_control = torso;
    c.gamma_i = 0.5;
    const Sys sys(c);
    std::mt19937 rng(7);
    for (int trial = 0; trial < 50; ++trial) {
      const X16 x = random_state(sys, rng);
      const auto cl = sys.closed_loop(0.0, x);
      const auto q = Sys::q_of(x), qd = Sys::qd_of(x);
      // The model's forward dynamics under the computed inputs (an LDL^T solve of M).
      const auto qdd = five_link::accelerations(sys.robot(), q, qd, cl.u);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(qdd[i], cl.qdd[i], 1e-9 * (1 + std::abs(qdd[i])));
      // ydd from qdd by the chain rule, against v = -kp y - kd ydot.
      const auto sc = five_link_swc::swing_schedule(c.shape, c.model.r0, q[1]);
      const double dw5d = sys.torso_command(0.0, x)[1];
      const std::array<double, 4> ydd{
          qdd[0] + qdd[1], qdd[2], qdd[3] - sc.dr * qdd[1] - sc.ddr * qd[1] * qd[1], qdd[4] - dw5d};
      for (int i = 0; i < 4; ++i) {
        const double v = -c.gains.kp_exact * cl.out.y[i] - c.gains.kd_exact * cl.out.ydot[i];
        EXPECT_NEAR(ydd[i], v, 1e-8 * (1 + std::abs(v))) << i;
      }
      EXPECT_GT(cl.inertia, 0.0);
    }
  }
}

TEST(FiveLinkSwc, StanceMomentumIsTheAngularMomentumAboutTheStanceFoot) {
  const Sys sys(exact_config());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const X16 x = random_state(sys, rng);
    const auto q = Sys::q_of(x), qd = Sys::qd_of(x);
    const double p = five_link_swc::stance_momentum(sys.robot(), q, qd);
    const double L = five_link::angular_momentum_about(sys.robot(), q, qd, {0.0, 0.0});
    EXPECT_NEAR(p, -L, 1e-13 * (1 + std::abs(L)));
  }
}

TEST(FiveLinkSwc, ProjectionZeroesYdotByAnInternalImpulseAndKeepsTheMomentum) {
  const Sys sys(exact_config());
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const X16 x = random_state(sys, rng);
    const auto q = Sys::q_of(x), qd = Sys::qd_of(x);
    const double w5d = x[Sys::kW5d];
    const auto pr = five_link_swc::project_rates(sys.robot(), sys.config().shape, q, qd, w5d);
    const auto out = five_link_swc::output(sys.config().shape, sys.config().model.r0, q, pr.qd,
                                           x[Sys::kQ5d], w5d);
    EXPECT_LE(max_abs4(out.ydot), 1e-13);
    // Angular momentum about the stance foot, before and after (the pinned tree's route).
    const double L0 = five_link::angular_momentum_about(sys.robot(), q, qd, {0.0, 0.0});
    const double L1 = five_link::angular_momentum_about(sys.robot(), q, pr.qd, {0.0, 0.0});
    EXPECT_NEAR(L1, L0, 1e-12 * (1 + std::abs(L0)));
    // The rate change is M^-1 B lambda.
    const auto M = five_link::mass_matrix(sys.robot(), q);
    five_link::Vec5<double> dq;
    for (int i = 0; i < 5; ++i) dq[i] = pr.qd[i] - qd[i];
    const auto Md = multibody::matvec(M, dq);
    const auto Bl = five_link::input_forces(pr.impulse);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(Md[i], Bl[i], 1e-12);
  }
}

/// The 1-DOF zero dynamics (q1, p) with q1' = p / I(q1), p' = m g x_com(phi(q1)), as a system.
struct ZeroDynamics {
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 1;
  const FiveLinkModel* robot;
  FiveLinkSwcShape shape;
  double q5d;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const {
    static const GuardSpec g{"never", Direction::Rising, GuardAction::Terminate, Termination::Fell};
    return g;
  }
  template <class T>
  std::array<T, 2> rhs(const T&, const std::array<T, 2>& s) const {
    const T I = five_link_swc::zero_dynamics_inertia(*robot, shape, s[0], T(q5d));
    return {s[1] / I, five_link_swc::zero_dynamics_torque(*robot, shape, s[0], T(q5d))};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 2>&) const {
    return {T(-1.0)};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int, const T&, const std::array<T, 2>& s) const {
    return s;
  }
};

TEST(FiveLinkSwc, ZeroDynamicsMatchTheClosedLoopAndKeepTheReducedEnergy) {
  FiveLinkSwcConfig c = exact_config();
  c.q5d_fixed = 0.15;  // a leaning torso: the zero dynamics are not symmetric
  const Sys sys(c);
  const double q1_0 = -0.2, qd1_0 = 1.1;
  const X16 x0 = sys.on_manifold(q1_0, qd1_0);
  IntegratorOptions opt;
  opt.rtol = 1e-12;
  opt.atol = 1e-12;
  opt.t_end = 0.15;
  const auto r = integrate_dop853(sys, 0.0, x0, opt);
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_TRUE(r.events.empty());
  const ZeroDynamics zd{&sys.robot(), c.shape, c.q5d_fixed};
  const double p0 = five_link_swc::stance_momentum(sys.robot(), Sys::q_of(x0), Sys::qd_of(x0));
  const auto rz = integrate_dop853(zd, 0.0, std::array<double, 2>{q1_0, p0}, opt);
  ASSERT_EQ(rz.termination, Termination::ReachedTEnd) << rz.message;
  const double p1 =
      five_link_swc::stance_momentum(sys.robot(), Sys::q_of(r.x_final), Sys::qd_of(r.x_final));
  std::printf("zero dynamics at t = %.2f: q1 %.12f vs %.12f, p %.12f vs %.12f\n", opt.t_end,
              r.x_final[0], rz.x_final[0], p1, rz.x_final[1]);
  EXPECT_NEAR(r.x_final[0], rz.x_final[0], 1e-9);
  EXPECT_NEAR(p1, rz.x_final[1], 1e-9);
  // On the manifold all along, and H_z constant.
  const double H0 = sys.reduced_energy(x0);
  double worst_y = 0.0, worst_H = 0.0;
  for (const auto& x : r.x) {
    const auto out = five_link_swc::output(c.shape, c.model.r0, Sys::q_of(x), Sys::qd_of(x),
                                           x[Sys::kQ5d], x[Sys::kW5d]);
    worst_y = std::max({worst_y, max_abs4(out.y), max_abs4(out.ydot)});
    worst_H = std::max(worst_H, std::abs(sys.reduced_energy(x) - H0));
  }
  std::printf("max |y|, |ydot| = %.3g, max |H_z - H_z0| = %.3g (H_z0 = %.6f)\n", worst_y, worst_H,
              H0);
  EXPECT_LE(worst_y, 1e-9);
  EXPECT_LE(worst_H, 1e-9 * std::abs(H0));
}

TEST(FiveLinkSwc, ExchangesKeepTheManifoldAndTheMomentumAboutTheStrikingFoot) {
  const Sys sys(exact_config());
  const X16 x0 = sys.on_manifold(0.0, 1.2);
  IntegratorOptions opt;
  opt.rtol = 1e-11;
  opt.atol = 1e-11;
  opt.t_end = 1.2;
  const auto r = integrate_dop853(sys, 0.0, x0, opt);
  ASSERT_TRUE(r.physical()) << r.message;
  ASSERT_GE(r.events.size(), 2u);
  double worst_y = 0.0;
  for (const auto& x : r.x) {
    const auto out = five_link_swc::output(sys.config().shape, sys.config().model.r0, Sys::q_of(x),
                                           Sys::qd_of(x), x[Sys::kQ5d], x[Sys::kW5d]);
    worst_y = std::max({worst_y, max_abs4(out.y), max_abs4(out.ydot)});
  }
  EXPECT_LE(worst_y, 1e-9);
  for (const auto& ev : r.events) {
    ASSERT_LE(ev.guard, Sys::kExchangeBackward) << ev.guard;
    const auto e = sys.exchange(ev.guard, ev.t, ev.x_minus);
    const auto qm = Sys::q_of(ev.x_minus), qdm = Sys::qd_of(ev.x_minus);
    EXPECT_LE(std::abs(e.swing_foot_height), 1e-9);
    // Momentum about the striking foot before = about the new stance foot after (impact and
    // projection), by the tree's angular momentum about that world point.
    const auto pf = five_link::swing_foot_position(sys.robot(), qm);
    const double L_before = five_link::angular_momentum_about(sys.robot(), qm, qdm, pf);
    EXPECT_NEAR(e.momentum_plus, -L_before, 1e-12 * (1 + std::abs(L_before)));
    // Kinetic energy never rises at an exchange.
    const double Tm = five_link::kinetic_energy(sys.robot(), qm, qdm);
    const double Tp =
        five_link::kinetic_energy(sys.robot(), Sys::q_of(ev.x_plus), Sys::qd_of(ev.x_plus));
    EXPECT_LE(Tp, Tm);
    std::printf("exchange%c t = %.5f: p %.6f -> %.6f, H_z %.6f -> %.6f, foot %.2g m\n",
                ev.guard == 0 ? '+' : '-', ev.t, e.momentum_minus, e.momentum_plus,
                sys.reduced_energy(ev.x_minus), sys.reduced_energy(ev.x_plus), e.swing_foot_height);
  }
}

TEST(FiveLinkSwc, WithNoEnergyInputTheRobotComesToRestAtLPlus) {
  const Sys sys(exact_config());  // q5d = 0, no torso control, no push-off
  const X16 x0 = sys.on_manifold(0.0, 1.0);
  IntegratorOptions opt;
  opt.rtol = 1e-11;
  opt.atol = 1e-12;
  opt.t_end = 30.0;
  opt.record_trajectory = false;
  const auto r = integrate_dop853(sys, 0.0, x0, opt);
  ASSERT_EQ(r.termination, Termination::StoppedAtLimitSet) << r.message;
  const auto& xa = r.accumulation_state;
  std::printf("rest at L+ after %zu exchanges, t_inf = %.6f s: q1 = %.9f, qd = (%.2g %.2g)\n",
              r.events.size(), r.accumulation_time, xa[0], xa[5], xa[6]);
  EXPECT_NEAR(std::abs(xa[0]), sys.config().shape.qbar, 1e-6);
  EXPECT_NEAR(xa[0] + xa[1], 0.0, 1e-6);
  for (int i = 5; i < 10; ++i) EXPECT_LE(std::abs(xa[i]), 1e-4) << i;
  // The reduced energy falls at every exchange and is constant between them.
  for (std::size_t k = 0; k + 1 < r.events.size(); ++k) {
    const double Hp = sys.reduced_energy(r.events[k].x_plus);
    const double Hm = sys.reduced_energy(r.events[k + 1].x_minus);
    EXPECT_NEAR(Hm, Hp, 1e-8 * (1 + std::abs(Hp))) << k;
    EXPECT_LT(sys.reduced_energy(r.events[k + 1].x_plus), Hm) << k;
  }
}

TEST(FiveLinkSwc, JetFlowAndResetMatchCentralDifferences) {
  FiveLinkSwcConfig c = exact_config();
  c.torso_control = true;
  c.gamma_i = 0.5;
  c.push = PushLaw::Exact;
  for (auto law : {FiveLinkControlLaw::SwcExact, FiveLinkControlLaw::SwcPd}) {
    c.law = law;
    const Sys sys(c);
    std::mt19937 rng(5);
    X16 x = random_state(sys, rng);
    using J = ceres::Jet<double, 16>;
    std::array<J, 16> xj;
    for (int i = 0; i < 16; ++i) xj[i] = J(x[i], i);
    const auto fj = sys.rhs(J(0.3), xj);
    const auto rj = sys.reset(0, J(0.3), xj);
    const auto gj = sys.guards(J(0.3), xj);
    for (int k = 0; k < 16; ++k) {
      const double h = 1e-6 * (1 + std::abs(x[k]));
      X16 xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const auto fp = sys.rhs(0.3, xp), fm = sys.rhs(0.3, xm);
      const auto rp = sys.reset(0, 0.3, xp), rm = sys.reset(0, 0.3, xm);
      const auto gp = sys.guards(0.3, xp), gm = sys.guards(0.3, xm);
      for (int i = 0; i < 16; ++i) {
        const double cd = (fp[i] - fm[i]) / (2 * h);
        EXPECT_NEAR(fj[i].v[k], cd, 1e-5 * (1 + std::abs(cd)))
            << to_string(law) << " f" << i << " x" << k;
        const double cr = (rp[i] - rm[i]) / (2 * h);
        EXPECT_NEAR(rj[i].v[k], cr, 1e-5 * (1 + std::abs(cr)))
            << to_string(law) << " r" << i << " x" << k;
      }
      for (int i = 0; i < 6; ++i) {
        const double cg = (gp[i] - gm[i]) / (2 * h);
        EXPECT_NEAR(gj[i].v[k], cg, 1e-5 * (1 + std::abs(cg))) << "g" << i << " x" << k;
      }
    }
  }
}

TEST(FiveLinkSwc, ConfigurationIsValidatedByName) {
  FiveLinkSwcConfig c = exact_config();
  c.shape.qbar = 2.0;
  EXPECT_THROW(Sys{c}, InvalidArgument);
  c = exact_config();
  c.gamma1 = -1.0;
  try {
    Sys{c};
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("gamma1"), std::string::npos) << e.what();
  }
  c = exact_config();
  c.speed_profile = {{0.0, 0.5}, {10.0, -0.5}, {5.0, 0.5}};
  try {
    Sys{c};
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("speed_profile[2].t"), std::string::npos) << e.what();
  }
  c = exact_config();
  c.q5_max = 1.6;
  EXPECT_THROW(Sys{c}, InvalidArgument);
  const Sys sys(exact_config());
  EXPECT_EQ(sys.with_parameter("gamma1", 3.0).parameter("gamma1"), 3.0);
  EXPECT_EQ(sys.with_parameter("m_t", 2.0).parameter("m_t"), 2.0);
  EXPECT_THROW(sys.parameter("nope"), InvalidArgument);
}

}  // namespace
}  // namespace swc
