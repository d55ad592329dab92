// The passive five-link robot as a hybrid system (hybrid/five_link_system.h) through swc's DOP853
// driver: heel strikes are found where the swing foot reaches the ground ahead, the reset is the
// KKT impact with relabelling, energy is conserved between impacts and never gained at one.
#include "swc/hybrid/five_link_system.h"

#include <gtest/gtest.h>

#include <cmath>

#include "swc/core/simd.h"
#include "swc/integrate/dop853_hybrid.h"

namespace swc {
namespace {

#if XSIMD_WITH_FMA3_AVX2
static_assert(BatchableSystem<FiveLinkSystem, Batch<4>>);
#endif

TEST(FiveLinkSystem, PassiveRunHeelStrikesConserveEnergyBetweenImpactsAndNeverGainIt) {
  const FiveLinkSystem sys;  // the default robot, level ground, no damping
  // Leaning forward with the swing leg ahead and retracted: its spring extends it onto the ground.
  const std::array<double, 10> x0{0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0.0, 0.0, 0.0, 0.0};
  ASSERT_GT(five_link::swing_foot_height(sys.robot(), five_link::positions(x0)), 0.0);
  IntegratorOptions opt;
  opt.t_end = 1.0;
  opt.rtol = 1e-12;
  opt.atol = 1e-12;
  const auto r = integrate_dop853(sys, 0.0, x0, opt);
  ASSERT_TRUE(r.physical()) << r.message;
  ASSERT_GE(r.events.size(), 1u) << to_string(r.termination);
  EXPECT_EQ(r.events[0].guard, FiveLinkSystem::kHeelStrike);
  // Energy between the start and the first impact (one stance phase, one stance foot).
  const double E0 = five_link::energy(sys.robot(), x0);
  const double scale = sys.params().total_mass() * sys.params().g * sys.params().r0;
  EXPECT_LE(std::abs(five_link::energy(sys.robot(), r.events[0].x_minus) - E0) / scale, 1e-9);
  int strikes = 0;
  for (const auto& ev : r.events) {
    if (ev.guard != FiveLinkSystem::kHeelStrike) continue;
    ++strikes;
    const auto qm = five_link::positions(ev.x_minus);
    // On the guard, with the foot ahead.
    EXPECT_LE(std::abs(five_link::swing_foot_height(sys.robot(), qm)), 1e-9);
    EXPECT_TRUE(sys.admissible(0, ev.t, ev.x_minus));
    // The reset is the impact; kinetic energy does not rise; the legs are locked after it.
    const auto imp = five_link::impact(sys.robot(), ev.x_minus);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(ev.x_plus[i], imp.x_plus[i]);
    const double Tm = five_link::kinetic_energy(sys.robot(), qm, five_link::rates(ev.x_minus));
    const double Tp = five_link::kinetic_energy(sys.robot(), five_link::positions(ev.x_plus),
                                                five_link::rates(ev.x_plus));
    EXPECT_LE(Tp, Tm);
    EXPECT_LE(std::abs(ev.x_plus[7]) + std::abs(ev.x_plus[8]), 1e-12);
    std::printf(
        "heel strike at t = %.6f: T %.6f -> %.6f J, foot impulse (n, t) = (%.4f, %.4f) "
        "N s, trailing foot v_n = %.4f m/s, admissible %d\n",
        ev.t, Tm, Tp, imp.foot_impulse.normal, imp.foot_impulse.tangent, imp.trailing_foot_vn,
        five_link::admissible(imp) ? 1 : 0);
  }
  EXPECT_GE(strikes, 1);
  std::printf("five-link passive run: %s at t = %.4f, %zu events, %ld steps\n",
              to_string(r.termination), r.t_final, r.events.size(), r.steps);
}

TEST(FiveLinkSystem, FallGuardEndsTheRun) {
  const FiveLinkSystem sys;
  // Swing foot far behind and high: no heel strike is admissible before the hip comes down.
  const std::array<double, 10> x0{0.3, 0.9, 0.4, 0.3, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0};
  IntegratorOptions opt;
  opt.t_end = 3.0;
  const auto r = integrate_dop853(sys, 0.0, x0, opt);
  EXPECT_EQ(r.termination, Termination::Fell) << r.message;
  ASSERT_FALSE(r.events.empty());
  const int g = r.events.back().guard;
  EXPECT_TRUE(g == FiveLinkSystem::kFall || g == FiveLinkSystem::kTorsoFall);
  const auto q = five_link::positions(r.x_final);
  EXPECT_LE(
      std::min(five_link::hip_height(sys.robot(), q), five_link::torso_com_height(sys.robot(), q)),
      1e-9);
}

TEST(FiveLinkSystem, ParametersByName) {
  const FiveLinkSystem sys;
  EXPECT_EQ(sys.parameter_names().size(), 16u);
  EXPECT_EQ(sys.parameter("m_t"), 3.0);
  EXPECT_EQ(sys.with_parameter("m_t", 4.0).parameter("m_t"), 4.0);
  EXPECT_THROW(sys.with_parameter("m_l", 0.0), InvalidArgument);
  EXPECT_THROW(sys.parameter("nope"), InvalidArgument);
}

}  // namespace
}  // namespace swc
