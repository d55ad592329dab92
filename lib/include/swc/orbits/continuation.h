// swc/orbits/continuation.h — pseudo-arclength continuation of solution branches of
// G(x, mu) = 0, x in R^n, mu in R, with detection and location of folds, branch points, period
// doublings and Neimark–Sacker points, and branch switching.
//
// Problem. A ContinuationProblem supplies, at (x, mu), the residual G (n), its Jacobians G_x
// (n x n) and G_mu (n), and, for fixed points of a return map S, the map's Jacobian DS (m x m) on
// its section, whose eigenvalues are the Floquet multipliers. For a fixed-point problem in
// "fixed point form" x is the section state and G = S(x; mu) - x, so G_x = DS - I; other problems
// (families of a conservative map with a constraint, orbits/symmetric_family.h) carry DS for the
// multipliers only. The corrector does not care how G is computed: single shooting of P^k
// or multiple shooting plug in as different eval functions.
//
// Predictor-corrector. y = (x, mu). At a converged point y_a with unit tangent t_a (the null
// vector of [G_x G_mu], oriented by the previous tangent), the predictor is y_a + ds t_a and the
// corrector is Newton's method on the bordered system
//   G(x, mu) = 0,   t_a . (y - y_a) = ds,      Jacobian [G_x G_mu; t_a^T],
// converged when |G|_2 <= residual_tol and the last Newton step is <= step_tol (inf-norm).
// Step control: a failed corrector (no convergence in max_newton iterations, a diverging
// residual, an evaluation failure such as a stride that falls) or a turn of the tangent by more
// than max_turn_deg halves ds; ds < ds_min ends the branch with status "corrector_failure" (the
// failed attempt is recorded as the last point with its status). A corrector that converged in
// <= easy_iterations iterations multiplies ds by grow (up to ds_max). The branch ends when mu
// leaves [mu_min, mu_max] (status "reached_bound", the last point corrected onto the bound) or
// after max_points points ("max_points").
//
// Test functions, evaluated at every converged point (y, t, multipliers lambda_i of DS with the
// problem's structural ("trivial") multipliers removed, each trivial value taking the nearest
// eigenvalue):
//   fold (limit point):   psi_LP = t_mu, the parameter component of the tangent
//   branch point:         psi_BP = det [G_x G_mu; t^T]
//   period doubling:      psi_PD = prod_i (1 + lambda_i)          (= det(I + DS) without trivial)
//   Neimark–Sacker:       psi_NS = prod_{i<j} (lambda_i lambda_j - 1)
//                         (the bialternate-product determinant det(DS (.) DS - I (.) I))
// A sign change between consecutive points is located by the Illinois false position on the
// arclength sigma from the first point (every trial point is a bordered corrector solve with
// t_a . (y - y_a) = sigma), until the parameter values at the two ends of the bracket differ by
// <= location_tol (or the bracket in sigma is below 1e-14). `accuracy` is that final
// difference. A BP sign change wins over an LP change in the same interval (at a transcritical
// or pitchfork point psi_LP may change sign too). A located NS zero is kept only if a complex
// pair has modulus within multiplier_tol of 1 (a real pair with lambda_i lambda_j = 1 is a
// neutral saddle, counted in neutral_saddles but not reported as a bifurcation). A located PD
// zero is kept only if a real multiplier is within multiplier_tol of -1.
// Symmetry (problems with a reversor matrix Rx acting on x, Rx^2 = I): the null vector phi of
// G_x at a BP (or the critical eigenvector at a PD) is classified as "symmetric" (|Rx phi - phi|
// small), "antisymmetric" (Rx phi = -phi: the bifurcating branch breaks the symmetry) or "mixed".
//
// Branch switching. At a period doubling of a fixed-point-form problem of period k: the start of
// the period-2k branch is x_pd + a v (v the real eigenvector of DS for -1, a = switch_amplitude)
// corrected on S^2 with (v, 0) . (y - y_pd) = a; the new branch is then continued along the
// null vector of [G_x G_mu] of S^2 oriented away from the period-k branch. At a branch point:
// along phi2, the unit vector of the 2-D null space of [G_x G_mu] orthogonal to the branch's
// tangent.
//
//   ContinuationOptions o;  o.mu_min = 0.0;  o.mu_max = 1.0;
//   ContinuationResult r = continue_branch(problem, x0, mu0, o);
//   for (const auto& p : r.points) use(p.mu, p.x, p.multipliers, p.stability);
//   for (const auto& s : r.special) use(s.type, s.point.mu, s.accuracy);
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace swc::orbits {

/// The stability of a point from its nontrivial multipliers (stability_of).
enum class Stability { Stable, Unstable, Neutral, NotAvailable };
/// "stable", "unstable", "neutral", "n/a" (no multipliers, or a failed point).
const char* to_string(Stability s);

/// What a branch point is: the ends and the interior of a branch, or a located special point.
enum class PointType { Start, Regular, End, Fold, BranchPoint, PeriodDoubling, NeimarkSacker };
/// "start", "regular", "end", "fold", "branch_point", "period_doubling", "neimark_sacker".
const char* to_string(PointType t);

/// The symmetry of a null vector phi under the reversor Rx (see the top of this header).
enum class Symmetry { Symmetric, Antisymmetric, Mixed, NotAvailable };
/// "symmetric", "antisymmetric", "mixed", "n/a" (no reversor, or no null vector).
const char* to_string(Symmetry s);

/// How one corrector (a Newton solve for a branch point or a switch) ended.
enum class CorrectorStatus {
  Converged,
  NoConvergence,       ///< max_newton iterations used up
  Diverged,            ///< |G| grew by more than 100 in one iteration
  SingularJacobian,    ///< the Newton step is not finite
  EvalFailure,         ///< problem.eval failed (the point's `failure` says why)
  TangentTurned,       ///< the tangent turned by more than max_turn_deg
  NoTangent,           ///< no null vector of [G_x G_mu] at the converged point
  NotAPeriodDoubling,  ///< switch_at_period_doubling: the special point is not a usable PD
  StartFailure,        ///< set by callers: no start to correct (the point's `failure` says why)
};
/// "converged", "no_convergence", "diverged", "singular_jacobian", "eval_failure",
/// "tangent_turned", "no_tangent", "not_a_period_doubling", "start_failure".
const char* to_string(CorrectorStatus s);
/// The status cell of a corrector: to_string(s), except "eval_failure: <failure>" for EvalFailure
/// and the failure itself for StartFailure (when it is not empty).
std::string status_text(CorrectorStatus s, const std::string& failure);

/// Why a branch ended.
enum class BranchStatus {
  ReachedBound,      ///< mu left [mu_min, mu_max]; the last point is on the bound
  MaxPoints,         ///< max_points points
  CorrectorFailure,  ///< ds < ds_min; the failed attempt is the last point
  StartFailure,      ///< the start did not converge
  SwitchFailure,     ///< set by callers: the switch onto this branch failed (nothing continued)
};
/// "reached_bound", "max_points", "corrector_failure", "start_failure", "switch_failure".
const char* to_string(BranchStatus s);

/// What a problem returns at one (x, mu).
struct ContinuationEval {
  Eigen::VectorXd G;      ///< residual, n
  Eigen::MatrixXd Gx;     ///< dG/dx, n x n
  Eigen::VectorXd Gmu;    ///< dG/dmu, n
  Eigen::MatrixXd DS;     ///< Jacobian of the return map on its section (m x m); empty: none
  Eigen::VectorXd state;  ///< the point in section coordinates, for output; empty: x
  double period = std::numeric_limits<double>::quiet_NaN();  ///< flow time [s], NaN: n/a
  /// |S(z) - z|_2 of the underlying map when G is not S - x (NaN: use |G|_2)
  double map_residual = std::numeric_limits<double>::quiet_NaN();
  std::string failure;  ///< non-empty when the evaluation failed (no comma; a CSV cell)
  bool ok() const { return failure.empty(); }
};

struct ContinuationProblem {
  int n = 0;                             ///< number of unknowns x
  std::string param_name = "mu";         ///< the continuation parameter
  std::vector<std::string> state_names;  ///< names of the section coordinates (output)
  std::function<ContinuationEval(const Eigen::VectorXd& x, double mu)> eval;
  /// Structural multipliers (e.g. 1 for a conserved energy) removed before the PD/NS tests and
  /// the stability classification.
  std::vector<double> trivial_multipliers;
  bool fixed_point_form = false;  ///< x is the section state and G = S(x) - x
  int period = 1;                 ///< k of S = (F∘pre)^k, for output
  Eigen::MatrixXd reversor;       ///< Rx on x (n x n), empty: no symmetry classification
};

struct ContinuationOptions {
  double mu_min = -std::numeric_limits<double>::infinity();  ///< the branch ends below this
  double mu_max = std::numeric_limits<double>::infinity();   ///< ... or above this
  int direction = +1;                ///< +1: start towards increasing mu, -1: decreasing
  double ds_initial = 1e-2;          ///< first step (arclength in (x, mu)), > 0
  double ds_min = 1e-8;              ///< smallest step before giving up, 0 < ds_min <= ds_initial
  double ds_max = 0.1;               ///< largest step, >= ds_initial
  double grow = 1.5;                 ///< step growth after an easy corrector, >= 1
  int easy_iterations = 3;           ///< "easy": converged in at most this many Newton iterations
  int max_points = 400;              ///< points on the branch (including the start), >= 2
  int max_newton = 10;               ///< Newton iterations per corrector, >= 1
  double residual_tol = 1e-10;       ///< |G|_2 at convergence, > 0
  double step_tol = 1e-9;            ///< last Newton step (inf-norm) at convergence, > 0
  double max_turn_deg = 30.0;        ///< largest angle between consecutive tangents [deg]
  bool detect = true;                ///< evaluate test functions, locate special points
  double location_tol = 1e-10;       ///< parameter bracket at which a location stops, > 0
  int max_location_iterations = 80;  ///< corrector solves per location
  double multiplier_tol = 1e-6;      ///< |lambda| within 1 +- this is "neutral"; PD/NS acceptance
  double switch_amplitude = 1e-3;    ///< a of the branch-switching start
  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument
};

/// One point of a branch (or the failed attempt that ended it).
struct BranchPoint {
  Eigen::VectorXd x;      ///< unknowns
  double mu = 0.0;        ///< parameter
  Eigen::VectorXd state;  ///< section coordinates (= x for fixed-point form)
  double period = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd tangent;                        ///< unit tangent (x, mu), n + 1
  std::vector<std::complex<double>> multipliers;  ///< all eigenvalues of DS, |lambda| descending
  Stability stability = Stability::NotAvailable;
  PointType type = PointType::Regular;  ///< Start, Regular, End, or a special point's type
  CorrectorStatus status = CorrectorStatus::Converged;  ///< Converged or why the attempt failed
  std::string failure;    ///< EvalFailure: the evaluation's failure; StartFailure: why (else empty)
  double residual = 0.0;  ///< |G|_2
  double map_residual = 0.0;  ///< |S(z) - z|_2 (= residual for fixed-point form)
  int iterations = 0;         ///< Newton iterations of its corrector
  double arclength = 0.0;     ///< accumulated arclength from the start
  double psi_lp = 0.0, psi_bp = 0.0, psi_pd = 0.0, psi_ns = 0.0;  ///< test functions
  bool converged() const { return status == CorrectorStatus::Converged; }
  /// The status cell: status_text(status, failure), e.g. "converged", "eval_failure: stride_fell".
  std::string status_text() const { return orbits::status_text(status, failure); }
};

/// A located special point.
struct SpecialPoint {
  PointType type = PointType::Fold;  ///< Fold, BranchPoint, PeriodDoubling or NeimarkSacker
  BranchPoint point;                 ///< the located point (converged)
  std::vector<std::complex<double>> crossing;  ///< the multiplier(s) that crossed
  Symmetry symmetry = Symmetry::NotAvailable;  ///< of null_vector (BP, PD)
  double accuracy = 0.0;                       ///< final parameter bracket [units of mu]
  int iterations = 0;                          ///< corrector solves used by the location
  bool located = false;                        ///< the bracket reached location_tol
  Eigen::VectorXd null_vector;  ///< phi (x part): BP null vector of G_x, PD eigenvector of DS
  int index = -1;               ///< the branch point after which it lies
};

struct ContinuationResult {
  std::vector<BranchPoint> points;
  std::vector<SpecialPoint> special;
  BranchStatus status = BranchStatus::MaxPoints;
  std::string message;
  int corrector_failures = 0;  ///< failed correctors (each halved the step)
  int evaluations = 0;         ///< calls of problem.eval
  int neutral_saddles = 0;     ///< psi_NS zeros at a real pair (not reported as NS)
  int rejected_special = 0;    ///< located PD/NS zeros without the multiplier condition
  double seconds = 0.0;
  bool any_converged() const;
};

/// Multipliers of DS sorted by modulus (descending), with the non-trivial subset.
std::vector<std::complex<double>> sorted_multipliers(const Eigen::MatrixXd& DS);
/// The eigenvalues left after removing, for each trivial value, the nearest remaining one.
std::vector<std::complex<double>> nontrivial_multipliers(
    const std::vector<std::complex<double>>& all, const std::vector<double>& trivial);
/// Stable (all |lambda| < 1 - tol), Unstable (some > 1 + tol), else Neutral (also when empty).
Stability stability_of(const std::vector<std::complex<double>>& nontrivial, double tol);

/// Newton at fixed mu from x0 (G_x must be regular there). The result carries the multipliers,
/// a unit tangent oriented so that its mu component has the sign of `direction` (or is >= 0 for
/// direction 0), and status Converged or why not.
BranchPoint correct_at_fixed_parameter(const ContinuationProblem& p, const Eigen::VectorXd& x0,
                                       double mu, const ContinuationOptions& opt, int direction);

/// Continues from (x0, mu0): corrected first at fixed mu0 (see correct_at_fixed_parameter), then
/// along the branch; `tangent0` (n + 1, optional) overrides the initial direction.
/// @throws swc::InvalidArgument for invalid options or a problem whose sizes do not match.
ContinuationResult continue_branch(const ContinuationProblem& p, const Eigen::VectorXd& x0,
                                   double mu0, const ContinuationOptions& opt,
                                   const Eigen::VectorXd* tangent0 = nullptr);

/// Continues from a point already on the branch with a given unit tangent (no fixed-mu solve).
ContinuationResult continue_from_point(const ContinuationProblem& p, const BranchPoint& start,
                                       const Eigen::VectorXd& tangent,
                                       const ContinuationOptions& opt);

struct SwitchResult {
  bool ok = false;
  CorrectorStatus status = CorrectorStatus::Converged;  ///< Converged or why not
  std::string failure;  ///< EvalFailure: the evaluation's failure (else empty)
  std::string status_text() const { return orbits::status_text(status, failure); }
  BranchPoint start;        ///< the first point of the new branch
  Eigen::VectorXd tangent;  ///< its tangent, oriented away from the old branch
  double distance = 0.0;    ///< |x_start - x_special|
};

/// Start of the period-2k branch at a period doubling `pd` of the fixed-point-form problem whose
/// k-fold map the doubled problem `doubled` composes twice (same x coordinates).
SwitchResult switch_at_period_doubling(const ContinuationProblem& doubled, const SpecialPoint& pd,
                                       const ContinuationOptions& opt);

/// Start of the second branch through a branch point `bp` of problem p.
SwitchResult switch_at_branch_point(const ContinuationProblem& p, const SpecialPoint& bp,
                                    const ContinuationOptions& opt);

}  // namespace swc::orbits
