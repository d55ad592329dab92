// swc/multibody/centroidal.h — centre of mass and momenta of a tree, in world coordinates.
//
//   center_of_mass(model, q)                 c = sum m_i c_i / M                       [m]
//   com_velocity(model, q, qd)               dc/dt = sum m_i dc_i/dt / M               [m/s]
//   linear_momentum(model, q, qd)            p = sum m_i dc_i/dt = M dc/dt             [kg m/s]
//   angular_momentum_about(model, q, qd, P)  L_P = sum_i (c_i - P) x m_i dc_i/dt + R_i Ic_i R_i^T w_i
//                                            [kg m^2/s], P a fixed point in world coordinates;
//                                            computed as the sum of the bodies' spatial momenta
//                                            I_i v_i carried to the world frame (RBDA sec. 2.13),
//                                            then moved from the world origin to P.
// c_i: world position of body i's centre of mass, M = total_mass(model) > 0, R_i the body's
// orientation, w_i its angular velocity (world). q, qd (N).
//
// Usage:  const Vec3<double> Lc = angular_momentum_about(model, q, qd, center_of_mass(model, q));
#pragma once

#include "swc/multibody/kinematics.h"

namespace swc::multibody {

namespace detail {
/// sum m_i c_i (world) and sum m_i dc_i/dt, and the total mass, from one kinematics sweep.
template <class T, class S, int N>
void mass_moments(const Model<S, N>& model, const Data<T, N>& d, Vec3<T>& mc, Vec3<T>& mv, T& m) {
  mc = zero_vec3<T>();
  mv = zero_vec3<T>();
  m = T(0.0);
  for (int i = 0; i < N; ++i) {
    const Body<S>& b = model.bodies[i];
    const T mi = param_cast<T>(b.mass);
    mc = mc + mi * point_position(model, d, i, b.com);
    mv = mv + mi * point_velocity(model, d, i, b.com);
    m = m + mi;
  }
}
}  // namespace detail

template <class T, class S, int N>
Vec3<T> center_of_mass(const Model<S, N>& model, const Vector<T, N>& q) {
  Data<T, N> d;
  forward_kinematics(model, q, zero_vector<T, N>(), d);
  Vec3<T> mc, mv;
  T m;
  detail::mass_moments(model, d, mc, mv, m);
  return (T(1.0) / m) * mc;
}

template <class T, class S, int N>
Vec3<T> linear_momentum(const Model<S, N>& model, const Vector<T, N>& q, const Vector<T, N>& qd) {
  Data<T, N> d;
  forward_kinematics(model, q, qd, d);
  Vec3<T> mc, mv;
  T m;
  detail::mass_moments(model, d, mc, mv, m);
  return mv;
}

template <class T, class S, int N>
Vec3<T> com_velocity(const Model<S, N>& model, const Vector<T, N>& q, const Vector<T, N>& qd) {
  Data<T, N> d;
  forward_kinematics(model, q, qd, d);
  Vec3<T> mc, mv;
  T m;
  detail::mass_moments(model, d, mc, mv, m);
  return (T(1.0) / m) * mv;
}

template <class T, class S, int N, class P>
Vec3<T> angular_momentum_about(const Model<S, N>& model, const Vector<T, N>& q,
                               const Vector<T, N>& qd, const Vec3<P>& point) {
  Data<T, N> d;
  forward_kinematics(model, q, qd, d);
  Force<T> h = zero_force<T>();  // world spatial momentum about the world origin
  for (int i = 0; i < N; ++i)
    h = h + apply_inverse(d.X0[i], body_inertia<T>(model.bodies[i]) * d.v[i]);
  return h.n - cross(detail::cast<T>(point), h.f);
}

}  // namespace swc::multibody
