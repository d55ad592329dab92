// swc/models/five_link_rigid_legs.h — the five-link robot (models/five_link.h) with both leg
// lengths locked at the natural length r0: the prismatic joints of its tree fixed, q3 = q4 = r0,
// qd3 = qd4 = 0 (the legs "held stiff"; derivation: docs/five-link-orbits.md §1).
//
// Coordinates y = (q1, q2, q5, qd1, qd2, qd5) (6): the stance- and swing-leg angles and the
// torso angle of the five-link robot, same conventions (angles from the upward vertical, positive
// towards +x). embed(y) is the five-link state (q1, q2, r0, r0, q5, qd1, qd2, 0, 0, qd5).
//
// Dynamics of the constrained system. Locking q3 and q4 by ideal (workless) constraints, the
// Lagrange multipliers are the two leg forces and drop out of the rows of the unlocked
// coordinates I = (1, 2, 5): with M and h of the five-link robot at q = (q1, q2, r0, r0, q5),
// qd = (qd1, qd2, 0, 0, qd5),
//   M_II(q) (qdd1, qdd2, qdd5) = -h_I(q, qd) + (tau1, tau2, -(tau1 + tau2)),
// M_II the 3 x 3 principal block (symmetric positive definite as M is), h_I the bias forces on
// I. The springs do not enter: Q_spring vanishes on I. The forces the legs carry are
//   lambda_j = M_jI qdd_I + h_j - Q_spring_j   (j = 3, 4; [N], positive pushes the leg longer),
// what a controller holding the legs must supply (rho_j = lambda_j; models/five_link.h's inputs).
// Energy: E = five_link::energy(embed(y)) (the spring terms vanish at r0), conserved for u = 0.
//
// Heel strike: the five-link KKT impact (models/five_link_impact.h) at embed(y-), which locks the
// legs by its own constraints (qd3+ = qd4+ = 0), so it is the impact of the rigid-legged robot;
// then the legs are relabelled. reset(y-) = project(five_link::impact_reset(embed(y-))).
//
// Templates on the state scalar T (double, ceres::Jet, swc::Batch<W>), branch-free in T.
//
//   const FiveLinkModel robot(P);
//   auto dy = five_link::rigid_leg_flow(robot, y, {0.0, 0.0});
#pragma once

#include <array>

#include "swc/models/five_link.h"
#include "swc/models/five_link_impact.h"

namespace swc::five_link {

inline constexpr int kRigidDof = 3;        ///< q1, q2, q5
inline constexpr int kRigidStateDim = 6;   ///< (q1, q2, q5, qd1, qd2, qd5)
/// The unlocked coordinates I: indices of q1, q2, q5 in q.
inline constexpr int kRigidIndex[3] = {0, 1, 4};

template <class T>
using State6 = std::array<T, 6>;
template <class T>
using Vec3r = multibody::Vector<T, 3>;

/// The five-link state (q1, q2, r0, r0, q5, qd1, qd2, 0, 0, qd5) of a rigid-leg state y.
template <class T, class S>
State10<T> embed_rigid_legs(const BasicFiveLinkModel<S>& R, const State6<T>& y) {
  const T r0 = param_cast<T>(R.params.r0), z(0.0);
  return {y[0], y[1], r0, r0, y[2], y[3], y[4], z, z, y[5]};
}

/// (q1, q2, q5, qd1, qd2, qd5) of a five-link state (the leg coordinates dropped).
template <class T>
State6<T> project_rigid_legs(const State10<T>& x) {
  return {x[0], x[1], x[4], x[5], x[6], x[9]};
}

/// (qdd1, qdd2, qdd5) of the locked-leg robot under hip torques tau = (tau1, tau2) [N m].
template <class T, class S>
Vec3r<T> rigid_leg_accelerations(const BasicFiveLinkModel<S>& R, const State6<T>& y,
                                 const std::array<T, 2>& tau) {
  const State10<T> x = embed_rigid_legs(R, y);
  const auto q = positions(x), qd = rates(x);
  const auto M = mass_matrix(R, q);
  const auto h = bias_forces(R, q, qd);
  const Vec3r<T> Bu{tau[0], tau[1], -(tau[0] + tau[1])};
  multibody::Matrix<T, 3, 3> Mr;
  Vec3r<T> rhs;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) Mr[a][b] = M[kRigidIndex[a]][kRigidIndex[b]];
    rhs[a] = Bu[a] - h[kRigidIndex[a]];
  }
  return multibody::solve_spd(Mr, rhs);
}

/// dy/dt = (qd1, qd2, qd5, qdd1, qdd2, qdd5) (6).
template <class T, class S>
State6<T> rigid_leg_flow(const BasicFiveLinkModel<S>& R, const State6<T>& y,
                         const std::array<T, 2>& tau) {
  const auto a = rigid_leg_accelerations(R, y, tau);
  return {y[3], y[4], y[5], a[0], a[1], a[2]};
}

/// The leg forces (lambda3, lambda4) [N] that hold q3 = q4 = r0 (see the top): what the
/// prismatic joints transmit, positive pushing the leg longer.
template <class T, class S>
std::array<T, 2> rigid_leg_holding_forces(const BasicFiveLinkModel<S>& R, const State6<T>& y,
                                          const std::array<T, 2>& tau) {
  const State10<T> x = embed_rigid_legs(R, y);
  const auto q = positions(x), qd = rates(x);
  const auto M = mass_matrix(R, q);
  const auto h = bias_forces(R, q, qd);
  const auto Qs = spring_forces(R, q, qd);
  const auto a = rigid_leg_accelerations(R, y, tau);
  std::array<T, 2> lam;
  for (int j = 0; j < 2; ++j) {
    const int r = 2 + j;
    T s = h[r] - Qs[r];
    for (int b = 0; b < 3; ++b) s = s + M[r][kRigidIndex[b]] * a[b];
    lam[j] = s;
  }
  return lam;
}

/// E = T + V_g [J] of the locked-leg robot (the five-link energy at embed(y)).
template <class T, class S>
T rigid_leg_energy(const BasicFiveLinkModel<S>& R, const State6<T>& y) {
  return energy(R, embed_rigid_legs(R, y));
}

/// The heel strike of the locked-leg robot: the five-link KKT impact at embed(y-) (the legs
/// locked by it), relabelled, projected.
template <class T, class S>
State6<T> rigid_leg_impact_reset(const BasicFiveLinkModel<S>& R, const State6<T>& ym) {
  return project_rigid_legs(impact_reset(R, embed_rigid_legs(R, ym)));
}

}  // namespace swc::five_link
