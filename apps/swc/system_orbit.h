// apps/swc/system_orbit.h — the orbit subcommands' use of the post-reset convention
// (swc/orbits/post_reset.h: the user's state is the one just AFTER the reset of the return guard)
// and their report of an orbit that did not converge.
#pragma once

#include <fmt/format.h>

#include "common.h"
#include "fixed_point.h"
#include "swc/orbits/instances.h"
#include "swc/orbits/post_reset.h"

namespace swc::cli {

using orbits::post_of_pre;
using orbits::PostResetOrbit;
using orbits::pre_of_post;
using orbits::PreState;
using orbits::solve_from_post;

/// `swc fixed-point`'s line for an orbit that did not converge (its row was written to `out`);
/// returns kExitNumerical.
template <int N>
int report_not_converged(const PostResetOrbit<N>& o, const std::string& out) {
  return report_not_converged(o.status, o.solve.residual, o.solve.iterations, o.solve.message, out);
}

}  // namespace swc::cli
