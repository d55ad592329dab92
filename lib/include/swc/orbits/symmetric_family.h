// swc/orbits/symmetric_family.h — continuation problems (orbits/continuation.h) for the families
// of symmetric periodic orbits of a reversible, conservative hybrid system whose reset is its
// reversor, continued in a section coordinate at fixed energy or in the energy at a fixed
// coordinate.
//
// Structure. sys is a ReversibleSystem and a ConservativeSystem (hybrid/hybrid_system.h) that
// conserves its energy (conserves_energy()), and the reset of guard `guard` is the reversor R.
// The return map is P = F∘R (F: the flow to the next firing), and R∘F∘R = F^-1 (reversibility)
// makes P an involution of the guard surface, (F∘R)^2 = id: every orbit of P has period 1 or 2,
// and at every fixed point DP has only the eigenvalues +-1. The fixed points are the symmetric
// orbits (orbits/symmetric_orbit.h). In a section chart C of three coordinates y (orbits/chart.h;
// a four-dimensional system, e.g. the passive compass on level ground with CompassTouchdownChart,
// y = (q1, p1, p2), hybrid/compass_charts.h) they form a surface (Fig. 3(a) of the paper), so
// DP_C = dP_C/dy has the multipliers {1, 1, -1}: the surface's two directions and the reflection
// normal to it. These are the problem's trivial multipliers: a symmetric orbit is neutral and has
// no period doubling or Neimark–Sacker point (the tests remove them first).
//
// Problem. One chart coordinate c = `component` (the compass: q1*) and the energy
// H(y) = sys.energy(C.to_state(sys, y)) parametrise the surface; a family fixes one of them:
//   FamilyParameter::Component   mu = y_c,  H = `fixed`;
//   FamilyParameter::Energy      mu = H,    y_c = `fixed`.
// The unknowns x are the other two coordinates of y, in order. P_C(y) - y has rank 1 near the
// surface (its range is the -1 direction), so one scalar equation along that range suffices, and
// the energy is the other row:
//   G(x, mu) = ( n(y) . (P_C(y) - y),  H(y) - H_target ),
// n(y) the unit dominant left singular vector of DP_C - I at y. Its sign is continued from the
// previous evaluation (evaluations along a branch and in a corrector are close to each other):
// the problem is stateful (one branch at a time, one thread; copies of it share the state). n is
// smooth where the rank is 1, and its derivative multiplies P_C(y) - y, which vanishes on the
// solution set, so G_x and G_mu are exact there:
//   G_x = ( n^T (DP_C - I) on the columns of x ;  dH/dx ),
//   G_mu = ( n^T (DP_C - I) e_c ;  dH/dy_c )  (Component)   or   ( 0 ; -1 )  (Energy),
// DP_C and dH from one ceres::Jet<double, N> run seeded on y (N = Sys::kDim; exact through the
// integrator, the event time and the chart). DS = DP_C (3 x 3), its eigenvalues the multipliers;
// map_residual = |P_C(y) - y|_2 (G keeps only the component along n, so this is the residual that
// shows a point off the surface); state = y; no reversor (x is R-invariant: R acts on the section
// through the coordinate c and the chart, not on x).
//
// Failures: a failing map ("map_<section status>") or a non-finite value or derivative
// ("non_finite_map") make that evaluation fail, which halves the continuation step. An
// evaluation at a state where the reset of `guard` is not R (|reset(x) - R(x)| > 1e-12 (1 + |x|),
// inf-norm) throws swc::InvalidArgument: the premise of the problem does not hold.
//
//   CompassSystem level(CompassSystemConfig{fig3, ControllerKind::None, ResetKind::Ideal});
//   SymmetricFamilyOptions o;  o.component = 0;  o.parameter = FamilyParameter::Energy;
//   o.fixed = 0.5;                                          // q1* = 0.5, continued in H0
//   ContinuationProblem p = symmetric_family_problem(level, 0, o, CompassTouchdownChart{});
//   ContinuationResult r = continue_branch(p, Eigen::Vector2d(p1, p2), H0, copt);
#pragma once

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/chart.h"
#include "swc/orbits/continuation.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

/// Which of the two family parameters is continued (the other is held at `fixed`).
enum class FamilyParameter {
  Component,  ///< mu = y_component at the energy `fixed`
  Energy,     ///< mu = H at y_component = `fixed`
};

struct SymmetricFamilyOptions {
  int component = 0;  ///< the chart coordinate c of the family, 0 <= c < 3
  FamilyParameter parameter = FamilyParameter::Energy;
  double fixed = 0.0;  ///< the energy (parameter Component) or y_c (parameter Energy); finite
  MapOptions map;      ///< the integrator of the return map

  /// Empty when valid, else what is wrong (names the option, the value and the expectation).
  std::string invalid_reason() const {
    if (component < 0 || component > 2)
      return "component = " + std::to_string(component) +
             " is invalid: expected 0, 1 or 2 (a coordinate of the three-dimensional section "
             "chart)";
    if (!std::isfinite(fixed))
      return "fixed = " + format_double(fixed) + " is invalid: expected a finite value";
    const std::string s = map.invalid_reason();
    if (!s.empty()) return "map." + s;
    return {};
  }
  /// Throws swc::InvalidArgument("SymmetricFamilyOptions: " + invalid_reason()).
  void validate() const {
    const std::string why = invalid_reason();
    if (!why.empty()) throw InvalidArgument("SymmetricFamilyOptions: " + why);
  }
};

/// The problem of the top of this header. param_name is "energy" or "y<c>" (set it to the
/// model's names for output), state_names "y0", "y1", "y2".
/// @throws swc::InvalidArgument for invalid options, a guard that is not a reset guard, or a
///         system that does not conserve its energy (conserves_energy() false).
template <class Sys, class Chart>
requires ReversibleSystem<Sys> && ConservativeSystem<Sys> && ChartOf<Chart, Sys> &&
    (Chart::kDim == 3) &&
    (Sys::kDim == 4) ContinuationProblem
    symmetric_family_problem(const Sys& sys, int guard, const SymmetricFamilyOptions& opt,
                             const Chart& chart) {
  constexpr int M = Chart::kDim;
  constexpr int N = Sys::kDim;
  opt.validate();
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  if (!sys.conserves_energy())
    throw InvalidArgument(
        "symmetric_family_problem: the system does not conserve its energy (conserves_energy() "
        "is false): expected a passive system whose reset is its reversor (the compass: "
        "controller none, reset ideal, level ground)");
  const int c = opt.component;
  std::vector<int> freec;
  for (int j = 0; j < M; ++j)
    if (j != c) freec.push_back(j);

  ContinuationProblem pr;
  pr.n = M - 1;
  // Names appended: GCC 12 misreads "y" + std::string (-Wstringop-overflow).
  pr.param_name = "energy";
  if (opt.parameter == FamilyParameter::Component) {
    pr.param_name = "y";
    pr.param_name += std::to_string(c);
  }
  for (int j = 0; j < M; ++j) {
    std::string name = "y";
    name += std::to_string(j);
    pr.state_names.push_back(std::move(name));
  }
  pr.fixed_point_form = false;
  pr.trivial_multipliers = {1.0, 1.0, -1.0};
  using Vec = Eigen::Matrix<double, M, 1>;
  auto n_ref = std::make_shared<Vec>(Vec::Zero());
  pr.eval = [sys, guard, opt, chart, c, freec, n_ref](const Eigen::VectorXd& x, double mu) {
    ContinuationEval e;
    std::array<double, M> y{};
    y[c] = opt.parameter == FamilyParameter::Component ? mu : opt.fixed;
    for (int a = 0; a < M - 1; ++a) y[freec[a]] = x[a];
    // The premise: the reset of the guard is the reversor here.
    {
      const std::array<double, N> xs = chart.to_state(sys, y);
      const std::array<double, N> rs = sys.reset(guard, 0.0, xs), rv = sys.reverse(xs);
      double d = 0.0, s = 0.0;
      for (int i = 0; i < N; ++i) {
        d = std::max(d, std::abs(rs[i] - rv[i]));
        s = std::max(s, std::abs(xs[i]));
      }
      if (!(d <= 1e-12 * (1.0 + s)))
        throw InvalidArgument(
            "symmetric_family_problem: the reset of guard " + std::to_string(guard) +
            " is not the reversor (|reset - R| = " + format_double(d) + "): expected P = F∘R");
    }
    // One Jet run seeded on y: P_C, DP_C and the energy with its gradient.
    using J = ceres::Jet<double, N>;
    std::array<J, M> yj, py;
    for (int i = 0; i < M; ++i) yj[i] = J(y[i], i);
    const auto r = chart_map(sys, chart, yj, guard, 1, opt.map, &py);
    if (!r.ok()) {
      e.failure = std::string("map_") + to_string(r.status);
      return e;
    }
    const J H = sys.energy(chart.to_state(sys, yj));
    e.DS.resize(M, M);
    Vec res;
    double full2 = 0.0;
    for (int i = 0; i < M; ++i) {
      for (int j = 0; j < M; ++j) e.DS(i, j) = py[i].v[j];
      res[i] = py[i].a - y[i];
      full2 += res[i] * res[i];
    }
    if (!e.DS.allFinite() || !res.allFinite() || !std::isfinite(H.a) || !H.v.allFinite()) {
      e.failure = "non_finite_map";
      return e;
    }
    const Eigen::MatrixXd A = e.DS - Eigen::MatrixXd::Identity(M, M);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU);
    Vec u = svd.matrixU().col(0);
    // The sign continued from the previous evaluation (see the top of this header).
    if (n_ref->squaredNorm() == 0.0) *n_ref = u;
    if (u.dot(*n_ref) < 0.0) u = -u;
    *n_ref = u;
    const Eigen::Matrix<double, 1, M> uA = u.transpose() * A;
    e.G.resize(2);
    e.Gx.resize(2, M - 1);
    e.Gmu.resize(2);
    e.G[0] = u.dot(res);
    for (int a = 0; a < M - 1; ++a) {
      e.Gx(0, a) = uA[freec[a]];
      e.Gx(1, a) = H.v[freec[a]];
    }
    if (opt.parameter == FamilyParameter::Component) {
      e.G[1] = H.a - opt.fixed;
      e.Gmu[0] = uA[c];
      e.Gmu[1] = H.v[c];
    } else {
      e.G[1] = H.a - mu;
      e.Gmu[0] = 0.0;
      e.Gmu[1] = -1.0;
    }
    e.state = Eigen::Map<const Eigen::VectorXd>(y.data(), M);
    e.period = value_of(r.period);
    e.map_residual = std::sqrt(full2);
    return e;
  };
  return pr;
}

}  // namespace swc::orbits
