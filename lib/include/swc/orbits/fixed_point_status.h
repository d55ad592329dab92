// swc/orbits/fixed_point_status.h — how a shooting solve ended: one enum for every fixed-point
// solver (single shooting, orbits/periodic_orbit.h, and multiple shooting,
// orbits/periodic_orbit_multiple.h, in any chart).
#pragma once

namespace swc::orbits {

enum class FixedPointStatus {
  Converged,
  NoConvergence,
  ResidualAboveTol,
  MapFailureAtStart,
  MapFailureAtSolution,
  SolverFailure,
};
/// "converged", "no_convergence", "residual_above_tol", "map_failure_at_start",
/// "map_failure_at_solution", "solver_failure".
inline const char* to_string(FixedPointStatus s) {
  switch (s) {
    case FixedPointStatus::Converged: return "converged";
    case FixedPointStatus::NoConvergence: return "no_convergence";
    case FixedPointStatus::ResidualAboveTol: return "residual_above_tol";
    case FixedPointStatus::MapFailureAtStart: return "map_failure_at_start";
    case FixedPointStatus::MapFailureAtSolution: return "map_failure_at_solution";
    case FixedPointStatus::SolverFailure: return "solver_failure";
  }
  return "unknown";
}

}  // namespace swc::orbits
