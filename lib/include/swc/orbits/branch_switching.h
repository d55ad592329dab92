// swc/orbits/branch_switching.h — a branch of G(x, mu) = 0 together with the branches that grow
// out of its bifurcations: the main branch continued from a start (orbits/continuation.h), then
// the period-2k branch at each of its period doublings and the second branch through each of its
// branch points.
//
// Algorithm (continue_with_switching):
//   1. The main branch: continue_branch(problem, x0, mu0, options.continuation).
//   2. With options.switch_branches, for each special point sp of the main branch, in the order
//      of the branch, while fewer than options.max_branches branches exist:
//        PeriodDoubling, when the problem is in fixed-point form (x the section state, G = S - x
//          with S = (F∘pre)^k, k = problem.period), 2k <= options.max_period and with_period is
//          given: doubled = with_period(2k), the same map composed 2k times in the same x
//          coordinates; the start is switch_at_period_doubling(doubled, sp). A start that
//          converged must not be the period-k orbit again: |S^k(x) - x|_2 = |G(x, mu)|_2 of
//          `problem` at the start must exceed options.collapse_factor * residual_tol, else the
//          branch is not continued (SwitchOutcome::Collapsed).
//        BranchPoint: the start is switch_at_branch_point(problem, sp).
//        any other (a fold, a Neimark–Sacker point, a period doubling that cannot be doubled):
//          no branch.
//      A start that converged is continued by continue_from_point along the switch's tangent;
//      a switch that failed or collapsed gives a branch with no points and status
//      BranchStatus::SwitchFailure (its result.message says why).
//   Switching is one level deep: the special points of a switched branch are located and
//   reported, not switched at (continue_with_switching again from a switched branch's start
//   goes further).
//
// The defaults are those of `swc continue` (without --switch: the main branch only).
//
//   BranchSwitchingOptions o;  o.continuation.mu_min = 0.05;  o.continuation.mu_max = 0.09;
//   o.switch_branches = true;
//   const auto r = continue_with_switching(problem, x0, 0.05, o,
//                                          [&](int k) { return problem_of_period(k); });
//   for (const auto& b : r.branches)
//     if (b.origin == BranchOrigin::PeriodDoubling) use(r.origin_point(b).point.mu, b.result);
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "swc/orbits/continuation.h"

namespace swc::orbits {

/// How a branch was reached.
enum class BranchOrigin {
  Start,           ///< the main branch, continued from the start
  PeriodDoubling,  ///< switched onto at a period doubling of the main branch (period 2k)
  BranchPoint,     ///< switched onto at a branch point of the main branch
};
/// "start", "period_doubling", "branch_point".
const char* to_string(BranchOrigin o);

/// What became of a switch.
enum class SwitchOutcome {
  NotSwitched,  ///< the main branch (no switch)
  Continued,    ///< the switch converged and the branch was continued from its start
  Failed,       ///< the switch did not converge (switch.status says why); no points
  Collapsed,    ///< a period-doubling switch converged onto the period-k orbit; not continued
};
/// "not_switched", "continued", "failed", "collapsed".
const char* to_string(SwitchOutcome o);

struct BranchSwitchingOptions {
  ContinuationOptions continuation;  ///< every branch's continuation and every switch's corrector
  bool switch_branches = false;      ///< false: the main branch only (`swc continue --switch`)
  int max_branches = 9;              ///< branches in all, the main one included, >= 1
  int max_period = 16;  ///< a period doubling of period k is switched at only when 2k <= this
  /// A period-doubling start with |S^k(x) - x|_2 <= collapse_factor * continuation.residual_tol
  /// is the period-k orbit again (Collapsed), >= 1.
  double collapse_factor = 100.0;
  std::string invalid_reason() const;  ///< empty when valid (the continuation options included)
  void validate() const;               ///< throws swc::InvalidArgument
};

/// One branch of a continue_with_switching run.
struct ContinuedBranch {
  int id = 0;  ///< its index in BranchSwitchingResult::branches (0: the main branch)
  BranchOrigin origin = BranchOrigin::Start;
  SwitchOutcome outcome = SwitchOutcome::NotSwitched;
  int special_index = -1;  ///< the main branch's special point it grew from (-1: the main branch)
  SwitchResult switch_result;  ///< the switch (its status, start and tangent); unset for the main
  /// PeriodDoubling switches that converged: |G|_2 of the period-k problem at the start (the
  /// |S^k(x) - x|_2 the collapse test reads), and its evaluation's failure (empty: it succeeded).
  double period_k_residual = std::numeric_limits<double>::quiet_NaN();
  std::string period_k_failure;
  ContinuationProblem problem;  ///< the problem continued (the doubled one after a PD)
  ContinuationResult result;    ///< its points and special points (none when not continued)
};

struct BranchSwitchingResult {
  std::vector<ContinuedBranch> branches;  ///< [0] the main branch, then the switched ones
  /// The main branch's special point that b grew from (b must not be the main branch).
  const SpecialPoint& origin_point(const ContinuedBranch& b) const;
  bool any_converged() const;  ///< some branch has a converged point
};

/// The problem of the same map composed `period` times, in the same x coordinates (see the top
/// of this header); empty: no switching at period doublings.
using ProblemOfPeriod = std::function<ContinuationProblem(int period)>;

/// The main branch from (x0, mu0) and, with options.switch_branches, the branches switched onto
/// at its period doublings and branch points (see the top of this header).
/// @throws swc::InvalidArgument for invalid options, or a problem or start whose sizes do not
///         match (from continue_branch).
BranchSwitchingResult continue_with_switching(const ContinuationProblem& problem,
                                              const Eigen::VectorXd& x0, double mu0,
                                              const BranchSwitchingOptions& options,
                                              const ProblemOfPeriod& with_period = {});

}  // namespace swc::orbits
