// NLopt design of (qbar, Kp, Kd) (swc/analysis/design.h): the history is complete, the result is
// the best feasible evaluation, the torque bound is honoured, and bad options are rejected.
#include "swc/analysis/design.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <iostream>
#include <stdexcept>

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
  for (DesignAlgorithm alg : {DesignAlgorithm::Cobyla, DesignAlgorithm::Sbplx}) {
    DesignOptions o = small();
    o.algorithm = alg;
    const DesignResult r = optimize_design(P, o);
    std::cout << "[ measured ] " << to_string(alg) << ": " << r.status << " after "
              << r.history.size() << " evaluations: qbar " << r.qbar << " kp " << r.kp << " kd "
              << r.kd << " safe " << r.safe_fraction << " max|tau| " << r.max_abs_tau << "\n";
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

// An evaluation that throws: the exception must not unwind through NLopt's C frames. It comes
// out of optimize_design unchanged, no evaluation runs after it, and NLopt was stopped and returned
// normally, so it freed its work arrays: the heap in use is the same before and after (unwinding
// through the C frames skips NLopt's free() calls and leaks them).
TEST(Design, EvaluatorExceptionStopsNloptAndIsRethrownAfter) {
  for (DesignAlgorithm alg :
       {DesignAlgorithm::Cobyla, DesignAlgorithm::Bobyqa, DesignAlgorithm::Sbplx}) {
    SCOPED_TRACE(to_string(alg));
    DesignOptions o;
    o.algorithm = alg;
    o.max_evaluations = 50;
    int calls = 0;
    const DesignEvaluator evaluate = [&](double qbar, double kp, double kd) {
      if (++calls == 4) throw std::runtime_error("evaluation 4 failed");
      DesignEvaluation e;
      e.qbar = qbar;
      e.kp = kp;
      e.kd = kd;
      e.safe_fraction = 1.0 - (qbar - 0.3) * (qbar - 0.3) - 1e-6 * (kp - 100) * (kp - 100);
      e.max_abs_tau = kd;
      e.feasible = e.max_abs_tau <= o.tau_max;
      return e;
    };
    const auto run = [&] {
      calls = 0;
      try {
        (void)optimize_design(o, evaluate);
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "evaluation 4 failed");
      }
      EXPECT_EQ(calls, 4) << "evaluations after the one that threw";
    };
    run();  // warm-up: lazily allocated statics
    const std::size_t before = mallinfo2().uordblks;
    for (int k = 0; k < 3; ++k) run();
    const std::size_t after = mallinfo2().uordblks;
    EXPECT_EQ(after, before) << "heap in use grew by " << static_cast<long>(after - before)
                             << " bytes: NLopt was unwound, not stopped";
  }
}

TEST(Design, BadOptions) {
  DesignOptions o;
  EXPECT_FALSE(parse_design_algorithm("lbfgs").has_value());
  EXPECT_EQ(parse_design_algorithm("bobyqa"), DesignAlgorithm::Bobyqa);
  for (DesignAlgorithm a :
       {DesignAlgorithm::Cobyla, DesignAlgorithm::Bobyqa, DesignAlgorithm::Sbplx})
    EXPECT_EQ(parse_design_algorithm(to_string(a)), a);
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
