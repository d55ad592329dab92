// Continuation of periodic orbits of any parametrised hybrid system (orbits/return_map_problem.h)
// against closed forms: the rimless wheel in the slope gamma (omega*(gamma) = sqrt(K) / sin 2alpha,
// multiplier cos^2(2 alpha) at every point) and the SWC compass closed loop (exact zeroing, ideal
// reset) in the gain kp, along which the orbit on the zero-dynamics manifold does not move and the
// output's multiplier is -y(T) of y'' + kd y' + kp y = 0, y(0) = 1, y'(0) = 0.
#include "swc/orbits/return_map_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>

#include "swc/hybrid/compass_system.h"
#include "swc/models/rimless_wheel.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once

namespace swc::orbits {
namespace {

static_assert(ParametrisedSystem<CompassSystem>);
static_assert(DifferentiableSystem<CompassSystem>);

TEST(ReturnMapProblem, RimlessWheelFollowsTheClosedFormInGamma) {
  const RimlessWheel w{RimlessWheelParams{}};  // l 1, alpha 0.3927, gamma 0.08, g 9.81
  const ContinuationProblem p = return_map_problem(w, "gamma", 0, w.fixed_point(), {});
  EXPECT_TRUE(p.fixed_point_form);
  EXPECT_EQ(p.n, 2);
  ContinuationOptions o;
  o.mu_min = 0.02;
  o.mu_max = 0.2;
  o.ds_initial = 0.05;
  o.ds_max = 0.2;
  const auto xs = w.fixed_point();
  const ContinuationResult r =
      continue_branch(p, Eigen::Vector2d(xs[0], 1.1 * xs[1]), w.params().gamma, o);
  EXPECT_EQ(r.status, BranchStatus::ReachedBound);
  EXPECT_TRUE(r.special.empty());
  int checked = 0;
  double worst_w = 0.0, worst_l = 0.0;
  for (const auto& q : r.points) {
    if (!q.converged()) continue;
    const RimlessWheel at = w.with_parameter("gamma", q.mu);
    worst_w = std::max(worst_w, std::abs(q.x[1] - at.fixed_point_omega()));
    EXPECT_NEAR(q.x[0], q.mu + at.params().alpha, 1e-12);
    ASSERT_EQ(q.multipliers.size(), 2u);
    worst_l = std::max(
        {worst_l, std::abs(q.multipliers[0] - at.multiplier()), std::abs(q.multipliers[1])});
    EXPECT_EQ(q.stability, Stability::Stable);
    ++checked;
  }
  std::printf(
      "[rimless wheel, gamma 0.08 -> 0.2] %d points, max |omega - omega*| %.2g, "
      "max multiplier error %.2g\n",
      checked, worst_w, worst_l);
  EXPECT_GE(checked, 4);
  EXPECT_NEAR(r.points.back().mu, o.mu_max, 1e-12);
  EXPECT_LE(worst_w, 1e-10);
  EXPECT_LE(worst_l, 1e-10);
}

/// y(T) for y'' + kd y' + kp y = 0, y(0) = 1, y'(0) = 0 (any damping; kd^2 = 4 kp is the limit).
double unit_output(double kp, double kd, double T) {
  const std::complex<double> s = std::sqrt(std::complex<double>(kd * kd - 4.0 * kp));
  if (std::abs(s) < 1e-9) {
    const double r = -kd / 2.0;
    return (1.0 - r * T) * std::exp(r * T);
  }
  const std::complex<double> r1 = (-kd + s) / 2.0, r2 = (-kd - s) / 2.0;
  return ((r1 * std::exp(r2 * T) - r2 * std::exp(r1 * T)) / (r1 - r2)).real();
}

TEST(ReturnMapProblem, SwcClosedLoopInKpKeepsTheOrbitAndMatchesTheOutputMultiplier) {
  CompassSystemConfig cfg;  // Fig. 3 model, kp 400, kd 40
  cfg.controller = ControllerKind::SwcExact;
  cfg.reset = ResetKind::Ideal;
  cfg.qbar = 0.3;
  const CompassSystem sys(cfg);
  const std::array<double, 4> x0{0.3, -0.3, 2.5, -2.5};  // on M_i1, before the exchange
  // Every state of M_i1 is periodic (multiplier 1 along qd1): hold qd1; the projection onto
  // ydot = 0 gives a second 0 besides the section's.
  ReturnMapProblemOptions mo;
  mo.fixed = {2};
  mo.trivial_multipliers = {0.0, 1.0};
  const ContinuationProblem p = return_map_problem(sys, "kp", 0, x0, mo);
  EXPECT_FALSE(p.fixed_point_form);
  EXPECT_EQ(p.n, 3);
  ContinuationOptions o;
  o.mu_min = 400.0;
  o.mu_max = 900.0;
  o.ds_initial = 50.0;
  o.ds_min = 1e-3;
  o.ds_max = 200.0;
  o.max_turn_deg = 60.0;
  const ContinuationResult r = continue_branch(p, Eigen::Vector3d(0.3, -0.3, -2.5), 400.0, o);
  EXPECT_EQ(r.status, BranchStatus::ReachedBound) << r.message;
  int checked = 0;
  double worst_x = 0.0, worst_l = 0.0, T0 = r.points.front().period;
  for (const auto& q : r.points) {
    if (!q.converged()) continue;
    worst_x =
        std::max({worst_x, std::abs(q.x[0] - 0.3), std::abs(q.x[1] + 0.3), std::abs(q.x[2] + 2.5)});
    EXPECT_LE(q.map_residual, 1e-10);  // the dropped qd1 row holds too
    EXPECT_NEAR(q.period, T0, 1e-10);
    const double ly = -unit_output(q.mu, 40.0, q.period);
    const auto nt = nontrivial_multipliers(q.multipliers, p.trivial_multipliers);
    ASSERT_EQ(nt.size(), 1u);
    worst_l = std::max(worst_l, std::abs(nt[0] - ly));
    ++checked;
  }
  std::printf(
      "[SWC exact, qbar 0.3, kp 400 -> 900] %d points, T = %.12f, max |x - x0| %.2g, "
      "max |lambda_y - (-y(T))| %.2g\n",
      checked, T0, worst_x, worst_l);
  EXPECT_GE(checked, 3);
  EXPECT_LE(worst_x, 1e-10);
  EXPECT_LE(worst_l, 1e-9);
}

TEST(ReturnMapProblem, ParametersAreNamedAndValidated) {
  const RimlessWheel w{RimlessWheelParams{}};
  EXPECT_EQ(w.parameter("alpha"), RimlessWheelParams{}.alpha);
  EXPECT_EQ(w.with_parameter("gamma", 0.1).params().gamma, 0.1);
  try {
    w.with_parameter("gamma", -0.1);
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("gamma = -0.1 is invalid"), std::string::npos);
  }
  EXPECT_THROW(w.parameter("slope"), InvalidArgument);
  CompassSystemConfig cfg;
  cfg.controller = ControllerKind::SwcPd;
  const CompassSystem c(cfg);
  EXPECT_EQ(c.parameter_names().size(), 9u);
  EXPECT_EQ(c.with_parameter("kd", 12.0).config().gains.kd, 12.0);
  EXPECT_EQ(c.with_parameter("L", 0.5).parameter("L"), 0.5);
  for (const auto& [name, v, part] :
       std::vector<std::tuple<std::string, double, std::string>>{{"qbar", 2.0, "qbar = 2"},
                                                                 {"kp", -1.0, "kp = -1"},
                                                                 {"b", 0.0, "b = 0"},
                                                                 {"hip", 1.0, "\"hip\""}}) {
    try {
      c.with_parameter(name, v);
      ADD_FAILURE() << name;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(return_map_problem(w, "slope", 0, w.fixed_point(), {}), InvalidArgument);
  ReturnMapProblemOptions mo;
  mo.fd_step = 0.0;
  EXPECT_THROW(return_map_problem(w, "gamma", 0, w.fixed_point(), mo), InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
