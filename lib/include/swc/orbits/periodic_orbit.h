// swc/orbits/periodic_orbit.h — periodic orbits of any differentiable hybrid system as fixed
// points of its k-fold return map on a guard, by single shooting with Ceres.
//
// Problem. For a DifferentiableSystem sys (hybrid/hybrid_system.h, N = Sys::kDim) and a reset
// guard `guard`, the return map P = section_map(sys, ., guard, k) (orbits/section_map.h) takes a
// state x on the guard BEFORE its reset, applies the reset, flows to the next firing of the same
// guard, k times, and returns the state just before the k-th reset. Find x* in R^N with
//   r(x*) = P(x*) - x* = 0,
// where the components listed in FixedPointOptions::fixed are held at their given values (a Ceres
// SubsetManifold on one N-vector parameter block) and the others are unknowns. The residual is
// the full N-vector; its Jacobian DP - I comes from a ceres::Jet<double, N> run of section_map
// (exact through the integrator and the event time). Levenberg–Marquardt, dense QR.
//
// Rank. P maps onto the guard surface g = 0, so DP has the multiplier 0 with left eigenvector
// grad g: the guard does not make DP - I singular. A family of orbits (a conserved energy, a
// continuous symmetry, a zero-dynamics manifold on which every state is periodic) gives a
// multiplier 1 for each family direction and makes DP - I singular there: fix one component per
// family direction (`fixed`), as symmetric_fixed_point does for the compass. jacobian_rank is the
// numerical rank of the N x (free) matrix (DP - I) restricted to the free columns at the final
// iterate (SVD; singular values <= rank_tol max(s_max, 1) count as zero).
//
// Summary. status is Converged iff Ceres ended successfully (CONVERGENCE or the residual stop)
// and |P(x) - x|_2 <= residual_tol, recomputed in double after the solve. Otherwise:
//   NoConvergence         the iteration budget ran out;
//   ResidualAboveTol      Ceres stopped at a point that is not a fixed point;
//   MapFailureAtStart     P fails at the initial guess (nothing is solved; map_status says how);
//   MapFailureAtSolution  P fails at the final iterate;
//   SolverFailure         Ceres reported a failure.
// A solve that did not converge still returns its last iterate, its residual and its status.
//
// Chart. With a chart C (orbits/chart.h; M = C::kDim <= N coordinates y) everything above is in
// the chart's coordinates: the unknowns y, `fixed`, the residual P_C(y) - y with
// P_C(y) = C.to_chart(sys, P(C.to_state(sys, y))), x and jacobian (M x M, DP_C). The identity
// chart (the default) is the system's own state. The compass's stride map in canonical
// coordinates is P_C of its touchdown guard with CompassCanonicalChart (hybrid/compass_charts.h).
//
//   FixedPointOptions o;  o.fixed = {0};                // hold x[0], solve for the rest
//   FixedPointSummary<2> s = return_map_fixed_point(wheel, {0.47, 1.2}, 0, o);
//   if (s.converged()) use(s.x, s.period, s.jacobian);  // s.jacobian = DP(x*), N x N
//   auto c = return_map_fixed_point(compass, z0, 0, o, CompassCanonicalChart{});  // c.x = z*
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/chart.h"
#include "swc/orbits/detail/ceres_lm.h"
#include "swc/orbits/fixed_components.h"
#include "swc/orbits/fixed_point_status.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

struct FixedPointOptions {
  int k = 1;                    ///< firings of the guard per period, >= 1
  std::vector<int> fixed;       ///< indices of the components held fixed (0 <= i < N, distinct)
  int max_iterations = 50;      ///< Ceres iterations, >= 1
  double residual_tol = 1e-10;  ///< converged when |P(x) - x|_2 <= this, > 0
  double rank_tol = 1e-8;       ///< relative singular-value threshold of jacobian_rank, in (0, 1)
  MapOptions map;               ///< the integrator of the return map (orbits/map_options.h)

  /// Empty when valid, else what is wrong (names the option, the value and the expectation).
  /// `dim` is the state dimension N the options are used with (checks `fixed`).
  std::string invalid_reason(int dim) const {
    const auto bad = [](const std::string& name, double v, const std::string& expected) {
      return name + " = " + format_double(v) + " is invalid: expected " + expected;
    };
    if (k < 1) return bad("k", k, "k >= 1 firings of the guard");
    if (max_iterations < 1) return bad("max_iterations", max_iterations, "max_iterations >= 1");
    if (!(residual_tol > 0.0 && std::isfinite(residual_tol)))
      return bad("residual_tol", residual_tol, "0 < residual_tol < inf");
    if (!(rank_tol > 0.0 && rank_tol < 1.0)) return bad("rank_tol", rank_tol, "0 < rank_tol < 1");
    if (std::string f = fixed_components_reason(fixed, dim, " (one unknown)"); !f.empty()) return f;
    const std::string s = map.invalid_reason();
    if (!s.empty()) return "map." + s;
    return {};
  }
  /// Throws swc::InvalidArgument("FixedPointOptions: " + invalid_reason(dim)).
  void validate(int dim) const {
    const std::string why = invalid_reason(dim);
    if (!why.empty()) throw InvalidArgument("FixedPointOptions: " + why);
  }
};

template <int N>
struct FixedPointSummary {
  FixedPointStatus status = FixedPointStatus::SolverFailure;
  SectionStatus map_status = SectionStatus::Ok;  ///< of P at the final iterate (or the start)
  std::string termination;    ///< Ceres' termination type ("CONVERGENCE", "NOT_STARTED", ...)
  std::string message;        ///< Ceres' message, or the map's failure
  std::array<double, N> x{};  ///< the final iterate (on the guard, before its reset)
  double residual = std::numeric_limits<double>::infinity();  ///< |P(x) - x|_2 at x
  double period = 0.0;                                        ///< flow time of P from x [s]
  int iterations = 0;      ///< Ceres iterations (successful + unsuccessful)
  int unknowns = 0;        ///< N - fixed.size()
  int jacobian_rank = -1;  ///< rank of (DP - I) on the free columns at x; -1 when unknown
  Eigen::Matrix<double, N, N> jacobian = Eigen::Matrix<double, N, N>::Zero();  ///< DP(x)
  bool converged() const { return status == FixedPointStatus::Converged; }
};

namespace detail {

/// r(y) = P_C(y) - y on any scalar type; false when the map fails (Ceres rejects the step).
template <class Sys, class Chart>
struct ReturnMapResidual {
  const Sys* sys;
  const Chart* chart;
  int guard, k;
  const MapOptions* map;
  const EvaluationGuard* errors;  ///< catches what the map throws (detail/ceres_lm.h)
  template <class T>
  bool operator()(const T* y, T* r) const {
    return (*errors)([&] {
      constexpr int M = Chart::kDim;
      std::array<T, M> yy, out;
      for (int i = 0; i < M; ++i) yy[i] = y[i];
      if (!chart_map(*sys, *chart, yy, guard, k, *map, &out).ok()) return false;
      for (int i = 0; i < M; ++i) r[i] = out[i] - yy[i];
      return true;
    });
  }
};

/// DP_C(y) from one ceres::Jet<double, M> run of the return map (status in the result; `value`,
/// when given, receives P_C(y)).
template <class Sys, class Chart = IdentityChart<Sys::kDim>>
SectionResult<ceres::Jet<double, Chart::kDim>, Sys::kDim> return_map_jet(
    const Sys& sys, const std::array<double, Chart::kDim>& y, int guard, int k,
    const MapOptions& map, Eigen::Matrix<double, Chart::kDim, Chart::kDim>* DP,
    const Chart& chart = Chart{}, std::array<double, Chart::kDim>* value = nullptr) {
  constexpr int M = Chart::kDim;
  using J = ceres::Jet<double, M>;
  std::array<J, M> yj, out;
  for (int i = 0; i < M; ++i) yj[i] = J(y[i], i);
  auto s = chart_map(sys, chart, yj, guard, k, map, &out);
  if (s.ok() && DP != nullptr)
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < M; ++j) (*DP)(i, j) = out[i].v[j];
  if (s.ok() && value != nullptr)
    for (int i = 0; i < M; ++i) (*value)[i] = out[i].a;
  return s;
}

}  // namespace detail

/// Solves P_C(y) = y from x0 (in chart coordinates) over the components not in opt.fixed (see the
/// top of this header; the default chart is the state itself).
/// @throws swc::InvalidArgument for invalid options, a guard that is not a reset guard of sys,
///         or a non-finite component of x0.
template <DifferentiableSystem Sys, class Chart = IdentityChart<Sys::kDim>>
requires ChartOf<Chart, Sys> && HybridSystemOn<Sys, ceres::Jet<double, Chart::kDim>>
    FixedPointSummary<Chart::kDim> return_map_fixed_point(const Sys& sys,
                                                          const std::array<double, Chart::kDim>& x0,
                                                          int guard, const FixedPointOptions& opt,
                                                          const Chart& chart = Chart{}) {
  constexpr int N = Chart::kDim;
  opt.validate(N);
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  for (int i = 0; i < N; ++i) require_finite("x0[" + std::to_string(i) + "]", x0[i]);
  FixedPointSummary<N> out;
  out.unknowns = N - static_cast<int>(opt.fixed.size());
  std::array<double, N> x = x0;
  out.x = x;
  using Section = SectionResult<double, Sys::kDim>;
  const auto residual_at = [&](const std::array<double, N>& at, Section* s) {
    std::array<double, N> out;
    *s = chart_map(sys, chart, at, guard, opt.k, opt.map, &out);
    if (!s->ok()) return std::numeric_limits<double>::infinity();
    double r2 = 0.0;
    for (int i = 0; i < N; ++i) r2 += (out[i] - at[i]) * (out[i] - at[i]);
    return std::sqrt(r2);
  };
  {
    Section s0;
    residual_at(x, &s0);
    if (!s0.ok()) {
      out.status = FixedPointStatus::MapFailureAtStart;
      out.map_status = s0.status;
      out.termination = "NOT_STARTED";
      out.message = s0.message;
      return out;
    }
  }
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  using Residual = detail::ReturnMapResidual<Sys, Chart>;
  const detail::EvaluationGuard errors;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Residual, N, N>(
                               new Residual{&sys, &chart, guard, opt.k, &opt.map, &errors}),
                           nullptr, x.data());
  if (!opt.fixed.empty()) problem.SetManifold(x.data(), new ceres::SubsetManifold(N, opt.fixed));
  ceres::Solver::Options so;
  detail::set_lm_options(opt.max_iterations, so);
  so.linear_solver_type = ceres::DENSE_QR;
  const ceres::Solver::Summary cs =
      detail::solve_to_residual(so, problem, 1e-2 * opt.residual_tol, out, errors);

  out.x = x;
  Section s;
  out.residual = residual_at(x, &s);
  out.map_status = s.status;
  if (!s.ok()) {
    out.status = FixedPointStatus::MapFailureAtSolution;
    out.message = s.message;
    return out;
  }
  out.period = s.period;
  if (detail::return_map_jet(sys, x, guard, opt.k, opt.map, &out.jacobian, chart).ok()) {
    std::vector<int> cols;
    for (int j = 0; j < N; ++j)
      if (std::find(opt.fixed.begin(), opt.fixed.end(), j) == opt.fixed.end()) cols.push_back(j);
    Eigen::MatrixXd A(N, static_cast<int>(cols.size()));
    for (int i = 0; i < N; ++i)
      for (std::size_t c = 0; c < cols.size(); ++c)
        A(i, static_cast<int>(c)) = out.jacobian(i, cols[c]) - (i == cols[c] ? 1.0 : 0.0);
    out.jacobian_rank = detail::numerical_rank(A, opt.rank_tol);
  }
  out.status = detail::solve_status(cs.termination_type, out.residual, opt.residual_tol);
  return out;
}

}  // namespace swc::orbits
