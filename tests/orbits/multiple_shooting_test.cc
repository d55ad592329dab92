// Multiple shooting of period-k orbits (orbits/multiple_shooting.h): k = 1 against single
// shooting, the passive compass gait's period-2 and period-4 orbits beyond its period doublings
// (Goswami et al.'s parameters), an unstable period-8 orbit that single shooting of S^8 cannot
// start from the same guess, sparse vs dense, and option validation.
#include "swc/orbits/multiple_shooting.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "swc/core/error.h"
#include "swc/orbits/periodic_schur.h"
#include "swc/orbits/shooting.h"

namespace swc::orbits {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Goswami, Thuilot & Espiau (1998): m = 5, mH = 10, a = b = 0.5, l = 1.
CompassParams goswami(double slope_deg) {
  CompassParams P;
  P.m1 = 10.0;
  P.m2 = 5.0;
  P.L = 1.0;
  P.b = 0.5;
  P.g = 9.81;
  P.slope = slope_deg * kDeg;
  return P;
}

double dist(const State4<double>& a, const State4<double>& b) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s);
}

double min_pairwise_distance(const std::vector<State4<double>>& z) {
  double d = INFINITY;
  for (std::size_t i = 0; i < z.size(); ++i)
    for (std::size_t j = i + 1; j < z.size(); ++j) d = std::min(d, dist(z[i], z[j]));
  return d;
}

/// A touchdown state of the passive gait near its attractor at P.slope, by simulation: `strides`
/// strides of F∘R1 from a rough touchdown state z (the default is one for 4-5 deg slopes).
State4<double> settled_touchdown(const CompassParams& P, int strides,
                                 State4<double> z = {0.39, -0.23, 24.0, -0.77}) {
  for (int i = 0; i < strides; ++i) {
    const StrideResult<double> r = stride_FR1(P, z, StrideOptions{});
    EXPECT_TRUE(r.ok()) << r.message;
    if (!r.ok()) break;
    z = r.z;
  }
  return z;
}

/// The same at 3 deg from a pre-impact state with half inter-leg angle 0.25 rad and
/// qd = (1, -1.5) rad/s.
State4<double> settled_touchdown_3deg(int strides) {
  const CompassParams P = goswami(3.0);
  return settled_touchdown(
      P, strides,
      compass::to_canonical(P, State4<double>{P.slope + 0.25, P.slope - 0.25, 1.0, -1.5}));
}

ShootingOptions impact_shooting(int strides) {
  ShootingOptions o;
  o.reset = StrideReset::Impact;
  o.free = {true, true, true, true};
  o.strides = strides;
  o.max_iterations = 50;
  return o;
}

/// Eigenvalues of a 4x4 matrix sorted by decreasing modulus.
std::vector<std::complex<double>> eig_sorted(const Eigen::Matrix4d& A) {
  const Eigen::EigenSolver<Eigen::Matrix4d> es(A);
  std::vector<std::complex<double>> l(es.eigenvalues().data(), es.eigenvalues().data() + 4);
  std::sort(l.begin(), l.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return l;
}

/// The Jacobian of S^k at z from one Jet run (single shooting's derivative route).
Eigen::Matrix4d jacobian_of_power(const CompassParams& P, const State4<double>& z, int k) {
  using J = ceres::Jet<double, 4>;
  State4<J> zj;
  for (int i = 0; i < 4; ++i) zj[i] = J(z[i], i);
  const StrideResult<J> s = stride_map(P, zj, StrideReset::Impact, StrideOptions{}, k);
  EXPECT_TRUE(s.ok()) << s.message;
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) A(i, j) = s.z[i].v[j];
  return A;
}

/// The multipliers of the period-k orbit from the per-stride factors (product QR, no product
/// formed), sorted by decreasing modulus.
std::vector<std::complex<double>> multipliers_from_factors(const std::vector<Eigen::Matrix4d>& A) {
  std::vector<Eigen::MatrixXd> f(A.begin(), A.end());
  const PeriodicQrResult r = periodic_eigenvalues(f);
  EXPECT_TRUE(r.converged) << to_string(r.status);
  std::vector<std::complex<double>> l = r.eigenvalues;
  std::sort(l.begin(), l.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return l;
}

// ---------------------------------------------------------------------------------------------
TEST(MultipleShooting, K1ReproducesSingleShootingForTheImpactGait) {
  const CompassParams P = goswami(3.0);
  State4<double> g = settled_touchdown_3deg(60);
  g[0] += 0.01;  // a guess off the orbit (and off the touchdown surface)
  g[2] += 0.2;
  const ShootingSummary ss = solve_fixed_point(P, g, impact_shooting(1));
  ASSERT_TRUE(ss.converged) << ss.status_text();
  MultipleShootingOptions o;  // Impact, all four components free
  const MultipleShootingSummary ms = solve_periodic_orbit(P, {g}, o);
  ASSERT_TRUE(ms.converged) << ms.status_text() << ": " << ms.message;
  EXPECT_LE(ms.residual, 1e-10);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(ms.z[0][j], ss.z[j], 1e-10) << "component " << j;
  EXPECT_NEAR(ms.period, ss.period, 1e-10);
  EXPECT_EQ(ms.unknowns, 4);
  EXPECT_EQ(ms.jacobian_rank, 4);  // dissipative gait: an isolated orbit
  EXPECT_EQ(ss.jacobian_rank, 4);
  // On the touchdown surface at the solution.
  EXPECT_NEAR(ms.z[0][0] + ms.z[0][1], 2.0 * P.slope, 1e-12);
  // Stable at 3 deg: every multiplier inside the unit circle; one is 0 (S maps onto the surface).
  const auto l = eig_sorted(ms.jacobians.at(0));
  EXPECT_LT(std::abs(l[0]), 1.0);
  EXPECT_LT(std::abs(l[3]), 1e-8);
}

TEST(MultipleShooting, K1ReproducesSymmetricSingleShootingWithAFixedFamilyParameter) {
  // Mirror reset, level ground (the paper's Fig. 3 model): a conservative map, a family of
  // orbits; fixing q1, q2 and p2 of z_0 leaves p1 alone, as symmetric_fixed_point does.
  const CompassParams P{};
  const ShootingSummary ss = symmetric_fixed_point(P, 0.5, -0.047015, 1.70, ShootingOptions{});
  ASSERT_TRUE(ss.converged) << ss.status_text();
  MultipleShootingOptions o;
  o.reset = StrideReset::Mirror;
  o.free_first = {false, false, true, false};
  const MultipleShootingSummary ms = solve_periodic_orbit(P, {{0.5, -0.5, 1.70, -0.047015}}, o);
  ASSERT_TRUE(ms.converged) << ms.status_text() << ": " << ms.message;
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(ms.z[0][j], ss.z[j], 1e-10) << "component " << j;
  EXPECT_NEAR(ms.period, ss.period, 1e-10);
  EXPECT_EQ(ms.unknowns, 1);
  EXPECT_EQ(ms.jacobian_rank, 1);
}

TEST(MultipleShooting, MirrorFamilyMakesTheFullyFreeJacobianRankDeficient) {
  // All 8 components of a k = 2 Mirror problem free (level ground, Fig. 3 model), at the
  // symmetric period-1 orbit taken twice: H0 is conserved and Fix(F∘R) is a surface, so the
  // Jacobian is rank deficient. Independent route: with A_0 = A_1 = A, the Jacobian
  // [[A, -I], [-I, A]] acts as A - I on (u, u) and as A + I on (u, -u), so its rank is
  // rank(A - I) + rank(A + I).
  const CompassParams P{};
  const ShootingSummary ss = symmetric_fixed_point(P, 0.5, -0.047015, 1.70, ShootingOptions{});
  ASSERT_TRUE(ss.converged) << ss.status_text();
  const StrideResult<double> s1 = stride_FR(P, ss.z, StrideOptions{});
  ASSERT_TRUE(s1.ok());
  MultipleShootingOptions o;
  o.k = 2;
  o.reset = StrideReset::Mirror;
  const MultipleShootingSummary ms = solve_periodic_orbit(P, {ss.z, s1.z}, o);
  ASSERT_TRUE(ms.converged) << ms.status_text();
  EXPECT_EQ(ms.unknowns, 8);
  const Eigen::Matrix4d A = ms.jacobians.at(0);
  EXPECT_LE((A - ms.jacobians.at(1)).norm(), 1e-8);
  const auto rank = [&](const Eigen::Matrix4d& M) {
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(M);
    const auto& sv = svd.singularValues();
    int r = 0;
    for (int i = 0; i < 4; ++i)
      if (sv[i] > o.rank_tol * std::max(sv[0], 1.0)) ++r;
    return r;
  };
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  const int r_minus = rank(A - I), r_plus = rank(A + I);
  EXPECT_EQ(ms.jacobian_rank, r_minus + r_plus)
      << "rank(A - I) = " << r_minus << ", rank(A + I) = " << r_plus;
  EXPECT_LE(r_minus, 2);  // Fix(F∘R) is a surface: at least two directions are lost
  EXPECT_LE(r_plus, 3);   // F∘R is anti-symplectic on the energy level: a multiplier -1
  EXPECT_LT(ms.jacobian_rank, 8);
  RecordProperty("rank", ms.jacobian_rank);
}

// ---------------------------------------------------------------------------------------------
// The passive gait's period-1 orbit loses stability through a multiplier -1 between 4.3 and
// 4.4 deg; the attractor is period-2 at 4.6 deg and period-4 at 5.0 deg (Goswami et al.: period
// doubling, then chaos near 5.2 deg).

TEST(MultipleShooting, PeriodOneMultiplierCrossesMinusOneBetween4p3And4p4Degrees) {
  State4<double> z = settled_touchdown(goswami(4.3), 60);
  double lmin[2] = {0.0, 0.0};
  int n = 0;
  for (double deg : {4.3, 4.4}) {
    const CompassParams P = goswami(deg);
    MultipleShootingOptions o;
    const MultipleShootingSummary ms = solve_periodic_orbit(P, {z}, o);
    ASSERT_TRUE(ms.converged) << deg << ": " << ms.status_text();
    z = ms.z[0];
    const auto l = eig_sorted(ms.jacobians.at(0));
    EXPECT_NEAR(l[0].imag(), 0.0, 0.0) << deg;  // the leading multiplier is real and negative
    lmin[n++] = l[0].real();
  }
  EXPECT_GT(lmin[0], -1.0);  // stable at 4.3 deg (measured -0.903)
  EXPECT_LT(lmin[1], -1.0);  // unstable at 4.4 deg (measured -1.009)
}

void check_period_k_attractor(double slope_deg, int k) {
  const CompassParams P = goswami(slope_deg);
  const State4<double> z = settled_touchdown(P, 300);
  MultipleShootingOptions o;
  o.k = k;
  const std::vector<State4<double>> guess = stride_orbit_points(P, z, o.reset, o.stride, k);
  ASSERT_EQ(static_cast<int>(guess.size()), k);
  const MultipleShootingSummary ms = solve_periodic_orbit(P, guess, o);
  ASSERT_TRUE(ms.converged) << ms.status_text() << ": " << ms.message;
  EXPECT_TRUE(ms.suite_sparse);
  EXPECT_EQ(ms.linear_solver, "SPARSE_NORMAL_CHOLESKY");
  EXPECT_LE(ms.residual, 1e-10);
  EXPECT_EQ(ms.jacobian_rank, 4 * k);
  ASSERT_EQ(static_cast<int>(ms.jacobians.size()), k);
  // Genuine: the k touchdowns are distinct (a repeated period-k/2 orbit would give a distance 0).
  EXPECT_GT(min_pairwise_distance(ms.z), 1e-3);
  double sum = 0.0;
  for (double t : ms.periods) sum += t;
  EXPECT_NEAR(sum, ms.period, 1e-12);
  // Independent: stride map on each point.
  for (int i = 0; i < k; ++i) {
    const StrideResult<double> r = stride_FR1(P, ms.z[i], StrideOptions{});
    ASSERT_TRUE(r.ok());
    EXPECT_LE(dist(r.z, ms.z[(i + 1) % k]), 1e-10);
  }
  // Multipliers: periodic Schur on the k factors vs the eigenvalues of the single-shooting
  // Jacobian of S^k, at the orbit single shooting of S^k converges to from the same z_0.
  const ShootingSummary ss = solve_fixed_point(P, guess[0], impact_shooting(k));
  ASSERT_TRUE(ss.converged) << ss.status_text();
  EXPECT_LE(dist(ss.z, ms.z[0]), 1e-9);
  const auto lm = multipliers_from_factors(ms.jacobians);
  const auto ls = eig_sorted(jacobian_of_power(P, ss.z, k));
  const auto ld = eig_sorted(stride_jacobian_product(ms.jacobians));
  for (int i = 0; i < 3; ++i) {  // the fourth is 0 (S maps onto the surface)
    EXPECT_NEAR(std::abs(lm[i] - ls[i]), 0.0, 1e-7)
        << "multiplier " << i << ": " << lm[i] << " vs " << ls[i];
    EXPECT_NEAR(std::abs(lm[i] - ld[i]), 0.0, 1e-9) << "multiplier " << i;
  }
  EXPECT_LT(std::abs(lm[0]), 1.0);  // the attractor is stable
  EXPECT_LT(std::abs(lm[3]), 1e-8);
}

TEST(MultipleShooting, PassiveGaitPeriodTwoAt4p6Degrees) {
  check_period_k_attractor(4.6, 2);
}

TEST(MultipleShooting, PassiveGaitPeriodFourAt5p0Degrees) {
  check_period_k_attractor(5.0, 4);
}

// ---------------------------------------------------------------------------------------------
// At 5.2 deg the period-1 orbit is unstable (multiplier -1.70). Guesses: its point z* repeated
// 8 times, perturbed by 0.02 (q), 1 (p1), 0.1 (p2) with alternating, growing signs. Single
// shooting of S^8 from the first guess cannot even evaluate its residual (stride 6 of 8 falls);
// multiple shooting from the same 8 guesses converges to a genuine, unstable period-8 orbit.
std::vector<State4<double>> perturbed_period_one(double slope_deg, int k, double eps,
                                                 State4<double>* zstar) {
  // Continue the period-1 orbit in the slope from 4.3 deg (stable, reached by simulation) in
  // 0.1 deg steps: a deterministic route to the unstable point.
  State4<double> z = settled_touchdown(goswami(4.3), 60);
  for (double deg = 4.3; deg <= slope_deg + 1e-9; deg += 0.1) {
    const MultipleShootingSummary s = solve_periodic_orbit(goswami(deg), {z}, {});
    EXPECT_TRUE(s.converged) << deg << ": " << s.status_text();
    z = s.z[0];
  }
  *zstar = z;
  std::vector<State4<double>> g(k, z);
  for (int i = 0; i < k; ++i) {
    const double s = (i % 2 ? 1.0 : -1.0) * (1.0 + 0.1 * i);
    g[i][0] += eps * s;
    g[i][1] -= eps * s;
    g[i][2] += 50.0 * eps * s;
    g[i][3] += 5.0 * eps * s;
  }
  return g;
}

TEST(MultipleShooting, UnstablePeriodEightConvergesWhereSingleShootingOfS8CannotStart) {
  const CompassParams P = goswami(5.2);
  const int k = 8;
  State4<double> zstar;
  const std::vector<State4<double>> g = perturbed_period_one(5.2, k, 0.02, &zstar);
  // z* is the unstable period-1 orbit.
  {
    const MultipleShootingSummary p1 = solve_periodic_orbit(P, {zstar}, {});
    ASSERT_TRUE(p1.converged) << p1.status_text();
    const auto l = eig_sorted(p1.jacobians.at(0));
    EXPECT_LT(l[0].real(), -1.5);  // measured -1.705
  }
  // Single shooting of S^8 from g[0]: the guess is not usable (a stride falls).
  const ShootingSummary ss = solve_fixed_point(P, g[0], impact_shooting(k));
  EXPECT_FALSE(ss.converged);
  EXPECT_EQ(ss.status, FixedPointStatus::MapFailureAtStart);
  EXPECT_EQ(ss.stride_status, StrideStatus::Fell);
  EXPECT_EQ(ss.status_text(), "stride_fell");
  // Multiple shooting from the 8 guesses.
  MultipleShootingOptions o;
  o.k = k;
  o.max_iterations = 100;
  const MultipleShootingSummary ms = solve_periodic_orbit(P, g, o);
  ASSERT_TRUE(ms.converged) << ms.status_text() << ": " << ms.message;
  EXPECT_LE(ms.residual, 1e-10);
  EXPECT_EQ(ms.jacobian_rank, 32);
  EXPECT_GT(min_pairwise_distance(ms.z), 1e-2);  // genuine period 8 (measured 0.162)
  for (const auto& zi : ms.z) EXPECT_GT(dist(zi, zstar), 1e-2);  // not the period-1 orbit
  const auto lm = multipliers_from_factors(ms.jacobians);
  EXPECT_GT(std::abs(lm[0]), 10.0);  // unstable (measured -32.67)
  // Single shooting of S^8 converges from multiple shooting's z_0 to the same orbit, with the
  // same multipliers from its own Jacobian (a cross-check by an independent route).
  const ShootingSummary back = solve_fixed_point(P, ms.z[0], impact_shooting(k));
  ASSERT_TRUE(back.converged) << back.status_text();
  EXPECT_LE(dist(back.z, ms.z[0]), 1e-9);
  const auto ls = eig_sorted(jacobian_of_power(P, back.z, k));
  EXPECT_NEAR(std::abs(lm[0] - ls[0]), 0.0, 1e-6 * std::abs(ls[0]));
  EXPECT_NEAR(std::abs(lm[1] - ls[1]), 0.0, 1e-6);
}

TEST(MultipleShooting, SparseAndDenseGiveTheSameSolutionForSixteenStrides) {
  // k = 16 on the period-4 attractor at 5.0 deg (four rounds): 64 unknowns.
  const CompassParams P = goswami(5.0);
  MultipleShootingOptions o;
  o.k = 16;
  std::vector<State4<double>> g =
      stride_orbit_points(P, settled_touchdown(P, 100), o.reset, o.stride, o.k);
  ASSERT_EQ(static_cast<int>(g.size()), 16);
  o.linear_solver = MultipleShootingLinearSolver::Sparse;
  const MultipleShootingSummary sp = solve_periodic_orbit(P, g, o);
  o.linear_solver = MultipleShootingLinearSolver::Dense;
  const MultipleShootingSummary de = solve_periodic_orbit(P, g, o);
  ASSERT_TRUE(sp.converged) << sp.status_text();
  ASSERT_TRUE(de.converged) << de.status_text();
  EXPECT_EQ(sp.linear_solver, "SPARSE_NORMAL_CHOLESKY");
  EXPECT_TRUE(sp.suite_sparse);
  EXPECT_TRUE(sp.note.empty()) << sp.note;
  EXPECT_EQ(de.linear_solver, "DENSE_QR");
  EXPECT_FALSE(de.suite_sparse);
  EXPECT_EQ(sp.jacobian_rank, 64);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(sp.z[i][j], de.z[i][j], 1e-12 * std::max(1.0, std::abs(de.z[i][j])))
          << "point " << i << " component " << j;
  EXPECT_NEAR(sp.period, de.period, 1e-12 * sp.period);
  // The 16 points are four rounds of the period-4 orbit: z_{i+4} = z_i.
  for (int i = 0; i < 12; ++i) EXPECT_LE(dist(sp.z[i], sp.z[i + 4]), 1e-9);
}

TEST(MultipleShooting, FailingStrideAtTheGuessIsReportedNotSolved) {
  const CompassParams P = goswami(3.0);
  MultipleShootingOptions o;
  o.k = 2;
  // Far too slow a stance leg: the hip falls back before touchdown.
  const State4<double> bad =
      compass::to_canonical(P, State4<double>{P.slope + 0.25, P.slope - 0.25, 0.05, 0.0});
  const MultipleShootingSummary ms = solve_periodic_orbit(P, {bad, bad}, o);
  EXPECT_FALSE(ms.converged);
  EXPECT_EQ(ms.status, FixedPointStatus::MapFailureAtStart);
  EXPECT_EQ(ms.status_text(), "stride_fell_at_start");
  EXPECT_EQ(ms.termination, "NOT_STARTED");
  EXPECT_NE(ms.message.find("stride 1 of 2"), std::string::npos) << ms.message;
  EXPECT_TRUE(std::isinf(ms.residual));
}

TEST(MultipleShooting, IterationBudgetExhaustedIsNotConverged) {
  const CompassParams P = goswami(5.2);
  State4<double> zstar;
  const std::vector<State4<double>> g = perturbed_period_one(5.2, 8, 0.02, &zstar);
  MultipleShootingOptions o;
  o.k = 8;
  o.max_iterations = 3;
  const MultipleShootingSummary ms = solve_periodic_orbit(P, g, o);
  EXPECT_FALSE(ms.converged);
  EXPECT_EQ(ms.status, FixedPointStatus::NoConvergence);
  EXPECT_GT(ms.residual, 1e-10);
  EXPECT_EQ(static_cast<int>(ms.z.size()), 8);
}

TEST(MultipleShooting, BadOptionsThrowNamingTheOption) {
  const CompassParams P = goswami(3.0);
  const State4<double> z{0.3, -0.2, 20.0, -1.0};
  const auto throws_with = [&](MultipleShootingOptions o, const std::vector<State4<double>>& g,
                               const std::string& what) {
    try {
      solve_periodic_orbit(P, g, o);
      ADD_FAILURE() << "no throw for " << what;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  MultipleShootingOptions o;
  o.k = 0;
  throws_with(o, {}, "k = 0");
  o.k = 17;
  throws_with(o, std::vector<State4<double>>(17, z), "k = 17");
  o = {};
  o.max_iterations = 0;
  throws_with(o, {z}, "max_iterations = 0");
  o = {};
  o.residual_tol = -1.0;
  throws_with(o, {z}, "residual_tol = -1");
  o = {};
  o.rank_tol = 1.0;
  throws_with(o, {z}, "rank_tol = 1");
  o = {};
  o.reset = StrideReset::None;
  throws_with(o, {z}, "reset = none");
  o = {};
  o.free_first = {false, false, false, false};
  throws_with(o, {z}, "free_first");
  o = {};
  o.stride.rtol = 0.0;
  throws_with(o, {z}, "stride.rtol = 0");
  o = {};
  o.k = 2;
  throws_with(o, {z}, "z0.size() = 1");
  o = {};
  throws_with(o, {{0.3, NAN, 20.0, -1.0}}, "z0[0][1]");
  CompassParams bad = P;
  bad.m1 = -1.0;
  EXPECT_THROW(solve_periodic_orbit(bad, {z}, MultipleShootingOptions{}), InvalidArgument);
  EXPECT_THROW(stride_orbit_points(P, z, StrideReset::Impact, {}, 0), InvalidArgument);
  EXPECT_THROW(stride_jacobian_product({}), InvalidArgument);
  // The free components of z_1.. suffice when z_0 is held entirely (k >= 2).
  o = {};
  o.k = 2;
  o.free_first = {false, false, false, false};
  EXPECT_TRUE(o.invalid_reason().empty()) << o.invalid_reason();
}

}  // namespace
}  // namespace swc::orbits
