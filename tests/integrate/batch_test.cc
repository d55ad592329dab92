// The batched integrator against the scalar path, across widths and thread counts, and on a
// batch whose lanes end in different ways at different times.
#include "swc/integrate/batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/bitwise.h"
#include "common/canonical_systems.h"
#include "common/simd_widths.h"
#include "common/standard_compass.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/five_link_rigid_leg_system.h"
#include "swc/hybrid/five_link_swc_system.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc {
namespace {

/// The standard workload's system (tests/common/standard_compass.h).
CompassSystem StandardSystem() {
  return testing::StandardCompass();
}

std::vector<std::array<double, 4>> ManifoldStates(int n, double v_lo, double v_hi) {
  std::vector<std::array<double, 4>> x0;
  for (int i = 0; i < n; ++i) {
    const double v = v_lo + (v_hi - v_lo) * i / std::max(1, n - 1);
    x0.push_back({-0.3, 0.3, v, -v});
  }
  return x0;
}

BatchOptions Tight(double t_end, int width, int threads) {
  BatchOptions bo;
  bo.integrator.t_end = t_end;
  bo.integrator.rtol = 1e-12;
  bo.integrator.atol = 1e-12;
  bo.integrator.record_events = true;
  bo.width = width;
  bo.threads = threads;
  bo.chunk = 7;  // small chunks: lanes are refilled often and tasks spread over threads
  return bo;
}

TEST(Batch, AgreesWithTheScalarPathPerTrajectory) {
  // The widest width against integrate_dop853, run by run: bitwise identical (README: "batched
  // and scalar alike: they are bitwise identical").
  const CompassSystem sys = StandardSystem();
  const auto x0 = ManifoldStates(40, 0.5, 3.5);
  const BatchOptions bo = Tight(2.0, 0, 2);
  const auto r = integrate_batch(sys, 0.0, std::span(x0), bo);
  ASSERT_EQ(r.runs.size(), x0.size());
  double worst_x = 0.0, worst_t = 0.0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const auto s = integrate_dop853(sys, 0.0, x0[i], bo.integrator);
    const auto& b = r.runs[i];
    EXPECT_TRUE(testing::BitwiseEqual(b, s)) << "trajectory " << i << ", width " << r.width;
    for (std::size_t k = 0; k < std::min(s.events.size(), b.events.size()); ++k)
      worst_t = std::max(worst_t, std::abs(b.events[k].t - s.events[k].t));
    for (int k = 0; k < 4; ++k) worst_x = std::max(worst_x, std::abs(b.x_final[k] - s.x_final[k]));
  }
  std::printf("batch (width %d) vs scalar: max |dx_final| = %.3g, max |dt_event| = %.3g\n", r.width,
              worst_x, worst_t);
}

/// Runs of the standard workload at width 1 (the scalar path) on one thread: the reference.
std::vector<HybridRunResult<4>> ReferenceRuns(const std::vector<std::array<double, 4>>& x0) {
  return integrate_batch(StandardSystem(), 0.0, std::span(x0), Tight(1.5, 1, 1)).runs;
}

/// Every run at `width` and 1, 2, 3 threads is bitwise the reference run.
void ExpectBitwiseAtWidth(int width) {
  const CompassSystem sys = StandardSystem();
  const auto x0 = ManifoldStates(37, 0.5, 3.5);
  const auto ref = ReferenceRuns(x0);
  for (int threads : {1, 2, 3}) {
    const auto r = integrate_batch(sys, 0.0, std::span(x0), Tight(1.5, width, threads));
    ASSERT_EQ(r.width, width);
    ASSERT_EQ(r.runs.size(), ref.size());
    for (std::size_t i = 0; i < x0.size(); ++i)
      ASSERT_TRUE(testing::BitwiseEqual(r.runs[i], ref[i]))
          << "trajectory " << i << ", width " << width << ", threads " << threads;
  }
}

// Width 1 is the scalar path (integrate_dop853). Every width runs the same lane logic and the
// same kernels (core/math.h), with arithmetic as written (-ffp-contract=off), so all agree to the
// last bit, for any number of threads and any chunking.
TEST(Batch, BitwiseIdenticalAcrossThreadCountsWidth1) {
  ExpectBitwiseAtWidth(1);
}

TEST(Batch, BitwiseIdenticalToWidth1AtWidth4) {
  SWC_SKIP_UNLESS_CPU_WIDTH(4);
  ExpectBitwiseAtWidth(4);
}

TEST(Batch, BitwiseIdenticalToWidth1AtWidth8) {
  SWC_SKIP_UNLESS_CPU_WIDTH(8);
  ExpectBitwiseAtWidth(8);
}

TEST(Batch, LanesEndDifferentlyAtDifferentTimes) {
  // Passive compass (no controller): slow starts fall, fast ones walk a few steps and fall
  // later, states near the upright balance survive to t_end. Mixed with Zeno bouncing balls it
  // would need two systems; instead the same batch mixes falls, walks and t_end on one system.
  CompassSystemConfig c;
  c.model = {2.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  const CompassSystem sys(c);
  std::vector<std::array<double, 4>> x0;
  for (int i = 0; i < 24; ++i) {
    const double v = -1.0 + 0.12 * i;
    x0.push_back({-0.2 + 0.01 * i, 0.2, v, -0.5 * v});
  }
  BatchOptions bo = Tight(3.0, 0, 2);
  bo.chunk = 24;  // one engine: lanes finish at different times and are refilled
  const auto r =
      integrate_batch(sys, 0.0, std::span(x0), bo, [](std::size_t, const HybridRunResult<4>& run) {
        return static_cast<int>(run.events.size());
      });
  std::map<Termination, int> kinds;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const auto s = integrate_dop853(sys, 0.0, x0[i], bo.integrator);
    EXPECT_EQ(r.runs[i].termination, s.termination) << i;
    EXPECT_EQ(r.classes[i], static_cast<int>(s.events.size())) << i;
    EXPECT_NEAR(r.runs[i].t_final, s.t_final, 1e-8) << i;
    kinds[r.runs[i].termination] += 1;
  }
  EXPECT_GE(kinds.size(), 2u) << "the batch should end in more than one way";
}

TEST(Batch, ZenoLanesBesideContinuingLanes) {
  // Bouncing balls: lanes whose Zeno time is before t_end end in Zeno, the others reach t_end.
  testing::BouncingBall ball;
  std::vector<std::array<double, 2>> x0;
  for (int i = 0; i < 19; ++i) x0.push_back({0.05 + 0.3 * i, 0.0});
  BatchOptions bo;
  bo.integrator.t_end = 2.0;
  bo.integrator.rtol = 1e-12;
  bo.integrator.atol = 1e-12;
  bo.integrator.accumulation_events = 0;  // rule 4 alone (rule 5: zeno_accumulation_test.cc)
  bo.chunk = 19;
  const auto r = integrate_batch(ball, 0.0, std::span(x0), bo);
  int zeno = 0, reached = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const auto s = integrate_dop853(ball, 0.0, x0[i], bo.integrator);
    EXPECT_EQ(r.runs[i].termination, s.termination) << i;
    EXPECT_NEAR(r.runs[i].t_final, s.t_final, 1e-9) << i;
    zeno += r.runs[i].termination == Termination::Zeno;
    reached += r.runs[i].termination == Termination::ReachedTEnd;
  }
  EXPECT_GT(zeno, 0);
  EXPECT_GT(reached, 0);
}

TEST(Batch, CompassLanesStopAtLPlusBesideLanesStillWalking) {
  // Exact SWC with impacts (Theorem 3.2): slow lanes come to rest at L+ by Zeno exchanges
  // within t_end, fast lanes are still walking at t_end; each lane matches its scalar run.
  // Conditioning: near the accumulation point the intervals between exchanges shrink
  // geometrically and the velocities fall below the absolute tolerance, so the late event times
  // are determined only to about atol / |qdd|. Event times are compared at 1e-9 while the interval
  // before them is >= 1e-5 s; a Zeno lane's end time (the last event of the detection window) is
  // compared to within the width of that window, the precision the accumulation point has.
  CompassSystemConfig c;
  c.model = {2.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcExact;
  c.reset = ResetKind::Impact;
  c.qbar = 0.3;
  const CompassSystem sys(c);
  const auto x0 = ManifoldStates(16, 0.2, 4.0);
  BatchOptions bo = Tight(4.0, 0, 2);     // rtol 1e-12
  bo.integrator.accumulation_events = 0;  // rule 4 alone (rule 5: zeno_accumulation_test.cc)
  bo.chunk = 16;
  const auto r = integrate_batch(sys, 0.0, std::span(x0), bo);
  int zeno = 0, walking = 0, compared = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const auto s = integrate_dop853(sys, 0.0, x0[i], bo.integrator);
    const auto& b = r.runs[i];
    ASSERT_EQ(b.termination, s.termination) << i;
    ASSERT_EQ(b.events.size(), s.events.size()) << i;
    for (std::size_t k = 1; k < s.events.size(); ++k) {
      if (s.events[k].t - s.events[k - 1].t < 1e-5) break;
      EXPECT_NEAR(b.events[k].t, s.events[k].t, 1e-9) << "lane " << i << " event " << k;
      ++compared;
    }
    if (b.termination == Termination::Zeno) {
      ++zeno;
      const std::size_t n = s.events.size(), w = bo.integrator.zeno_events;
      const double window = s.events[n - 1].t - s.events[n - w].t;
      EXPECT_NEAR(b.t_final, s.t_final, window) << i;
      EXPECT_NEAR(std::abs(b.x_final[0]), 0.3, 1e-9) << i;  // at L+ = (+-qbar, -+qbar, 0, 0)
      EXPECT_NEAR(b.x_final[0] + b.x_final[1], 0.0, 1e-9) << i;
      EXPECT_LT(std::abs(b.x_final[2]), 1e-3) << i;
    } else {
      EXPECT_NEAR(b.t_final, s.t_final, 1e-12) << i;
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(b.x_final[k], s.x_final[k], 1e-9) << i;
    }
    walking += b.termination == Termination::ReachedTEnd;
  }
  EXPECT_GT(zeno, 0);
  EXPECT_GT(walking, 0);
  EXPECT_GT(compared, 100);
}

TEST(Batch, RejectsBadOptions) {
  const CompassSystem sys = StandardSystem();
  const auto x0 = ManifoldStates(3, 1.0, 2.0);
  BatchOptions bo;
  bo.width = 3;
  EXPECT_THROW(integrate_batch(sys, 0.0, std::span(x0), bo), InvalidArgument);
  bo.width = 0;
  bo.chunk = 0;
  EXPECT_THROW(integrate_batch(sys, 0.0, std::span(x0), bo), InvalidArgument);
  bo.chunk = 8;
  std::vector<std::array<double, 4>> bad{{0.0, 0.0, std::nan(""), 0.0}};
  EXPECT_THROW(integrate_batch(sys, 0.0, std::span(bad), bo), InvalidArgument);
}

// The width a call uses: for a library system (the compass), whose kernels the library compiles
// for every instruction set, the widest the CPU runs; for any other system, the widest that this
// translation unit compiles AND the CPU runs. Width 0 resolves to the widest available (1 when
// there is none) and integrate_batch reports it; a width that is not available is refused by
// name, never run as another width.
template <class Sys, class X>
void ExpectWidthResolution(const Sys& sys, const std::vector<X>& x0, int available) {
  const int expected = available >= 4 ? available : 1;
  EXPECT_EQ(resolve_batch_width<Sys>(0), expected);
  EXPECT_EQ(resolve_batch_width<Sys>(1), 1);
  BatchOptions bo = Tight(0.5, 0, 1);
  EXPECT_EQ(integrate_batch(sys, 0.0, std::span(x0), bo).width, expected);
  for (int w : {4, 8}) {
    bo.width = w;
    if (available >= w) {
      EXPECT_EQ(integrate_batch(sys, 0.0, std::span(x0), bo).width, w);
    } else {
      try {
        (void)integrate_batch(sys, 0.0, std::span(x0), bo);
        ADD_FAILURE() << "width " << w << " accepted; available here: " << available;
      } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(Batch, ResolvesTheWidthOfTheCpuForALibrarySystem) {
  static_assert(batch_detail::LibraryKernel<4, CompassSystem>);
  static_assert(batch_detail::LibraryKernel<8, CompassSystem>);
  ExpectWidthResolution(StandardSystem(), ManifoldStates(3, 1.0, 2.0), cpu_batch_width());
  EXPECT_EQ(resolve_batch_width(0), cpu_batch_width() >= 4 ? cpu_batch_width() : 1);
}

// The library's systems with compiled kernels (the BATCH_KERNELS lines of their kinds'
// registrations, registry/kind_system.h): integrate/batch.h alone makes their declarations
// visible (the generated swc/kind_kernels.h; this file names no other header that could), so a
// batched call on any of them runs the library's kernels at widths 4 and 8 whatever its flags.
// Without the declarations a call would compile its own kernel here, and in a baseline
// translation unit run width 1 (tests/portable/probe.cc and the package consumer check that at run
// time). A kind that drops BATCH_KERNELS fails here.
template <class Sys>
concept CompiledKernels =
    batch_detail::LibraryKernel<4, Sys> && batch_detail::LibraryKernel<8, Sys>;
static_assert(CompiledKernels<CompassSystem>);
static_assert(CompiledKernels<FiveLinkSystem>);
static_assert(CompiledKernels<FiveLinkSwcSystem>);
static_assert(!CompiledKernels<FiveLinkRigidLegSystem>);  // ORBIT_TOOLS only

TEST(Batch, FiveLinkRunsTheLibraryKernelsAtWidths4And8BitwiseAsWidth1) {
  const FiveLinkSystem sys{FiveLinkParams{}};
  std::vector<std::array<double, 10>> x0;
  for (int i = 0; i < 6; ++i)
    x0.push_back(
        {0.12 + 0.002 * i, -0.08 - 0.002 * i, 0.4, 0.38, 0.05, 0.3 + 0.01 * i, 0, 0, 0, 0});
  const auto ref = integrate_batch(sys, 0.0, std::span(x0), Tight(1.0, 1, 1));
  for (int w : {4, 8}) {
    if (w > cpu_batch_width()) continue;
    const auto r = integrate_batch(sys, 0.0, std::span(x0), Tight(1.0, w, 1));
    ASSERT_EQ(r.width, w);
    for (std::size_t i = 0; i < x0.size(); ++i)
      EXPECT_TRUE(testing::BitwiseEqual(r.runs[i], ref.runs[i])) << "width " << w << ", run " << i;
  }
}

TEST(Batch, ResolvesTheWidthOfThisTranslationUnitForAnyOtherSystem) {
  static_assert(!batch_detail::LibraryKernel<4, testing::BouncingBall>);
  const std::vector<std::array<double, 2>> x0{{1.0, 0.0}, {2.0, 0.5}};
  ExpectWidthResolution(testing::BouncingBall{}, x0, std::min(kMaxBatchWidth, cpu_batch_width()));
}

// One engine per thread on one shared queue: fewer trajectories than threads, a claim size larger
// than the batch, and claims of one all give the reference runs.
TEST(Batch, SharedQueueGivesTheSameRunsForAnyClaimSizeAndThreadCount) {
  const CompassSystem sys = StandardSystem();
  const auto x0 = ManifoldStates(5, 0.8, 3.0);
  const auto ref = ReferenceRuns(x0);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{100}})
    for (int threads : {1, 2, 8}) {
      BatchOptions bo = Tight(1.5, 0, threads);
      bo.chunk = chunk;
      const auto r = integrate_batch(sys, 0.0, std::span(x0), bo);
      EXPECT_EQ(r.threads, std::min<int>(resolve_threads(threads), 5));
      for (std::size_t i = 0; i < x0.size(); ++i)
        ASSERT_TRUE(testing::BitwiseEqual(r.runs[i], ref[i]))
            << "trajectory " << i << ", chunk " << chunk << ", threads " << threads;
    }
}

}  // namespace
}  // namespace swc
