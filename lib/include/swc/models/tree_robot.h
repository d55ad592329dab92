// swc/models/tree_robot.h — a walking robot described as a kinematic tree (a model file of kind
// "tree", io/tree_model_file.h): its description, the multibody trees built from it, and its
// stance dynamics, energies, ground reaction and heel-strike impact, on any scalar T.
//
// Description (TreeRobotSpec, plain data, runtime-sized). Bodies 0..N-1 in file order, each with
// one joint (revolute or prismatic) to its parent (-1 = the world), a placement of the joint frame
// in the parent's body frame (origin, rotation), mass, centre of mass and rotational inertia about
// the centre of mass in body coordinates (multibody/tree.h). The joint coordinates theta (N) are
// the state's positions, in body order: x = (theta, theta_dot) (2N).
//   * stance foot: a body point that the joints keep at the world origin (the tree is pinned
//     there: the root joint sits at the foot); swing foot: the body point that strikes.
//   * springs on joints:  Q_i = k_i (theta0_i - theta_i) - c_i theta_dot_i,
//     V_s = sum k_i/2 (theta_i - theta0_i)^2.
//   * actuated joints: input u_k is the generalised force on joint actuated[k] (N m or N).
//   * gravity g along -y; the ground is the plane through the stance foot with normal
//     n = (sin s, cos s, 0), descending by s = slope in +x; tangent t = (cos s, -sin s, 0), lateral
//     direction z; friction coefficient mu.
//   * fall points: named body points; the robot has fallen when one reaches the ground.
//   * impact: the joints locked by the heel-strike impulse (e.g. telescopic legs) and the
//     relabelling matrix R (theta+ = R theta-, theta_dot+ = R theta_dot+ after the impulse), or no
//     R (heel strike then ends the run).
// TreeRobotSpec::validate() checks everything (see lib/src/models/tree_robot.cc and
// docs/bring-your-own-model.md): names, ranges, the tree order, a planar tree staying in the x-y
// plane, the stance foot pinned at the origin, M(theta) positive definite and, for R, that it is
// an involution that maps the robot onto itself with the legs exchanged:
//   R R = 1,  p_sw(R theta) = -p_sw(theta),  c(R theta) = c(theta) - p_sw(theta) (c: the centre
//   of mass),  I_c(R theta) = I_c(theta) (the rotational inertia about c, world axes),
//   V_s(R theta) = V_s(theta),
// at sample configurations (to 1e-9 relative). (M(theta) itself is not invariant: R theta_dot
// describes the motion with the new stance foot at rest, the same motion only when the swing
// foot is at rest, as after an impact.)
//
// Why a compile-time N. The multibody algorithms and the HybridSystem concept have fixed sizes
// (Model<S, N>, std::array state of kDim = 2N), which keeps them branch-free and allocation-free
// on Jets and SIMD batches. A file's N is known only at run time, so TreeRobot<N> is a template and
// with_tree_dof(n, f) dispatches a runtime n in 1..kMaxTreeJoints to f(std::integral_constant<int,
// N>) — a fixed maximum of instantiations, each of them exact-sized.
//
// Trees (TreeRobot<N>): `pinned` (N joints, the file's tree) and `extended` (N + 3 joints: three
// prismatic roots along the world x, y, z axes carry the stance foot at (x_f, y_f, z_f), then the
// same bodies), theta_e = (x_f, y_f, z_f, theta). For a planar tree the z root never moves.
//
// Equations of motion  M(theta) theta_ddot + h(theta, theta_dot) = Q_spring + Q_u (CRBA, RNEA;
// Featherstone, Rigid Body Dynamics Algorithms, 2008, ch. 5-6). E = T + V_g + V_s with
// V_g = -sum m_i gravity . c_i (zero at the stance foot's height).
//
// Heel strike (impulse-momentum on theta_e; the stance foot at rest before): with M_e and the
// constraint Jacobian J_c ((3 + N) x (N + 3): the swing foot's world velocity, then one row e_j per
// locked joint j; unlocked joints' rows are zero and regularised by S_jj = 1 so their impulse is 0)
//   M_e (v+ - v-) = J_c^T Lambda,  J_c v+ = 0;  X = M_e^-1 J_c^T, S = J_c X, Lambda = -S^-1 J_c v-.
// Lambda = (foot impulse world x, y, z [N s]; locking impulses on the locked joints).
// T- - T+ = 1/2 (v+ - v-)^T M_e (v+ - v-) >= 0.
//
// Every dynamics function is a template on T (double, ceres::Jet, swc::Batch<W>), branch-free in
// T; the branches are on the description (parameters) only.
//
//   const TreeRobot<5> robot(spec);   // validates; spec.dof() must be 5
//   const auto a = tree_robot::accelerations(robot, theta, theta_dot, tree_robot::zero<double,
//   5>());
#pragma once

#include <array>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/math.h"
#include "swc/core/scalar.h"
#include "swc/multibody/centroidal.h"
#include "swc/multibody/crba.h"
#include "swc/multibody/dense.h"
#include "swc/multibody/energy.h"
#include "swc/multibody/forward_dynamics.h"
#include "swc/multibody/jacobian.h"
#include "swc/multibody/kinematics.h"
#include "swc/multibody/rnea.h"
#include "swc/multibody/tree.h"

namespace swc {

/// The largest tree a TreeRobot / the command line is instantiated for.
inline constexpr int kMaxTreeJoints = 12;
/// The largest number of fall points (terminal guards).
inline constexpr int kMaxTreeFallPoints = 4;

/// One body and its joint, as a model file describes it (units m, kg, kg m^2).
struct TreeBodySpec {
  std::string name;
  int parent = -1;         ///< index of the parent body, -1 = the world; < own index
  std::string joint_name;  ///< the joint coordinate's name (CSV columns)
  multibody::JointType joint = multibody::JointType::Revolute;
  multibody::Vec3<double> axis{0.0, 0.0, 1.0};    ///< unit, in joint-frame coordinates
  multibody::Vec3<double> origin{0.0, 0.0, 0.0};  ///< joint frame origin in the parent frame [m]
  multibody::Mat3<double> rotation =
      multibody::identity3<double>();          ///< columns: joint axes in parent
  double mass = 0.0;                           ///< [kg]
  multibody::Vec3<double> com{0.0, 0.0, 0.0};  ///< body coordinates [m]
  multibody::Mat3<double> inertia = multibody::zero_mat3<double>();  ///< about the CoM [kg m^2]
};

/// A named point fixed in a body.
struct TreePointSpec {
  std::string name;
  int body = -1;
  multibody::Vec3<double> point{0.0, 0.0, 0.0};  ///< body coordinates [m]
};

/// A spring and damper on one joint.
struct TreeSpringSpec {
  int joint = -1;
  double stiffness = 0.0;  ///< [N m/rad or N/m], >= 0
  double natural = 0.0;    ///< theta0 [rad or m]
  double damping = 0.0;    ///< [N m s/rad or N s/m], >= 0
};

/// The whole description (see the top of this header).
struct TreeRobotSpec {
  std::string description;  ///< free text
  bool planar = true;       ///< every body moves in the x-y plane (checked)
  std::vector<TreeBodySpec> bodies;
  TreePointSpec stance_foot, swing_foot;
  std::vector<TreePointSpec> fall_points;
  std::vector<TreeSpringSpec> springs;
  std::vector<int> actuated;       ///< joints taking the inputs u, in input order
  std::vector<int> impact_locked;  ///< joints locked by the heel-strike impulse
  std::optional<std::vector<std::vector<double>>> relabel;  ///< R (N x N), rows
  double g = 9.81;                                          ///< [m/s^2], > 0
  double slope = 0.0;                                       ///< [rad], |slope| < pi/4
  double mu = 0.7;                                          ///< friction coefficient, > 0
  /// The file's named numbers ("parameters"), by name: the file may write an expression of them
  /// wherever it writes a number (io/tree_model_file.h). Their current values.
  std::vector<std::pair<std::string, double>> parameters;
  /// The file's text and name, kept to read it again with other parameter values
  /// (io::with_tree_parameter); empty for a description built in code.
  std::string source_text, source_name;

  int dof() const { return static_cast<int>(bodies.size()); }
  /// The joint names, in coordinate order.
  std::vector<std::string> joint_names() const;
  /// Throws swc::InvalidArgument naming the first problem (see the top of this header).
  void validate() const;
};

/// Calls f(std::integral_constant<int, N>{}) for N = n (1 <= n <= kMaxTreeJoints) and returns its
/// result; throws swc::InvalidArgument for another n.
template <class F>
auto with_tree_dof(int n, F&& f) {
  if (n < 1 || n > kMaxTreeJoints)
    throw InvalidArgument("the tree has " + std::to_string(n) +
                          " joints: expected 1 <= joints <= " + std::to_string(kMaxTreeJoints));
  using R = decltype(f(std::integral_constant<int, 1>{}));
  constexpr auto sizes = std::make_integer_sequence<int, kMaxTreeJoints>{};
  if constexpr (std::is_void_v<R>) {
    [&]<int... I>(std::integer_sequence<int, I...>) {
      ((n == I + 1 ? (f(std::integral_constant<int, I + 1>{}), true) : false) || ...);
    }
    (sizes);
  } else {
    std::optional<R> r;
    [&]<int... I>(std::integer_sequence<int, I...>) {
      ((n == I + 1 ? (r.emplace(f(std::integral_constant<int, I + 1>{})), true) : false) || ...);
    }
    (sizes);
    return std::move(*r);
  }
}

namespace tree_robot {

/// The multibody tree of a description, with `roots` prismatic root joints (world x, y, z) below
/// it (0: pinned; 3: extended). N = spec.dof() + roots (checked by the caller).
template <int N>
multibody::Model<double, N> build_model(const TreeRobotSpec& spec, int roots) {
  SWC_CHECK(spec.dof() + roots == N, "build_model: size mismatch");
  multibody::Model<double, N> m;
  const multibody::Vec3<double> axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int r = 0; r < roots; ++r)
    m.bodies[r] = multibody::Body<double>{
        std::string("foot_") + "xyz"[r],         r - 1,
        multibody::JointType::Prismatic,         axes[r],
        multibody::identity_transform<double>(), 0.0,
        multibody::zero_vec3<double>(),          multibody::zero_mat3<double>()};
  for (int i = 0; i < spec.dof(); ++i) {
    const TreeBodySpec& b = spec.bodies[i];
    m.bodies[roots + i] = multibody::Body<double>{b.name,
                                                  b.parent < 0 ? roots - 1 : b.parent + roots,
                                                  b.joint,
                                                  b.axis,
                                                  multibody::pose(b.rotation, b.origin),
                                                  b.mass,
                                                  b.com,
                                                  b.inertia};
  }
  m.gravity = {0.0, -spec.g, 0.0};
  return m;
}

}  // namespace tree_robot

/// The robot built from a validated description: constant (no workspace).
template <int N>
struct TreeRobot {
  static_assert(N >= 1 && N <= kMaxTreeJoints);
  static constexpr int kDof = N;
  static constexpr int kExt = N + 3;

  TreeRobotSpec spec;
  multibody::Model<double, N> pinned;
  multibody::Model<double, N + 3> extended;
  std::array<double, N> stiffness{}, natural{}, damping{};  ///< zero where there is no spring
  std::array<double, N> locked{};                           ///< 1 for a locked joint, else 0
  multibody::Matrix<double, N, N> R{};                      ///< relabelling (identity if none)
  bool has_relabel = false;

  /// Validates spec (throws swc::InvalidArgument) and builds the trees; spec.dof() must be N.
  explicit TreeRobot(TreeRobotSpec s) : spec(std::move(s)) {
    if (spec.dof() != N)
      throw InvalidArgument("the tree has " + std::to_string(spec.dof()) + " joints: expected " +
                            std::to_string(N));
    spec.validate();
    pinned = tree_robot::build_model<N>(spec, 0);
    extended = tree_robot::build_model<N + 3>(spec, 3);
    for (const auto& sp : spec.springs) {
      stiffness[sp.joint] = sp.stiffness;
      natural[sp.joint] = sp.natural;
      damping[sp.joint] = sp.damping;
    }
    for (int j : spec.impact_locked) locked[j] = 1.0;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) R[i][j] = spec.relabel ? (*spec.relabel)[i][j] : (i == j);
    has_relabel = spec.relabel.has_value();
  }
};

namespace tree_robot {

template <class T, int N>
using Vec = multibody::Vector<T, N>;

template <class T, int N>
Vec<T, N> zero() {
  return multibody::zero_vector<T, N>();
}

/// The ground force or impulse resolved on the ground (n, t, z).
template <class T>
struct GroundForce {
  T normal;   ///< along n [N or N s]; > 0 pushes the robot up
  T tangent;  ///< along t = (cos s, -sin s, 0) [N or N s]; +x downhill
  T lateral;  ///< along z [N or N s] (0 for a planar tree)
};

/// M(theta) (N x N), symmetric positive definite.
template <class T, int N>
multibody::Matrix<T, N, N> mass_matrix(const TreeRobot<N>& R, const Vec<T, N>& th) {
  return multibody::mass_matrix(R.pinned, th);
}
/// h(theta, theta_dot) (N): Coriolis, centrifugal and gravity terms.
template <class T, int N>
Vec<T, N> bias_forces(const TreeRobot<N>& R, const Vec<T, N>& th, const Vec<T, N>& thd) {
  return multibody::bias_forces(R.pinned, th, thd);
}
/// Q_spring (N): k (theta0 - theta) - c theta_dot on every joint (zero without a spring).
template <class T, int N>
Vec<T, N> spring_forces(const TreeRobot<N>& R, const Vec<T, N>& th, const Vec<T, N>& thd) {
  Vec<T, N> Q;
  for (int i = 0; i < N; ++i)
    Q[i] = T(R.stiffness[i]) * (T(R.natural[i]) - th[i]) - T(R.damping[i]) * thd[i];
  return Q;
}
/// Q_u (N) for the inputs u (the first spec.actuated.size() entries of u are used).
template <class T, int N>
Vec<T, N> input_forces(const TreeRobot<N>& R, const Vec<T, N>& u) {
  Vec<T, N> Q = zero<T, N>();
  for (std::size_t k = 0; k < R.spec.actuated.size(); ++k)
    Q[R.spec.actuated[k]] = Q[R.spec.actuated[k]] + u[k];
  return Q;
}
/// theta_ddot = M^-1 (Q_spring + Q_u - h), by the tree-sparse L^T D L (forward_dynamics.h).
template <class T, int N>
Vec<T, N> accelerations(const TreeRobot<N>& R, const Vec<T, N>& th, const Vec<T, N>& thd,
                        const Vec<T, N>& u) {
  auto M = mass_matrix(R, th);
  const auto h = bias_forces(R, th, thd);
  const auto Qs = spring_forces(R, th, thd);
  const auto Qu = input_forces(R, u);
  Vec<T, N> r;
  for (int i = 0; i < N; ++i) r[i] = Qs[i] + Qu[i] - h[i];
  multibody::ltdl_factor(R.pinned, M);
  multibody::ltdl_solve(R.pinned, M, r);
  return r;
}

template <class T, int N>
Vec<T, N> positions(const std::array<T, 2 * N>& x) {
  Vec<T, N> q;
  for (int i = 0; i < N; ++i) q[i] = x[i];
  return q;
}
template <class T, int N>
Vec<T, N> rates(const std::array<T, 2 * N>& x) {
  Vec<T, N> q;
  for (int i = 0; i < N; ++i) q[i] = x[N + i];
  return q;
}
template <class T, int N>
std::array<T, 2 * N> state(const Vec<T, N>& q, const Vec<T, N>& qd) {
  std::array<T, 2 * N> x;
  for (int i = 0; i < N; ++i) {
    x[i] = q[i];
    x[N + i] = qd[i];
  }
  return x;
}

/// dx/dt = (theta_dot, theta_ddot) (2N).
template <class T, int N>
std::array<T, 2 * N> flow(const TreeRobot<N>& R, const std::array<T, 2 * N>& x,
                          const Vec<T, N>& u) {
  const auto q = positions<T, N>(x), qd = rates<T, N>(x);
  return state<T, N>(qd, accelerations(R, q, qd, u));
}

template <class T, int N>
T kinetic_energy(const TreeRobot<N>& R, const Vec<T, N>& th, const Vec<T, N>& thd) {
  return multibody::kinetic_energy(R.pinned, th, thd);
}
template <class T, int N>
T gravity_potential(const TreeRobot<N>& R, const Vec<T, N>& th) {
  return multibody::gravity_potential(R.pinned, th);
}
template <class T, int N>
T spring_potential(const TreeRobot<N>& R, const Vec<T, N>& th) {
  T V = T(0.0);
  for (int i = 0; i < N; ++i) {
    const T d = th[i] - T(R.natural[i]);
    V = V + T(0.5 * R.stiffness[i]) * (d * d);
  }
  return V;
}
/// E = T + V_g + V_s [J].
template <class T, int N>
T energy(const TreeRobot<N>& R, const std::array<T, 2 * N>& x) {
  const auto q = positions<T, N>(x);
  return kinetic_energy(R, q, rates<T, N>(x)) + gravity_potential(R, q) + spring_potential(R, q);
}

/// World position [m] of a body point (stance foot at the origin).
template <class T, int N>
multibody::Vec3<T> point_position(const TreeRobot<N>& R, const Vec<T, N>& th, int body,
                                  const multibody::Vec3<double>& p) {
  multibody::Data<T, N> d;
  multibody::forward_kinematics(R.pinned, th, zero<T, N>(), d);
  return multibody::point_position(R.pinned, d, body, p);
}

template <class T, int N>
multibody::Vec3<T> ground_normal(const TreeRobot<N>& R) {
  const T s(R.spec.slope);
  return {math::sin(s), math::cos(s), T(0.0)};
}
template <class T, int N>
multibody::Vec3<T> ground_tangent(const TreeRobot<N>& R) {
  const T s(R.spec.slope);
  return {math::cos(s), -math::sin(s), T(0.0)};
}
/// Height p . n of a world point above the ground through the stance foot [m].
template <class T, int N>
T height(const TreeRobot<N>& R, const multibody::Vec3<T>& p) {
  return multibody::dot(p, ground_normal<T>(R));
}
template <class T, int N>
multibody::Vec3<T> swing_foot_position(const TreeRobot<N>& R, const Vec<T, N>& th) {
  return point_position(R, th, R.spec.swing_foot.body, R.spec.swing_foot.point);
}
template <class T, int N>
T swing_foot_height(const TreeRobot<N>& R, const Vec<T, N>& th) {
  return height(R, swing_foot_position(R, th));
}
/// Height of fall point k [m].
template <class T, int N>
T fall_point_height(const TreeRobot<N>& R, const Vec<T, N>& th, int k) {
  const TreePointSpec& p = R.spec.fall_points[k];
  return height(R, point_position(R, th, p.body, p.point));
}

/// A world vector resolved on (n, t, z).
template <class T, int N>
GroundForce<T> resolve_on_ground(const TreeRobot<N>& R, const multibody::Vec3<T>& F) {
  return {multibody::dot(F, ground_normal<T>(R)), multibody::dot(F, ground_tangent<T>(R)), F.z};
}

/// The extended coordinates (0, 0, 0, theta).
template <class T, int N>
Vec<T, N + 3> extend(const Vec<T, N>& th) {
  Vec<T, N + 3> e;
  e[0] = e[1] = e[2] = T(0.0);
  for (int i = 0; i < N; ++i) e[3 + i] = th[i];
  return e;
}

/// The ground reaction on the stance foot, world (x, y, z) [N]: the root forces of the extended
/// tree's inverse dynamics with the foot at rest (Newton's law for the whole robot).
template <class T, int N>
multibody::Vec3<T> ground_reaction_xyz(const TreeRobot<N>& R, const Vec<T, N>& th,
                                       const Vec<T, N>& thd, const Vec<T, N>& u) {
  const auto thdd = accelerations(R, th, thd, u);
  const auto tau = multibody::inverse_dynamics(R.extended, extend<T, N>(th), extend<T, N>(thd),
                                               extend<T, N>(thdd));
  return {tau[0], tau[1], tau[2]};
}
template <class T, int N>
GroundForce<T> ground_reaction(const TreeRobot<N>& R, const Vec<T, N>& th, const Vec<T, N>& thd,
                               const Vec<T, N>& u) {
  return resolve_on_ground(R, ground_reaction_xyz(R, th, thd, u));
}
/// mu normal - |(tangent, lateral)|: >= 0 (with normal > 0) inside the friction cone.
inline double friction_margin(double mu, const GroundForce<double>& f) {
  return mu * f.normal - std::sqrt(f.tangent * f.tangent + f.lateral * f.lateral);
}

template <class T, int N>
struct TreeImpact {
  Vec<T, N> theta_dot_plus;                   ///< after the impulse, before relabelling
  multibody::Vec3<T> trailing_foot_velocity;  ///< old stance foot, world [m/s]
  GroundForce<T> foot_impulse;                ///< on the striking foot [N s]
  Vec<T, N> lock_impulse;                     ///< on each locked joint (0 elsewhere) [N s or N m s]
  T trailing_foot_vn;           ///< old stance foot's normal velocity after [m/s]; > 0 lifts
  T kinetic_energy_loss;        ///< T- - T+ >= 0 [J]
  std::array<T, 2 * N> x_plus;  ///< (R theta, R theta_dot+), or unrelabelled without R
};

/// The heel strike at x- (see the top).
template <class T, int N>
TreeImpact<T, N> impact(const TreeRobot<N>& R, const std::array<T, 2 * N>& xm) {
  constexpr int E = N + 3;
  const auto th = positions<T, N>(xm), thd = rates<T, N>(xm);
  const auto e = extend<T, N>(th);
  const auto Me = multibody::mass_matrix(R.extended, e);
  const auto Jp =
      multibody::point_jacobian(R.extended, e, 3 + R.spec.swing_foot.body, R.spec.swing_foot.point);
  multibody::Matrix<T, E, E> Jc = multibody::zero_matrix<T, E, E>();  // rows: 3 foot, N joints
  for (int r = 0; r < 3; ++r) Jc[r] = Jp[r];
  for (int j = 0; j < N; ++j) Jc[3 + j][3 + j] = T(R.locked[j]);
  const auto vm = extend<T, N>(thd);
  const auto X = multibody::solve_spd(Me, multibody::transpose(Jc));  // E x E
  auto S = multibody::matmul(Jc, X);
  for (int j = 0; j < N; ++j) S[3 + j][3 + j] = S[3 + j][3 + j] + T(1.0 - R.locked[j]);
  const auto Jv = multibody::matvec(Jc, vm);
  Vec<T, E> minus_Jv;
  for (int i = 0; i < E; ++i) minus_Jv[i] = -Jv[i];
  const auto lam = multibody::solve_spd(S, minus_Jv);
  const auto dv = multibody::matvec(X, lam);
  Vec<T, E> vp;
  for (int i = 0; i < E; ++i) vp[i] = vm[i] + dv[i];

  TreeImpact<T, N> r;
  for (int i = 0; i < N; ++i) {
    r.theta_dot_plus[i] = vp[3 + i];
    r.lock_impulse[i] = lam[3 + i];
  }
  r.trailing_foot_velocity = {vp[0], vp[1], vp[2]};
  r.foot_impulse = resolve_on_ground(R, multibody::Vec3<T>{lam[0], lam[1], lam[2]});
  r.trailing_foot_vn = height(R, r.trailing_foot_velocity);
  r.kinetic_energy_loss = T(0.5) * multibody::dot(dv, multibody::matvec(Me, dv));
  Vec<T, N> q = th, qd = r.theta_dot_plus;
  if (R.has_relabel) {
    for (int i = 0; i < N; ++i) {
      T a = T(0.0), b = T(0.0);
      for (int j = 0; j < N; ++j) {
        a = a + T(R.R[i][j]) * th[j];
        b = b + T(R.R[i][j]) * r.theta_dot_plus[j];
      }
      q[i] = a;
      qd[i] = b;
    }
  }
  r.x_plus = state<T, N>(q, qd);
  return r;
}

/// Whether a (double) impact is physically consistent: the foot impulse inside the friction cone
/// and the old stance foot lifting off.
template <int N>
bool admissible(const TreeRobot<N>& R, const TreeImpact<double, N>& imp) {
  return imp.foot_impulse.normal > 0.0 && friction_margin(R.spec.mu, imp.foot_impulse) >= 0.0 &&
         imp.trailing_foot_vn > 0.0;
}

}  // namespace tree_robot
}  // namespace swc
