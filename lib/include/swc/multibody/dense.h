// swc/multibody/dense.h — small dense linear algebra on any scalar T (double, ceres::Jet,
// swc::Batch<W>), with sizes fixed at compile time.
//
// Containers are std::array, so that T may be an xsimd batch (Eigen does not take batches as
// scalars). Matrices are row-major: A[i][j] is row i, column j.
//   Vector<T, N>     = std::array<T, N>
//   Matrix<T, R, C>  = std::array<std::array<T, C>, R>
// Every routine is branch-free in T: the loops depend on the sizes only, so a batch runs the same
// operations in every lane and each lane's result equals the double computation bit for bit.
//
//   matvec(A, x)   A x            (R x C)(C)     -> (R)
//   matmul(A, B)   A B            (R x K)(K x C) -> (R x C)
//   transpose(A)   A^T            (R x C)        -> (C x R)
//   dot(a, b)      sum a_i b_i    (N)(N)         -> T
//   solve_spd(A, b), solve_spd(A, B)   A x = b for symmetric positive definite A, by the
//        square-root-free Cholesky factorisation A = L D L^T (L unit lower triangular, D diagonal
//        positive), without pivoting. Only the lower triangle of A is read. A not positive
//        definite gives inf/NaN (no check: T may be a batch); callers that need a check test the
//        pivots with ldlt_factor.
//
// Usage:  const Vector<double, 2> x = solve_spd(Matrix<double, 2, 2>{{{2, 1}, {1, 3}}}, {1, 2});
//
// Template parameters: the aliases take int sizes (as Model<S, N> does); the functions deduce
// std::size_t sizes from the arrays, so they are called without explicit arguments.
#pragma once

#include <array>
#include <cstddef>

namespace swc::multibody {

template <class T, int N>
using Vector = std::array<T, static_cast<std::size_t>(N)>;
template <class T, int R, int C>
using Matrix = std::array<std::array<T, static_cast<std::size_t>(C)>, static_cast<std::size_t>(R)>;

/// The R x C zero matrix / the N-vector of zeros (T(0) entries).
template <class T, int R, int C>
Matrix<T, R, C> zero_matrix() {
  Matrix<T, R, C> Z;
  for (auto& row : Z) row.fill(T(0.0));
  return Z;
}
template <class T, int N>
Vector<T, N> zero_vector() {
  Vector<T, N> z;
  z.fill(T(0.0));
  return z;
}

/// A x. Sums run in increasing index order (the order is part of the bitwise contract).
template <class T, std::size_t R, std::size_t C>
std::array<T, R> matvec(const std::array<std::array<T, C>, R>& A, const std::array<T, C>& x) {
  std::array<T, R> y;
  for (std::size_t i = 0; i < R; ++i) {
    T s = A[i][0] * x[0];
    for (std::size_t j = 1; j < C; ++j) s = s + A[i][j] * x[j];
    y[i] = s;
  }
  return y;
}

/// A B.
template <class T, std::size_t R, std::size_t K, std::size_t C>
std::array<std::array<T, C>, R> matmul(const std::array<std::array<T, K>, R>& A,
                                       const std::array<std::array<T, C>, K>& B) {
  std::array<std::array<T, C>, R> P;
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) {
      T s = A[i][0] * B[0][j];
      for (std::size_t k = 1; k < K; ++k) s = s + A[i][k] * B[k][j];
      P[i][j] = s;
    }
  return P;
}

/// A^T.
template <class T, std::size_t R, std::size_t C>
std::array<std::array<T, R>, C> transpose(const std::array<std::array<T, C>, R>& A) {
  std::array<std::array<T, R>, C> B;
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) B[j][i] = A[i][j];
  return B;
}

/// a . b.
template <class T, std::size_t N>
T dot(const std::array<T, N>& a, const std::array<T, N>& b) {
  T s = a[0] * b[0];
  for (std::size_t i = 1; i < N; ++i) s = s + a[i] * b[i];
  return s;
}

/// In place: the lower triangle of A becomes L (unit diagonal implied) and the diagonal D, with
/// A = L D L^T. Reads only the lower triangle; the strict upper triangle is left untouched.
template <class T, std::size_t N>
void ldlt_factor(std::array<std::array<T, N>, N>& A) {
  for (std::size_t j = 0; j < N; ++j) {
    // D_j = A_jj - sum_k<j L_jk^2 D_k ; L_ij = (A_ij - sum_k<j L_ik L_jk D_k) / D_j.
    std::array<T, N> w;  // w_k = L_jk D_k
    T d = A[j][j];
    for (std::size_t k = 0; k < j; ++k) {
      w[k] = A[j][k] * A[k][k];
      d = d - A[j][k] * w[k];
    }
    A[j][j] = d;
    for (std::size_t i = j + 1; i < N; ++i) {
      T s = A[i][j];
      for (std::size_t k = 0; k < j; ++k) s = s - A[i][k] * w[k];
      A[i][j] = s / d;
    }
  }
}

/// Solves L D L^T x = b in place (b becomes x), L and D as left by ldlt_factor.
template <class T, std::size_t N>
void ldlt_solve(const std::array<std::array<T, N>, N>& F, std::array<T, N>& b) {
  for (std::size_t i = 1; i < N; ++i)
    for (std::size_t k = 0; k < i; ++k) b[i] = b[i] - F[i][k] * b[k];
  for (std::size_t i = 0; i < N; ++i) b[i] = b[i] / F[i][i];
  for (std::size_t i = N; i-- > 0;)
    for (std::size_t k = i + 1; k < N; ++k) b[i] = b[i] - F[k][i] * b[k];
}

/// x with A x = b, A symmetric positive definite (N x N), b (N).
template <class T, std::size_t N>
std::array<T, N> solve_spd(std::array<std::array<T, N>, N> A, std::array<T, N> b) {
  ldlt_factor(A);
  ldlt_solve(A, b);
  return b;
}

/// X with A X = B, A symmetric positive definite (N x N), B (N x K): one factorisation, K solves.
template <class T, std::size_t N, std::size_t K>
std::array<std::array<T, K>, N> solve_spd(std::array<std::array<T, N>, N> A,
                                          const std::array<std::array<T, K>, N>& B) {
  ldlt_factor(A);
  std::array<std::array<T, K>, N> X;
  for (std::size_t c = 0; c < K; ++c) {
    std::array<T, N> col;
    for (std::size_t i = 0; i < N; ++i) col[i] = B[i][c];
    ldlt_solve(A, col);
    for (std::size_t i = 0; i < N; ++i) X[i][c] = col[i];
  }
  return X;
}

}  // namespace swc::multibody
