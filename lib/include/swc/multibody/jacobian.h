// swc/multibody/jacobian.h — the velocity Jacobian of a body-fixed point and its bias
// acceleration.
//
//   J = point_jacobian(model, q, body, p)      J (3 x N) [m/rad or 1]: the world velocity of the
//       point with body-frame coordinates p is J(q) qd. Column j is zero unless joint j is on the
//       path from the world to `body`; otherwise it is joint j's motion S_j carried to world
//       coordinates, (w_j, v_j) = X0_j^-1 S_j, evaluated at the point x:  v_j + w_j x x.
//   a = point_bias_acceleration(model, q, qd, body, p)  (3) [m/s^2]: dJ/dt qd, the point's world
//       acceleration when qdd = 0, without gravity. From the bodies' spatial accelerations with
//       qdd = 0, a_i = Xup_i a_p + v_i x S_i qd_i (RBDA sec. 5.3), the classical acceleration of
//       the point in body coordinates is  a.v + a.w x p + w x (v + w x p)  (RBDA sec. 2.11),
//       rotated to world coordinates.
// The point's acceleration for any qdd is then J qdd + point_bias_acceleration (no gravity).
//
// Usage:  const Matrix<double, 3, 2> J = point_jacobian(model, q, 1, Vec3<double>{0, -1, 0});
#pragma once

#include "swc/multibody/kinematics.h"

namespace swc::multibody {

template <class T, class S, int N, class P>
Matrix<T, 3, N> point_jacobian(const Model<S, N>& model, const Vector<T, N>& q, int body,
                               const Vec3<P>& point) {
  SWC_ASSERT(body >= 0 && body < N);
  Data<T, N> d;
  forward_kinematics(model, q, zero_vector<T, N>(), d);
  const Vec3<T> x = point_position(model, d, body, point);
  Matrix<T, 3, N> J = zero_matrix<T, 3, N>();
  for (int j = body; j >= 0; j = model.bodies[j].parent) {
    const Motion<T> s = apply_inverse(d.X0[j], motion_subspace<T>(model.bodies[j]));
    const Vec3<T> c = s.v + cross(s.w, x);
    J[0][j] = c.x;
    J[1][j] = c.y;
    J[2][j] = c.z;
  }
  return J;
}

template <class T, class S, int N, class P>
Vec3<T> point_bias_acceleration(const Model<S, N>& model, const Vector<T, N>& q,
                                const Vector<T, N>& qd, int body, const Vec3<P>& point) {
  SWC_ASSERT(body >= 0 && body < N);
  Data<T, N> d;
  forward_kinematics(model, q, qd, d);
  std::array<Motion<T>, N> a;
  for (int i = 0; i <= body; ++i) {
    const Body<S>& b = model.bodies[i];
    const Motion<T> vJ = qd[i] * motion_subspace<T>(b);
    a[i] = b.parent >= 0 ? apply(d.Xup[i], a[b.parent]) + crm(d.v[i], vJ) : zero_motion<T>();
  }
  const Vec3<T> p = detail::cast<T>(point);
  const Motion<T>& v = d.v[body];
  const Vec3<T> acc = a[body].v + cross(a[body].w, p) + cross(v.w, v.v + cross(v.w, p));
  return transpose_times(d.X0[body].E, acc);
}

}  // namespace swc::multibody
