// Theorems 3.1 and 3.2 on >= 1000 random states per region, on the reduced and on the full model
// (analysis/theorems.h), plus the closed forms they rest on: the regions, the excursion time T(P)
// against direct integration and its small-P asymptote, and a check that the criteria can fail.
#include "swc/analysis/theorems.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/bitwise.h"
#include "common/reversed_transport.h"
#include "swc/core/error.h"
#include "swc/hybrid/reduced_system.h"
#include "swc/integrate/integrate.h"
#include "swc/run/session.h"

namespace swc::analysis {
namespace {

const CompassParams kFig3{2.0, 1.2, 0.4, 0.2, 9.81, 0.0};

void Print(const TheoremReport& rep) {
  for (const auto& c : rep.checks)
    std::printf(
        "[ measured ] Theorem %s %-7s %-34s %d/%d passed, max %.3e (tol %.0e), %ld events, "
        "%.2f s; worst: %s\n",
        c.theorem.c_str(), c.model.c_str(), c.claim.c_str(), c.passed, c.samples, c.max_value,
        c.tolerance, c.events, c.seconds, c.worst.c_str());
}

TEST(Theorems, RegionsFollowTheDerivedSeparatrix) {
  const auto R = reduced::ReducedParams::from(kFig3);
  const double q = 0.2, ps = reduced::separatrix_momentum(R, q);
  EXPECT_EQ(classify_reduced(R, 0.3, q, 1.001 * ps), ReducedRegion::I1);
  EXPECT_EQ(classify_reduced(R, 0.3, q, -1.001 * ps), ReducedRegion::I1);
  EXPECT_EQ(classify_reduced(R, 0.3, q, 0.999 * ps), ReducedRegion::I2);
  EXPECT_EQ(classify_reduced(R, 0.3, 0.0, 1e-6), ReducedRegion::I1);  // above the saddle
  EXPECT_EQ(classify_reduced(R, 0.3, 0.0, 0.0), ReducedRegion::Boundary);
  // The paper's boundary sqrt(2 M_c G (1 + cos q)) would put this walking state in M_i2.
  const double paper = std::sqrt(2.0 * R.Mc * R.G * (1.0 + std::cos(q)));
  EXPECT_EQ(classify_reduced(R, 0.3, q, 0.5 * paper), ReducedRegion::I1);
  EXPECT_THROW(classify_reduced(R, 0.3, 0.31, 0.0), InvalidArgument);
}

TEST(Theorems, ExcursionTimeMatchesIntegrationAndItsAsymptote) {
  const auto R = reduced::ReducedParams::from(kFig3);
  for (const double qbar : {0.1, 0.3, 0.7}) {
    const ReducedSystem sys({R, ResetKind::Impact, qbar});
    const double ps = reduced::separatrix_momentum(R, qbar);
    for (const double f : {1e-3, 0.3, 0.9, 0.999}) {
      const double P = f * ps;
      IntegratorOptions o;
      o.t_end = 100.0;
      o.rtol = 1e-13;
      o.atol = 1e-14;
      o.max_events = 1;  // ends at the second exchange: its time is where the first excursion ends
      const auto r = integrate(sys, 0.0, {-qbar, P}, o);
      ASSERT_EQ(r.termination, Termination::MaxEvents) << r.message;
      const double T = excursion_time(R, qbar, P);
      EXPECT_NEAR(r.events.at(0).t, T, 1e-10 * std::max(1.0, T)) << qbar << " " << f;
      if (f == 1e-3) {
        EXPECT_NEAR(T / (2.0 * P / (R.G * std::sin(qbar))), 1.0, 1e-5);
      }
    }
  }
  EXPECT_THROW(excursion_time(R, 0.3, 2.0 * reduced::separatrix_momentum(R, 0.3)), InvalidArgument);
}

TEST(Theorems, BothTheoremsHoldOnTheReducedModel) {
  TheoremOptions o;
  o.model = kFig3;
  o.qbar = 0.3;
  o.samples = 1000;
  o.full = false;
  const auto t0 = std::chrono::steady_clock::now();
  const TheoremReport rep = verify_theorems(o);
  std::printf("[ measured ] reduced model: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  Print(rep);
  ASSERT_EQ(rep.checks.size(), 7u);
  for (const auto& c : rep.checks) {
    EXPECT_TRUE(c.ok()) << c.theorem << " " << c.claim << ": " << c.worst;
    EXPECT_EQ(c.samples, c.claim == "accumulation_time_vs_closed_form" ? 500 : 1000);
    EXPECT_LE(c.max_value, c.tolerance) << c.claim;
    EXPECT_EQ(c.failed_runs, 0);
  }
  EXPECT_TRUE(rep.all_passed());
}

TEST(Theorems, BothTheoremsHoldOnTheFullModel) {
  TheoremOptions o;
  o.model = {5.0, 1.2, 0.4, 0.2, 9.81, 0.0};  // Fig. 5's robot
  o.qbar = 0.2;
  o.samples = 1000;
  o.reduced = false;
  o.seed = 7;
  const auto t0 = std::chrono::steady_clock::now();
  const TheoremReport rep = verify_theorems(o);
  std::printf("[ measured ] full model: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  Print(rep);
  ASSERT_EQ(rep.checks.size(), 7u);
  for (const auto& c : rep.checks) {
    EXPECT_TRUE(c.ok()) << c.theorem << " " << c.claim << ": " << c.worst;
    EXPECT_EQ(c.samples, c.claim == "accumulation_time_vs_closed_form" ? 500 : 1000);
    EXPECT_EQ(c.failed_runs, 0);
  }
}

TEST(Theorems, StatesNearATurningPointReturn) {
  // With margin 0.005, 3000 states per region include states of M_i2 just above a turning
  // point: their orbits dip below q1(0) for a few milliseconds only, so a return section
  // q1 = q1(0) is crossed twice within one step's guard samples and was missed (these runs
  // rocked to t_max). The section transverse to the flow catches every return.
  TheoremOptions o;
  o.model = kFig3;
  o.qbar = 0.3;
  o.samples = 3000;
  o.margin = 0.005;
  const TheoremReport rep = verify_theorems(o);
  int seen = 0;
  for (const auto& c : rep.checks) {
    if (c.theorem != "3.1") continue;
    ++seen;
    EXPECT_TRUE(c.ok()) << c.model << " " << c.claim << ": " << c.passed << "/" << c.samples
                        << ", worst " << c.worst;
    EXPECT_LE(c.max_value, c.tolerance) << c.model << " " << c.claim;
  }
  EXPECT_EQ(seen, 4);
}

TEST(Theorems, TheCriteriaCanFail) {
  // A loose integrator cannot meet the 1e-9 return residual, and a tolerance below rounding
  // is not met either: the checks measure, they do not assume.
  TheoremOptions o;
  o.samples = 50;
  o.full = false;
  o.rtol = 1e-5;
  o.atol = 1e-5;
  const TheoremReport loose = verify_theorems(o);
  EXPECT_FALSE(loose.all_passed());
  EXPECT_FALSE(loose.checks.at(0).ok());
  EXPECT_GT(loose.checks.at(0).max_value, 1e-9);
  TheoremOptions t;
  t.samples = 50;
  t.full = false;
  t.return_tol = 1e-18;
  EXPECT_FALSE(verify_theorems(t).checks.at(0).ok());
}

TEST(Theorems, SameResultsWhateverTheBlocksAndTheirOrder) {
  TheoremOptions o;
  o.model = kFig3;
  o.qbar = 0.3;
  o.samples = 40;
  o.threads = 2;
  const TheoremReport a = verify_theorems(o);  // the default (local) session: one block per map
  // Blocks of 7 samples, computed last first, on one thread.
  TheoremOptions s = o;
  s.block = 7;
  s.threads = 1;
  swc::testing::ReversedTransport t;
  run::Session session({}, &t);
  run::ScopedSession use(session);
  const TheoremReport b = verify_theorems(s);
  // Per model: two return checks of 40 samples, the dissipation runs of 40 and the
  // accumulation runs of 20, each a map in blocks of 7.
  EXPECT_EQ(session.blocks_computed(), 2u * (6 + 6 + 6 + 3));
  ASSERT_EQ(a.checks.size(), 14u);
  ASSERT_EQ(b.checks.size(), a.checks.size());
  for (std::size_t i = 0; i < a.checks.size(); ++i) {
    const TheoremCheck &x = a.checks[i], &y = b.checks[i];
    SCOPED_TRACE(x.theorem + " " + x.model + " " + x.claim);
    EXPECT_EQ(x.theorem, y.theorem);
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.claim, y.claim);
    EXPECT_EQ(x.samples, y.samples);
    EXPECT_EQ(x.passed, y.passed);
    EXPECT_EQ(x.failed_runs, y.failed_runs);
    EXPECT_TRUE(swc::testing::same_bits(x.max_value, y.max_value))
        << swc::testing::bits_text(x.max_value) << " vs " << swc::testing::bits_text(y.max_value);
    EXPECT_TRUE(swc::testing::same_bits(x.tolerance, y.tolerance));
    EXPECT_EQ(x.events, y.events);
    EXPECT_EQ(x.worst, y.worst);
    EXPECT_GT(x.events, 0);
  }
}

TEST(Theorems, RejectsBadOptions) {
  TheoremOptions o;
  o.qbar = 0.9;  // cos(2 qbar) < 0
  EXPECT_NE(o.invalid_reason().find("qbar"), std::string::npos);
  o.qbar = 0.3;
  o.samples = 0;
  EXPECT_THROW(verify_theorems(o), InvalidArgument);
  o.samples = 10;
  o.model.m1 = -1.0;
  EXPECT_THROW(verify_theorems(o), InvalidArgument);
  o.model = kFig3;
  o.block = 0;
  EXPECT_NE(o.invalid_reason().find("block"), std::string::npos);
  EXPECT_THROW(verify_theorems(o), InvalidArgument);
}

}  // namespace
}  // namespace swc::analysis
