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
#include <vector>

#include "swc/core/error.h"
#include "swc/core/math.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"

namespace swc {

struct RimlessWheelParams {
  double l = 1.0;         ///< spoke length [m], > 0
  double alpha = 0.3927;  ///< half the angle between spokes [rad], 0 < alpha < pi/2
  double gamma = 0.08;    ///< slope [rad], 0 <= gamma < pi/2
  double g = 9.81;        ///< gravity [m/s^2], > 0
  void validate() const {
    require(l > 0.0 && std::isfinite(l), "l", l, "l > 0 [m]");
    require(alpha > 0.0 && alpha < 1.5707963267948966, "alpha", alpha, "0 < alpha < pi/2 [rad]");
    require(gamma >= 0.0 && gamma < 1.5707963267948966, "gamma", gamma, "0 <= gamma < pi/2 [rad]");
    require(g > 0.0 && std::isfinite(g), "g", g, "g > 0 [m/s^2]");
  }
};

class RimlessWheel {
 public:
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 2;

  explicit RimlessWheel(const RimlessWheelParams& p) : p_(p) { p_.validate(); }
  const RimlessWheelParams& params() const { return p_; }

  /// Named parameters (swc::ParametrisedSystem): "l", "alpha", "gamma", "g".
  std::vector<std::string> parameter_names() const { return {"l", "alpha", "gamma", "g"}; }
  /// @throws swc::InvalidArgument for a name not in parameter_names().
  double parameter(const std::string& name) const {
    RimlessWheelParams q = p_;
    return *slot(q, name);
  }
  /// A copy with parameter `name` set to v, validated.
  /// @throws swc::InvalidArgument naming the parameter (unknown name or value out of range).
  RimlessWheel with_parameter(const std::string& name, double v) const {
    RimlessWheelParams q = p_;
    *slot(q, name) = v;
    return RimlessWheel(q);
  }

  int num_guards() const { return 2; }
  const GuardSpec& guard(int i) const { return specs_[i]; }
  template <class T>
  std::array<T, 2> rhs(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[1], T(p_.g / p_.l) * math::sin(x[0])};
  }
  template <class T>
  std::array<T, 2> guards(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0] - T(p_.gamma + p_.alpha), T(p_.gamma - p_.alpha) - x[0]};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int /*i*/, const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0] - T(2.0 * p_.alpha), T(std::cos(2.0 * p_.alpha)) * x[1]};
  }

  /// K = (4 g / l) sin gamma sin alpha.
  double energy_gain() const { return 4.0 * p_.g / p_.l * std::sin(p_.gamma) * std::sin(p_.alpha); }
  /// omega* = sqrt(K) / sin(2 alpha), the pre-impact rate of the period-one gait.
  double fixed_point_omega() const { return std::sqrt(energy_gain()) / std::sin(2.0 * p_.alpha); }
  /// The pre-impact state (gamma + alpha, omega*) of the period-one gait.
  std::array<double, 2> fixed_point() const { return {p_.gamma + p_.alpha, fixed_point_omega()}; }
  /// cos^2(2 alpha): the nontrivial multiplier.
  double multiplier() const { return square_(std::cos(2.0 * p_.alpha)); }
  /// True when the gait passes the vertical after impact (see the top of this header).
  bool gait_exists() const {
    const double c = std::cos(2.0 * p_.alpha), w = fixed_point_omega();
    return p_.gamma >= p_.alpha ||
           c * c * w * w > 2.0 * p_.g / p_.l * (1.0 - std::cos(p_.gamma - p_.alpha));
  }

 private:
  static double square_(double v) { return v * v; }
  static double* slot(RimlessWheelParams& q, const std::string& name) {
    if (name == "l") return &q.l;
    if (name == "alpha") return &q.alpha;
    if (name == "gamma") return &q.gamma;
    if (name == "g") return &q.g;
    throw InvalidArgument("parameter = \"" + name +
                          "\" is invalid: expected one of l, alpha, gamma, g (rimless wheel)");
  }
  RimlessWheelParams p_;
  GuardSpec specs_[2] = {
      {"heelstrike", Direction::Rising, GuardAction::Reset, Termination::Fell},
      {"rollback", Direction::Rising, GuardAction::Terminate, Termination::Fell}};
};

}  // namespace swc
