// continue_with_switching (orbits/branch_switching.h) on smooth maps with bifurcations known in
// closed form:
//   the quadratic map x -> mu - x^2   period doubling at mu = 3/4 (x = 1/2, multiplier -2x = -1);
//                                      its period-2 orbit x = (1 +- sqrt(4 mu - 3))/2 doubles
//                                      again at mu = 5/4; a fold at mu = -1/4 (x = -1/2);
//   a Z2-symmetric pitchfork          (x, y) -> (x + mu x - x^3, y/2 + x^2): branch point at mu = 0
//                                      on (0, 0), new branch x = +-sqrt(mu), y = 2 mu.
// The switched branches against these closed forms and against the library's single steps
// (switch_at_period_doubling / switch_at_branch_point, then continue_from_point), the collapse
// test, the limits (max_branches, max_period), option checks and the enums' names.
#include "swc/orbits/branch_switching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "swc/core/error.h"

namespace swc::orbits {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// x -> mu - x^2 composed k times, in fixed-point form, with exact derivatives.
ContinuationProblem quadratic_map(int k) {
  ContinuationProblem p;
  p.n = 1;
  p.param_name = "mu";
  p.fixed_point_form = true;
  p.period = k;
  p.eval = [k](const VectorXd& x, double mu) {
    double v = x[0], dv = 1.0, dmu = 0.0;
    for (int i = 0; i < k; ++i) {
      dmu = 1.0 - 2.0 * v * dmu;
      dv = -2.0 * v * dv;
      v = mu - v * v;
    }
    ContinuationEval e;
    e.G = VectorXd::Constant(1, v - x[0]);
    e.Gx = MatrixXd::Constant(1, 1, dv - 1.0);
    e.Gmu = VectorXd::Constant(1, dmu);
    e.DS = MatrixXd::Constant(1, 1, dv);
    return e;
  };
  return p;
}

/// (x, y) -> (x + mu x - x^3, y/2 + x^2), reversor (x, y) -> (-x, y).
ContinuationProblem pitchfork_map() {
  ContinuationProblem p;
  p.n = 2;
  p.fixed_point_form = true;
  p.reversor = Eigen::Vector2d(-1.0, 1.0).asDiagonal();
  p.eval = [](const VectorXd& z, double mu) {
    const double x = z[0], y = z[1];
    ContinuationEval e;
    MatrixXd DS(2, 2);
    DS << 1.0 + mu - 3.0 * x * x, 0.0, 2.0 * x, 0.5;
    e.G = Eigen::Vector2d(x + mu * x - x * x * x - x, 0.5 * y + x * x - y);
    e.Gx = DS - MatrixXd::Identity(2, 2);
    e.Gmu = Eigen::Vector2d(x, 0.0);
    e.DS = DS;
    return e;
  };
  return p;
}

/// The quadratic map from x = 0.1 at mu = 0.2 up to mu = 1.4, switching on.
BranchSwitchingOptions quadratic_options() {
  BranchSwitchingOptions o;
  o.continuation.mu_min = 0.0;
  o.continuation.mu_max = 1.4;
  o.continuation.ds_initial = 0.05;
  o.switch_branches = true;
  return o;
}

const SpecialPoint* find(const ContinuationResult& r, PointType t) {
  for (const auto& s : r.special)
    if (s.type == t) return &s;
  return nullptr;
}

TEST(BranchSwitching, PeriodDoublingGivesTheClosedFormPeriodTwoBranch) {
  std::vector<int> asked;
  const ProblemOfPeriod with_period = [&](int k) {
    asked.push_back(k);
    return quadratic_map(k);
  };
  const BranchSwitchingResult r = continue_with_switching(
      quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, quadratic_options(), with_period);
  ASSERT_EQ(r.branches.size(), 2u);
  EXPECT_EQ(asked, std::vector<int>{2});  // once, for the one period doubling, with 2k

  const ContinuedBranch& main = r.branches[0];
  EXPECT_EQ(main.id, 0);
  EXPECT_EQ(main.origin, BranchOrigin::Start);
  EXPECT_EQ(main.outcome, SwitchOutcome::NotSwitched);
  ASSERT_EQ(main.result.special.size(), 1u);
  EXPECT_EQ(main.result.special[0].type, PointType::PeriodDoubling);
  EXPECT_NEAR(main.result.special[0].point.mu, 0.75, 1e-8);

  const ContinuedBranch& b = r.branches[1];
  EXPECT_EQ(b.id, 1);
  EXPECT_EQ(b.origin, BranchOrigin::PeriodDoubling);
  EXPECT_EQ(b.outcome, SwitchOutcome::Continued);
  EXPECT_EQ(b.special_index, 0);
  EXPECT_EQ(&r.origin_point(b), &main.result.special[0]);
  EXPECT_EQ(b.problem.period, 2);
  ASSERT_TRUE(b.switch_result.ok) << b.switch_result.status_text();
  // A genuine period-2 orbit: |S(x) - x| = |z2 - z1| far above the tolerance.
  EXPECT_TRUE(b.period_k_failure.empty());
  EXPECT_GT(b.period_k_residual, 100.0 * 1e-10);
  EXPECT_EQ(
      b.period_k_residual,
      std::abs(quadratic_map(1).eval(b.switch_result.start.x, b.switch_result.start.mu).G[0]));
  int checked = 0;
  for (const auto& q : b.result.points) {
    if (!q.converged()) continue;
    const double disc = std::sqrt(std::max(0.0, 4.0 * q.mu - 3.0));
    const double d =
        std::min(std::abs(q.x[0] - 0.5 * (1.0 + disc)), std::abs(q.x[0] - 0.5 * (1.0 - disc)));
    EXPECT_LE(d, 1e-9) << "mu = " << q.mu;
    ++checked;
  }
  EXPECT_GT(checked, 5);
  // Its own period doubling (4 x1 x2 = 4 (1 - mu) = -1) is located but not switched at.
  const SpecialPoint* pd2 = find(b.result, PointType::PeriodDoubling);
  ASSERT_NE(pd2, nullptr);
  EXPECT_NEAR(pd2->point.mu, 1.25, 1e-8);
}

TEST(BranchSwitching, SwitchedBranchIsTheLibrarysSingleSteps) {
  const BranchSwitchingOptions o = quadratic_options();
  const BranchSwitchingResult r = continue_with_switching(
      quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, o, [](int k) { return quadratic_map(k); });
  ASSERT_EQ(r.branches.size(), 2u);
  // By hand: the main branch, the switch at its PD onto S^2, the continuation from there.
  const ContinuationResult main =
      continue_branch(quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, o.continuation);
  const SwitchResult sw =
      switch_at_period_doubling(quadratic_map(2), main.special.at(0), o.continuation);
  ASSERT_TRUE(sw.ok);
  const ContinuationResult second =
      continue_from_point(quadratic_map(2), sw.start, sw.tangent, o.continuation);
  ASSERT_EQ(r.branches[0].result.points.size(), main.points.size());
  ASSERT_EQ(r.branches[1].result.points.size(), second.points.size());
  for (std::size_t i = 0; i < second.points.size(); ++i) {
    EXPECT_EQ(r.branches[1].result.points[i].mu, second.points[i].mu) << i;
    EXPECT_EQ(r.branches[1].result.points[i].x[0], second.points[i].x[0]) << i;
  }
  EXPECT_EQ(r.branches[1].switch_result.start.x[0], sw.start.x[0]);
}

TEST(BranchSwitching, WithoutSwitchingOnlyTheMainBranch) {
  BranchSwitchingOptions o = quadratic_options();
  o.switch_branches = false;
  int calls = 0;
  const BranchSwitchingResult r =
      continue_with_switching(quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, o, [&](int k) {
        ++calls;
        return quadratic_map(k);
      });
  ASSERT_EQ(r.branches.size(), 1u);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(r.branches[0].result.special.size(), 1u);  // the PD is still located
  EXPECT_TRUE(r.any_converged());
}

TEST(BranchSwitching, ASwitchBackOntoThePeriodKOrbitCollapses) {
  // A "doubled" problem that is the period-1 map itself: the switch converges, on the period-1
  // branch, so |S(x) - x| ~ 0 and the branch is not continued.
  const BranchSwitchingResult r =
      continue_with_switching(quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2,
                              quadratic_options(), [](int) { return quadratic_map(1); });
  ASSERT_EQ(r.branches.size(), 2u);
  const ContinuedBranch& b = r.branches[1];
  EXPECT_EQ(b.origin, BranchOrigin::PeriodDoubling);
  ASSERT_TRUE(b.switch_result.ok) << b.switch_result.status_text();
  EXPECT_EQ(b.outcome, SwitchOutcome::Collapsed);
  EXPECT_LE(b.period_k_residual, 100.0 * 1e-10);
  EXPECT_EQ(b.result.status, BranchStatus::SwitchFailure);
  EXPECT_TRUE(b.result.points.empty());
  EXPECT_NE(b.result.message.find("not continued"), std::string::npos) << b.result.message;
}

TEST(BranchSwitching, NoDoubledProblemNoSwitchAtThePeriodDoubling) {
  // Without with_period, and when 2k exceeds max_period, a PD grows no branch.
  const BranchSwitchingResult none = continue_with_switching(
      quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, quadratic_options());
  EXPECT_EQ(none.branches.size(), 1u);
  BranchSwitchingOptions o = quadratic_options();
  o.max_period = 1;
  int calls = 0;
  const BranchSwitchingResult capped =
      continue_with_switching(quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, o, [&](int k) {
        ++calls;
        return quadratic_map(k);
      });
  EXPECT_EQ(capped.branches.size(), 1u);
  EXPECT_EQ(calls, 0);
  o.max_period = 2;  // 2k = 2 is allowed
  const BranchSwitchingResult allowed = continue_with_switching(
      quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, o, [](int k) { return quadratic_map(k); });
  EXPECT_EQ(allowed.branches.size(), 2u);
  o.max_branches = 1;  // the main branch fills the quota
  const BranchSwitchingResult full = continue_with_switching(
      quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, o, [](int k) { return quadratic_map(k); });
  EXPECT_EQ(full.branches.size(), 1u);
}

TEST(BranchSwitching, BranchPointGivesTheSymmetryBreakingBranch) {
  BranchSwitchingOptions o;
  o.continuation.mu_min = -0.5;
  o.continuation.mu_max = 0.5;
  o.continuation.ds_initial = 0.03;
  o.switch_branches = true;
  int calls = 0;
  const BranchSwitchingResult r =
      continue_with_switching(pitchfork_map(), Eigen::Vector2d(1e-3, 0.0), -0.3, o, [&](int) {
        ++calls;
        return pitchfork_map();
      });
  EXPECT_EQ(calls, 0);  // a branch point switches on the problem itself
  ASSERT_EQ(r.branches.size(), 2u);
  const ContinuedBranch& b = r.branches[1];
  EXPECT_EQ(b.origin, BranchOrigin::BranchPoint);
  EXPECT_EQ(b.outcome, SwitchOutcome::Continued);
  EXPECT_EQ(r.origin_point(b).type, PointType::BranchPoint);
  EXPECT_NEAR(r.origin_point(b).point.mu, 0.0, 1e-8);
  EXPECT_TRUE(std::isnan(b.period_k_residual));  // no collapse test at a branch point
  int checked = 0;
  for (const auto& q : b.result.points) {
    if (!q.converged() || q.type == PointType::Start) continue;
    EXPECT_GT(q.mu, 0.0);
    EXPECT_NEAR(std::abs(q.x[0]), std::sqrt(q.mu), 1e-9);
    EXPECT_NEAR(q.x[1], 2.0 * q.mu, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

TEST(BranchSwitching, FoldsGrowNoBranch) {
  BranchSwitchingOptions o = quadratic_options();
  o.continuation.mu_min = -1.0;
  o.continuation.mu_max = 0.5;
  o.continuation.direction = -1;
  const BranchSwitchingResult r = continue_with_switching(
      quadratic_map(1), VectorXd::Constant(1, 0.1), 0.0, o, [](int k) { return quadratic_map(k); });
  ASSERT_EQ(r.branches.size(), 1u);
  ASSERT_NE(find(r.branches[0].result, PointType::Fold), nullptr);
  EXPECT_THROW(r.origin_point(r.branches[0]), InvalidArgument);
}

TEST(BranchSwitching, OptionsAreChecked) {
  const auto reason = [](auto change) {
    BranchSwitchingOptions o = quadratic_options();
    change(o);
    return o.invalid_reason();
  };
  EXPECT_EQ(reason([](BranchSwitchingOptions&) {}), "");
  EXPECT_NE(reason([](BranchSwitchingOptions& o) { o.max_branches = 0; }).find("max_branches = 0"),
            std::string::npos);
  EXPECT_NE(reason([](BranchSwitchingOptions& o) { o.max_period = 0; }).find("max_period = 0"),
            std::string::npos);
  EXPECT_NE(reason([](BranchSwitchingOptions& o) {
              o.collapse_factor = 0.5;
            }).find("collapse_factor = 0.5"),
            std::string::npos);
  EXPECT_NE(reason([](BranchSwitchingOptions& o) { o.continuation.ds_min = -1.0; }).find("ds_min"),
            std::string::npos);
  BranchSwitchingOptions bad = quadratic_options();
  bad.max_branches = 0;
  EXPECT_THROW(continue_with_switching(quadratic_map(1), VectorXd::Constant(1, 0.1), 0.2, bad),
               InvalidArgument);
}

TEST(BranchSwitching, EnumNames) {
  EXPECT_STREQ(to_string(BranchOrigin::Start), "start");
  EXPECT_STREQ(to_string(BranchOrigin::PeriodDoubling), "period_doubling");
  EXPECT_STREQ(to_string(BranchOrigin::BranchPoint), "branch_point");
  EXPECT_STREQ(to_string(static_cast<BranchOrigin>(3)), "unknown");
  EXPECT_STREQ(to_string(SwitchOutcome::NotSwitched), "not_switched");
  EXPECT_STREQ(to_string(SwitchOutcome::Continued), "continued");
  EXPECT_STREQ(to_string(SwitchOutcome::Failed), "failed");
  EXPECT_STREQ(to_string(SwitchOutcome::Collapsed), "collapsed");
  EXPECT_STREQ(to_string(static_cast<SwitchOutcome>(4)), "unknown");
}

}  // namespace
}  // namespace swc::orbits
