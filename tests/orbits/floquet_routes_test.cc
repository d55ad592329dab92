// compare_floquet_routes (orbits/floquet_routes.h): the matching of max_multiplier_difference, the
// first route as the reference (also when it fails), and the routes on gaits whose multipliers
// are known: the rimless wheel's cos^2(2 alpha) in closed form (models/rimless_wheel.h) and the
// passive compass's 3 deg gait (Goswami, Thuilot & Espiau 1998; README) through a tree's orbit
// tools (registry/orbit_ops.h, data/models/compass_slope_tree.json).
#include "swc/orbits/floquet_routes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "swc/io/tree_model_file.h"
#include "swc/orbits/instances.h"
#include "swc/registry/tree_ops.h"

namespace swc::orbits {
namespace {

using cplx = std::complex<double>;

/// The source tree's root, from this file's path (.../tests/orbits/floquet_routes_test.cc).
std::string source_dir() {
  const std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/"));
}

TEST(FloquetRoutes, MaxMultiplierDifferenceMatchesNearestNotByPosition) {
  // A reordering of the same multipliers is no difference.
  EXPECT_EQ(max_multiplier_difference({cplx(0.5, 0.2), cplx(0.5, -0.2), cplx(0.1, 0.0)},
                                      {cplx(0.1, 0.0), cplx(0.5, -0.2), cplx(0.5, 0.2)}),
            0.0);
  // Each a_i takes the nearest b_j still free: 0 -> 0.1, then 1 -> 1.2.
  EXPECT_DOUBLE_EQ(max_multiplier_difference({0.0, 1.0}, {1.2, 0.1}), 0.2);
  EXPECT_TRUE(std::isnan(max_multiplier_difference({0.0, 1.0}, {0.0})));
  EXPECT_TRUE(std::isnan(max_multiplier_difference({}, {})));
}

/// A route result with only what the comparison reads.
struct FakeResult {
  bool ok = false;
  std::vector<cplx> multipliers;
  int trivial_index = -1;
};

TEST(FloquetRoutes, TheFirstRouteIsTheReferenceEvenWhenItFails) {
  // Jet is 1e-3 off in its second multiplier; the trivial 0 sits at a different index per route.
  const auto route = [](bool first_ok) {
    return [first_ok](const FloquetOptions& o) {
      FakeResult f;
      switch (o.method) {
        case FloquetMethod::Saltation: f = {first_ok, {0.9, 0.5, 0.0}, 2}; break;
        case FloquetMethod::Jet: f = {true, {0.9, 0.0, 0.501}, 1}; break;
        case FloquetMethod::CentralDifference: f = {false, {}, -1}; break;
        default: break;
      }
      return f;
    };
  };
  const std::vector<FloquetMethod> methods = {FloquetMethod::Saltation, FloquetMethod::Jet,
                                              FloquetMethod::CentralDifference};
  const auto c = compare_floquet_routes(route(true), FloquetOptions{}, methods);
  ASSERT_EQ(c.routes.size(), 3u);
  EXPECT_EQ(c.routes[1].method, FloquetMethod::Jet);
  EXPECT_EQ(c.routes[1].nontrivial, (std::vector<cplx>{0.9, 0.501}));
  EXPECT_DOUBLE_EQ(c.routes[1].max_modulus, 0.9);
  EXPECT_TRUE(std::isnan(c.routes[0].difference));  // the reference itself
  EXPECT_NEAR(c.routes[1].difference, 1e-3, 1e-15);
  EXPECT_TRUE(std::isnan(c.routes[2].difference));  // failed: no multipliers
  EXPECT_TRUE(c.routes[2].nontrivial.empty());
  EXPECT_FALSE(c.all_ok());
  // The first route failed: nothing to compare with, whatever the others give.
  const auto d = compare_floquet_routes(route(false), FloquetOptions{}, methods);
  EXPECT_TRUE(d.routes[0].nontrivial.empty());
  EXPECT_TRUE(std::isnan(d.routes[1].difference));
  EXPECT_EQ(d.routes[1].nontrivial.size(), 2u);
}

TEST(FloquetRoutes, RimlessWheelRoutesGiveTheClosedFormMultiplier) {
  const RimlessWheel w{RimlessWheelParams{}};  // alpha 0.3927, gamma 0.08
  FloquetOptions fo;
  fo.fd_step = 2e-4;  // not the default: the routes get the options as given
  const std::vector<FloquetMethod> methods = {FloquetMethod::Saltation, FloquetMethod::Jet,
                                              FloquetMethod::CentralDifference};
  const auto c = compare_floquet_routes(w, w.fixed_point(), 0, 1, fo, methods);
  ASSERT_EQ(c.routes.size(), 3u);
  EXPECT_TRUE(c.all_ok());
  for (std::size_t k = 0; k < c.routes.size(); ++k) {
    const auto& r = c.routes[k];
    EXPECT_EQ(r.method, methods[k]);
    ASSERT_TRUE(r.result.ok) << r.result.status_text();
    ASSERT_EQ(r.nontrivial.size(), 1u);  // the section's trivial 0 left out
    EXPECT_NEAR(r.nontrivial[0].real(), w.multiplier(), 1e-9) << to_string(r.method);
    EXPECT_NEAR(r.nontrivial[0].imag(), 0.0, 1e-12);
    EXPECT_EQ(r.max_modulus, std::abs(r.nontrivial[0]));
    // The route is return_map_floquet with that method and the other options unchanged.
    FloquetOptions o = fo;
    o.method = methods[k];
    const auto direct = return_map_floquet(w, w.fixed_point(), 0, 1, o);
    EXPECT_EQ(r.result.multipliers, direct.multipliers) << to_string(r.method);
    if (k > 0) {
      EXPECT_EQ(r.difference, std::abs(r.nontrivial[0] - c.routes[0].nontrivial[0]));
    }
  }
  EXPECT_LE(c.routes[1].difference, 1e-9);
  EXPECT_LE(c.routes[2].difference, 1e-9);
}

TEST(FloquetRoutes, CompassTreeFourRoutesGiveTheGoswamiMultipliers) {
  const registry::OrbitOps ops = registry::tree_orbit_ops(
      io::read_tree_model(source_dir() + "/data/models/compass_slope_tree.json"));
  const registry::PostResetOrbitX gait =
      ops.solve_from_post({-0.2, 0.5, 1.0, -0.7}, FixedPointOptions{});
  ASSERT_TRUE(gait.converged) << gait.status << " " << gait.solve.message;
  const std::vector<FloquetMethod> methods = {FloquetMethod::Saltation, FloquetMethod::Jet,
                                              FloquetMethod::CentralDifference,
                                              FloquetMethod::Cvodes};
  const auto c = compare_floquet_routes(ops, gait.x_pre, 1, FloquetOptions{}, methods);
  ASSERT_EQ(c.routes.size(), 4u);
  const std::vector<cplx> goswami = {cplx(-0.1997261268, 0.5444760621),
                                     cplx(-0.1997261268, -0.5444760621), cplx(0.1315726241, 0.0)};
  for (std::size_t k = 0; k < c.routes.size(); ++k) {
    const auto& r = c.routes[k];
    ASSERT_TRUE(r.result.ok) << to_string(r.method) << ": " << r.result.status_text();
    // The ten printed digits of the compass's gait, by every route.
    EXPECT_LE(max_multiplier_difference(r.nontrivial, goswami), 1e-9) << to_string(r.method);
    EXPECT_NEAR(r.max_modulus, std::abs(goswami[0]), 1e-9);
    if (k == 0) continue;
    EXPECT_LE(r.difference, 1e-9) << to_string(r.method);
    FloquetOptions o;
    o.method = methods[k];
    EXPECT_EQ(r.difference,
              max_multiplier_difference(section_multipliers(ops.floquet(gait.x_pre, 1, o)),
                                        c.routes[0].nontrivial));
  }
}

}  // namespace
}  // namespace swc::orbits
