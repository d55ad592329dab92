// The passive spring-leg five-link robot (hybrid/five_link_system.h) through the Jet and batched
// paths: the Jet derivative of its flow map (0.3 s of stance, no impact) and of its section map
// across one heel strike against fourth-order central differences, and integrate_batch at widths
// 1, 4, 8 on 1 and 2 threads against integrate_dop853, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <span>
#include <vector>

#include "common/bitwise.h"
#include "common/simd_widths.h"
#include "swc/core/simd.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/flow_map.h"
#include "swc/orbits/section_map.h"

namespace swc {
namespace {

using J10 = ceres::Jet<double, 10>;
using State = std::array<double, 10>;
using orbits::MapOptions;

#if XSIMD_WITH_FMA3_AVX2
static_assert(BatchableSystem<FiveLinkSystem, Batch<4>>);
#endif
#if XSIMD_WITH_AVX512F
static_assert(BatchableSystem<FiveLinkSystem, Batch<8>>);
#endif

/// The default robot leaning forward with the swing leg ahead and short (its spring extends it
/// onto the ground): its first heel strike, x- on the guard, found by the event driver.
State first_heel_strike(const FiveLinkSystem& sys) {
  const State x0{0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0.0, 0.0, 0.0, 0.0};
  const auto ev = orbits::flow_to_event(sys, 0.0, x0, std::nullopt, MapOptions{});
  EXPECT_TRUE(ev.ok() && ev.guard == FiveLinkSystem::kHeelStrike) << ev.message;
  return ev.x;
}

/// max_ij |J_ij - D_ij| / max(1, |D_ij|), D the fourth-order central differences of map (double)
/// with steps h max(1, |x_j|), J from map on Jets.
template <class Map>
double jet_vs_central_differences(const State& x, double h, const Map& map) {
  std::array<J10, 10> xj;
  for (int i = 0; i < 10; ++i) xj[i] = J10(x[i], i);
  const std::array<J10, 10> yj = map(xj);
  double worst = 0.0;
  for (int j = 0; j < 10; ++j) {
    const double hj = h * std::max(1.0, std::abs(x[j]));
    std::array<State, 4> y;
    const double off[4] = {hj, -hj, 2.0 * hj, -2.0 * hj};
    for (int q = 0; q < 4; ++q) {
      State xq = x;
      xq[j] += off[q];
      y[q] = map(xq);
    }
    for (int i = 0; i < 10; ++i) {
      const double cd = (8.0 * (y[0][i] - y[1][i]) - (y[2][i] - y[3][i])) / (12.0 * hj);
      const double e = std::abs(yj[i].v[j] - cd) / std::max(1.0, std::abs(cd));
      EXPECT_LE(e, 1e-8) << "d x_" << i << " / d x0_" << j << ": jet " << yj[i].v[j] << ", cd "
                         << cd;
      worst = std::max(worst, e);
    }
  }
  return worst;
}

TEST(FiveLinkFlow, JetDerivativeOfTheFlowMapEqualsCentralDifferences) {
  const FiveLinkSystem sys;
  // Just after the first heel strike: the new stance leg compressed by nothing yet, the new swing
  // leg (the old stance leg) released from its compression: both springs oscillate.
  const State x0 = sys.reset(0, 0.0, first_heel_strike(sys));
  const double t1 = 0.3;
  const auto next = orbits::flow_to_event(sys, 0.0, x0, std::optional<int>(0), MapOptions{});
  ASSERT_TRUE(next.ok()) << next.message;
  ASSERT_GT(next.t, t1);  // no event on [0, t1]
  IntegratorOptions o;
  o.rtol = o.atol = 1e-13;
  const auto map = [&](const auto& x) { return flow_map_dop853(sys, 0.0, x, t1, o); };
  const double worst = jet_vs_central_differences(x0, 1e-4, map);
  std::printf("five-link flow map over %.1f s: max |Jet - CD| / max(1, |CD|) = %.2e\n", t1, worst);
}

TEST(FiveLinkFlow, JetDerivativeOfTheSectionMapAcrossAnImpactEqualsCentralDifferences) {
  const FiveLinkSystem sys;
  const State xm = first_heel_strike(sys);
  const auto ref = orbits::section_map(sys, xm, 0, 1, MapOptions{});
  ASSERT_TRUE(ref.ok()) << ref.message;
  const auto map = [&](const auto& x) {
    const auto s = orbits::section_map(sys, x, 0, 1, MapOptions{});
    EXPECT_TRUE(s.ok()) << s.message;
    return s.x;
  };
  const double worst = jet_vs_central_differences(xm, 5e-5, map);
  std::printf(
      "five-link section map (impact, %.3f s of stance, next heel strike): max |Jet - CD| "
      "/ max(1, |CD|) = %.2e\n",
      ref.period, worst);
}

// ------------------------------------------------------------------------------ batched path

/// ~40 passive initial states around the leaning start: some walk, some fall.
std::vector<State> batch_states() {
  std::vector<State> x0;
  for (int i = 0; i < 40; ++i) {
    const double a = (i % 8) / 7.0, b = (i / 8) / 4.0;
    x0.push_back({0.08 + 0.08 * a, -0.12 + 0.08 * b, 0.395 + 0.01 * a, 0.37 + 0.02 * b,
                  -0.1 + 0.2 * a * b, 0.1 + 0.6 * b, -0.3 + 0.6 * a, 0.0, 0.1 * a, 0.0});
  }
  return x0;
}

BatchOptions batch_options(int width, int threads) {
  BatchOptions bo;
  bo.integrator.t_end = 0.6;
  bo.integrator.rtol = bo.integrator.atol = 1e-10;
  bo.integrator.record_events = true;
  bo.width = width;
  bo.threads = threads;
  bo.chunk = 7;  // lanes refilled often, tasks spread over the threads
  return bo;
}

/// Every run at `width` on 1 and 2 threads is bitwise integrate_dop853's.
void expect_bitwise_at_width(int width) {
  const FiveLinkSystem sys;
  const auto x0 = batch_states();
  std::vector<HybridRunResult<10>> ref;
  for (const auto& x : x0)
    ref.push_back(integrate_dop853(sys, 0.0, x, batch_options(1, 1).integrator));
  int strikes = 0, falls = 0;
  for (const auto& r : ref) {
    for (const auto& e : r.events) strikes += e.guard == FiveLinkSystem::kHeelStrike;
    falls += r.termination == Termination::Fell;
  }
  EXPECT_GT(strikes, 0);  // the batch goes through impacts
  for (int threads : {1, 2}) {
    const auto r = integrate_batch(sys, 0.0, std::span(x0), batch_options(width, threads));
    ASSERT_EQ(r.width, width);
    ASSERT_EQ(r.runs.size(), ref.size());
    for (std::size_t i = 0; i < x0.size(); ++i)
      ASSERT_TRUE(testing::BitwiseEqual(r.runs[i], ref[i]))
          << "trajectory " << i << ", width " << width << ", threads " << threads;
  }
  std::printf(
      "five-link batch, width %d: %zu runs bitwise integrate_dop853's on 1 and 2 threads "
      "(%d heel strikes, %d falls)\n",
      width, x0.size(), strikes, falls);
}

TEST(FiveLinkFlow, BatchWidth1IsBitwiseTheScalarPath) {
  expect_bitwise_at_width(1);
}

TEST(FiveLinkFlow, BatchWidth4IsBitwiseTheScalarPath) {
  SWC_SKIP_UNLESS_CPU_WIDTH(4);
  expect_bitwise_at_width(4);
}

TEST(FiveLinkFlow, BatchWidth8IsBitwiseTheScalarPath) {
  SWC_SKIP_UNLESS_CPU_WIDTH(8);
  expect_bitwise_at_width(8);
}

}  // namespace
}  // namespace swc
