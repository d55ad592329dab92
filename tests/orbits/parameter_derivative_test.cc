// Exact parameter derivatives (hybrid/hybrid_system.h, JetParametrisedSystem): a system whose
// parameters can be Jets gives the continuation problem's G_mu from the same Jet run as G_x
// (orbits/return_map_problem.h). Checked against the closed form of the rimless wheel's return
// map and against central differences of the double map (the route for other systems).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "swc/hybrid/compass_charts.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/models/rimless_wheel.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once
#include "swc/orbits/return_map_problem.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {
namespace {

static_assert(JetParametrisedSystem<RimlessWheel>);
static_assert(DifferentiableSystem<BasicRimlessWheel<ParameterJet<RimlessWheel>>>);
static_assert(JetParametrisedSystem<CompassSystem>);

// The heel-strike return map from x = (phi, omega) before the reset: the reset gives
// (phi - 2 alpha, c omega), c = cos 2 alpha, and the stance phase conserves
// omega^2 / 2 + (g / l) cos phi up to the guard phi = gamma + alpha, so
//   P_phi = gamma + alpha,
//   P_omega = sqrt(c^2 omega^2 + (2 g / l)(cos(phi - 2 alpha) - cos(gamma + alpha))),
// and dP/dgamma = (1, (g / l) sin(gamma + alpha) / P_omega) at fixed x.
TEST(ParameterDerivative, RimlessWheelGmuIsTheClosedFormAndMatchesCentralDifferences) {
  const RimlessWheel w{RimlessWheelParams{}};  // l 1, alpha 0.3927, gamma 0.08, g 9.81
  const auto& p = w.params();
  const std::array<double, 2> base = w.fixed_point();
  const ContinuationProblem pr = return_map_problem(w, "gamma", 0, base, {});
  // Off the fixed point: G_mu does not depend on being at a solution.
  const Eigen::Vector2d x(base[0] + 0.01, 1.2 * base[1]);
  const double mu = p.gamma;
  const ContinuationEval e = pr.eval(x, mu);
  ASSERT_TRUE(e.ok()) << e.failure;
  const double c = std::cos(2.0 * p.alpha);
  const double Pw =
      std::sqrt(c * c * x[1] * x[1] +
                2.0 * p.g / p.l * (std::cos(x[0] - 2.0 * p.alpha) - std::cos(mu + p.alpha)));
  EXPECT_NEAR(e.G[1], Pw - x[1], 1e-11);
  EXPECT_NEAR(e.Gmu[0], 1.0, 1e-10);
  EXPECT_NEAR(e.Gmu[1], p.g / p.l * std::sin(mu + p.alpha) / Pw, 1e-9);
  // Central differences of the double map at the same point (4th order).
  const auto P_at = [&](double m) {
    const RimlessWheel q = w.with_parameter("gamma", m);
    const auto r = section_map(q, std::array<double, 2>{x[0], x[1]}, 0, 1, MapOptions{});
    EXPECT_TRUE(r.ok()) << r.message;
    return r.x;
  };
  const double h = 1e-4;
  const auto a = P_at(mu + h), b = P_at(mu - h), a2 = P_at(mu + 2 * h), b2 = P_at(mu - 2 * h);
  for (int i = 0; i < 2; ++i) {
    const double cd = (8.0 * (a[i] - b[i]) - (a2[i] - b2[i])) / (12.0 * h);
    EXPECT_NEAR(e.Gmu[i], cd, 1e-8) << "component " << i;
  }
}

/// G_mu of return_map_problem (exact, from the Jet run) against 4th-order central differences of
/// the double return map at the same (x, mu); returns the largest difference.
template <class Sys>
double gmu_vs_central_differences(const Sys& sys, const std::string& param, int guard,
                                  const std::array<double, Sys::kDim>& x, double h) {
  const ContinuationProblem pr = return_map_problem(sys, param, guard, x, {});
  const double mu = sys.parameter(param);
  const ContinuationEval e = pr.eval(Eigen::Map<const Eigen::VectorXd>(x.data(), Sys::kDim), mu);
  EXPECT_TRUE(e.ok()) << e.failure;
  if (!e.ok()) return 1.0;
  const auto P_at = [&](double m) {
    const auto r = section_map(sys.with_parameter(param, m), x, guard, 1, MapOptions{});
    EXPECT_TRUE(r.ok()) << r.message;
    return r.x;
  };
  const auto a = P_at(mu + h), b = P_at(mu - h), a2 = P_at(mu + 2 * h), b2 = P_at(mu - 2 * h);
  double worst = 0.0;
  for (int i = 0; i < Sys::kDim; ++i) {
    const double cd = (8.0 * (a[i] - b[i]) - (a2[i] - b2[i])) / (12.0 * h);
    worst = std::max(worst, std::abs(e.Gmu[i] - cd) / std::max(1.0, std::abs(cd)));
  }
  return worst;
}

TEST(ParameterDerivative, CompassModelAndControllerParametersAreExact) {
  // The passive compass on a 3 degree slope (impact reset), from a touchdown state: every model
  // parameter.
  CompassSystemConfig passive;
  passive.model = CompassParams{10.0, 5.0, 1.0, 0.5, 9.81, 0.05235987755982988};
  const CompassSystem walker(passive);
  const std::array<double, 4> post{-0.2186688029, 0.3233885581, 1.0923835899, 0.3773739489};
  const auto pre = flow_to_event(walker, 0.0, post, std::optional<int>(0), MapOptions{});
  ASSERT_EQ(pre.status, SectionStatus::Ok) << pre.message;
  for (const char* p : {"m1", "m2", "L", "b", "g", "slope"}) {
    const double d = gmu_vs_central_differences(walker, p, 0, pre.x, 1e-4);
    EXPECT_LE(d, 1e-7) << p;
  }
  // The SWC closed loop (exact zeroing, ideal reset) on its exchange surface: qbar moves the
  // guard itself, kp and kd act through the torque.
  CompassSystemConfig swc;
  swc.controller = ControllerKind::SwcExact;
  swc.reset = ResetKind::Ideal;
  const CompassSystem loop(swc);
  const std::array<double, 4> x{0.3, -0.3, 2.5, -2.4};  // ydot != 0: the torque acts
  for (const char* p : {"qbar", "kp", "kd", "m1"}) {
    const double d = gmu_vs_central_differences(loop, p, 0, x, p[0] == 'k' ? 1e-2 : 1e-4);
    EXPECT_LE(d, 1e-7) << p;
  }
}

// The compass in its touchdown chart (CompassTouchdownChart, y = (q1, p1, p2) with
// q2 = 2 slope - q1, hybrid/compass_charts.h), the coordinates of its continuation: G_mu of
// return_map_problem includes how the chart moves with the parameter (for the slope the section
// itself moves), against 4th-order central differences of the double chart map P_C at the same y.
TEST(ParameterDerivative, CompassTouchdownChartGmuIncludesTheMovingSection) {
  CompassSystemConfig passive;
  passive.model = CompassParams{10.0, 5.0, 1.0, 0.5, 9.81, 0.05235987755982988};
  const CompassSystem walker(passive);
  const CompassTouchdownChart chart;
  const std::array<double, 4> post{-0.2186688029, 0.3233885581, 1.0923835899, 0.3773739489};
  const auto pre = flow_to_event(walker, 0.0, post, std::optional<int>(0), MapOptions{});
  ASSERT_EQ(pre.status, SectionStatus::Ok) << pre.message;
  const std::array<double, 3> y = chart.to_chart(walker, pre.x);
  for (const char* p : {"m1", "m2", "L", "b", "g", "slope"}) {
    const ContinuationProblem pr = return_map_problem(walker, p, 0, y, {}, chart);
    ASSERT_EQ(pr.n, 3);
    const double mu = walker.parameter(p);
    const ContinuationEval e = pr.eval(Eigen::Vector3d(y[0], y[1], y[2]), mu);
    ASSERT_TRUE(e.ok()) << e.failure;
    const auto P_at = [&](double m) {
      std::array<double, 3> out{};
      const auto r = chart_map(walker.with_parameter(p, m), chart, y, 0, 1, MapOptions{}, &out);
      EXPECT_TRUE(r.ok()) << r.message;
      return out;
    };
    const double h = 1e-4;
    const auto a = P_at(mu + h), b = P_at(mu - h), a2 = P_at(mu + 2 * h), b2 = P_at(mu - 2 * h);
    for (int i = 0; i < 3; ++i) {
      const double cd = (8.0 * (a[i] - b[i]) - (a2[i] - b2[i])) / (12.0 * h);
      EXPECT_LE(std::abs(e.Gmu[i] - cd) / std::max(1.0, std::abs(cd)), 1e-7)
          << p << ", component " << i << ": " << e.Gmu[i] << " vs " << cd;
    }
  }
}

}  // namespace
}  // namespace swc::orbits
