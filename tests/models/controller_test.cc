// The SWC controllers (swc/control/swc_controller.h) against the Cartesian Euler–Lagrange reference
// (tests/common/mechanics_reference.h): exact output zeroing, the sign of the PD law of eq. (22)
// against the literal input of eq. (5), the impulsive zeroing projection; and the validation of
// CompassSystemConfig.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "common/mechanics_reference.h"
#include "swc/control/swc_controller.h"
#include "swc/core/error.h"
#include "swc/hybrid/compass_system.h"
#include "swc/models/compass.h"

namespace swc {
namespace {

using ref::show;
using J4 = ceres::Jet<double, 4>;

using ref::kSamples;
using ref::report;

/// ydd from the reference Euler–Lagrange accelerations with generalised force Q.
double ydd_ref(const CompassParams& P, const State4<double>& x, const Eigen::Vector2d& Q) {
  const Eigen::Vector2d a = ref::accelerations(P, {x[0], x[1], x[2], x[3]}, Q);
  return a[0] + a[1];
}

// ------------------------------------------------------------------------------------------
// Exact output zeroing: ydd = -Kp y - Kd ydot for every state, pointwise.

TEST(SwcController, ExactControllerImposesLinearOutputDynamics) {
  ref::Sampler S(41);
  double worst = 0.0, worst_ref = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const SwcGains K{S.uniform(0.0, 800.0), S.uniform(0.0, 80.0)};
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const double tau = control::swc_exact_torque(P, K, x);
    const State4<double> f = compass::flow(P, x, tau);
    const double ydd = f[2] + f[3];
    const double v = -K.kp * (x[0] + x[1]) - K.kd * (x[2] + x[3]);
    // Scale: the drift a0 = ydd(tau = 0) that the torque cancels, and the target v.
    const double a0 = ydd_ref(P, x, Eigen::Vector2d::Zero());
    const double scale = std::abs(a0) + std::abs(v) + P.g / P.L;
    const double err = std::abs(ydd - v) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-10) << "x " << show(x) << " Kp " << K.kp << " Kd " << K.kd << ": ydd " << ydd
                          << " vs -Kp y - Kd ydot " << v;
    // With the independent Euler–Lagrange accelerations and generalised force (-tau, tau).
    const double err_ref = std::abs(ydd_ref(P, x, Eigen::Vector2d(-tau, tau)) - v) / scale;
    worst_ref = std::max(worst_ref, err_ref);
    ASSERT_LE(err_ref, 1e-10) << "x " << show(x) << ": reference ydd differs from v";
  }
  report("exact SWC ydd + Kp y + Kd ydot (swc flow), rel", worst);
  report("exact SWC ydd + Kp y + Kd ydot (reference E-L), rel", worst_ref);
}

TEST(SwcController, HipTorqueDispatchesToTheConfiguredLaw) {
  ref::Sampler S(42);
  for (int n = 0; n < 50; ++n) {
    const CompassParams P = S.params();
    const SwcGains K{S.uniform(1.0, 800.0), S.uniform(1.0, 80.0)};
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    EXPECT_EQ(control::hip_torque(ControllerKind::None, P, K, x), 0.0);
    EXPECT_EQ(control::hip_torque(ControllerKind::SwcPd, P, K, x),
              -K.kp * (x[0] + x[1]) - K.kd * (x[2] + x[3]));
    EXPECT_EQ(control::hip_torque(ControllerKind::SwcExact, P, K, x),
              control::swc_exact_torque(P, K, x));
  }
}

// ------------------------------------------------------------------------------------------
// The sign of the hip torque.
//
// swc: the generalised force is Q = (-tau, +tau) (tau on the swing leg, reaction on the stance
// leg). Then ydd = a0 + c tau with c = (1, 1) M^-1 (-1, 1)^T = (M11 - M22) / det M > 0, and the PD
// law of eq. (22), tau = -Kp y - Kd ydot, pushes y back: for y > 0, ydot = 0 it gives ydd < 0.
// Eq. (5) read literally, z' = {z, H0} - {z, H1} u1 with H1 = q1 - q2 and u1 = tau, gives
// p' = -dH0/dq + (u1, -u1): Q = (+tau, -tau), and the same PD law then gives ydd > 0.

TEST(SwcController, PdLawIsStabilisingWithSwcSignAndDestabilisingWithLiteralEq5Sign) {
  ref::Sampler S(43);
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const SwcGains K{S.uniform(1.0, 800.0), S.uniform(1.0, 80.0)};
    const double q1 = S.uniform(-0.8, 0.8), y = S.uniform(0.01, 0.3);
    const double qd1 = S.uniform(-3.0, 3.0);
    const State4<double> x{q1, y - q1, qd1, -qd1};  // y > 0, ydot = 0
    const double tau = control::swc_pd_torque(K, x);
    ASSERT_LT(tau, 0.0);
    const double a0 = ydd_ref(P, x, Eigen::Vector2d::Zero());
    const double d_swc = ydd_ref(P, x, Eigen::Vector2d(-tau, tau)) - a0;
    const double d_literal = ydd_ref(P, x, Eigen::Vector2d(tau, -tau)) - a0;
    ASSERT_LT(d_swc, 0.0) << "the PD torque's contribution to ydd, swc sign, at " << show(x);
    ASSERT_GT(d_literal, 0.0) << "the PD torque's contribution to ydd, literal eq. (5), at "
                              << show(x);
    ASSERT_NEAR(d_swc, -d_literal, 1e-12 * std::abs(d_swc));
    // And swc's flow applies the swc sign.
    const auto f1 = compass::flow(P, x, tau), f0 = compass::flow(P, x, 0.0);
    ASSERT_NEAR(f1[2] + f1[3] - (f0[2] + f0[3]), d_swc, 1e-11 * std::abs(d_swc));
  }
  // Whole ydd, near rest with Fig. 3's parameters and the default gains: the torque dominates.
  const CompassParams P;
  const SwcGains K;
  for (const State4<double>& x :
       {State4<double>{0.05, -0.03, 0.0, 0.0}, State4<double>{-0.1, 0.15, 0.3, -0.3},
        State4<double>{0.2, -0.1, 1.0, -1.0}}) {
    const double tau = control::swc_pd_torque(K, x);
    const State4<double> f = compass::flow(P, x, tau);
    EXPECT_LT(f[2] + f[3], 0.0) << "swc: stabilising at " << show(x);
    EXPECT_LT(ydd_ref(P, x, Eigen::Vector2d(-tau, tau)), 0.0);
    EXPECT_GT(ydd_ref(P, x, Eigen::Vector2d(tau, -tau)), 0.0) << "literal eq. (5): destabilising";
  }
}

// Eq. (5) evaluated with Poisson brackets by Jets: its drift is swc's canonical flow at tau = 0,
// and its input field per unit u1 is (0, 0, +1, -1), the negative of swc's per unit tau.
TEST(SwcController, LiteralEq5InputEntersWithTheOppositeSign) {
  ref::Sampler S(44);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const auto p = ref::momenta(P, a[0], a[1], a[2], a[3]);
    const State4<double> z{a[0], a[1], p[0], p[1]};
    const State4<J4> zj{J4(z[0], 0), J4(z[1], 1), J4(z[2], 2), J4(z[3], 3)};
    // H0(q, p) = 1/2 p^T M^-1 p + U with the reference M; H1 = q1 - q2.
    const Eigen::Matrix<J4, 2, 2> M = ref::mass_matrix_jacobian(P, zj[0], zj[1]);
    const J4 det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
    const J4 H0 = J4(0.5) *
                      (M(1, 1) * zj[2] * zj[2] - J4(2.0) * M(0, 1) * zj[2] * zj[3] +
                       M(0, 0) * zj[3] * zj[3]) /
                      det +
                  ref::potential(P, zj[0], zj[1]);
    const J4 H1 = zj[0] - zj[1];
    // {z, H} = (dH/dp, -dH/dq).
    auto bracket = [](const J4& H) { return State4<double>{H.v[2], H.v[3], -H.v[0], -H.v[1]}; };
    const State4<double> drift = bracket(H0), b1 = bracket(H1);
    const State4<double> g0 = compass::flow_canonical(P, z, 0.0);
    const double scale = std::max(ref::max_abs(g0), ref::total_mass(P) * P.g * P.L);
    const double err = ref::max_abs_diff(drift, g0) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-12) << "{z, H0} " << show(drift) << "\nflow_canonical(z, 0) " << show(g0);
    // Input field of the literal eq. (5): -{z, H1} = (0, 0, 1, -1).
    const State4<double> literal_input{-b1[0], -b1[1], -b1[2], -b1[3]};
    ASSERT_EQ(literal_input[0], 0.0);
    ASSERT_EQ(literal_input[1], 0.0);
    ASSERT_EQ(literal_input[2], 1.0);
    ASSERT_EQ(literal_input[3], -1.0);
    // swc's input field per unit tau.
    const double tau = S.uniform(1.0, 30.0);
    const State4<double> g1 = compass::flow_canonical(P, z, tau);
    const State4<double> swc_input{(g1[0] - g0[0]) / tau, (g1[1] - g0[1]) / tau,
                                   (g1[2] - g0[2]) / tau, (g1[3] - g0[3]) / tau};
    const double su = scale / tau;
    ASSERT_LE(std::abs(swc_input[0]), 1e-15 * su);
    ASSERT_LE(std::abs(swc_input[1]), 1e-15 * su);
    ASSERT_NEAR(swc_input[2], -literal_input[2], 1e-13 * su);
    ASSERT_NEAR(swc_input[3], -literal_input[3], 1e-13 * su);
  }
  report("{z, H0} vs flow_canonical(tau = 0), rel", worst);
}

// ------------------------------------------------------------------------------------------
// The exact controller's impulsive projection: qd -> (p_c, -p_c) / M_c keeps the angular momentum
// about the stance foot (it is an internal impulse: p+ - p- is along (-1, 1), the direction of an
// impulsive hip torque) and sets ydot = 0.

TEST(SwcController, ExactZeroingProjectionKeepsReducedMomentumAndZeroesYdot) {
  ref::Sampler S(45);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const CompassParams P = S.params();
    const auto a = S.state();
    const State4<double> x{a[0], a[1], a[2], a[3]};
    const State4<double> y = control::exact_zeroing_projection(P, x);
    ASSERT_EQ(y[0], x[0]);
    ASSERT_EQ(y[1], x[1]);
    ASSERT_EQ(compass::output_ydot(y), 0.0);
    const auto pm = ref::momenta(P, x[0], x[1], x[2], x[3]);
    const auto pp = ref::momenta(P, y[0], y[1], y[2], y[3]);
    const double scale = std::abs(pm[0]) + std::abs(pm[1]) + 1e-300;
    const double err = std::abs((pp[0] + pp[1]) - (pm[0] + pm[1])) / scale;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-14 * 4) << "x " << show(x) << " -> " << show(y) << ": p " << show(pm)
                              << " -> " << show(pp);
    // The same as the Cartesian angular momentum about the stance foot.
    const ref::V2<double> o{0.0, 0.0};
    ASSERT_NEAR(ref::angular_momentum(P, y[0], y[1], y[2], y[3], o),
                ref::angular_momentum(P, x[0], x[1], x[2], x[3], o), 1e-14 * 4 * scale);
    // Idempotent.
    const State4<double> yy = control::exact_zeroing_projection(P, y);
    ASSERT_LE(ref::max_abs_diff(yy, y), 1e-14 * (ref::max_abs(y) + 1e-300));
  }
  report("projection: p1 + p2 change, rel", worst);
}

// ------------------------------------------------------------------------------------------
// 8. Validation of CompassSystemConfig.

void expect_rejected(const CompassSystemConfig& c, const std::string& name_eq_value) {
  try {
    c.validate();
    ADD_FAILURE() << "accepted, expected rejection: " << name_eq_value;
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(name_eq_value), std::string::npos) << "message: " << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << "message: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
  EXPECT_THROW(CompassSystem{c}, InvalidArgument) << name_eq_value;
}

TEST(CompassValidation, SystemConfigRejectsOutOfRangeWithNameValueAndExpected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const ControllerKind kind :
       {ControllerKind::None, ControllerKind::SwcExact, ControllerKind::SwcPd}) {
    auto with = [kind](auto f) {
      CompassSystemConfig c;
      c.controller = kind;
      f(c);
      return c;
    };
    EXPECT_NO_THROW(with([](CompassSystemConfig&) {}).validate());
    // Model parameters, through the config.
    expect_rejected(with([](CompassSystemConfig& c) { c.model.m1 = 0.0; }), "m1 = 0");
    expect_rejected(with([](CompassSystemConfig& c) { c.model.m1 = -3.0; }), "m1 = -3");
    expect_rejected(with([](CompassSystemConfig& c) { c.model.m2 = -0.5; }), "m2 = -0.5");
    expect_rejected(with([](CompassSystemConfig& c) { c.model.L = 0.0; }), "L = 0");
    expect_rejected(with([](CompassSystemConfig& c) { c.model.b = -0.125; }), "b = -0.125");
    expect_rejected(with([](CompassSystemConfig& c) { c.model.b = 0.75; }), "b = 0.75");
    expect_rejected(with([&](CompassSystemConfig& c) { c.model.m1 = nan; }), "m1 = nan");
    expect_rejected(with([&](CompassSystemConfig& c) { c.model.L = inf; }), "L = inf");
    // b = 0: M(q) singular, rejected by CompassParams::validate.
    expect_rejected(with([](CompassSystemConfig& c) { c.model.b = 0.0; }), "b = 0");
  }
  // qbar, for the SWC controllers only: 0 < qbar < pi/2.
  for (const ControllerKind kind : {ControllerKind::SwcExact, ControllerKind::SwcPd}) {
    auto with = [kind](auto f) {
      CompassSystemConfig c;
      c.controller = kind;
      f(c);
      return c;
    };
    expect_rejected(with([](CompassSystemConfig& c) { c.qbar = 0.0; }), "qbar = 0");
    expect_rejected(with([](CompassSystemConfig& c) { c.qbar = -0.25; }), "qbar = -0.25");
    expect_rejected(with([](CompassSystemConfig& c) { c.qbar = std::numbers::pi / 2; }),
                    "qbar = 1.5707963267948966");
    expect_rejected(with([](CompassSystemConfig& c) { c.qbar = 2.0; }), "qbar = 2");
    expect_rejected(with([&](CompassSystemConfig& c) { c.qbar = nan; }), "qbar = nan");
    expect_rejected(with([&](CompassSystemConfig& c) { c.qbar = inf; }), "qbar = inf");
    expect_rejected(with([&](CompassSystemConfig& c) { c.gains.kp = nan; }), "kp = nan");
    expect_rejected(with([&](CompassSystemConfig& c) { c.gains.kd = -inf; }), "kd = -inf");
    expect_rejected(with([](CompassSystemConfig& c) { c.gains.kp = -1.0; }), "kp = -1");
    expect_rejected(with([](CompassSystemConfig& c) { c.gains.kd = -1.0; }), "kd = -1");
    EXPECT_NO_THROW(with([](CompassSystemConfig& c) { c.qbar = 1.5; }).validate());
  }
  // The PD law needs positive gains; the exact controller accepts zero (pure feedback
  // linearisation).
  auto pd = [](double kp, double kd) {
    CompassSystemConfig c;
    c.controller = ControllerKind::SwcPd;
    c.gains = {kp, kd};
    return c;
  };
  expect_rejected(pd(0.0, 40.0), "kp = 0");
  expect_rejected(pd(400.0, 0.0), "kd = 0");
  CompassSystemConfig exact;
  exact.controller = ControllerKind::SwcExact;
  exact.gains = {0.0, 0.0};
  EXPECT_NO_THROW(exact.validate());
  // qbar is not used by the passive robot, so any value is accepted there.
  CompassSystemConfig passive;
  passive.qbar = 5.0;
  EXPECT_NO_THROW(passive.validate());
}

}  // namespace
}  // namespace swc
