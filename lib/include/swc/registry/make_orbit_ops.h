// swc/registry/make_orbit_ops.h — registry::OrbitOps (registry/orbit_ops.h) of a system type: the
// generic orbit tools instantiated for Sys behind the runtime-sized interface.
//
// Include it only in the translation unit that compiles a kind's tools (it instantiates
// return_map_fixed_point, return_map_floquet and return_map_problem for Sys, which takes a minute
// on a robot with many states); everything else includes registry/orbit_ops.h.
//
//   registry::OrbitOps ops = registry::make_orbit_ops(TreeSystem<5>(spec), names, guard);
#pragma once

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/post_reset.h"
#include "swc/orbits/return_map_problem.h"
#include "swc/orbits/section_map.h"
#include "swc/registry/orbit_ops.h"

namespace swc::registry {

namespace detail {

template <int N>
std::array<double, N> fixed(const std::vector<double>& x, const char* what) {
  if (static_cast<int>(x.size()) != N)
    throw InvalidArgument(std::string(what) + " has " + std::to_string(x.size()) +
                          " components: expected " + std::to_string(N));
  std::array<double, N> a;
  std::copy(x.begin(), x.end(), a.begin());
  return a;
}

template <int N>
std::vector<double> dynamic(const std::array<double, N>& a) {
  return std::vector<double>(a.begin(), a.end());
}

}  // namespace detail

/// The orbit tools of sys (copied and shared by the returned functions) on its guard `guard`;
/// `state_names` has Sys::kDim entries.
template <DifferentiableSystem Sys>
requires ParametrisedSystem<Sys> OrbitOps make_orbit_ops(Sys sys,
                                                         std::vector<std::string> state_names,
                                                         int guard) {
  constexpr int N = Sys::kDim;
  SWC_CHECK(static_cast<int>(state_names.size()) == N, "make_orbit_ops: state names");
  const auto s = std::make_shared<const Sys>(std::move(sys));
  OrbitOps ops;
  ops.state_names = std::move(state_names);
  ops.parameter_names = s->parameter_names();
  ops.guard = guard;
  ops.guard_name = s->guard(guard).name;
  ops.pre_of_post = [s, guard](const std::vector<double>& x_post, const orbits::MapOptions& m) {
    const orbits::PreState<N> p =
        orbits::pre_of_post(*s, detail::fixed<N>(x_post, "x_post"), guard, m);
    return PreStateX{p.ok, p.status, p.message, detail::dynamic<N>(p.x)};
  };
  ops.solve_from_post = [s, guard](const std::vector<double>& x_post,
                                   const orbits::FixedPointOptions& o) {
    const orbits::PostResetOrbit<N> r =
        orbits::solve_from_post(*s, detail::fixed<N>(x_post, "x_post"), guard, o);
    PostResetOrbitX x;
    x.converged = r.converged;
    x.status = r.status;
    x.solve = {r.solve.status, r.solve.message,    r.solve.residual,
               r.solve.period, r.solve.iterations, r.solve.jacobian_rank};
    x.x_pre = detail::dynamic<N>(r.x_pre);
    x.x_post = detail::dynamic<N>(r.x_post);
    return x;
  };
  ops.floquet = [s, guard](const std::vector<double>& x_pre, int k,
                           const orbits::FloquetOptions& o) {
    return orbits::return_map_floquet(*s, detail::fixed<N>(x_pre, "x_pre"), guard, k, o);
  };
  ops.section_map = [s, guard](const std::vector<double>& x_pre, int k,
                               const orbits::MapOptions& m) {
    const auto r = orbits::section_map(*s, detail::fixed<N>(x_pre, "x_pre"), guard, k, m);
    return SectionStepX{r.ok(), r.message, detail::dynamic<N>(r.x)};
  };
  ops.problem = [s, guard](const std::string& param, double mu, const std::vector<double>& x_pre,
                           const orbits::ReturnMapProblemOptions& o) {
    return orbits::return_map_problem(s->with_parameter(param, mu), param, guard,
                                      detail::fixed<N>(x_pre, "x_pre"), o);
  };
  return ops;
}

}  // namespace swc::registry
