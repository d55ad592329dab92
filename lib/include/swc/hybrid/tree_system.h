// swc/hybrid/tree_system.h — a passive walking robot described as a tree (models/tree_robot.h)
// as a hybrid system: single support on the pinned stance foot, its flow, guards and reset.
//
// State x = (theta, theta_dot) (kDim = 2N), theta the tree's joint coordinates in the file's body
// order. Flow: theta_ddot = M^-1 (Q_spring - h) (CRBA mass matrix, RNEA bias, joint springs and
// dampers; the inputs are zero: a passive run). Guards (heights along the ground normal n):
//   0 "heel_strike"  g = -(swing-foot height), Rising: the swing foot reaches the ground moving
//                    down; admissible only with the foot ahead of the stance foot (p_sw . t > 0).
//                    With impact.relabel in the description: Reset by the impulse-momentum KKT
//                    impact on the extended coordinates (the swing foot stops, the locked joints
//                    stop; models/tree_robot.h), then x+ = (R theta, R theta_dot+). Without
//                    relabel: Terminal, and the run ends there with Termination::ReachedTEnd (as
//                    a stop, not a fall; the event records the pre-impact state, and
//                    tree_robot::impact(robot, x_minus) gives the impulse that would follow).
//   1.. "<name>"     g = -(height of fall point k), Rising: terminal (Fell), one per fall point.
// Guards past num_guards() = 1 + (number of fall points) are the constant -1 (never cross).
// Just after an impact the new swing foot (the old stance foot) is on the ground, g = 0; when it
// lifts off g turns negative, so no crossing fires. The impact's own admissibility (friction
// cone, lift-off) is reported, not a guard condition (tree_robot::admissible).
//
// Its parameters (g, slope, mu and the file's named ones) are those of registry::TreeFamily
// (lib/src/registry/tree_family.h), which the orbit tools take.
//
// rhs, guards and reset are templates on T (double, ceres::Jet; rhs and guards also on
// swc::Batch<W>), branch-free in T.
//
//   const TreeSystem<5> sys(spec);                 // validates the description
//   const auto r = swc::integrate(sys, 0.0, x0, IntegratorOptions{});
#pragma once

#include <array>
#include <string>
#include <vector>

#include "swc/hybrid/guard.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/models/tree_robot.h"

namespace swc {

template <int N>
class TreeSystem {
 public:
  static constexpr int kDim = 2 * N;
  static constexpr int kMaxGuards = 1 + kMaxTreeFallPoints;
  static constexpr int kHeelStrike = 0;

  /// Validates the description (throws swc::InvalidArgument); spec.dof() must be N.
  explicit TreeSystem(TreeRobotSpec spec) : robot_(std::move(spec)) {
    specs_.push_back({"heel_strike", Direction::Rising,
                      robot_.has_relabel ? GuardAction::Reset : GuardAction::Terminate,
                      Termination::ReachedTEnd});
    for (const auto& p : robot_.spec.fall_points)
      specs_.push_back({p.name, Direction::Rising, GuardAction::Terminate, Termination::Fell});
  }

  const TreeRobot<N>& robot() const { return robot_; }
  const TreeRobotSpec& spec() const { return robot_.spec; }

  int num_guards() const { return static_cast<int>(specs_.size()); }
  const GuardSpec& guard(int i) const { return specs_[i]; }

  template <class T>
  std::array<T, kDim> rhs(const T& /*t*/, const std::array<T, kDim>& x) const {
    return tree_robot::flow(robot_, x, tree_robot::zero<T, N>());
  }

  template <class T>
  std::array<T, kMaxGuards> guards(const T& /*t*/, const std::array<T, kDim>& x) const {
    const auto q = tree_robot::positions<T, N>(x);
    std::array<T, kMaxGuards> g;
    g[0] = -tree_robot::swing_foot_height(robot_, q);
    const int nf = static_cast<int>(robot_.spec.fall_points.size());
    for (int k = 0; k < kMaxTreeFallPoints; ++k)
      g[1 + k] = k < nf ? -tree_robot::fall_point_height(robot_, q, k) : T(-1.0);
    return g;
  }

  /// Heel strike counts only with the swing foot ahead of the stance foot along the ground.
  bool admissible(int i, double /*t*/, const std::array<double, kDim>& x) const {
    if (i != kHeelStrike) return true;
    const auto p = tree_robot::swing_foot_position(robot_, tree_robot::positions<double, N>(x));
    return multibody::dot(p, tree_robot::ground_tangent<double>(robot_)) > 0.0;
  }

  /// The heel-strike reset (guard 0 with a relabelling; the other guards are terminal).
  template <class T>
  std::array<T, kDim> reset(int /*i*/, const T& /*t*/, const std::array<T, kDim>& x) const {
    return tree_robot::impact(robot_, x).x_plus;
  }

 private:
  TreeRobot<N> robot_;
  std::vector<GuardSpec> specs_;
};

}  // namespace swc
