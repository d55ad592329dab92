#include "swc/orbits/parametrised_map.h"

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <optional>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::orbits {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using J4 = ceres::Jet<double, 4>;
using J5 = ceres::Jet<double, 5>;

/// dz/dx for x = (q1, p1, p2), z = (q1, 2 s - q1, p1, p2).
MatrixXd embedding() {
  MatrixXd E = MatrixXd::Zero(4, 3);
  E(0, 0) = 1.0;
  E(1, 0) = -1.0;
  E(2, 1) = 1.0;
  E(3, 2) = 1.0;
  return E;
}

/// Rows q1, p1, p2 of a 4-vector / 4 x k matrix.
MatrixXd drop_q2(const MatrixXd& A) {
  MatrixXd B(3, A.cols());
  B.row(0) = A.row(0);
  B.row(1) = A.row(2);
  B.row(2) = A.row(3);
  return B;
}

struct JetRun {
  bool ok = false;
  std::string failure;
  Eigen::Vector4d Sz;
  Eigen::Matrix4d DSz;
  Eigen::Vector3d dS_dmu;  ///< d(P S(z(x; mu); mu))/dmu, total (through z(x; mu) for the slope)
  double period = 0.0;
};

/// One Jet run of the stride map on ceres::Jet<double, 5>: directions 0..3 are z, direction 4 is
/// the parameter `param` when given (the model on Jets, BasicCompassParams<J5>; for the slope
/// also through z1 = 2 slope - q1 of state_of), else unused.
JetRun jet_run(const CompassParams& P, std::optional<CompassParam> param, const State4<double>& z,
               StrideReset reset, int k, const StrideOptions& so) {
  BasicCompassParams<J5> PJ = P.as<J5>();
  const double mu = param ? get_param(P, *param) : 0.0;
  if (param) switch (*param) {
      case CompassParam::M1: PJ.m1 = J5(mu, 4); break;
      case CompassParam::M2: PJ.m2 = J5(mu, 4); break;
      case CompassParam::L: PJ.L = J5(mu, 4); break;
      case CompassParam::B: PJ.b = J5(mu, 4); break;
      case CompassParam::G: PJ.g = J5(mu, 4); break;
      case CompassParam::Slope: PJ.slope = J5(mu, 4); break;
    }
  State4<J5> zj;
  for (int i = 0; i < 4; ++i) zj[i] = J5(z[i], i);
  if (param == CompassParam::Slope) zj[1].v[4] = 2.0;  // z1 = 2 slope - q1
  const StrideResult<J5> r = stride_map(PJ, zj, reset, so, k);
  JetRun out;
  if (!r.ok()) {
    out.failure = std::string("stride_") + to_string(r.status);
    return out;
  }
  Eigen::Vector4d dmu;
  for (int i = 0; i < 4; ++i) {
    out.Sz[i] = r.z[i].a;
    for (int j = 0; j < 4; ++j) out.DSz(i, j) = r.z[i].v[j];
    dmu[i] = r.z[i].v[4];
  }
  out.dS_dmu = drop_q2(dmu);
  out.period = r.period.a;
  out.ok = out.Sz.allFinite() && out.DSz.allFinite() && out.dS_dmu.allFinite();
  if (!out.ok) out.failure = "non_finite_stride";
  return out;
}

bool model_ok(const CompassParams& P) {
  try {
    P.validate();
    return true;
  } catch (const InvalidArgument&) {
    return false;
  }
}

Eigen::VectorXd vec4(const State4<double>& z) {
  return Eigen::Vector4d(z[0], z[1], z[2], z[3]);
}

}  // namespace

const char* to_string(CompassParam p) {
  switch (p) {
    case CompassParam::M1: return "m1";
    case CompassParam::M2: return "m2";
    case CompassParam::L: return "L";
    case CompassParam::B: return "b";
    case CompassParam::G: return "g";
    case CompassParam::Slope: return "slope";
  }
  return "?";
}

std::optional<CompassParam> parse_compass_param(const std::string& name) {
  for (CompassParam p : {CompassParam::M1, CompassParam::M2, CompassParam::L, CompassParam::B,
                         CompassParam::G, CompassParam::Slope})
    if (name == to_string(p)) return p;
  return std::nullopt;
}

double get_param(const CompassParams& P, CompassParam p) {
  switch (p) {
    case CompassParam::M1: return P.m1;
    case CompassParam::M2: return P.m2;
    case CompassParam::L: return P.L;
    case CompassParam::B: return P.b;
    case CompassParam::G: return P.g;
    case CompassParam::Slope: return P.slope;
  }
  return 0.0;
}

void set_param(CompassParams& P, CompassParam p, double v) {
  switch (p) {
    case CompassParam::M1: P.m1 = v; break;
    case CompassParam::M2: P.m2 = v; break;
    case CompassParam::L: P.L = v; break;
    case CompassParam::B: P.b = v; break;
    case CompassParam::G: P.g = v; break;
    case CompassParam::Slope: P.slope = v; break;
  }
}

std::string CompassMapOptions::invalid_reason() const {
  if (strides < 1)
    return "strides = " + std::to_string(strides) + " is invalid: expected strides >= 1";
  if (!(fd_step > 0.0 && fd_step < 1e-2))
    return "fd_step = " + format_double(fd_step) + " is invalid: expected 0 < fd_step < 0.01";
  return stride.invalid_reason();
}

void CompassMapOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument(why);
}

Eigen::VectorXd section_of(const State4<double>& z) {
  return Eigen::Vector3d(z[0], z[2], z[3]);
}

State4<double> state_of(const CompassParams& P, const Eigen::VectorXd& x) {
  return {x[0], 2.0 * P.slope - x[0], x[1], x[2]};
}

double energy_of(const CompassParams& P, const State4<double>& z) {
  return compass::energy(P, compass::to_velocity(P, z));
}

ContinuationProblem compass_fixed_point_problem(const CompassParams& P0, CompassParam param,
                                                const CompassMapOptions& opt) {
  P0.validate();
  opt.validate();
  ContinuationProblem pr;
  pr.n = 3;
  pr.param_name = to_string(param);
  pr.state_names = {"q1", "q2", "p1", "p2"};
  pr.fixed_point_form = true;
  pr.period = opt.strides;
  pr.eval = [P0, param, opt](const VectorXd& x, double mu) {
    ContinuationEval e;
    CompassParams P = P0;
    set_param(P, param, mu);
    if (!model_ok(P)) {
      e.failure = "invalid_model";
      return e;
    }
    const State4<double> z = state_of(P, x);
    const JetRun jr = jet_run(P, param, z, opt.reset, opt.strides, opt.stride);
    if (!jr.ok) {
      e.failure = jr.failure;
      return e;
    }
    const MatrixXd E = embedding();
    e.DS = drop_q2(jr.DSz * E);
    e.G = drop_q2(jr.Sz) - x;
    e.Gx = e.DS - MatrixXd::Identity(3, 3);
    e.state = vec4(z);
    e.period = jr.period;
    e.Gmu = jr.dS_dmu;  // exact: the parameter is the Jet run's fifth direction
    return e;
  };
  return pr;
}

ContinuationProblem symmetric_family_problem(const CompassParams& P, SymmetricFamily family,
                                             double fixed, const StrideOptions& stride) {
  P.validate();
  stride.validate();
  if (P.slope != 0.0)
    throw InvalidArgument("slope = " + format_double(P.slope) +
                          " is invalid: expected 0 (R is a reversing symmetry on level ground "
                          "only)");
  require_finite(family == SymmetricFamily::AlongQ1 ? "H0" : "q1", fixed);
  ContinuationProblem pr;
  pr.n = 2;
  pr.param_name = family == SymmetricFamily::AlongQ1 ? "q1" : "H0";
  pr.state_names = {"q1", "q2", "p1", "p2"};
  pr.fixed_point_form = false;
  pr.trivial_multipliers = {1.0, 1.0, -1.0};
  auto n_ref = std::make_shared<Eigen::Vector3d>(Eigen::Vector3d::Zero());
  pr.eval = [P, family, fixed, stride, n_ref](const VectorXd& x, double mu) {
    ContinuationEval e;
    const double q1 = family == SymmetricFamily::AlongQ1 ? mu : fixed;
    const State4<double> z{q1, -q1, x[0], x[1]};
    const JetRun jr = jet_run(P, std::nullopt, z, StrideReset::Mirror, 1, stride);
    if (!jr.ok) {
      e.failure = jr.failure;
      return e;
    }
    const MatrixXd E = embedding();
    e.DS = drop_q2(jr.DSz * E);
    const MatrixXd M = e.DS - MatrixXd::Identity(3, 3);
    const Eigen::Vector3d xs(q1, x[0], x[1]);
    const Eigen::Vector3d r = drop_q2(jr.Sz) - xs;
    Eigen::JacobiSVD<MatrixXd> svd(M, Eigen::ComputeFullU);
    Eigen::Vector3d u = svd.matrixU().col(0);
    // Continuous sign: against the previous evaluation's u (evaluations along a branch and in
    // a corrector are close to each other).
    if (n_ref->squaredNorm() == 0.0) *n_ref = u;
    if (u.dot(*n_ref) < 0.0) u = -u;
    *n_ref = u;
    // The energy and its gradient in (q1, p1, p2).
    using J3 = ceres::Jet<double, 3>;
    const State4<J3> zj{J3(q1, 0), -J3(q1, 0), J3(x[0], 1), J3(x[1], 2)};
    const J3 H = compass::energy(P, compass::to_velocity(P, zj));
    e.G.resize(2);
    e.Gx.resize(2, 2);
    e.Gmu.resize(2);
    e.G[0] = u.dot(r);
    const Eigen::RowVector3d uM = u.transpose() * M;
    e.Gx(0, 0) = uM[1];
    e.Gx(0, 1) = uM[2];
    e.Gx(1, 0) = H.v[1];
    e.Gx(1, 1) = H.v[2];
    if (family == SymmetricFamily::AlongQ1) {
      e.G[1] = H.a - fixed;
      e.Gmu[0] = uM[0];
      e.Gmu[1] = H.v[0];
    } else {
      e.G[1] = H.a - mu;
      e.Gmu[0] = 0.0;
      e.Gmu[1] = -1.0;
    }
    e.state = vec4(z);
    e.period = jr.period;
    e.map_residual = (jr.Sz - vec4(z)).norm();
    return e;
  };
  return pr;
}

}  // namespace swc::orbits
