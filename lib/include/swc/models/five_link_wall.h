// swc/models/five_link_wall.h — a vertical wall in front of the five-link robot
// (models/five_link.h): a compliant, frictionless, unilateral contact of Hunt-Crossley type on two
// points of the robot, the hip and the torso's centre of mass. Derivation: docs/speed-control.md
// section 10.
//
// Geometry: the wall is the vertical line x = X [m] (world frame, the trajectory's x: the first
// stance foot at 0), the robot in front of it (x < X). With the stance foot at world x_f, a point
// p of the robot (position p(q) relative to the stance foot, models/five_link.h) penetrates by
//   delta_p = x_f + p_x(q) - X   [m]   (> 0: inside the wall),
//   hip:        p_x = q3 sin q1,                   dp_x/dt = q3 cos q1 qd1 + sin q1 qd3,
//   torso CoM:  p_x = q3 sin q1 + c sin q5,         dp_x/dt = (hip) + c cos q5 qd5.
// Force law (Hunt & Crossley, J. Appl. Mech. 42, 1975: an elastic Hertz term with damping
// proportional to it), normal to the wall, on the robot along -x:
//   F_p = max(0, k delta^(3/2) (1 + alpha d(delta)/dt))   for delta > 0,   F_p = 0 otherwise,
//   k [N/m^(3/2)] > 0 the stiffness, alpha [s/m] >= 0 the damping.
// Properties: F_p = 0 at zero penetration and F_p is continuous in the state (the flow has no
// jump when a contact starts; the damping vanishes with delta, so there is no force step either);
// F_p >= 0 always (unilateral: the wall never pulls; the max() cuts the damping term when the
// point leaves fast); with alpha = 0 the contact is conservative with potential
// (2/5) k delta^(5/2); with alpha > 0 it dissipates: the work of a contact cycle is negative.
// Frictionless: the wall exerts no vertical force.
// Generalized force (the wall force's virtual work, F on the point along -x):
//   Q_wall = -sum_p F_p dp_x/dq,   dp_x/dq: hip (q3 cos q1, 0, sin q1, 0, 0),
//                                             torso CoM (q3 cos q1, 0, sin q1, 0, c cos q5);
// its moment about the stance foot (clockwise positive): sigma^T Q_wall = -sum_p F_p p_y(q)
// (p_y = q3 cos q1, resp. + c cos q5, the points' heights above the stance foot); its power
// qd^T Q_wall = -sum_p F_p dp_x/dt.
//
// Templates on T (double, ceres::Jet, swc::Batch<W>), branch-free in T.
//
//   const auto w = five_link_wall::contact(robot, wall, x_foot, q, qd);  // w.Q, w.force_x
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "swc/core/math.h"
#include "swc/core/scalar.h"
#include "swc/models/five_link.h"

namespace swc {

/// The wall's parameters. x = +infinity (the default) means no wall.
struct WallParams {
  double x = std::numeric_limits<double>::infinity();  ///< X: the wall's world position [m]
  double stiffness = 5.0e3;  ///< k [N/m^(3/2)], > 0 (a padded wall: 2.7 cm at 10 N)
  double damping = 20.0;     ///< alpha [s/m], >= 0 (nearly plastic at walking speeds)
  bool present() const { return x < std::numeric_limits<double>::infinity(); }
};

namespace five_link_wall {

/// The Hunt-Crossley normal force [N] (>= 0) for penetration delta [m] and its rate [m/s].
template <class T>
T contact_force(const WallParams& w, const T& delta, const T& delta_dot) {
  using std::sqrt;
  const T z(0.0);
  const auto inside = delta > z;
  const T d = select(inside, delta, z);
  const T root = sqrt(select(inside, delta, T(1.0)));  // no sqrt(0) (its derivative is infinite)
  const T f = T(w.stiffness) * d * root * (T(1.0) + T(w.damping) * delta_dot);
  return select(inside, select(f > z, f, z), z);
}

/// What the wall does at one state.
template <class T>
struct Contact {
  std::array<T, 2> penetration;  ///< hip, torso CoM [m] (> 0 inside)
  std::array<T, 2> force;        ///< F_p >= 0 on the hip, the torso CoM [N] (along -x)
  T force_x;                     ///< the wall's total force on the robot, world x (<= 0) [N]
  five_link::Vec5<T> Q;          ///< the generalized force Q_wall
  T moment;                      ///< sigma^T Q_wall: moment about the stance foot [N m]
  T power;                       ///< qd^T Q_wall [W] (<= 0 while the points move into the wall)
};

template <class T, class S>
Contact<T> contact(const BasicFiveLinkModel<S>& R, const WallParams& w, const T& x_foot,
                   const five_link::Vec5<T>& q, const five_link::Vec5<T>& qd) {
  const T c = param_cast<T>(R.params.c);
  T s1, c1, s5, c5;
  math::sincos(q[0], s1, c1);
  math::sincos(q[4], s5, c5);
  const T hx = q[2] * s1, hxd = q[2] * c1 * qd[0] + s1 * qd[2];
  const T tx = hx + c * s5, txd = hxd + c * c5 * qd[4];
  const T X(w.x);
  Contact<T> k;
  k.penetration = {x_foot + hx - X, x_foot + tx - X};
  k.force = {contact_force(w, k.penetration[0], hxd), contact_force(w, k.penetration[1], txd)};
  const T F = k.force[0] + k.force[1];
  k.force_x = -F;
  const T z(0.0);
  k.Q = {-F * q[2] * c1, z, -F * s1, z, -k.force[1] * c * c5};
  k.moment = k.Q[0] + k.Q[1] + k.Q[4];
  k.power = -(k.force[0] * hxd + k.force[1] * txd);
  return k;
}

}  // namespace five_link_wall
}  // namespace swc
