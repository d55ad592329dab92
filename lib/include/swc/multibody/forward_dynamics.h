// swc/multibody/forward_dynamics.h — joint accelerations from joint forces.
//
//   qdd = forward_dynamics(model, q, qd, tau)   solves  M(q) qdd = tau - h(q, qd)
// with M from the composite-rigid-body algorithm (crba.h) and h = bias_forces (rnea.h), by the
// tree-sparse factorisation M = L^T D L of RBDA sec. 6.3 (Tables 6.3 and 6.4): L unit lower
// triangular with L_ij != 0 only when j is an ancestor of i, so the factorisation creates no
// fill-in and costs O(N d^2) for a tree of depth d. tau (N) [N m or N], qdd (N) [rad/s^2 or m/s^2].
// Passive motion: tau = 0. The model must be valid (positive masses where they matter): a
// singular M gives inf/NaN (no check on T, which may be a batch).
//
//   ltdl_factor(model, M)     in place: the strict lower triangle of M (ancestor entries only)
//                             becomes L, the diagonal D; the upper triangle is left as it was.
//   ltdl_solve(model, F, b)   in place: b becomes the x with L^T D L x = b.
//
// Usage:  const Vector<double, 2> qdd = forward_dynamics(model, q, qd, Vector<double, 2>{0, 0});
#pragma once

#include "swc/multibody/crba.h"
#include "swc/multibody/rnea.h"

namespace swc::multibody {

template <class T, class S, int N>
void ltdl_factor(const Model<S, N>& model, Matrix<T, N, N>& M) {
  for (int k = N - 1; k >= 0; --k) {
    for (int i = model.bodies[k].parent; i >= 0; i = model.bodies[i].parent) {
      const T a = M[k][i] / M[k][k];
      for (int j = i; j >= 0; j = model.bodies[j].parent) M[i][j] = M[i][j] - a * M[k][j];
      M[k][i] = a;
    }
  }
}

template <class T, class S, int N>
void ltdl_solve(const Model<S, N>& model, const Matrix<T, N, N>& F, Vector<T, N>& b) {
  // L^T y = b: from the leaves up.
  for (int i = N - 1; i >= 0; --i)
    for (int j = model.bodies[i].parent; j >= 0; j = model.bodies[j].parent)
      b[j] = b[j] - F[i][j] * b[i];
  for (int i = 0; i < N; ++i) b[i] = b[i] / F[i][i];
  // L x = z: from the roots down.
  for (int i = 0; i < N; ++i)
    for (int j = model.bodies[i].parent; j >= 0; j = model.bodies[j].parent)
      b[i] = b[i] - F[i][j] * b[j];
}

template <class T, class S, int N>
Vector<T, N> forward_dynamics(const Model<S, N>& model, const Vector<T, N>& q,
                              const Vector<T, N>& qd, const Vector<T, N>& tau) {
  Matrix<T, N, N> M = mass_matrix(model, q);
  const Vector<T, N> h = bias_forces(model, q, qd);
  Vector<T, N> r;
  for (int i = 0; i < N; ++i) r[i] = tau[i] - h[i];
  ltdl_factor(model, M);
  ltdl_solve(model, M, r);
  return r;
}

}  // namespace swc::multibody
