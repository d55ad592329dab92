// swc/multibody/crba.h — the joint-space mass matrix by the composite-rigid-body algorithm
// (RBDA sec. 6.2, Table 6.2).
//
//   M = mass_matrix(model, q)     M (N x N) symmetric positive definite [kg m^2, kg m, kg],
//   the kinetic energy is 1/2 qd^T M(q) qd.
// Composite inertias from the leaves: Ic_i = I_i + sum over children c of Xup_c^T Ic_c Xup_c.
// Then M_ii = S_i . Ic_i S_i and, walking F = Ic_i S_i up to each ancestor j (F <- Xup^T F),
// M_ij = M_ji = S_j . F. Entries of joints on different branches are zero. Cost O(N d), d the
// depth of the tree.
//
// Usage:  const Matrix<double, 2, 2> M = mass_matrix(model, Vector<double, 2>{0.1, 0.2});
#pragma once

#include "swc/multibody/tree.h"

namespace swc::multibody {

template <class T, class S, int N>
Matrix<T, N, N> mass_matrix(const Model<S, N>& model, const Vector<T, N>& q) {
  std::array<Transform<T>, N> Xup;
  std::array<Inertia<T>, N> Ic;
  for (int i = 0; i < N; ++i) {
    const Body<S>& b = model.bodies[i];
    Xup[i] = compose(joint_transform(b, q[i]), detail::cast<T>(b.placement));
    Ic[i] = body_inertia<T>(b);
  }
  for (int i = N - 1; i >= 0; --i) {
    const int p = model.bodies[i].parent;
    if (p >= 0) Ic[p] = Ic[p] + apply_inverse(Xup[i], Ic[i]);
  }
  Matrix<T, N, N> M = zero_matrix<T, N, N>();
  for (int i = 0; i < N; ++i) {
    const Motion<T> Si = motion_subspace<T>(model.bodies[i]);
    Force<T> F = Ic[i] * Si;
    M[i][i] = dot(Si, F);
    for (int j = i; model.bodies[j].parent >= 0;) {
      F = apply_inverse(Xup[j], F);
      j = model.bodies[j].parent;
      M[i][j] = dot(motion_subspace<T>(model.bodies[j]), F);
      M[j][i] = M[i][j];
    }
  }
  return M;
}

}  // namespace swc::multibody
