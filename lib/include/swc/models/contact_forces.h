// swc/models/contact_forces.h — the ground reaction at the stance foot during single support.
//
// The stance foot is a pin at the origin. The only external forces on the robot are gravity and
// the ground reaction F at that pin (the hip torque is internal), so Newton's law for the whole
// robot gives
//   F = sum_i m_i a_i + (m1 + 2 m2) g e_y,
// with the accelerations of the three point masses (docs/derivation.md §1; e(q) = (sin q, cos q),
// e'(q) = (cos q, -sin q), d^2/dt^2 [c e(q)] = c (e'(q) qdd - e(q) qd^2)):
//   hip        r_h = L e(q1)
//   stance m2  r_s = (L - b) e(q1)
//   swing  m2  r_w = L e(q1) - b e(q2)
//   =>  sum m a = [m1 L + m2 (L - b) + m2 L] (e'(q1) qdd1 - e(q1) qd1^2)
//                 - m2 b (e'(q2) qdd2 - e(q2) qd2^2).
// qdd comes from the equations of motion with the hip torque tau (models/compass.h), so F depends
// on the controller through qdd only. F is resolved along the ground normal n = (sin s, cos s) and
// the ground tangent t = (cos s, -sin s) (downhill, +x on level ground), s = slope:
//   F_n = F . n  (the foot stays on the ground only if F_n >= 0),
//   F_t = F . t  (no slip needs |F_t| <= mu F_n, Coulomb friction coefficient mu).
//
// Check (inverted point pendulum: m2 -> 0, tau = 0, level ground, qdd1 = (g/L) sin q1):
//   F_n = m1 cos q1 (g cos q1 - L qd1^2),  F_t = m1 sin q1 (g cos q1 - L qd1^2),
// so the normal force turns negative when the centripetal need m1 L qd1^2 exceeds m1 g cos q1,
// and |F_t| / F_n = |tan q1| while F_n > 0.
// On the SWC manifold at q1 = 0 (q2 = 0, qd2 = -qd1 = -w) the vertical accelerations do not
// involve qdd: F_n = (m1 + 2 m2) g - [m1 L + 2 m2 (L - b)] w^2 for any tau.
//
// At an impact the reaction is impulsive; its impulse (normal and tangential) and the lift-off
// velocity of the trailing foot are in compass::impact_report (models/compass_impact.h).
//
//   const auto f = compass::contact_force(P, x, tau);   // f.normal, f.tangent [N]
//   bool ok = f.normal >= 0 && std::abs(f.tangent) <= mu * f.normal;
//
// Templates on the scalar type T; sin and cos through swc::math.
#pragma once

#include <array>
#include <cmath>

#include "swc/core/math.h"
#include "swc/models/compass.h"

namespace swc::compass {

template <class T>
struct ContactForce {
  T normal;   ///< F . n [N], along the ground normal; >= 0 while the foot is pressed on the ground
  T tangent;  ///< F . t [N], along the ground, positive downhill (+x on level ground)
};

/// The ground reaction F = sum m a + (m1 + 2 m2) g e_y in world axes (x, y) [N], for the state x
/// and hip torque tau (generalised force (-tau, tau)).
template <class T>
std::array<T, 2> ground_reaction_xy(const CompassParams& P, const State4<T>& x, const T& tau) {
  const auto qdd = accelerations(P, x, tau);
  T s1, c1, s2, c2;
  math::sincos(x[0], s1, c1);
  math::sincos(x[1], s2, c2);
  const T A = T(P.m1 * P.L + P.m2 * (P.L - P.b) + P.m2 * P.L);
  const T B = T(P.m2 * P.b);
  const T w1 = x[2] * x[2], w2 = x[3] * x[3];
  // d^2/dt^2 e(q) = e'(q) qdd - e(q) qd^2 = (cos q qdd - sin q qd^2, -sin q qdd - cos q qd^2)
  const T ax1 = c1 * qdd[0] - s1 * w1, ay1 = -s1 * qdd[0] - c1 * w1;
  const T ax2 = c2 * qdd[1] - s2 * w2, ay2 = -s2 * qdd[1] - c2 * w2;
  const T Fx = A * ax1 - B * ax2;
  const T Fy = A * ay1 - B * ay2 + T((P.m1 + 2.0 * P.m2) * P.g);
  return {Fx, Fy};
}

/// The ground reaction resolved along the ground normal and tangent (see the top of this header).
template <class T>
ContactForce<T> contact_force(const CompassParams& P, const State4<T>& x, const T& tau) {
  const auto F = ground_reaction_xy(P, x, tau);
  const double sn = std::sin(P.slope), cs = std::cos(P.slope);
  return {F[0] * T(sn) + F[1] * T(cs), F[0] * T(cs) - F[1] * T(sn)};
}

/// The total linear momentum sum m_i v_i in world axes [kg m/s] (its rate minus the weight is the
/// ground reaction; used to cross-check ground_reaction_xy).
template <class T>
std::array<T, 2> linear_momentum(const CompassParams& P, const State4<T>& x) {
  const T A = T(P.m1 * P.L + P.m2 * (P.L - P.b) + P.m2 * P.L);
  const T B = T(P.m2 * P.b);
  return {A * math::cos(x[0]) * x[2] - B * math::cos(x[1]) * x[3],
          -A * math::sin(x[0]) * x[2] + B * math::sin(x[1]) * x[3]};
}

/// On the SWC manifold at q = 0 with reduced momentum p_c: the normal force turns negative for
/// |p_c| above  M_c sqrt((m1 + 2 m2) g / (m1 L + 2 m2 (L - b)))  (level ground).
inline double contact_loss_momentum_at_top(const CompassParams& P) {
  return P.Mc() * std::sqrt((P.m1 + 2.0 * P.m2) * P.g / (P.m1 * P.L + 2.0 * P.m2 * (P.L - P.b)));
}

}  // namespace swc::compass
