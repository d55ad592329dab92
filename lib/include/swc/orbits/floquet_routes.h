// swc/orbits/floquet_routes.h — one periodic orbit's Floquet multipliers by several routes
// (saltation, Jets, central differences, CVODES: orbits/floquet.h), and how far each route's
// multipliers are from the first route's. What `swc floquet --compare` prints.
//
// Section multipliers. A route's result F (FloquetResult) lists every eigenvalue of the return
// map's Jacobian, decreasing modulus, with the section's trivial 0 at F::trivial_index;
// section_multipliers(f) are the others, in that order.
//
// Difference. For two lists a, b of the same length, max_multiplier_difference(a, b) =
//   max_i |a_i - b_m(i)|,
// each a_i matched in turn (greedy, in the order of a) to the nearest b_j not yet matched, so
// that a reordering of multipliers of equal modulus is not counted as a difference; NaN when the
// lengths differ or a is empty.
//
// Comparison. compare_floquet_routes runs route(options) with options.method set to each of
// `methods` in turn (the other options as given) and records, for each, its section multipliers,
// their largest modulus and the difference from the FIRST route's section multipliers (NaN for
// the first route itself, and when the first route or this one failed: a failed route has no
// multipliers). The first route is the reference whether or not it succeeded.
//
//   const auto c = compare_floquet_routes(wheel, x_pre, 0, 1, FloquetOptions{},
//       {FloquetMethod::Saltation, FloquetMethod::Jet, FloquetMethod::CentralDifference});
//   for (const auto& r : c.routes) if (r.result.ok) use(r.method, r.max_modulus, r.difference);
#pragma once

#include <array>
#include <complex>
#include <limits>
#include <type_traits>
#include <vector>

#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/floquet.h"
#include "swc/registry/orbit_ops.h"

namespace swc::orbits {

/// The indices of f's multipliers other than the section's trivial 0 (f.trivial_index), in order.
template <class F>
std::vector<int> section_multiplier_indices(const F& f) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(f.multipliers.size()); ++i)
    if (i != f.trivial_index) idx.push_back(i);
  return idx;
}

/// f's multipliers other than the section's trivial 0, in order (decreasing modulus).
template <class F>
std::vector<std::complex<double>> section_multipliers(const F& f) {
  std::vector<std::complex<double>> l;
  for (int i : section_multiplier_indices(f)) l.push_back(f.multipliers[i]);
  return l;
}

/// Largest |a_i - b_(matched)|, nearest-neighbour matching (see the top of this header); NaN for
/// different sizes or empty lists.
double max_multiplier_difference(const std::vector<std::complex<double>>& a,
                                 const std::vector<std::complex<double>>& b);

/// One route of a comparison.
template <class F>
struct FloquetRoute {
  FloquetMethod method = FloquetMethod::Saltation;
  F result;                                      ///< the route's result (result.ok: it succeeded)
  std::vector<std::complex<double>> nontrivial;  ///< section_multipliers(result); empty if failed
  double max_modulus = 0.0;                      ///< max |lambda| over `nontrivial` (0 when empty)
  /// max_multiplier_difference(nontrivial, the first route's nontrivial); NaN for the first route
  /// and when either failed.
  double difference = std::numeric_limits<double>::quiet_NaN();
};

template <class F>
struct FloquetRouteComparison {
  std::vector<FloquetRoute<F>> routes;  ///< in the order of `methods`; routes[0] the reference
  bool all_ok() const {
    for (const auto& r : routes)
      if (!r.result.ok) return false;
    return true;
  }
};

/// The comparison of route(o) over `methods` (see the top of this header): `route` is any
/// callable taking const FloquetOptions& and returning a result with ok, multipliers and
/// trivial_index.
template <class Route>
auto compare_floquet_routes(const Route& route, const FloquetOptions& options,
                            const std::vector<FloquetMethod>& methods)
    -> FloquetRouteComparison<
        std::decay_t<std::invoke_result_t<const Route&, const FloquetOptions&>>> {
  using F = std::decay_t<std::invoke_result_t<const Route&, const FloquetOptions&>>;
  FloquetRouteComparison<F> c;
  for (const FloquetMethod m : methods) {
    FloquetOptions o = options;
    o.method = m;
    FloquetRoute<F> r;
    r.method = m;
    r.result = route(o);
    if (r.result.ok) {
      r.nontrivial = section_multipliers(r.result);
      for (const auto& l : r.nontrivial) r.max_modulus = std::max(r.max_modulus, std::abs(l));
    }
    if (!c.routes.empty() && r.result.ok)
      r.difference = max_multiplier_difference(r.nontrivial, c.routes.front().nontrivial);
    c.routes.push_back(std::move(r));
  }
  return c;
}

/// The routes of return_map_floquet(sys, x_pre, guard, k, ., chart) (x_pre on the return guard,
/// before its reset, in the chart's coordinates).
template <DifferentiableSystem Sys, class Chart = IdentityChart<Sys::kDim>>
requires SquareChartOf<Chart, Sys> FloquetRouteComparison<FloquetResult> compare_floquet_routes(
    const Sys& sys, const std::array<double, Sys::kDim>& x_pre, int guard, int k,
    const FloquetOptions& options, const std::vector<FloquetMethod>& methods,
    const Chart& chart = Chart{}) {
  return compare_floquet_routes(
      [&](const FloquetOptions& o) { return return_map_floquet(sys, x_pre, guard, k, o, chart); },
      options, methods);
}

/// The routes of a kind's orbit tools, ops.floquet(x_pre, k, .) (x_pre: ops.dim() entries on
/// ops.guard, before its reset).
FloquetRouteComparison<registry::FloquetX> compare_floquet_routes(
    const registry::OrbitOps& ops, const std::vector<double>& x_pre, int k,
    const FloquetOptions& options, const std::vector<FloquetMethod>& methods);

}  // namespace swc::orbits
