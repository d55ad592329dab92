// swc/orbits/periodic_orbit_multiple.h — period-k orbits of any differentiable hybrid system by
// multiple shooting of its return map, solved with Ceres' sparse Levenberg–Marquardt.
//
// Problem. P = section_map(sys, ., guard, 1) is the one-firing return map on a reset guard
// (orbits/section_map.h; states on the guard BEFORE its reset, N = Sys::kDim). Find k points
// x_0 .. x_{k-1} with
//   r_i = P(x_i) - x_{(i+1) mod k} = 0,   i = 0 .. k-1,   1 <= k <= 64.
// Each r_i is one Ceres residual block (N residuals) on the parameter blocks x_i and x_{i+1 mod k},
// with the Jacobian [DP(x_i), -I]; DP comes from one ceres::Jet<double, N> run of section_map
// (exact through the integrator and the event time), so the system only needs Jets of its own
// size (DifferentiableSystem). For k = 1 the one block is r_0 = P(x_0) - x_0, the residual of
// return_map_fixed_point (orbits/periodic_orbit.h). The Jacobian is block-cyclic-bidiagonal;
// SPARSE_NORMAL_CHOLESKY on SuiteSparse when Ceres has it, DENSE_QR otherwise (`linear_solver`
// says which).
//
// FixedPointOptions: k is the number of segments; `fixed` holds components of x_0 only (the
// phase and family coordinates, see periodic_orbit.h); the other points are free. Summary as in
// periodic_orbit.h (FixedPointStatus), with residual = max_i |r_i|_2 recomputed in double, the
// k points, their flow times and the per-segment Jacobians A_i = DP(x_i), whose cyclic product
// A_{k-1} ... A_0 is the monodromy of the return map at x_0 (multipliers: orbits/periodic_schur.h).
// jacobian_rank is the numerical rank of the assembled kN x unknowns Jacobian at the final
// iterate (SVD, rank_tol relative to max(s_max, 1)).
//
// Chart (orbits/chart.h): with a chart C every point, `fixed`, residual and Jacobian are in its
// coordinates y (M = C::kDim), r_i = P_C(y_i) - y_{i+1 mod k}, as in periodic_orbit.h.
//
//   FixedPointOptions o;  o.k = 2;
//   MultipleShootingResult<2> s = return_map_orbit(wheel, {x0, x1}, 0, o);
//   if (s.converged()) use(s.x, s.periods, s.jacobians);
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
#include "swc/orbits/detail/ceres_lm.h"
#include "swc/orbits/fixed_point_status.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

/// The largest number of segments accepted (the cost is linear in k).
inline constexpr int kMaxReturnMapSegments = 64;

template <int N>
struct MultipleShootingResult {
  FixedPointStatus status = FixedPointStatus::SolverFailure;
  SectionStatus map_status = SectionStatus::Ok;  ///< of the first failing segment (or Ok)
  std::string termination;                       ///< Ceres' termination type
  std::string message;                           ///< Ceres' message, or the map's failure
  std::string linear_solver;                     ///< "SPARSE_NORMAL_CHOLESKY" or "DENSE_QR"
  std::vector<std::array<double, N>> x;          ///< x_0 .. x_{k-1} (final iterate)
  std::vector<double> periods;                   ///< flow time of segment i [s]
  std::vector<double> residuals;                 ///< |r_i|_2 (inf where segment i fails)
  double residual = std::numeric_limits<double>::infinity();  ///< max_i |r_i|_2
  double period = 0.0;                                        ///< sum of periods [s]
  int iterations = 0;
  int unknowns = 0;
  int jacobian_rank = -1;
  std::vector<Eigen::Matrix<double, N, N>> jacobians;  ///< A_i = DP(x_i); empty on failure
  bool converged() const { return status == FixedPointStatus::Converged; }
};

namespace detail {

/// r = P_C(y_i) - y_j (two blocks) or P_C(y_0) - y_0 (one block, k = 1); Jacobians from one Jet
/// run.
template <class Sys, class Chart>
class SegmentCost : public ceres::CostFunction {
 public:
  static constexpr int N = Chart::kDim;
  SegmentCost(const Sys* sys, const Chart* chart, int guard, const MapOptions* map, bool closed,
              const EvaluationGuard* errors)
      : sys_(sys), chart_(chart), guard_(guard), map_(map), closed_(closed), errors_(errors) {
    set_num_residuals(N);
    mutable_parameter_block_sizes()->push_back(N);
    if (!closed_) mutable_parameter_block_sizes()->push_back(N);
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    return (*errors_)([&] { return evaluate(p, r, jac); });
  }

 private:
  /// Evaluate's work; exceptions are caught by errors_ (detail/ceres_lm.h).
  bool evaluate(double const* const* p, double* r, double** jac) const {
    std::array<double, N> xi;
    for (int n = 0; n < N; ++n) xi[n] = p[0][n];
    const double* xj = closed_ ? p[0] : p[1];
    if (jac == nullptr) {
      std::array<double, N> out;
      if (!chart_map(*sys_, *chart_, xi, guard_, 1, *map_, &out).ok()) return false;
      for (int n = 0; n < N; ++n) r[n] = out[n] - xj[n];
      return true;
    }
    Eigen::Matrix<double, N, N> DP;
    std::array<double, N> value;
    if (!return_map_jet(*sys_, xi, guard_, 1, *map_, &DP, *chart_, &value).ok()) return false;
    for (int n = 0; n < N; ++n) r[n] = value[n] - xj[n];
    // Ceres wants row-major residual x parameter blocks.
    if (jac[0] != nullptr)
      for (int a = 0; a < N; ++a)
        for (int b = 0; b < N; ++b) jac[0][a * N + b] = DP(a, b) - (closed_ && a == b ? 1.0 : 0.0);
    if (!closed_ && jac[1] != nullptr)
      for (int a = 0; a < N; ++a)
        for (int b = 0; b < N; ++b) jac[1][a * N + b] = a == b ? -1.0 : 0.0;
    return true;
  }

  const Sys* sys_;
  const Chart* chart_;
  int guard_;
  const MapOptions* map_;
  bool closed_;
  const EvaluationGuard* errors_;
};

}  // namespace detail

/// Solves r_i = P(x_i) - x_{i+1 mod k} = 0 from the guesses x0[0 .. k-1] (see the top).
/// @throws swc::InvalidArgument for invalid options, x0.size() != opt.k, k > 64, a guard that
///         is not a reset guard, or a non-finite guess component.
template <DifferentiableSystem Sys, class Chart = IdentityChart<Sys::kDim>>
requires ChartOf<Chart, Sys> && HybridSystemOn<Sys, ceres::Jet<double, Chart::kDim>>
    MultipleShootingResult<Chart::kDim> return_map_orbit(
        const Sys& sys, const std::vector<std::array<double, Chart::kDim>>& x0, int guard,
        const FixedPointOptions& opt, const Chart& chart = Chart{}) {
  constexpr int N = Chart::kDim;
  opt.validate(N);
  const int k = opt.k;
  require(k <= kMaxReturnMapSegments, "k", k, "k <= 64 segments");
  require(static_cast<int>(x0.size()) == k, "x0.size()", static_cast<double>(x0.size()),
          "k = " + std::to_string(k) + " guesses");
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  for (int i = 0; i < k; ++i)
    for (int n = 0; n < N; ++n)
      require_finite("x0[" + std::to_string(i) + "][" + std::to_string(n) + "]", x0[i][n]);
  MultipleShootingResult<N> out;
  out.x = x0;
  out.unknowns = k * N - static_cast<int>(opt.fixed.size());
  // Evaluates every segment in double at out.x; false (and the status) at the first failure.
  const auto evaluate = [&]() {
    out.periods.assign(k, 0.0);
    out.residuals.assign(k, std::numeric_limits<double>::infinity());
    out.residual = 0.0;
    out.period = 0.0;
    bool ok = true;
    for (int i = 0; i < k; ++i) {
      std::array<double, N> y;
      const auto s = chart_map(sys, chart, out.x[i], guard, 1, opt.map, &y);
      if (!s.ok()) {
        if (ok) {
          out.map_status = s.status;
          out.message = s.message + " (segment " + std::to_string(i) + ")";
        }
        ok = false;
        out.residual = std::numeric_limits<double>::infinity();
        continue;
      }
      double r2 = 0.0;
      for (int n = 0; n < N; ++n) r2 += std::pow(y[n] - out.x[(i + 1) % k][n], 2);
      out.residuals[i] = std::sqrt(r2);
      out.periods[i] = s.period;
      out.period += s.period;
      out.residual = std::max(out.residual, out.residuals[i]);
    }
    return ok;
  };
  if (!evaluate()) {
    out.status = FixedPointStatus::MapFailureAtStart;
    out.termination = "NOT_STARTED";
    return out;
  }
  std::vector<std::array<double, N>> x = x0;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  const detail::EvaluationGuard errors;  // outlives the problem that holds the costs
  ceres::Problem problem(po);
  for (int i = 0; i < k; ++i) {
    const bool closed = k == 1;
    auto* cost =
        new detail::SegmentCost<Sys, Chart>(&sys, &chart, guard, &opt.map, closed, &errors);
    if (closed)
      problem.AddResidualBlock(cost, nullptr, x[0].data());
    else
      problem.AddResidualBlock(cost, nullptr, x[i].data(), x[(i + 1) % k].data());
  }
  if (!opt.fixed.empty()) problem.SetManifold(x[0].data(), new ceres::SubsetManifold(N, opt.fixed));
  ceres::Solver::Options so;
  detail::set_lm_options(opt.max_iterations, so);
  const bool sparse =
      k > 1 && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE);
  so.linear_solver_type = sparse ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  if (sparse) so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  const ceres::Solver::Summary cs =
      detail::solve_to_residual(so, problem, 1e-2 * opt.residual_tol, out, errors);
  out.linear_solver = ceres::LinearSolverTypeToString(cs.linear_solver_type_used);
  out.x = x;
  if (!evaluate()) {
    out.status = FixedPointStatus::MapFailureAtSolution;
    return out;
  }
  // Per-segment Jacobians and the rank of the assembled Jacobian on the free unknowns.
  out.jacobians.resize(k);
  bool jets_ok = true;
  for (int i = 0; i < k && jets_ok; ++i)
    jets_ok = detail::return_map_jet(sys, x[i], guard, 1, opt.map, &out.jacobians[i], chart).ok();
  if (jets_ok) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k * N, k * N);
    for (int i = 0; i < k; ++i) {
      A.block(i * N, i * N, N, N) += out.jacobians[i];
      A.block(i * N, ((i + 1) % k) * N, N, N) -= Eigen::MatrixXd::Identity(N, N);
    }
    std::vector<int> cols;
    for (int c = 0; c < k * N; ++c)
      if (c >= N || std::find(opt.fixed.begin(), opt.fixed.end(), c) == opt.fixed.end())
        cols.push_back(c);
    Eigen::MatrixXd Af(k * N, static_cast<int>(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) Af.col(static_cast<int>(c)) = A.col(cols[c]);
    out.jacobian_rank = detail::numerical_rank(Af, opt.rank_tol);
  } else {
    out.jacobians.clear();
  }
  out.status = detail::solve_status(cs.termination_type, out.residual, opt.residual_tol);
  return out;
}

}  // namespace swc::orbits
