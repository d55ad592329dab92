#include "swc/registry/five_link_ops.h"

#include "swc/hybrid/five_link_rigid_leg_system.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/orbits/instances.h"
#include "swc/registry/make_orbit_ops.h"

namespace swc::registry {

std::vector<std::string> five_link_state_names(bool locked) {
  if (locked) return {"q1", "q2", "q5", "qd1", "qd2", "qd5"};
  return {"q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3", "qd4", "qd5"};
}

OrbitOps five_link_orbit_ops(const FiveLinkParams& P, bool locked) {
  if (locked) return make_orbit_ops(FiveLinkRigidLegSystem(P), five_link_state_names(true), 0);
  return make_orbit_ops(FiveLinkSystem(P), five_link_state_names(false), 0);
}

}  // namespace swc::registry
