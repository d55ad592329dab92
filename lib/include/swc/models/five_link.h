// swc/models/five_link.h — the five-link biped of Hyon & Emura, Fig. 6 (Skipper II): a torso and
// two telescopic spring legs, as a rigid-body tree on swc::multibody. Derivation:
// docs/five-link-model.md.
//
// Coordinates (the paper's, §IV): q = (q1, q2, q3, q4, q5)
//   q1, q2  absolute angles of the stance and swing legs [rad],
//   q3, q4  stance- and swing-leg lengths [m],
//   q5      absolute torso angle [rad],
// every angle from the upward vertical, positive towards +x (as models/compass.h). With
// e(a) = (sin a, cos a) and the stance foot at the origin: hip p_h = q3 e(q1) (point mass m_h);
// swing foot p_sw = p_h - q4 e(q2); torso CoM p_h + c e(q5) (mass m_t, inertia I_t); thighs, CoM
// b_u below the hip along each leg (m_u, I_u); shanks, which slide with the leg length, CoM d_l
// above each foot (m_l, I_l). Gravity g along -y; the ground is the line through the stance foot
// descending by `slope` in +x, normal n = (sin s, cos s), tangent t = (cos s, -sin s).
// State x = (q1..q5, qd1..qd5) (10); inputs u = (rho1, rho2, tau1, tau2) (4): leg forces
// [N] (positive lengthens) and hip torques [N m] (tau_i from the torso on leg i).
//
// Equations of motion  M(q) qdd + h(q, qd) = Q_spring(q, qd) + B u,
//   h        Coriolis, centrifugal and gravity terms (springs and inputs excluded),
//   Q_spring = (0, 0, k_l (r0 - q3) - c_l qd3, k_l (r0 - q4) - c_l qd4, 0),
//   B u      = (tau1, tau2, rho1, rho2, -(tau1 + tau2)).
// Energies: T = 1/2 qd^T M qd; V_g = g sum m_i y_i (stance foot at height 0, y up); V_s =
// k_l/2 ((q3 - r0)^2 + (q4 - r0)^2); E = T + V_g + V_s (conserved for c_l = 0, u = 0).
//
// The tree (FiveLinkModel::pinned): five 1-DoF joints in the sagittal plane (axes along z,
// revolute about -z so that a positive angle turns +y towards +x), with joint coordinates
//   theta = A q = (q1, q3, q5 - q1, q2 - q1, q4):
//   0 stance shank  revolute at the foot          (m_l, CoM d_l up the leg, I_l)
//   1 stance thigh  prismatic along the leg       (m_u, CoM b_u below the hip, I_u); frame at the
//   hip 2 torso         revolute at the hip           (m_t at c, I_t, with the hip point mass m_h
//   lumped in) 3 swing thigh   revolute at the hip           (m_u, CoM b_u down the leg, I_u) 4
//   swing shank   prismatic along the swing leg (m_l, CoM d_l above the swing foot, I_l); frame
//                   at the swing foot
// A is constant, so M_q = A^T M_theta A, h_q = A^T h_theta (multibody/coordinates.h; CRBA and
// RNEA: Featherstone, Rigid Body Dynamics Algorithms, 2008, ch. 5-6). FiveLinkModel::extended
// puts two prismatic root joints (world x, then y: the stance foot at (x_f, y_f)) below the same
// five bodies, q_e = (x_f, y_f, q), for the impact (models/five_link_impact.h) and the ground
// reaction.
//
// Ground reaction on the stance foot (Newton's law for the whole robot, F = m_tot (a_com - g_vec)),
// computed as the root forces of the extended tree's inverse dynamics with the foot at rest:
//   fn = F . n (> 0: the ground pushes the robot up), ft = F . t (along the ground, +x downhill);
//   the contact holds while fn > 0 and |ft| <= mu fn (friction_margin = mu fn - |ft| >= 0).
//
// Every function is a template on the state scalar T (double, ceres::Jet, swc::Batch<W>) and
// branch-free in T; parameters are of the scalar S of the model (double or a Jet).
//
//   const FiveLinkModel robot(FiveLinkParams{});          // validates
//   const auto qdd = five_link::accelerations(robot, q, qd, u);
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "swc/core/math.h"
#include "swc/core/scalar.h"
#include "swc/multibody/centroidal.h"
#include "swc/multibody/coordinates.h"
#include "swc/multibody/crba.h"
#include "swc/multibody/dense.h"
#include "swc/multibody/energy.h"
#include "swc/multibody/jacobian.h"
#include "swc/multibody/rnea.h"
#include "swc/multibody/tree.h"

namespace swc {

/// Named parameters of the five-link robot (docs/five-link-model.md §6). Skipper II's are not
/// published; the defaults are chosen at the paper's 0.4 m leg scale. Units: kg, m, s, rad.
template <class S = double>
struct BasicFiveLinkParams {
  S r0 = S(0.4);      ///< natural leg length [m], > 0
  S m_h = S(1.0);     ///< hip point mass [kg], >= 0
  S m_t = S(3.0);     ///< torso mass [kg], >= 0
  S c = S(0.2);       ///< hip to torso CoM [m], >= 0
  S I_t = S(0.04);    ///< torso inertia about its CoM [kg m^2], >= 0, I_t + m_t c^2 > 0
  S m_u = S(0.8);     ///< thigh mass, each leg [kg], >= 0
  S b_u = S(0.1);     ///< hip to thigh CoM [m], >= 0
  S I_u = S(0.004);   ///< thigh inertia about its CoM [kg m^2], >= 0
  S m_l = S(0.4);     ///< shank mass, each leg [kg], > 0
  S d_l = S(0.15);    ///< foot to shank CoM [m], >= 0
  S I_l = S(0.002);   ///< shank inertia about its CoM [kg m^2], >= 0
  S k_l = S(2000.0);  ///< leg spring stiffness [N/m], >= 0
  S c_l = S(0.0);     ///< leg damping [N s/m], >= 0
  S mu = S(0.7);      ///< friction coefficient, > 0
  S g = S(9.81);      ///< gravity [m/s^2], > 0
  S slope = S(0.0);   ///< ground slope [rad], downhill in +x, |slope| < pi/4

  static constexpr int kCount = 16;
  /// The parameter names in declaration order ("r0", "m_h", ..., "slope"): the keys of a model file
  /// and of --set.
  static constexpr std::array<const char*, kCount> kNames = {
      "r0",  "m_h", "m_t", "c",   "I_t", "m_u", "b_u", "I_u",
      "m_l", "d_l", "I_l", "k_l", "c_l", "mu",  "g",   "slope"};
  /// The member named `name`; nullptr if there is none.
  S* find(std::string_view name) {
    S* const m[kCount] = {&r0,  &m_h, &m_t, &c,   &I_t, &m_u, &b_u, &I_u,
                          &m_l, &d_l, &I_l, &k_l, &c_l, &mu,  &g,   &slope};
    for (int i = 0; i < kCount; ++i)
      if (name == kNames[i]) return m[i];
    return nullptr;
  }
  const S* find(std::string_view name) const {
    return const_cast<BasicFiveLinkParams*>(this)->find(name);
  }

  /// Throws swc::InvalidArgument naming the first parameter out of range, its value and the
  /// expected range (see the members). Non-finite values are rejected. (A Jet's value part.)
  void validate() const;

  BasicFiveLinkParams<double> values() const {
    return {value_of(r0),  value_of(m_h), value_of(m_t), value_of(c),
            value_of(I_t), value_of(m_u), value_of(b_u), value_of(I_u),
            value_of(m_l), value_of(d_l), value_of(I_l), value_of(k_l),
            value_of(c_l), value_of(mu),  value_of(g),   value_of(slope)};
  }
  template <class R>
  BasicFiveLinkParams<R> as() const {
    return {R(r0),  R(m_h), R(m_t), R(c),   R(I_t), R(m_u), R(b_u), R(I_u),
            R(m_l), R(d_l), R(I_l), R(k_l), R(c_l), R(mu),  R(g),   R(slope)};
  }
  /// Total mass m_h + m_t + 2 m_u + 2 m_l [kg].
  S total_mass() const { return m_h + m_t + S(2.0) * m_u + S(2.0) * m_l; }
};
using FiveLinkParams = BasicFiveLinkParams<double>;

template <>
void BasicFiveLinkParams<double>::validate() const;  // lib/src/models/five_link.cc
template <class S>
void BasicFiveLinkParams<S>::validate() const {
  values().validate();
}

/// The value of parameter `name` of P. Throws swc::InvalidArgument naming the unknown name and the
/// list of names.
double five_link_parameter(const FiveLinkParams& P, std::string_view name);
/// P with parameter `name` set to value (not validated; call validate()). Throws for an unknown
/// name as above.
void set_five_link_parameter(FiveLinkParams& P, std::string_view name, double value);
/// "r0, m_h, m_t, c, I_t, m_u, b_u, I_u, m_l, d_l, I_l, k_l, c_l, mu, g, slope".
std::string five_link_parameter_list();

namespace five_link {

inline constexpr int kDof = 5;        ///< q1..q5
inline constexpr int kExtDof = 7;     ///< x_f, y_f, q1..q5
inline constexpr int kStateDim = 10;  ///< (q, qd)
inline constexpr int kInputs = 4;     ///< (rho1, rho2, tau1, tau2)

template <class T>
using Vec5 = multibody::Vector<T, 5>;
template <class T>
using State10 = std::array<T, 10>;
template <class T>
using Input4 = std::array<T, 4>;

/// Body indices of the pinned tree (add 2 in the extended tree).
inline constexpr int kStanceShank = 0, kStanceThigh = 1, kTorso = 2, kSwingThigh = 3,
                     kSwingShank = 4;

/// The constant map theta = A q from the paper's coordinates to the tree's joint coordinates.
inline constexpr int kA[5][5] = {{1, 0, 0, 0, 0},   // theta0 = q1
                                 {0, 0, 1, 0, 0},   // theta1 = q3
                                 {-1, 0, 0, 0, 1},  // theta2 = q5 - q1
                                 {-1, 1, 0, 0, 0},  // theta3 = q2 - q1
                                 {0, 0, 0, 1, 0}};  // theta4 = q4

namespace detail {

/// A (D = 5) or A_e = blockdiag(1, 1, A) (D = 7) as a matrix.
template <int D>
multibody::Matrix<double, D, D> coordinate_matrix() {
  multibody::Matrix<double, D, D> M = multibody::zero_matrix<double, D, D>();
  const int o = D - 5;
  for (int i = 0; i < o; ++i) M[i][i] = 1.0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) M[o + i][o + j] = kA[i][j];
  return M;
}

template <class S>
multibody::Mat3<S> planar_inertia(const S& Izz) {
  multibody::Mat3<S> I = multibody::zero_mat3<S>();
  I.m[8] = Izz;
  return I;
}

/// The five bodies, with joint indices offset by `root` (0 pinned, 2 extended): parents below
/// `root` are the world (pinned) or the y root joint (extended).
template <class S, int N>
void add_bodies(const BasicFiveLinkParams<S>& P, multibody::Model<S, N>& m, int root) {
  using multibody::Body;
  using multibody::JointType;
  using multibody::Vec3;
  const S z(0.0), one(1.0);
  const Vec3<S> minus_z{z, z, -one};
  const auto id = multibody::identity_transform<S>();
  // The hip point mass is lumped into the torso body: mass m_t + m_h, CoM at c m_t / (m_t + m_h)
  // on the torso axis, inertia about that CoM I_t + m_t m_h c^2 / (m_t + m_h) (parallel axes).
  const S mth = P.m_t + P.m_h;
  const bool has_mass = value_of(mth) > 0.0;  // a parameter, not the state
  const S ct = has_mass ? P.m_t * P.c / mth : z;
  const S It = has_mass ? P.I_t + P.m_t * P.m_h * P.c * P.c / mth : P.I_t;
  const int par = root - 1;  // -1 (world) or the y root joint
  m.bodies[root + kStanceShank] = Body<S>{
      "stance_shank",       par, JointType::Revolute, minus_z, id, P.m_l, Vec3<S>{z, P.d_l, z},
      planar_inertia(P.I_l)};
  m.bodies[root + kStanceThigh] =
      Body<S>{"stance_thigh", root + kStanceShank,   JointType::Prismatic, Vec3<S>{z, one, z}, id,
              P.m_u,          Vec3<S>{z, -P.b_u, z}, planar_inertia(P.I_u)};
  m.bodies[root + kTorso] = Body<S>{"torso", root + kStanceThigh, JointType::Revolute, minus_z, id,
                                    mth,     Vec3<S>{z, ct, z},   planar_inertia(It)};
  m.bodies[root + kSwingThigh] =
      Body<S>{"swing_thigh", root + kStanceThigh,   JointType::Revolute,  minus_z, id,
              P.m_u,         Vec3<S>{z, -P.b_u, z}, planar_inertia(P.I_u)};
  m.bodies[root + kSwingShank] =
      Body<S>{"swing_shank", root + kSwingThigh,   JointType::Prismatic, Vec3<S>{z, -one, z}, id,
              P.m_l,         Vec3<S>{z, P.d_l, z}, planar_inertia(P.I_l)};
  m.gravity = Vec3<S>{z, -P.g, z};
}

}  // namespace detail

/// The stance-pinned tree (5 joints, theta = A q).
template <class S>
multibody::Model<S, 5> pinned_tree(const BasicFiveLinkParams<S>& P) {
  multibody::Model<S, 5> m;
  detail::add_bodies(P, m, 0);
  return m;
}

/// The extended tree (7 joints: x, y prismatic roots, then the five bodies; theta_e = A_e q_e).
template <class S>
multibody::Model<S, 7> extended_tree(const BasicFiveLinkParams<S>& P) {
  using multibody::Body;
  using multibody::JointType;
  using multibody::Vec3;
  const S z(0.0), one(1.0);
  multibody::Model<S, 7> m;
  const auto id = multibody::identity_transform<S>();
  m.bodies[0] = Body<S>{"foot_x", -1, JointType::Prismatic, Vec3<S>{one, z, z},
                        id,       z,  Vec3<S>{z, z, z},     multibody::zero_mat3<S>()};
  m.bodies[1] = Body<S>{"foot_y", 0, JointType::Prismatic, Vec3<S>{z, one, z},
                        id,       z, Vec3<S>{z, z, z},     multibody::zero_mat3<S>()};
  detail::add_bodies(P, m, 2);
  return m;
}

}  // namespace five_link

/// The robot: its parameters and both trees, built and validated once (constant; no workspace).
template <class S = double>
struct BasicFiveLinkModel {
  BasicFiveLinkParams<S> params;
  multibody::Model<S, 5> pinned;
  multibody::Model<S, 7> extended;
  multibody::CoordinateMap<5> map{five_link::detail::coordinate_matrix<5>()};      ///< theta = A q
  multibody::CoordinateMap<7> ext_map{five_link::detail::coordinate_matrix<7>()};  ///< A_e

  /// Validates P (throws swc::InvalidArgument) and builds the trees.
  explicit BasicFiveLinkModel(const BasicFiveLinkParams<S>& P = {})
      : params(P), pinned(five_link::pinned_tree(P)), extended(five_link::extended_tree(P)) {
    params.validate();
    pinned.validate();
    extended.validate();
  }
};
using FiveLinkModel = BasicFiveLinkModel<double>;

namespace five_link {

/// The ground-reaction or impulse pair along the ground (n, t).
template <class T>
struct GroundForce {
  T normal;           ///< along n = (sin s, cos s) [N or N s]; > 0 pushes the robot up
  T tangent;          ///< along t = (cos s, -sin s) [N or N s]; +x downhill
  T friction_margin;  ///< mu normal - |tangent|: >= 0 (with normal > 0) inside the friction cone
};

/// M(q) (5 x 5) [kg m^2, kg m, kg], symmetric positive definite.
template <class T, class S>
multibody::Matrix<T, 5, 5> mass_matrix(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  return R.map.pull_back(multibody::mass_matrix(R.pinned, R.map.to_joint(q)));
}

/// h(q, qd) (5): Coriolis, centrifugal and gravity terms of M qdd + h = Q_spring + B u.
template <class T, class S>
Vec5<T> bias_forces(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd) {
  return R.map.pull_back(multibody::bias_forces(R.pinned, R.map.to_joint(q), R.map.to_joint(qd)));
}

/// The gravity part of h, dV_g/dq (5).
template <class T, class S>
Vec5<T> gravity_forces(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  return R.map.pull_back(multibody::gravity_forces(R.pinned, R.map.to_joint(q)));
}

/// Q_spring (5): (0, 0, k_l (r0 - q3) - c_l qd3, k_l (r0 - q4) - c_l qd4, 0) [N].
template <class T, class S>
Vec5<T> spring_forces(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd) {
  const auto& P = R.params;
  const T k = param_cast<T>(P.k_l), cl = param_cast<T>(P.c_l), r0 = param_cast<T>(P.r0);
  return {T(0.0), T(0.0), k * (r0 - q[2]) - cl * qd[2], k * (r0 - q[3]) - cl * qd[3], T(0.0)};
}

/// B u (5) for u = (rho1, rho2, tau1, tau2): (tau1, tau2, rho1, rho2, -(tau1 + tau2)).
template <class T>
Vec5<T> input_forces(const Input4<T>& u) {
  return {u[2], u[3], u[0], u[1], -(u[2] + u[3])};
}

/// The constant input matrix B (5 x 4) of B u.
inline multibody::Matrix<double, 5, 4> input_matrix() {
  return {{{0, 0, 1, 0}, {0, 0, 0, 1}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, -1, -1}}};
}

/// qdd = M^-1 (Q_spring + B u - h) (5).
template <class T, class S>
Vec5<T> accelerations(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd,
                      const Input4<T>& u) {
  const auto M = mass_matrix(R, q);
  const auto h = bias_forces(R, q, qd);
  const auto Qs = spring_forces(R, q, qd);
  const auto Qu = input_forces(u);
  Vec5<T> rhs;
  for (int i = 0; i < 5; ++i) rhs[i] = Qs[i] + Qu[i] - h[i];
  return multibody::solve_spd(M, rhs);
}

/// (q, qd) of a state x (10).
template <class T>
Vec5<T> positions(const State10<T>& x) {
  return {x[0], x[1], x[2], x[3], x[4]};
}
template <class T>
Vec5<T> rates(const State10<T>& x) {
  return {x[5], x[6], x[7], x[8], x[9]};
}

/// The flow dx/dt = (qd, qdd) (10).
template <class T, class S>
State10<T> flow(const BasicFiveLinkModel<S>& R, const State10<T>& x, const Input4<T>& u) {
  const auto q = positions(x), qd = rates(x);
  const auto a = accelerations(R, q, qd, u);
  return {qd[0], qd[1], qd[2], qd[3], qd[4], a[0], a[1], a[2], a[3], a[4]};
}

/// T = 1/2 qd^T M qd [J] (summed body by body).
template <class T, class S>
T kinetic_energy(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd) {
  return multibody::kinetic_energy(R.pinned, R.map.to_joint(q), R.map.to_joint(qd));
}
/// V_g = g sum m_i y_i [J], the stance foot at height 0.
template <class T, class S>
T gravity_potential(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  return multibody::gravity_potential(R.pinned, R.map.to_joint(q));
}
/// V_s = k_l/2 ((q3 - r0)^2 + (q4 - r0)^2) [J].
template <class T, class S>
T spring_potential(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  const T r0 = param_cast<T>(R.params.r0);
  const T d3 = q[2] - r0, d4 = q[3] - r0;
  return T(0.5) * param_cast<T>(R.params.k_l) * (d3 * d3 + d4 * d4);
}
/// E = T + V_g + V_s [J].
template <class T, class S>
T energy(const BasicFiveLinkModel<S>& R, const State10<T>& x) {
  const auto q = positions(x);
  return kinetic_energy(R, q, rates(x)) + gravity_potential(R, q) + spring_potential(R, q);
}

/// The whole robot's centre of mass (x, y) [m] and its velocity [m/s].
template <class T, class S>
std::array<T, 2> center_of_mass(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  const auto c = multibody::center_of_mass(R.pinned, R.map.to_joint(q));
  return {c.x, c.y};
}
template <class T, class S>
std::array<T, 2> com_velocity(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd) {
  const auto v = multibody::com_velocity(R.pinned, R.map.to_joint(q), R.map.to_joint(qd));
  return {v.x, v.y};
}

/// World positions [m] of the hip, the swing foot and the torso's CoM (stance foot at 0).
template <class T, class S>
std::array<T, 2> hip_position(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  multibody::Data<T, 5> d;
  multibody::forward_kinematics(R.pinned, R.map.to_joint(q), multibody::zero_vector<T, 5>(), d);
  const auto p = multibody::point_position(R.pinned, d, kStanceThigh, multibody::zero_vec3<T>());
  return {p.x, p.y};
}
template <class T, class S>
std::array<T, 2> swing_foot_position(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  multibody::Data<T, 5> d;
  multibody::forward_kinematics(R.pinned, R.map.to_joint(q), multibody::zero_vector<T, 5>(), d);
  const auto p = multibody::point_position(R.pinned, d, kSwingShank, multibody::zero_vec3<T>());
  return {p.x, p.y};
}
template <class T, class S>
std::array<T, 2> torso_com_position(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  multibody::Data<T, 5> d;
  multibody::forward_kinematics(R.pinned, R.map.to_joint(q), multibody::zero_vector<T, 5>(), d);
  const T z(0.0);
  const auto p = multibody::point_position(R.pinned, d, kTorso,
                                           multibody::Vec3<T>{z, param_cast<T>(R.params.c), z});
  return {p.x, p.y};
}

/// The ground normal n = (sin s, cos s) and tangent t = (cos s, -sin s).
template <class T, class S>
std::array<T, 2> ground_normal(const BasicFiveLinkModel<S>& R) {
  const T s = param_cast<T>(R.params.slope);
  return {math::sin(s), math::cos(s)};
}
template <class T, class S>
std::array<T, 2> ground_tangent(const BasicFiveLinkModel<S>& R) {
  const T s = param_cast<T>(R.params.slope);
  return {math::cos(s), -math::sin(s)};
}

/// Height above the ground line, along n, of a world point p relative to the stance foot.
template <class T, class S>
T height_above_ground(const BasicFiveLinkModel<S>& R, const std::array<T, 2>& p) {
  const auto n = ground_normal<T>(R);
  return p[0] * n[0] + p[1] * n[1];
}

/// Swing-foot height (p_sw . n) [m]: heel strike where it crosses 0 downwards.
template <class T, class S>
T swing_foot_height(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  return height_above_ground(R, swing_foot_position(R, q));
}
/// Hip height (p_h . n) [m]: the robot has fallen at 0.
template <class T, class S>
T hip_height(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  return height_above_ground(R, hip_position(R, q));
}
/// Torso-CoM height ((p_h + c e(q5)) . n) [m]: the robot has fallen at 0.
template <class T, class S>
T torso_com_height(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  return height_above_ground(R, torso_com_position(R, q));
}

/// Angular momentum of the whole robot about the world point p (z component, [kg m^2/s];
/// positive counter-clockwise, i.e. towards -q).
template <class T, class S>
T angular_momentum_about(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd,
                         const std::array<T, 2>& p) {
  const T z(0.0);
  return multibody::angular_momentum_about(R.pinned, R.map.to_joint(q), R.map.to_joint(qd),
                                           multibody::Vec3<T>{p[0], p[1], z})
      .z;
}

/// The ground reaction F on the stance foot, world (x, y) [N], for the state (q, qd) and inputs u:
/// the root forces of the extended tree's inverse dynamics at qe = (0, 0, q), qde = (0, 0, qd),
/// qdde = (0, 0, qdd) with qdd from the equations of motion (= m_tot (a_com - g_vec)).
template <class T, class S>
std::array<T, 2> ground_reaction_xy(const BasicFiveLinkModel<S>& R, const Vec5<T>& q,
                                    const Vec5<T>& qd, const Input4<T>& u) {
  const Vec5<T> qdd = accelerations(R, q, qd, u);
  const T z(0.0);
  const auto th = R.map.to_joint(q), thd = R.map.to_joint(qd), thdd = R.map.to_joint(qdd);
  const multibody::Vector<T, 7> e{z, z, th[0], th[1], th[2], th[3], th[4]};
  const multibody::Vector<T, 7> ed{z, z, thd[0], thd[1], thd[2], thd[3], thd[4]};
  const multibody::Vector<T, 7> edd{z, z, thdd[0], thdd[1], thdd[2], thdd[3], thdd[4]};
  const auto tau = multibody::inverse_dynamics(R.extended, e, ed, edd);
  return {tau[0], tau[1]};
}

/// A world vector resolved along (n, t), with the friction margin mu normal - |tangent|.
template <class T, class S>
GroundForce<T> resolve_on_ground(const BasicFiveLinkModel<S>& R, const std::array<T, 2>& F) {
  const auto n = ground_normal<T>(R), t = ground_tangent<T>(R);
  const T fn = F[0] * n[0] + F[1] * n[1];
  const T ft = F[0] * t[0] + F[1] * t[1];
  const T aft = select(ft < T(0.0), -ft, ft);
  return {fn, ft, param_cast<T>(R.params.mu) * fn - aft};
}

/// The stance-foot ground reaction (fn, ft) [N] and its friction margin.
template <class T, class S>
GroundForce<T> ground_reaction(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd,
                               const Input4<T>& u) {
  return resolve_on_ground(R, ground_reaction_xy(R, q, qd, u));
}

/// Whether a (double) ground force keeps the contact: normal > 0 and |tangent| <= mu normal.
inline bool in_friction_cone(const GroundForce<double>& f) {
  return f.normal > 0.0 && f.friction_margin >= 0.0;
}

}  // namespace five_link
}  // namespace swc
