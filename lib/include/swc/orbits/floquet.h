// swc/orbits/floquet.h — Floquet multipliers, exponents, eigenvectors, an accuracy certificate and
// a stability class for periodic orbits of the compass biped (passive stride maps and closed-loop
// CompassSystem orbits).
//
// What is computed. For a period-k orbit through z (canonical (q1, q2, p1, p2), on the touchdown
// guard, BEFORE the reset `pre` is applied: the same z that stride_map(P, z, pre, opt, k) takes),
// the multipliers are the eigenvalues of the Jacobian J of the stride map S = (F∘pre)^k on its
// section (orbits/stride_map.h), sorted by decreasing modulus (ties: larger real part, then larger
// imaginary part first). S maps into the guard surface q1 + q2 = 2 slope, so J always has the
// trivial multiplier 0, whose left eigenvector is grad g = (1, 1, 0, 0); it is kept in the list
// (the last one, normally) and marked by FloquetResult::trivial_index. The remaining three are the
// multipliers of the Poincaré map on the 3-D section.
//
// Three routes (FloquetOptions::method), for cross-checking:
//   Saltation          (default) variational equations + saltation matrices along the orbit
//                      (orbits/monodromy.h), on the velocity form, converted to canonical
//                      coordinates with the Jacobian C = d(to_canonical)/dx at z; the eigenvalues
//                      of the product of the per-segment factors by periodic QR
//                      (orbits/periodic_schur.h), without forming the product. Also gives the
//                      full-state monodromy and its trivial multiplier 1 (flow direction).
//   Jet                J = d S / dz from stride_map<ceres::Jet<double, 4>> (the derivative of the
//                      computed map through the integrator and the event time); eigenvalues by
//                      Eigen on the formed 4x4 matrix.
//   CentralDifference  J from fourth-order central differences of stride_map<double>,
//                      (8 (S(z+h) - S(z-h)) - (S(z+2h) - S(z-2h))) / 12h, step
//                      h_j = fd_step max(1, |z_j|); eigenvalues by Eigen.
//
// Exponents: log(lambda) / T with the principal complex log (T = the sum of the k flow times);
// -inf real part for lambda = 0.
//
// Certificate (FloquetResult):
//   section_trivial  |lambda_0|, the trivial multiplier of J (every route);
//   full_trivial     min_i |lambda_i(M) - 1| over the full-state monodromy's multipliers (its
//                    flow multiplier; Saltation only, else -1). On a family of periodic orbits
//                    whose period varies along the family (every conservative case here) the
//                    eigenvalue 1 of the full-state monodromy is defective (a Jordan block: M v = v
//                    + c f), so it is computed only to about sqrt(eps |M|) ~ 1e-8; the section map
//                    has no such block.
//   energy_trivial   conservative orbits: |lambda_E - 1|, lambda_E the multiplier carrying the
//                    largest part of dH0 in the left eigenbasis (|dH0 . v_i| |u_i|; H0 is conserved
//                    by the flow and by the mirror on level ground, so dH0 lies in the left
//                    eigenspace of 1), else -1;
//   pair_defect      conservative orbits: the nontrivial multipliers other than lambda_E come
//                    in a pair (lambda_a, lambda_b). For the mirror reset R (anti-symplectic:
//                    R^T J R = -J) the return map restricted to an energy level and the section is
//                    anti-area-preserving, so lambda_a lambda_b = -1; pair_defect is
//                    |lambda_a lambda_b + 1|. (A symplectic reset would give +1.) -1 when not
//                    conservative.
//   certificate      max(section_trivial, energy_trivial, pair_defect) over those that apply.
//   det_full         det of the full-state monodromy (Saltation only; NaN otherwise).
//
// Classification (classify): with unit_tol,
//   conservative:  Elliptic    all nontrivial on the unit circle (| |lambda| - 1 | <= unit_tol)
//                              and none within unit_tol of +-1;
//                  Parabolic   all on the unit circle and at least one within unit_tol of +-1;
//                  Hyperbolic  one off the circle by more than unit_tol;
//                  Undetermined  never for conservative (every case falls into one of the three).
//   dissipative:   Stable      max |lambda| < 1 - unit_tol;
//                  Unstable    max |lambda| > 1 + unit_tol;
//                  Undetermined  otherwise (within the tolerance of the unit circle).
// stride_floquet and system_floquet classify the nontrivial multipliers: for dissipative orbits
// the three besides the section's trivial 0; for conservative ones the pair (lambda_a, lambda_b)
// left after removing the trivial 0 and lambda_E.
//
// Measured (tests/orbits/floquet_test.cc): every symmetric orbit of the passive compass tested
// (Fig. 3 parameters, mirror reset, level ground) has section multipliers {-1, 1, 1, 0}: lambda_E
// = 1, and the pair (1, -1), 1 along the 1-D curve of fixed points in each energy level
// (Fix(F∘R) is a 2-D surface) and -1 its anti-symplectic partner: Parabolic, on S^1 (claim (1)
// of the paper). The full-state monodromy has {1, 1, 1, -1} with det = -1 and a Jordan block at
// 1 (the period varies along the family), so full_trivial for these orbits is the distance of
// the nearest computed eigenvalue to 1.
//
// Conservative: pre == Mirror with slope == 0 (stride_floquet), or a CompassSystem with controller
// None and reset Ideal on level ground (system_floquet).
//
// Closed-loop orbits (system_floquet): x in velocity form on guard `guard` of sys, BEFORE its
// reset; the orbit applies the reset, flows to the next firing of the same guard, k times (any
// other guard firing first, or a terminal guard, ends with a status). The multipliers are those of
// the section map of that guard (velocity coordinates; the eigenvalues do not depend on the
// coordinates). Routes: Saltation (monodromy.h), Jet and CentralDifference of the generic section
// map (orbits/section_map.h).
//
// Failure: a stride that fails, or an orbit that does not close (|S(z) - z|_2 > closure_tol), or a
// non-finite Jacobian gives ok = false with status "stride_<status>" / "not_closed" /
// "non_finite"; the multipliers are then empty. Bad options throw swc::InvalidArgument.
//
//   FloquetOptions fo;                                   // saltation route
//   FloquetResult r = stride_floquet(P, s.z, StrideReset::Mirror, 1, fo);
//   if (r.ok) for (auto l : r.multipliers) ...;  r.certificate; to_string(r.classification);
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "swc/hybrid/compass_system.h"
#include "swc/models/compass.h"
#include "swc/orbits/stride_map.h"

namespace swc::orbits {

enum class FloquetClass { Elliptic, Hyperbolic, Parabolic, Stable, Unstable, Undetermined };
/// "elliptic", "hyperbolic", "parabolic", "stable", "unstable", "undetermined".
const char* to_string(FloquetClass c);

enum class FloquetMethod { Saltation, Jet, CentralDifference };
/// "saltation", "jet", "central_difference".
const char* to_string(FloquetMethod m);

struct FloquetOptions {
  FloquetMethod method = FloquetMethod::Saltation;
  double unit_tol = 1e-6;     ///< classification: distance from |lambda| = 1 (and from +-1), > 0
  double fd_step = 1e-4;      ///< CentralDifference: relative step, 0 < fd_step < 0.1
  double closure_tol = 1e-7;  ///< |S(z) - z|_2 above this: status "not_closed", > 0
  bool periodic_qr = true;    ///< Saltation: eigenvalues from the factors (false: formed product)
  StrideOptions stride;       ///< integrator (rtol, atol, t_max, max_steps, event_time_tol)
  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument
};

struct FloquetResult {
  bool ok = false;
  std::string status;   ///< "ok" or why not (no commas; a CSV cell)
  std::string message;  ///< detail on failure
  FloquetMethod method = FloquetMethod::Saltation;
  std::vector<std::complex<double>> multipliers;  ///< of the section map, decreasing modulus
  std::vector<std::complex<double>> exponents;    ///< log(lambda) / T, same order
  Eigen::MatrixXcd eigenvectors;                  ///< right eigenvectors (columns), same order,
                                                  ///< canonical coords for stride_floquet
  int trivial_index = -1;                         ///< index of the section's trivial 0
  int energy_index = -1;                          ///< conservative: index of lambda_E (else -1)
  double period = 0.0;                            ///< T, sum over the k strides [s]
  double closure = 0.0;                           ///< |S(z) - z|_2
  double section_trivial = -1.0, full_trivial = -1.0, energy_trivial = -1.0, pair_defect = -1.0;
  double certificate = -1.0;  ///< see the top of this header
  double det_full = 0.0;      ///< det of the full-state monodromy (NaN unless Saltation)
  FloquetClass classification = FloquetClass::Undetermined;
  bool conservative = false;
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();        ///< J (formed; canonical for strides)
  Eigen::Matrix4d monodromy_full = Eigen::Matrix4d::Zero();  ///< full-state M, velocity form
  std::vector<std::complex<double>> full_multipliers;        ///< eig(M) (Saltation), sorted
};

/// The multipliers of the period-k orbit of (F∘pre)^k through z (see the top of this header).
/// @throws swc::InvalidArgument  bad options, model, k < 1 or non-finite z.
FloquetResult stride_floquet(const CompassParams& P, const State4<double>& z, StrideReset pre,
                             int k, const FloquetOptions& opt);

/// The analysis stride_floquet applies to its section Jacobian, for J = d(F∘pre)^k/dz at the
/// fixed point z obtained by another route (e.g. CVODES sensitivities, stride_sensitivity.h):
/// fills r's multipliers (sorted), eigenvectors, exponents, the trivial-multiplier certificates
/// and the class. Reads r.period and r.conservative, which the caller sets.
void analyse_stride_jacobian(const CompassParams& P, const State4<double>& z, StrideReset pre,
                             const Eigen::Matrix4d& J, const FloquetOptions& opt, FloquetResult& r);

/// The same for a CompassSystem orbit through x (velocity form, on guard `guard`, before its
/// reset), over k firings of that guard.
/// @throws swc::InvalidArgument  bad options, guard not a reset guard, k < 1 or non-finite x.
FloquetResult system_floquet(const CompassSystem& sys, const State4<double>& x, int guard, int k,
                             const FloquetOptions& opt);

/// Eigenvalues of a square matrix by Eigen, sorted as above (decreasing modulus).
std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& A);

/// Sorts eigenvalues (and optionally the matching eigenvector columns) by decreasing modulus.
void sort_by_modulus(std::vector<std::complex<double>>& lambda, Eigen::MatrixXcd* vectors);

/// The class of a list of nontrivial multipliers (see the top of this header).
FloquetClass classify(const std::vector<std::complex<double>>& nontrivial, bool conservative,
                      double unit_tol);

}  // namespace swc::orbits
