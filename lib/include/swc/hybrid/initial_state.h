// swc/hybrid/initial_state.h — is an initial state on the near side of every guard?
//
// A guard fires when g crosses zero in its direction (hybrid/guard.h): Rising from g < 0, Falling
// from g > 0. A state that starts strictly beyond the surface — g > 0 for a Rising guard, g < 0 for
// a Falling one — where the guard is admissible has already passed it: a terminal guard should
// have ended the run (the compass's hip below the ground, g = -cos(q1 - s) > 0) and a reset guard
// should have reset it (|q1| > qbar under SWC). No integrator fires such a guard at t0, so the run
// would go on from an unphysical state. Every swc path that starts from a user's state (the scalar
// integrator, the batch, the orbit tools) checks it here first and refuses it.
//
// A state on the surface (|g| <= tol) is accepted: that is where a reset puts the state, and
// where the guard's own rule (integrate/event_rules.h) decides. Either-direction guards have no
// far side and are not checked.
//
//   require_initial_state(sys, 0.0, x0, "--x0");  // throws swc::InvalidArgument
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"

namespace swc {

/// Guard values within this of zero count as on the surface (guards are O(1): angles, lengths).
inline constexpr double kInitialGuardTolerance = 1e-12;

/// Which guards guard_beyond looks at.
enum class GuardsChecked {
  All,          ///< every guard with a direction
  TerminalOnly  ///< only guards whose action is Terminate (for states that lie on a reset
                ///< surface by construction, e.g. a touchdown state)
};

/// The first guard i of sys whose surface x0 lies strictly beyond at t0 (see the top), or -1.
template <class Sys>
int guard_beyond(const Sys& sys, double t0, const std::array<double, Sys::kDim>& x0,
                 GuardsChecked which = GuardsChecked::All, double tol = kInitialGuardTolerance) {
  const auto g = sys.guards(t0, x0);
  for (int i = 0; i < sys.num_guards(); ++i) {
    const GuardSpec& spec = sys.guard(i);
    if (which == GuardsChecked::TerminalOnly && spec.action != GuardAction::Terminate) continue;
    const bool beyond = (spec.direction == Direction::Rising && g[i] > tol) ||
                        (spec.direction == Direction::Falling && g[i] < -tol);
    if (beyond && sys.admissible(i, t0, x0)) return i;
  }
  return -1;
}

/// Throws swc::InvalidArgument unless guard_beyond(...) is -1. The message names the state
/// (`what`, e.g. "--x0"), the guard, its value and what was expected, e.g.
///   "--x0 = (2, -2, 0, 0) is invalid: it lies beyond the terminal guard 'fall' (g = 0.416 > 0;
///    the run would have ended there): expected a state with g <= 0 for every guard"
template <class Sys>
void require_initial_state(const Sys& sys, double t0, const std::array<double, Sys::kDim>& x0,
                           std::string_view what, GuardsChecked which = GuardsChecked::All) {
  const int i = guard_beyond(sys, t0, x0, which);
  if (i < 0) return;
  const GuardSpec& spec = sys.guard(i);
  const double g = sys.guards(t0, x0)[i];
  const bool rising = spec.direction == Direction::Rising;
  std::string state = "(";
  for (int k = 0; k < Sys::kDim; ++k) state += (k ? ", " : "") + format_double(x0[k]);
  state += ")";
  throw InvalidArgument(
      std::string(what) + " = " + state + " is invalid: it lies beyond the " +
      (spec.action == GuardAction::Terminate ? "terminal" : "reset") + " guard '" + spec.name +
      "' (g = " + format_double(g) + (rising ? " > 0" : " < 0") + " at t = " + format_double(t0) +
      (spec.action == GuardAction::Terminate ? "; the run would have ended there"
                                             : "; the reset would have happened there") +
      "): expected a state with g " + (rising ? "<= 0" : ">= 0") + " for guard '" + spec.name +
      "'");
}

}  // namespace swc
