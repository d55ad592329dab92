// swc/models/compass_impact.h — the resets of the compass biped: the ideal mirror R (eq. 9) and
// the physical heel-strike impact R1 (eq. 16).
//
// Both act on the velocity form x = (q1, q2, qd1, qd2) and relabel the legs: after the jump, q1 is
// the new stance leg (the old swing leg).
//
// Mirror R, eq. (9), generalised to a slope: (q, p) -> (2 slope - q, p). On the touchdown guard
// q1 + q2 = 2 slope the configuration part is the leg relabelling (q1, q2) -> (q2, q1). Since
// M(2 slope - q) = M(q), p unchanged means qd unchanged. On level ground R is an anti-symplectic
// involution preserving H0, hence a reversing symmetry of the flow (eq. 4).
//
// Impact R1: plastic, no slip at the new contact C (the swing foot), no impulse at the old stance
// foot (which must lift off), no impulsive hip torque. Two angular momenta are conserved
// (docs/derivation.md, section "Impact"):
//   (i)  of the trailing leg about the hip:          p2+ = -m2 b (L-b) qd1-
//   (ii) of the whole robot about C:                 p1+ + p2+ = A-,
//        A- = [m1 L^2 c + m2 (L-b)(2 L c - b)] qd1- - m2 b (L-b) qd2-,   c = cos(q1- - q2-),
// with p+ = M(q+) qd+ and q+ = (q2-, q1-). The result agrees with Goswami et al.'s Q+ qd+ = Q- qd-.
// On the SWC manifold (qd2 = -qd1) (ii) reduces to p_c+ = cos(q1- - q2-) p_c-.
#pragma once

#include <array>
#include <cmath>

#include "swc/models/compass.h"

namespace swc::compass {

/// The mirror R of eq. (9), generalised to a slope: (q, p) -> (2 slope - q, p).
template <class T, class S>
State4<T> mirror_reset(const BasicCompassParams<S>& P, const State4<T>& x) {
  const T s2 = param_cast<T>(2.0 * P.slope);
  return {s2 - x[0], s2 - x[1], x[2], x[3]};
}

/// The post-impact canonical momenta p+ = (p1+, p2+) of R1, from (i) and (ii) above.
template <class T, class S>
std::array<T, 2> impact_momenta(const BasicCompassParams<S>& P, const State4<T>& xm) {
  const S a = P.L - P.b;
  const T c = math::cos(xm[0] - xm[1]);
  const T p2 = param_cast<T>(-P.m2 * P.b * a) * xm[2];
  const T A = (param_cast<T>(P.m1 * P.L * P.L) * c +
               param_cast<T>(P.m2 * a) * (param_cast<T>(2.0 * P.L) * c - param_cast<T>(P.b))) *
                  xm[2] -
              param_cast<T>(P.m2 * P.b * a) * xm[3];
  return {A - p2, p2};
}

/// The heel-strike impact R1 (eq. 16) in velocity form, legs relabelled.
template <class T, class S>
State4<T> impact_reset(const BasicCompassParams<S>& P, const State4<T>& xm) {
  const auto pp = impact_momenta(P, xm);
  const T q1p = xm[1], q2p = xm[0];
  const auto v = mass_matrix(P, q1p, q2p).solve(pp[0], pp[1]);
  return {q1p, q2p, v[0], v[1]};
}

/// What the impact does at the contacts, for checking its assumptions.
template <class T>
struct ImpactReport {
  T impulse_normal;    ///< ground impulse at the new contact along the ground normal [N s]; > 0
                       ///< required
  T impulse_tangent;   ///< along the ground, +x-downhill direction [N s]
  T trailing_foot_vn;  ///< normal velocity of the old stance foot after impact [m/s]; > 0: it lifts
                       ///< off
  /// Energy dissipated by the impact, T- - T+ >= 0 [J]: the positions do not jump, so this is the
  /// kinetic-energy jump. (H0- - H0+ is not: U is measured from the stance foot, which changes; on
  /// a slope the new one lies lower by the height of the swing foot.)
  T energy_loss;
};

/// Impulse and lift-off check of R1 at pre-impact state xm. The impulse is the jump of the total
/// linear momentum (gravity is finite and the old stance foot carries none by assumption).
template <class T, class S>
ImpactReport<T> impact_report(const BasicCompassParams<S>& P, const State4<T>& xm) {
  const State4<T> xp = impact_reset(P, xm);
  auto ed = [](const T& q) {
    return std::array<T, 2>{math::cos(q), -math::sin(q)};
  };  // d/dq (sin q, cos q)
  const auto e1m = ed(xm[0]), e2m = ed(xm[1]), e1p = ed(xp[0]), e2p = ed(xp[1]);
  const T L = param_cast<T>(P.L), b = param_cast<T>(P.b), a = param_cast<T>(P.L - P.b);
  std::array<T, 2> lam{};
  std::array<T, 2> foot{};
  for (int k = 0; k < 2; ++k) {
    const T vh_m = L * e1m[k] * xm[2];
    const T vs_m = a * e1m[k] * xm[2];                       // old stance-leg mass, before
    const T vw_m = L * e1m[k] * xm[2] - b * e2m[k] * xm[3];  // old swing-leg mass, before
    const T vh_p = L * e1p[k] * xp[2];
    const T vs_p = L * e1p[k] * xp[2] - b * e2p[k] * xp[3];  // old stance-leg mass, after
    const T vw_p = a * e1p[k] * xp[2];                       // old swing-leg mass, after
    lam[k] = param_cast<T>(P.m1) * (vh_p - vh_m) + param_cast<T>(P.m2) * (vs_p - vs_m) +
             param_cast<T>(P.m2) * (vw_p - vw_m);
    foot[k] = L * e1p[k] * xp[2] - L * e2p[k] * xp[3];
  }
  using std::cos;
  using std::sin;
  const T sg = param_cast<T>(sin(P.slope)), cg = param_cast<T>(cos(P.slope));
  return {lam[0] * sg + lam[1] * cg, lam[0] * cg - lam[1] * sg, foot[0] * sg + foot[1] * cg,
          kinetic_energy(P, xm) - kinetic_energy(P, xp)};
}

}  // namespace swc::compass
