// The physics runs unchanged on SIMD batches, lane by lane equal to the double path up to the
// transcendental kernels' rounding.
#include <gtest/gtest.h>

#include <random>

#include "common/simd_widths.h"
#include "swc/core/simd.h"
#include "swc/hybrid/compass_system.h"

namespace swc {
namespace {

template <int W>
void CheckLanesAgree() {
  using B = Batch<W>;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> q(-0.6, 0.6), v(-3.0, 3.0);
  for (ControllerKind k : {ControllerKind::None, ControllerKind::SwcPd, ControllerKind::SwcExact}) {
    CompassSystemConfig c;
    c.controller = k;
    const CompassSystem sys(c);
    alignas(64) double lanes[4][W];
    for (int i = 0; i < 4; ++i)
      for (int l = 0; l < W; ++l) lanes[i][l] = i < 2 ? q(rng) : v(rng);
    State4<B> xb;
    for (int i = 0; i < 4; ++i) xb[i] = B::load_aligned(lanes[i]);
    const auto fb = sys.rhs(B(0.0), xb);
    const auto gb = sys.guards(B(0.0), xb);
    for (int l = 0; l < W; ++l) {
      const State4<double> x{lanes[0][l], lanes[1][l], lanes[2][l], lanes[3][l]};
      const auto f = sys.rhs(0.0, x);
      const auto g = sys.guards(0.0, x);
      alignas(64) double out[W];
      for (int i = 0; i < 4; ++i) {
        fb[i].store_aligned(out);
        EXPECT_NEAR(out[l], f[i], 1e-12 * (1.0 + std::abs(f[i]))) << "component " << i;
      }
      for (int i = 0; i < CompassSystem::kMaxGuards; ++i) {
        gb[i].store_aligned(out);
        EXPECT_NEAR(out[l], g[i], 1e-14) << "guard " << i;
      }
    }
  }
}

TEST(SimdScalar, PhysicsOnBatchesMatchesDoubleLaneByLaneWidth4) {
  SWC_SKIP_UNLESS_WIDTH(4);
#if XSIMD_WITH_FMA3_AVX2
  CheckLanesAgree<4>();
#endif
}

TEST(SimdScalar, PhysicsOnBatchesMatchesDoubleLaneByLaneWidth8) {
  SWC_SKIP_UNLESS_WIDTH(8);
#if XSIMD_WITH_AVX512F
  CheckLanesAgree<8>();
#endif
}

}  // namespace
}  // namespace swc
