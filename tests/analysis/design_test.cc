// NLopt design of (qbar, Kp, Kd) (swc/analysis/design.h): the history is complete, the result is
// the best feasible evaluation, the torque bound is honoured, and bad options are rejected.
#include "swc/analysis/design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "swc/core/error.h"

namespace swc::analysis {
namespace {

DesignOptions small() {
  DesignOptions o;
  o.q_frac = {-0.5, 0.5, 2};
  o.pc = {-1.0, 1.0, 3};
  o.region.tmax = 1.0;
  o.max_evaluations = 6;
  return o;
}

TEST(Design, ResultIsBestFeasibleEvaluationOfHistory) {
  const CompassParams P;
  for (const char* alg : {"cobyla", "sbplx"}) {
    DesignOptions o = small();
    o.algorithm = alg;
    const DesignResult r = optimize_design(P, o);
    std::cout << "[ measured ] " << alg << ": " << r.status << " after " << r.history.size()
              << " evaluations: qbar " << r.qbar << " kp " << r.kp << " kd " << r.kd << " safe "
              << r.safe_fraction << " max|tau| " << r.max_abs_tau << "\n";
    ASSERT_GE(r.history.size(), 1u);
    EXPECT_LE(static_cast<int>(r.history.size()), o.max_evaluations);
    EXPECT_GE(r.nlopt_code, 0);
    double best = -1.0;
    for (const auto& e : r.history) {
      EXPECT_GE(e.qbar, o.lower[0]);
      EXPECT_LE(e.qbar, o.upper[0]);
      EXPECT_GE(e.kp, o.lower[1]);
      EXPECT_LE(e.kd, o.upper[2]);
      EXPECT_EQ(e.counts.total, 6);
      EXPECT_EQ(e.feasible, e.max_abs_tau <= o.tau_max);
      if (e.feasible) best = std::max(best, e.safe_fraction);
    }
    if (r.found_feasible) {
      EXPECT_EQ(r.safe_fraction, best);
    }
    // The first evaluation is the start.
    EXPECT_DOUBLE_EQ(r.history[0].qbar, o.start[0]);
    EXPECT_DOUBLE_EQ(r.history[0].kp, o.start[1]);
  }
}

TEST(Design, ImpossibleTorqueBoundIsReportedNotHidden) {
  const CompassParams P;
  DesignOptions o = small();
  o.tau_max = 1e-6;
  o.max_evaluations = 3;
  const DesignResult r = optimize_design(P, o);
  EXPECT_FALSE(r.found_feasible);
  EXPECT_FALSE(r.ok);
  for (const auto& e : r.history) EXPECT_FALSE(e.feasible);
}

TEST(Design, EvaluationMatchesItsParts) {
  const CompassParams P;
  const DesignOptions o = small();
  const DesignEvaluation e = evaluate_design(P, 0.3, 400.0, 40.0, o);
  EXPECT_EQ(e.counts.total, 6);
  EXPECT_DOUBLE_EQ(e.safe_fraction, e.counts.safe_fraction());
  EXPECT_GT(e.max_abs_tau, 0.0);
}

TEST(Design, BadOptions) {
  DesignOptions o;
  o.algorithm = "lbfgs";
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.start = {0.9, 400, 40};
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.tau_max = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.lower[1] = 900;  // above the upper bound
  EXPECT_THROW(o.validate(), InvalidArgument);
}

}  // namespace
}  // namespace swc::analysis
