// swc/multibody/kinematics.h — positions and velocities of the bodies of a tree (RBDA sec. 4.2).
//
//   forward_kinematics(model, q, qd, d)   fills d (tree.h, Data) by one sweep from the roots:
//       Xup_i = X_J(q_i) placement_i,   X0_i = Xup_i X0_parent (X0 of the world = 1),
//       v_i   = Xup_i v_parent + S_i qd_i   (v of the world = 0), in body coordinates.
//   point_position(model, d, body, p)  the world position [m] of the point with body-frame
//       coordinates p:  X0.r + X0.E^T p.
//   point_velocity(model, d, body, p)  its world velocity [m/s]:  X0.E^T (v + w x p).
// q (N) [rad or m], qd (N) [rad/s or m/s]. `body` in 0..N-1 (debug-checked). p may be of the
// computation's scalar T or of the parameter scalar (it is taken through param_cast).
//
// Usage:  Data<double, 2> d;  forward_kinematics(model, q, qd, d);
//         const Vec3<double> tip = point_position(model, d, 1, Vec3<double>{0, -1, 0});
#pragma once

#include "swc/core/error.h"
#include "swc/multibody/tree.h"

namespace swc::multibody {

template <class T, class S, int N>
void forward_kinematics(const Model<S, N>& model, const Vector<T, N>& q, const Vector<T, N>& qd,
                        Data<T, N>& d) {
  for (int i = 0; i < N; ++i) {
    const Body<S>& b = model.bodies[i];
    const Transform<T> XJ = joint_transform(b, q[i]);
    d.Xup[i] = compose(XJ, detail::cast<T>(b.placement));
    const Motion<T> vJ = qd[i] * motion_subspace<T>(b);
    if (b.parent < 0) {
      d.X0[i] = d.Xup[i];
      d.v[i] = vJ;
    } else {
      d.X0[i] = compose(d.Xup[i], d.X0[b.parent]);
      d.v[i] = apply(d.Xup[i], d.v[b.parent]) + vJ;
    }
  }
}

template <class T, class S, int N, class P>
Vec3<T> point_position(const Model<S, N>& model, const Data<T, N>& d, int body,
                       const Vec3<P>& point) {
  SWC_ASSERT(body >= 0 && body < N);
  (void)model;
  return point_to_parent(d.X0[body], detail::cast<T>(point));
}

template <class T, class S, int N, class P>
Vec3<T> point_velocity(const Model<S, N>& model, const Data<T, N>& d, int body,
                       const Vec3<P>& point) {
  SWC_ASSERT(body >= 0 && body < N);
  (void)model;
  const Motion<T>& v = d.v[body];
  return transpose_times(d.X0[body].E, v.v + cross(v.w, detail::cast<T>(point)));
}

}  // namespace swc::multibody
