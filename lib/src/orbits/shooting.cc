#include "swc/orbits/shooting.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/orbits/detail/ceres_lm.h"

namespace swc::orbits {
namespace {

/// r(z) = S(z) - z on any scalar type; false when the stride fails (Ceres rejects the step).
struct FixedPointResidual {
  const CompassParams* P;
  const ShootingOptions* opt;
  const detail::EvaluationGuard* errors;  ///< catches what the stride throws
  template <class T>
  bool operator()(const T* z, T* r) const {
    return (*errors)([&] {
      const State4<T> zz{z[0], z[1], z[2], z[3]};
      const StrideResult<T> s = stride_map(*P, zz, opt->reset, opt->stride, opt->strides);
      if (!s.ok()) return false;
      for (int i = 0; i < 4; ++i) r[i] = s.z[i] - zz[i];
      return true;
    });
  }
};

double norm2(const State4<double>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
}

}  // namespace

std::string ShootingOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (strides < 1) return bad("strides", strides, "strides >= 1");
  if (!(free[0] || free[1] || free[2] || free[3]))
    return "free: no free component; expected at least one of q1, q2, p1, p2";
  if (max_iterations < 1) return bad("max_iterations", max_iterations, "max_iterations >= 1");
  if (!(residual_tol > 0.0 && std::isfinite(residual_tol)))
    return bad("residual_tol", residual_tol, "residual_tol > 0");
  if (!(rank_tol > 0.0 && rank_tol < 1.0)) return bad("rank_tol", rank_tol, "0 < rank_tol < 1");
  const std::string s = stride.invalid_reason();
  if (!s.empty()) return "stride." + s;
  return {};
}

void ShootingOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("ShootingOptions: " + why);
}

StrideResult<double> fixed_point_residual(const CompassParams& P, const State4<double>& z,
                                          const ShootingOptions& opt, State4<double>* residual) {
  StrideResult<double> s = stride_map(P, z, opt.reset, opt.stride, opt.strides);
  if (residual != nullptr) {
    for (int i = 0; i < 4; ++i)
      (*residual)[i] = s.ok() ? s.z[i] - z[i] : std::numeric_limits<double>::infinity();
  }
  return s;
}

std::string shooting_status_text(FixedPointStatus status, StrideStatus stride_status) {
  switch (status) {
    case FixedPointStatus::MapFailureAtStart:
      return std::string("stride_") + to_string(stride_status);
    case FixedPointStatus::MapFailureAtSolution:
      return std::string("stride_") + to_string(stride_status) + "_at_solution";
    default: return to_string(status);
  }
}

std::string ShootingSummary::status_text() const {
  return shooting_status_text(status, stride_status);
}

ShootingSummary solve_fixed_point(const CompassParams& P, const State4<double>& z0,
                                  const ShootingOptions& opt) {
  P.validate();
  opt.validate();
  for (int k = 0; k < 4; ++k) require_finite("z0[" + std::to_string(k) + "]", z0[k]);
  ShootingSummary out;
  std::array<double, 4> z = z0;

  // Evaluate at the start: a failing stride there is reported, not handed to Ceres.
  {
    State4<double> r0;
    const StrideResult<double> s0 = fixed_point_residual(P, z, opt, &r0);
    if (!s0.ok()) {
      out.status = FixedPointStatus::MapFailureAtStart;
      out.stride_status = s0.status;
      out.termination = "NOT_STARTED";
      out.message = s0.message;
      out.z = z;
      out.residual = std::numeric_limits<double>::infinity();
      return out;
    }
  }

  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  const detail::EvaluationGuard errors;
  auto* cost = new ceres::AutoDiffCostFunction<FixedPointResidual, 4, 4>(
      new FixedPointResidual{&P, &opt, &errors});
  problem.AddResidualBlock(cost, nullptr, z.data());
  std::vector<int> fixed;
  for (int k = 0; k < 4; ++k)
    if (!opt.free[k]) fixed.push_back(k);
  if (!fixed.empty()) problem.SetManifold(z.data(), new ceres::SubsetManifold(4, fixed));

  ceres::Solver::Options so;
  detail::set_lm_options(opt.max_iterations, so);
  so.linear_solver_type = ceres::DENSE_QR;
  const ceres::Solver::Summary cs =
      detail::solve_to_residual(so, problem, 1e-2 * opt.residual_tol, out, errors);

  out.z = z;
  State4<double> r;
  const StrideResult<double> s = fixed_point_residual(P, z, opt, &r);
  out.residual = s.ok() ? norm2(r) : std::numeric_limits<double>::infinity();
  out.period = s.ok() ? s.period : 0.0;

  // Rank of d(S(z) - z)/d(free) at the final iterate, from a Jet run.
  if (s.ok()) {
    using J = ceres::Jet<double, 4>;
    State4<J> zj;
    for (int k = 0; k < 4; ++k) zj[k] = J(z[k], k);
    const StrideResult<J> sj = stride_map(P, zj, opt.reset, opt.stride, opt.strides);
    if (sj.ok()) {
      std::vector<int> cols;
      for (int k = 0; k < 4; ++k)
        if (opt.free[k]) cols.push_back(k);
      Eigen::MatrixXd A(4, static_cast<int>(cols.size()));
      for (int i = 0; i < 4; ++i)
        for (std::size_t c = 0; c < cols.size(); ++c)
          A(i, static_cast<int>(c)) = sj.z[i].v[cols[c]] - (i == cols[c] ? 1.0 : 0.0);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
      const auto& sv = svd.singularValues();
      int rank = 0;
      for (int i = 0; i < sv.size(); ++i)
        if (sv[i] > opt.rank_tol * std::max(sv[0], 1.0)) ++rank;
      out.jacobian_rank = rank;
    }
  }

  if (!s.ok()) {
    out.status = FixedPointStatus::MapFailureAtSolution;
    out.stride_status = s.status;
    out.message = s.message;
  } else {
    out.status = detail::solve_status(cs.termination_type, out.residual, opt.residual_tol);
    out.converged = out.status == FixedPointStatus::Converged;
  }
  return out;
}

ShootingSummary symmetric_fixed_point(const CompassParams& P, double q1, double p2, double p1_guess,
                                      const ShootingOptions& opt) {
  require_finite("q1", q1);
  require_finite("p2", p2);
  require_finite("p1_guess", p1_guess);
  ShootingOptions o = opt;
  o.reset = StrideReset::Mirror;
  o.strides = 1;
  o.free = {false, false, true, false};
  const double s2 = 2.0 * P.slope;
  return solve_fixed_point(P, {q1, s2 - q1, p1_guess, p2}, o);
}

}  // namespace swc::orbits
