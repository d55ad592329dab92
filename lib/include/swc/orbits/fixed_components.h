// swc/orbits/fixed_components.h — the check of "components held fixed" that the orbit solvers
// share (FixedPointOptions::fixed, ReturnMapProblemOptions::fixed).
//
//   std::string why = swc::orbits::fixed_components_reason(o.fixed, N, " (one unknown)");
//   if (!why.empty()) ...;   // e.g. "fixed[1] = 7 is invalid: expected a state index 0 <= i < N = 4"
#pragma once

#include <string>
#include <vector>

namespace swc::orbits {

/// Empty when `fixed` lists distinct state indices 0 <= i < dim, fewer than dim of them; else
/// what is wrong, naming the entry ("fixed[j]" or "fixed.size()"), its value and the expectation.
/// `count_note` is appended to the expectation of the size check (what the remaining unknowns
/// are for, or empty).
std::string fixed_components_reason(const std::vector<int>& fixed, int dim,
                                    const std::string& count_note);

}  // namespace swc::orbits
