// swc/hybrid/five_link_rigid_leg_system.h — the passive five-link robot with both legs locked at
// r0 (models/five_link_rigid_legs.h) as a hybrid system: one mode (single support), flow, guards,
// reset. The five-link code with its prismatic joints fixed, not a second model: with m_u = I_u =
// I_l = c = m_t = 0, m_h = m1, m_l = m2, d_l = L - b, r0 = L it is the compass of models/compass.h
// with a free rotor (the torso, I_t > 0) on the hip (docs/five-link-orbits.md).
//
// State y = (q1, q2, q5, qd1, qd2, qd5) (kDim = 6); no inputs (tau = 0). Guards, the same three
// as FiveLinkSystem's (hybrid/five_link_system.h) evaluated at embed(y) = (q1, q2, r0, r0, q5,
// qd1, qd2, 0, 0, qd5):
//   0 "heel_strike"  g = -swing_foot_height, Rising, admissible with the swing foot ahead
//                    (p_sw . t > 0). Reset: the five-link KKT impact (legs locked), relabelled.
//   1 "fall"         g = -hip_height, Rising. Terminal (Fell).
//   2 "torso_fall"   g = -torso_com_height, Rising. Terminal (Fell).
// With equal leg lengths the swing foot is on the ground line where the legs are together
// (p_sw = 0); the crossing of g there is Falling when q1 - slope < 0 at that instant (the
// Goswami gait: q1 - slope = -0.062), so it does not fire; a gait whose legs pass each other with
// q1 > slope would scuff there, as the physical robot would (the compass's touchdown guard
// q1 + q2 = 2 slope does not see that point).
//
//   const FiveLinkRigidLegSystem sys(P);
//   auto f = orbits::return_map_fixed_point(sys, y_minus, 0, FixedPointOptions{});
#pragma once

#include <array>
#include <string>
#include <vector>

#include "swc/hybrid/five_link_system.h"
#include "swc/hybrid/guard.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/models/five_link_rigid_legs.h"

namespace swc {

class FiveLinkRigidLegSystem {
 public:
  static constexpr int kDim = 6;
  static constexpr int kMaxGuards = 3;
  static constexpr int kHeelStrike = 0, kFall = 1, kTorsoFall = 2;

  /// Validates P (throws swc::InvalidArgument naming the parameter) and builds the trees. k_l and
  /// c_l do not act (the legs are locked).
  explicit FiveLinkRigidLegSystem(const FiveLinkParams& P = {}) : robot_(P) {}

  const FiveLinkModel& robot() const { return robot_; }
  const FiveLinkParams& params() const { return robot_.params; }

  /// Named parameters (swc::ParametrisedSystem): FiveLinkParams::kNames.
  std::vector<std::string> parameter_names() const { return five_link_detail::parameter_names(); }
  /// @throws swc::InvalidArgument for an unknown name.
  double parameter(const std::string& name) const {
    return five_link_parameter(robot_.params, name);
  }
  /// A validated copy with parameter `name` = v. @throws swc::InvalidArgument.
  FiveLinkRigidLegSystem with_parameter(const std::string& name, double v) const {
    FiveLinkParams P = robot_.params;
    set_five_link_parameter(P, name, v);
    return FiveLinkRigidLegSystem(P);
  }

  int num_guards() const { return kMaxGuards; }
  const GuardSpec& guard(int i) const { return five_link_detail::guard_specs()[i]; }

  template <class T>
  std::array<T, kDim> rhs(const T& /*t*/, const std::array<T, kDim>& y) const {
    const T z(0.0);
    return five_link::rigid_leg_flow(robot_, y, std::array<T, 2>{z, z});
  }

  template <class T>
  std::array<T, kMaxGuards> guards(const T& /*t*/, const std::array<T, kDim>& y) const {
    const auto q = five_link::positions(five_link::embed_rigid_legs(robot_, y));
    return {-five_link::swing_foot_height(robot_, q), -five_link::hip_height(robot_, q),
            -five_link::torso_com_height(robot_, q)};
  }

  /// Heel strike counts only with the swing foot ahead of the stance foot along the ground.
  bool admissible(int i, double /*t*/, const std::array<double, kDim>& y) const {
    if (i != kHeelStrike) return true;
    const auto q = five_link::positions(five_link::embed_rigid_legs(robot_, y));
    const auto p = five_link::swing_foot_position(robot_, q);
    const auto t = five_link::ground_tangent<double>(robot_);
    return p[0] * t[0] + p[1] * t[1] > 0.0;
  }

  /// The heel-strike reset (guard 0; the others are terminal).
  template <class T>
  std::array<T, kDim> reset(int /*i*/, const T& /*t*/, const std::array<T, kDim>& y) const {
    return five_link::rigid_leg_impact_reset(robot_, y);
  }

 private:
  FiveLinkModel robot_;
};

static_assert(HybridSystem<FiveLinkRigidLegSystem>);
static_assert(DifferentiableSystem<FiveLinkRigidLegSystem>);
static_assert(ParametrisedSystem<FiveLinkRigidLegSystem>);

}  // namespace swc
