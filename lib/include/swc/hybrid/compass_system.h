// swc/hybrid/compass_system.h — the compass biped as a hybrid system: one mode (single support),
// its flow, guards and resets, for the passive robot and for SWC.
//
// The hybrid-system concept that every swc integrator accepts (see also tests/common/):
//   static constexpr int kDim, kMaxGuards;
//   int num_guards() const;                         // <= kMaxGuards
//   const GuardSpec& guard(int i) const;
//   template <class T> std::array<T, kDim> rhs(const T& t, const std::array<T, kDim>& x) const;
//   template <class T> std::array<T, kMaxGuards> guards(const T& t, const std::array<T, kDim>& x)
//   const; bool admissible(int i, double t, const std::array<double, kDim>& x) const; template
//   <class T> std::array<T, kDim> reset(int i, const T& t, const std::array<T, kDim>& x) const;
// rhs and guards are branch-free in the state (uniform branches on the configuration only), so
// they run on Jets and SIMD batches unchanged.
//
// Guards by controller (state x = (q1, q2, qd1, qd2), s = slope):
//   controller None (passive / uncontrolled walking):
//     0 "touchdown":  g = q1 + q2 - 2 s, Rising, admissible when q1 - q2 > 0 (swing foot ahead);
//                     the legs-together crossing at mid-stance is Falling and so excluded.
//     1 "fall":       g = -cos(q1 - s), Rising: the hip reaches the ground. Terminal (Fell).
//   controller SwcExact or SwcPd (eq. 12, leg exchange at |q1| = qbar):
//     0 "exchange+":  g = q1 - qbar, Rising     (forward step completes)
//     1 "exchange-":  g = -q1 - qbar, Rising    (backward step completes)
//     2 "fall":       as above.
// Reset at touchdown/exchange: the mirror R (ResetKind::Ideal) or the impact R1
// (ResetKind::Impact), followed for SwcExact by the exact controller's impulsive projection
// onto ydot = 0 (control/swc_controller.h).
#pragma once

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "swc/control/swc_controller.h"
#include "swc/hybrid/guard.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"

namespace swc {

enum class ResetKind { Ideal, Impact };

const char* to_string(ControllerKind k);  ///< "none", "swc-exact", "swc-pd"
const char* to_string(ResetKind k);       ///< "ideal", "impact"

/// Everything that defines one closed loop. Constant during a run.
struct CompassSystemConfig {
  CompassParams model;
  ControllerKind controller = ControllerKind::None;
  ResetKind reset = ResetKind::Impact;
  double qbar = 0.3;  ///< switching angle [rad], 0 < qbar < pi/2 (used by the SWC controllers)
  SwcGains gains;

  /// Throws swc::InvalidArgument naming the parameter (model parameters, qbar, kp, kd).
  void validate() const;
};

class CompassSystem {
 public:
  static constexpr int kDim = 4;
  static constexpr int kMaxGuards = 3;

  /// Validates the configuration (throws swc::InvalidArgument).
  explicit CompassSystem(const CompassSystemConfig& config);

  const CompassSystemConfig& config() const { return cfg_; }

  /// Named parameters (swc::ParametrisedSystem): the model's "m1", "m2", "L", "b", "g", "slope"
  /// and the controller's "qbar", "kp", "kd" (listed for every controller; they act only under
  /// SWC).
  std::vector<std::string> parameter_names() const;
  /// @throws swc::InvalidArgument for a name not in parameter_names().
  double parameter(const std::string& name) const;
  /// A copy with parameter `name` set to v, validated as the constructor does (qbar, kp and kd
  /// are range-checked for every controller).
  /// @throws swc::InvalidArgument naming the parameter (unknown name or value out of range).
  CompassSystem with_parameter(const std::string& name, double v) const;
  const CompassParams& model() const { return cfg_.model; }
  int num_guards() const { return static_cast<int>(specs_.size()); }
  const GuardSpec& guard(int i) const { return specs_[i]; }
  bool is_swc() const { return cfg_.controller != ControllerKind::None; }

  /// Hip torque tau(x) of the configured controller [N m].
  template <class T>
  T torque(const State4<T>& x) const {
    return control::hip_torque(cfg_.controller, cfg_.model, cfg_.gains, x);
  }

  template <class T>
  State4<T> rhs(const T& /*t*/, const State4<T>& x) const {
    return compass::flow(cfg_.model, x, torque(x));
  }

  template <class T>
  std::array<T, kMaxGuards> guards(const T& /*t*/, const State4<T>& x) const {
    const T fall = -math::cos(x[0] - T(cfg_.model.slope));
    if (!is_swc()) return {x[0] + x[1] - T(2.0 * cfg_.model.slope), fall, T(-1.0)};
    return {x[0] - T(cfg_.qbar), -x[0] - T(cfg_.qbar), fall};
  }

  bool admissible(int i, double /*t*/, const State4<double>& x) const {
    if (!is_swc() && i == 0) return x[0] - x[1] > 0.0;
    return true;
  }

  /// The involution R(q, qd) = (2 slope - q, qd), the mirror of eq. (9) (swc::ReversibleSystem,
  /// orbits/symmetric_orbit.h). A reversing symmetry of the flow (R∘phi_t = phi_-t∘R) only for
  /// the passive robot (controller None) on level ground; there it is also the reset when
  /// reset = Ideal, and the symmetric gaits are Fix(F∘R).
  template <class T>
  State4<T> reverse(const State4<T>& x) const {
    return compass::mirror_reset(cfg_.model, x);
  }

  /// The reset of guard i (only for guards whose action is Reset).
  template <class T>
  State4<T> reset(int /*i*/, const T& /*t*/, const State4<T>& x) const {
    State4<T> y = cfg_.reset == ResetKind::Ideal ? compass::mirror_reset(cfg_.model, x)
                                                 : compass::impact_reset(cfg_.model, x);
    if (cfg_.controller == ControllerKind::SwcExact)
      y = control::exact_zeroing_projection(cfg_.model, y);
    return y;
  }

 private:
  CompassSystemConfig cfg_;
  std::vector<GuardSpec> specs_;
};

}  // namespace swc
