// swc/control/five_link_swc.h — symmetric walking control (SWC) of the five-link robot: the
// output (18), its exact zeroing and the PD law (22), the impulsive projection after a leg
// exchange, the push-off impulse along the trailing leg (eqs. 19-20) and the zero dynamics (the
// analogue of Prop. 3.1). Derivations: docs/speed-control.md. The hybrid system that uses them
// (exchange guards, speed-control states): hybrid/five_link_swc_system.h.
//
// Coordinates and inputs as models/five_link.h: q = (q1..q5), u = (rho1, rho2, tau1, tau2),
// M qdd + h = Q_spring + B u, B u = (tau1, tau2, rho1, rho2, -(tau1 + tau2)).
//
// Output (eq. 18), with q5d the torso command (a controller state) and r_d the swing schedule:
//   y = (q1 + q2, q3 - r0, q4 - r_d(q2), q5 - q5d),   dy/dq = J(q2) (4 x 5),
//   J = [[1, 1, 0, 0, 0], [0, 0, 1, 0, 0], [0, -r_d'(q2), 0, 1, 0], [0, 0, 0, 0, 1]],
//   ydot = J qd - (0, 0, 0, w5d),   w5d = dq5d/dt,
//   ydd  = J qdd + (0, 0, -r_d''(q2) qd2^2, 0) - (0, 0, 0, dw5d/dt).
// Swing-leg schedule, u = q2 / qbar, delta = `retraction` [m]:
//   r_d(q2) = r0 - delta (1 - u^2)^3 for |u| < 1, r0 otherwise  (C2; r_d = r0, r_d' = r_d'' = 0 at
//   |q2| = qbar). On the zero manifold the swing foot is delta cos q1 (1 - (q1/qbar)^2)^3 >= 0
//   above level ground: delta at mid-swing, touching down tangentially at |q1| = qbar.
//
// Unactuated direction sigma = (1, 1, 0, 0, 1): sigma^T B = 0, and sigma^T M qd = p is the
// angular momentum about the stance foot (clockwise, i.e. towards +q, positive). Rotating the
// whole robot about the foot leaves T unchanged, so dp/dt = -sigma^T dV_g/dq = m_tot g x_com (x_com
// the CoM's horizontal offset from the stance foot): inputs and springs never change p.
// The null direction of J is n(q2) = (1, -1, 0, -r_d'(q2), 0).
//
// Exact output zeroing (input-output linearisation, solved without inverting M or the decoupling
// matrix D = J M^-1 B): a qdd with J qdd = b (b = v - (0, 0, -r_d'' qd2^2, 0) + (0, 0, 0, dw5d/dt),
// v = -Kp y - Kd ydot the drift correction) is qdd = z + n zeta, z = (b1, 0, b2, b3, b4); the
// inputs can produce it iff M qdd - f is in range(B) = sigma-perp (f = Q_spring - h), i.e.
//   zeta = (sigma^T f - sigma^T M z) / I,   I = sigma^T M n  (the zero-dynamics inertia),
// and then B u = M qdd - f gives u = (r3, r4, r1, r2), r = M qdd - f. D is invertible iff I != 0.
// The impulsive projection onto ydot = 0 after an exchange is the same construction at velocity
// level: qd+ = z + n zeta with z = (0, 0, 0, 0, w5d), zeta = sigma^T M (qd - z) / I; the actuator
// impulse lambda (B lambda = M (qd+ - qd)) is internal, so p is kept.
//
// PD law (eq. 22), model-free, outputs paired with inputs (tau_i acts on leg i and -tau_i on the
// torso):  tau2 = -kp1 y1 - kd1 ydot1,  rho1 = -kp2 y2 - kd2 ydot2,  rho2 = -kp3 y3 - kd3 ydot3,
//          tau1 = +kp4 y4 + kd4 ydot4   (the torso receives -tau1: a restoring torque).
//
// Zero dynamics (q5d constant): on y = ydot = 0, q = phi(q1) = (q1, -q1, r0, r_d(-q1), q5d),
// qd = n(-q1) qd1, and the robot is the 1-DOF system
//   dq1/dt = p / I(q1),   dp/dt = m_tot g x_com(phi(q1)),   I(q1) = sigma^T M(phi) phi'(q1),
// with the conserved reduced energy (Prop. 3.1's H_c times M_c when I is constant)
//   H_z = 1/2 p^2 + W(q1),   W(q1) = -m_tot g int_0^q1 I(s) x_com(phi(s)) ds   [kg^2 m^4 / s^2],
// i.e. H_z = 1/2 m_z qd1^2 + W with m_z = I^2. (1/2 phi'^T M phi' qd1^2 + V is not conserved:
// the inputs do work on the manifold, B^T n = (0, -r_d', 1, -1) != 0.)
//
// Every function is a template on the scalar T (double, ceres::Jet, swc::Batch<W> where noted),
// branch-free in T.
//
//   const auto cl = five_link_swc::closed_loop(robot, law, q, qd, q5d, w5d, dw5d);  // u, qdd, y
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "swc/core/math.h"
#include "swc/core/scalar.h"
#include "swc/models/five_link.h"
#include "swc/models/five_link_impact.h"

namespace swc {

/// How y is held at zero.
enum class FiveLinkControlLaw { SwcExact, SwcPd };

/// The output loop's gains. Exact: drift correction v = -kp y - kd ydot [1/s^2, 1/s], >= 0.
/// PD: per output channel (y1 -> tau2, y2 -> rho1, y3 -> rho2, y4 -> tau1), > 0; units
/// N m/rad, N/m, N/m, N m/rad (kp) and N m s/rad, N s/m, N s/m, N m s/rad (kd).
struct FiveLinkSwcGains {
  double kp_exact = 400.0;
  double kd_exact = 40.0;
  std::array<double, 4> kp_pd = {100.0, 2.0e4, 4.0e3, 200.0};
  std::array<double, 4> kd_pd = {4.0, 600.0, 80.0, 12.0};
};

/// The output (18) and the swing schedule: what defines the zero manifold.
struct FiveLinkSwcShape {
  double qbar = 0.25;  ///< switching angle [rad], 0 < qbar < pi/2
  double retraction =
      0.04;  ///< delta: swing-leg retraction at mid-swing [m], 0 <= delta < r0 - d_l
};

namespace five_link_swc {

template <class T>
using Vec4 = multibody::Vector<T, 4>;
template <class T>
using Vec5 = five_link::Vec5<T>;

/// r_d(q2), r_d'(q2), r_d''(q2) [m, m/rad, m/rad^2] (see the top).
template <class T>
struct Schedule {
  T r, dr, ddr;
};
template <class T>
Schedule<T> swing_schedule(const FiveLinkSwcShape& s, double r0, const T& q2) {
  const T u = q2 / T(s.qbar);
  const T w = T(1.0) - u * u;  // 1 - u^2
  const T inside_w = select(w > T(0.0), w, T(0.0));
  const T w2 = inside_w * inside_w;
  const T d = T(s.retraction);
  // r = r0 - d w^3; dr/dq2 = 6 d w^2 u / qbar; d2r/dq2^2 = 6 d (w^2 - 4 u^2 w) / qbar^2.
  const T iq = T(1.0 / s.qbar);
  return {T(r0) - d * w2 * inside_w, T(6.0) * d * w2 * u * iq,
          T(6.0) * d * (w2 - T(4.0) * u * u * inside_w) * iq * iq};
}

/// The null direction n(q2) = (1, -1, 0, -r_d'(q2), 0) of J.
template <class T>
Vec5<T> null_direction(const T& dr) {
  return {T(1.0), T(-1.0), T(0.0), -dr, T(0.0)};
}

/// p = sigma^T M qd: the angular momentum about the stance foot (clockwise positive) [kg m^2/s].
template <class T>
T sigma_dot(const Vec5<T>& a) {
  return a[0] + a[1] + a[4];
}
template <class T, class S>
T stance_momentum(const BasicFiveLinkModel<S>& R, const Vec5<T>& q, const Vec5<T>& qd) {
  return sigma_dot(multibody::matvec(five_link::mass_matrix(R, q), qd));
}

/// y and ydot (see the top).
template <class T>
struct Output {
  Vec4<T> y, ydot;
};
template <class T>
Output<T> output(const FiveLinkSwcShape& s, double r0, const Vec5<T>& q, const Vec5<T>& qd,
                 const T& q5d, const T& w5d) {
  const auto sc = swing_schedule(s, r0, q[1]);
  return {{q[0] + q[1], q[2] - T(r0), q[3] - sc.r, q[4] - q5d},
          {qd[0] + qd[1], qd[2], qd[3] - sc.dr * qd[1], qd[4] - w5d}};
}

/// What the closed loop computes at one state.
template <class T>
struct ClosedLoop {
  five_link::Input4<T> u;  ///< (rho1, rho2, tau1, tau2) [N, N, N m, N m]
  Vec5<T> qdd;             ///< accelerations under u
  Output<T> out;           ///< y, ydot
  T inertia;               ///< I = sigma^T M n (exact law's divisor; also computed for PD)
};

/// The closed loop at (q, qd) with the torso command q5d, w5d = dq5d/dt, dw5d = d^2 q5d/dt^2,
/// and an external generalized force Q_ext (e.g. a wall's J_p^T F, models/five_link_wall.h) in
/// the equations of motion M qdd + h = Q_spring + Q_ext + B u. The exact law measures Q_ext (it
/// enters f = Q_spring + Q_ext - h), so y stays zeroed and p obeys dp/dt = m_tot g x_com +
/// sigma^T Q_ext; the PD law does not use it (its inputs are those of y, ydot alone).
template <class T, class S>
ClosedLoop<T> closed_loop(const BasicFiveLinkModel<S>& R, FiveLinkControlLaw law,
                          const FiveLinkSwcShape& shape, const FiveLinkSwcGains& K,
                          const Vec5<T>& q, const Vec5<T>& qd, const T& q5d, const T& w5d,
                          const T& dw5d, const Vec5<T>& q_ext) {
  const double r0 = value_of(R.params.r0);
  const auto M = five_link::mass_matrix(R, q);
  const auto h = five_link::bias_forces(R, q, qd);
  const auto Qs = five_link::spring_forces(R, q, qd);
  Vec5<T> f;
  for (int i = 0; i < 5; ++i) f[i] = Qs[i] + q_ext[i] - h[i];
  const auto sc = swing_schedule(shape, r0, q[1]);
  const Vec5<T> n = null_direction(sc.dr);
  ClosedLoop<T> cl;
  cl.out = output(shape, r0, q, qd, q5d, w5d);
  cl.inertia = sigma_dot(multibody::matvec(M, n));
  if (law == FiveLinkControlLaw::SwcExact) {
    Vec4<T> b;
    for (int i = 0; i < 4; ++i)
      b[i] = T(-K.kp_exact) * cl.out.y[i] - T(K.kd_exact) * cl.out.ydot[i];
    b[2] = b[2] + sc.ddr * qd[1] * qd[1];  // - Jdot qd
    b[3] = b[3] + dw5d;
    const Vec5<T> z{b[0], T(0.0), b[1], b[2], b[3]};
    const T zeta = (sigma_dot(f) - sigma_dot(multibody::matvec(M, z))) / cl.inertia;
    for (int i = 0; i < 5; ++i) cl.qdd[i] = z[i] + n[i] * zeta;
    const auto Mq = multibody::matvec(M, cl.qdd);
    cl.u = {Mq[2] - f[2], Mq[3] - f[3], Mq[0] - f[0], Mq[1] - f[1]};
  } else {
    const auto& y = cl.out.y;
    const auto& yd = cl.out.ydot;
    const auto& kp = K.kp_pd;
    const auto& kd = K.kd_pd;
    cl.u = {T(-kp[1]) * y[1] - T(kd[1]) * yd[1], T(-kp[2]) * y[2] - T(kd[2]) * yd[2],
            T(kp[3]) * y[3] + T(kd[3]) * yd[3], T(-kp[0]) * y[0] - T(kd[0]) * yd[0]};
    const auto Bu = five_link::input_forces(cl.u);
    Vec5<T> rhs;
    for (int i = 0; i < 5; ++i) rhs[i] = f[i] + Bu[i];
    cl.qdd = multibody::solve_spd(M, rhs);
  }
  return cl;
}

/// The closed loop without external forces (Q_ext = 0).
template <class T, class S>
ClosedLoop<T> closed_loop(const BasicFiveLinkModel<S>& R, FiveLinkControlLaw law,
                          const FiveLinkSwcShape& shape, const FiveLinkSwcGains& K,
                          const Vec5<T>& q, const Vec5<T>& qd, const T& q5d, const T& w5d,
                          const T& dw5d) {
  const T z(0.0);
  return closed_loop(R, law, shape, K, q, qd, q5d, w5d, dw5d, Vec5<T>{z, z, z, z, z});
}

/// The stance-foot ground reaction for given accelerations qdd (as five_link::ground_reaction,
/// whose qdd comes from the inputs).
template <class T, class S>
five_link::GroundForce<T> ground_reaction(const BasicFiveLinkModel<S>& R, const Vec5<T>& q,
                                          const Vec5<T>& qd, const Vec5<T>& qdd) {
  const T z(0.0);
  const auto th = R.map.to_joint(q), thd = R.map.to_joint(qd), thdd = R.map.to_joint(qdd);
  const multibody::Vector<T, 7> e{z, z, th[0], th[1], th[2], th[3], th[4]};
  const multibody::Vector<T, 7> ed{z, z, thd[0], thd[1], thd[2], thd[3], thd[4]};
  const multibody::Vector<T, 7> edd{z, z, thdd[0], thdd[1], thdd[2], thdd[3], thdd[4]};
  const auto tau = multibody::inverse_dynamics(R.extended, e, ed, edd);
  return five_link::resolve_on_ground(R, std::array<T, 2>{tau[0], tau[1]});
}

/// The exact controller's impulsive projection onto ydot = 0 (see the top): the rates after it
/// and the actuator impulse lambda = (rho1, rho2, tau1, tau2) [N s, N s, N m s, N m s].
template <class T>
struct Projection {
  Vec5<T> qd;
  five_link::Input4<T> impulse;
};
template <class T, class S>
Projection<T> project_rates(const BasicFiveLinkModel<S>& R, const FiveLinkSwcShape& shape,
                            const Vec5<T>& q, const Vec5<T>& qd, const T& w5d) {
  const auto M = five_link::mass_matrix(R, q);
  const auto sc = swing_schedule(shape, value_of(R.params.r0), q[1]);
  const Vec5<T> n = null_direction(sc.dr);
  const T I = sigma_dot(multibody::matvec(M, n));
  const Vec5<T> z{T(0.0), T(0.0), T(0.0), T(0.0), w5d};
  Vec5<T> d;
  for (int i = 0; i < 5; ++i) d[i] = qd[i] - z[i];
  const T zeta = sigma_dot(multibody::matvec(M, d)) / I;
  Projection<T> p;
  for (int i = 0; i < 5; ++i) p.qd[i] = z[i] + n[i] * zeta;
  Vec5<T> dq;
  for (int i = 0; i < 5; ++i) dq[i] = p.qd[i] - qd[i];
  const auto Md = multibody::matvec(M, dq);
  p.impulse = {Md[2], Md[3], Md[0], Md[1]};
  return p;
}

/// The push-off: an impulse rho_hat along the stance leg with the stance foot pinned,
/// M dqd = B (rho_hat, 0, 0, 0) = rho_hat e3, i.e. dqd = rho_hat M^-1 e3. direction = M^-1 e3.
template <class T, class S>
Vec5<T> push_direction(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  const T z(0.0);
  return multibody::solve_spd(five_link::mass_matrix(R, q), Vec5<T>{z, z, T(1.0), z, z});
}
/// The ground impulse on the pinned stance foot during a push of rates dqd (world x, y, resolved
/// along n, t): the root rows of M_e (0, 0, dqd) [N s].
template <class T, class S>
five_link::GroundForce<T> push_ground_impulse(const BasicFiveLinkModel<S>& R, const Vec5<T>& q,
                                              const Vec5<T>& dqd) {
  const auto Me = five_link::extended_mass_matrix(R, q);
  const T z(0.0);
  const multibody::Vector<T, 7> v{z, z, dqd[0], dqd[1], dqd[2], dqd[3], dqd[4]};
  const auto F = multibody::matvec(Me, v);
  return five_link::resolve_on_ground(R, std::array<T, 2>{F[0], F[1]});
}

// ---- Zero dynamics -------------------------------------------------------------------------

/// The zero manifold's configuration phi(q1) = (q1, -q1, r0, r_d(-q1), q5d) and its tangent
/// phi'(q1) = n(-q1) = (1, -1, 0, -r_d'(-q1), 0) (r_d' taken at q2 = -q1).
template <class T>
Vec5<T> manifold_point(const FiveLinkSwcShape& s, double r0, const T& q1, const T& q5d) {
  return {q1, -q1, T(r0), swing_schedule(s, r0, T(-q1)).r, q5d};
}
template <class T>
Vec5<T> manifold_tangent(const FiveLinkSwcShape& s, double r0, const T& q1) {
  return null_direction(swing_schedule(s, r0, T(-q1)).dr);
}

/// I(q1) = sigma^T M(phi) phi' [kg m^2] and the gravity torque m_tot g x_com(phi) [N m].
template <class T, class S>
T zero_dynamics_inertia(const BasicFiveLinkModel<S>& R, const FiveLinkSwcShape& s, const T& q1,
                        const T& q5d) {
  const double r0 = value_of(R.params.r0);
  const auto M = five_link::mass_matrix(R, manifold_point(s, r0, q1, q5d));
  return sigma_dot(multibody::matvec(M, manifold_tangent(s, r0, q1)));
}
template <class T, class S>
T zero_dynamics_torque(const BasicFiveLinkModel<S>& R, const FiveLinkSwcShape& s, const T& q1,
                       const T& q5d) {
  const double r0 = value_of(R.params.r0);
  const auto c = five_link::center_of_mass(R, manifold_point(s, r0, q1, q5d));
  return param_cast<T>(R.params.total_mass() * R.params.g) * c[0];
}

/// The 20 Gauss-Legendre nodes and weights on [-1, 1] (computed once).
const std::array<std::array<double, 2>, 20>& gauss_legendre_20();

/// W(b) - W(a) = -int_a^b I(s) m_tot g x_com(phi(s)) ds, by 20-point Gauss-Legendre on each of
/// `pieces` equal subintervals (the integrand is smooth on |s| < qbar).
template <class T, class S>
T zero_dynamics_potential_difference(const BasicFiveLinkModel<S>& R, const FiveLinkSwcShape& s,
                                     const T& a, const T& b, const T& q5d, int pieces = 2) {
  const auto& gl = gauss_legendre_20();
  T sum(0.0);
  const T hw = (b - a) / T(2.0 * pieces);
  for (int k = 0; k < pieces; ++k) {
    const T mid = a + hw * T(2.0 * k + 1.0);
    for (const auto& node : gl) {
      const T x = mid + hw * T(node[0]);
      sum = sum +
            T(node[1]) * zero_dynamics_inertia(R, s, x, q5d) * zero_dynamics_torque(R, s, x, q5d);
    }
  }
  return -sum * hw;
}

/// The reduced energy H_z = 1/2 p^2 + W(q1) of a state (q, qd) with torso command q5d, where
/// p = sigma^T M qd (any state; on the manifold p = I(q1) qd1) and W(0) = 0 [kg^2 m^4/s^2].
template <class T, class S>
T reduced_energy(const BasicFiveLinkModel<S>& R, const FiveLinkSwcShape& s, const Vec5<T>& q,
                 const Vec5<T>& qd, const T& q5d) {
  const T p = stance_momentum(R, q, qd);
  return T(0.5) * p * p + zero_dynamics_potential_difference(R, s, T(0.0), q[0], q5d);
}

}  // namespace five_link_swc
}  // namespace swc
