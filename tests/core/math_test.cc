// swc::math::sin/cos: accurate against libm, and bit for bit the same in the scalar path and in
// every lane of every SIMD width.
#include "swc/core/math.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "common/bitwise.h"
#include "common/simd_widths.h"

namespace swc {
namespace {

double UlpDistance(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) / std::abs(std::nextafter(b, INFINITY) - b);
}

TEST(Math, SinCosWithinTwoUlpOfLibm) {
  std::mt19937_64 rng(11);
  double worst_s = 0.0, worst_c = 0.0;
  for (double range : {1e-6, 1e-2, 0.8, 3.2, 20.0, 1e3, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 200000; ++i) {
      const double x = u(rng);
      // Distance in ulps of the result, except where the result is tiny against 1 (near a zero
      // of sin or cos the absolute error, about 1e-16 |x|, is the meaningful one).
      const double s = std::sin(x), c = std::cos(x);
      if (std::abs(s) > 1e-3) worst_s = std::max(worst_s, UlpDistance(math::sin(x), s));
      if (std::abs(c) > 1e-3) worst_c = std::max(worst_c, UlpDistance(math::cos(x), c));
      ASSERT_NEAR(math::sin(x), s, 4e-16 * std::max(1.0, std::abs(x))) << x;
      ASSERT_NEAR(math::cos(x), c, 4e-16 * std::max(1.0, std::abs(x))) << x;
    }
  }
  EXPECT_LE(worst_s, 2.0);
  EXPECT_LE(worst_c, 2.0);
  std::printf("math::sin within %.2f ulp, math::cos within %.2f ulp of libm\n", worst_s, worst_c);
  EXPECT_EQ(math::sin(0.0), 0.0);
  EXPECT_EQ(math::cos(0.0), 1.0);
}

template <int W>
void CheckLanesEqualScalar() {
  using B = Batch<W>;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-7.0, 7.0);
  for (int it = 0; it < 20000; ++it) {
    alignas(64) double x[W], s[W], c[W];
    for (int l = 0; l < W; ++l) x[l] = u(rng);
    const B xb = B::load_aligned(x);
    math::sin(xb).store_aligned(s);
    math::cos(xb).store_aligned(c);
    for (int l = 0; l < W; ++l) {
      ASSERT_TRUE(testing::same_bits(s[l], math::sin(x[l])))
          << "width " << W << " x = " << x[l] << ": sin " << testing::bits_text(s[l]) << " vs "
          << testing::bits_text(math::sin(x[l]));
      ASSERT_TRUE(testing::same_bits(c[l], math::cos(x[l])))
          << "width " << W << " x = " << x[l] << ": cos " << testing::bits_text(c[l]) << " vs "
          << testing::bits_text(math::cos(x[l]));
    }
  }
}

TEST(Math, BatchLanesAreBitwiseTheScalarKernelWidth4) {
  SWC_SKIP_UNLESS_WIDTH(4);
#if XSIMD_WITH_FMA3_AVX2
  CheckLanesEqualScalar<4>();
#endif
}

TEST(Math, BatchLanesAreBitwiseTheScalarKernelWidth8) {
  SWC_SKIP_UNLESS_WIDTH(8);
#if XSIMD_WITH_AVX512F
  CheckLanesEqualScalar<8>();
#endif
}

TEST(Math, SincosIsBitwiseSinAndCos) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int it = 0; it < 100000; ++it) {
    const double x = u(rng);
    double s, c;
    math::sincos(x, s, c);
    ASSERT_TRUE(testing::same_bits(s, math::sin(x))) << x;
    ASSERT_TRUE(testing::same_bits(c, math::cos(x))) << x;
  }
  const ceres::Jet<double, 2> xj(0.7, 1);
  ceres::Jet<double, 2> sj, cj;
  math::sincos(xj, sj, cj);
  EXPECT_TRUE(testing::same_bits(sj.a, math::sin(xj).a));
  EXPECT_TRUE(testing::same_bits(cj.a, math::cos(xj).a));
  EXPECT_TRUE(testing::same_bits(sj.v[1], math::sin(xj).v[1]));
  EXPECT_TRUE(testing::same_bits(cj.v[1], math::cos(xj).v[1]));
  EXPECT_EQ(sj.v[0], 0.0);
}

// math::sincos_n runs K kernels interleaved: each angle's sin and cos must be exactly those of
// its own math::sincos, whatever K and whatever the other angles (for double, every batch
// width, and the value and derivative of Jets).
bool SameBits(double a, double b) {
  return testing::same_bits(a, b);
}
template <int N>
bool SameBits(const ceres::Jet<double, N>& a, const ceres::Jet<double, N>& b) {
  if (!testing::same_bits(a.a, b.a)) return false;
  for (int i = 0; i < N; ++i)
    if (!testing::same_bits(a.v[i], b.v[i])) return false;
  return true;
}
template <class A>
bool SameBits(const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) {
  constexpr std::size_t W = xsimd::batch<double, A>::size;
  alignas(64) double x[W], y[W];
  a.store_aligned(x);
  b.store_aligned(y);
  for (std::size_t l = 0; l < W; ++l)
    if (!testing::same_bits(x[l], y[l])) return false;
  return true;
}

template <class T, std::size_t K, class Make>
void CheckSincosN(Make make, int iterations) {
  std::mt19937_64 rng(13 + K);
  std::uniform_real_distribution<double> u(-12.0, 12.0);
  const double special[] = {
      0.0, -0.0, 1e-300,       -1e-300, 0.7853981633974483, -2.356194490192345,
      1e5, -1e5, std::nan(""), INFINITY};
  for (int it = 0; it < iterations; ++it) {
    std::array<T, K> x, s, c;
    for (std::size_t j = 0; j < K; ++j) x[j] = make(it < 10 && j == 0 ? special[it] : u(rng), rng);
    math::sincos_n(x, s, c);
    for (std::size_t j = 0; j < K; ++j) {
      T s1, c1;
      math::sincos(x[j], s1, c1);
      ASSERT_TRUE(SameBits(s[j], s1)) << "K = " << K << ", angle " << j << ", it " << it;
      ASSERT_TRUE(SameBits(c[j], c1)) << "K = " << K << ", angle " << j << ", it " << it;
    }
  }
}

TEST(Math, SincosNIsBitwiseTheSincosOfEachAngle) {
  const auto d = [](double v, std::mt19937_64&) { return v; };
  CheckSincosN<double, 1>(d, 20000);
  CheckSincosN<double, 2>(d, 20000);
  CheckSincosN<double, 3>(d, 20000);
  CheckSincosN<double, 8>(d, 5000);
  const auto jet = [](double v, std::mt19937_64& rng) {
    ceres::Jet<double, 2> j(v, 0);
    j.v[1] = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    return j;
  };
  CheckSincosN<ceres::Jet<double, 2>, 3>(jet, 5000);
}

template <int W>
void CheckSincosNBatch() {
  using B = Batch<W>;
  const auto make = [](double v, std::mt19937_64& rng) {
    alignas(64) double x[W];
    std::uniform_real_distribution<double> u(-12.0, 12.0);
    x[0] = v;
    for (int l = 1; l < W; ++l) x[l] = u(rng);
    return B::load_aligned(x);
  };
  CheckSincosN<B, 1>(make, 5000);
  CheckSincosN<B, 3>(make, 5000);
  CheckSincosN<B, 4>(make, 5000);
}

TEST(Math, SincosNIsBitwiseTheSincosOfEachAngleWidth4) {
  SWC_SKIP_UNLESS_WIDTH(4);
#if XSIMD_WITH_FMA3_AVX2
  CheckSincosNBatch<4>();
#endif
}

TEST(Math, SincosNIsBitwiseTheSincosOfEachAngleWidth8) {
  SWC_SKIP_UNLESS_WIDTH(8);
#if XSIMD_WITH_AVX512F
  CheckSincosNBatch<8>();
#endif
}

TEST(Math, JetsCarryExactDerivatives) {
  const ceres::Jet<double, 1> x(0.7, 0);
  EXPECT_NEAR(math::sin(x).v[0], std::cos(0.7), 1e-15);
  EXPECT_NEAR(math::cos(x).v[0], -std::sin(0.7), 1e-15);
}

}  // namespace
}  // namespace swc
