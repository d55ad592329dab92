// What the limit-cycle tools need of FiveLinkSwcSystem (hybrid/five_link_swc_system.h,
// docs/speed-limit-cycles.md): the parameter "speed" (the constant command xdot_d, refused for a
// profile with several breakpoints) and ground_guards = false (lift_off and slip never fire, the
// other guards unchanged), each checked against the config and the ground reaction directly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "swc/core/error.h"
#include "swc/hybrid/five_link_swc_system.h"

namespace swc {
namespace {

using Sys = FiveLinkSwcSystem;

FiveLinkSwcConfig torso_config() {
  FiveLinkSwcConfig c;
  c.law = FiveLinkControlLaw::SwcExact;
  c.shape.qbar = 0.25;
  c.torso_control = true;
  c.speed_profile = {{0.0, 0.5}};
  return c;
}

TEST(FiveLinkSwcOrbitParameters, SpeedIsTheConstantCommand) {
  const Sys sys(torso_config());
  const auto names = sys.parameter_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "speed"), names.end());
  EXPECT_EQ(sys.parameter("speed"), 0.5);
  const Sys faster = sys.with_parameter("speed", 0.8);
  ASSERT_EQ(faster.config().speed_profile.size(), 1u);
  EXPECT_EQ(faster.config().speed_profile[0].speed, 0.8);
  EXPECT_EQ(faster.parameter("speed"), 0.8);
  // The command the flow sees (torso_command's dI/dt = Gamma_I (xdot_d - v)) follows.
  Sys::State<double> x = sys.on_manifold(0.0, 1.0, 0.3);
  const double dI_slow = sys.torso_command(0.0, x)[2];
  const double dI_fast = faster.torso_command(7.0, x)[2];
  const double gi = sys.config().gamma_i;
  EXPECT_NEAR(dI_slow, gi * (0.5 - 0.3), 1e-15);
  EXPECT_NEAR(dI_fast, gi * (0.8 - 0.3), 1e-15);
  // Other parameters leave the command alone.
  EXPECT_EQ(sys.with_parameter("gamma1", 2.0).parameter("speed"), 0.5);
}

TEST(FiveLinkSwcOrbitParameters, SpeedIsRefusedForAProfile) {
  FiveLinkSwcConfig c = torso_config();
  c.speed_profile = {{0.0, 0.5}, {10.0, -0.5}};
  const Sys sys(c);
  EXPECT_THROW(sys.parameter("speed"), InvalidArgument);
  EXPECT_THROW(sys.with_parameter("speed", 0.7), InvalidArgument);
  try {
    sys.with_parameter("speed", 0.7);
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("speed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 breakpoints"), std::string::npos) << e.what();
  }
  // The other parameters still work with a profile.
  EXPECT_EQ(sys.with_parameter("qbar", 0.3).parameter("qbar"), 0.3);
  EXPECT_THROW(sys.with_parameter("no_such_parameter", 1.0), InvalidArgument);
}

TEST(FiveLinkSwcOrbitParameters, GroundGuardsOffHoldLiftOffAndSlipAtMinusOne) {
  FiveLinkSwcConfig on = torso_config();
  FiveLinkSwcConfig off = on;
  off.ground_guards = false;
  const Sys a(on), b(off);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int pulled = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Sys::State<double> x = a.on_manifold(0.2 * U(rng), 1.0 + U(rng), 0.5);
    for (int i = 5; i < 10; ++i) x[i] += 2.0 * U(rng);  // large rates: some states need a pull
    x[Sys::kW5d] = 3.0 * U(rng);
    const auto ga = a.guards(0.0, x), gb = b.guards(0.0, x);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(ga[i], gb[i]) << "guard " << i;
    EXPECT_EQ(gb[Sys::kLiftOff], -1.0);
    EXPECT_EQ(gb[Sys::kSlip], -1.0);
    // With the checks on: -fn and |ft| - mu fn of the ground reaction with the loop's inputs.
    const auto cl = a.closed_loop(0.0, x);
    const auto F = five_link_swc::ground_reaction(a.robot(), Sys::q_of(x), Sys::qd_of(x), cl.qdd);
    EXPECT_NEAR(ga[Sys::kLiftOff], -F.normal, 1e-9 * (1.0 + std::abs(F.normal)));
    EXPECT_NEAR(ga[Sys::kSlip], std::abs(F.tangent) - on.model.mu * F.normal,
                1e-9 * (1.0 + std::abs(F.normal) + std::abs(F.tangent)));
    if (F.normal < 0.0) ++pulled;
  }
  EXPECT_GT(pulled, 0) << "no sampled state needs a pull: the test does not see the switch";
}

}  // namespace
}  // namespace swc
