// The batched step kernel (integrate/batch_kernel.h) that the library compiles per instruction set,
// called directly on a StepBlock: every lane's outcome is bitwise the scalar driver's
// (dop853_hybrid.h: compute_step), and the quiet flag is set exactly where no guard sample pair
// can hold a crossing.
#include "swc/integrate/batch_kernel.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "common/bitwise.h"
#include "common/simd_widths.h"
#include "common/standard_compass.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/kind_kernels.h"  // the library's kernel declarations (dop853::library_batch_step)

namespace swc {
namespace {

/// The standard workload's system (tests/common/standard_compass.h).
CompassSystem StandardSystem() {
  return testing::StandardCompass();
}

constexpr int W = 4;
constexpr int N = CompassSystem::kDim;
constexpr int G = CompassSystem::kMaxGuards;
constexpr int M = dop853::kGuardSubintervals;

struct Lane {
  dop853::StepRequest<N> rq;
  std::array<double, G> g0;
};

/// A step of length h from x at t = 0.1, with k0 = f(t, x) and g0 = the guards at (t, x).
Lane MakeLane(const CompassSystem& sys, const std::array<double, N>& x, double h) {
  Lane l;
  l.rq.t = 0.1;
  l.rq.h = h;
  l.rq.t_new = 0.1 + h;
  l.rq.err_old = 3e-3;
  l.rq.x = x;
  l.rq.k0 = sys.rhs(0.1, x);
  l.g0 = sys.guards(0.1, x);
  return l;
}

void Fill(dop853::StepBlock<W, N, G>& b, int l, const Lane& lane) {
  b.t[l] = lane.rq.t;
  b.h[l] = lane.rq.h;
  b.t_new[l] = lane.rq.t_new;
  b.err_old[l] = lane.rq.err_old;
  for (int n = 0; n < N; ++n) {
    b.x[n][l] = lane.rq.x[n];
    b.k0[n][l] = lane.rq.k0[n];
  }
  for (int i = 0; i < G; ++i) b.g0[i][l] = lane.g0[i];
}

/// 1 when every consecutive pair of g0, g[0..M-1] has a product > 0 for every guard (computed
/// here from the scalar driver's samples, independently of the kernel's SIMD mask).
double ExpectedQuiet(const Lane& lane, const dop853::StepOutcome<N, G>& o) {
  for (int i = 0; i < G; ++i) {
    double prev = lane.g0[i];
    for (int j = 0; j < M; ++j) {
      if (!(prev * o.g[j][i] > 0.0)) return 0.0;
      prev = o.g[j][i];
    }
  }
  return 1.0;
}

TEST(BatchKernel, LanesAreBitwiseTheScalarDriverAndQuietMarksNoCrossing) {
  SWC_SKIP_UNLESS_CPU_WIDTH(4);
  const CompassSystem sys = StandardSystem();
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  // Lane 0: mid-stride, a short step (no guard near): quiet. Lane 1: just before q1 = qbar, a
  // step across it: not quiet. Lane 2: as lane 0 but its start value of guard 0 has the other
  // sign (as if the lane had just crossed): not quiet. Lane 3: a step so long it is rejected.
  const std::array<Lane, W> lanes{MakeLane(sys, {-0.1, 0.1, 1.5, -1.5}, 2e-4),
                                  MakeLane(sys, {0.2999, -0.2999, 1.5, -1.5}, 2e-4),
                                  MakeLane(sys, {-0.1, 0.1, 1.5, -1.5}, 2e-4),
                                  MakeLane(sys, {-0.1, 0.1, 1.5, -1.5}, 0.02)};
  dop853::StepBlock<W, N, G> b;
  for (int l = 0; l < W; ++l) Fill(b, l, lanes[l]);
  b.g0[0][2] = -b.g0[0][2];
  dop853::library_batch_step(dop853::IsaAvx2{}, sys, opt.rtol, opt.atol, b);

  const std::array<double, W> quiet{1.0, 0.0, 0.0, 0.0};
  for (int l = 0; l < W; ++l) {
    dop853::Workspace<double, N> w{};
    dop853::StepOutcome<N, G> o;
    dop853::compute_step(sys, opt, lanes[l].rq, 0.0, w, o);
    ASSERT_TRUE(o.finite) << "lane " << l;
    EXPECT_NE(b.finite[l], 0.0) << "lane " << l;
    EXPECT_TRUE(testing::same_bits(b.err[l], o.err)) << "lane " << l;
    EXPECT_TRUE(testing::same_bits(b.h_factor[l], o.h_factor)) << "lane " << l;
    const bool accepted = o.err <= 1.0;
    EXPECT_EQ(accepted, l != 3) << "lane " << l << " err " << o.err;
    if (!accepted) continue;
    for (int n = 0; n < N; ++n) {
      EXPECT_TRUE(testing::same_bits(b.y1[n][l], o.y1[n])) << "lane " << l << " y1 " << n;
      EXPECT_TRUE(testing::same_bits(b.k12[n][l], o.k12[n])) << "lane " << l << " k12 " << n;
      for (int i = 0; i < 8; ++i)
        EXPECT_TRUE(testing::same_bits(b.r[i][n][l], o.dense.r[i][n])) << "lane " << l;
    }
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < G; ++i)
        EXPECT_TRUE(testing::same_bits(b.g[j][i][l], o.g[j][i])) << "lane " << l << " g " << j;
    Lane as_filled = lanes[l];
    as_filled.g0[0] = b.g0[0][l];
    EXPECT_EQ(b.quiet[l], ExpectedQuiet(as_filled, o)) << "lane " << l;
    EXPECT_EQ(b.quiet[l], quiet[l]) << "lane " << l;
  }
}

TEST(BatchKernel, ANanGuardSampleIsNeverQuiet) {
  SWC_SKIP_UNLESS_CPU_WIDTH(4);
  const CompassSystem sys = StandardSystem();
  const Lane lane = MakeLane(sys, {-0.1, 0.1, 1.5, -1.5}, 2e-4);
  dop853::StepBlock<W, N, G> b;
  for (int l = 0; l < W; ++l) Fill(b, l, lane);
  b.g0[1][3] = std::numeric_limits<double>::quiet_NaN();
  b.g0[2][2] = 0.0;  // a start exactly on a guard
  dop853::library_batch_step(dop853::IsaAvx2{}, sys, 1e-10, 1e-12, b);
  EXPECT_EQ(b.quiet[0], 1.0);
  EXPECT_EQ(b.quiet[1], 1.0);
  EXPECT_EQ(b.quiet[2], 0.0);
  EXPECT_EQ(b.quiet[3], 0.0);
}

}  // namespace
}  // namespace swc
