// swc/orbits/multiple_shooting.h — period-k orbits of a stride map by multiple shooting, solved
// with Ceres' sparse Levenberg–Marquardt (SuiteSparse).
//
// Problem. For the stride map S = F∘pre (orbits/stride_map.h; pre = Mirror R of eq. 9 or Impact
// R1 of eq. 16; canonical state z = (q1, q2, p1, p2)) find k points z_0 .. z_{k-1} with
//   r_i = S(z_i) - z_{(i+1) mod k} = 0,   i = 0 .. k-1,    1 <= k <= 16.
// Each r_i is one Ceres residual block (4 residuals) on the two parameter blocks z_i and
// z_{i+1 mod k}; its Jacobian is [dS/dz(z_i), -I], with dS/dz from one ceres::Jet<double, 4> run of
// stride_map (exact through the integrator and the event time, see stride_map.h). The full
// Jacobian is block-cyclic-bidiagonal (2k nonzero 4x4 blocks out of k^2), which Ceres factors with
// SPARSE_NORMAL_CHOLESKY on SuiteSparse (CHOLMOD). For k = 1 the single block is r_0 = S(z_0) -
// z_0, the residual of solve_fixed_point (orbits/shooting.h) with strides = 1.
//
// Why. Single shooting of S^k differentiates through k strides: its Jacobian dS^k/dz - I carries
// the product of the k stride Jacobians (|multiplier|^k for an unstable orbit) and one bad stride
// anywhere makes the whole residual undefined. Multiple shooting keeps each stride short and the
// Jacobian's entries of size |dS/dz|, so long and unstable orbits converge from guesses that
// single shooting of S^k cannot use.
//
// Rank. The components of z_0 not marked in `free_first`, and of z_1 .. z_{k-1} not marked in
// `free_rest`, are held at their given values (a ceres::SubsetManifold on that block). The
// touchdown guard puts every S(z_i) on q1 + q2 = 2 slope, so at a solution every z_i lies there;
// the residual's (q1 + q2) component is 2 slope - (q1 + q2)(z_{i+1}) and does not make the
// Jacobian singular. What does:
//   * conservative maps (Mirror on level ground): H0 is conserved by every stride and the
//     symmetric fixed points of F∘R form the 2-D surface Fix(F∘R) (orbits/symmetric_surface.h),
//     so at such a point A = dS/dz has the multipliers {1, 1, -1, 0}: 1 twice (the surface), and
//     -1 because R is anti-symplectic (F∘R reverses orientation on the energy level, so its
//     in-level multipliers are l and -1/l). Measured at the Fig. 3 orbit (q1 = 0.5,
//     p2 = -0.047015): all 4 free, k = 1: rank 2; k = 2 (the orbit twice): rank 5 of 8
//     (= rank(A - I) + rank(A + I) = 2 + 3). Fix family parameters of z_0 (e.g. q1, q2, p2 as
//     symmetric_fixed_point does) to make it full rank at k = 1; a symmetric orbit taken an
//     even number of times is further degenerate through the -1 multiplier (the 3 above);
//   * the phase along a period-k orbit is fixed by which point is z_0; the k points are distinct
//     only for a genuine period-k orbit (a repeated period-d orbit, d | k, is also a solution).
// Levenberg–Marquardt tolerates the deficiency; MultipleShootingSummary::jacobian_rank is the
// numerical rank of the 4k x (free) Jacobian at the final iterate (SVD, rank_tol relative to the
// largest singular value, at least 1).
//
// Multipliers. The monodromy of the period-k orbit at z_0 is the cyclic product
//   Phi = A_{k-1} ... A_1 A_0,   A_i = dS/dz(z_i)   (4x4, canonical coordinates),
// the Jacobian of S^k at z_0. `jacobians` returns the A_i at the final iterate so that a
// periodic Schur routine (or stride_jacobian_product below, for short well-conditioned products)
// gives the multipliers. One multiplier is 0: S maps onto the 3-D touchdown surface.
//
// Summary. converged iff Ceres ended with CONVERGENCE or the residual-stop callback, every
// stride is admissible at the final iterate and residual = max_i |r_i|_2 <= residual_tol
// (recomputed in double after the solve). Otherwise `status` says why: NoConvergence (the
// iteration budget), ResidualAboveTol, SolverFailure, MapFailureAtStart (a stride fails at the
// initial guess: nothing is solved), MapFailureAtSolution, the failing stride's StrideStatus in
// `stride_status`; status_text() prints them as "no_convergence", ...,
// "stride_<status>_at_start", "stride_<status>_at_solution".
//
// Linear solver. linear_solver = Sparse asks for SPARSE_NORMAL_CHOLESKY on SUITE_SPARSE; if this
// Ceres was built without SuiteSparse (ceres::IsSparseLinearAlgebraLibraryTypeAvailable) the
// solve falls back to DENSE_QR and `note` says so; `linear_solver` and `suite_sparse` in the
// Summary say what was used. linear_solver = Dense always uses DENSE_QR.
//
//   MultipleShootingOptions o;                          // S = F∘R1 (passive gait), all free
//   o.k = 2;
//   std::vector<State4<double>> guess = stride_orbit_points(P, z_start, o.reset, o.stride, 2);
//   MultipleShootingSummary s = solve_periodic_orbit(P, guess, o);
//   if (s.converged) use(s.z, s.period, s.jacobians);   // s.z[i]: touchdown i, s.periods[i]
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "swc/models/compass.h"
#include "swc/orbits/fixed_point_status.h"
#include "swc/orbits/stride_map.h"

namespace swc::orbits {

enum class MultipleShootingLinearSolver {
  Sparse,  ///< SPARSE_NORMAL_CHOLESKY with SuiteSparse (DENSE_QR fallback, noted in the Summary)
  Dense,   ///< DENSE_QR
};
/// "sparse", "dense".
const char* to_string(MultipleShootingLinearSolver s);

/// The largest k accepted (the orbit periods of interest; the cost is linear in k).
inline constexpr int kMaxMultipleShootingStrides = 16;

struct MultipleShootingOptions {
  int k = 1;                                ///< period in strides, 1 <= k <= 16
  StrideReset reset = StrideReset::Impact;  ///< pre of S = F∘pre (Impact: F∘R1, Mirror: F∘R)
  std::array<bool, 4> free_first{true, true, true, true};  ///< unknown components of z_0
  std::array<bool, 4> free_rest{true, true, true, true};   ///< of z_1 .. z_{k-1} (k >= 2)
  MultipleShootingLinearSolver linear_solver = MultipleShootingLinearSolver::Sparse;
  int max_iterations = 50;      ///< Ceres iterations, >= 1
  double residual_tol = 1e-10;  ///< converged when max_i |r_i|_2 <= this, > 0
  double rank_tol = 1e-8;       ///< singular values below rank_tol * max(s_max, 1) are zero
  MapOptions stride;         ///< the integrator of the stride map
  /// Empty when valid, else what is wrong (names the option, the value and the expectation).
  std::string invalid_reason() const;
  /// Throws swc::InvalidArgument("MultipleShootingOptions: " + invalid_reason()).
  void validate() const;
};

struct MultipleShootingSummary {
  bool converged = false;
  FixedPointStatus status = FixedPointStatus::NoConvergence;  ///< Converged or why not
  StrideStatus stride_status = StrideStatus::Ok;  ///< MapFailureAt*: how the failing stride ended
  std::string termination;        ///< Ceres' termination type ("CONVERGENCE", "NOT_STARTED", ...)
  std::string message;            ///< Ceres' message, or the stride failure
  std::string note;               ///< e.g. the DENSE_QR fallback when SuiteSparse is missing
  std::vector<State4<double>> z;  ///< the k points z_0 .. z_{k-1} (final iterate, canonical)
  std::vector<double> periods;    ///< flow time of stride i from z_i [s] (0 if it fails)
  double period = 0.0;            ///< sum of periods [s]
  std::vector<double> residuals;  ///< |r_i|_2 (inf where stride i fails)
  double residual = 0.0;          ///< max_i |r_i|_2
  int iterations = 0;             ///< Ceres iterations (successful + unsuccessful)
  int unknowns = 0;               ///< number of free scalar components
  int jacobian_rank = -1;         ///< numerical rank of the 4k x unknowns Jacobian; -1 unknown
  double condition = 0.0;         ///< s_max / s_min over the nonzero singular values (rank part)
  std::string linear_solver;      ///< Ceres' linear solver used ("SPARSE_NORMAL_CHOLESKY", ...)
  bool suite_sparse = false;      ///< the sparse Cholesky was SuiteSparse's
  double solve_seconds = 0.0;     ///< Ceres' total wall time (informative, never tested)
  double linear_solver_seconds = 0.0;      ///< of which in the linear solver
  std::vector<Eigen::Matrix4d> jacobians;  ///< A_i = dS/dz(z_i); empty if a stride fails
  /// The status cell: "stride_<stride status>_at_start" / "_at_solution" for a failing stride,
  /// else to_string(status) ("converged", "no_convergence", ...).
  std::string status_text() const;
};

/// The points z, S(z), ..., S^{k-1}(z) of the orbit through z (a guess for solve_periodic_orbit
/// from a single-shooting or simulated touchdown state). A failing stride is reported through
/// `status` (Ok when all k - 1 strides succeed; the points up to the failure are returned).
/// @throws swc::InvalidArgument for invalid options or k outside 1 .. 16.
std::vector<State4<double>> stride_orbit_points(const CompassParams& P, const State4<double>& z,
                                                StrideReset pre, const MapOptions& opt, int k,
                                                StrideStatus* status = nullptr);

/// Solves r_i = S(z_i) - z_{i+1 mod k} = 0 from the guesses z0[0 .. k-1] (see the top).
/// @throws swc::InvalidArgument for invalid options or model, z0.size() != opt.k, or a
///         non-finite guess component.
MultipleShootingSummary solve_periodic_orbit(const CompassParams& P,
                                             const std::vector<State4<double>>& z0,
                                             const MultipleShootingOptions& opt);

/// A_{k-1} ... A_0 computed directly (the Jacobian of S^k at z_0). Fine for short or
/// well-conditioned products; use a periodic Schur decomposition for long unstable ones.
/// @throws swc::InvalidArgument when `factors` is empty.
Eigen::Matrix4d stride_jacobian_product(const std::vector<Eigen::Matrix4d>& factors);

}  // namespace swc::orbits
