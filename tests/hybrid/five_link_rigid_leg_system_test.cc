// The five-link robot with its legs locked at r0 (models/five_link_rigid_legs.h,
// hybrid/five_link_rigid_leg_system.h): the locked-leg dynamics against the full five-link
// equations driven by the holding forces, energy conservation, and — in the compass reduction —
// the Goswami 3° gait and its multipliers out of swc's generic orbit tools (return_map_fixed_point,
// return_map_floquet by all four routes) against the README's digits and against the compass
// (models/compass.h) through the same tools.
#include "swc/hybrid/five_link_rigid_leg_system.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "common/five_link_reduction.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/flow_map.h"
#include "swc/io/model_file.h"
#include "swc/models/compass.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/section_map.h"
#include "swc/registry/load_model.h"

namespace swc {
namespace {

using five_link::State10;
using five_link::State6;
using orbits::FixedPointOptions;
using orbits::FloquetMethod;
using orbits::FloquetOptions;
using orbits::MapOptions;

/// data/models/compass_slope.json: the README's passive gait model (m1 10, m2 5, L 1, b 0.5,
/// g 9.81, slope 3°).
CompassParams compass_slope() {
  return registry::read_model_file(std::string(SWC_SOURCE_DIR) + "/data/models/compass_slope.json");
}

FiveLinkParams reduction(const CompassParams& C) {
  return testing::five_link_reduction(C);
}

// --------------------------------------------------------------------- the locked-leg dynamics

TEST(FiveLinkRigidLegs, HoldingForcesDriveTheFullModelAlongTheLockedLegDynamics) {
  // The default robot (torso, thighs, shanks with inertia) on a slope: the five-link equations
  // with leg forces rho = the holding forces give qdd3 = qdd4 = 0 and the locked-leg qdd.
  FiveLinkParams P;
  P.slope = 0.05;
  P.c_l = 3.0;  // damping does not act on locked legs
  const FiveLinkModel R(P);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), rate(-2.0, 2.0), tq(-5.0, 5.0);
  for (int k = 0; k < 40; ++k) {
    const State6<double> y{ang(rng), ang(rng), ang(rng), rate(rng), rate(rng), rate(rng)};
    const std::array<double, 2> tau{tq(rng), tq(rng)};
    const auto a = five_link::rigid_leg_accelerations(R, y, tau);
    const auto lam = five_link::rigid_leg_holding_forces(R, y, tau);
    const State10<double> x = five_link::embed_rigid_legs(R, y);
    const auto full =
        five_link::accelerations(R, five_link::positions(x), five_link::rates(x),
                                 five_link::Input4<double>{lam[0], lam[1], tau[0], tau[1]});
    const double s = std::max({1.0, std::abs(a[0]), std::abs(a[1]), std::abs(a[2])});
    EXPECT_LE(std::abs(full[0] - a[0]) / s, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(full[1] - a[1]) / s, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(full[4] - a[2]) / s, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(full[2]) / s, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(full[3]) / s, 1e-12) << "case " << k;
  }
}

TEST(FiveLinkRigidLegs, EnergyIsConservedAlongTheLockedLegFlow) {
  FiveLinkParams P;  // the default robot, its torso above the hip: it falls, which is fine here
  P.slope = 0.05;
  const FiveLinkRigidLegSystem sys(P);
  const State6<double> y0{0.1, -0.1, 0.05, 0.8, -1.0, 0.2};
  IntegratorOptions o;
  o.rtol = o.atol = 1e-13;
  const auto y1 = flow_map_dop853(sys, 0.0, y0, 0.3, o);  // the flow alone (no guards)
  const double E0 = five_link::rigid_leg_energy(sys.robot(), y0);
  const double scale = P.total_mass() * P.g * P.r0;
  EXPECT_LE(std::abs(five_link::rigid_leg_energy(sys.robot(), y1) - E0) / scale, 1e-10);
}

TEST(FiveLinkRigidLegs, CompassReductionFlowIsTheCompassFlowAndTheTorsoAFreeRotor) {
  const CompassParams C = compass_slope();
  const FiveLinkRigidLegSystem sys(reduction(C));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), rate(-2.0, 2.0);
  for (int k = 0; k < 40; ++k) {
    const State4<double> xc{ang(rng), ang(rng), rate(rng), rate(rng)};
    const State6<double> y{xc[0], xc[1], ang(rng), xc[2], xc[3], rate(rng)};
    const auto f = sys.rhs(0.0, y);
    const auto fc = compass::flow(C, xc, 0.0);
    const double s = std::max({1.0, std::abs(fc[2]), std::abs(fc[3])});
    EXPECT_LE(std::abs(f[3] - fc[2]) / s, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(f[4] - fc[3]) / s, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(f[5]), 1e-12) << "case " << k;  // the torso's rate is constant
    // The heel strike: the compass's R1 in (q1, q2, qd1, qd2); the torso keeps its rate.
    const auto yp = sys.reset(0, 0.0, y);
    const auto xcp = compass::impact_reset(C, xc);
    const double sv = std::max({1.0, std::abs(xcp[2]), std::abs(xcp[3])});
    EXPECT_LE(std::abs(yp[3] - xcp[2]) / sv, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(yp[4] - xcp[3]) / sv, 1e-12) << "case " << k;
    EXPECT_LE(std::abs(yp[5] - y[5]), 1e-12) << "case " << k;
  }
}

// ------------------------------------------------------------ the gait through the orbit tools

/// The two multipliers closest to 1, and the others (nontrivial first, by decreasing modulus).
struct SplitMultipliers {
  std::vector<std::complex<double>> structural, rest;
};
SplitMultipliers split(std::vector<std::complex<double>> lam) {
  SplitMultipliers s;
  for (int k = 0; k < 2; ++k) {
    const auto it = std::min_element(lam.begin(), lam.end(), [](auto a, auto b) {
      return std::abs(a - 1.0) < std::abs(b - 1.0);
    });
    s.structural.push_back(*it);
    lam.erase(it);
  }
  s.rest = lam;
  return s;
}

TEST(FiveLinkRigidLegs, CompassReductionGivesTheGoswamiGaitAndItsMultipliersByEveryRoute) {
  const CompassParams C = compass_slope();
  const FiveLinkRigidLegSystem sys(reduction(C));
  // The guess of the README's `swc fixed-point --x0=-0.2,0.3,1.0,0.3` (just after a heel strike),
  // the torso upright and at rest; flowed to the heel strike, where return_map_fixed_point starts.
  const State6<double> guess{-0.2, 0.3, 0.0, 1.0, 0.3, 0.0};
  const auto pre = orbits::flow_to_event(sys, 0.0, guess, std::optional<int>(0), MapOptions{});
  ASSERT_TRUE(pre.ok() && pre.guard == 0) << pre.message;
  FixedPointOptions o;
  o.fixed = {2};  // q5: every torso angle gives the same gait (see the multipliers below)
  const auto fp = orbits::return_map_fixed_point(sys, pre.x, 0, o);
  ASSERT_TRUE(fp.converged()) << to_string(fp.status) << ": " << fp.message;
  EXPECT_LE(fp.residual, 1e-10);
  EXPECT_EQ(fp.jacobian_rank, 5);  // isolated once q5 is fixed
  // The README's gait, just after the heel strike, and its period (printed to 10 decimals).
  const auto post = sys.reset(0, 0.0, fp.x);
  const double readme[4] = {-0.2186688029, 0.3233885581, 1.0923835899, 0.3773739489};
  const int compass_of[4] = {0, 1, 3, 4};  // (q1, q2, qd1, qd2) in y
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(post[compass_of[i]], readme[i], 1e-9) << i;
  EXPECT_NEAR(fp.period, 0.7343463912, 1e-9);
  EXPECT_LE(std::abs(post[2]), 1e-12);  // q5 held (at its start, 0)
  EXPECT_LE(std::abs(post[5]), 1e-12);  // the torso at rest
  std::printf(
      "five-link (legs locked) gait: x+ = (%.12f, %.12f, %.12f, %.12f), q5 = %.3g, "
      "qd5 = %.3g, T = %.12f s, |P(x) - x| = %.2e, %d iterations, rank %d of 5\n",
      post[0], post[1], post[3], post[4], post[2], post[5], fp.period, fp.residual, fp.iterations,
      fp.jacobian_rank);

  {
    // Where the legs pass each other the swing foot is on the ground line; there q1 < slope, so
    // the heel-strike guard crosses Falling and does not fire (five_link_rigid_leg_system.h).
    IntegratorOptions io;
    io.t_end = 0.99 * fp.period;
    io.rtol = io.atol = 1e-12;
    const auto run = integrate_dop853(sys, 0.0, post, io);
    ASSERT_EQ(run.termination, Termination::ReachedTEnd);
    int crossings = 0;
    for (std::size_t k = 1; k < run.x.size(); ++k)
      if (run.x[k - 1][0] < run.x[k - 1][1] && run.x[k][0] >= run.x[k][1]) {
        ++crossings;
        EXPECT_LT(run.x[k][0] - C.slope, 0.0);
      }
    EXPECT_EQ(crossings, 1);
  }
  // The compass through the same tools, from its own heel-strike state.
  CompassSystemConfig cc;
  cc.model = C;
  const CompassSystem compass(cc);
  const State4<double> cguess{-0.2, 0.3, 1.0, 0.3};
  const auto cpre =
      orbits::flow_to_event(compass, 0.0, cguess, std::optional<int>(0), MapOptions{});
  ASSERT_TRUE(cpre.ok()) << cpre.message;
  const auto cfp = orbits::return_map_fixed_point(compass, cpre.x, 0, FixedPointOptions{});
  ASSERT_TRUE(cfp.converged()) << cfp.message;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(fp.x[compass_of[i]], cfp.x[i], 1e-10) << i;
  EXPECT_NEAR(fp.period, cfp.period, 1e-10);

  const std::complex<double> readme_lambda[3] = {
      {-0.1997261268, 0.5444760621}, {-0.1997261268, -0.5444760621}, {0.1315726241, 0.0}};
  for (FloquetMethod m : {FloquetMethod::Saltation, FloquetMethod::Jet,
                          FloquetMethod::CentralDifference, FloquetMethod::Cvodes}) {
    FloquetOptions fo;
    fo.method = m;
    const auto f = orbits::return_map_floquet(sys, fp.x, 0, 1, fo);
    ASSERT_TRUE(f.ok) << to_string(m) << ": " << f.status_text() << " " << f.message;
    ASSERT_EQ(f.multipliers.size(), 6u);
    const auto cf = orbits::return_map_floquet(compass, cfp.x, 0, 1, fo);
    ASSERT_TRUE(cf.ok) << to_string(m) << ": " << cf.status_text() << " " << cf.message;
    // The section's trivial 0 (the image lies on the guard).
    EXPECT_LE(f.section_trivial, 1e-9) << to_string(m);
    // The torso's two structural multipliers: a defective 1 (a Jordan block [[1, T], [0, 1]] on
    // (q5, qd5)), so each route gets it only to ~sqrt(its error in J): ~1e-8 for the Jacobians
    // exact to rounding, ~3e-6 for differences of step 1e-4.
    const SplitMultipliers s = split(f.multipliers);
    const double tol1 = m == FloquetMethod::CentralDifference ? 1e-5 : 1e-7;
    for (const auto& l : s.structural) EXPECT_LE(std::abs(l - 1.0), tol1) << to_string(m);
    // The block itself, read off J: q5 advances by qd5 T, qd5 is kept by flow and impact, and
    // neither feeds back into the legs.
    const auto& J = f.jacobian;
    EXPECT_NEAR(J(2, 2), 1.0, 1e-9) << to_string(m);
    EXPECT_NEAR(J(2, 5), f.period, 1e-7) << to_string(m);
    EXPECT_NEAR(J(5, 5), 1.0, 1e-9) << to_string(m);
    for (int i : {0, 1, 3, 4}) {
      EXPECT_LE(std::abs(J(i, 2)) + std::abs(J(i, 5)), 1e-8) << to_string(m) << " row " << i;
      EXPECT_LE(std::abs(J(5, i)), 1e-8) << to_string(m) << " col " << i;
    }
    // The compass's three (and the trivial 0, the last): the README's digits, and the compass's
    // own multipliers by the same route.
    ASSERT_EQ(s.rest.size(), 4u);
    ASSERT_EQ(cf.multipliers.size(), 4u);
    double to_readme = 0.0, to_compass = 0.0;
    for (int i = 0; i < 3; ++i) {
      to_readme = std::max(to_readme, std::abs(s.rest[i] - readme_lambda[i]));
      to_compass = std::max(to_compass, std::abs(s.rest[i] - cf.multipliers[i]));
    }
    EXPECT_LE(to_readme, 1e-9) << to_string(m);
    EXPECT_LE(to_compass, 1e-9) << to_string(m);
    std::printf(
        "%18s: %.12f %+.12fi, %.12f; structural 1 + (%.1e, %.1e); trivial %.1e; "
        "max |lambda - README| = %.1e, max |lambda - compass (same route)| = %.1e\n",
        to_string(m), s.rest[0].real(), s.rest[0].imag(), s.rest[2].real(),
        std::abs(s.structural[0] - 1.0), std::abs(s.structural[1] - 1.0), f.section_trivial,
        to_readme, to_compass);
  }
}

}  // namespace
}  // namespace swc
