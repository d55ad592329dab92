// tests/common/mechanics_reference.h — an independent reference for the compass biped, built from
// the Cartesian positions of its three point masses and nothing else.
//
// Nothing here calls swc::compass; the tests compare the two. Geometry (docs/derivation.md §1),
// with e(q) = (sin q, cos q) and the stance foot at the origin:
//   hip          r_h = L e(q1)                 mass m1
//   stance mass  r_s = (L - b) e(q1)           mass m2
//   swing mass   r_w = L e(q1) - b e(q2)       mass m2
//   swing foot   r_f = L e(q1) - L e(q2)
// Gravity -g along y. Velocities come from hand-written Jacobians (checked against Jets of the
// positions in compass_model_test.cc); everything else (M as the Hessian of T, Euler–Lagrange,
// momenta, angular momenta, extended-coordinate impact) is built on top of these.
//
// Every function is a template on the scalar type, including nested ceres::Jet (Jet<Jet<double, N>,
// M>), so constants are made with ref::k<T>(c), which also works where T(c) would not compile.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include "swc/models/compass.h"  // CompassParams only: plain data (m1, m2, L, b, g, slope)

namespace swc::ref {

/// Random states per property test in the model suites.
inline constexpr int kSamples = 400;

/// Prints a measured figure beside the test output ("[ measured ] what = err").
inline void report(const char* what, double err) {
  std::cout << "[ measured ] " << what << " = " << std::setprecision(3) << err << "\n";
}

// ---------------------------------------------------------------------------------------------
// Scalars.

template <class T>
struct Konst {
  static T of(double c) { return T(c); }
};
template <class S, int N>
struct Konst<ceres::Jet<S, N>> {
  static ceres::Jet<S, N> of(double c) { return ceres::Jet<S, N>(Konst<S>::of(c)); }
};
/// The constant c as a T, for double and (nested) Jets.
template <class T>
T k(double c) {
  return Konst<T>::of(c);
}

/// The double value of a (nested) Jet.
inline double val(double x) {
  return x;
}
template <class S, int N>
double val(const ceres::Jet<S, N>& x) {
  return val(x.a);
}

template <class T>
using V2 = std::array<T, 2>;

template <class T>
V2<T> add(const V2<T>& a, const V2<T>& b) {
  return {a[0] + b[0], a[1] + b[1]};
}
template <class T>
V2<T> sub(const V2<T>& a, const V2<T>& b) {
  return {a[0] - b[0], a[1] - b[1]};
}
template <class T>
V2<T> scale(const T& s, const V2<T>& a) {
  return {s * a[0], s * a[1]};
}
template <class T>
T dot(const V2<T>& a, const V2<T>& b) {
  return a[0] * b[0] + a[1] * b[1];
}
/// z-component of the planar cross product a x b (counter-clockwise positive).
template <class T>
T cross(const V2<T>& a, const V2<T>& b) {
  return a[0] * b[1] - a[1] * b[0];
}

/// e(q) = (sin q, cos q): unit vector at angle q from the upward vertical, towards +x.
template <class T>
V2<T> e(const T& q) {
  using std::cos;
  using std::sin;
  return {sin(q), cos(q)};
}
/// e'(q) = de/dq = (cos q, -sin q).
template <class T>
V2<T> ed(const T& q) {
  using std::cos;
  using std::sin;
  return {cos(q), -sin(q)};
}

// ---------------------------------------------------------------------------------------------
// Positions and velocities of the point masses (and the swing foot), stance foot at the origin.

template <class T>
struct Points {
  V2<T> hip, stance_mass, swing_mass, swing_foot;
};

template <class T>
Points<T> positions(const CompassParams& P, const T& q1, const T& q2) {
  const T L = k<T>(P.L), b = k<T>(P.b);
  const V2<T> hip = scale(L, e(q1));
  return {hip, scale(L - b, e(q1)), sub(hip, scale(b, e(q2))), sub(hip, scale(L, e(q2)))};
}

/// Velocities from the hand-written Jacobians: r_dot = (dr/dq1) qd1 + (dr/dq2) qd2.
template <class T>
Points<T> velocities(const CompassParams& P, const T& q1, const T& q2, const T& qd1, const T& qd2) {
  const T L = k<T>(P.L), b = k<T>(P.b);
  const V2<T> vh = scale(L * qd1, ed(q1));
  return {vh, scale((L - b) * qd1, ed(q1)), sub(vh, scale(b * qd2, ed(q2))),
          sub(vh, scale(L * qd2, ed(q2)))};
}

/// Kinetic energy sum 1/2 m |v|^2 of the three masses.
template <class T>
T kinetic(const CompassParams& P, const T& q1, const T& q2, const T& qd1, const T& qd2) {
  const Points<T> v = velocities(P, q1, q2, qd1, qd2);
  return k<T>(0.5 * P.m1) * dot(v.hip, v.hip) +
         k<T>(0.5 * P.m2) * dot(v.stance_mass, v.stance_mass) +
         k<T>(0.5 * P.m2) * dot(v.swing_mass, v.swing_mass);
}

/// Potential sum m g y (zero at the stance foot's height).
template <class T>
T potential(const CompassParams& P, const T& q1, const T& q2) {
  const Points<T> r = positions(P, q1, q2);
  return k<T>(P.g) * (k<T>(P.m1) * r.hip[1] + k<T>(P.m2) * (r.stance_mass[1] + r.swing_mass[1]));
}

template <class T>
T lagrangian(const CompassParams& P, const T& q1, const T& q2, const T& qd1, const T& qd2) {
  return kinetic(P, q1, q2, qd1, qd2) - potential(P, q1, q2);
}

/// Total mass.
inline double total_mass(const CompassParams& P) {
  return P.m1 + 2.0 * P.m2;
}

/// Angular momentum (counter-clockwise positive) of all three masses about the point o, all in
/// the frame of the current stance foot.
template <class T>
T angular_momentum(const CompassParams& P, const T& q1, const T& q2, const T& qd1, const T& qd2,
                   const V2<T>& o) {
  const Points<T> r = positions(P, q1, q2);
  const Points<T> v = velocities(P, q1, q2, qd1, qd2);
  return k<T>(P.m1) * cross(sub(r.hip, o), v.hip) +
         k<T>(P.m2) * cross(sub(r.stance_mass, o), v.stance_mass) +
         k<T>(P.m2) * cross(sub(r.swing_mass, o), v.swing_mass);
}

/// Linear momentum of the three masses.
template <class T>
V2<T> linear_momentum(const CompassParams& P, const T& q1, const T& q2, const T& qd1,
                      const T& qd2) {
  const Points<T> v = velocities(P, q1, q2, qd1, qd2);
  return add(scale(k<T>(P.m1), v.hip), scale(k<T>(P.m2), add(v.stance_mass, v.swing_mass)));
}

// ---------------------------------------------------------------------------------------------
// Lagrangian mechanics by automatic differentiation.

/// M(q) as the Hessian of the Cartesian kinetic energy in qd (nested Jets; T is quadratic in qd,
/// so the Hessian is the same at every qd). Returns it at q = (q1, q2), for any outer scalar S.
template <class S>
Eigen::Matrix<S, 2, 2> mass_matrix_hessian(const CompassParams& P, const S& q1, const S& q2) {
  using J1 = ceres::Jet<S, 2>;
  using J2 = ceres::Jet<J1, 2>;
  // Arbitrary qd: the Hessian of a quadratic form does not depend on it.
  const J2 qd1(J1(k<S>(0.7), 0), 0), qd2(J1(k<S>(-1.3), 1), 1);
  const J2 T = kinetic(P, J2(J1(q1)), J2(J1(q2)), qd1, qd2);
  Eigen::Matrix<S, 2, 2> M;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) M(i, j) = T.v[i].v[j];
  return M;
}

/// M(q) = sum m J^T J from the hand-written Jacobians (not a Hessian; used where a second route
/// is wanted and for canonical-form Hamiltonians).
template <class T>
Eigen::Matrix<T, 2, 2> mass_matrix_jacobian(const CompassParams& P, const T& q1, const T& q2) {
  // Columns of the Jacobians are the velocities for unit qd.
  const Points<T> c1 = velocities(P, q1, q2, k<T>(1.0), k<T>(0.0));
  const Points<T> c2 = velocities(P, q1, q2, k<T>(0.0), k<T>(1.0));
  auto term = [&](double m, const V2<T>& a, const V2<T>& b) { return k<T>(m) * dot(a, b); };
  Eigen::Matrix<T, 2, 2> M;
  M(0, 0) = term(P.m1, c1.hip, c1.hip) + term(P.m2, c1.stance_mass, c1.stance_mass) +
            term(P.m2, c1.swing_mass, c1.swing_mass);
  M(0, 1) = term(P.m1, c1.hip, c2.hip) + term(P.m2, c1.stance_mass, c2.stance_mass) +
            term(P.m2, c1.swing_mass, c2.swing_mass);
  M(1, 1) = term(P.m1, c2.hip, c2.hip) + term(P.m2, c2.stance_mass, c2.stance_mass) +
            term(P.m2, c2.swing_mass, c2.swing_mass);
  M(1, 0) = M(0, 1);
  return M;
}

/// Conjugate momenta p = dL/dqd (Jets on qd), for any scalar S.
template <class S>
V2<S> momenta(const CompassParams& P, const S& q1, const S& q2, const S& qd1, const S& qd2) {
  using J = ceres::Jet<S, 2>;
  const J L = lagrangian(P, J(q1), J(q2), J(qd1, 0), J(qd2, 1));
  return {L.v[0], L.v[1]};
}

/// Euler–Lagrange residual  E = d/dt (dL/dqd) - dL/dq - Q  at (q, qd, qdd), with Q = (Q1, Q2).
/// d/dt is taken by the chain rule with a Jet<double, 1> carrying the time direction
/// (q, qd) -> (qd, qdd); dL/dqd and dL/dq by an inner Jet<., 2>.
inline Eigen::Vector2d euler_lagrange_residual(const CompassParams& P,
                                               const std::array<double, 4>& x,
                                               const Eigen::Vector2d& qdd,
                                               const Eigen::Vector2d& Q) {
  using Jt = ceres::Jet<double, 1>;
  const Jt q1(x[0]), q2(x[1]), qd1(x[2]), qd2(x[3]);
  Jt tq1 = q1, tq2 = q2, tqd1 = qd1, tqd2 = qd2;
  tq1.v[0] = x[2];
  tq2.v[0] = x[3];
  tqd1.v[0] = qdd[0];
  tqd2.v[0] = qdd[1];
  const V2<Jt> p = momenta(P, tq1, tq2, tqd1, tqd2);  // p(t); p[i].v[0] = dp_i/dt
  using J = ceres::Jet<double, 2>;
  const J L = lagrangian(P, J(x[0], 0), J(x[1], 1), J(x[2]), J(x[3]));  // dL/dq
  return {p[0].v[0] - L.v[0] - Q[0], p[1].v[0] - L.v[1] - Q[1]};
}

/// qdd solving Euler–Lagrange with generalised force Q. E is affine in qdd,
/// E(qdd) = E(0) + (d^2 L / d qd^2) qdd, and d^2 L / d qd^2 is the Hessian of the kinetic energy
/// (exact by nested Jets; differencing E would cancel digits when M22 = m2 b^2 is small). So
/// qdd = -Hess^-1 E(0).
inline Eigen::Vector2d accelerations(const CompassParams& P, const std::array<double, 4>& x,
                                     const Eigen::Vector2d& Q) {
  const Eigen::Vector2d E0 = euler_lagrange_residual(P, x, Eigen::Vector2d::Zero(), Q);
  return -mass_matrix_hessian(P, x[0], x[1]).fullPivLu().solve(E0);
}

/// Generalised force of the hip torque tau, derived from force couples (virtual work): tau on the
/// swing leg is a pair of forces +-F, |F| = tau / b, perpendicular to the leg, at the swing mass
/// and at the hip; its reaction on the stance leg is the opposite couple at the stance mass and the
/// hip. Q_j = sum_k F_k . d r_k / d q_j, the partials from Jets of the positions.
inline Eigen::Vector2d hip_torque_generalised_force(const CompassParams& P, double q1, double q2,
                                                    double tau) {
  using J = ceres::Jet<double, 2>;
  const Points<J> r = positions(P, J(q1, 0), J(q2, 1));
  // A point on the swing leg at hip - b e(q2) moves with d/dq2 = -b e'(q2): the +q2 direction is
  // -e'(q2). Likewise on the stance leg (below the hip by b) the "+q1 about the hip" direction is
  // -e'(q1).
  const V2<double> t2 = scale(-1.0, ed(q2)), t1 = scale(-1.0, ed(q1));
  const V2<double> F2 = scale(tau / P.b, t2);   // on the swing leg, at the swing mass
  const V2<double> F1 = scale(-tau / P.b, t1);  // reaction on the stance leg, at the stance mass
  Eigen::Vector2d Q;
  for (int j = 0; j < 2; ++j) {
    const V2<double> dw{r.swing_mass[0].v[j], r.swing_mass[1].v[j]};
    const V2<double> ds{r.stance_mass[0].v[j], r.stance_mass[1].v[j]};
    const V2<double> dh{r.hip[0].v[j], r.hip[1].v[j]};
    // Each couple: +F at its mass point, -F at the hip.
    Q[j] = dot(F2, dw) - dot(F2, dh) + dot(F1, ds) - dot(F1, dh);
  }
  return Q;
}

// ---------------------------------------------------------------------------------------------
// The heel-strike impact in extended (floating-base) coordinates q_e = (x_f, y_f, q1, q2), where
// (x_f, y_f) is the old stance foot. Plastic impact at the swing foot, no impulse at the old
// stance foot, no impulsive hip torque:
//   D_e (qd_e+ - qd_e-) = J^T Lambda,   J qd_e+ = 0,   J = d r_foot / d q_e,
// solved as one 6x6 linear system.

struct ExtendedImpact {
  Eigen::Vector4d qde_plus;  ///< (xd_f, yd_f, qd1, qd2) after, old labels
  Eigen::Vector2d impulse;   ///< Lambda: ground impulse on the robot at the new contact [N s]
};

/// Solved in long double: the 6x6 system mixes scales (m2 b^2 next to unit constraint rows) and its
/// double solve has forward errors up to ~1e-13, larger than those of the closed form under test.
inline ExtendedImpact extended_impact(const CompassParams& P, const std::array<double, 4>& xm) {
  using W = long double;
  using M24 = Eigen::Matrix<W, 2, 4>;
  const W q1 = xm[0], q2 = xm[1];
  // Jacobians of each point w.r.t. q_e: [I_2 | d r/d q1 | d r/d q2].
  auto jac = [](const V2<W>& d1, const V2<W>& d2) {
    M24 Jm;
    Jm << 1, 0, d1[0], d2[0], 0, 1, d1[1], d2[1];
    return Jm;
  };
  const V2<W> e1 = ed(q1), e2 = ed(q2), z{0, 0};
  const W L = P.L, b = P.b, m1 = P.m1, m2 = P.m2;
  const M24 Jh = jac(scale(L, e1), z);
  const M24 Js = jac(scale(L - b, e1), z);
  const M24 Jw = jac(scale(L, e1), scale(-b, e2));
  const M24 Jf = jac(scale(L, e1), scale(-L, e2));
  const Eigen::Matrix<W, 4, 4> De =
      m1 * Jh.transpose() * Jh + m2 * Js.transpose() * Js + m2 * Jw.transpose() * Jw;
  Eigen::Matrix<W, 6, 6> A = Eigen::Matrix<W, 6, 6>::Zero();
  A.template topLeftCorner<4, 4>() = De;
  A.template topRightCorner<4, 2>() = -Jf.transpose();
  A.template bottomLeftCorner<2, 4>() = Jf;
  Eigen::Matrix<W, 4, 1> qdm;
  qdm << 0, 0, W(xm[2]), W(xm[3]);
  Eigen::Matrix<W, 6, 1> rhs = Eigen::Matrix<W, 6, 1>::Zero();
  rhs.template head<4>() = De * qdm;
  const Eigen::Matrix<W, 6, 1> sol = A.fullPivLu().solve(rhs);
  return {sol.template head<4>().template cast<double>(),
          sol.template tail<2>().template cast<double>()};
}

// ---------------------------------------------------------------------------------------------
// Test utilities: reproducible random parameters and states, and printing for failure messages.

/// Reproducible sampler (fixed seed per test).
class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : rng_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  /// Random physical parameters: m1 in [0.5, 6], m2 in [0.2, 3], L in [0.3, 1.5], b in [0.1 L, L],
  /// g in [1, 20]; slope 0 unless asked for (then in [-0.3, 0.3]).
  CompassParams params(bool with_slope = false) {
    CompassParams P;
    P.m1 = uniform(0.5, 6.0);
    P.m2 = uniform(0.2, 3.0);
    P.L = uniform(0.3, 1.5);
    P.b = uniform(0.1, 1.0) * P.L;
    P.g = uniform(1.0, 20.0);
    P.slope = with_slope ? uniform(-0.3, 0.3) : 0.0;
    return P;
  }
  /// A random state x = (q1, q2, qd1, qd2) with |q1| <= 1.2, |q2| <= 1.4, |qd| <= 4.
  std::array<double, 4> state() {
    return {uniform(-1.2, 1.2), uniform(-1.4, 1.4), uniform(-4.0, 4.0), uniform(-4.0, 4.0)};
  }

 private:
  std::mt19937_64 rng_;
};

/// "[a, b, ...]" with 17 significant digits.
template <class C>
std::string show(const C& c) {
  std::ostringstream os;
  os << std::setprecision(17) << "[";
  bool first = true;
  for (const auto& v : c) {
    os << (first ? "" : ", ") << v;
    first = false;
  }
  os << "]";
  return os.str();
}
inline std::string show(const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os << std::setprecision(17) << "\n" << m;
  return os.str();
}

/// max_i |a_i - b_i|.
template <class A, class B>
double max_abs_diff(const A& a, const B& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < std::size(a); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}
/// max_i |a_i|.
template <class A>
double max_abs(const A& a) {
  double e = 0.0;
  for (std::size_t i = 0; i < std::size(a); ++i) e = std::max(e, std::abs(a[i]));
  return e;
}

}  // namespace swc::ref
