// Multiple shooting of period-k orbits of the compass's stride maps on the generic tools
// (return_map_orbit of orbits/periodic_orbit_multiple.h in the canonical chart,
// tests/common/compass_orbits.h): k = 1 against single shooting, the passive compass gait's
// period-2 and period-4 orbits beyond its period doublings (Goswami et al.'s parameters), an
// unstable period-8 orbit that single shooting of S^8 cannot start from the same guess, sixteen
// strides on the sparse solver, and option validation.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "common/compass_orbits.h"
#include "swc/core/error.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/periodic_orbit_multiple.h"
#include "swc/orbits/periodic_schur.h"

namespace swc::orbits {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using testing::canonical_stride;
using testing::passive_compass;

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

/// S = F∘R1, the passive gait's stride map (the default reset of the compass's multiple shooting).
CompassSystem impact(const CompassParams& P) {
  return passive_compass(P, ResetKind::Impact);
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
  const CompassSystem sys = impact(P);
  for (int i = 0; i < strides; ++i) {
    const SectionResult<double, 4> r = canonical_stride(sys, z);
    EXPECT_TRUE(r.ok()) << r.message;
    if (!r.ok()) break;
    z = r.x;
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

/// Multiple shooting of S = F∘pre in the canonical chart: k points, components `fixed` of z_0
/// held (the compass's own solve had the same defaults: 50 iterations, residual_tol 1e-10).
MultipleShootingResult<4> shoot(const CompassSystem& sys, const std::vector<State4<double>>& z0,
                                std::vector<int> fixed = {}, int max_iterations = 50) {
  FixedPointOptions o;
  o.k = static_cast<int>(z0.size());
  o.fixed = std::move(fixed);
  o.max_iterations = max_iterations;
  return return_map_orbit(sys, z0, 0, o, CompassCanonicalChart{});
}

/// Single shooting of S^k, all four components free, 50 iterations.
FixedPointSummary<4> single(const CompassParams& P, const State4<double>& z0, int k) {
  return testing::canonical_fixed_point(impact(P), z0, {}, k, 50);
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
  return testing::canonical_stride_jacobian(impact(P), z, k);
}

/// A_{k-1} ... A_0 formed directly (fine for short, well-conditioned products).
Eigen::Matrix4d formed_product(const std::vector<Eigen::Matrix4d>& A) {
  Eigen::Matrix4d Phi = A.at(0);
  for (std::size_t i = 1; i < A.size(); ++i) Phi = A[i] * Phi;
  return Phi;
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
  const FixedPointSummary<4> ss = single(P, g, 1);
  ASSERT_TRUE(ss.converged()) << to_string(ss.status);
  const MultipleShootingResult<4> ms = shoot(impact(P), {g});  // all four components free
  ASSERT_TRUE(ms.converged()) << to_string(ms.status) << ": " << ms.message;
  EXPECT_LE(ms.residual, 1e-10);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(ms.x[0][j], ss.x[j], 1e-10) << "component " << j;
  EXPECT_NEAR(ms.period, ss.period, 1e-10);
  EXPECT_EQ(ms.unknowns, 4);
  EXPECT_EQ(ms.jacobian_rank, 4);  // dissipative gait: an isolated orbit
  EXPECT_EQ(ss.jacobian_rank, 4);
  // On the touchdown surface at the solution.
  EXPECT_NEAR(ms.x[0][0] + ms.x[0][1], 2.0 * P.slope, 1e-12);
  // Stable at 3 deg: every multiplier inside the unit circle; one is 0 (S maps onto the surface).
  const auto l = eig_sorted(ms.jacobians.at(0));
  EXPECT_LT(std::abs(l[0]), 1.0);
  EXPECT_LT(std::abs(l[3]), 1e-8);
}

TEST(MultipleShooting, K1ReproducesSymmetricSingleShootingWithAFixedFamilyParameter) {
  // Mirror reset, level ground (the paper's Fig. 3 model): a conservative map, a family of
  // orbits; fixing q1, q2 and p2 of z_0 leaves p1 alone, as the symmetric fixed point does.
  const CompassParams P{};
  const FixedPointSummary<4> ss = testing::symmetric_fixed_point(P, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(ss.converged()) << to_string(ss.status);
  const MultipleShootingResult<4> ms =
      shoot(passive_compass(P, ResetKind::Ideal), {{0.5, -0.5, 1.70, -0.047015}}, {0, 1, 3});
  ASSERT_TRUE(ms.converged()) << to_string(ms.status) << ": " << ms.message;
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(ms.x[0][j], ss.x[j], 1e-10) << "component " << j;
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
  const CompassSystem sys = passive_compass(P, ResetKind::Ideal);
  const FixedPointSummary<4> ss = testing::symmetric_fixed_point(P, 0.5, -0.047015, 1.70);
  ASSERT_TRUE(ss.converged()) << to_string(ss.status);
  const SectionResult<double, 4> s1 = canonical_stride(sys, ss.x);
  ASSERT_TRUE(s1.ok());
  const MultipleShootingResult<4> ms = shoot(sys, {ss.x, s1.x});
  ASSERT_TRUE(ms.converged()) << to_string(ms.status);
  EXPECT_EQ(ms.unknowns, 8);
  const Eigen::Matrix4d A = ms.jacobians.at(0);
  EXPECT_LE((A - ms.jacobians.at(1)).norm(), 1e-8);
  const double rank_tol = FixedPointOptions{}.rank_tol;
  const auto rank = [&](const Eigen::Matrix4d& M) {
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(M);
    const auto& sv = svd.singularValues();
    int r = 0;
    for (int i = 0; i < 4; ++i)
      if (sv[i] > rank_tol * std::max(sv[0], 1.0)) ++r;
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
    const MultipleShootingResult<4> ms = shoot(impact(goswami(deg)), {z});
    ASSERT_TRUE(ms.converged()) << deg << ": " << to_string(ms.status);
    z = ms.x[0];
    const auto l = eig_sorted(ms.jacobians.at(0));
    EXPECT_NEAR(l[0].imag(), 0.0, 0.0) << deg;  // the leading multiplier is real and negative
    lmin[n++] = l[0].real();
  }
  EXPECT_GT(lmin[0], -1.0);  // stable at 4.3 deg (measured -0.903)
  EXPECT_LT(lmin[1], -1.0);  // unstable at 4.4 deg (measured -1.009)
}

void check_period_k_attractor(double slope_deg, int k) {
  const CompassParams P = goswami(slope_deg);
  const CompassSystem sys = impact(P);
  const State4<double> z = settled_touchdown(P, 300);
  const std::vector<State4<double>> guess = testing::canonical_orbit_points(sys, z, k);
  ASSERT_EQ(static_cast<int>(guess.size()), k);
  const MultipleShootingResult<4> ms = shoot(sys, guess);
  ASSERT_TRUE(ms.converged()) << to_string(ms.status) << ": " << ms.message;
  // SPARSE_NORMAL_CHOLESKY is used only on SuiteSparse (periodic_orbit_multiple.h).
  EXPECT_EQ(ms.linear_solver, "SPARSE_NORMAL_CHOLESKY");
  EXPECT_LE(ms.residual, 1e-10);
  EXPECT_EQ(ms.jacobian_rank, 4 * k);
  ASSERT_EQ(static_cast<int>(ms.jacobians.size()), k);
  // Genuine: the k touchdowns are distinct (a repeated period-k/2 orbit would give a distance 0).
  EXPECT_GT(min_pairwise_distance(ms.x), 1e-3);
  double sum = 0.0;
  for (double t : ms.periods) sum += t;
  EXPECT_NEAR(sum, ms.period, 1e-12);
  // Independent: stride map on each point.
  for (int i = 0; i < k; ++i) {
    const SectionResult<double, 4> r = canonical_stride(sys, ms.x[i]);
    ASSERT_TRUE(r.ok());
    EXPECT_LE(dist(r.x, ms.x[(i + 1) % k]), 1e-10);
  }
  // Multipliers: periodic Schur on the k factors vs the eigenvalues of the single-shooting
  // Jacobian of S^k, at the orbit single shooting of S^k converges to from the same z_0.
  const FixedPointSummary<4> ss = single(P, guess[0], k);
  ASSERT_TRUE(ss.converged()) << to_string(ss.status);
  EXPECT_LE(dist(ss.x, ms.x[0]), 1e-9);
  const auto lm = multipliers_from_factors(ms.jacobians);
  const auto ls = eig_sorted(jacobian_of_power(P, ss.x, k));
  const auto ld = eig_sorted(formed_product(ms.jacobians));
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
    const MultipleShootingResult<4> s = shoot(impact(goswami(deg)), {z});
    EXPECT_TRUE(s.converged()) << deg << ": " << to_string(s.status);
    z = s.x[0];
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
    const MultipleShootingResult<4> p1 = shoot(impact(P), {zstar});
    ASSERT_TRUE(p1.converged()) << to_string(p1.status);
    const auto l = eig_sorted(p1.jacobians.at(0));
    EXPECT_LT(l[0].real(), -1.5);  // measured -1.705
  }
  // Single shooting of S^8 from g[0]: the guess is not usable (a stride falls).
  const FixedPointSummary<4> ss = single(P, g[0], k);
  EXPECT_FALSE(ss.converged());
  EXPECT_EQ(ss.status, FixedPointStatus::MapFailureAtStart);
  EXPECT_EQ(ss.map_status, SectionStatus::Terminal) << to_string(ss.map_status);
  EXPECT_NE(ss.message.find("fall"), std::string::npos) << ss.message;
  // Multiple shooting from the 8 guesses.
  const MultipleShootingResult<4> ms = shoot(impact(P), g, {}, 100);
  ASSERT_TRUE(ms.converged()) << to_string(ms.status) << ": " << ms.message;
  EXPECT_LE(ms.residual, 1e-10);
  EXPECT_EQ(ms.jacobian_rank, 32);
  EXPECT_GT(min_pairwise_distance(ms.x), 1e-2);  // genuine period 8 (measured 0.162)
  for (const auto& zi : ms.x) EXPECT_GT(dist(zi, zstar), 1e-2);  // not the period-1 orbit
  const auto lm = multipliers_from_factors(ms.jacobians);
  EXPECT_GT(std::abs(lm[0]), 10.0);  // unstable (measured -32.67)
  // Single shooting of S^8 converges from multiple shooting's z_0 to the same orbit, with the
  // same multipliers from its own Jacobian (a cross-check by an independent route).
  const FixedPointSummary<4> back = single(P, ms.x[0], k);
  ASSERT_TRUE(back.converged()) << to_string(back.status);
  EXPECT_LE(dist(back.x, ms.x[0]), 1e-9);
  const auto ls = eig_sorted(jacobian_of_power(P, back.x, k));
  EXPECT_NEAR(std::abs(lm[0] - ls[0]), 0.0, 1e-6 * std::abs(ls[0]));
  EXPECT_NEAR(std::abs(lm[1] - ls[1]), 0.0, 1e-6);
}

TEST(MultipleShooting, SixteenStridesOnTheSparseSolverAreFourRoundsOfThePeriodFourOrbit) {
  // k = 16 on the period-4 attractor at 5.0 deg (four rounds): 64 unknowns, against the period-4
  // solve from the same first four guesses.
  const CompassParams P = goswami(5.0);
  const CompassSystem sys = impact(P);
  const std::vector<State4<double>> g =
      testing::canonical_orbit_points(sys, settled_touchdown(P, 100), 16);
  ASSERT_EQ(static_cast<int>(g.size()), 16);
  const MultipleShootingResult<4> sp = shoot(sys, g);
  ASSERT_TRUE(sp.converged()) << to_string(sp.status);
  EXPECT_EQ(sp.linear_solver, "SPARSE_NORMAL_CHOLESKY");
  EXPECT_EQ(sp.unknowns, 64);
  EXPECT_EQ(sp.jacobian_rank, 64);
  // The 16 points are four rounds of the period-4 orbit: z_{i+4} = z_i.
  for (int i = 0; i < 12; ++i) EXPECT_LE(dist(sp.x[i], sp.x[i + 4]), 1e-9);
  const MultipleShootingResult<4> p4 = shoot(sys, {g[0], g[1], g[2], g[3]});
  ASSERT_TRUE(p4.converged()) << to_string(p4.status);
  for (int i = 0; i < 16; ++i) EXPECT_LE(dist(sp.x[i], p4.x[i % 4]), 1e-9) << "point " << i;
  EXPECT_NEAR(sp.period, 4.0 * p4.period, 1e-9);
}

TEST(MultipleShooting, FailingStrideAtTheGuessIsReportedNotSolved) {
  const CompassParams P = goswami(3.0);
  // Far too slow a stance leg: the hip falls back before touchdown.
  const State4<double> bad =
      compass::to_canonical(P, State4<double>{P.slope + 0.25, P.slope - 0.25, 0.05, 0.0});
  const MultipleShootingResult<4> ms = shoot(impact(P), {bad, bad});
  EXPECT_FALSE(ms.converged());
  EXPECT_EQ(ms.status, FixedPointStatus::MapFailureAtStart);
  EXPECT_EQ(ms.map_status, SectionStatus::Terminal) << to_string(ms.map_status);
  EXPECT_EQ(ms.termination, "NOT_STARTED");
  EXPECT_NE(ms.message.find("(segment 0)"), std::string::npos) << ms.message;
  EXPECT_TRUE(std::isinf(ms.residual));
}

TEST(MultipleShooting, IterationBudgetExhaustedIsNotConverged) {
  const CompassParams P = goswami(5.2);
  State4<double> zstar;
  const std::vector<State4<double>> g = perturbed_period_one(5.2, 8, 0.02, &zstar);
  const MultipleShootingResult<4> ms = shoot(impact(P), g, {}, 3);
  EXPECT_FALSE(ms.converged());
  EXPECT_EQ(ms.status, FixedPointStatus::NoConvergence);
  EXPECT_GT(ms.residual, 1e-10);
  EXPECT_EQ(static_cast<int>(ms.x.size()), 8);
}

TEST(MultipleShooting, BadOptionsThrowNamingTheOption) {
  const CompassParams P = goswami(3.0);
  const CompassSystem sys = impact(P);
  const State4<double> z{0.3, -0.2, 20.0, -1.0};
  const auto throws_with = [&](FixedPointOptions o, const std::vector<State4<double>>& g,
                               const std::string& what) {
    try {
      return_map_orbit(sys, g, 0, o, CompassCanonicalChart{});
      ADD_FAILURE() << "no throw for " << what;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  FixedPointOptions o;
  o.k = 0;
  throws_with(o, {}, "k = 0");
  o.k = kMaxReturnMapSegments + 1;
  throws_with(o, std::vector<State4<double>>(kMaxReturnMapSegments + 1, z), "k = 65");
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
  o.fixed = {0, 1, 2, 3};
  throws_with(o, {z}, "fixed");
  o = {};
  o.map.rtol = 0.0;
  throws_with(o, {z}, "map.rtol = 0");
  o = {};
  o.k = 2;
  throws_with(o, {z}, "x0.size() = 1");
  o = {};
  throws_with(o, {{0.3, NAN, 20.0, -1.0}}, "x0[0][1]");
  // Control: valid options run (whatever the guess gives) rather than throw.
  EXPECT_NO_THROW(return_map_orbit(sys, {z}, 0, FixedPointOptions{}, CompassCanonicalChart{}));
  CompassParams bad = P;
  bad.m1 = -1.0;
  EXPECT_THROW(impact(bad), InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
