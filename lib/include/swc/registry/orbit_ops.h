// swc/registry/orbit_ops.h — the orbit tools of one hybrid system behind a runtime-sized,
// type-erased interface: what a model kind hands to the front ends so that they need not know its
// type.
//
// The orbit tools (orbits/periodic_orbit.h, orbits/floquet.h, orbits/return_map_problem.h) are
// templates on the system, with std::array states of the system's compile-time kDim. A front end
// that reads a model file knows the dimension only at run time (a tree file's joint count), so a
// kind compiles the tools once for its system type, in the library (registry/make_orbit_ops.h,
// included only by the kind's own translation units), and hands out this interface: states as
// std::vector<double> of dim() entries, in the order of state_names, results as plain structs.
//
// Convention (orbits/post_reset.h): the user's state is the one just AFTER the reset of the return
// guard `guard` (x_post); the tools solve for the one just BEFORE it, on the guard (x_pre).
//
//   pre_of_post(x_post, map)            flows x_post to the next firing of the return guard;
//   solve_from_post(x_post, options)    a period-k fixed point of the return map from a guess;
//   floquet(x_pre, k, options)          its multipliers by options.method (saltation, Jets,
//                                       central differences, CVODES sensitivities);
//   section_map(x_pre, k, map)          k applications of the return map (relaxing a start);
//   problem(param, mu, x_pre, options)  the continuation problem of the return map in the named
//                                       parameter, the system set to param = mu (throws
//                                       swc::InvalidArgument for an unknown name or a bad value).
// Every state argument must have dim() entries (checked: swc::InvalidArgument).
//
//   const registry::OrbitOps ops = registry::tree_orbit_ops(spec);   // registry/tree_ops.h
//   const auto o = ops.solve_from_post(guess, fixed_point_options);
//   if (o.converged) { const auto f = ops.floquet(o.x_pre, 1, floquet_options); ... }
#pragma once

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "swc/orbits/continuation.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/return_map_problem.h"

namespace swc::registry {

/// orbits::PreState at run-time size.
struct PreStateX {
  bool ok = false;
  std::string status;  ///< "ok" or "guess_flow_<section status>" / "guess_flow_other_guard"
  std::string message;
  std::vector<double> x;  ///< on the guard, before its reset (the last state on failure)
};

/// orbits::FixedPointSummary at run-time size.
struct FixedPointX {
  orbits::FixedPointStatus status = orbits::FixedPointStatus::SolverFailure;
  std::string message;  ///< Ceres' message, or the map's failure
  double residual = std::numeric_limits<double>::infinity();  ///< |P(x) - x|_2
  double period = 0.0;                                        ///< flow time of P [s]
  int iterations = 0;
  int jacobian_rank = -1;  ///< rank of (DP - I) on the free columns; -1 when unknown
};

/// orbits::PostResetOrbit at run-time size.
struct PostResetOrbitX {
  bool converged = false;
  std::string status;  ///< "converged", a guess_flow_* status, or the solve's status
  FixedPointX solve;
  std::vector<double> x_pre;   ///< the solution (or last iterate) before the reset
  std::vector<double> x_post;  ///< its reset: the user's convention
};

/// The Floquet result (orbits::FloquetResult is run-time sized already).
using FloquetX = orbits::FloquetResult;

/// k applications of the return map from x_pre (section_map at run-time size).
struct SectionStepX {
  bool ok = false;
  std::string message;
  std::vector<double> x;  ///< on the guard, before its reset
};

/// The orbit tools of one system (see the top of this header).
struct OrbitOps {
  std::vector<std::string> state_names;      ///< dim() names, the state's order
  std::vector<std::string> parameter_names;  ///< what problem() continues in
  int guard = 0;                             ///< the return guard
  std::string guard_name;                    ///< its name (e.g. "heel_strike")

  std::function<PreStateX(const std::vector<double>& x_post, const orbits::MapOptions& map)>
      pre_of_post;
  std::function<PostResetOrbitX(const std::vector<double>& x_post,
                                const orbits::FixedPointOptions& options)>
      solve_from_post;
  std::function<FloquetX(const std::vector<double>& x_pre, int k,
                         const orbits::FloquetOptions& options)>
      floquet;
  std::function<SectionStepX(const std::vector<double>& x_pre, int k,
                             const orbits::MapOptions& map)>
      section_map;
  std::function<orbits::ContinuationProblem(const std::string& param, double mu,
                                            const std::vector<double>& x_pre,
                                            const orbits::ReturnMapProblemOptions& options)>
      problem;

  int dim() const { return static_cast<int>(state_names.size()); }
};

}  // namespace swc::registry
