// swc/registry/tree_ops.h — the orbit tools and the simulate of a robot described as a tree (kind
// "tree"), for any joint count the library is compiled for.
//
// The system is TreeSystem<N> (hybrid/tree_system.h) with N = spec.dof(); its state is the file's
// joint coordinates in file order, then their rates: names "<joint>" and "<joint>_dot". The return
// guard is the heel strike (guard 0); its reset (the impact and the relabelling) needs the file's
// impact.relabel. Parameters: g, slope, mu and the file's named parameters (a continuation in one
// reads the file again with its new value: lib/src/registry/tree_family.h).
//
// The tools are compiled once per joint count N = 1 .. kMaxTreeJoints, each in its own
// translation unit of the library (lib/src/registry/tree_ops_n.cc.in).
//
//   const TreeRobotSpec spec = io::read_tree_model("data/models/compass_tree.json");
//   const registry::OrbitOps ops = registry::tree_orbit_ops(spec);
#pragma once

#include <string>
#include <vector>

#include "swc/integrate/hybrid_run.h"
#include "swc/io/run_record.h"
#include "swc/registry/orbit_ops.h"

namespace swc {
struct TreeRobotSpec;
}

namespace swc::registry {

/// "<joint>" for every joint, then "<joint>_dot" for every joint.
std::vector<std::string> tree_state_names(const TreeRobotSpec& spec);

/// The orbit tools of the tree's passive robot on its heel strike. Validates the description and
/// requires an impact relabelling (throws swc::InvalidArgument naming what is missing).
OrbitOps tree_orbit_ops(const TreeRobotSpec& spec);

/// The same for a fixed joint count N (spec.dof() == N); one translation unit each.
template <int N>
OrbitOps tree_orbit_ops_n(const TreeRobotSpec& spec);

/// One passive run of the tree from x0 (tree_state_names order) as a RunRecord: the state, then
/// E, fn, ft (and fl when not planar) in the trajectory; E_minus, E_plus and the heel strike's
/// impulses, lock impulses, in_friction_cone, trailing_foot_vn, liftoff, kinetic_energy_loss in
/// the events; E0, E_final and the heel-strike counts in the summary
/// (lib/src/registry/tree_simulate.h). Throws swc::InvalidArgument naming `what` for a state
/// beyond a guard or of the wrong size.
io::RunRecord tree_simulate(const TreeRobotSpec& spec, const std::string& model_json,
                            const std::vector<double>& x0, const IntegratorOptions& options,
                            const std::string& what);
template <int N>
io::RunRecord tree_simulate_n(const TreeRobotSpec& spec, const std::string& model_json,
                              const std::vector<double>& x0, const IntegratorOptions& options,
                              const std::string& what);

}  // namespace swc::registry
