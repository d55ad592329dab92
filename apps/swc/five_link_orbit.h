// apps/swc/five_link_orbit.h — the orbit subcommands (`swc fixed-point`, `swc floquet`,
// `swc continue`) on kind five_link, through the generic orbit tools (orbits/periodic_orbit.h,
// orbits/floquet.h, orbits/return_map_problem.h) and the post-reset convention of
// system_orbit.h.
//
// Systems (--legs): springy = FiveLinkSystem (hybrid/five_link_system.h), state
// (q1, q2, q3, q4, q5, qd1, qd2, qd3, qd4, qd5); locked = FiveLinkRigidLegSystem
// (hybrid/five_link_rigid_leg_system.h), the legs locked at r0, state (q1, q2, q5, qd1, qd2, qd5).
// The return map is the one on the heel strike (guard 0); the user's state (--x0, the output's
// state columns) is the one just AFTER the strike's reset, the solve's the one just before it.
//
// Held components (--hold): auto, none or a list of state names. Held components keep the
// guess's values and drop their rows of P(x) - x (orbits/fixed_components.h). auto holds the
// torso (q5, qd5) when it is a free rotor, m_t c = 0 (the compass reduction of
// docs/five-link-orbits.md): nothing then depends on q5 and qd5 is conserved by flow and impact,
// so every q5 gives the same gait (a defective multiplier pair at 1) and P(x) - x is singular
// unless both are held (a gait needs qd5 = 0; give it in --x0). Otherwise auto holds nothing.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "fixed_point.h"
#include "ops_orbit.h"
#include "swc/io/model_file.h"
#include "swc/models/five_link.h"
#include "swc/registry/five_link_ops.h"
#include "swc/registry/orbit_ops.h"

namespace swc::cli {

/// A validated set of orbit options for kind five_link.
struct FiveLinkOrbitSetup {
  FiveLinkParams P;
  bool locked = false;     ///< --legs locked
  registry::OrbitOps ops;  ///< its orbit tools (registry/five_link_ops.h); state names in ops
  OpsOrbitSetup orbit;     ///< hold, guess, period, solve and Floquet options
};

/// Validates the shared orbit flags for kind five_link (throws swc::InvalidArgument naming the
/// flag): --legs, --hold, --period, --max-iterations, --tol, --rtol, --method (saltation, jet,
/// fd or cvodes), --x0 (parsed when given; `require_x0` makes it mandatory); the compass's
/// --reset, --controller, --kp, --kd, --qbar are refused.
FiveLinkOrbitSetup five_link_orbit_setup(const OrbitSolveArgs& a, const io::ModelSpec& spec,
                                         const CLI::App& cmd, bool require_x0);

/// Resolves --hold (auto, none or state names) for the robot P (throws naming --hold).
std::vector<int> resolve_five_link_hold(const std::string& hold, const FiveLinkParams& P,
                                        bool locked);

}  // namespace swc::cli
