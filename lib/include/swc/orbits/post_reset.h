// swc/orbits/post_reset.h — the post-reset convention of the orbit tools on any differentiable
// hybrid system: the user's state is the one just AFTER the reset of the return guard, the
// library's (orbits/periodic_orbit.h, orbits/floquet.h, orbits/return_map_problem.h) the one just
// BEFORE it, on the guard.
//
//   pre_of_post(sys, x_post, guard, map)   flows x_post to the next firing of `guard` (the guard
//                                          that produced x_post counts as just fired, so a state
//                                          on its surface does not fire at once) and returns the
//                                          state there, before the reset;
//   post_of_pre(sys, x_pre, guard)         the reset of `guard` applied to x_pre;
//   solve_from_post(sys, x_post, guard, o) both, around return_map_fixed_point.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

template <int N>
struct PreState {
  bool ok = false;
  std::string status;  ///< "ok" or "guess_flow_<section status>" / "guess_flow_other_guard"
  std::string message;
  std::array<double, N> x{};  ///< on the guard, before its reset (the last state on failure)
};

template <HybridSystem Sys>
PreState<Sys::kDim> pre_of_post(const Sys& sys, const std::array<double, Sys::kDim>& x_post,
                                int guard, const MapOptions& map) {
  PreState<Sys::kDim> p;
  const auto ev = flow_to_event(sys, 0.0, x_post, std::optional<int>(guard), map);
  p.x = ev.x;
  p.message = ev.message;
  if (!ev.ok()) {
    p.status = std::string("guess_flow_") + to_string(ev.status);
    return p;
  }
  if (ev.guard != guard) {
    p.status = "guess_flow_other_guard";
    p.message = "guard " + sys.guard(ev.guard).name + " fired before " + sys.guard(guard).name;
    return p;
  }
  p.ok = true;
  p.status = "ok";
  return p;
}

template <HybridSystem Sys>
std::array<double, Sys::kDim> post_of_pre(const Sys& sys, const std::array<double, Sys::kDim>& x,
                                          int guard) {
  return sys.reset(guard, 0.0, x);
}

template <int N>
struct PostResetOrbit {
  bool converged = false;
  std::string status;  ///< "converged", a guess_flow_* status, or the solve's status
  FixedPointSummary<N> solve;
  std::array<double, N> x_pre{};   ///< the solution (or last iterate) before the reset
  std::array<double, N> x_post{};  ///< its reset: the user's convention
};

/// A period-k orbit on `guard` from a guess just after its reset.
template <DifferentiableSystem Sys>
PostResetOrbit<Sys::kDim> solve_from_post(const Sys& sys,
                                          const std::array<double, Sys::kDim>& x_post, int guard,
                                          const FixedPointOptions& opt) {
  PostResetOrbit<Sys::kDim> o;
  const PreState<Sys::kDim> pre = pre_of_post(sys, x_post, guard, opt.map);
  if (!pre.ok) {
    o.status = pre.status;
    o.solve.message = pre.message;
    o.x_pre = pre.x;
    o.x_post = x_post;
    return o;
  }
  o.solve = return_map_fixed_point(sys, pre.x, guard, opt);
  o.converged = o.solve.converged();
  o.status = to_string(o.solve.status);
  o.x_pre = o.solve.x;
  o.x_post = post_of_pre(sys, o.x_pre, guard);
  return o;
}

}  // namespace swc::orbits
