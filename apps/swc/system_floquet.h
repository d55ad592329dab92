// apps/swc/system_floquet.h — `swc floquet` on any differentiable hybrid system (the rimless
// wheel, the five-link robot, the speed-controlled five-link robot), in the post-reset
// convention of system_orbit.h: the orbit from a fixed-point CSV row (--orbit: flowed from its
// post-reset state to the guard) or solved from a guess (--x0), then the return map's Floquet
// multipliers by each route asked for (orbits::compare_floquet_routes, orbits/floquet_routes.h),
// written as one CSV row per non-trivial multiplier and route and printed with the routes'
// agreement.
//
// CSV columns: index,re,im,modulus,exponent_re,exponent_im,method,classification,certificate,
// period,status, then v_<name>_re, v_<name>_im for each state name (the unit right eigenvector in
// the state before the reset). A route that failed, or an orbit that was not found, is one row
// with index 0, nan numbers and its status: never dropped. Exit 0, or 1 when the orbit or a
// route failed.
//
//   SystemFloquetRun r;  r.description = "rimless wheel";  r.event = "impact";  ...
//   return run_system_floquet(sys, r, out, spec, ctx);
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <complex>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/floquet_routes.h"
#include "swc/registry/orbit_ops.h"
#include "system_orbit.h"

namespace swc::cli {

/// One line per non-trivial multiplier: lambda, |lambda| and the exponent.
template <class F>
void print_nontrivial_multipliers(const F& f) {
  int idx = 0;
  for (int i : orbits::section_multiplier_indices(f)) {
    const auto& l = f.multipliers[i];
    const auto& e = f.exponents[i];
    fmt::print(
        "            lambda{} = {:+.12f} {:+.12f}i  |lambda| = {:.12f}  exponent = "
        "{:+.6e} {:+.6e}i [1/s]\n",
        ++idx, l.real(), l.imag(), std::abs(l), e.real(), e.imag());
  }
}

/// Everything a generic floquet run needs besides the system.
struct SystemFloquetRun {
  std::string description;         ///< e.g. "rimless wheel", "five-link robot, legs springy"
  std::string event;               ///< the return guard's event, e.g. "impact", "heel strike"
  std::vector<std::string> names;  ///< the state's names (the CSV's v_* columns)
  std::vector<double> guess;       ///< the post-reset state: the --orbit row's or --x0
  std::string from;                ///< --orbit path; empty: solve from the guess
  int guard = 0;                   ///< the return guard
  int period = 1;
  orbits::FixedPointOptions solve;
  orbits::FloquetOptions floquet;
  std::vector<std::string> methods;  ///< the routes, the first the reference of the comparison
  orbits::FloquetMethod (*method_of)(const std::string&) = nullptr;
  bool compare = false;  ///< print each route's difference from the first
  /// The routes as the library's methods (method_of of each of `methods`).
  std::vector<orbits::FloquetMethod> route_methods() const;
};

/// The orbit a floquet run works on: its state just before (x_pre) and after (x_post) the reset
/// of the return guard; on failure ok = false with the CSV status and a message.
template <int N>
struct FoundOrbit {
  bool ok = true;
  std::string status = "ok", message;
  std::array<double, N> x_pre{}, x_post{};
};

/// r's orbit: flowed from its post-reset state (--orbit) or solved from the guess (--x0).
template <DifferentiableSystem Sys>
FoundOrbit<Sys::kDim> find_floquet_orbit(const Sys& sys, const SystemFloquetRun& r) {
  constexpr int N = Sys::kDim;
  FoundOrbit<N> o;
  std::copy(r.guess.begin(), r.guess.end(), o.x_post.begin());
  o.x_pre.fill(std::numeric_limits<double>::quiet_NaN());
  if (!r.from.empty()) {
    const PreState<N> p = pre_of_post(sys, o.x_post, r.guard, r.solve.map);
    o.ok = p.ok;
    if (p.ok)
      o.x_pre = p.x;
    else {
      o.status = p.status;
      o.message = p.message;
    }
  } else {
    const PostResetOrbit<N> s = solve_from_post(sys, o.x_post, r.guard, r.solve);
    o.x_post = s.x_post;
    o.ok = s.converged;
    if (s.converged)
      o.x_pre = s.x_pre;
    else {
      o.status = s.status;
      o.message = fmt::format("|P(x) - x| = {:.3e} after {} iterations {}", s.solve.residual,
                              s.solve.iterations, s.solve.message);
    }
  }
  return o;
}

/// The header of the --out CSV for a state with these names (the columns above);
/// report_floquet and --columns take it from here.
std::vector<std::string> floquet_csv_columns(const std::vector<std::string>& names);

/// FoundOrbit at run-time size (what report_floquet takes).
struct FoundOrbitX {
  bool ok = true;
  std::string status = "ok", message;
  std::vector<double> x_pre, x_post;
};
template <int N>
FoundOrbitX found_x(const FoundOrbit<N>& o) {
  return {o.ok, o.status, o.message, std::vector<double>(o.x_pre.begin(), o.x_pre.end()),
          std::vector<double>(o.x_post.begin(), o.x_post.end())};
}

/// The routes of r on an orbit, compared (orbits/floquet_routes.h; empty when there is no orbit).
using FloquetRoutes = orbits::FloquetRouteComparison<registry::FloquetX>;

/// The routes of r on the orbit o, written to `out` and printed; the exit code.
int report_floquet(const SystemFloquetRun& r, const FoundOrbitX& o, const FloquetRoutes& routes,
                   const std::string& out, const io::ModelSpec& spec, const Context& ctx);

/// The orbit of r through a kind's orbit tools (registry/orbit_ops.h): flowed from its
/// post-reset state (--orbit) or solved from the guess (--x0); r.guard is ops.guard.
FoundOrbitX find_floquet_orbit(const registry::OrbitOps& ops, const SystemFloquetRun& r);

/// find_floquet_orbit through ops, the routes compared on it (orbits::compare_floquet_routes over
/// ops), then report_floquet.
int run_ops_floquet(const registry::OrbitOps& ops, const SystemFloquetRun& r,
                    const std::string& out, const io::ModelSpec& spec, const Context& ctx);

/// find_floquet_orbit, the routes of the system's return_map_floquet compared on it, then
/// report_floquet.
template <DifferentiableSystem Sys>
int run_system_floquet(const Sys& sys, const SystemFloquetRun& r, const std::string& out,
                       const io::ModelSpec& spec, const Context& ctx) {
  const FoundOrbit<Sys::kDim> o = find_floquet_orbit(sys, r);
  FloquetRoutes routes;
  if (o.ok)
    routes = orbits::compare_floquet_routes(
        [&](const orbits::FloquetOptions& fo) {
          return orbits::return_map_floquet(sys, o.x_pre, r.guard, r.period, fo);
        },
        r.floquet, r.route_methods());
  return report_floquet(r, found_x(o), routes, out, spec, ctx);
}

}  // namespace swc::cli
