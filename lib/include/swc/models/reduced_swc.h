// swc/models/reduced_swc.h — the reduced SWC model of Proposition 3.1.
//
// Under exact output zeroing of y = q1 + q2 (eq. 11) the compass biped moves on q2 = -q1,
// qd2 = -qd1, and its zero dynamics is the 1-DOF Hamiltonian system in (q, p) = (q1, p1 + p2):
//   H_c(q, p) = p^2 / (2 M_c) + G cos q,      M_c = (m1 + 2 m2) L^2 - 2 m2 b L,
//   qdot = p / M_c,   pdot = G sin q,         G = (m1 + 2 m2) g L.                     (eq. 13)
// The hip torque is internal, so p = p1 + p2 (the angular momentum about the stance foot) only
// feels gravity; this is why M_c is constant. The paper prints M_c = (m1 + m2) L^2 - 2 m2 b L.
//
// The origin is a saddle with separatrix p^2 = 2 M_c G (1 - cos q); the paper prints
// (1 + cos q) in Theorem 3.1, which does not pass through the saddle. Above the separatrix
// (region M_i1) the robot walks over the top; below (M_i2) it rocks back.
//
// Resets at the exchange |q| = qbar (eq. 12):
//   ideal R:     (q, p) -> (-q, p)
//   impact R1:   (q, p) -> (-q, cos(2 q) p)      (R1 on the manifold; cos(2 qbar) < 1 for qbar > 0)
#pragma once

#include <array>
#include <cmath>

#include "swc/models/compass.h"

namespace swc::reduced {

/// Constants of the reduced model, from the full model's parameters.
struct ReducedParams {
  double Mc;  ///< [kg m^2]
  double G;   ///< [N m]
  static ReducedParams from(const CompassParams& P) { return {P.Mc(), P.Gc()}; }
};

template <class T>
T hamiltonian(const ReducedParams& R, const T& q, const T& p) {
  return p * p / T(2.0 * R.Mc) + T(R.G) * math::cos(q);
}

/// d(q, p)/dt.
template <class T>
std::array<T, 2> flow(const ReducedParams& R, const std::array<T, 2>& s) {
  return {s[1] / T(R.Mc), T(R.G) * math::sin(s[0])};
}

/// |p| on the separatrix through the saddle at the origin: sqrt(2 M_c G (1 - cos q)).
inline double separatrix_momentum(const ReducedParams& R, double q) {
  return std::sqrt(2.0 * R.Mc * R.G * (1.0 - std::cos(q)));
}

template <class T>
std::array<T, 2> ideal_reset(const std::array<T, 2>& s) {
  return {-s[0], s[1]};
}

template <class T>
std::array<T, 2> impact_reset(const std::array<T, 2>& s) {
  return {-s[0], math::cos(T(2.0) * s[0]) * s[1]};
}

/// The full state on the zero-dynamics manifold with q1 = q, reduced momentum p.
template <class T>
State4<T> lift(const CompassParams& P, const T& q, const T& p) {
  const T qd = p / T(P.Mc());
  return {q, -q, qd, -qd};
}

/// (q1, p1 + p2) of a full state.
template <class T>
std::array<T, 2> project(const CompassParams& P, const State4<T>& x) {
  return {x[0], compass::reduced_momentum(P, x)};
}

}  // namespace swc::reduced
