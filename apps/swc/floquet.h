// apps/swc/floquet.h — `swc floquet`: the Floquet multipliers, exponents, certificate and class of
// one passive periodic orbit, read from a `swc fixed-point` CSV row (--orbit FILE --row i) or
// solved on the spot from a guess (--x0, the options of `swc fixed-point`).
//
// Routes (--method): saltation, jet, fd and cvodes (orbits/floquet.h, return_map_floquet; the
// compass in its canonical chart, hybrid/compass_charts.h).
// --compare runs all four and prints each route's multipliers and its largest difference from the
// saltation route (multipliers matched to the nearest, so a reordering of equal moduli does not
// count as a difference): orbits::compare_floquet_routes (orbits/floquet_routes.h).
//
// --out CSV: one row per multiplier of the section map (the trivial 0 left out) and route:
//   index,re,im,modulus,exponent_re,exponent_im,method,classification,certificate,period,status
// A route that fails writes one row with NaN numbers and its status. Exit codes: 0 every route
// succeeded; 1 the solve did not converge, the file's point does not close, or a route failed
// (the CSV is still written); 2 bad input (nothing written); 3 internal error.
#pragma once

#include <CLI/CLI.hpp>

#include "common.h"

namespace swc::cli {

void add_floquet_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
