// swc/hybrid/compass_system.h — the compass biped as a hybrid system: one mode (single support),
// its flow, guards and resets, for the passive robot and for SWC.
//
// It satisfies the hybrid-system concepts of hybrid/hybrid_system.h (DifferentiableSystem, and
// BatchableSystem on SIMD batches): rhs and guards are branch-free in the state (uniform branches
// on the configuration only), so they run on Jets and SIMD batches unchanged.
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
// onto ydot = 0 (control/swc_controller.h); ResetKind::None (passive only) keeps the state, so
// that the return map of the touchdown guard is the stride map F of eq. (10) alone.
//
// Conservation (swc::ConservativeSystem): the passive robot with the mirror reset on level ground
// conserves its energy H0 (compass::energy) through flows and resets, and R is anti-symplectic,
// so the orbit tools add the energy certificate and the pair lambda_a lambda_b = -1
// (orbits/floquet.h). The compass's canonical coordinates: hybrid/compass_charts.h.
#pragma once

#include <array>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include "swc/control/swc_controller.h"
#include "swc/core/error.h"
#include "swc/core/scalar.h"
#include "swc/hybrid/guard.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"

namespace swc {

enum class ResetKind { Ideal, Impact, None };

const char* to_string(ControllerKind k);  ///< "none", "swc-exact", "swc-pd"
const char* to_string(ResetKind k);       ///< "ideal", "impact", "none"

/// Everything that defines one closed loop. Constant during a run. S as for BasicCompassParams
/// (double; a Jet for exact derivatives in a model or controller parameter).
template <class S = double>
struct BasicCompassSystemConfig {
  BasicCompassParams<S> model;
  ControllerKind controller = ControllerKind::None;
  ResetKind reset = ResetKind::Impact;
  S qbar = S(0.3);  ///< switching angle [rad], 0 < qbar < pi/2 (used by the SWC controllers)
  BasicSwcGains<S> gains;

  /// Throws swc::InvalidArgument naming the parameter (model parameters, qbar, kp, kd).
  void validate() const;
  /// The value parts.
  BasicCompassSystemConfig<double> values() const {
    return {model.values(), controller, reset, value_of(qbar),
            BasicSwcGains<double>{value_of(gains.kp), value_of(gains.kd)}};
  }
  /// The same configuration on another scalar.
  template <class R>
  BasicCompassSystemConfig<R> as() const {
    return {model.template as<R>(), controller, reset, R(qbar),
            BasicSwcGains<R>{R(gains.kp), R(gains.kd)}};
  }
};
using CompassSystemConfig = BasicCompassSystemConfig<double>;

template <>
void BasicCompassSystemConfig<double>::validate() const;  // lib/src/hybrid/compass_system.cc
template <class S>
void BasicCompassSystemConfig<S>::validate() const {
  values().validate();
}

namespace compass_detail {
/// The guards of a closed loop with this controller (names, directions, actions).
const std::vector<GuardSpec>& guard_specs(ControllerKind controller);
/// The names of CompassSystem's parameters, in order.
const std::vector<std::string>& parameter_names();
/// The field of parameter `name` in c. @throws swc::InvalidArgument for an unknown name.
template <class S>
S* parameter_slot(BasicCompassSystemConfig<S>& c, const std::string& name) {
  if (name == "m1") return &c.model.m1;
  if (name == "m2") return &c.model.m2;
  if (name == "L") return &c.model.L;
  if (name == "b") return &c.model.b;
  if (name == "g") return &c.model.g;
  if (name == "slope") return &c.model.slope;
  if (name == "qbar") return &c.qbar;
  if (name == "kp") return &c.gains.kp;
  if (name == "kd") return &c.gains.kd;
  throw InvalidArgument("parameter = \"" + name +
                        "\" is invalid: expected one of m1, m2, L, b, g, slope, qbar, kp, kd "
                        "(compass)");
}
/// with_parameter's extra range checks of the controller parameters (on the value v).
void check_controller_parameter(const std::string& name, double v);
}  // namespace compass_detail

/// The compass closed loop with its parameters on S; CompassSystem is S = double.
template <class S = double>
class BasicCompassSystem {
 public:
  static constexpr int kDim = 4;
  static constexpr int kMaxGuards = 3;
  using Config = BasicCompassSystemConfig<S>;

  /// Validates the configuration (the value parts; throws swc::InvalidArgument).
  explicit BasicCompassSystem(const Config& config)
      : cfg_(config), specs_(&compass_detail::guard_specs(config.controller)) {
    cfg_.validate();
  }

  const Config& config() const { return cfg_; }

  /// Named parameters (swc::ParametrisedSystem): the model's "m1", "m2", "L", "b", "g", "slope"
  /// and the controller's "qbar", "kp", "kd" (listed for every controller; they act only under
  /// SWC).
  std::vector<std::string> parameter_names() const { return compass_detail::parameter_names(); }
  /// @throws swc::InvalidArgument for a name not in parameter_names().
  S parameter(const std::string& name) const {
    Config c = cfg_;
    return *compass_detail::parameter_slot(c, name);
  }
  /// A copy with parameter `name` set to v, validated as the constructor does (qbar, kp and kd
  /// are range-checked for every controller).
  /// @throws swc::InvalidArgument naming the parameter (unknown name or value out of range).
  BasicCompassSystem with_parameter(const std::string& name, const S& v) const {
    Config c = cfg_;
    *compass_detail::parameter_slot(c, name) = v;
    compass_detail::check_controller_parameter(name, value_of(v));
    return BasicCompassSystem(c);
  }
  /// The same loop with its parameters on T and parameter `name` = v (swc::JetParametrisedSystem):
  /// with T a Jet whose last direction is the parameter, one Jet run differentiates in the state
  /// and in the parameter at once. Validated as with_parameter.
  template <class T>
  requires std::is_same_v<S, double> BasicCompassSystem<T> with_parameter_as(
      const std::string& name, const T& v)
  const {
    BasicCompassSystemConfig<T> c = cfg_.template as<T>();
    *compass_detail::parameter_slot(c, name) = v;
    compass_detail::check_controller_parameter(name, value_of(v));
    return BasicCompassSystem<T>(c);
  }
  const BasicCompassParams<S>& model() const { return cfg_.model; }
  int num_guards() const { return static_cast<int>(specs_->size()); }
  const GuardSpec& guard(int i) const { return (*specs_)[i]; }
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
    const T fall = -math::cos(x[0] - param_cast<T>(cfg_.model.slope));
    if (!is_swc()) return {x[0] + x[1] - param_cast<T>(2.0 * cfg_.model.slope), fall, T(-1.0)};
    return {x[0] - param_cast<T>(cfg_.qbar), -x[0] - param_cast<T>(cfg_.qbar), fall};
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
    if (cfg_.reset == ResetKind::None) return x;
    State4<T> y = cfg_.reset == ResetKind::Ideal ? compass::mirror_reset(cfg_.model, x)
                                                 : compass::impact_reset(cfg_.model, x);
    if (cfg_.controller == ControllerKind::SwcExact)
      y = control::exact_zeroing_projection(cfg_.model, y);
    return y;
  }

  /// Whether the loop conserves H0 (swc::ConservativeSystem): passive, mirror reset, level
  /// ground.
  bool conserves_energy() const {
    return cfg_.controller == ControllerKind::None && cfg_.reset == ResetKind::Ideal &&
           value_of(cfg_.model.slope) == 0.0;
  }
  /// H0 = kinetic + potential energy (compass::energy) [J].
  template <class T>
  T energy(const State4<T>& x) const {
    return compass::energy(cfg_.model, x);
  }
  /// lambda_a lambda_b of the multiplier pair besides lambda_E on an energy level: -1, the
  /// mirror R being anti-symplectic.
  double energy_pair_product() const { return -1.0; }

 private:
  Config cfg_;
  const std::vector<GuardSpec>* specs_;  ///< static, per controller (compass_detail::guard_specs)
};
using CompassSystem = BasicCompassSystem<double>;

}  // namespace swc
