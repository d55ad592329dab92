// swc/hybrid/five_link_system.h — the passive five-link robot (models/five_link.h) as a hybrid
// system: one mode (single support on the stance foot), its flow, guards and reset.
//
// State x = (q1, q2, q3, q4, q5, qd1, qd2, qd3, qd4, qd5) (kDim = 10); inputs u = 0 (the leg
// springs k_l, r0 and dampers c_l act; no controller). Guards (h(.) heights along the ground
// normal, models/five_link.h):
//   0 "heel_strike"  g = -swing_foot_height, Rising: the swing foot reaches the ground moving
//                    down; admissible only with the foot ahead of the stance foot
//                    (p_sw . t > 0, t the ground tangent), which excludes a scuff behind it.
//                    Reset: the KKT impact of models/five_link_impact.h, legs relabelled.
//   1 "fall"         g = -hip_height, Rising: the hip reaches the ground. Terminal (Fell).
//   2 "torso_fall"   g = -torso_com_height, Rising: the torso's CoM reaches the ground. Terminal.
// Just after an impact the new swing foot (the old stance foot) is on the ground, g = 0; when it
// lifts off (FiveLinkImpact::trailing_foot_vn > 0) g turns negative, so no crossing fires. The
// impact's own admissibility (friction cone, lift-off) is not a guard condition: check
// five_link::admissible(five_link::impact(model, x_minus)) on the recorded events.
// Scuffing: with springy legs the swing foot may dip below the ground ahead of the stance foot
// mid-swing; that counts as a heel strike, as it physically would.
//
// rhs, guards and reset are templates on T (double, ceres::Jet, swc::Batch<W> for rhs and guards),
// branch-free in the state. BasicFiveLinkSystem<S> holds the parameters on S (double, or a Jet
// for exact parameter derivatives: with_parameter_as, swc::JetParametrisedSystem); the physics
// takes them through param_cast (models/five_link.h).
//
//   const FiveLinkSystem sys(FiveLinkParams{});
//   HybridRunResult<10> r = swc::integrate_dop853(sys, 0.0, x0, IntegratorOptions{});
#pragma once

#include <array>
#include <string>
#include <type_traits>
#include <vector>

#include "swc/core/error.h"
#include "swc/hybrid/guard.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/models/five_link.h"
#include "swc/models/five_link_impact.h"

namespace swc {

namespace five_link_detail {
/// The three guards (names, directions, actions) described above.
const std::vector<GuardSpec>& guard_specs();
/// FiveLinkParams::kNames as strings.
const std::vector<std::string>& parameter_names();
}  // namespace five_link_detail

/// The passive five-link robot with its parameters on S; FiveLinkSystem is S = double.
template <class S = double>
class BasicFiveLinkSystem {
 public:
  static constexpr int kDim = 10;
  static constexpr int kMaxGuards = 3;
  static constexpr int kHeelStrike = 0, kFall = 1, kTorsoFall = 2;

  /// Validates P (the value parts; throws swc::InvalidArgument naming the parameter) and builds
  /// the trees.
  explicit BasicFiveLinkSystem(const BasicFiveLinkParams<S>& P = {}) : robot_(P) {}

  const BasicFiveLinkModel<S>& robot() const { return robot_; }
  const BasicFiveLinkParams<S>& params() const { return robot_.params; }

  /// Named parameters (swc::ParametrisedSystem): FiveLinkParams::kNames.
  std::vector<std::string> parameter_names() const { return five_link_detail::parameter_names(); }
  /// @throws swc::InvalidArgument for an unknown name.
  S parameter(const std::string& name) const { return *slot(robot_.params, name); }
  /// A validated copy with parameter `name` = v. @throws swc::InvalidArgument.
  BasicFiveLinkSystem with_parameter(const std::string& name, const S& v) const {
    BasicFiveLinkParams<S> P = robot_.params;
    *slot(P, name) = v;
    return BasicFiveLinkSystem(P);
  }
  /// The same robot with its parameters on T and parameter `name` = v
  /// (swc::JetParametrisedSystem): with T a Jet whose last direction is the parameter, one Jet run
  /// differentiates in the state and in the parameter at once (exact G_mu in continuation).
  /// Validated as with_parameter.
  template <class T>
  requires std::is_same_v<S, double> BasicFiveLinkSystem<T> with_parameter_as(
      const std::string& name, const T& v)
  const {
    BasicFiveLinkParams<T> P = robot_.params.template as<T>();
    *BasicFiveLinkSystem<T>::slot(P, name) = v;
    return BasicFiveLinkSystem<T>(P);
  }

  int num_guards() const { return kMaxGuards; }
  const GuardSpec& guard(int i) const { return five_link_detail::guard_specs()[i]; }

  template <class T>
  std::array<T, kDim> rhs(const T& /*t*/, const std::array<T, kDim>& x) const {
    const T z(0.0);
    return five_link::flow(robot_, x, five_link::Input4<T>{z, z, z, z});
  }

  template <class T>
  std::array<T, kMaxGuards> guards(const T& /*t*/, const std::array<T, kDim>& x) const {
    const auto q = five_link::positions(x);
    return {-five_link::swing_foot_height(robot_, q), -five_link::hip_height(robot_, q),
            -five_link::torso_com_height(robot_, q)};
  }

  /// Heel strike counts only with the swing foot ahead of the stance foot along the ground.
  bool admissible(int i, double /*t*/, const std::array<double, kDim>& x) const {
    if (i != kHeelStrike) return true;
    const auto p = five_link::swing_foot_position(robot_, five_link::positions(x));
    const auto t = five_link::ground_tangent<double>(robot_);
    return p[0] * t[0] + p[1] * t[1] > 0.0;
  }

  /// The heel-strike reset: impact and relabelling (guard 0; the others are terminal).
  template <class T>
  std::array<T, kDim> reset(int /*i*/, const T& /*t*/, const std::array<T, kDim>& x) const {
    return five_link::impact_reset(robot_, x);
  }

 private:
  template <class R>
  friend class BasicFiveLinkSystem;

  /// The member of P named `name`. @throws swc::InvalidArgument for an unknown name (the message
  /// lists the names).
  template <class P>
  static auto slot(P& params, const std::string& name) -> decltype(params.find(name)) {
    const auto p = params.find(name);
    if (!p) (void)five_link_parameter(FiveLinkParams{}, name);  // throws, naming the list
    SWC_CHECK(p != nullptr, "five_link_parameter accepted an unknown name");
    return p;
  }

  BasicFiveLinkModel<S> robot_;
};
using FiveLinkSystem = BasicFiveLinkSystem<double>;

static_assert(HybridSystem<FiveLinkSystem>);
static_assert(DifferentiableSystem<FiveLinkSystem>);
static_assert(ParametrisedSystem<FiveLinkSystem>);
static_assert(JetParametrisedSystem<FiveLinkSystem>);

}  // namespace swc
