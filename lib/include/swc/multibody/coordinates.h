// swc/multibody/coordinates.h — a robot's own coordinates as a constant linear map of the joint
// coordinates of its tree.
//
// A robot is often described in coordinates q (e.g. absolute link angles) other than the tree's
// joint coordinates theta (relative joint angles). When they are related by a constant invertible
// N x N matrix,
//   theta = A q,   theta_dot = A q_dot,   theta_ddot = A q_ddot,
// the kinetic energy 1/2 theta_dot^T M_theta theta_dot = 1/2 q_dot^T (A^T M_theta A) q_dot and the
// virtual work Q_theta . d theta = (A^T Q_theta) . dq give
//   M_q = A^T M_theta A,   h_q = A^T h_theta,   Q_q = A^T Q_theta
// (generalised forces, joint torques included, pull back by A^T), and inversely q = A^-1 theta.
//
//   CoordinateMap<N> map(A)        stores A and A^-1 (Gaussian elimination with partial
//                                  pivoting); throws swc::InvalidArgument if A is not finite or is
//                                  singular (a pivot below 1e-12 times the largest |A_ij|).
//   map.to_joint(q)      A q       (any scalar T; also for velocities and accelerations)
//   map.from_joint(th)   A^-1 th
//   map.pull_back(M)     A^T M A   (N x N)
//   map.pull_back(Q)     A^T Q     (N)
//   map.push_forward(Qq) A^-T Qq   (N) the joint forces theta that give the generalised forces Qq.
//
// Usage (absolute angles q of a double pendulum; relative joint angles theta = (q1, q2 - q1)):
//   const CoordinateMap<2> map(Matrix<double, 2, 2>{{{1, 0}, {-1, 1}}});
//   const auto Mq = map.pull_back(mass_matrix(model, map.to_joint(q)));
#pragma once

#include "swc/multibody/dense.h"

namespace swc::multibody {

template <int N>
class CoordinateMap {
 public:
  explicit CoordinateMap(const Matrix<double, N, N>& A);

  const Matrix<double, N, N>& A() const { return A_; }
  const Matrix<double, N, N>& A_inverse() const { return Ainv_; }

  template <class T>
  Vector<T, N> to_joint(const Vector<T, N>& q) const {
    return times(A_, q, false);
  }
  template <class T>
  Vector<T, N> from_joint(const Vector<T, N>& theta) const {
    return times(Ainv_, theta, false);
  }
  template <class T>
  Vector<T, N> pull_back(const Vector<T, N>& Q) const {
    return times(A_, Q, true);
  }
  template <class T>
  Vector<T, N> push_forward(const Vector<T, N>& Qq) const {
    return times(Ainv_, Qq, true);
  }
  template <class T>
  Matrix<T, N, N> pull_back(const Matrix<T, N, N>& M) const {
    // (A^T M A)_ij = sum_k A_ki sum_l M_kl A_lj
    Matrix<T, N, N> MA, R;
    for (int k = 0; k < N; ++k)
      for (int j = 0; j < N; ++j) {
        T s = M[k][0] * T(A_[0][j]);
        for (int l = 1; l < N; ++l) s = s + M[k][l] * T(A_[l][j]);
        MA[k][j] = s;
      }
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        T s = T(A_[0][i]) * MA[0][j];
        for (int k = 1; k < N; ++k) s = s + T(A_[k][i]) * MA[k][j];
        R[i][j] = s;
      }
    return R;
  }

 private:
  template <class T>
  static Vector<T, N> times(const Matrix<double, N, N>& B, const Vector<T, N>& x, bool transposed) {
    Vector<T, N> y;
    for (int i = 0; i < N; ++i) {
      T s = T(transposed ? B[0][i] : B[i][0]) * x[0];
      for (int j = 1; j < N; ++j) s = s + T(transposed ? B[j][i] : B[i][j]) * x[j];
      y[i] = s;
    }
    return y;
  }

  Matrix<double, N, N> A_, Ainv_;
};

namespace detail {
/// Writes A^-1 (n x n, row-major, a and ainv of n*n doubles) or throws swc::InvalidArgument.
void invert_coordinate_map(const double* a, double* ainv, int n);
}  // namespace detail

template <int N>
CoordinateMap<N>::CoordinateMap(const Matrix<double, N, N>& A) : A_(A) {
  detail::invert_coordinate_map(&A_[0][0], &Ainv_[0][0], N);
}

}  // namespace swc::multibody
