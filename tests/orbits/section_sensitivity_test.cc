// The generic CVODES route (orbits/section_sensitivity.h): the Jacobian of the k-fold return map
// of a guard, for any hybrid system, against the Jet derivative of section_map (DOP853, an
// independent integrator and derivative route) and against closed forms: the rimless wheel
// (multiplier cos^2(2 alpha)), the wall oscillator with its second (time-dependent, terminal)
// guard, the ball on a vibrating table (time as a state); failure statuses and option checks.
#include "swc/orbits/section_sensitivity.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#include "common/canonical_systems.h"
#include "swc/core/error.h"
#include "swc/models/rimless_wheel.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {
namespace {

/// dP^k/dx of section_map by one Jet<N> pass (DOP853 at rtol = atol = 1e-13).
template <class Sys>
Eigen::Matrix<double, Sys::kDim, Sys::kDim> jet_section_jacobian(
    const Sys& sys, const std::array<double, Sys::kDim>& x, int guard, int k,
    std::array<double, Sys::kDim>* image = nullptr) {
  constexpr int N = Sys::kDim;
  using J = ceres::Jet<double, N>;
  std::array<J, N> xj;
  for (int i = 0; i < N; ++i) xj[i] = J(x[i], i);
  const auto r = section_map(sys, xj, guard, k, MapOptions{});
  EXPECT_TRUE(r.ok()) << r.message;
  Eigen::Matrix<double, N, N> M;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) M(i, j) = r.x[i].v[j];
    if (image) (*image)[i] = r.x[i].a;
  }
  return M;
}

template <class M>
std::string diff(const M& a, const M& b) {
  std::ostringstream s;
  s.precision(12);
  s << "cvodes:\n" << a << "\njet:\n" << b << "\ndifference:\n" << (a - b);
  return s.str();
}

template <class M>
double rel_err(const M& a, const M& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

RimlessWheelParams wheel_params() {
  RimlessWheelParams p;
  p.l = 1.0;
  p.alpha = std::numbers::pi / 8.0;  // 8 spokes
  p.gamma = 0.08;
  p.g = 9.81;
  return p;
}

TEST(SectionSensitivity, RimlessWheelAgreesWithJetAndTheClosedForm) {
  const RimlessWheel w(wheel_params());
  ASSERT_TRUE(w.gait_exists());
  const auto x = w.fixed_point();
  for (int k : {1, 3}) {
    SCOPED_TRACE(k);
    const auto r = section_jacobian_cvodes(w, x, 0, k, SensitivityOptions{});
    ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
    std::array<double, 2> image{};
    const Eigen::Matrix2d J = jet_section_jacobian(w, x, 0, k, &image);
    const double e = rel_err(r.jacobian, J);
    // Eigenvalues {cos^2k(2 alpha), 0}: the image lies on phi = gamma + alpha.
    const Eigen::Vector2cd ev = r.jacobian.eigenvalues();
    const double l_big = std::max(std::abs(ev[0]), std::abs(ev[1]));
    const double l_small = std::min(std::abs(ev[0]), std::abs(ev[1]));
    const double c2k = std::pow(w.multiplier(), k);
    std::printf(
        "[ measured ] rimless wheel, k = %d: max |J_cvodes - J_jet| = %.2e; multiplier "
        "%.15f vs cos^2k(2 alpha) %.15f (err %.2e), trivial %.1e; %ld steps\n",
        k, e, l_big, c2k, std::abs(l_big - c2k), l_small, r.steps);
    EXPECT_LT(e, 1e-9) << diff(r.jacobian, J);
    EXPECT_NEAR(l_big, c2k, 1e-9);
    EXPECT_LT(l_small, 1e-9);
    EXPECT_NEAR(r.jacobian(1, 1), c2k, 1e-9);  // dP/domega at the fixed point
    EXPECT_NEAR(r.x[0], x[0], 1e-12);          // the image is on the guard
    EXPECT_NEAR(r.x[1], x[1], 1e-9);           // a fixed point
    EXPECT_NEAR(r.x[1], image[1], 1e-9);
    EXPECT_EQ(r.guard, 0);
  }
}

// A 2-guard system: the wall oscillator with a terminal guard in t. Off the fixed point the
// return map of the wall is nonlinear in x (the event time moves), so the event-time correction
// is exercised.
TEST(SectionSensitivity, TwoGuardOscillatorAgreesWithJet) {
  testing::WallOscillator osc;
  osc.t_stop = 100.0;
  ASSERT_EQ(osc.num_guards(), 2);
  const std::array<double, 2> x{0.05, -1.3};  // near the wall, moving into it
  for (int k : {1, 2}) {
    SCOPED_TRACE(k);
    const auto r = section_jacobian_cvodes(osc, x, 0, k, SensitivityOptions{});
    ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
    std::array<double, 2> image{};
    const Eigen::Matrix2d J = jet_section_jacobian(osc, x, 0, k, &image);
    const double e = rel_err(r.jacobian, J);
    std::printf(
        "[ measured ] wall oscillator (2 guards), k = %d: max |J_cvodes - J_jet| = %.2e, "
        "|x - x_jet| = %.2e\n",
        k, e, std::max(std::abs(r.x[0] - image[0]), std::abs(r.x[1] - image[1])));
    EXPECT_LT(e, 1e-9) << diff(r.jacobian, J);
    EXPECT_NEAR(r.x[1], image[1], 1e-9);
    // The image lies on the wall: the first row of dP/dx vanishes.
    EXPECT_LT(r.jacobian.row(0).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Closed form at the fixed point (0, -1): P = identity on v, so dP/dx = diag(0, 1).
  const auto f = section_jacobian_cvodes(osc, {0.0, -1.0}, 0, 1, SensitivityOptions{});
  ASSERT_TRUE(f.ok()) << f.message;
  Eigen::Matrix2d expected;
  expected << 0.0, 0.0, 0.0, 1.0;
  EXPECT_LT((f.jacobian - expected).cwiseAbs().maxCoeff(), 1e-9) << f.jacobian;
  EXPECT_NEAR(f.period, std::numbers::pi, 1e-10);
}

// Time as a state (3 components, a guard in theta): the ball on a vibrating table.
TEST(SectionSensitivity, VibratingTableAgreesWithJet) {
  const testing::VibratingTableBall b;
  // A start on the table at phase 0.1, leaving upwards after the impact.
  const double th = 0.1;
  const std::array<double, 3> x{b.A * std::sin(b.omega * th), -4.0, th};
  const auto r = section_jacobian_cvodes(b, x, 0, 1, SensitivityOptions{});
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  const Eigen::Matrix3d J = jet_section_jacobian(b, x, 0, 1);
  const double e = rel_err(r.jacobian, J);
  std::printf(
      "[ measured ] vibrating table: max |J_cvodes - J_jet| / max(1, |J|) = %.2e "
      "(|J| = %.3g)\n",
      e, J.cwiseAbs().maxCoeff());
  EXPECT_LT(e, 1e-9) << diff(r.jacobian, J);
}

TEST(SectionSensitivity, FailuresAreStatuses) {
  const RimlessWheel w(wheel_params());
  // Too slow to pass the vertical: the trailing spoke touches down (terminal).
  const auto t = section_jacobian_cvodes(w, {w.fixed_point()[0], 0.5}, 0, 1, SensitivityOptions{});
  EXPECT_EQ(t.status, SensitivityStatus::Terminal) << t.message;
  EXPECT_EQ(t.guard, 1);
  EXPECT_FALSE(t.message.empty());
  SensitivityOptions short_flow;
  short_flow.t_max = 0.01;
  const auto n = section_jacobian_cvodes(w, w.fixed_point(), 0, 1, short_flow);
  EXPECT_EQ(n.status, SensitivityStatus::NoEvent) << n.message;
  SensitivityOptions few;
  few.max_steps = 5;
  const auto m = section_jacobian_cvodes(w, w.fixed_point(), 0, 1, few);
  EXPECT_EQ(m.status, SensitivityStatus::MaxSteps) << m.message;
  EXPECT_GE(m.steps + m.rejected_steps, 5);
  // The ceiling ball: after the elastic ceiling the floor (terminal) comes first.
  const testing::CeilingBall c;
  const auto fl = section_jacobian_cvodes(c, {c.h_ceiling, 1.0}, 0, 1, SensitivityOptions{});
  EXPECT_EQ(fl.status, SensitivityStatus::Terminal) << fl.message;
  // The first event alone (no reset first): from the floor upwards the ceiling comes first.
  const auto ev = event_jacobian_cvodes(c, 0.0, {0.0, 10.0}, -1, SensitivityOptions{});
  ASSERT_TRUE(ev.ok()) << ev.message;
  EXPECT_EQ(ev.guard, 0);
  EXPECT_NEAR(ev.t, c.ceiling_time(10.0), 1e-12);
  // dt*/dy0 and the event state: y- = h fixed, so d y-/d x0 = 0 (the first row).
  EXPECT_LT(ev.jacobian.row(0).cwiseAbs().maxCoeff(), 1e-10) << ev.jacobian;
  EXPECT_STREQ(to_string(SensitivityStatus::Grazing), "grazing");
}

TEST(SectionSensitivity, BadInputThrows) {
  const RimlessWheel w(wheel_params());
  const auto x = w.fixed_point();
  SensitivityOptions o;
  o.rtol = 0.0;
  EXPECT_THROW(section_jacobian_cvodes(w, x, 0, 1, o), InvalidArgument);
  EXPECT_THROW(section_jacobian_cvodes(w, x, 0, 0, SensitivityOptions{}), InvalidArgument);
  EXPECT_THROW(section_jacobian_cvodes(w, x, 1, 1, SensitivityOptions{}), InvalidArgument);
  EXPECT_THROW(section_jacobian_cvodes(w, x, 2, 1, SensitivityOptions{}), InvalidArgument);
  EXPECT_THROW(section_jacobian_cvodes(w, {NAN, 1.0}, 0, 1, SensitivityOptions{}), InvalidArgument);
  SensitivityOptions e;
  e.event_time_tol = 0.0;
  EXPECT_THROW(section_jacobian_cvodes(w, x, 0, 1, e), InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
