// swc/models/compass.h — the compass-like biped of Hyon & Emura, Fig. 2, on a slope.
//
// Model. A hip point mass m1 and, on each massless leg of length L, a point mass m2 at distance b
// below the hip (0 < b <= L). Gravity g acts along -y. The ground is a straight line through the
// stance foot, descending by `slope` radians in the walking direction +x (slope = 0: level ground,
// the paper's case). Units: kg, m, s, rad.
//
// Coordinates (radians, measured from the upward vertical, positive towards +x):
//   q1  absolute angle of the stance leg (the hip is at  L (sin q1, cos q1) from the stance foot),
//   q2  absolute angle of the swing leg  (the swing foot is at hip - L (sin q2, cos q2)).
// Two state forms, both as std::array<T, 4>:
//   x = (q1, q2, qd1, qd2)      velocity form,
//   z = (q1, q2, p1,  p2)       canonical form, p = M(q) qd.
//
// Derived from first principles (docs/derivation.md):
//   M(q) = [ (m1+m2) L^2 + m2 (L-b)^2     -m2 b L cos(q1-q2) ]
//          [ -m2 b L cos(q1-q2)            m2 b^2            ]
//   U(q) = (m1 + 2 m2) g L cos q1 - m2 g b (cos q1 + cos q2)                       (paper eq. 8)
//   H0   = 1/2 p^T M(q)^-1 p + U(q)                                               (paper eq. 6)
// The paper prints M11 = (m1+2m2) L^2 + m2 (L-b)^2, which counts the swing mass's m2 L^2 twice;
// U agrees with eq. (8).
//
// Hip torque. tau is the torque the hip actuator applies to the swing leg, positive in the +q
// direction; its reaction -tau acts on the stance leg. The generalised force is Q = (-tau, +tau),
// i.e. eq. (5) with u1 = -tau and H1 = q1 - q2. With this sign the PD law of eq. (22),
// tau = -Kp y - Kd ydot, is stabilising; with the literal sign of eq. (5) it is not (see the doc).
//
// Every function is a template on the scalar type T (double, ceres::Jet, xsimd::batch) and
// branch-free in the state; sin and cos go through swc::math (core/math.h).
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "swc/core/math.h"
#include "swc/core/scalar.h"

namespace swc {

/// Constant parameters of the compass biped. Mutable workspace never lives here. The scalar S is
/// double, or a ceres::Jet when a parameter carries derivatives (exact parameter derivatives in
/// continuation: CompassSystem::with_parameter_as); the physics takes them through param_cast.
template <class S = double>
struct BasicCompassParams {
  S m1 = S(2.0);     ///< hip mass [kg], > 0
  S m2 = S(1.2);     ///< mass on each leg [kg], > 0
  S L = S(0.4);      ///< leg length [m], > 0
  S b = S(0.2);      ///< distance of each leg mass below the hip [m], 0 < b <= L
  S g = S(9.81);     ///< gravity [m/s^2], > 0
  S slope = S(0.0);  ///< ground slope [rad], downhill in +x, |slope| < pi/4

  /// Throws swc::InvalidArgument naming the first offending parameter, its value and the
  /// expected range. Non-finite values are rejected. (A Jet's value part is checked.)
  void validate() const;

  /// The value parts (the parameters themselves for S = double).
  BasicCompassParams<double> values() const {
    return {value_of(m1), value_of(m2), value_of(L), value_of(b), value_of(g), value_of(slope)};
  }
  /// The same parameters on another scalar (a Jet with zero derivative, for S = double).
  template <class R>
  BasicCompassParams<R> as() const {
    return {R(m1), R(m2), R(L), R(b), R(g), R(slope)};
  }

  /// M_c = M11 - M22 = (m1 + 2 m2) L^2 - 2 m2 b L: the constant inertia of the SWC zero
  /// dynamics (Prop. 3.1; the paper prints (m1 + m2) L^2 - 2 m2 b L).
  S Mc() const { return (m1 + 2.0 * m2) * L * L - 2.0 * m2 * b * L; }
  /// G = (m1 + 2 m2) g L: the gravity coefficient of the zero dynamics, U_c(q) = G cos q.
  S Gc() const { return (m1 + 2.0 * m2) * g * L; }
};
using CompassParams = BasicCompassParams<double>;

template <>
void BasicCompassParams<double>::validate() const;  // lib/src/models/compass.cc
template <class S>
void BasicCompassParams<S>::validate() const {
  values().validate();
}

template <class T>
using State4 = std::array<T, 4>;

/// The symmetric 2x2 mass matrix, stored by its three distinct entries.
template <class T>
struct Mass2 {
  T m11, m12, m22;
  T det() const { return m11 * m22 - m12 * m12; }
  /// Solves M v = r (Cramer's rule; M is symmetric positive definite: b > 0).
  std::array<T, 2> solve(const T& r1, const T& r2) const {
    const T d = det();
    return {(m22 * r1 - m12 * r2) / d, (m11 * r2 - m12 * r1) / d};
  }
  std::array<T, 2> mul(const T& v1, const T& v2) const {
    return {m11 * v1 + m12 * v2, m12 * v1 + m22 * v2};
  }
};

namespace compass {

/// M(q) from c12 = cos(q1 - q2): M depends on q only through it.
template <class T, class S>
Mass2<T> mass_matrix_of_cos(const BasicCompassParams<S>& P, const T& c12) {
  const S a = P.L - P.b;
  return {param_cast<T>((P.m1 + P.m2) * P.L * P.L + P.m2 * a * a),
          param_cast<T>(-P.m2 * P.b * P.L) * c12, param_cast<T>(P.m2 * P.b * P.b)};
}

/// M(q).
template <class T, class S>
Mass2<T> mass_matrix(const BasicCompassParams<S>& P, const T& q1, const T& q2) {
  return mass_matrix_of_cos(P, math::cos(q1 - q2));
}

/// U(q), eq. (8).
template <class T, class S>
T potential(const BasicCompassParams<S>& P, const T& q1, const T& q2) {
  return param_cast<T>((P.m1 + 2.0 * P.m2) * P.g * P.L) * math::cos(q1) -
         param_cast<T>(P.m2 * P.g * P.b) * (math::cos(q1) + math::cos(q2));
}

/// dU/dq from s1 = sin q1, s2 = sin q2.
template <class T, class S>
std::array<T, 2> potential_gradient_of_sin(const BasicCompassParams<S>& P, const T& s1,
                                           const T& s2) {
  const S G1 = (P.m1 + 2.0 * P.m2) * P.g * P.L - P.m2 * P.g * P.b;
  return {param_cast<T>(-G1) * s1, param_cast<T>(P.m2 * P.g * P.b) * s2};
}

/// dU/dq.
template <class T, class S>
std::array<T, 2> potential_gradient(const BasicCompassParams<S>& P, const T& q1, const T& q2) {
  return potential_gradient_of_sin(P, math::sin(q1), math::sin(q2));
}

/// Kinetic energy 1/2 qd^T M qd.
template <class T, class S>
T kinetic_energy(const BasicCompassParams<S>& P, const State4<T>& x) {
  const Mass2<T> M = mass_matrix(P, x[0], x[1]);
  return T(0.5) * (M.m11 * x[2] * x[2] + T(2.0) * M.m12 * x[2] * x[3] + M.m22 * x[3] * x[3]);
}

/// H0 = T + U (eq. 6), from the velocity form.
template <class T, class S>
T energy(const BasicCompassParams<S>& P, const State4<T>& x) {
  return kinetic_energy(P, x) + potential(P, x[0], x[1]);
}

/// Velocity form -> canonical form: p = M(q) qd.
template <class T, class S>
State4<T> to_canonical(const BasicCompassParams<S>& P, const State4<T>& x) {
  const auto p = mass_matrix(P, x[0], x[1]).mul(x[2], x[3]);
  return {x[0], x[1], p[0], p[1]};
}

/// Canonical form -> velocity form: qd = M(q)^-1 p.
template <class T, class S>
State4<T> to_velocity(const BasicCompassParams<S>& P, const State4<T>& z) {
  const auto v = mass_matrix(P, z[0], z[1]).solve(z[2], z[3]);
  return {z[0], z[1], v[0], v[1]};
}

/// The velocity-dependent and gravity terms h(q, qd) of  M qdd + h = Q:
///   h1 = -k sin(q1-q2) qd2^2 + dU/dq1,   h2 = k sin(q1-q2) qd1^2 + dU/dq2,   k = m2 b L.
/// From s12 = sin(q1 - q2), s1 = sin q1, s2 = sin q2 (bias_forces_of_sin), or computed
/// (bias_forces).
template <class T, class S>
std::array<T, 2> bias_forces_of_sin(const BasicCompassParams<S>& P, const State4<T>& x,
                                    const T& s12, const T& s1, const T& s2) {
  const T ks = param_cast<T>(P.m2 * P.b * P.L) * s12;
  const auto dU = potential_gradient_of_sin(P, s1, s2);
  return {-ks * x[3] * x[3] + dU[0], ks * x[2] * x[2] + dU[1]};
}
template <class T, class S>
std::array<T, 2> bias_forces(const BasicCompassParams<S>& P, const State4<T>& x) {
  return bias_forces_of_sin(P, x, math::sin(x[0] - x[1]), math::sin(x[0]), math::sin(x[1]));
}

/// Accelerations qdd for hip torque tau (generalised force (-tau, tau)). The three angles' sin
/// and cos (q1 - q2, q1, q2) come from one interleaved kernel call (math::sincos_n: the same
/// bits as the separate calls of mass_matrix and bias_forces, in less time).
template <class T, class S>
std::array<T, 2> accelerations(const BasicCompassParams<S>& P, const State4<T>& x, const T& tau) {
  std::array<T, 3> s, c;
  math::sincos_n(std::array<T, 3>{x[0] - x[1], x[0], x[1]}, s, c);
  const Mass2<T> M = mass_matrix_of_cos(P, c[0]);
  const auto h = bias_forces_of_sin(P, x, s[0], s[1], s[2]);
  return M.solve(-tau - h[0], tau - h[1]);
}

/// The flow in velocity form: dx/dt = (qd1, qd2, qdd1, qdd2).
template <class T, class S>
State4<T> flow(const BasicCompassParams<S>& P, const State4<T>& x, const T& tau) {
  const auto a = accelerations(P, x, tau);
  return {x[2], x[3], a[0], a[1]};
}

/// Hamilton's equations in canonical form (eq. 5): qdot = M^-1 p,
///   pdot = -dH0/dq + Q,  dH0/dq1 = -k s qd1 qd2 + dU/dq1,  dH0/dq2 = k s qd1 qd2 + dU/dq2.
template <class T, class S>
State4<T> flow_canonical(const BasicCompassParams<S>& P, const State4<T>& z, const T& tau) {
  const Mass2<T> M = mass_matrix(P, z[0], z[1]);
  const auto v = M.solve(z[2], z[3]);
  const T ks = param_cast<T>(P.m2 * P.b * P.L) * math::sin(z[0] - z[1]);
  const auto dU = potential_gradient(P, z[0], z[1]);
  return {v[0], v[1], ks * v[0] * v[1] - dU[0] - tau, -ks * v[0] * v[1] - dU[1] + tau};
}

/// Output of SWC, eq. (11): y = q1 + q2, and its rate.
template <class T>
T output_y(const State4<T>& x) {
  return x[0] + x[1];
}
template <class T>
T output_ydot(const State4<T>& x) {
  return x[2] + x[3];
}

/// The momentum of the zero dynamics, p_c = p1 + p2: the angular momentum about the stance foot.
/// On y = ydot = 0 it equals M_c qd1.
template <class T, class S>
T reduced_momentum(const BasicCompassParams<S>& P, const State4<T>& x) {
  const auto p = mass_matrix(P, x[0], x[1]).mul(x[2], x[3]);
  return p[0] + p[1];
}

/// The controlled Hamiltonian of Prop. 3.1 evaluated on the full state:
///   H_c = p_c^2 / (2 M_c) + G cos q1,  p_c = p1 + p2.
/// It is constant along the exactly SWC-controlled flow between leg exchanges.
template <class T, class S>
T controlled_energy(const BasicCompassParams<S>& P, const State4<T>& x) {
  const T pc = reduced_momentum(P, x);
  return pc * pc / param_cast<T>(2.0 * P.Mc()) + param_cast<T>(P.Gc()) * math::cos(x[0]);
}

/// Height of the swing foot above the ground line, measured along the ground normal:
///   h = L (cos(q1 - slope) - cos(q2 - slope)).
/// Zero at touchdown q1 + q2 = 2 slope and at legs-together q1 = q2.
template <class T, class S>
T swing_foot_height(const BasicCompassParams<S>& P, const State4<T>& x) {
  return param_cast<T>(P.L) *
         (math::cos(x[0] - param_cast<T>(P.slope)) - math::cos(x[1] - param_cast<T>(P.slope)));
}

/// Height of the hip above the ground line along its normal, L cos(q1 - slope). The robot has
/// fallen when it reaches 0.
template <class T, class S>
T hip_height(const BasicCompassParams<S>& P, const State4<T>& x) {
  return param_cast<T>(P.L) * math::cos(x[0] - param_cast<T>(P.slope));
}

}  // namespace compass
}  // namespace swc
