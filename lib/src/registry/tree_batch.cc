#include "swc/registry/tree_batch.h"

#include "swc/models/tree_robot.h"

namespace swc::registry {

void require_tree_initial_state(const TreeRobotSpec& spec, const std::vector<double>& x,
                                const std::string& what) {
  with_tree_dof(spec.dof(), [&](auto n) {
    TreeBatchN<decltype(n)::value>::require_initial_state(spec, x, what);
  });
}

TreeBatch tree_batch(const TreeRobotSpec& spec, std::span<const std::vector<double>> x0,
                     const BatchOptions& bo) {
  return with_tree_dof(spec.dof(),
                       [&](auto n) { return TreeBatchN<decltype(n)::value>::run(spec, x0, bo); });
}

int tree_batch_width(const TreeRobotSpec& spec, int requested) {
  return with_tree_dof(spec.dof(),
                       [&](auto n) { return TreeBatchN<decltype(n)::value>::width(requested); });
}

}  // namespace swc::registry
