// swc/models/five_link_impact.h — the heel strike of the five-link robot (docs/five-link-model.md
// §5).
//
// Rigid, plastic impact on the extended coordinates q_e = (x_f, y_f, q1..q5) (the stance foot free
// at (x_f, y_f), FiveLinkModel::extended): the striking swing foot stops, the leg joints are locked
// by the impulse (swc's assumption, qd3+ = qd4+ = 0; the paper keeps the leg length constant
// during the supporting phase, Sec. IV), the hips are free, the old stance foot carries no
// impulse. Before the impact the stance foot is at rest, qde- = (0, 0, qd-). With
// the 7 x 7 mass matrix M_e and the 4 x 7 constraint Jacobian J_c (rows: the swing foot's world
// velocity x, y; qd3; qd4):
//   M_e (qde+ - qde-) = J_c^T Lambda,   J_c qde+ = 0,
// solved through the Schur complement (solve_spd twice):
//   X = M_e^-1 J_c^T (7 x 4),  S = J_c X (4 x 4, SPD),  Lambda = -S^-1 J_c qde-,  qde+ = qde- + X
//   Lambda.
// Lambda = (foot impulse world x, y [N s]; locking impulses on q3, q4 [N s], positive lengthens).
// Kinetic energy cannot rise: T- - T+ = 1/2 (qde- - qde+)^T M_e (qde- - qde+) >= 0. Angular
// momentum about the striking foot is conserved (the only external impulse acts there).
//
// Admissibility (reported, not enforced): the foot impulse is in the friction cone, Lambda_n > 0
// and |Lambda_t| <= mu Lambda_n; the old stance foot leaves the ground, (xd_f+, yd_f+) . n > 0.
//
// Relabelling (new stance leg = old swing leg; the positions do not jump):
//   (q1, q2, q3, q4, q5, qd1+, ..., qd5+) -> (q2, q1, q4, q3, q5, qd2+, qd1+, qd4+, qd3+, qd5+).
//
//   const auto imp = five_link::impact(robot, x_minus);   // imp.x_plus: relabelled state
//   bool ok = five_link::admissible(imp);
#pragma once

#include <array>

#include "swc/models/five_link.h"

namespace swc::five_link {

template <class T>
struct FiveLinkImpact {
  Vec5<T> qd_plus;  ///< post-impact rates, before relabelling (qd3+ = qd4+ = 0)
  std::array<T, 2> trailing_foot_velocity;  ///< old stance foot, world (x, y), after [m/s]
  GroundForce<T> foot_impulse;    ///< ground impulse on the striking foot along (n, t) [N s]
  std::array<T, 2> lock_impulse;  ///< generalised impulses locking q3, q4 [N s]
  T trailing_foot_vn;             ///< old stance foot's normal velocity after [m/s]; > 0 lifts
  T kinetic_energy_loss;          ///< T- - T+ >= 0 [J]
  State10<T> x_plus;              ///< the relabelled post-impact state
};

/// Relabels the legs of a post-impact state (q, qd+) (see the top).
template <class T>
State10<T> relabel(const Vec5<T>& q, const Vec5<T>& qd) {
  return {q[1], q[0], q[3], q[2], q[4], qd[1], qd[0], qd[3], qd[2], qd[4]};
}

/// M_e(q) (7 x 7) in the extended coordinates (x_f, y_f, q1..q5).
template <class T, class S>
multibody::Matrix<T, 7, 7> extended_mass_matrix(const BasicFiveLinkModel<S>& R, const Vec5<T>& q) {
  const T z(0.0);
  const auto th = R.map.to_joint(q);
  const multibody::Vector<T, 7> e{z, z, th[0], th[1], th[2], th[3], th[4]};
  return R.ext_map.pull_back(multibody::mass_matrix(R.extended, e));
}

/// J_c(q) (4 x 7): the swing foot's world velocity (x, y) and the rates qd3, qd4, on qde.
template <class T, class S>
multibody::Matrix<T, 4, 7> impact_constraint_jacobian(const BasicFiveLinkModel<S>& R,
                                                      const Vec5<T>& q) {
  const T z(0.0), one(1.0);
  const auto th = R.map.to_joint(q);
  const multibody::Vector<T, 7> e{z, z, th[0], th[1], th[2], th[3], th[4]};
  const auto Jth =
      multibody::point_jacobian(R.extended, e, 2 + kSwingShank, multibody::zero_vec3<T>());
  multibody::Matrix<T, 4, 7> Jc = multibody::zero_matrix<T, 4, 7>();
  Jc[0] = R.ext_map.pull_back(Jth[0]);  // rows of J_theta A_e
  Jc[1] = R.ext_map.pull_back(Jth[1]);
  Jc[2][4] = one;  // qd3 in qde = (xd_f, yd_f, qd1, qd2, qd3, qd4, qd5)
  Jc[3][5] = one;  // qd4
  return Jc;
}

/// The heel strike at the pre-impact state x- (stance foot at rest). See the top.
template <class T, class S>
FiveLinkImpact<T> impact(const BasicFiveLinkModel<S>& R, const State10<T>& xm) {
  const Vec5<T> q = positions(xm), qdm = rates(xm);
  const T z(0.0);
  const auto Me = extended_mass_matrix(R, q);
  const auto Jc = impact_constraint_jacobian(R, q);
  const multibody::Vector<T, 7> vm{z, z, qdm[0], qdm[1], qdm[2], qdm[3], qdm[4]};
  const auto X = multibody::solve_spd(Me, multibody::transpose(Jc));  // 7 x 4
  const auto Sc = multibody::matmul(Jc, X);                           // 4 x 4
  const auto Jv = multibody::matvec(Jc, vm);
  multibody::Vector<T, 4> minus_Jv;
  for (int i = 0; i < 4; ++i) minus_Jv[i] = -Jv[i];
  const auto lam = multibody::solve_spd(Sc, minus_Jv);
  const auto dv = multibody::matvec(X, lam);
  multibody::Vector<T, 7> vp;
  for (int i = 0; i < 7; ++i) vp[i] = vm[i] + dv[i];
  // T- - T+ = 1/2 dv^T M_e dv (the identity of the top), exact in sign.
  const T loss = T(0.5) * multibody::dot(dv, multibody::matvec(Me, dv));

  FiveLinkImpact<T> r;
  r.qd_plus = {vp[2], vp[3], vp[4], vp[5], vp[6]};
  r.trailing_foot_velocity = {vp[0], vp[1]};
  r.foot_impulse = resolve_on_ground(R, std::array<T, 2>{lam[0], lam[1]});
  r.lock_impulse = {lam[2], lam[3]};
  r.trailing_foot_vn = height_above_ground(R, r.trailing_foot_velocity);
  r.kinetic_energy_loss = loss;
  r.x_plus = relabel(q, r.qd_plus);
  return r;
}

/// The reset of the heel-strike guard: the relabelled post-impact state.
template <class T, class S>
State10<T> impact_reset(const BasicFiveLinkModel<S>& R, const State10<T>& xm) {
  return impact(R, xm).x_plus;
}

/// Whether a (double) impact is physically consistent: the foot impulse in the friction cone and
/// the old stance foot lifting off.
inline bool admissible(const FiveLinkImpact<double>& imp) {
  return in_friction_cone(imp.foot_impulse) && imp.trailing_foot_vn > 0.0;
}

}  // namespace swc::five_link
