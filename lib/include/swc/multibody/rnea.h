// swc/multibody/rnea.h — inverse dynamics by the recursive Newton–Euler algorithm (RBDA sec. 5.3,
// Table 5.1), gravity included.
//
//   tau = inverse_dynamics(model, q, qd, qdd) = M(q) qdd + h(q, qd),
//   h   = bias_forces(model, q, qd)  = inverse_dynamics(model, q, qd, 0)   (Coriolis, centrifugal
//                                      and gravity terms),
//   g   = gravity_forces(model, q)   = inverse_dynamics(model, q, 0, 0)   (= dV/dq, energy.h).
// tau (N): the joint forces [N m for revolute, N for prismatic joints] that produce qdd; with the
// Lagrangian L = T - V, tau = d/dt(dT/dqd) - dT/dq + dV/dq.
// Gravity enters as a fictitious acceleration of the world, a_0 = (0, -gravity) (RBDA sec. 5.3).
// Forward sweep: v_i = Xup_i v_p + S_i qd_i,  a_i = Xup_i a_p + S_i qdd_i + v_i x S_i qd_i,
//                f_i = I_i a_i + v_i x* I_i v_i.
// Backward sweep: tau_i = S_i . f_i,  f_p += Xup_i^T f_i.
//
// Usage:  const Vector<double, 2> tau = inverse_dynamics(model, q, qd, qdd);
#pragma once

#include "swc/multibody/tree.h"

namespace swc::multibody {

template <class T, class S, int N>
Vector<T, N> inverse_dynamics(const Model<S, N>& model, const Vector<T, N>& q,
                              const Vector<T, N>& qd, const Vector<T, N>& qdd) {
  std::array<Transform<T>, N> Xup;
  std::array<Motion<T>, N> v{}, a{};  // every entry is set below (value-initialised for GCC)
  std::array<Force<T>, N> f;
  const Motion<T> a0{zero_vec3<T>(), -detail::cast<T>(model.gravity)};
  for (int i = 0; i < N; ++i) {
    const Body<S>& b = model.bodies[i];
    const Motion<T> Si = motion_subspace<T>(b);
    Xup[i] = compose(joint_transform(b, q[i]), detail::cast<T>(b.placement));
    const Motion<T> vJ = qd[i] * Si;
    const int p = b.parent;
    if (p >= 0) {
      v[i] = apply(Xup[i], v[p]) + vJ;
      a[i] = apply(Xup[i], a[p]) + qdd[i] * Si + crm(v[i], vJ);
    } else {
      v[i] = vJ;
      a[i] = apply(Xup[i], a0) + qdd[i] * Si;  // v_world = 0: v_i x vJ = vJ x vJ = 0
    }
    const Inertia<T> I = body_inertia<T>(b);
    f[i] = I * a[i] + crf(v[i], I * v[i]);
  }
  Vector<T, N> tau;
  for (int i = N - 1; i >= 0; --i) {
    tau[i] = dot(motion_subspace<T>(model.bodies[i]), f[i]);
    const int p = model.bodies[i].parent;
    if (p >= 0) f[p] = f[p] + apply_inverse(Xup[i], f[i]);
  }
  return tau;
}

template <class T, class S, int N>
Vector<T, N> bias_forces(const Model<S, N>& model, const Vector<T, N>& q, const Vector<T, N>& qd) {
  return inverse_dynamics(model, q, qd, zero_vector<T, N>());
}

template <class T, class S, int N>
Vector<T, N> gravity_forces(const Model<S, N>& model, const Vector<T, N>& q) {
  const Vector<T, N> z = zero_vector<T, N>();
  return inverse_dynamics(model, q, z, z);
}

}  // namespace swc::multibody
