// Fixed points of return maps of any hybrid system (orbits/periodic_orbit.h) against closed forms:
// the rimless wheel's heel-strike map (omega* = sqrt(K) / sin(2 alpha), multiplier
// cos^2(2 alpha)) and a 24-state system (a wall oscillator as the clock and 11 kicked damped
// oscillators, fixed point and multipliers from the 2x2 matrix exponential); failures reported
// with their status; bad options rejected by name.
#include "swc/orbits/periodic_orbit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "swc/models/rimless_wheel.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once
#include "swc/orbits/periodic_orbit_multiple.h"

namespace swc::orbits {
namespace {

static_assert(DifferentiableSystem<RimlessWheel>);
static_assert(ParametrisedSystem<RimlessWheel>);

/// x0'' = -x0 with an elastic wall at x0 = 0 (Falling, v0 -> -v0): the clock, one firing every
/// pi. Copies i = 1..11: u'' = -u - c_i u' (c_i = 0.1 i), kicked by w -> w + 1 at every firing.
/// State (x0, v0, u1, w1, ..., u11, w11), N = 24.
/// Closed form: the clock's v0 is conserved in modulus (a family: fix v0); copy i has the fixed
/// point z_i* = (I - Phi_i)^-1 Phi_i (0, 1) with Phi_i = exp(A_i pi), and the multipliers
/// exp(pi (-c_i / 2 +- i w_i)), w_i = sqrt(1 - c_i^2 / 4).
struct KickedOscillators {
  static constexpr int kDim = 24;
  static constexpr int kMaxGuards = 1;
  static double damping(int i) { return 0.1 * i; }
  GuardSpec spec{"wall", Direction::Falling, GuardAction::Reset, Termination::Fell};
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const { return spec; }
  template <class T>
  std::array<T, 24> rhs(const T&, const std::array<T, 24>& x) const {
    std::array<T, 24> f;
    f[0] = x[1];
    f[1] = -x[0];
    for (int i = 1; i < 12; ++i) {
      f[2 * i] = x[2 * i + 1];
      f[2 * i + 1] = -x[2 * i] - T(damping(i)) * x[2 * i + 1];
    }
    return f;
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 24>& x) const {
    return {x[0]};
  }
  bool admissible(int, double, const std::array<double, 24>&) const { return true; }
  template <class T>
  std::array<T, 24> reset(int, const T&, const std::array<T, 24>& x) const {
    std::array<T, 24> y = x;
    y[1] = -x[1];
    for (int i = 1; i < 12; ++i) y[2 * i + 1] = x[2 * i + 1] + T(1.0);
    return y;
  }
  /// Phi_i(t) = e^{-c t / 2} (cos(w t) I + sin(w t) / w [[c/2, 1], [-1, -c/2]]).
  static Eigen::Matrix2d flow(int i, double t) {
    const double c = damping(i), w = std::sqrt(1.0 - c * c / 4.0);
    Eigen::Matrix2d B;
    B << c / 2.0, 1.0, -1.0, -c / 2.0;
    return std::exp(-c * t / 2.0) *
           (std::cos(w * t) * Eigen::Matrix2d::Identity() + std::sin(w * t) / w * B);
  }
};
static_assert(DifferentiableSystem<KickedOscillators>);

RimlessWheel wheel() {
  RimlessWheelParams p;  // l 1, alpha 0.3927 (8 spokes), gamma 0.08, g 9.81
  return RimlessWheel(p);
}

TEST(PeriodicOrbit, RimlessWheelFixedPointAndMultiplierMatchClosedForm) {
  const RimlessWheel w = wheel();
  const auto xs = w.fixed_point();
  const FixedPointSummary<2> s = return_map_fixed_point(w, {xs[0], 1.3 * xs[1]}, 0, {});
  ASSERT_TRUE(s.converged()) << to_string(s.status) << ": " << s.message;
  EXPECT_STREQ(to_string(s.status), "converged");
  std::printf("[rimless wheel] omega* = %.15f (closed form %.15f), |P - x| %.2g, %d iterations\n",
              s.x[1], xs[1], s.residual, s.iterations);
  EXPECT_NEAR(s.x[1], xs[1], 1e-10);
  EXPECT_NEAR(s.x[0], xs[0], 1e-12);
  EXPECT_LE(s.residual, 1e-10);
  EXPECT_EQ(s.unknowns, 2);
  EXPECT_EQ(s.jacobian_rank, 2);
  // DP = [[0, 0], [d omega- / d phi, c^2]] on the section: multipliers {c^2, 0}.
  const Eigen::EigenSolver<Eigen::Matrix2d> es(s.jacobian);
  std::vector<double> l{std::abs(es.eigenvalues()[0]), std::abs(es.eigenvalues()[1])};
  std::sort(l.begin(), l.end());
  EXPECT_NEAR(l[1], w.multiplier(), 1e-10);
  EXPECT_LE(l[0], 1e-10);
  EXPECT_NEAR(s.jacobian(1, 1), w.multiplier(), 1e-10);
}

TEST(PeriodicOrbit, TwentyFourStatesMatchClosedForm) {
  const KickedOscillators sys;
  std::array<double, 24> x0{};
  x0[1] = -1.0;  // on the wall, falling (the clock's family parameter, held fixed)
  FixedPointOptions o;
  o.fixed = {1};
  const FixedPointSummary<24> s = return_map_fixed_point(sys, x0, 0, o);
  ASSERT_TRUE(s.converged()) << to_string(s.status) << ": " << s.message;
  EXPECT_LE(s.residual, 1e-10);
  EXPECT_NEAR(s.period, std::numbers::pi, 1e-12);
  EXPECT_EQ(s.unknowns, 23);
  EXPECT_EQ(s.jacobian_rank, 23);
  double worst = 0.0;
  for (int i = 1; i < 12; ++i) {
    const Eigen::Matrix2d Phi = KickedOscillators::flow(i, std::numbers::pi);
    const Eigen::Vector2d z =
        (Eigen::Matrix2d::Identity() - Phi).inverse() * Phi * Eigen::Vector2d(0.0, 1.0);
    worst = std::max({worst, std::abs(s.x[2 * i] - z[0]), std::abs(s.x[2 * i + 1] - z[1])});
  }
  std::printf("[24 states] max |x - x*| over the copies %.2g, %d iterations\n", worst,
              s.iterations);
  EXPECT_LE(worst, 1e-10);
  // Multipliers: {1 (the clock's family), 0 (the section)} and the damped pairs.
  const Eigen::EigenSolver<Eigen::Matrix<double, 24, 24>> es(s.jacobian);
  std::vector<std::complex<double>> lam(es.eigenvalues().data(), es.eigenvalues().data() + 24);
  const auto take = [&](std::complex<double> want) {
    auto it = std::min_element(lam.begin(), lam.end(), [&](auto a, auto b) {
      return std::abs(a - want) < std::abs(b - want);
    });
    const double d = std::abs(*it - want);
    lam.erase(it);
    return d;
  };
  double dl = std::max(take(1.0), take(0.0));
  for (int i = 1; i < 12; ++i) {
    const double c = KickedOscillators::damping(i), w = std::sqrt(1.0 - c * c / 4.0);
    const std::complex<double> l = std::exp(std::complex<double>(-c / 2.0, w) * std::numbers::pi);
    dl = std::max({dl, take(l), take(std::conj(l))});
  }
  EXPECT_TRUE(lam.empty());
  std::printf("[24 states] max multiplier error %.2g\n", dl);
  EXPECT_LE(dl, 1e-9);
}

TEST(PeriodicOrbit, FailuresAreReportedWithTheirStatus) {
  const RimlessWheel w = wheel();
  // Too slow to pass the vertical after the impact: the wheel rolls back (terminal guard).
  const FixedPointSummary<2> a = return_map_fixed_point(w, {w.fixed_point()[0], 0.1}, 0, {});
  EXPECT_EQ(a.status, FixedPointStatus::MapFailureAtStart);
  EXPECT_EQ(a.map_status, SectionStatus::Terminal);
  EXPECT_FALSE(a.converged());
  EXPECT_EQ(a.termination, "NOT_STARTED");
  // One iteration from far away: the budget ends before the fixed point.
  FixedPointOptions o;
  o.max_iterations = 1;
  const FixedPointSummary<2> b =
      return_map_fixed_point(w, {w.fixed_point()[0], 3.0 * w.fixed_point()[1]}, 0, o);
  EXPECT_EQ(b.status, FixedPointStatus::NoConvergence);
  EXPECT_GT(b.residual, 1e-6);
  EXPECT_TRUE(std::isfinite(b.residual));
}

/// The rimless wheel whose flow throws when Ceres evaluates it (on Jets); on doubles (the start
/// and the final residual) it is the wheel. Counts the throws.
struct ThrowingWheel : RimlessWheel {
  explicit ThrowingWheel(const RimlessWheel& w) : RimlessWheel(w) {}
  std::shared_ptr<int> throws = std::make_shared<int>(0);
  template <class T>
  std::array<T, 2> rhs(const T& t, const std::array<T, 2>& x) const {
    if constexpr (!std::is_same_v<T, double>) {
      ++*throws;
      throw std::runtime_error("the flow failed on a Jet");
    }
    return RimlessWheel::rhs(t, x);
  }
};

// What a system throws during the solve comes back to the caller as itself (the solve does not
// turn it into a status, and Ceres does not evaluate the system again after it).
TEST(PeriodicOrbit, ExceptionsFromTheMapAreRethrownAfterTheSolve) {
  const ThrowingWheel w(wheel());
  const auto xs = w.fixed_point();
  try {
    (void)return_map_fixed_point(w, {xs[0], 1.3 * xs[1]}, 0, {});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the flow failed on a Jet");
  }
  EXPECT_EQ(*w.throws, 1);
  *w.throws = 0;
  try {
    (void)return_map_orbit(w, {std::array<double, 2>{xs[0], 1.3 * xs[1]}}, 0, {});
    ADD_FAILURE() << "no exception (multiple shooting)";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the flow failed on a Jet");
  }
  EXPECT_EQ(*w.throws, 1);
}

TEST(PeriodicOrbit, RejectsBadOptionsByName) {
  const RimlessWheel w = wheel();
  const auto expect_message = [&](const FixedPointOptions& o, int guard, const std::string& part) {
    try {
      return_map_fixed_point(w, w.fixed_point(), guard, o);
      ADD_FAILURE() << "no throw for " << part;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  FixedPointOptions o;
  o.fixed = {2};
  expect_message(o, 0, "fixed[0] = 2 is invalid");
  o.fixed = {0, 0};
  expect_message(o, 0, "fixed[1] = 0 is invalid: expected distinct");
  o.fixed = {0, 1};
  expect_message(o, 0, "fixed.size() = 2");
  o = {};
  o.k = 0;
  expect_message(o, 0, "k = 0 is invalid");
  o = {};
  o.residual_tol = 0.0;
  expect_message(o, 0, "residual_tol = 0 is invalid");
  o = {};
  o.map.rtol = -1.0;
  expect_message(o, 0, "map.");
  expect_message(FixedPointOptions{}, 1, "guard = 1");  // the terminal rollback guard
  EXPECT_THROW(return_map_fixed_point(w, {0.4, std::nan("")}, 0, {}), InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
