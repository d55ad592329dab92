// Exact parameter derivatives of the passive five-link robot (hybrid/five_link_system.h,
// BasicFiveLinkSystem::with_parameter_as): with its parameters on ceres::Jet<double, 11>, whose
// last direction is the parameter, one Jet run gives d/dmu of the flow map, of the heel-strike
// reset and of the section map across a heel strike (what continuation's G_mu is made of,
// orbits/return_map_problem.h). Checked against fourth-order central differences of the double
// maps of with_parameter(name, mu +- h, +- 2h), for k_l, m_t and slope.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/flow_map.h"
#include "swc/orbits/instances.h"  // the orbit tools on the library systems, compiled once
#include "swc/orbits/return_map_problem.h"
#include "swc/orbits/section_map.h"

namespace swc {
namespace {

using State = std::array<double, 10>;
using J = ParameterJet<FiveLinkSystem>;  // ceres::Jet<double, 11>; direction 10 = the parameter
constexpr int kMu = FiveLinkSystem::kDim;

static_assert(JetParametrisedSystem<FiveLinkSystem>);
static_assert(DifferentiableSystem<BasicFiveLinkSystem<J>>);

/// The default robot leaning forward onto its swing foot: its first heel strike (x- on the guard).
State first_heel_strike(const FiveLinkSystem& sys) {
  const State x0{0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0.0, 0.0, 0.0, 0.0};
  const auto ev = orbits::flow_to_event(sys, 0.0, x0, std::nullopt, orbits::MapOptions{});
  EXPECT_TRUE(ev.ok() && ev.guard == FiveLinkSystem::kHeelStrike) << ev.message;
  return ev.x;
}

/// max_i |d map_i/dmu (Jet) - CD_i| / max(1, |CD_i|) for parameter `name`, with the fourth-order
/// central difference of step h max(1, |mu|) of the double map on with_parameter; map(sys, x)
/// runs on either system type.
template <class Map>
double parameter_jet_vs_cd(const FiveLinkSystem& sys, const std::string& name, const State& x,
                           double h, const Map& map, const char* what) {
  const double mu = sys.parameter(name);
  const auto sj = sys.with_parameter_as(name, J(mu, kMu));
  std::array<J, 10> xj;
  for (int i = 0; i < 10; ++i) xj[i] = J(x[i]);  // the state is held: d/dmu only
  const auto yj = map(sj, xj);
  const double hm = h * std::max(1.0, std::abs(mu));
  const State a = map(sys.with_parameter(name, mu + hm), x),
              b = map(sys.with_parameter(name, mu - hm), x),
              a2 = map(sys.with_parameter(name, mu + 2.0 * hm), x),
              b2 = map(sys.with_parameter(name, mu - 2.0 * hm), x);
  const State y = map(sys, x);
  double worst = 0.0, largest = 0.0;
  for (int i = 0; i < 10; ++i) {
    const double cd = (8.0 * (a[i] - b[i]) - (a2[i] - b2[i])) / (12.0 * hm);
    EXPECT_NEAR(yj[i].a, y[i], 1e-11 * std::max(1.0, std::abs(y[i])))
        << what << ", " << name << ": value of component " << i;
    const double e = std::abs(yj[i].v[kMu] - cd) / std::max(1.0, std::abs(cd));
    EXPECT_LE(e, 1e-8) << what << ": d x_" << i << " / d " << name << ": jet " << yj[i].v[kMu]
                       << ", cd " << cd;
    worst = std::max(worst, e);
    largest = std::max(largest, std::abs(cd));
  }
  std::printf("[ measured ] %-12s d/d%-5s max |Jet - CD| / max(1, |CD|) = %.2e (max |CD| %.3g)\n",
              what, name.c_str(), worst, largest);
  return largest;
}

TEST(FiveLinkParameterDerivative, FlowMapAndResetEqualCentralDifferences) {
  const FiveLinkSystem sys;
  const State xm = first_heel_strike(sys);
  const State x0 = sys.reset(0, 0.0, xm);  // just after the strike: both springs oscillate
  IntegratorOptions o;
  o.rtol = o.atol = 1e-13;
  const double t1 = 0.15;  // within the stance phase (no event on [0, t1])
  const auto ev = orbits::flow_to_event(sys, 0.0, x0, std::optional<int>(0), {});
  ASSERT_TRUE(ev.ok()) << ev.message;
  ASSERT_GT(ev.t, t1);
  const auto flow = [&](const auto& s, const auto& x) { return flow_map_dop853(s, 0.0, x, t1, o); };
  const auto reset = [](const auto& s, const auto& x) {
    using T = std::decay_t<decltype(x[0])>;
    return s.reset(0, T(0.0), x);
  };
  // The flow depends on k_l and m_t; gravity is along the world's -y, so not on the slope (its
  // derivative is 0 both ways). The impact depends on the masses only.
  EXPECT_GT(parameter_jet_vs_cd(sys, "k_l", x0, 1e-4, flow, "flow map"), 1e-7);
  EXPECT_GT(parameter_jet_vs_cd(sys, "m_t", x0, 1e-4, flow, "flow map"), 1e-7);
  EXPECT_EQ(parameter_jet_vs_cd(sys, "slope", x0, 1e-4, flow, "flow map"), 0.0);
  EXPECT_GT(parameter_jet_vs_cd(sys, "m_t", xm, 1e-4, reset, "reset"), 1e-7);
  EXPECT_EQ(parameter_jet_vs_cd(sys, "k_l", xm, 1e-4, reset, "reset"), 0.0);
}

TEST(FiveLinkParameterDerivative, SectionMapAcrossAHeelStrikeEqualsCentralDifferences) {
  // Reset, stance, the next heel strike: the slope enters through the guard (the event time).
  const FiveLinkSystem sys;
  const State xm = first_heel_strike(sys);
  const auto section = [](const auto& s, const auto& x) {
    const auto r = orbits::section_map(s, x, 0, 1, orbits::MapOptions{});
    EXPECT_TRUE(r.ok()) << r.message;
    return r.x;
  };
  EXPECT_GT(parameter_jet_vs_cd(sys, "slope", xm, 5e-5, section, "section map"), 1e-7);
  EXPECT_GT(parameter_jet_vs_cd(sys, "k_l", xm, 5e-5, section, "section map"), 1e-7);
}

}  // namespace
}  // namespace swc
