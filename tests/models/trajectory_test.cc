// The compass biped along trajectories (DOP853 at rtol 1e-12, atol 1e-14): conservation laws,
// the reversing symmetry of eq. (4), the output dynamics of the controllers, derivatives of the
// flow map, and the momentum balance of every impact of a walk.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "swc/hybrid/compass_system.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/flow_map.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"
#include "swc/models/reduced_swc.h"

namespace swc {
namespace {

IntegratorOptions tight(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return o;
}

CompassSystemConfig config(ControllerKind k, ResetKind r = ResetKind::Impact) {
  CompassSystemConfig c;  // m1 = 2, m2 = 1.2, L = 0.4, b = 0.2, g = 9.81, level ground
  c.controller = k;
  c.reset = r;
  c.qbar = 0.3;
  c.gains = SwcGains{400.0, 40.0};
  return c;
}

/// The flow of a system without its guards: a hybrid run of it is a plain recorded integration.
template <class Sys>
struct FlowOnly {
  static constexpr int kDim = Sys::kDim;
  static constexpr int kMaxGuards = Sys::kMaxGuards;
  const Sys& sys;
  int num_guards() const { return 0; }
  const GuardSpec& guard(int i) const { return sys.guard(i); }
  template <class T>
  std::array<T, kDim> rhs(const T& t, const std::array<T, kDim>& x) const {
    return sys.rhs(t, x);
  }
  template <class T>
  std::array<T, kMaxGuards> guards(const T& t, const std::array<T, kDim>& x) const {
    return sys.guards(t, x);
  }
  bool admissible(int, double, const std::array<double, kDim>&) const { return false; }
  template <class T>
  std::array<T, kDim> reset(int i, const T& t, const std::array<T, kDim>& x) const {
    return sys.reset(i, t, x);
  }
};

// ---------------------------------------------------------------------------------------------
// Independent Cartesian kinematics (stance foot at the origin, e(q) = (sin q, cos q)), for the
// momentum balance of the impacts.

using V2 = std::array<double, 2>;
V2 e(double q) {
  return {std::sin(q), std::cos(q)};
}
V2 ed(double q) {
  return {std::cos(q), -std::sin(q)};
}
double cross(const V2& a, const V2& b) {
  return a[0] * b[1] - a[1] * b[0];
}

struct Body {
  V2 r[3], v[3];  // hip, stance-leg mass, swing-leg mass
  double m[3];
  V2 swing_foot;
};

Body body(const CompassParams& P, const State4<double>& x) {
  const double L = P.L, b = P.b;
  const V2 e1 = e(x[0]), e2 = e(x[1]), d1 = ed(x[0]), d2 = ed(x[1]);
  Body B;
  B.r[0] = {L * e1[0], L * e1[1]};
  B.r[1] = {(L - b) * e1[0], (L - b) * e1[1]};
  B.r[2] = {L * e1[0] - b * e2[0], L * e1[1] - b * e2[1]};
  B.v[0] = {L * d1[0] * x[2], L * d1[1] * x[2]};
  B.v[1] = {(L - b) * d1[0] * x[2], (L - b) * d1[1] * x[2]};
  B.v[2] = {L * d1[0] * x[2] - b * d2[0] * x[3], L * d1[1] * x[2] - b * d2[1] * x[3]};
  B.m[0] = P.m1;
  B.m[1] = B.m[2] = P.m2;
  B.swing_foot = {L * (e1[0] - e2[0]), L * (e1[1] - e2[1])};
  return B;
}

/// Angular momentum about the point c, counter-clockwise positive [kg m^2 / s].
double angular_momentum_about(const Body& B, const V2& c) {
  double h = 0.0;
  for (int i = 0; i < 3; ++i) h += B.m[i] * cross({B.r[i][0] - c[0], B.r[i][1] - c[1]}, B.v[i]);
  return h;
}

// ---------------------------------------------------------------------------------------------

TEST(CompassTrajectory, PassiveFlowConservesEnergy) {
  const CompassSystem sys(config(ControllerKind::None));
  const State4<double> x0{0.2, -0.1, 0.5, -0.3};
  // Without its guards the passive compass is a double pendulum: it falls through the ground
  // line and swings on for the whole 10 s, exercising large angles and speeds.
  const auto r = integrate_dop853(FlowOnly<CompassSystem>{sys}, 0.0, x0, tight(10.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  const double H0 = compass::energy(sys.model(), x0);
  double drift = 0.0, qmax = 0.0;
  for (const auto& x : r.x) {
    drift = std::max(drift, std::abs(compass::energy(sys.model(), x) - H0) / std::abs(H0));
    qmax = std::max(qmax, std::abs(x[0]));
  }
  std::printf(
      "[ measured ] passive flow, 10 s, %ld steps: max |H0(t) - H0(0)| / |H0| = %.2e "
      "(max |q1| = %.1f rad)\n",
      r.steps, drift, qmax);
  EXPECT_LT(drift, 1e-10);
  EXPECT_GT(qmax, 3.0);  // it did swing through the bottom
}

TEST(CompassTrajectory, PassiveFlowIsReversibleUnderTheMirror) {
  // R(q, p) = (-q, p) is a reversing symmetry on level ground, R o phi_t = phi_{-t} o R (eq. 4).
  // Composing with phi_t on the left: phi_t(R(phi_t(x))) = R(x), a forward-only check.
  const CompassSystem sys(config(ControllerKind::None));
  const CompassParams& P = sys.model();
  const IntegratorOptions o = tight(1.0);
  for (const State4<double>& x0 :
       {State4<double>{0.2, -0.1, 0.5, -0.3}, State4<double>{-0.25, 0.3, 1.2, 0.4}}) {
    for (double t : {0.5, 1.0}) {
      const auto y = flow_map_dop853(sys, 0.0, x0, t, o);
      const auto z = flow_map_dop853(sys, 0.0, compass::mirror_reset(P, y), t, o);
      const auto Rx = compass::mirror_reset(P, x0);
      double err = 0.0;
      for (int i = 0; i < 4; ++i) err = std::max(err, std::abs(z[i] - Rx[i]));
      std::printf("[ measured ] |phi_t(R(phi_t(x))) - R(x)| = %.2e at t = %.1f\n", err, t);
      EXPECT_LT(err, 1e-9) << "t = " << t;
      // Negative control: S(q, p) = (-q, -p) (the mirror composed with time reversal) commutes
      // with the flow instead, so the same check with S in place of R must fail.
      auto bad = y;
      bad[2] = -bad[2];
      bad[3] = -bad[3];
      const auto zb = flow_map_dop853(sys, 0.0, compass::mirror_reset(P, bad), t, o);
      double diff = 0.0;
      for (int i = 0; i < 4; ++i) diff = std::max(diff, std::abs(zb[i] - Rx[i]));
      EXPECT_GT(diff, 1e-3);
    }
  }
}

TEST(CompassTrajectory, ControlledEnergyIsConstantBetweenExchangesAndDropsAtEach) {
  const CompassSystemConfig c = config(ControllerKind::SwcExact, ResetKind::Impact);
  const CompassSystem sys(c);
  const CompassParams& P = sys.model();
  const double G = P.Gc(), K0 = 10.0;  // kinetic energy of the zero dynamics at the start [J]
  const State4<double> x0 = reduced::lift(P, -c.qbar, std::sqrt(2.0 * P.Mc() * K0));
  const auto r = integrate_dop853(sys, 0.0, x0, tight(0.6));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_GE(r.events.size(), 4u);
  // Along each segment H_c stays at its value at the segment start.
  double worst_flow = 0.0;
  double Hc = compass::controlled_energy(P, x0);
  std::size_t k = 1;  // r.x[0] = x0
  for (const auto& ev : r.events) {
    for (; k < r.t.size() && !(r.t[k] == ev.t && r.x[k] == ev.x_minus); ++k)
      worst_flow = std::max(worst_flow, std::abs(compass::controlled_energy(P, r.x[k]) - Hc) / Hc);
    worst_flow =
        std::max(worst_flow, std::abs(compass::controlled_energy(P, ev.x_minus) - Hc) / Hc);
    Hc = compass::controlled_energy(P, ev.x_plus);
    k += 2;  // x_minus, x_plus
  }
  // At each exchange the kinetic part p_c^2 / (2 M_c) is multiplied by cos^2(q1- - q2-), which
  // is cos^2(2 qbar) on the manifold; the potential part G cos q1 is unchanged (cos is even).
  double worst_jump = 0.0, worst_ratio = 0.0;
  for (const auto& ev : r.events) {
    EXPECT_EQ(ev.guard, 0);
    const double Km = compass::controlled_energy(P, ev.x_minus) - G * std::cos(ev.x_minus[0]);
    const double Kp = compass::controlled_energy(P, ev.x_plus) - G * std::cos(ev.x_plus[0]);
    const double c2 = std::pow(std::cos(ev.x_minus[0] - ev.x_minus[1]), 2);
    worst_jump = std::max(worst_jump, std::abs(Kp / Km - c2));
    worst_ratio = std::max(worst_ratio, std::abs(Kp / Km - std::pow(std::cos(2.0 * c.qbar), 2)));
    EXPECT_NEAR(G * std::cos(ev.x_plus[0]), G * std::cos(ev.x_minus[0]), 1e-10 * G);
  }
  std::printf(
      "[ measured ] SWC-exact, %zu exchanges: max relative drift of H_c along the flow "
      "%.2e; kinetic jump vs cos^2(q1-q2) %.1e, vs cos^2(2 qbar) %.1e\n",
      r.events.size(), worst_flow, worst_jump, worst_ratio);
  EXPECT_LT(worst_flow, 1e-10);
  EXPECT_LT(worst_jump, 1e-12);
  EXPECT_LT(worst_ratio, 1e-10);
}

TEST(CompassTrajectory, ExactZeroingGivesTheLinearOutputDynamics) {
  // With SwcExact, ydd = -Kp y - Kd ydot exactly; Kp = 400, Kd = 40 is critically damped:
  //   y(t) = (y0 + (ydot0 + 20 y0) t) exp(-20 t).
  const CompassSystem sys(config(ControllerKind::SwcExact));
  const State4<double> x0{-0.1, 0.15, 0.8, -0.3};
  const double y0 = 0.05, yd0 = 0.5;
  const auto r = integrate_dop853(FlowOnly<CompassSystem>{sys}, 0.0, x0, tight(2.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  double worst = 0.0, t_small = -1.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k], y = compass::output_y(r.x[k]);
    worst = std::max(worst, std::abs(y - (y0 + (yd0 + 20.0 * y0) * t) * std::exp(-20.0 * t)));
    if (t_small < 0.0 && std::abs(y) < 1e-6) t_small = t;
  }
  std::printf(
      "[ measured ] SWC-exact: max |y(t) - closed form| = %.2e over 2 s; |y| < 1e-6 from "
      "t = %.3f s\n",
      worst, t_small);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(t_small, 0.0);
  EXPECT_LT(t_small, 0.8);
  EXPECT_LT(std::abs(compass::output_y(r.x_final)), 1e-12);
}

TEST(CompassTrajectory, PdLoopDrivesYToAnOffsetOfOrderOneOverKp) {
  // The model-free PD of eq. (22) cannot zero y: holding the legs mirrored needs a torque tau*,
  // which the PD only produces from an error y ~ -tau* / Kp. From y = 0.05, hanging below the
  // foot (q1 ~ 3, a bounded motion, no guards), y decays with the slow closed-loop pole
  // ~ -Kp/Kd = -10 /s to that O(1/Kp) offset: tenfold gains give a tenfold smaller offset.
  const State4<double> x0{3.0, -2.95, 0.5, -0.5};
  CompassSystemConfig a = config(ControllerKind::SwcPd), b = a;
  b.gains = SwcGains{4000.0, 400.0};
  const CompassSystem sa(a), sb(b);
  const auto ra = integrate_dop853(FlowOnly<CompassSystem>{sa}, 0.0, x0, tight(2.0));
  const auto rb = integrate_dop853(FlowOnly<CompassSystem>{sb}, 0.0, x0, tight(2.0));
  ASSERT_EQ(ra.termination, Termination::ReachedTEnd) << ra.message;
  ASSERT_EQ(rb.termination, Termination::ReachedTEnd) << rb.message;
  const auto max_y = [](const HybridRunResult<4>& r, double t_from) {
    double m = 0.0;
    for (std::size_t k = 0; k < r.t.size(); ++k)
      if (r.t[k] >= t_from) m = std::max(m, std::abs(compass::output_y(r.x[k])));
    return m;
  };
  const double a_late = max_y(ra, 1.0), b_late = max_y(rb, 1.0), a_after = max_y(ra, 0.3);
  std::printf(
      "[ measured ] SWC-PD from y = 0.05: max |y| on [1, 2] s = %.2e (Kp 400) and %.2e "
      "(Kp 4000), ratio %.2f; max |y| after 0.3 s = %.2e; %ld / %ld steps\n",
      a_late, b_late, a_late / b_late, a_after, ra.steps, rb.steps);
  EXPECT_LT(a_after, 5e-3);  // 0.05 exp(-10 * 0.3) = 2.5e-3 plus the offset
  EXPECT_LT(a_late, 5e-3);
  EXPECT_GT(a_late, 1e-4);  // not zero: the PD is not exact zeroing
  EXPECT_NEAR(a_late / b_late, 10.0, 2.0);
}

TEST(CompassTrajectory, JetFlowDerivativesMatchCentralDifferences) {
  using J = ceres::Jet<double, 4>;
  const CompassSystem sys(config(ControllerKind::SwcPd));
  const State4<double> x0{-0.3, 0.3, 2.0, -2.0};
  const double t1 = 0.5;
  const IntegratorOptions o = tight(t1);
  std::array<J, 4> xj;
  for (int i = 0; i < 4; ++i) xj[i] = J(x0[i], i);
  const auto yj = flow_map_dop853(sys, 0.0, xj, t1, o);
  const double step = 1e-6;
  double ad[4][4], fd[4][4], worst = 0.0;
  for (int j = 0; j < 4; ++j) {
    State4<double> xp = x0, xm = x0;
    xp[j] += step;
    xm[j] -= step;
    const auto yp = flow_map_dop853(sys, 0.0, xp, t1, o);
    const auto ym = flow_map_dop853(sys, 0.0, xm, t1, o);
    for (int i = 0; i < 4; ++i) {
      ad[i][j] = yj[i].v[j];
      fd[i][j] = (yp[i] - ym[i]) / (2.0 * step);
      worst = std::max(worst, std::abs(ad[i][j] - fd[i][j]) / std::max(1.0, std::abs(fd[i][j])));
    }
  }
  // Central differences: truncation ~ step^2 |x'''| and rounding/tolerance noise ~ 1e-12 / step.
  const double tol = 1e-7;
  std::ostringstream table;
  table << "dx(t1)/dx0: Jet | central difference | difference\n";
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) table << ad[i][j] << " ";
    table << "| ";
    for (int j = 0; j < 4; ++j) table << fd[i][j] << " ";
    table << "| ";
    for (int j = 0; j < 4; ++j) table << ad[i][j] - fd[i][j] << " ";
    table << "\n";
  }
  std::printf(
      "[ measured ] flow-map Jacobian (SWC-PD, 0.5 s) vs central differences (step %.0e): "
      "max relative difference %.2e\n",
      step, worst);
  EXPECT_LT(worst, tol) << table.str();
  // The value part is the double flow map.
  const auto y = flow_map_dop853(sys, 0.0, x0, t1, o);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(yj[i].a, y[i], 1e-13);
}

TEST(CompassTrajectory, EveryImpactOfAWalkConservesAngularMomentaAboutContactAndHip) {
  const CompassSystem sys(config(ControllerKind::SwcPd, ResetKind::Impact));
  const CompassParams& P = sys.model();
  const auto r = integrate_dop853(sys, 0.0, {-0.3, 0.3, 2.0, -2.0}, tight(3.0));
  ASSERT_EQ(r.termination, Termination::ReachedTEnd) << r.message;
  ASSERT_GE(r.events.size(), 3u);
  double worst_c = 0.0, worst_h = 0.0, worst_pos = 0.0;
  for (const auto& ev : r.events) {
    ASSERT_NE(ev.guard, 2) << "fell at t = " << ev.t;
    const Body before = body(P, ev.x_minus), after = body(P, ev.x_plus);
    // (ii) whole robot about the new contact (the old swing foot; the new stance foot = origin).
    const double hc_before = angular_momentum_about(before, before.swing_foot);
    const double hc_after = angular_momentum_about(after, {0.0, 0.0});
    // (i) the trailing leg (old stance leg, new swing leg) about the hip.
    const V2 hip_b = before.r[0], hip_a = after.r[0];
    const double hh_before =
        P.m2 * cross({before.r[1][0] - hip_b[0], before.r[1][1] - hip_b[1]}, before.v[1]);
    const double hh_after =
        P.m2 * cross({after.r[2][0] - hip_a[0], after.r[2][1] - hip_a[1]}, after.v[2]);
    worst_c = std::max(worst_c, std::abs(hc_after - hc_before) / std::abs(hc_before));
    worst_h = std::max(worst_h, std::abs(hh_after - hh_before) / std::abs(hh_before));
    // The configuration is continuous: the hip stays where it was, relative to the new foot.
    worst_pos = std::max({worst_pos, std::abs(hip_a[0] - (hip_b[0] - before.swing_foot[0])),
                          std::abs(hip_a[1] - (hip_b[1] - before.swing_foot[1]))});
    // And it is the momentum p_c = p1 + p2 of the model (clockwise positive).
    EXPECT_NEAR(compass::reduced_momentum(P, ev.x_plus), -hc_before, 1e-12 * std::abs(hc_before));
    EXPECT_GT(compass::impact_report(P, ev.x_minus).energy_loss, 0.0);
  }
  std::printf(
      "[ measured ] SWC-PD walk, %zu impacts in 3 s: max relative change of the angular "
      "momentum about the contact %.1e, of the trailing leg about the hip %.1e\n",
      r.events.size(), worst_c, worst_h);
  EXPECT_LT(worst_c, 1e-13);
  EXPECT_LT(worst_h, 1e-13);
  EXPECT_LT(worst_pos, 1e-15);
}

}  // namespace
}  // namespace swc
