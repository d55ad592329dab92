// swc/multibody/energy.h — kinetic and gravitational potential energy of a tree.
//
//   kinetic_energy(model, q, qd)  T = 1/2 sum_i v_i . I_i v_i  [J]  (body by body, RBDA eq. 2.67;
//                                 equals 1/2 qd^T M(q) qd with M from crba.h)
//   gravity_potential(model, q)   V = -sum_i m_i gravity . c_i  [J], c_i the world position of body
//                                 i's centre of mass: zero when every centre of mass is at the
//                                 world origin's height; dV/dq = gravity_forces (rnea.h).
// q, qd (N). The total mass is total_mass(model) (tree.h).
//
// Usage:  const double E = kinetic_energy(model, q, qd) + gravity_potential(model, q);
#pragma once

#include "swc/multibody/kinematics.h"

namespace swc::multibody {

template <class T, class S, int N>
T kinetic_energy(const Model<S, N>& model, const Vector<T, N>& q, const Vector<T, N>& qd) {
  Data<T, N> d;
  forward_kinematics(model, q, qd, d);
  T twice = dot(d.v[0], body_inertia<T>(model.bodies[0]) * d.v[0]);
  for (int i = 1; i < N; ++i) twice = twice + dot(d.v[i], body_inertia<T>(model.bodies[i]) * d.v[i]);
  return T(0.5) * twice;
}

template <class T, class S, int N>
T gravity_potential(const Model<S, N>& model, const Vector<T, N>& q) {
  Data<T, N> d;
  forward_kinematics(model, q, zero_vector<T, N>(), d);
  const Vec3<T> g = detail::cast<T>(model.gravity);
  T mgc = T(0.0);
  for (int i = 0; i < N; ++i) {
    const Body<S>& b = model.bodies[i];
    mgc = mgc + param_cast<T>(b.mass) * dot(g, point_position(model, d, i, b.com));
  }
  return -mgc;
}

}  // namespace swc::multibody
