// The wall (models/five_link_wall.h, hybrid/five_link_swc_wall_system.h): the Hunt-Crossley
// contact's zero force without penetration, its unilaterality, its energy (conservative without
// damping, dissipative with it) on a point mass integrated separately; the generalized force's
// power against the contact points' velocities from the tree; the closed loop's energy balance,
// momentum balance and ground reaction with the wall force, by central differences along the
// flow; the exact law keeping y zeroed while the robot is pinned at the wall; the removal event.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swc/hybrid/five_link_swc_wall_system.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc {
namespace {

using W = FiveLinkSwcWallSystem;
using Base = FiveLinkSwcSystem;
using X18 = W::State<double>;

TEST(FiveLinkWallContact, NoForceWithoutPenetrationAndNeverPulls) {
  const WallParams w{0.0, 1.0e5, 1.5};
  for (double d : {-0.5, -1e-3, -1e-12, 0.0})
    for (double dd : {-10.0, 0.0, 10.0}) EXPECT_EQ(five_link_wall::contact_force(w, d, dd), 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pen(0.0, 0.02), rate(-20.0, 20.0);
  for (int i = 0; i < 1000; ++i) {
    const double d = pen(rng), dd = rate(rng);
    const double f = five_link_wall::contact_force(w, d, dd);
    EXPECT_GE(f, 0.0);
    if (1.0 + w.damping * dd < 0.0) {  // leaving fast: no pull
      EXPECT_EQ(f, 0.0);
    }
    // Independent route: the Hertz term through std::pow.
    EXPECT_NEAR(f, std::max(0.0, w.stiffness * std::pow(d, 1.5) * (1.0 + w.damping * dd)),
                1e-9 * (1.0 + f));
  }
  // Continuous at first contact: a penetration of 1e-12 m gives a force of order 1e-13 N.
  EXPECT_LT(five_link_wall::contact_force(w, 1e-12, 1.0), 1e-10);
}

/// A point mass m hitting the wall at speed v0 (RK4, small step): (exit speed, max force).
std::pair<double, double> bounce(const WallParams& w, double m, double v0) {
  double x = -0.01, v = v0, fmax = 0.0;
  const double h = 1e-6;
  const auto acc = [&](double xx, double vv) {
    return -five_link_wall::contact_force(w, xx - w.x, vv) / m;
  };
  for (int i = 0; i < 2000000 && !(x < -0.01 && v < 0.0); ++i) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    fmax = std::max(fmax, five_link_wall::contact_force(w, x - w.x, v));
    if (x > w.x) {
      // Inside: without damping, 1/2 m v^2 + 2/5 k d^(5/2) stays 1/2 m v0^2.
      if (w.damping == 0.0) {
        EXPECT_NEAR(0.5 * m * v * v + 0.4 * w.stiffness * std::pow(x - w.x, 2.5), 0.5 * m * v0 * v0,
                    1e-9);
      }
    }
  }
  return {v, fmax};
}

TEST(FiveLinkWallContact, ConservativeWithoutDampingDissipativeWithIt) {
  const double m = 10.0, v0 = 0.5;
  const auto [v_el, f_el] = bounce(WallParams{0.0, 1.0e5, 0.0}, m, v0);
  EXPECT_NEAR(v_el, -v0, 1e-9);
  EXPECT_GT(f_el, 0.0);
  const auto [v_hc, f_hc] = bounce(WallParams{0.0, 1.0e5, 1.5}, m, v0);
  EXPECT_LT(v_hc, 0.0);                  // it comes back out ...
  EXPECT_LT(std::abs(v_hc), 0.95 * v0);  // ... slower: the wall's work 1/2 m (v^2 - v0^2) < 0
  EXPECT_GT(f_hc, 0.0);
  // Hunt-Crossley's restitution for small alpha v0: e = 1 - (2/3) alpha v0 + O((alpha v0)^2);
  // at alpha v0 = 0.02 the first-order term is 0.0133 and the rest of order 1e-4.
  const auto [v_small, f_small] = bounce(WallParams{0.0, 1.0e5, 0.04}, m, v0);
  EXPECT_NEAR(1.0 - std::abs(v_small) / v0, 2.0 / 3.0 * 0.04 * v0, 1e-3);
}

FiveLinkSwcConfig base_config() {
  FiveLinkSwcConfig c;
  c.shape.qbar = 0.25;
  c.torso_control = true;
  c.gamma1 = 1.0;
  c.gamma_i = 0.5;
  c.speed_profile = {{0.0, 0.5}};
  return c;
}

/// A random state with the robot's front points inside the wall (wall at 0.1 m ahead of the foot).
X18 random_contact_state(const W& sys, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  X18 x{};
  x[0] = 0.2 + 0.03 * u(rng);
  x[1] = -0.15 + 0.1 * u(rng);
  x[2] = 0.4 + 0.01 * u(rng);
  x[3] = 0.37 + 0.01 * u(rng);
  x[4] = 0.3 + 0.2 * u(rng);
  for (int i = 5; i < 10; ++i) x[i] = 0.3 * u(rng);
  x[Base::kV] = 0.3;
  x[Base::kQ5d] = x[4] + 0.02 * u(rng);
  x[Base::kW5d] = 0.1 * u(rng);
  x[Base::kI] = 0.1;
  x[W::kXFoot] = 0.0;
  x[W::kWall] = 1.0;
  (void)sys;
  return x;
}

W wall_system(double X, FiveLinkControlLaw law = FiveLinkControlLaw::SwcExact) {
  FiveLinkSwcConfig c = base_config();
  c.law = law;
  FiveLinkSwcWallConfig w;
  w.wall = WallParams{X, 1.0e5, 1.5};  // stiffer than the default: most random states touch
  return W(c, w);
}

TEST(FiveLinkWallContact, GeneralizedForceMatchesThePointsOfTheTree) {
  const W sys = wall_system(0.1);
  std::mt19937 rng(3);
  for (int n = 0; n < 50; ++n) {
    const X18 x = random_contact_state(sys, rng);
    const auto q = W::q_of(x), qd = W::qd_of(x);
    const auto k = sys.wall_contact(x);
    // Penetrations from the tree's kinematics (independent of the closed-form p_x).
    const auto hip = five_link::hip_position(sys.robot(), q);
    const auto tor = five_link::torso_com_position(sys.robot(), q);
    EXPECT_NEAR(k.penetration[0], hip[0] - 0.1, 1e-14);
    EXPECT_NEAR(k.penetration[1], tor[0] - 0.1, 1e-14);
    // The points' x velocities by central differences of the tree's positions along qd.
    const double h = 1e-6;
    five_link::Vec5<double> qp, qm;
    for (int i = 0; i < 5; ++i) {
      qp[i] = q[i] + h * qd[i];
      qm[i] = q[i] - h * qd[i];
    }
    const double vh = (five_link::hip_position(sys.robot(), qp)[0] -
                       five_link::hip_position(sys.robot(), qm)[0]) /
                      (2 * h);
    const double vt = (five_link::torso_com_position(sys.robot(), qp)[0] -
                       five_link::torso_com_position(sys.robot(), qm)[0]) /
                      (2 * h);
    double P = 0.0;
    for (int i = 0; i < 5; ++i) P += qd[i] * k.Q[i];
    EXPECT_NEAR(P, -(k.force[0] * vh + k.force[1] * vt), 1e-6 * (1.0 + std::abs(P)));
    EXPECT_NEAR(k.power, P, 1e-9 * (1.0 + std::abs(P)));
    // Moment about the stance foot: -sum F_p y_p.
    EXPECT_NEAR(k.moment, -(k.force[0] * hip[1] + k.force[1] * tor[1]),
                1e-10 * (1.0 + std::abs(k.moment)));
    EXPECT_LE(k.force_x, 0.0);
  }
}

/// Central difference of f(state) along the flow of sys at (t, x).
template <class F>
double along_flow(const W& sys, double t, const X18& x, F f, double h = 1e-6) {
  const auto dx = sys.rhs(t, x);
  X18 xp = x, xm = x;
  for (int i = 0; i < W::kDim; ++i) {
    xp[i] += h * dx[i];
    xm[i] -= h * dx[i];
  }
  return (f(xp) - f(xm)) / (2 * h);
}

TEST(FiveLinkWallContact, EnergyMomentumAndGroundReactionBalanceWithTheWall) {
  for (auto law : {FiveLinkControlLaw::SwcExact, FiveLinkControlLaw::SwcPd}) {
    const W sys = wall_system(0.1, law);
    const auto& R = sys.robot();
    const double mtot = R.params.total_mass(), g = R.params.g, cl = R.params.c_l;
    std::mt19937 rng(11);
    int touching = 0;
    for (int n = 0; n < 30; ++n) {
      const X18 x = random_contact_state(sys, rng);
      const auto q = W::q_of(x), qd = W::qd_of(x);
      const auto k = sys.wall_contact(x);
      if (k.force[0] + k.force[1] > 1.0) ++touching;
      const auto loop = sys.closed_loop(0.0, x);
      const auto Bu = five_link::input_forces(loop.u);
      // dE/dt = qd^T (B u + Q_wall) - c_l (qd3^2 + qd4^2).
      double P = -cl * (qd[2] * qd[2] + qd[3] * qd[3]) + k.power;
      for (int i = 0; i < 5; ++i) P += qd[i] * Bu[i];
      const double dE = along_flow(sys, 0.0, x, [&](const X18& y) {
        return five_link::energy(R, five_link::State10<double>{y[0], y[1], y[2], y[3], y[4], y[5],
                                                               y[6], y[7], y[8], y[9]});
      });
      EXPECT_NEAR(dE, P, 1e-5 * (1.0 + std::abs(P)));
      // dp/dt = m_tot g x_com + sigma^T Q_wall (inputs and springs do not enter).
      const double dp = along_flow(sys, 0.0, x, [&](const X18& y) {
        return five_link_swc::stance_momentum(R, W::q_of(y), W::qd_of(y));
      });
      const double xcom = five_link::center_of_mass(R, q)[0];
      EXPECT_NEAR(dp, mtot * g * xcom + k.moment, 1e-5 * (1.0 + std::abs(dp)));
      // Newton for the whole robot: m_tot a_com = F_ground + F_wall + m_tot g_vec.
      const double ax = along_flow(sys, 0.0, x, [&](const X18& y) {
        return five_link::com_velocity(R, W::q_of(y), W::qd_of(y))[0];
      });
      const double ay = along_flow(sys, 0.0, x, [&](const X18& y) {
        return five_link::com_velocity(R, W::q_of(y), W::qd_of(y))[1];
      });
      const auto F = sys.ground_reaction(x, loop, k);
      const auto nrm = five_link::ground_normal<double>(R);
      const auto tan = five_link::ground_tangent<double>(R);
      const double Fx = F.normal * nrm[0] + F.tangent * tan[0];
      const double Fy = F.normal * nrm[1] + F.tangent * tan[1];
      EXPECT_NEAR(mtot * ax, Fx + k.force_x, 1e-4 * (1.0 + std::abs(Fx)));
      EXPECT_NEAR(mtot * ay, Fy - mtot * g, 1e-4 * (1.0 + std::abs(Fy)));
    }
    EXPECT_GE(touching, 20);
  }
}

IntegratorOptions wall_options(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.output_dt = 0.01;
  return o;
}

TEST(FiveLinkWallSystem, ExactLawKeepsYZeroedAtTheWallAndTheRemovalIsAnEvent) {
  FiveLinkSwcConfig c = base_config();
  FiveLinkSwcWallConfig w;
  w.wall.x = 1.09;  // 0.1 m ahead of the sixth stance foot (5 steps of 2 r0 sin qbar)
  w.t_remove = 6.0;
  {
    // At the default mu = 0.7 the exchange next to the wall needs |ft| = 0.92 fn of the new
    // stance foot (the wall pushes the hip back as it lands): the slip constraint ends the run
    // at that exchange. The wall's mechanics are checked below with mu = 1.
    const W at07(c, w);
    const auto r = integrate_dop853(at07, 0.0, at07.extend(at07.base().on_manifold(0.0, 1.0, 0.45)),
                                    wall_options(7.0));
    ASSERT_EQ(r.termination, Termination::Slipped) << r.message;
    ASSERT_GE(r.events.size(), 2u);
    const auto& slip = r.events.back();
    const auto& exchange = r.events[r.events.size() - 2];
    EXPECT_EQ(slip.guard, Base::kSlip);
    EXPECT_EQ(exchange.guard, Base::kExchangeForward);
    EXPECT_EQ(slip.t, exchange.t);
    bool touched = false;
    for (const auto& ev : r.events) touched |= ev.guard == W::kWallContact;
    EXPECT_TRUE(touched);
  }
  c.model.mu = 1.0;
  const W sys(c, w);
  const Base& b = sys.base();
  const X18 x0 = sys.extend(b.on_manifold(0.0, 1.0, 0.45));
  const auto r = integrate_dop853(sys, 0.0, x0, wall_options(7.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  double t_contact = -1.0, t_removed = -1.0, fmax = 0.0, ymax = 0.0;
  for (const auto& ev : r.events) {
    if (ev.guard == W::kWallContact && t_contact < 0.0) t_contact = ev.t;
    if (ev.guard == W::kWallRemoved) {
      t_removed = ev.t;
      EXPECT_EQ(ev.x_minus[W::kWall], 1.0);
      EXPECT_EQ(ev.x_plus[W::kWall], 0.0);
    }
  }
  EXPECT_GT(t_contact, 0.0);
  EXPECT_NEAR(t_removed, 6.0, 1e-12);
  double speed_before_removal = 1.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const auto& x = r.x[i];
    const auto k = sys.wall_contact(x);
    fmax = std::max(fmax, k.force[0] + k.force[1]);
    if (r.t[i] > t_removed) {
      EXPECT_EQ(k.force[0] + k.force[1], 0.0);
    }
    const auto loop = sys.closed_loop(r.t[i], x);
    for (double yi : loop.out.y) ymax = std::max(ymax, std::abs(yi));
    // The hip and the torso CoM never get far into the (padded, default) wall: a few cm.
    if (x[W::kWall] == 1.0) {
      EXPECT_LT(std::max(k.penetration[0], k.penetration[1]), 0.06);
    }
    if (std::abs(r.t[i] - 5.9) < 0.005)
      speed_before_removal = five_link::com_velocity(sys.robot(), W::q_of(x), W::qd_of(x))[0];
  }
  EXPECT_GT(fmax, 1.0);  // the wall pushed
  EXPECT_LE(ymax, 1e-9);
  EXPECT_LT(std::abs(speed_before_removal), 0.01);  // held at rest by the wall
}

TEST(FiveLinkWallSystem, AntiWindupSlowsTheIntegralWhileTheWallPushes) {
  FiveLinkSwcConfig c = base_config();
  FiveLinkSwcWallConfig w;
  w.wall.x = 0.05;
  const W on(c, w);
  w.hold_force = 0.0;
  const W off(c, w);
  std::mt19937 rng(5);
  const X18 x = random_contact_state(on, rng);
  const auto k = on.wall_contact(x);
  const double F = k.force[0] + k.force[1];
  ASSERT_GT(F, 1.0);
  const double raw = off.rhs(0.0, x)[Base::kI];
  EXPECT_NEAR(raw, 0.5 * (0.5 - x[Base::kV]), 1e-15);
  EXPECT_NEAR(on.rhs(0.0, x)[Base::kI], raw * 0.1 / (0.1 + F), 1e-15);
}

TEST(FiveLinkWallSystem, ValidationNamesTheParameter) {
  FiveLinkSwcWallConfig w;
  w.wall.x = std::nan("");
  EXPECT_THROW(w.validate(), InvalidArgument);
  w.wall.x = 1.0;
  w.wall.stiffness = 0.0;
  try {
    w.validate();
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("wall_stiffness"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swc
