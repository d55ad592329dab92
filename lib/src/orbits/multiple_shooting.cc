#include "swc/orbits/multiple_shooting.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/orbits/detail/ceres_lm.h"

namespace swc::orbits {
namespace {

using Jet4 = ceres::Jet<double, 4>;

/// S(z) on Jets seeded with the identity: the value S(z) and A = dS/dz.
StrideResult<Jet4> stride_with_jacobian(const CompassParams& P, const double* z,
                                        const MultipleShootingOptions& opt) {
  State4<Jet4> zj;
  for (int j = 0; j < 4; ++j) zj[j] = Jet4(z[j], j);
  return stride_map(P, zj, opt.reset, opt.stride, 1);
}

/// r_i = S(z_i) - z_{i+1} on the parameter blocks (z_i, z_{i+1}); Jacobians [dS/dz(z_i), -I].
/// The derivative of S is automatic (one Jet run of stride_map); the -I block is exact. False
/// when the stride is not admissible (Ceres then rejects the step).
class StrideBlock final : public ceres::SizedCostFunction<4, 4, 4> {
 public:
  StrideBlock(const CompassParams* P, const MultipleShootingOptions* opt,
              const detail::EvaluationGuard* errors)
      : P_(P), opt_(opt), errors_(errors) {}
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    return (*errors_)([&] { return evaluate(x, r, jac); });
  }

 private:
  bool evaluate(double const* const* x, double* r, double** jac) const {
    const StrideResult<Jet4> s = stride_with_jacobian(*P_, x[0], *opt_);
    if (!s.ok()) return false;
    for (int i = 0; i < 4; ++i) r[i] = s.z[i].a - x[1][i];
    if (jac != nullptr) {
      if (jac[0] != nullptr)
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) jac[0][4 * i + j] = s.z[i].v[j];
      if (jac[1] != nullptr)
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) jac[1][4 * i + j] = i == j ? -1.0 : 0.0;
    }
    return true;
  }

  const CompassParams* P_;
  const MultipleShootingOptions* opt_;
  const detail::EvaluationGuard* errors_;
};

/// k = 1: r_0 = S(z_0) - z_0 on the single block z_0 (Ceres forbids a block twice in one residual).
class FixedPointBlock final : public ceres::SizedCostFunction<4, 4> {
 public:
  FixedPointBlock(const CompassParams* P, const MultipleShootingOptions* opt,
                  const detail::EvaluationGuard* errors)
      : P_(P), opt_(opt), errors_(errors) {}
  bool Evaluate(double const* const* x, double* r, double** jac) const override {
    return (*errors_)([&] { return evaluate(x, r, jac); });
  }

 private:
  bool evaluate(double const* const* x, double* r, double** jac) const {
    const StrideResult<Jet4> s = stride_with_jacobian(*P_, x[0], *opt_);
    if (!s.ok()) return false;
    for (int i = 0; i < 4; ++i) r[i] = s.z[i].a - x[0][i];
    if (jac != nullptr && jac[0] != nullptr)
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) jac[0][4 * i + j] = s.z[i].v[j] - (i == j ? 1.0 : 0.0);
    return true;
  }

  const CompassParams* P_;
  const MultipleShootingOptions* opt_;
  const detail::EvaluationGuard* errors_;
};

/// Stops as soon as the cost is far below the tolerance (as in shooting.cc), rather than letting
/// the trust region shrink against the rounding floor of the stride map.
const std::array<bool, 4>& free_mask(const MultipleShootingOptions& opt, int i) {
  return i == 0 ? opt.free_first : opt.free_rest;
}

/// Evaluates every stride at z in double/Jet: residuals, periods, Jacobians. Returns the first
/// failing stride's result (or an Ok result) and its index in *failed (-1 if none).
StrideStatus evaluate_all(const CompassParams& P, const std::vector<std::array<double, 4>>& z,
                          const MultipleShootingOptions& opt, MultipleShootingSummary* out,
                          int* failed, std::string* message) {
  const int k = opt.k;
  out->periods.assign(k, 0.0);
  out->residuals.assign(k, std::numeric_limits<double>::infinity());
  out->jacobians.clear();
  std::vector<Eigen::Matrix4d> A(k, Eigen::Matrix4d::Zero());
  *failed = -1;
  StrideStatus status = StrideStatus::Ok;
  for (int i = 0; i < k; ++i) {
    const StrideResult<Jet4> s = stride_with_jacobian(P, z[i].data(), opt);
    if (!s.ok()) {
      if (*failed < 0) {
        *failed = i;
        status = s.status;
        *message =
            s.message + " (stride " + std::to_string(i + 1) + " of " + std::to_string(k) + ")";
      }
      continue;
    }
    const auto& zn = z[(i + 1) % k];
    double r2 = 0.0;
    for (int a = 0; a < 4; ++a) {
      const double d = s.z[a].a - zn[a];
      r2 += d * d;
      for (int b = 0; b < 4; ++b) A[i](a, b) = s.z[a].v[b];
    }
    out->residuals[i] = std::sqrt(r2);
    out->periods[i] = s.period.a;
  }
  out->residual = *std::max_element(out->residuals.begin(), out->residuals.end());
  out->period = 0.0;
  for (double t : out->periods) out->period += t;
  if (*failed < 0) out->jacobians = std::move(A);
  return status;
}

/// Numerical rank and condition of the 4k x (free) Jacobian built from the A_i.
void jacobian_rank(const MultipleShootingOptions& opt, MultipleShootingSummary* out) {
  const int k = opt.k;
  std::vector<int> col0(k);  // first column of block i
  std::vector<std::vector<int>> cols(k);
  int n = 0;
  for (int i = 0; i < k; ++i) {
    col0[i] = n;
    for (int j = 0; j < 4; ++j)
      if (free_mask(opt, i)[j]) cols[i].push_back(j);
    n += static_cast<int>(cols[i].size());
  }
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(4 * k, n);
  for (int i = 0; i < k; ++i) {
    const int nxt = (i + 1) % k;
    for (int a = 0; a < 4; ++a) {
      for (std::size_t c = 0; c < cols[i].size(); ++c)
        J(4 * i + a, col0[i] + static_cast<int>(c)) += out->jacobians[i](a, cols[i][c]);
      for (std::size_t c = 0; c < cols[nxt].size(); ++c)
        if (cols[nxt][c] == a) J(4 * i + a, col0[nxt] + static_cast<int>(c)) -= 1.0;
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv[i] > opt.rank_tol * std::max(sv[0], 1.0)) ++rank;
  out->jacobian_rank = rank;
  out->condition = rank > 0 ? sv[0] / sv[rank - 1] : std::numeric_limits<double>::infinity();
}

}  // namespace

std::string MultipleShootingSummary::status_text() const {
  switch (status) {
    case FixedPointStatus::MapFailureAtStart:
      return std::string("stride_") + to_string(stride_status) + "_at_start";
    case FixedPointStatus::MapFailureAtSolution:
      return std::string("stride_") + to_string(stride_status) + "_at_solution";
    default: return to_string(status);
  }
}

const char* to_string(MultipleShootingLinearSolver s) {
  switch (s) {
    case MultipleShootingLinearSolver::Sparse: return "sparse";
    case MultipleShootingLinearSolver::Dense: return "dense";
  }
  return "unknown";
}

std::string MultipleShootingOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (k < 1 || k > kMaxMultipleShootingStrides) return bad("k", k, "1 <= k <= 16 strides");
  if (reset != StrideReset::Mirror && reset != StrideReset::Impact)
    return "reset = none: expected mirror or impact (the stride map F∘pre needs a reset)";
  const auto any = [](const std::array<bool, 4>& f) { return f[0] || f[1] || f[2] || f[3]; };
  if (!any(free_first) && (k == 1 || !any(free_rest)))
    return "free_first, free_rest: no free component; expected at least one unknown";
  if (linear_solver != MultipleShootingLinearSolver::Sparse &&
      linear_solver != MultipleShootingLinearSolver::Dense)
    return bad("linear_solver", static_cast<double>(linear_solver), "sparse or dense");
  if (max_iterations < 1) return bad("max_iterations", max_iterations, "max_iterations >= 1");
  if (!(residual_tol > 0.0 && std::isfinite(residual_tol)))
    return bad("residual_tol", residual_tol, "residual_tol > 0");
  if (!(rank_tol > 0.0 && rank_tol < 1.0)) return bad("rank_tol", rank_tol, "0 < rank_tol < 1");
  const std::string s = stride.invalid_reason();
  if (!s.empty()) return "stride." + s;
  return {};
}

void MultipleShootingOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("MultipleShootingOptions: " + why);
}

std::vector<State4<double>> stride_orbit_points(const CompassParams& P, const State4<double>& z,
                                                StrideReset pre, const MapOptions& opt, int k,
                                                StrideStatus* status) {
  opt.validate();
  require(k >= 1 && k <= kMaxMultipleShootingStrides, "k", k, "1 <= k <= 16 strides");
  for (int j = 0; j < 4; ++j) require_finite("z[" + std::to_string(j) + "]", z[j]);
  std::vector<State4<double>> pts{z};
  if (status != nullptr) *status = StrideStatus::Ok;
  for (int i = 1; i < k; ++i) {
    const StrideResult<double> s = stride_map(P, pts.back(), pre, opt, 1);
    if (!s.ok()) {
      if (status != nullptr) *status = s.status;
      break;
    }
    pts.push_back(s.z);
  }
  return pts;
}

MultipleShootingSummary solve_periodic_orbit(const CompassParams& P,
                                             const std::vector<State4<double>>& z0,
                                             const MultipleShootingOptions& opt) {
  P.validate();
  opt.validate();
  require(static_cast<int>(z0.size()) == opt.k, "z0.size()", static_cast<double>(z0.size()),
          "one guess per stride (= k = " + std::to_string(opt.k) + ")");
  for (std::size_t i = 0; i < z0.size(); ++i)
    for (int j = 0; j < 4; ++j)
      require_finite("z0[" + std::to_string(i) + "][" + std::to_string(j) + "]", z0[i][j]);

  const int k = opt.k;
  MultipleShootingSummary out;
  std::vector<std::array<double, 4>> z(z0.begin(), z0.end());
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < 4; ++j) out.unknowns += free_mask(opt, i)[j] ? 1 : 0;

  // Linear solver, with the SuiteSparse check.
  ceres::Solver::Options so;
  if (opt.linear_solver == MultipleShootingLinearSolver::Sparse) {
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      out.suite_sparse = true;
    } else {
      so.linear_solver_type = ceres::DENSE_QR;
      out.note = "this Ceres has no SuiteSparse: DENSE_QR used instead of SPARSE_NORMAL_CHOLESKY";
    }
  } else {
    so.linear_solver_type = ceres::DENSE_QR;
  }
  out.linear_solver = ceres::LinearSolverTypeToString(so.linear_solver_type);

  // Evaluate at the start: a failing stride there is reported, not handed to Ceres.
  {
    int failed = -1;
    std::string msg;
    const StrideStatus st = evaluate_all(P, z, opt, &out, &failed, &msg);
    if (failed >= 0) {
      out.status = FixedPointStatus::MapFailureAtStart;
      out.stride_status = st;
      out.termination = "NOT_STARTED";
      out.message = msg;
      out.z.assign(z.begin(), z.end());
      return out;
    }
  }

  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  const detail::EvaluationGuard errors;  // outlives the problem that holds the blocks
  ceres::Problem problem(po);
  for (int i = 0; i < k; ++i) {
    if (k == 1) {
      problem.AddResidualBlock(new FixedPointBlock(&P, &opt, &errors), nullptr, z[0].data());
    } else {
      problem.AddResidualBlock(new StrideBlock(&P, &opt, &errors), nullptr, z[i].data(),
                               z[(i + 1) % k].data());
    }
  }
  for (int i = 0; i < k; ++i) {
    std::vector<int> fixed;
    for (int j = 0; j < 4; ++j)
      if (!free_mask(opt, i)[j]) fixed.push_back(j);
    if (fixed.size() == 4) {
      problem.SetParameterBlockConstant(z[i].data());
    } else if (!fixed.empty()) {
      problem.SetManifold(z[i].data(), new ceres::SubsetManifold(4, fixed));
    }
  }

  detail::set_lm_options(opt.max_iterations, so);
  const ceres::Solver::Summary cs =
      detail::solve_to_residual(so, problem, 1e-2 * opt.residual_tol, out, errors);

  out.linear_solver = ceres::LinearSolverTypeToString(cs.linear_solver_type_used);
  out.solve_seconds = cs.total_time_in_seconds;
  out.linear_solver_seconds = cs.linear_solver_time_in_seconds;
  out.z.assign(z.begin(), z.end());

  int failed = -1;
  std::string msg;
  const StrideStatus st = evaluate_all(P, z, opt, &out, &failed, &msg);
  if (failed < 0) jacobian_rank(opt, &out);

  if (failed >= 0) {
    out.status = FixedPointStatus::MapFailureAtSolution;
    out.stride_status = st;
    out.message = msg;
  } else {
    out.status = detail::solve_status(cs.termination_type, out.residual, opt.residual_tol);
    out.converged = out.status == FixedPointStatus::Converged;
  }
  return out;
}

Eigen::Matrix4d stride_jacobian_product(const std::vector<Eigen::Matrix4d>& factors) {
  require(!factors.empty(), "factors.size()", 0.0, "at least one stride Jacobian");
  Eigen::Matrix4d Phi = factors[0];
  for (std::size_t i = 1; i < factors.size(); ++i) Phi = factors[i] * Phi;
  return Phi;
}

}  // namespace swc::orbits
