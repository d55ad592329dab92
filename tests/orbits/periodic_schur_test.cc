// Product QR (periodic Schur) eigenvalues of matrix products, against Eigen on well-conditioned
// products and against exact eigenvalues on a graded product that Eigen cannot resolve.
#include "swc/orbits/periodic_schur.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include "swc/orbits/floquet.h"

namespace swc::orbits {
namespace {

using C = std::complex<double>;

std::vector<C> sorted(std::vector<C> l) {
  sort_by_modulus(l, nullptr);
  return l;
}

Eigen::MatrixXd random_matrix(std::mt19937& rng, int n) {
  std::normal_distribution<double> d(0.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = d(rng);
  return A;
}

/// max_i |a_i - b_i| / |b_i| after sorting both by modulus.
double max_rel(const std::vector<C>& a, const std::vector<C>& b) {
  EXPECT_EQ(a.size(), b.size());
  double e = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    e = std::max(e, std::abs(a[i] - b[i]) / std::abs(b[i]));
  return e;
}

TEST(PeriodicSchur, RandomWellConditionedProductsAgreeWithEigen) {
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 4, m = 1 + trial % 5;
    std::vector<Eigen::MatrixXd> F;
    Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < m; ++i) {
      F.push_back(Eigen::MatrixXd::Identity(n, n) + 0.5 * random_matrix(rng, n));
      P = (F.back() * P).eval();
    }
    const PeriodicQrResult r = periodic_eigenvalues(F);
    const auto ref = sorted_eigenvalues(P);
    worst = std::max(worst, max_rel(sorted(r.eigenvalues), ref));
    EXPECT_EQ(r.eigenvalues.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(r.log_moduli.size(), static_cast<std::size_t>(n));
  }
  std::printf("[periodic QR vs Eigen, 20 random products] max relative difference %.3g\n", worst);
  EXPECT_LE(worst, 1e-9);
}

TEST(PeriodicSchur, ComplexPairAndEqualModuliFormBlocks) {
  // A rotation by 0.7 rad scaled by 2, times diag-like factors: eigenvalues 2 e^{+-0.7 i}.
  const double th = 0.7;
  Eigen::MatrixXd A(2, 2);
  A << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  Eigen::MatrixXd S(2, 2);
  S << 1.0, 0.3, 0.2, 1.1;
  const Eigen::MatrixXd F0 = 2.0 * S * A, F1 = S.inverse();
  const PeriodicQrResult r =
      periodic_eigenvalues({F0, F1});  // F1 F0 = 2 S^-1 S A ... similar to 2A
  const auto l = sorted(r.eigenvalues);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_NEAR(std::abs(l[0] - std::polar(2.0, th)), 0.0, 1e-13);
  EXPECT_NEAR(std::abs(l[1] - std::polar(2.0, -th)), 0.0, 1e-13);
  ASSERT_EQ(r.blocks.size(), 1u);
  EXPECT_EQ(r.blocks[0], 2);
}

TEST(PeriodicSchur, LongProductKeepsTheSmallEigenvalues) {
  // 250 well-conditioned factors F_i = A D_i A^-1, D_i = d (1 + 0.1 sin i) with d = (4, 1.5, 0.5,
  // 0.25): the product is A (prod D_i) A^-1, eigenvalues prod_i d_j (1 + 0.1 sin i), spanning
  // about 1e+-150. Forming the product (entries ~1e150, rounding ~1e134) loses all but the
  // largest; the factors themselves each determine their eigenvalues to rounding.
  std::mt19937 rng(11);
  const int n = 4, m = 250;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) + 0.3 * random_matrix(rng, n);
  const Eigen::MatrixXd Ai = A.inverse();
  const Eigen::Vector4d d(4.0, 1.5, 0.5, 0.25);
  std::vector<Eigen::MatrixXd> F;
  Eigen::Vector4d log_exact = Eigen::Vector4d::Zero();
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < m; ++i) {
    const double s = 1.0 + 0.1 * std::sin(static_cast<double>(i));
    const Eigen::Vector4d di = s * d;
    for (int j = 0; j < n; ++j) log_exact[j] += std::log(di[j]);
    F.push_back(A * di.asDiagonal() * Ai);
    P = (F.back() * P).eval();
  }
  const PeriodicQrResult r = periodic_eigenvalues(F);
  ASSERT_TRUE(r.converged) << to_string(r.status);
  std::vector<double> lm = r.log_moduli;
  std::sort(lm.begin(), lm.end(), std::greater<>());
  double err = 0.0;
  for (int j = 0; j < n; ++j) err = std::max(err, std::abs(lm[j] - log_exact[j]));
  for (const auto& l : r.eigenvalues) EXPECT_GT(l.real(), 0.0);
  const auto formed = sorted_eigenvalues(P);
  double formed_err = 0.0;
  for (int j = 1; j < n; ++j)
    formed_err = std::max(formed_err, std::abs(std::log(std::abs(formed[j])) - log_exact[j]));
  std::printf(
      "[250 factors, eigenvalues e^%.1f .. e^%.1f] periodic QR max |log|l| error| %.3g "
      "(relative error of each eigenvalue, sweeps %d); formed product: largest %.3g, "
      "smaller ones max |log error| %.3g\n",
      log_exact[0], log_exact[3], err, r.sweeps,
      std::abs(std::log(std::abs(formed[0])) - log_exact[0]), formed_err);
  EXPECT_LE(err, 1e-10);
  EXPECT_GT(formed_err, 1.0);  // forming the product loses them (off by more than a factor e)
}

TEST(PeriodicSchur, ZeroFactorGivesZeroEigenvalue) {
  Eigen::MatrixXd F0(2, 2), F1(2, 2);
  F0 << 1.0, 0.0, 0.0, 0.0;  // a projection
  F1 << 2.0, 1.0, 0.5, 3.0;
  const PeriodicQrResult r = periodic_eigenvalues({F0, F1});
  const auto l = sorted(r.eigenvalues);
  EXPECT_NEAR(l[0].real(), 2.0, 1e-14);
  EXPECT_EQ(std::abs(l[1]), 0.0);
}

TEST(PeriodicSchur, RejectsBadInput) {
  EXPECT_THROW(periodic_eigenvalues({}), std::invalid_argument);
  EXPECT_THROW(
      periodic_eigenvalues({Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(3, 3)}),
      std::invalid_argument);
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(2, 2);
  F(0, 1) = std::nan("");
  EXPECT_THROW(periodic_eigenvalues({F}), std::invalid_argument);
  PeriodicQrOptions o;
  o.split_tol = 0.0;
  EXPECT_THROW(periodic_eigenvalues({Eigen::MatrixXd::Identity(2, 2)}, o), std::invalid_argument);
}

}  // namespace
}  // namespace swc::orbits
