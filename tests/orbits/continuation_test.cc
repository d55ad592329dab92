// Continuation on smooth maps with bifurcations known in closed form (orbits/continuation.h):
//   the quadratic map x -> mu - x^2   fold at mu = -1/4 (x = -1/2), period doubling at mu = 3/4
//                                      (x = 1/2, multiplier -2x = -1); its period-2 orbit
//                                      x = (1 +- sqrt(4 mu - 3))/2 doubles again at mu = 5/4;
//   a Z2-symmetric pitchfork          (x, y) -> (x + mu x - x^3, y/2 + x^2): branch point at mu = 0
//                                      on (0, 0), new branch x = +-sqrt(mu), y = 2 mu, the null
//                                      vector (1, 0) antisymmetric under (x, y) -> (-x, y);
//   the delayed logistic map          (x, y) -> (mu x (1 - y), x): fixed point x = y = 1 - 1/mu,
//                                      det DS = mu - 1, Neimark–Sacker at mu = 2 with
//                                      lambda = exp(+-i pi/3).
#include "swc/orbits/continuation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "swc/core/error.h"

namespace swc::orbits {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// x -> mu - x^2 composed k times, in fixed-point form, with exact derivatives.
ContinuationProblem quadratic_map(int k) {
  ContinuationProblem p;
  p.n = 1;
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

const SpecialPoint* find(const ContinuationResult& r, PointType type) {
  for (const auto& s : r.special)
    if (s.type == type) return &s;
  return nullptr;
}

TEST(Continuation, QuadraticMapFoldAndPeriodDoubling) {
  const ContinuationProblem p = quadratic_map(1);
  ContinuationOptions o;
  o.mu_min = -1.0;
  o.mu_max = 1.0;
  o.ds_initial = 0.05;
  o.ds_max = 0.1;
  o.direction = +1;
  const ContinuationResult up = continue_branch(p, VectorXd::Constant(1, 0.1), 0.0, o);
  EXPECT_EQ(up.status, BranchStatus::ReachedBound);
  ASSERT_EQ(up.special.size(), 1u);
  const SpecialPoint& pd = up.special[0];
  EXPECT_EQ(pd.type, PointType::PeriodDoubling);
  EXPECT_TRUE(pd.located);
  EXPECT_NEAR(pd.point.mu, 0.75, 1e-8);
  EXPECT_NEAR(pd.point.x[0], 0.5, 1e-8);
  ASSERT_EQ(pd.crossing.size(), 1u);
  EXPECT_NEAR(pd.crossing[0].real(), -1.0, 1e-8);
  EXPECT_LE(pd.accuracy, 1e-8);
  // stability changes at the PD: stable (|-2x| < 1 for x < 1/2) before, unstable after.
  EXPECT_EQ(up.points.front().stability, Stability::Stable);
  EXPECT_EQ(up.points.back().stability, Stability::Unstable);
  for (const auto& q : up.points) {
    if (q.converged()) {
      EXPECT_NEAR(q.x[0], 0.5 * (-1.0 + std::sqrt(1.0 + 4.0 * q.mu)), 1e-10);
    }
  }

  o.direction = -1;
  const ContinuationResult down = continue_branch(p, VectorXd::Constant(1, 0.1), 0.0, o);
  const SpecialPoint* lp = find(down, PointType::Fold);
  ASSERT_NE(lp, nullptr);
  EXPECT_NEAR(lp->point.mu, -0.25, 1e-8);
  EXPECT_NEAR(lp->point.x[0], -0.5, 1e-4);  // x is sqrt-sensitive at a fold
  EXPECT_NEAR(lp->crossing.at(0).real(), 1.0, 1e-4);
  EXPECT_EQ(find(down, PointType::BranchPoint), nullptr);
  // Past the fold the branch comes back up on x = (-1 - sqrt(1 + 4 mu))/2 and there undergoes
  // no period doubling (multiplier -2x > 1): it ends at mu_max with x < -1/2.
  EXPECT_EQ(down.status, BranchStatus::ReachedBound);
  EXPECT_NEAR(down.points.back().mu, 1.0, 1e-12);
  EXPECT_NEAR(down.points.back().x[0], 0.5 * (-1.0 - std::sqrt(5.0)), 1e-10);
}

TEST(Continuation, PeriodDoublingSwitchGivesAGenuinePeriodTwoOrbit) {
  const ContinuationProblem p1 = quadratic_map(1), p2 = quadratic_map(2);
  ContinuationOptions o;
  o.mu_min = 0.0;
  o.mu_max = 1.4;
  o.ds_initial = 0.05;
  const ContinuationResult r = continue_branch(p1, VectorXd::Constant(1, 0.1), 0.2, o);
  const SpecialPoint* pd = find(r, PointType::PeriodDoubling);
  ASSERT_NE(pd, nullptr);
  const SwitchResult sw = switch_at_period_doubling(p2, *pd, o);
  ASSERT_TRUE(sw.ok) << sw.status_text();
  // The S^2 residual and the two distinct points of the orbit.
  const ContinuationEval e2 = p2.eval(sw.start.x, sw.start.mu);
  EXPECT_LE(e2.G.norm(), 1e-10);
  const ContinuationEval e1 = p1.eval(sw.start.x, sw.start.mu);
  const double gap = std::abs(e1.G[0]);  // |S(x) - x| = |z2 - z1|
  EXPECT_GT(gap, 1e-4);
  const ContinuationResult r2 = continue_from_point(p2, sw.start, sw.tangent, o);
  ASSERT_TRUE(r2.any_converged());
  for (const auto& q : r2.points) {
    if (!q.converged()) continue;
    EXPECT_GE(q.mu, 0.75 - 1e-9);
    const double disc = std::sqrt(std::max(0.0, 4.0 * q.mu - 3.0));
    const double d =
        std::min(std::abs(q.x[0] - 0.5 * (1.0 + disc)), std::abs(q.x[0] - 0.5 * (1.0 - disc)));
    EXPECT_LE(d, 1e-9) << "mu = " << q.mu;
  }
  // The period-2 orbit doubles at mu = 5/4 (multiplier of S^2: 4 x1 x2 = 4 (1 - mu) = -1).
  const SpecialPoint* pd2 = find(r2, PointType::PeriodDoubling);
  ASSERT_NE(pd2, nullptr);
  EXPECT_NEAR(pd2->point.mu, 1.25, 1e-8);
}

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

TEST(Continuation, PitchforkBranchPointIsSymmetryBreakingAndSwitches) {
  const ContinuationProblem p = pitchfork_map();
  ContinuationOptions o;
  o.mu_min = -0.5;
  o.mu_max = 0.5;
  o.ds_initial = 0.03;
  const ContinuationResult r = continue_branch(p, Eigen::Vector2d(1e-3, 0.0), -0.3, o);
  EXPECT_EQ(r.status, BranchStatus::ReachedBound);
  const SpecialPoint* bp = find(r, PointType::BranchPoint);
  ASSERT_NE(bp, nullptr);
  EXPECT_NEAR(bp->point.mu, 0.0, 1e-8);
  EXPECT_EQ(bp->symmetry, Symmetry::Antisymmetric);
  EXPECT_EQ(find(r, PointType::Fold), nullptr);  // the trivial branch has t_mu = 1 throughout
  const SwitchResult sw = switch_at_branch_point(p, *bp, o);
  ASSERT_TRUE(sw.ok) << sw.status_text();
  EXPECT_GT(std::abs(sw.start.x[0]), 1e-4);
  const ContinuationResult r2 = continue_from_point(p, sw.start, sw.tangent, o);
  int checked = 0;
  for (const auto& q : r2.points) {
    if (!q.converged() || q.type == PointType::Start) continue;
    EXPECT_GT(q.mu, 0.0);
    EXPECT_NEAR(std::abs(q.x[0]), std::sqrt(q.mu), 1e-9);
    EXPECT_NEAR(q.x[1], 2.0 * q.mu, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

TEST(Continuation, DelayedLogisticNeimarkSacker) {
  ContinuationProblem p;
  p.n = 2;
  p.fixed_point_form = true;
  p.eval = [](const VectorXd& z, double mu) {
    const double x = z[0], y = z[1];
    ContinuationEval e;
    MatrixXd DS(2, 2);
    DS << mu * (1.0 - y), -mu * x, 1.0, 0.0;
    e.G = Eigen::Vector2d(mu * x * (1.0 - y) - x, x - y);
    e.Gx = DS - MatrixXd::Identity(2, 2);
    e.Gmu = Eigen::Vector2d(x * (1.0 - y), 0.0);
    e.DS = DS;
    return e;
  };
  ContinuationOptions o;
  o.mu_min = 1.2;
  o.mu_max = 2.5;
  o.ds_initial = 0.05;
  const ContinuationResult r = continue_branch(p, Eigen::Vector2d(0.3, 0.3), 1.5, o);
  EXPECT_EQ(r.status, BranchStatus::ReachedBound);
  ASSERT_EQ(r.special.size(), 1u);
  const SpecialPoint& ns = r.special[0];
  EXPECT_EQ(ns.type, PointType::NeimarkSacker);
  EXPECT_NEAR(ns.point.mu, 2.0, 1e-8);
  ASSERT_EQ(ns.crossing.size(), 2u);
  EXPECT_NEAR(std::abs(ns.crossing[0]), 1.0, 1e-8);
  EXPECT_NEAR(std::arg(ns.crossing[0]), std::numbers::pi / 3.0, 1e-7);
  EXPECT_EQ(r.points.front().stability, Stability::Stable);
  EXPECT_EQ(r.points.back().stability, Stability::Unstable);
}

TEST(Continuation, RejectsBadOptions) {
  ContinuationOptions o;
  o.ds_min = 1.0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = ContinuationOptions{};
  o.mu_min = 1.0;
  o.mu_max = 0.0;
  EXPECT_NE(o.invalid_reason().find("mu_min"), std::string::npos);
  o = ContinuationOptions{};
  EXPECT_THROW(continue_branch(quadratic_map(1), VectorXd::Zero(2), 0.0, o), InvalidArgument);
}

TEST(Continuation, NonConvergedStartIsReportedNotDropped) {
  ContinuationProblem p;
  p.n = 1;
  p.eval = [](const VectorXd& x, double) {  // x^2 + 1 = 0 has no real root
    ContinuationEval e;
    e.G = VectorXd::Constant(1, x[0] * x[0] + 1.0);
    e.Gx = MatrixXd::Constant(1, 1, 2.0 * x[0]);
    e.Gmu = VectorXd::Zero(1);
    return e;
  };
  const ContinuationResult r = continue_branch(p, VectorXd::Constant(1, 0.3), 0.0, {});
  EXPECT_EQ(r.status, BranchStatus::StartFailure);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_FALSE(r.points[0].converged());
  EXPECT_FALSE(r.any_converged());
}

}  // namespace
}  // namespace swc::orbits
