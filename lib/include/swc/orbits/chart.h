// swc/orbits/chart.h — coordinates of the user's choice for the orbit tools: a chart between
// y in R^M (what the user solves for and reads) and the system's state x in R^N (what it
// integrates), with M <= N.
//
// Every orbit tool (orbits/periodic_orbit.h, periodic_orbit_multiple.h, floquet.h,
// return_map_problem.h) works on a return map P of the system's state on a guard, before its reset
// (orbits/section_map.h). Given a chart C, it works on the map in the chart's coordinates,
//   P_C(y) = C.to_chart(sys, P(C.to_state(sys, y))),
// so that its unknowns, its fixed components, its residual and its Jacobian are in y. Both
// directions are templates on the scalar (double, ceres::Jet), so derivatives run through the
// chart, and they take the system, so that a chart may use the system's parameters (on the
// system's own scalar: for a system with Jet parameters the chart is differentiated in them too).
//
// Square charts (M = N) are changes of coordinates: to_chart(to_state(y)) = y. They change
// neither the orbits nor their multipliers, only what the solver iterates on and what is
// reported, e.g. the compass's canonical coordinates (q, p), p = M(q) qd (compass_chart.h).
// Section charts (M = N - 1) parametrise the guard surface: to_state puts y on the guard and
// to_chart drops the coordinate the guard determines. The return map in a section chart has no
// trivial multiplier 0 (the section's normal direction is not a coordinate). to_chart must accept
// any x the map returns (a state on the guard), to_state any y.
//
//   struct Canonical {                              // y = (q, p), x = (q, qd)
//     static constexpr int kDim = 4;
//     template <class Sys, class T>
//     std::array<T, 4> to_state(const Sys& s, const std::array<T, 4>& y) const;
//     template <class Sys, class T>
//     std::array<T, 4> to_chart(const Sys& s, const std::array<T, 4>& x) const;
//   };
//   auto r = return_map_fixed_point(sys, y0, 0, options, Canonical{});   // r.x is y*
#pragma once

#include <array>
#include <concepts>

namespace swc::orbits {

/// The identity chart of an N-dimensional system: y = x.
template <int N>
struct IdentityChart {
  static constexpr int kDim = N;
  template <class Sys, class T>
  std::array<T, N> to_state(const Sys& /*sys*/, const std::array<T, N>& y) const {
    return y;
  }
  template <class Sys, class T>
  std::array<T, N> to_chart(const Sys& /*sys*/, const std::array<T, N>& x) const {
    return x;
  }
};

/// A chart of Sys (see the top of this header), checked on double.
template <class C, class Sys>
concept ChartOf = requires(const C& c, const Sys& sys, const std::array<double, C::kDim>& y,
                           const std::array<double, Sys::kDim>& x) {
  { C::kDim } -> std::convertible_to<int>;
  requires C::kDim >= 1 && C::kDim <= Sys::kDim;
  { c.to_state(sys, y) } -> std::same_as<std::array<double, Sys::kDim>>;
  { c.to_chart(sys, x) } -> std::same_as<std::array<double, C::kDim>>;
};

/// A square chart (a change of coordinates, M = N).
template <class C, class Sys>
concept SquareChartOf = ChartOf<C, Sys> && C::kDim == Sys::kDim;

}  // namespace swc::orbits
