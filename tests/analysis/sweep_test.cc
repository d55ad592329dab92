// qbar sweeps (swc/analysis/sweep.h): the measured contraction per exchange against the closed
// form cos(2 qbar), the energy drop against its closed form, and the disturbance search.
#include "swc/analysis/sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "swc/core/error.h"

namespace swc::analysis {
namespace {

TEST(Sweep, LargestSafeFindsTheThresholdToTheResolution) {
  for (double thr : {0.37, 0.05, 1.7}) {
    int calls = 0;
    const auto r = largest_safe(2.0, 9, 3, [&](const std::vector<double>& d) {
      ++calls;
      std::vector<bool> s;
      for (double v : d) s.push_back(v < thr);
      return s;
    });
    const double res = 2.0 / (8.0 * 8.0 * 8.0);
    EXPECT_LE(r.first, thr);
    EXPECT_GT(r.first, thr - res - 1e-15);
    EXPECT_FALSE(r.second);
    EXPECT_EQ(calls, 3);
  }
  const auto all = largest_safe(
      2.0, 5, 3, [](const std::vector<double>& d) { return std::vector<bool>(d.size(), true); });
  EXPECT_EQ(all.first, 2.0);
  EXPECT_TRUE(all.second);
  const auto none = largest_safe(
      2.0, 5, 3, [](const std::vector<double>& d) { return std::vector<bool>(d.size(), false); });
  EXPECT_EQ(none.first, 0.0);
}

TEST(Sweep, ContractionMatchesClosedForm) {
  const CompassParams P;
  SweepOptions o;
  o.qbar = {0.2, 0.4, 2};
  o.q_frac = {-0.5, 0.5, 2};
  o.pc = {-1.0, 1.0, 2};
  o.search_points = 3;
  o.search_rounds = 1;
  o.region.tmax = 3.0;
  const auto s = sweep_qbar(P, {400.0, 40.0}, o);
  ASSERT_EQ(s.size(), 2u);
  for (const auto& p : s) {
    std::cout << "[ measured ] qbar " << p.qbar << ": contraction exact " << p.contraction_exact
              << " pd " << p.contraction_pd << " closed form " << p.contraction_closed_form
              << "; dHc pd " << p.dHc_pd << " closed form " << p.dHc_closed_form << "; status "
              << p.status << "\n";
    EXPECT_TRUE(p.exchange_found);
    EXPECT_NEAR(p.contraction_closed_form, std::cos(2 * p.qbar), 1e-15);
    // Exact zeroing keeps the state on the manifold: R1 gives cos(2 qbar) up to the integration.
    EXPECT_NEAR(p.contraction_exact, p.contraction_closed_form, 1e-8);
    // The PD leaves an O(tau / Kp) offset at the exchange: close, not equal.
    EXPECT_NEAR(p.contraction_pd, p.contraction_closed_form, 0.02);
    EXPECT_NEAR(p.dHc_pd, p.dHc_closed_form, 0.1 * p.dHc_closed_form);
    EXPECT_EQ(p.grid.total, 4);
  }
}

TEST(Sweep, BadOptions) {
  SweepOptions o;
  o.qbar = {0.1, 0.9, 3};  // beyond pi/4
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.q0 = 0.2;  // |q0| must be below the smallest qbar = 0.1
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.search_points = 2;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

}  // namespace
}  // namespace swc::analysis
