// swc/registry/five_link_ops.h — the orbit tools of the passive five-link robot (kind five_link)
// behind registry/orbit_ops.h: FiveLinkSystem (springy legs, state q1..q5, qd1..qd5) or
// FiveLinkRigidLegSystem (legs locked at r0, state q1, q2, q5, qd1, qd2, qd5), on the heel strike
// (guard 0). Parameters: the 16 of FiveLinkParams (exact G_mu in continuation for the springy
// robot, central differences for the locked one).
#pragma once

#include <string>
#include <vector>

#include "swc/models/five_link.h"
#include "swc/registry/orbit_ops.h"

namespace swc::registry {

/// The state names of --legs springy (locked = false) or locked.
std::vector<std::string> five_link_state_names(bool locked);

/// The orbit tools of the robot P (validated; throws swc::InvalidArgument).
OrbitOps five_link_orbit_ops(const FiveLinkParams& P, bool locked);

}  // namespace swc::registry
