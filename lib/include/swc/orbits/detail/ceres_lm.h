// swc/orbits/detail/ceres_lm.h (implementation detail) — the Levenberg–Marquardt set-up that
// every shooting solve shares: the compass solves (shooting.cc, multiple_shooting.cc) and the
// generic return-map solve (orbits/periodic_orbit.h, header-only, hence a public detail header).
//
// The solves run to a residual target rather than to Ceres' relative tolerances: the function and
// gradient tolerances are switched off (1e-30), and StopWhenSmall ends the solve successfully as
// soon as the cost 0.5 |r|^2 is below 0.5 r_stop^2. The callers pass r_stop = 1e-2 residual_tol,
// so a converged solve has a residual well inside its tolerance, which the caller recomputes.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <exception>

#include "swc/orbits/fixed_point_status.h"

namespace swc::orbits::detail {

/// Terminates successfully once |r|_2 <= r_stop, rather than letting the trust region shrink
/// against the rounding floor of the stride map.
class StopWhenSmall : public ceres::IterationCallback {
 public:
  explicit StopWhenSmall(double r_stop) : cost_stop_(0.5 * r_stop * r_stop) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return s.cost <= cost_stop_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  double cost_stop_;
};

/// What a cost functor threw. ceres::Solve is not written for exceptions unwinding through it (a
/// throw from a functor leaves its state and the problem's buffers half-updated), so every
/// functor of the shooting solves evaluates through a guard: an exception is caught and the
/// evaluation reports failure (Ceres rejects the step; every later evaluation fails at once, which
/// ends the solve), and solve_to_residual rethrows the first exception after Solve returns. The
/// solves run on one thread (set_lm_options), so the guard needs no lock.
class EvaluationGuard {
 public:
  /// f() (a bool: the evaluation succeeded), or false after an exception, now or before.
  template <class F>
  bool operator()(F&& f) const noexcept {
    if (error_) return false;
    try {
      return f();
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }
  void rethrow_if_thrown() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  mutable std::exception_ptr error_;
};

/// Trust-region LM, silent, one thread, at most max_iterations, with the tolerances above. The
/// caller chooses the linear solver and adds the StopWhenSmall callback (which must outlive the
/// solve).
inline void set_lm_options(int max_iterations, ceres::Solver::Options& so) {
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-30;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-15;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
}

/// Solves `problem` with the options `so` plus a StopWhenSmall(r_stop) callback, and records in
/// `out` what every shooting summary keeps of it: out.termination (Ceres' name of the termination
/// type), out.message and out.iterations (successful + unsuccessful steps). Returns Ceres' summary.
/// Rethrows what a cost functor threw through `errors` (the guard its functors evaluate through).
template <class Summary>
ceres::Solver::Summary solve_to_residual(ceres::Solver::Options so, ceres::Problem& problem,
                                         double r_stop, Summary& out,
                                         const EvaluationGuard& errors) {
  StopWhenSmall stop(r_stop);
  so.callbacks.push_back(&stop);
  ceres::Solver::Summary cs;
  ceres::Solve(so, &problem, &cs);
  errors.rethrow_if_thrown();
  out.termination = ceres::TerminationTypeToString(cs.termination_type);
  out.message = cs.message;
  out.iterations = cs.num_successful_steps + cs.num_unsuccessful_steps;
  return cs;
}

/// The status of a solve that ended with Ceres termination t at a point whose recomputed
/// residual is `residual` (the map having succeeded there): Converged only for a successful
/// termination with residual <= tol; else NoConvergence (iteration budget), ResidualAboveTol
/// (Ceres stopped at a point that is not a fixed point) or SolverFailure.
inline FixedPointStatus solve_status(ceres::TerminationType t, double residual, double tol) {
  if (t == ceres::NO_CONVERGENCE) return FixedPointStatus::NoConvergence;
  if (t == ceres::FAILURE) return FixedPointStatus::SolverFailure;
  if (!(residual <= tol)) return FixedPointStatus::ResidualAboveTol;
  if (t == ceres::CONVERGENCE || t == ceres::USER_SUCCESS) return FixedPointStatus::Converged;
  return FixedPointStatus::SolverFailure;
}

/// The number of singular values of A above rank_tol max(sigma_1, 1) (JacobiSVD; compiled once,
/// in numerical_rank.cc): the rank the shooting solves report of d(P(x) - x)/dx over their free
/// components.
int numerical_rank(const Eigen::MatrixXd& A, double rank_tol);

}  // namespace swc::orbits::detail
