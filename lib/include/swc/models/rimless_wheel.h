// swc/models/rimless_wheel.h — the rimless wheel on a slope: a hybrid system whose periodic orbit
// and multipliers are known in closed form (McGeer 1990; Coleman, Chatterjee & Ruina 1997).
//
// Model. A point mass at the hub on massless spokes of length l, neighbouring spokes 2 alpha apart
// (0 < alpha < pi/2; an integer number of spokes is not needed for the return map), rolling
// without slip downhill on a slope of angle gamma (0 <= gamma < pi/2) under gravity g. Units: m,
// s, rad.
//
// State x = (phi, omega): phi the angle of the stance spoke from the upward vertical, positive
// downhill (the hub is at l (sin phi, cos phi) from the stance foot, x downhill along the
// horizontal), omega = dphi/dt. In single support the hub is an inverted pendulum:
//   dphi/dt = omega,   domega/dt = (g / l) sin phi.
// The slope's upward normal is at angle gamma from the vertical, so the two spokes adjacent to
// the stance one touch the ground when the stance spoke is alpha away from the normal.
// Guards:
//   0 "heelstrike":  g0 = phi - (gamma + alpha), Rising: the leading spoke touches down.
//   1 "rollback":    g1 = (gamma - alpha) - phi, Rising, terminal: the trailing spoke touches
//                    down again (the wheel rolls back; Termination::Fell).
// Reset at heel strike (plastic, no slip, no bounce; the new contact takes an impulse through the
// new foot, so angular momentum about it is conserved): m l^2 omega+ = m l^2 cos(2 alpha) omega-
// (the hub velocity's component along the new spoke is lost), and the new stance spoke is the
// leading one:
//   R(phi, omega) = (phi - 2 alpha, cos(2 alpha) omega).
//
// Closed form (derived here). Energy along the stance phase: omega^2/2 + (g/l) cos phi = const,
// so from phi+ = gamma - alpha to phi- = gamma + alpha
//   omega-^2 = omega+^2 + (2 g / l)(cos(gamma - alpha) - cos(gamma + alpha))
//            = omega+^2 + (4 g / l) sin gamma sin alpha.
// With c = cos(2 alpha) the pre-impact return map on the section phi = gamma + alpha is
//   P(omega) = sqrt(c^2 omega^2 + K),   K = (4 g / l) sin gamma sin alpha,
// with the fixed point omega*^2 = K / (1 - c^2), i.e. omega* = sqrt(K) / sin(2 alpha), and
//   P'(omega*) = c^2 omega* / P(omega*) = c^2 = cos^2(2 alpha).
// The orbit exists when the wheel passes the vertical after the impact: for gamma < alpha,
//   c^2 omega*^2 > (2 g / l)(1 - cos(gamma - alpha)).
// Multipliers: the 2-D section map (phi, omega) -> (phi-, omega-) has {cos^2(2 alpha), 0} (0: the
// image lies on phi = gamma + alpha); the full-state monodromy has {1 (flow), cos^2(2 alpha)}, and
// its determinant is det(DR) (gdot+ / gdot-) det(Phi) = c (c omega* / omega*) 1 = c^2 (Liouville:
// det Phi = 1 for the area-preserving pendulum flow; gdot = omega).
// Period: T = int_{gamma-alpha}^{gamma+alpha} dphi / omega(phi),
//   omega(phi) = sqrt(c^2 omega*^2 + (2 g / l)(cos(gamma - alpha) - cos phi)).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/math.h"
#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"

namespace swc {

/// The parameters, on the scalar S: double, or a ceres::Jet when a parameter carries derivatives
/// (BasicRimlessWheel::with_parameter_as).
template <class S = double>
struct BasicRimlessWheelParams {
  S l = S(1.0);         ///< spoke length [m], > 0
  S alpha = S(0.3927);  ///< half the angle between spokes [rad], 0 < alpha < pi/2
  S gamma = S(0.08);    ///< slope [rad], 0 <= gamma < pi/2
  S g = S(9.81);        ///< gravity [m/s^2], > 0
  /// Checks the values (the value part of a Jet); throws swc::InvalidArgument naming the first bad
  /// one.
  void validate() const {
    const double lv = value_of(l), av = value_of(alpha), gv = value_of(gamma), gg = value_of(g);
    require(lv > 0.0 && std::isfinite(lv), "l", lv, "l > 0 [m]");
    require(av > 0.0 && av < 1.5707963267948966, "alpha", av, "0 < alpha < pi/2 [rad]");
    require(gv >= 0.0 && gv < 1.5707963267948966, "gamma", gv, "0 <= gamma < pi/2 [rad]");
    require(gg > 0.0 && std::isfinite(gg), "g", gg, "g > 0 [m/s^2]");
  }
};
using RimlessWheelParams = BasicRimlessWheelParams<double>;

/// The rimless wheel with parameters on S (see the top of this header); RimlessWheel is S =
/// double. The physics is written once: constants enter as param_cast<T>(p) (core/scalar.h), so
/// a Jet parameter's derivative flows into a Jet run of the same Jet type and only its value
/// into double (or other) evaluations.
template <class S = double>
class BasicRimlessWheel {
 public:
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 2;
  using Params = BasicRimlessWheelParams<S>;

  explicit BasicRimlessWheel(const Params& p) : p_(p) { p_.validate(); }
  const Params& params() const { return p_; }

  /// Named parameters (swc::ParametrisedSystem): "l", "alpha", "gamma", "g".
  std::vector<std::string> parameter_names() const { return {"l", "alpha", "gamma", "g"}; }
  /// @throws swc::InvalidArgument for a name not in parameter_names().
  S parameter(const std::string& name) const {
    Params q = p_;
    return *slot(q, name);
  }
  /// A copy with parameter `name` set to v, validated.
  /// @throws swc::InvalidArgument naming the parameter (unknown name or value out of range).
  BasicRimlessWheel with_parameter(const std::string& name, const S& v) const {
    Params q = p_;
    *slot(q, name) = v;
    return BasicRimlessWheel(q);
  }
  /// The same wheel with its parameters on T and parameter `name` = v (swc::JetParametrisedSystem):
  /// with T a Jet whose last direction is the parameter, one Jet run gives the derivatives in
  /// the state and in the parameter at once.
  template <class T>
  requires std::is_same_v<S, double> BasicRimlessWheel<T> with_parameter_as(const std::string& name,
                                                                            const T& v)
  const {
    BasicRimlessWheelParams<T> q{T(p_.l), T(p_.alpha), T(p_.gamma), T(p_.g)};
    *BasicRimlessWheel<T>::slot(q, name) = v;
    return BasicRimlessWheel<T>(q);
  }

  int num_guards() const { return 2; }
  const GuardSpec& guard(int i) const { return specs_[i]; }
  template <class T>
  std::array<T, 2> rhs(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[1], param_cast<T>(p_.g / p_.l) * math::sin(x[0])};
  }
  template <class T>
  std::array<T, 2> guards(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0] - param_cast<T>(p_.gamma + p_.alpha), param_cast<T>(p_.gamma - p_.alpha) - x[0]};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int /*i*/, const T& /*t*/, const std::array<T, 2>& x) const {
    using std::cos;
    return {x[0] - param_cast<T>(S(2.0) * p_.alpha), param_cast<T>(cos(S(2.0) * p_.alpha)) * x[1]};
  }

  /// K = (4 g / l) sin gamma sin alpha.
  double energy_gain() const requires std::is_same_v<S, double> {
    return 4.0 * p_.g / p_.l * std::sin(p_.gamma) * std::sin(p_.alpha);
  }
  /// omega* = sqrt(K) / sin(2 alpha), the pre-impact rate of the period-one gait.
  double fixed_point_omega() const requires std::is_same_v<S, double> {
    return std::sqrt(energy_gain()) / std::sin(2.0 * p_.alpha);
  }
  /// The pre-impact state (gamma + alpha, omega*) of the period-one gait.
  std::array<double, 2> fixed_point() const requires std::is_same_v<S, double> {
    return {p_.gamma + p_.alpha, fixed_point_omega()};
  }
  /// cos^2(2 alpha): the nontrivial multiplier.
  double multiplier() const requires std::is_same_v<S, double> {
    return square_(std::cos(2.0 * p_.alpha));
  }
  /// True when the gait passes the vertical after impact (see the top of this header).
  bool gait_exists() const requires std::is_same_v<S, double> {
    const double c = std::cos(2.0 * p_.alpha), w = fixed_point_omega();
    return p_.gamma >= p_.alpha ||
           c * c * w * w > 2.0 * p_.g / p_.l * (1.0 - std::cos(p_.gamma - p_.alpha));
  }

 private:
  template <class>
  friend class BasicRimlessWheel;
  static double square_(double v) { return v * v; }
  static S* slot(Params& q, const std::string& name) {
    if (name == "l") return &q.l;
    if (name == "alpha") return &q.alpha;
    if (name == "gamma") return &q.gamma;
    if (name == "g") return &q.g;
    throw InvalidArgument("parameter = \"" + name +
                          "\" is invalid: expected one of l, alpha, gamma, g (rimless wheel)");
  }
  Params p_;
  GuardSpec specs_[2] = {
      {"heelstrike", Direction::Rising, GuardAction::Reset, Termination::Fell},
      {"rollback", Direction::Rising, GuardAction::Terminate, Termination::Fell}};
};
using RimlessWheel = BasicRimlessWheel<double>;

}  // namespace swc
