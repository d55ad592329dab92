// swc/multibody/tree.h — a kinematic tree of rigid bodies: the constant Model and the workspace
// Data (the split of Pinocchio's Model/Data and of RBDA ch. 4).
//
// Topology. Bodies 0..N-1, each connected to its parent by one joint with one degree of freedom;
// parent = -1 is the fixed world frame, and parent < own index (a regular numbering, RBDA sec.
// 4.1.2), so one forward sweep visits parents before children. Joint i's coordinate q_i (rad or
// m) moves body i relative to its parent.
//
// Frames. Body i's joint frame J_i is fixed in the parent; `placement` is the Plücker transform
// from the parent's body frame to J_i (spatial.h: E = rotation parent -> joint coordinates, r =
// the joint frame's origin in the parent's coordinates), at q_i = 0. Body i's own frame is J_i
// moved by the joint:
//   Revolute   rotation by q_i about `axis` (right-hand rule) through J_i's origin;
//   Prismatic  translation by q_i along `axis`.
// `axis` is a unit vector in J_i coordinates (it has the same coordinates in the body frame). The
// motion subspace of the joint in body coordinates is S_i = (axis, 0) (revolute) or (0, axis)
// (prismatic), constant (RBDA sec. 4.4, Table 4.1), and the transform from parent to body is
//   Xup_i(q_i) = X_J(q_i) placement_i        (compose(X_J, placement); RBDA sec. 4.2)
// with X_J = pose(rotation(axis, q_i), 0) or translation(q_i axis).
//
// Mass. In body coordinates: `mass` [kg] >= 0, centre of mass `com` [m], rotational inertia
// `inertia` [kg m^2] about the centre of mass (symmetric positive semi-definite; zero for a point
// mass). Gravity: the acceleration of free fall in world coordinates [m/s^2], e.g. (0, -9.81, 0).
//
// Parameters are of scalar type S (double, or a ceres::Jet carrying parameter derivatives); the
// algorithms run on their own scalar T and take parameters through swc::param_cast<T>, as the
// models of swc/models/ do.
//
// Usage (a planar double pendulum hanging from the world origin, links along -y):
//   Model<double, 2> m;
//   m.bodies[0] = {"upper", -1, JointType::Revolute, {0, 0, 1}, identity_transform<double>(),
//                  1.0, {0, -0.5, 0}, zero_mat3<double>()};
//   m.bodies[1] = {"lower", 0, JointType::Revolute, {0, 0, 1}, translation<double>({0, -1, 0}),
//                  1.0, {0, -0.5, 0}, zero_mat3<double>()};
//   m.gravity = {0, -9.81, 0};
//   m.validate();
#pragma once

#include <array>
#include <string>

#include "swc/core/scalar.h"
#include "swc/multibody/dense.h"
#include "swc/multibody/spatial.h"

namespace swc::multibody {

enum class JointType { Revolute, Prismatic };

/// "revolute" / "prismatic".
const char* to_string(JointType j);

template <class S>
struct Body {
  std::string name;       ///< for messages
  int parent = -1;        ///< -1 = the world; otherwise 0 <= parent < own index
  JointType joint = JointType::Revolute;
  Vec3<S> axis{S(0.0), S(0.0), S(1.0)};  ///< unit joint axis in joint-frame coordinates
  Transform<S> placement = identity_transform<S>();  ///< parent body frame -> joint frame (q = 0)
  S mass = S(0.0);                       ///< [kg], >= 0
  Vec3<S> com{S(0.0), S(0.0), S(0.0)};   ///< centre of mass in body coordinates [m]
  Mat3<S> inertia = zero_mat3<S>();      ///< about the centre of mass, body axes [kg m^2]
};

template <class S, int N>
struct Model {
  static_assert(N >= 1, "a multibody Model needs at least one joint");
  static constexpr int kBodies = N;
  std::array<Body<S>, N> bodies;
  Vec3<S> gravity{S(0.0), S(-9.81), S(0.0)};  ///< acceleration of free fall, world coords [m/s^2]

  /// Throws swc::InvalidArgument naming the first offending body and field, its value and the
  /// expected range: parent out of range or not below the body's index; a non-finite number;
  /// |axis| not 1 (to 1e-9); placement.E not a rotation (E E^T = 1 to 1e-9, det E = +1); mass < 0;
  /// inertia not symmetric (to 1e-9 relative) or not positive semi-definite; gravity not finite;
  /// total mass 0. (A Jet's value part is checked.)
  void validate() const;
};

/// Workspace filled by forward_kinematics (kinematics.h). All quantities for body i at (q, qd):
template <class T, int N>
struct Data {
  std::array<Transform<T>, N> Xup;  ///< parent body frame (world for roots) -> body frame i
  std::array<Transform<T>, N> X0;   ///< world -> body frame i (X0.r: body origin in world, [m])
  std::array<Motion<T>, N> v;       ///< spatial velocity of body i in body coordinates
};

namespace detail {

/// Model<double, N>::validate's work, not a template (lib/src/multibody/tree.cc).
void validate_bodies(const Body<double>* bodies, int n, const Vec3<double>& gravity);

template <class S>
Vec3<double> values(const Vec3<S>& a) {
  return {value_of(a.x), value_of(a.y), value_of(a.z)};
}
template <class S>
Mat3<double> values(const Mat3<S>& A) {
  Mat3<double> B;
  for (int k = 0; k < 9; ++k) B.m[k] = value_of(A.m[k]);
  return B;
}

template <class T, class S>
Vec3<T> cast(const Vec3<S>& a) {
  return {param_cast<T>(a.x), param_cast<T>(a.y), param_cast<T>(a.z)};
}
template <class T, class S>
Mat3<T> cast(const Mat3<S>& A) {
  Mat3<T> B;
  for (int k = 0; k < 9; ++k) B.m[k] = param_cast<T>(A.m[k]);
  return B;
}
template <class T, class S>
Transform<T> cast(const Transform<S>& X) {
  return {cast<T>(X.E), cast<T>(X.r)};
}

}  // namespace detail

template <class S, int N>
void Model<S, N>::validate() const {
  std::array<Body<double>, N> b;
  for (int i = 0; i < N; ++i) {
    const Body<S>& s = bodies[i];
    b[i] = {s.name,
            s.parent,
            s.joint,
            detail::values(s.axis),
            {detail::values(s.placement.E), detail::values(s.placement.r)},
            value_of(s.mass),
            detail::values(s.com),
            detail::values(s.inertia)};
  }
  detail::validate_bodies(b.data(), N, detail::values(gravity));
}

/// The joint's motion subspace S_i in body coordinates: (axis, 0) or (0, axis).
template <class T, class S>
Motion<T> motion_subspace(const Body<S>& b) {
  const Vec3<T> a = detail::cast<T>(b.axis);
  return b.joint == JointType::Revolute ? Motion<T>{a, zero_vec3<T>()}
                                        : Motion<T>{zero_vec3<T>(), a};
}

/// X_J(q): the joint's own transform (joint frame -> body frame).
template <class T, class S>
Transform<T> joint_transform(const Body<S>& b, const T& q) {
  const Vec3<T> a = detail::cast<T>(b.axis);
  if (b.joint == JointType::Revolute) return pose(rotation(a, q), zero_vec3<T>());
  return translation(q * a);
}

/// Body i's spatial inertia in its own frame.
template <class T, class S>
Inertia<T> body_inertia(const Body<S>& b) {
  return from_com(param_cast<T>(b.mass), detail::cast<T>(b.com), detail::cast<T>(b.inertia));
}

/// Sum of the masses [kg], on the parameter scalar S.
template <class S, int N>
S total_mass(const Model<S, N>& model) {
  S m = model.bodies[0].mass;
  for (int i = 1; i < N; ++i) m = m + model.bodies[i].mass;
  return m;
}

}  // namespace swc::multibody
