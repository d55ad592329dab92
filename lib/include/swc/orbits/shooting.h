// swc/orbits/shooting.h — fixed points of stride maps by shooting with Ceres.
//
// Problem. For a stride map S = (F∘pre)^k (orbits/stride_map.h; pre = R of eq. 9 for symmetric
// orbits, R1 of eq. 16 for impacting gaits) find z* in canonical form (q1, q2, p1, p2) with
//   S(z*) = z*,
// where the components of z not listed in ShootingOptions::free are held at their given values
// (a Ceres SubsetManifold on one 4-vector parameter block). The residual is the full 4-vector
//   r(z) = S(z) - z,
// whose Jacobian dS/dz - I comes from a ceres::Jet<double, 4> run of the stride map (through the
// integrator and the event time). Levenberg–Marquardt, dense QR; r has dependent components
// (touchdown makes q1 + q2 of S(z) zero, H0 is conserved), so only its rank on the free
// components matters: ShootingSummary::jacobian_rank reports it at the solution.
//
// For the symmetric orbits of the passive compass (S = F∘R, Sec. III-A) Fix(F∘R) is a 2-D
// surface, 1-D for each q1*. symmetric_fixed_point fixes q1* (so q2* = -q1*) and the family
// parameter p2* and solves for p1* alone: one unknown, four residuals of rank 1. See
// orbits/symmetric_surface.h for why p2* (and not H0) parameterises the family.
//
// Every solve returns a Summary: converged iff Ceres ended with CONVERGENCE and
// |S(z*) - z*|_2 <= residual_tol (recomputed in double after the solve); otherwise `status` says
// why (NoConvergence: the iteration budget; ResidualAboveTol: Ceres stopped at a point that is
// not a fixed point; MapFailureAtStart / MapFailureAtSolution: the stride map failed there, with
// its StrideStatus in `stride_status`; SolverFailure). status_text() is the CSV cell:
// "stride_<stride status>" at the start, "stride_<stride status>_at_solution", else
// to_string(status).
//
//   ShootingOptions o;                          // free = {p1}, S = F∘R
//   ShootingSummary s = symmetric_fixed_point(P, 0.5, 0.2, 1.6, o);
//   if (s.converged) use(s.z, s.period);
#pragma once

#include <array>
#include <string>

#include "swc/models/compass.h"
#include "swc/orbits/fixed_point_status.h"
#include "swc/orbits/stride_map.h"

namespace swc::orbits {

struct ShootingOptions {
  StrideReset reset = StrideReset::Mirror;  ///< the reset before each flow (Mirror: F∘R)
  int strides = 1;                          ///< k of (F∘pre)^k, >= 1
  std::array<bool, 4> free{false, false, true, false};  ///< unknown components of z (>= 1)
  int max_iterations = 30;                              ///< Ceres iterations, >= 1
  double residual_tol = 1e-10;  ///< converged when |S(z) - z|_2 <= this, > 0
  double rank_tol = 1e-8;       ///< singular values below rank_tol * max are zero
  MapOptions stride;         ///< the integrator of the stride map
  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument
};

struct ShootingSummary {
  bool converged = false;
  FixedPointStatus status = FixedPointStatus::NoConvergence;  ///< Converged or why not
  StrideStatus stride_status = StrideStatus::Ok;  ///< MapFailureAt*: how the stride failed
  std::string termination;  ///< Ceres' termination type ("CONVERGENCE", ...)
  std::string message;      ///< Ceres' message, or the stride failure
  State4<double> z{};       ///< the final iterate (canonical form)
  double residual = 0.0;    ///< |S(z) - z|_2 at z (inf when the stride fails there)
  double period = 0.0;      ///< flow time of S from z [s]
  int iterations = 0;       ///< Ceres iterations (successful + unsuccessful)
  int jacobian_rank = -1;   ///< numerical rank of d(S(z) - z)/d(free) at z; -1 when unknown
  /// The status cell (see the top of this header), e.g. "converged", "stride_fell".
  std::string status_text() const;
};

/// ShootingSummary::status_text of a status and the failing stride's status.
std::string shooting_status_text(FixedPointStatus status, StrideStatus stride_status);

/// The residual S(z) - z and its flow time at z in double (status in the result).
StrideResult<double> fixed_point_residual(const CompassParams& P, const State4<double>& z,
                                          const ShootingOptions& opt, State4<double>* residual);

/// Solves S(z) = z from z0 over the free components of opt (see the top of this header).
/// @throws swc::InvalidArgument for invalid options, model or a non-finite z0.
ShootingSummary solve_fixed_point(const CompassParams& P, const State4<double>& z0,
                                  const ShootingOptions& opt);

/// The symmetric fixed point z* = (q1, -q1, p1*, p2) of F∘R from the guess p1_guess
/// (opt.reset, opt.strides and opt.free are overridden: Mirror, 1, {p1}).
ShootingSummary symmetric_fixed_point(const CompassParams& P, double q1, double p2, double p1_guess,
                                      const ShootingOptions& opt);

}  // namespace swc::orbits
