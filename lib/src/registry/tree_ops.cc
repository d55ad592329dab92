#include "swc/registry/tree_ops.h"

#include <type_traits>

#include "swc/core/error.h"
#include "swc/models/tree_robot.h"

namespace swc::registry {

std::vector<std::string> tree_state_names(const TreeRobotSpec& spec) {
  std::vector<std::string> n = spec.joint_names();
  for (const auto& j : spec.joint_names()) n.push_back(j + "_dot");
  return n;
}

OrbitOps tree_orbit_ops(const TreeRobotSpec& spec) {
  spec.validate();
  if (!spec.relabel)
    throw InvalidArgument(
        "the tree has no impact.relabel: the orbit tools need the heel strike's reset (the "
        "relabelling matrix R, theta+ = R theta-)");
  return with_tree_dof(spec.dof(),
                       [&](auto n) { return tree_orbit_ops_n<decltype(n)::value>(spec); });
}

}  // namespace swc::registry
