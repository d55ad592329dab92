// swc::math::sin/cos: accurate against libm, and bit for bit the same in the scalar path and in
// every lane of every SIMD width.
#include "swc/core/math.h"

#include <gtest/gtest.h>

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

TEST(Math, JetsCarryExactDerivatives) {
  const ceres::Jet<double, 1> x(0.7, 0);
  EXPECT_NEAR(math::sin(x).v[0], std::cos(0.7), 1e-15);
  EXPECT_NEAR(math::cos(x).v[0], -std::sin(0.7), 1e-15);
}

}  // namespace
}  // namespace swc
