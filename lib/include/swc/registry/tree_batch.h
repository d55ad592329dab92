// swc/registry/tree_batch.h — many passive runs of a robot described as a tree (kind "tree") on the
// batched integrator (integrate/batch.h), for any joint count.
//
// The system is TreeSystem<N> (hybrid/tree_system.h), N = spec.dof(); states have 2N entries in
// the order of registry::tree_state_names (the joint coordinates in file order, then their rates).
// Its SIMD step kernels are compiled in the library for AVX2 (4 lanes) and AVX-512 (8 lanes), one
// translation unit per joint count and instruction set
// (lib/src/registry/batch_kernel_tree_n.cc.in), and chosen at run time from what the CPU runs;
// every lane gives the bits of the scalar run.
//
//   const registry::TreeBatch b = registry::tree_batch(spec, states, batch_options);
//   b.rows[i].termination, b.rows[i].x_final, b.rows[i].heel_strikes, ...
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "swc/integrate/batch.h"
#include "swc/registry/run_row.h"

namespace swc {
struct TreeRobotSpec;
}

namespace swc::registry {

struct TreeBatch {
  std::vector<RunRowX> rows;  ///< in input order
  int width = 1;              ///< lanes used
  int threads = 1;            ///< worker threads used
};

/// Throws swc::InvalidArgument naming `what` for a state of another size than 2N, a non-finite
/// entry or a state beyond one of the tree's guards (hybrid/initial_state.h).
void require_tree_initial_state(const TreeRobotSpec& spec, const std::vector<double>& x,
                                const std::string& what);

/// The passive runs of the tree from (0, x0[i]) for every i with the options bo (validated; the
/// events are recorded whatever bo.integrator says, to count them).
TreeBatch tree_batch(const TreeRobotSpec& spec, std::span<const std::vector<double>> x0,
                     const BatchOptions& bo);

/// The lane width tree_batch uses for `requested` (integrate/batch.h: resolve_batch_width).
int tree_batch_width(const TreeRobotSpec& spec, int requested);

/// The same three for a fixed joint count N (spec.dof() == N); one translation unit each.
template <int N>
struct TreeBatchN {
  static void require_initial_state(const TreeRobotSpec& spec, const std::vector<double>& x,
                                    const std::string& what);
  static TreeBatch run(const TreeRobotSpec& spec, std::span<const std::vector<double>> x0,
                       const BatchOptions& bo);
  static int width(int requested);
};

}  // namespace swc::registry
