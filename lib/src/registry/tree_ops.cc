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

io::RunRecord tree_simulate(const TreeRobotSpec& spec, const std::string& model_json,
                            const std::vector<double>& x0, const IntegratorOptions& options,
                            const std::string& what) {
  spec.validate();
  const std::size_t n = 2 * static_cast<std::size_t>(spec.dof());
  if (x0.size() != n)
    throw InvalidArgument(what + ": " + std::to_string(x0.size()) + " values, expected " +
                          std::to_string(n) + " (the joint coordinates, then their rates)");
  return with_tree_dof(spec.dof(), [&](auto k) {
    return tree_simulate_n<decltype(k)::value>(spec, model_json, x0, options, what);
  });
}

}  // namespace swc::registry
