// swc/orbits/parametrised_map.h — how a model or family parameter enters the compass stride map:
// continuation problems (orbits/continuation.h) for fixed points of S = (F∘pre)^k
// (orbits/stride_map.h).
//
// 1. Model parameter (compass_fixed_point_problem). mu is one of m1, m2, L, b, g, slope. The
//    section is the touchdown guard q1 + q2 = 2 slope, so its independent coordinates are
//      x = (q1, p1, p2),   z(x) = (q1, 2 slope - q1, p1, p2)   (canonical, orbits/stride_map.h),
//    and G(x, mu) = P S(z(x); mu) - x with P dropping q2 (S lands on the guard, so its q2 is
//    2 slope - its q1). G_x = P DS_z E - I with E = dz/dx and DS_z from a
//    ceres::Jet<double, 5> run of the stride map (exact through the event time); DS = P DS_z E is
//    the section Jacobian, its eigenvalues the nontrivial Floquet multipliers. G_mu comes from the
//    same run: the model runs on Jets (BasicCompassParams<Jet>) with mu as the fifth direction
//    (for the slope also through z(x)), so every derivative is exact. (fd_step is no longer
//    used by this problem; it is kept in the options for compatibility.)
//    Use with StrideReset::Impact (F∘R1: the physical passive walker, isolated fixed points).
//    With the mirror R on level ground the fixed points are not isolated (see 2.).
//
// 2. Symmetric families of F∘R on level ground (symmetric_family_problem). Because R∘F∘R = F^-1
//    (reversibility, eq. 4), (F∘R)^2 = id: F∘R is an involution of the section, every orbit has
//    period 1 or 2, and at every fixed point D(F∘R) has the multipliers {1, 1, -1} (a 2-D fixed
//    surface, Fig. 3(a), and the reflection normal to it). These three are the problem's trivial
//    multipliers. The family is continued in
//      AlongQ1:     mu = q1* at fixed H0 = `fixed`,    x = (p1, p2), z = (mu, -mu, p1, p2)
//      AlongEnergy: mu = H0  at fixed q1* = `fixed`,   x = (p1, p2), z = (q1*, -q1*, p1, p2)
//    with G = (n(z) . (P S(z) - P z),  H0(z) - H) (H = fixed or mu). S(z) - z has rank 1 near
//    the surface, so one scalar equation along its range suffices: n(z) is the unit dominant
//    left singular vector of P DS_z E - I at z (its sign continued from the previous evaluation:
//    the problem is stateful, one branch at a time, not thread-safe), smooth where the rank is 1;
//    its derivative multiplies S(z) - z and so vanishes on the solution set. All of G_x and G_mu
//    come from the Jet run (exact). The residual reported is the full |S(z) - z|_2. The reversor is
//    none (x = p is R-invariant; R acts on the section as q -> -q).
//
//   CompassMapOptions o;  o.reset = StrideReset::Impact;
//   ContinuationProblem pr = compass_fixed_point_problem(P, CompassParam::Slope, o);
//   auto r = continue_branch(pr, x0, P.slope, copt);
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "swc/models/compass.h"
#include "swc/orbits/continuation.h"
#include "swc/orbits/stride_map.h"

namespace swc::orbits {

enum class CompassParam { M1, M2, L, B, G, Slope };
/// "m1", "m2", "L", "b", "g", "slope".
const char* to_string(CompassParam p);
/// Parses a name of to_string; nullopt if unknown.
std::optional<CompassParam> parse_compass_param(const std::string& name);
double get_param(const CompassParams& P, CompassParam p);
void set_param(CompassParams& P, CompassParam p, double v);

struct CompassMapOptions {
  StrideReset reset = StrideReset::Impact;  ///< pre of S = (F∘pre)^k
  int strides = 1;                          ///< k >= 1
  StrideOptions stride;                     ///< the integrator of the stride map
  double fd_step = 1e-6;                    ///< unused (G_mu is exact); validated, > 0
  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument
};

/// Section coordinates x = (q1, p1, p2) of a canonical touchdown state z.
Eigen::VectorXd section_of(const State4<double>& z);
/// z(x) = (q1, 2 slope - q1, p1, p2).
State4<double> state_of(const CompassParams& P, const Eigen::VectorXd& x);

/// Problem 1 above. The model P gives every parameter except mu. Model values out of range at
/// some mu make that evaluation fail (status "invalid_model"), which halves the step.
ContinuationProblem compass_fixed_point_problem(const CompassParams& P, CompassParam param,
                                                const CompassMapOptions& opt);

enum class SymmetricFamily { AlongQ1, AlongEnergy };

/// Problem 2 above; P must be on level ground (throws swc::InvalidArgument otherwise).
ContinuationProblem symmetric_family_problem(const CompassParams& P, SymmetricFamily family,
                                             double fixed, const StrideOptions& stride);

/// H0 of the canonical state z (eq. 6).
double energy_of(const CompassParams& P, const State4<double>& z);

}  // namespace swc::orbits
