// swc/orbits/return_map_problem.h — continuation problems (orbits/continuation.h) for periodic
// orbits of any parametrised, differentiable hybrid system, in any of its named parameters.
//
// Problem. sys satisfies ParametrisedSystem and DifferentiableSystem (hybrid/hybrid_system.h),
// mu is its parameter `param`, and P(x; mu) = section_map(sys.with_parameter(param, mu), x,
// guard, k) is the k-fold return map on a reset guard (orbits/section_map.h: x on the guard BEFORE
// its reset, in the system's own state coordinates, N = Sys::kDim). The unknowns are the
// components of x not in `fixed` (n = N - fixed.size()); the others keep the values of `base`:
//   z(x) = base with the free components replaced by x,
//   G(x, mu) = F (P(z(x); mu) - z(x))      (F keeps the rows of the free components),
//   G_x = F (DP - I) F^T,  DP = dP/dz from one ceres::Jet<double, N> run (exact through the
//                          integrator and the event time),
//   G_mu                   exact for a JetParametrisedSystem (hybrid/hybrid_system.h): the same
//                          Jet run, on ceres::Jet<double, N + 1> with the parameter as the last
//                          direction (sys.with_parameter_as), gives DP and dP/dmu at once;
//                          otherwise CENTRAL DIFFERENCES of the double map, step
//                          fd_step max(1, |mu|) (one-sided where one side fails). G_mu enters
//                          only the predictor, the tangent and the corrector's rate, not the
//                          converged points, and the fold and period-doubling tests use G_x and
//                          DP only.
// DS is the full N x N DP at z(x): its eigenvalues are the Floquet multipliers of the orbit,
// including the section's 0 (P maps onto the guard surface), which is always listed as trivial;
// `trivial_multipliers` adds the problem's other structural ones (e.g. 1 for a family of orbits
// whose direction is fixed by `fixed`). With no fixed component the problem is in fixed-point form
// (x = z, G = P - x), so branch switching at a period doubling works (continuation.h).
//
// Why the guard needs no elimination: P(x) lies on the guard for any x, so the row of G normal to
// the guard forces x onto it (for a guard that moves with mu, e.g. qbar, it follows). Fixed
// components drop their rows: at a point where the dropped rows vanish (a conserved quantity, a
// family parameter) G = 0 is equivalent to P(z) = z; map_residual reports the full |P(z) - z|_2 so
// a dropped row that does not vanish shows.
//
// Failures: a parameter value with_parameter rejects (status "invalid_parameter"), a failing map
// ("map_<section status>") or derivative ("parameter_derivative_failed") make that evaluation
// fail, which halves the continuation step.
//
// Chart (orbits/chart.h): with a chart C of M coordinates everything above is in them: base, the
// unknowns, `fixed`, G = F (P_C(z) - z) and DS = dP_C/dz (M x M), P_C = C∘P∘C^-1; the chart runs
// on the system's parameters too (so G_mu includes how the chart moves with mu). A section
// chart (M = N - 1, e.g. the compass's CompassTouchdownChart, hybrid/compass_charts.h) has no
// trivial 0; a square one keeps it.
//
//   ReturnMapProblemOptions o;                              // k = 1, all components free
//   ContinuationProblem p = return_map_problem(wheel, "gamma", 0, wheel.fixed_point(), o);
//   ContinuationResult r = continue_branch(p, x0, wheel.params().gamma, copt);
#pragma once

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/chart.h"
#include "swc/orbits/continuation.h"
#include "swc/orbits/fixed_components.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

struct ReturnMapProblemOptions {
  int k = 1;                                ///< firings of the guard per period, >= 1
  std::vector<int> fixed;                   ///< components held at base (distinct, < N - 1 of them)
  std::vector<double> trivial_multipliers;  ///< structural multipliers besides the section's 0
  double fd_step = 1e-6;  ///< relative central-difference step of G_mu, in (0, 0.1)
  MapOptions map;         ///< the integrator of the return map

  /// Empty when valid, else what is wrong (names the option, the value and the expectation).
  std::string invalid_reason(int dim) const {
    const auto bad = [](const std::string& name, double v, const std::string& expected) {
      return name + " = " + format_double(v) + " is invalid: expected " + expected;
    };
    if (k < 1) return bad("k", k, "k >= 1 firings of the guard");
    if (!(fd_step > 0.0 && fd_step < 0.1)) return bad("fd_step", fd_step, "0 < fd_step < 0.1");
    if (std::string f = fixed_components_reason(fixed, dim, ""); !f.empty()) return f;
    for (std::size_t j = 0; j < trivial_multipliers.size(); ++j)
      if (!std::isfinite(trivial_multipliers[j]))
        return bad("trivial_multipliers[" + std::to_string(j) + "]", trivial_multipliers[j],
                   "a finite value");
    const std::string s = map.invalid_reason();
    if (!s.empty()) return "map." + s;
    return {};
  }
  /// Throws swc::InvalidArgument("ReturnMapProblemOptions: " + invalid_reason(dim)).
  void validate(int dim) const {
    const std::string why = invalid_reason(dim);
    if (!why.empty()) throw InvalidArgument("ReturnMapProblemOptions: " + why);
  }
};

/// The problem of the top of this header.
/// @throws swc::InvalidArgument for invalid options, an unknown parameter name, a guard that is
///         not a reset guard, or a non-finite component of base.
template <class Sys, class Chart = IdentityChart<Sys::kDim>>
requires ParametrisedSystem<Sys> && DifferentiableSystem<Sys> && ChartOf<Chart, Sys>
    ContinuationProblem return_map_problem(const Sys& sys, const std::string& param, int guard,
                                           const std::array<double, Chart::kDim>& base,
                                           const ReturnMapProblemOptions& opt,
                                           const Chart& chart = Chart{}) {
  constexpr int N = Chart::kDim;  // the unknowns' space: the chart's coordinates
  constexpr int NS = Sys::kDim;   // the state's (the Jets' directions)
  opt.validate(N);
  const std::vector<std::string> names = sys.parameter_names();
  if (std::find(names.begin(), names.end(), param) == names.end()) {
    std::string list;
    for (const auto& s : names) list += (list.empty() ? "" : ", ") + s;
    throw InvalidArgument("param = \"" + param + "\" is invalid: expected one of " + list);
  }
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  for (int i = 0; i < N; ++i) require_finite("base[" + std::to_string(i) + "]", base[i]);
  std::vector<int> freec;
  for (int j = 0; j < N; ++j)
    if (std::find(opt.fixed.begin(), opt.fixed.end(), j) == opt.fixed.end()) freec.push_back(j);
  const int n = static_cast<int>(freec.size());

  ContinuationProblem pr;
  pr.n = n;
  pr.param_name = param;
  for (int j = 0; j < N; ++j) {
    std::string name = "x";  // appended: GCC 12 misreads "x" + std::string (-Wstringop-overflow)
    name += std::to_string(j);
    pr.state_names.push_back(std::move(name));
  }
  pr.fixed_point_form = opt.fixed.empty();
  pr.period = opt.k;
  pr.trivial_multipliers = opt.trivial_multipliers;
  if (N == NS) pr.trivial_multipliers.insert(pr.trivial_multipliers.begin(), 0.0);
  pr.eval = [sys, param, guard, base, opt, freec, n, chart](const Eigen::VectorXd& x, double mu) {
    ContinuationEval e;
    std::array<double, N> z = base;
    for (int c = 0; c < n; ++c) z[freec[c]] = x[c];
    // The system at mu, or why not (a value with_parameter rejects).
    const auto at = [&](double m, Sys* out) {
      try {
        *out = sys.with_parameter(param, m);
        return true;
      } catch (const InvalidArgument&) {
        return false;
      }
    };
    Sys s = sys;
    if (!at(mu, &s)) {
      e.failure = "invalid_parameter";
      return e;
    }
    // One Jet run: the state's N directions, and the parameter's when the system takes Jet
    // parameters (then G_mu is exact).
    // (The Jets keep the state's NS directions, of which the chart's N are seeded, so the system
    // runs on the Jet types it is compiled for.)
    constexpr bool kExactMu = JetParametrisedSystem<Sys>;
    using J = std::conditional_t<kExactMu, ParameterJet<Sys>, ceres::Jet<double, NS>>;
    std::array<J, N> zj, y;
    for (int i = 0; i < N; ++i) zj[i] = J(z[i], i);
    const auto r = [&] {
      if constexpr (kExactMu)
        return chart_map(s.with_parameter_as(param, J(mu, NS)), chart, zj, guard, opt.k, opt.map,
                         &y);
      else
        return chart_map(s, chart, zj, guard, opt.k, opt.map, &y);
    }();
    if (!r.ok()) {
      e.failure = std::string("map_") + to_string(r.status);
      return e;
    }
    e.DS.resize(N, N);
    double full2 = 0.0;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) e.DS(i, j) = y[i].v[j];
      full2 += (y[i].a - z[i]) * (y[i].a - z[i]);
    }
    e.map_residual = std::sqrt(full2);
    e.G.resize(n);
    e.Gx.resize(n, n);
    for (int a = 0; a < n; ++a) {
      e.G[a] = y[freec[a]].a - z[freec[a]];
      for (int b = 0; b < n; ++b) e.Gx(a, b) = e.DS(freec[a], freec[b]) - (a == b ? 1.0 : 0.0);
    }
    e.state = Eigen::Map<const Eigen::VectorXd>(z.data(), N);
    e.period = value_of(r.period);
    if constexpr (kExactMu) {
      e.Gmu.resize(n);
      for (int a = 0; a < n; ++a) e.Gmu[a] = y[freec[a]].v[NS];
      if (!e.Gmu.allFinite()) e.failure = "parameter_derivative_failed";
      return e;
    }
    // G_mu by central differences (see the top of this header).
    const double h = opt.fd_step * std::max(1.0, std::abs(mu));
    const auto G_at = [&](double m, Eigen::VectorXd* g) {
      Sys q = sys;
      if (!at(m, &q)) return false;
      std::array<double, N> yd;
      if (!chart_map(q, chart, z, guard, opt.k, opt.map, &yd).ok()) return false;
      g->resize(n);
      for (int a = 0; a < n; ++a) (*g)[a] = yd[freec[a]] - z[freec[a]];
      return g->allFinite();
    };
    Eigen::VectorXd gp, gm;
    const bool okp = G_at(mu + h, &gp), okm = G_at(mu - h, &gm);
    if (okp && okm)
      e.Gmu = (gp - gm) / (2.0 * h);
    else if (okp)
      e.Gmu = (gp - e.G) / h;
    else if (okm)
      e.Gmu = (e.G - gm) / h;
    else
      e.failure = "parameter_derivative_failed";
    return e;
  };
  return pr;
}

}  // namespace swc::orbits
