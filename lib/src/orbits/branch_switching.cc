#include "swc/orbits/branch_switching.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::orbits {

const char* to_string(BranchOrigin o) {
  switch (o) {
    case BranchOrigin::Start: return "start";
    case BranchOrigin::PeriodDoubling: return "period_doubling";
    case BranchOrigin::BranchPoint: return "branch_point";
  }
  return "unknown";
}

const char* to_string(SwitchOutcome o) {
  switch (o) {
    case SwitchOutcome::NotSwitched: return "not_switched";
    case SwitchOutcome::Continued: return "continued";
    case SwitchOutcome::Failed: return "failed";
    case SwitchOutcome::Collapsed: return "collapsed";
  }
  return "unknown";
}

std::string BranchSwitchingOptions::invalid_reason() const {
  const std::string why = continuation.invalid_reason();
  if (!why.empty()) return why;
  if (max_branches < 1)
    return "max_branches = " + std::to_string(max_branches) +
           " is invalid: expected max_branches >= 1 (the main branch included)";
  if (max_period < 1)
    return "max_period = " + std::to_string(max_period) + " is invalid: expected max_period >= 1";
  if (!(collapse_factor >= 1.0) || !std::isfinite(collapse_factor))
    return "collapse_factor = " + format_double(collapse_factor) +
           " is invalid: expected collapse_factor >= 1";
  return {};
}

void BranchSwitchingOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument(why);
}

const SpecialPoint& BranchSwitchingResult::origin_point(const ContinuedBranch& b) const {
  if (branches.empty() || b.special_index < 0 ||
      b.special_index >= static_cast<int>(branches[0].result.special.size()))
    throw InvalidArgument("origin_point: branch " + std::to_string(b.id) +
                          " has special_index = " + std::to_string(b.special_index) +
                          ": expected a switched branch (a special point of the main branch)");
  return branches[0].result.special[static_cast<std::size_t>(b.special_index)];
}

bool BranchSwitchingResult::any_converged() const {
  return std::any_of(branches.begin(), branches.end(),
                     [](const ContinuedBranch& b) { return b.result.any_converged(); });
}

namespace {

/// The branch switched onto at the main branch's special point i, or false when sp is a point
/// that no branch grows from (a fold, a Neimark–Sacker point, a PD that cannot be doubled).
bool switch_at(const ContinuedBranch& main, int i, const BranchSwitchingOptions& o,
               const ProblemOfPeriod& with_period, ContinuedBranch* b) {
  const SpecialPoint& sp = main.result.special[static_cast<std::size_t>(i)];
  const ContinuationProblem& p = main.problem;
  b->special_index = i;
  if (sp.type == PointType::PeriodDoubling && p.fixed_point_form && with_period &&
      2 * p.period <= o.max_period) {
    b->origin = BranchOrigin::PeriodDoubling;
    b->problem = with_period(2 * p.period);
    b->switch_result = switch_at_period_doubling(b->problem, sp, o.continuation);
  } else if (sp.type == PointType::BranchPoint) {
    b->origin = BranchOrigin::BranchPoint;
    b->problem = p;
    b->switch_result = switch_at_branch_point(b->problem, sp, o.continuation);
  } else {
    return false;
  }
  const SwitchResult& sw = b->switch_result;
  b->outcome = sw.ok ? SwitchOutcome::Continued : SwitchOutcome::Failed;
  if (sw.ok && b->origin == BranchOrigin::PeriodDoubling) {
    // Not a doubled period-k orbit: |S^k(x) - x| must be well above the tolerance.
    const ContinuationEval e1 = p.eval(sw.start.x, sw.start.mu);
    b->period_k_residual = e1.G.norm();
    b->period_k_failure = e1.failure;
    if (!(e1.ok() && b->period_k_residual > o.collapse_factor * o.continuation.residual_tol))
      b->outcome = SwitchOutcome::Collapsed;
  }
  if (b->outcome == SwitchOutcome::Continued) {
    b->result = continue_from_point(b->problem, sw.start, sw.tangent, o.continuation);
    return true;
  }
  b->result.status = BranchStatus::SwitchFailure;
  b->result.message =
      b->outcome == SwitchOutcome::Collapsed
          ? fmt::format(
                "the switch at the {} at {} = {:.17g} converged onto the period-{} orbit "
                "(|S^k(x) - x| = {:.3e}): not continued",
                to_string(sp.type), p.param_name, sp.point.mu, p.period, b->period_k_residual)
          : fmt::format("the switch at the {} at {} = {:.17g} failed: {}", to_string(sp.type),
                        p.param_name, sp.point.mu, sw.status_text());
  return true;
}

}  // namespace

BranchSwitchingResult continue_with_switching(const ContinuationProblem& problem,
                                              const Eigen::VectorXd& x0, double mu0,
                                              const BranchSwitchingOptions& options,
                                              const ProblemOfPeriod& with_period) {
  options.validate();
  BranchSwitchingResult r;
  ContinuedBranch main;
  main.problem = problem;
  main.result = continue_branch(main.problem, x0, mu0, options.continuation);
  r.branches.push_back(std::move(main));
  if (!options.switch_branches) return r;
  const int n_special = static_cast<int>(r.branches[0].result.special.size());
  for (int i = 0; i < n_special && static_cast<int>(r.branches.size()) < options.max_branches;
       ++i) {
    ContinuedBranch b;
    b.id = static_cast<int>(r.branches.size());
    if (switch_at(r.branches[0], i, options, with_period, &b)) r.branches.push_back(std::move(b));
  }
  return r;
}

}  // namespace swc::orbits
