// Symmetric orbits Fix(F∘R) of a system whose reset is its declared reversor
// (orbits/symmetric_orbit.h), against the surface's route: the passive compass on level ground
// with the ideal mirror reset, solved in velocity form (the identity chart), reproduces
// symmetric_fixed_point (orbits/symmetric_surface.h: the canonical chart, p1 the one unknown) on
// the Fig. 3 orbit, and the orbit's midpoint lies in Fix(R) = {q = 0}; solved in the canonical
// chart it is the same solve, bit for bit.
#include "swc/orbits/symmetric_orbit.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "swc/hybrid/compass_charts.h"
#include "swc/hybrid/compass_system.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::orbits {
namespace {

static_assert(ReversibleSystem<CompassSystem>);

TEST(SymmetricOrbit, PassiveCompassReproducesSymmetricFixedPointOnFig3Orbit) {
  const CompassParams P{};  // Fig. 3: m1 2, m2 1.2, L 0.4, b 0.2, level ground
  const FixedPointSummary<4> ref =
      symmetric_fixed_point(P, 0.5, -0.047015, 1.70, SurfaceOptions::default_shooting());
  ASSERT_TRUE(ref.converged()) << shooting_status_text(ref.status, ref.map_status);
  const State4<double> xr = compass::to_velocity(P, ref.x);
  CompassSystemConfig cfg;
  cfg.model = P;
  cfg.reset = ResetKind::Ideal;  // the mirror R: the reset is the reversor
  const CompassSystem sys(cfg);
  // The family coordinates q1 and qd2 held at the reference's values; q2 and qd1 from a guess
  // off the orbit (q2 off the guard too).
  FixedPointOptions o;
  o.fixed = {0, 3};
  State4<double> x0 = xr;
  x0[1] += 0.02;
  x0[2] += 0.05;
  const SymmetricOrbitSummary<4> s = symmetric_orbit(sys, x0, 0, o);
  ASSERT_TRUE(s.orbit.converged()) << to_string(s.orbit.status) << ": " << s.orbit.message;
  double dx = 0.0, dz = 0.0;
  const State4<double> zs = compass::to_canonical(P, s.orbit.x);
  for (int i = 0; i < 4; ++i) {
    dx = std::max(dx, std::abs(s.orbit.x[i] - xr[i]));
    dz = std::max(dz, std::abs(zs[i] - ref.x[i]));
  }
  std::printf(
      "[Fig. 3 symmetric orbit] |x - x_ref| %.2g, |z - z_ref| %.2g, T %.12f vs %.12f, "
      "|R x_mid - x_mid| %.2g, reset defect %.2g\n",
      dx, dz, s.orbit.period, ref.period, s.reversibility_residual, s.reset_defect);
  EXPECT_LE(dx, 1e-10);
  EXPECT_LE(dz, 1e-10);
  EXPECT_NEAR(s.orbit.period, ref.period, 1e-10);
  EXPECT_EQ(s.orbit.jacobian_rank, 2);
  EXPECT_EQ(s.reset_defect, 0.0);
  EXPECT_EQ(s.midpoint_status, SectionStatus::Ok);
  EXPECT_LE(s.reversibility_residual, 1e-10);
  EXPECT_LE(std::abs(s.midpoint[0]) + std::abs(s.midpoint[1]), 1e-10);  // legs together
  EXPECT_TRUE(s.symmetric(1e-10));
}

TEST(SymmetricOrbit, CanonicalChartIsTheSurfaceSolveBitForBit) {
  // In the canonical chart with q1, q2 and p2 held, symmetric_orbit runs exactly the solve of
  // symmetric_fixed_point: the same iterate, residual and period to the bit, and the midpoint
  // checks (in state coordinates) as in velocity form.
  const CompassParams P{};
  const FixedPointOptions o = SurfaceOptions::default_shooting();  // fixed {0, 1, 3}
  const FixedPointSummary<4> ref = symmetric_fixed_point(P, 0.5, -0.047015, 1.70, o);
  ASSERT_TRUE(ref.converged()) << shooting_status_text(ref.status, ref.map_status);
  CompassSystemConfig cfg;
  cfg.model = P;
  cfg.reset = ResetKind::Ideal;
  const CompassSystem sys(cfg);
  const SymmetricOrbitSummary<4> s =
      symmetric_orbit(sys, {0.5, -0.5, 1.70, -0.047015}, 0, o, CompassCanonicalChart{});
  ASSERT_TRUE(s.orbit.converged()) << to_string(s.orbit.status) << ": " << s.orbit.message;
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(s.orbit.x[i]), std::bit_cast<std::uint64_t>(ref.x[i]))
        << "z[" << i << "] " << s.orbit.x[i] << " vs " << ref.x[i];
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s.orbit.residual),
            std::bit_cast<std::uint64_t>(ref.residual));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s.orbit.period), std::bit_cast<std::uint64_t>(ref.period));
  EXPECT_EQ(s.orbit.iterations, ref.iterations);
  EXPECT_EQ(s.orbit.jacobian_rank, 1);  // p1 alone: d(F(R(z)) - z)/dp1 has rank 1
  EXPECT_EQ(s.reset_defect, 0.0);
  EXPECT_EQ(s.midpoint_status, SectionStatus::Ok);
  EXPECT_LE(s.reversibility_residual, 1e-10);
  EXPECT_LE(std::abs(s.midpoint[0]) + std::abs(s.midpoint[1]), 1e-10);  // legs together
  EXPECT_TRUE(s.symmetric(1e-10));
}

TEST(SymmetricOrbit, RejectsMoreThanOneFiring) {
  CompassSystemConfig cfg;
  cfg.reset = ResetKind::Ideal;
  const CompassSystem sys(cfg);
  FixedPointOptions o;
  o.k = 2;
  EXPECT_THROW(symmetric_orbit(sys, {0.5, -0.5, 1.0, 0.0}, 0, o), InvalidArgument);
}

TEST(SymmetricOrbit, StopWrapperNeverAsksTheSystemForAGuardItDoesNotHave) {
  // The passive compass with the ideal reset has fewer live guards than its kMaxGuards; the
  // event driver reads guard(i) for every i < num_guards() of the wrapper. A system whose
  // guard() checks its index (std::vector::at) shows an out-of-range request as a throw.
  CompassSystemConfig cfg;
  cfg.reset = ResetKind::Ideal;
  const CompassSystem sys(cfg);
  ASSERT_LT(sys.num_guards(), CompassSystem::kMaxGuards);  // else this test checks nothing
  struct Checked : CompassSystem {
    std::vector<GuardSpec> specs;
    explicit Checked(const CompassSystem& s) : CompassSystem(s) {
      for (int i = 0; i < s.num_guards(); ++i) specs.push_back(s.guard(i));
    }
    const GuardSpec& guard(int i) const { return specs.at(static_cast<std::size_t>(i)); }
  };
  const Checked checked(sys);
  const detail::StopAt<Checked> half{&checked, 0.1};
  for (int i = 0; i < half.num_guards(); ++i) {
    EXPECT_NO_THROW((void)half.guard(i)) << "guard " << i;
  }
  EXPECT_EQ(half.guard(CompassSystem::kMaxGuards).name, "stop");
  for (int i = 0; i < sys.num_guards(); ++i) EXPECT_EQ(half.guard(i).name, sys.guard(i).name);
}

}  // namespace
}  // namespace swc::orbits
