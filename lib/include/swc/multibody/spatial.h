// swc/multibody/spatial.h — Featherstone's spatial (6-D) vector algebra on any scalar T.
//
// After R. Featherstone, Rigid Body Dynamics Algorithms, Springer 2008 (RBDA), ch. 2:
//   Motion<T>{w, v}   spatial motion vector: angular velocity w and the linear velocity v of the
//                      body point that coincides with the frame origin (RBDA sec. 2.2);
//   Force<T>{n, f}    spatial force vector: moment n about the frame origin and force f (2.3);
//   Transform<T>{E, r} Plücker coordinate transform from frame A to frame B (2.8): E is the
//                      rotation from A coordinates to B coordinates (x_B = E x_A for a free vector;
//                      E = R^T if the columns of R are B's axes in A), r is B's origin in A
//                      coordinates. Matrix form X = [E 0; -E [r]x E] (RBDA eq. 2.24).
//   Inertia<T>{m, h, I}  spatial inertia in a frame (2.62): mass m, first moment h = m c (c the
//                      centre of mass in the frame), I the rotational inertia about the frame
//                      origin (not about c).
// Units: SI (rad/s, m/s, N m, N, kg, kg m, kg m^2). Mat3 is row-major.
//
// Operations (all branch-free on T):
//   apply(X, m)          X m          motion from A to B coordinates
//   apply(X, f)          X* f         force from A to B coordinates
//   apply_inverse(X, m)  X^-1 m       motion from B to A
//   apply_inverse(X, f)  X^T f        force from B to A (= X*^-1 f)
//   apply_inverse(X, I)  X^T I X      inertia from B to A (composite inertias, RBDA sec. 6.2)
//   apply(X, I)          X*  I X^-1   inertia from A to B
//   compose(X1, X2)      X1 X2        apply(compose(X1, X2), m) == apply(X1, apply(X2, m)):
//                                     for X2: A->B and X1: B->C the result is A->C
//   inverse(X)           X^-1         B->A
//   crm(v, m)            v x m        spatial cross product on motion (RBDA eq. 2.31)
//   crf(v, f)            v x* f       its dual on force (eq. 2.32)
//   I * m                the momentum/force I m = (I w + h x v, m v - h x w)  (eq. 2.63)
//   dot(m, f)            power / virtual work m . f = w . n + v . f
//   from_com(m, c, Ic)   inertia from mass, centre of mass c and rotational inertia Ic about c:
//                        h = m c, I = Ic + m (|c|^2 1 - c c^T)  (parallel axes).
// Builders: rotation(axis, angle) (active rotation matrix, Rodrigues), pose(R, p) (the transform
// to a frame with axes R (columns, in A) and origin p), translation(p), identity_transform<T>().
//
// Usage:  const Transform<double> X = pose(rotation(Vec3<double>{0, 0, 1}, 0.3), {1, 0, 0});
//         const Motion<double> vB = apply(X, Motion<double>{{0, 0, 1}, {0, 0, 0}});
#pragma once

#include <array>

#include "swc/core/math.h"

namespace swc::multibody {

// ---------------------------------------------------------------------------------- 3-vectors
template <class T>
struct Vec3 {
  T x, y, z;
};
template <class T>
Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
Vec3<T> operator-(const Vec3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
/// Scalar times vector (either order).
template <class T>
Vec3<T> operator*(const T& s, const Vec3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
Vec3<T> operator*(const Vec3<T>& a, const T& s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T>
T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
Vec3<T> zero_vec3() {
  return {T(0.0), T(0.0), T(0.0)};
}

// ------------------------------------------------------------------------------- 3x3 matrices
template <class T>
struct Mat3 {
  std::array<T, 9> m;  ///< row-major: m[3 i + j] is row i, column j
  T& operator()(int i, int j) { return m[3 * i + j]; }
  const T& operator()(int i, int j) const { return m[3 * i + j]; }
};
template <class T>
Mat3<T> identity3() {
  const T o(0.0), l(1.0);
  return {{l, o, o, o, l, o, o, o, l}};
}
template <class T>
Mat3<T> zero_mat3() {
  Mat3<T> A;
  A.m.fill(T(0.0));
  return A;
}
template <class T>
Mat3<T> operator+(const Mat3<T>& A, const Mat3<T>& B) {
  Mat3<T> C;
  for (int k = 0; k < 9; ++k) C.m[k] = A.m[k] + B.m[k];
  return C;
}
template <class T>
Mat3<T> operator-(const Mat3<T>& A, const Mat3<T>& B) {
  Mat3<T> C;
  for (int k = 0; k < 9; ++k) C.m[k] = A.m[k] - B.m[k];
  return C;
}
template <class T>
Mat3<T> operator*(const T& s, const Mat3<T>& A) {
  Mat3<T> C;
  for (int k = 0; k < 9; ++k) C.m[k] = s * A.m[k];
  return C;
}
template <class T>
Mat3<T> operator*(const Mat3<T>& A, const Mat3<T>& B) {
  Mat3<T> C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C(i, j) = A(i, 0) * B(0, j) + A(i, 1) * B(1, j) + A(i, 2) * B(2, j);
  return C;
}
template <class T>
Vec3<T> operator*(const Mat3<T>& A, const Vec3<T>& v) {
  return {A(0, 0) * v.x + A(0, 1) * v.y + A(0, 2) * v.z,
          A(1, 0) * v.x + A(1, 1) * v.y + A(1, 2) * v.z,
          A(2, 0) * v.x + A(2, 1) * v.y + A(2, 2) * v.z};
}
template <class T>
Mat3<T> transpose(const Mat3<T>& A) {
  return {{A(0, 0), A(1, 0), A(2, 0), A(0, 1), A(1, 1), A(2, 1), A(0, 2), A(1, 2), A(2, 2)}};
}
/// A^T v without forming A^T.
template <class T>
Vec3<T> transpose_times(const Mat3<T>& A, const Vec3<T>& v) {
  return {A(0, 0) * v.x + A(1, 0) * v.y + A(2, 0) * v.z,
          A(0, 1) * v.x + A(1, 1) * v.y + A(2, 1) * v.z,
          A(0, 2) * v.x + A(1, 2) * v.y + A(2, 2) * v.z};
}
/// [a]x, the matrix with [a]x b = a x b.
template <class T>
Mat3<T> skew(const Vec3<T>& a) {
  const T o(0.0);
  return {{o, -a.z, a.y, a.z, o, -a.x, -a.y, a.x, o}};
}
/// a b^T.
template <class T>
Mat3<T> outer(const Vec3<T>& a, const Vec3<T>& b) {
  return {{a.x * b.x, a.x * b.y, a.x * b.z, a.y * b.x, a.y * b.y, a.y * b.z, a.z * b.x, a.z * b.y,
           a.z * b.z}};
}
/// The active rotation by `angle` [rad] about the unit vector `axis` (right-hand rule), by
/// Rodrigues' formula R = 1 + sin(angle) [a]x + (1 - cos(angle)) [a]x^2.
template <class T>
Mat3<T> rotation(const Vec3<T>& axis, const T& angle) {
  T s, c;
  math::sincos(angle, s, c);  // one kernel call for both
  const Mat3<T> K = skew(axis);
  return identity3<T>() + s * K + (T(1.0) - c) * (K * K);
}

// ------------------------------------------------------------------------- spatial vectors
template <class T>
struct Motion {
  Vec3<T> w, v;  ///< angular [rad/s], linear at the frame origin [m/s]
};
template <class T>
struct Force {
  Vec3<T> n, f;  ///< moment about the frame origin [N m], force [N]
};
template <class T>
Motion<T> operator+(const Motion<T>& a, const Motion<T>& b) {
  return {a.w + b.w, a.v + b.v};
}
template <class T>
Motion<T> operator-(const Motion<T>& a, const Motion<T>& b) {
  return {a.w - b.w, a.v - b.v};
}
template <class T>
Motion<T> operator*(const T& s, const Motion<T>& a) {
  return {s * a.w, s * a.v};
}
template <class T>
Force<T> operator+(const Force<T>& a, const Force<T>& b) {
  return {a.n + b.n, a.f + b.f};
}
template <class T>
Force<T> operator-(const Force<T>& a, const Force<T>& b) {
  return {a.n - b.n, a.f - b.f};
}
template <class T>
Force<T> operator*(const T& s, const Force<T>& a) {
  return {s * a.n, s * a.f};
}
template <class T>
Motion<T> zero_motion() {
  return {zero_vec3<T>(), zero_vec3<T>()};
}
template <class T>
Force<T> zero_force() {
  return {zero_vec3<T>(), zero_vec3<T>()};
}
/// m . f = w . n + v . f (power).
template <class T>
T dot(const Motion<T>& m, const Force<T>& f) {
  return dot(m.w, f.n) + dot(m.v, f.f);
}
/// v x m = (w x mw, w x mv + v x mw)  (RBDA eq. 2.31).
template <class T>
Motion<T> crm(const Motion<T>& v, const Motion<T>& m) {
  return {cross(v.w, m.w), cross(v.w, m.v) + cross(v.v, m.w)};
}
/// v x* f = (w x n + v x f, w x f)  (RBDA eq. 2.32).
template <class T>
Force<T> crf(const Motion<T>& v, const Force<T>& f) {
  return {cross(v.w, f.n) + cross(v.v, f.f), cross(v.w, f.f)};
}

// ------------------------------------------------------------------------------ transforms
template <class T>
struct Transform {
  Mat3<T> E;  ///< rotation from A coordinates to B coordinates
  Vec3<T> r;  ///< origin of B in A coordinates [m]
};
template <class T>
Transform<T> identity_transform() {
  return {identity3<T>(), zero_vec3<T>()};
}
/// The transform from A to the frame B whose axes are the columns of R (in A coordinates) and
/// whose origin is at p (in A): E = R^T, r = p.
template <class T>
Transform<T> pose(const Mat3<T>& R, const Vec3<T>& p) {
  return {transpose(R), p};
}
/// A frame displaced by p, axes parallel.
template <class T>
Transform<T> translation(const Vec3<T>& p) {
  return {identity3<T>(), p};
}
/// X m: (E w, E (v - r x w)).
template <class T>
Motion<T> apply(const Transform<T>& X, const Motion<T>& m) {
  return {X.E * m.w, X.E * (m.v - cross(X.r, m.w))};
}
/// X* f: (E (n - r x f), E f).
template <class T>
Force<T> apply(const Transform<T>& X, const Force<T>& f) {
  return {X.E * (f.n - cross(X.r, f.f)), X.E * f.f};
}
/// X^-1 m: w_A = E^T w, v_A = E^T v + r x w_A.
template <class T>
Motion<T> apply_inverse(const Transform<T>& X, const Motion<T>& m) {
  const Vec3<T> w = transpose_times(X.E, m.w);
  return {w, transpose_times(X.E, m.v) + cross(X.r, w)};
}
/// X^T f: f_A = E^T f, n_A = E^T n + r x f_A.
template <class T>
Force<T> apply_inverse(const Transform<T>& X, const Force<T>& f) {
  const Vec3<T> fa = transpose_times(X.E, f.f);
  return {transpose_times(X.E, f.n) + cross(X.r, fa), fa};
}
/// X1 X2 (first X2, then X1): E = E1 E2, r = r2 + E2^T r1.
template <class T>
Transform<T> compose(const Transform<T>& X1, const Transform<T>& X2) {
  return {X1.E * X2.E, X2.r + transpose_times(X2.E, X1.r)};
}
/// X^-1: E^T, -E r.
template <class T>
Transform<T> inverse(const Transform<T>& X) {
  return {transpose(X.E), -(X.E * X.r)};
}
/// A point given in B coordinates, in A coordinates: r + E^T p.
template <class T>
Vec3<T> point_to_parent(const Transform<T>& X, const Vec3<T>& p) {
  return X.r + transpose_times(X.E, p);
}

// -------------------------------------------------------------------------------- inertia
template <class T>
struct Inertia {
  T m;        ///< mass [kg]
  Vec3<T> h;  ///< first moment m c [kg m]
  Mat3<T> I;  ///< rotational inertia about the frame origin [kg m^2]
};
template <class T>
Inertia<T> zero_inertia() {
  return {T(0.0), zero_vec3<T>(), zero_mat3<T>()};
}
/// From mass m, centre of mass c and rotational inertia Ic about c: I = Ic + m (|c|^2 1 - c c^T).
template <class T>
Inertia<T> from_com(const T& m, const Vec3<T>& c, const Mat3<T>& Ic) {
  const Vec3<T> h = m * c;
  return {m, h, Ic + (dot(h, c) * identity3<T>() - outer(h, c))};
}
template <class T>
Inertia<T> operator+(const Inertia<T>& a, const Inertia<T>& b) {
  return {a.m + b.m, a.h + b.h, a.I + b.I};
}
/// I m = (I w + h x v, m v - h x w)  (RBDA eq. 2.63).
template <class T>
Force<T> operator*(const Inertia<T>& J, const Motion<T>& v) {
  return {J.I * v.w + cross(J.h, v.v), J.m * v.v - cross(J.h, v.w)};
}
/// X^T J X: an inertia given in B coordinates, expressed in A. With h' = E^T h and
/// I' = E^T I E (still about B's origin): h_A = h' + m r and, moving the reference point from B's
/// origin to A's (parallel axes, RBDA eq. 2.66),
///   I_A = I' + (2 (h'.r) 1 - r h'^T - h' r^T) + m (|r|^2 1 - r r^T).
template <class T>
Inertia<T> apply_inverse(const Transform<T>& X, const Inertia<T>& J) {
  const Vec3<T> h = transpose_times(X.E, J.h);
  const Mat3<T> I = transpose(X.E) * (J.I * X.E);
  const Vec3<T>& r = X.r;
  const Mat3<T> shift = (T(2.0) * dot(h, r)) * identity3<T>() - outer(r, h) - outer(h, r);
  const Mat3<T> steiner = (J.m * dot(r, r)) * identity3<T>() - J.m * outer(r, r);
  return {J.m, h + J.m * r, I + shift + steiner};
}
/// X* J X^-1: an inertia given in A coordinates, expressed in B.
template <class T>
Inertia<T> apply(const Transform<T>& X, const Inertia<T>& J) {
  return apply_inverse(inverse(X), J);
}

}  // namespace swc::multibody
