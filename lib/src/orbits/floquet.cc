#include "swc/orbits/floquet.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/orbits/monodromy.h"
#include "swc/orbits/periodic_schur.h"
#include "swc/orbits/section_map.h"
#include "swc/orbits/stride_sensitivity.h"

namespace swc::orbits {

const char* to_string(FloquetClass c) {
  switch (c) {
    case FloquetClass::Elliptic: return "elliptic";
    case FloquetClass::Hyperbolic: return "hyperbolic";
    case FloquetClass::Parabolic: return "parabolic";
    case FloquetClass::Stable: return "stable";
    case FloquetClass::Unstable: return "unstable";
    case FloquetClass::Undetermined: return "undetermined";
  }
  return "unknown";
}

const char* to_string(FloquetStatus s) {
  switch (s) {
    case FloquetStatus::Ok: return "ok";
    case FloquetStatus::NotComputed: return "not_computed";
    case FloquetStatus::StrideFailure: return "stride_failure";
    case FloquetStatus::SectionFailure: return "section_failure";
    case FloquetStatus::NotClosed: return "not_closed";
    case FloquetStatus::MonodromyFailure: return "monodromy_failure";
    case FloquetStatus::CvodesFailure: return "cvodes_failure";
    case FloquetStatus::StrideFailureInDerivative: return "stride_failure_in_derivative";
    case FloquetStatus::SectionFailureInDerivative: return "section_failure_in_derivative";
    case FloquetStatus::NonFinite: return "non_finite";
  }
  return "unknown";
}

std::string status_text(FloquetStatus s, const std::string& cause) {
  if (!cause.empty()) {
    switch (s) {
      case FloquetStatus::StrideFailure: return "stride_" + cause;
      case FloquetStatus::SectionFailure: return "section_" + cause;
      case FloquetStatus::MonodromyFailure: return "monodromy_" + cause;
      case FloquetStatus::CvodesFailure: return "cvodes_" + cause;
      default: break;
    }
  }
  return to_string(s);
}

const char* to_string(FloquetMethod m) {
  switch (m) {
    case FloquetMethod::Saltation: return "saltation";
    case FloquetMethod::Jet: return "jet";
    case FloquetMethod::CentralDifference: return "central_difference";
    case FloquetMethod::Cvodes: return "cvodes";
  }
  return "unknown";
}

std::string FloquetOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (!(unit_tol > 0.0 && unit_tol < 1.0)) return bad("unit_tol", unit_tol, "0 < unit_tol < 1");
  if (!(fd_step > 0.0 && fd_step < 0.1)) return bad("fd_step", fd_step, "0 < fd_step < 0.1");
  if (!(closure_tol > 0.0 && std::isfinite(closure_tol)))
    return bad("closure_tol", closure_tol, "closure_tol > 0");
  const std::string s = map.invalid_reason();
  if (!s.empty()) return "map." + s;
  return {};
}

void FloquetOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("FloquetOptions: " + why);
}

namespace {

bool precedes(const std::complex<double>& a, const std::complex<double>& b) {
  const double ma = std::abs(a), mb = std::abs(b);
  if (ma != mb) return ma > mb;
  if (a.real() != b.real()) return a.real() > b.real();
  return a.imag() > b.imag();
}

}  // namespace

void sort_by_modulus(std::vector<std::complex<double>>& lambda, Eigen::MatrixXcd* vectors) {
  std::vector<int> idx(lambda.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(),
                   [&](int a, int b) { return precedes(lambda[a], lambda[b]); });
  std::vector<std::complex<double>> l(lambda.size());
  for (std::size_t i = 0; i < idx.size(); ++i) l[i] = lambda[idx[i]];
  lambda = l;
  if (vectors != nullptr && vectors->cols() == static_cast<int>(idx.size())) {
    Eigen::MatrixXcd V(vectors->rows(), vectors->cols());
    for (std::size_t i = 0; i < idx.size(); ++i) V.col(i) = vectors->col(idx[i]);
    *vectors = V;
  }
}

std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& A) {
  require(A.rows() == A.cols(), "matrix rows", static_cast<double>(A.rows()), "a square matrix");
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  std::vector<std::complex<double>> l(es.eigenvalues().data(),
                                      es.eigenvalues().data() + es.eigenvalues().size());
  sort_by_modulus(l, nullptr);
  return l;
}

FloquetClass classify(const std::vector<std::complex<double>>& nontrivial, bool conservative,
                      double unit_tol) {
  if (nontrivial.empty()) return FloquetClass::Undetermined;
  double dev = 0.0, max_mod = 0.0;
  bool near_one = false;
  for (const auto& l : nontrivial) {
    const double m = std::abs(l);
    dev = std::max(dev, std::abs(m - 1.0));
    max_mod = std::max(max_mod, m);
    if (std::abs(l - 1.0) <= unit_tol || std::abs(l + 1.0) <= unit_tol) near_one = true;
  }
  if (conservative) {
    if (dev > unit_tol) return FloquetClass::Hyperbolic;
    return near_one ? FloquetClass::Parabolic : FloquetClass::Elliptic;
  }
  if (max_mod < 1.0 - unit_tol) return FloquetClass::Stable;
  if (max_mod > 1.0 + unit_tol) return FloquetClass::Unstable;
  return FloquetClass::Undetermined;
}

namespace {

using Jet4 = ceres::Jet<double, 4>;
using Mat4 = Eigen::Matrix4d;

double norm2(const State4<double>& a, const State4<double>& b) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += square(a[k] - b[k]);
  return std::sqrt(s);
}

/// Fills multipliers, eigenvectors, certificates and the class from the section Jacobian J (in
/// the coordinates of n and w) and, when given, more accurate eigenvalues of the same matrix.
void analyse(const Mat4& J, const std::vector<std::complex<double>>* accurate,
             const Eigen::Vector4d& n, const Eigen::Vector4d* w_energy, bool anti_symplectic_pair,
             const FloquetOptions& opt, FloquetResult& r) {
  const Eigen::EigenSolver<Mat4> es(J, true);
  std::vector<std::complex<double>> lam(4);
  Eigen::MatrixXcd V = es.eigenvectors();
  for (int i = 0; i < 4; ++i) lam[i] = es.eigenvalues()[i];
  if (accurate != nullptr && accurate->size() == 4) {
    // Pair each accurate eigenvalue with the closest of Eigen's (greedy), keep its vector.
    std::vector<bool> used(4, false);
    std::vector<std::complex<double>> l2(4);
    Eigen::MatrixXcd V2(4, 4);
    for (int a = 0; a < 4; ++a) {
      int best = -1;
      for (int b = 0; b < 4; ++b)
        if (!used[b] &&
            (best < 0 || std::abs(lam[b] - (*accurate)[a]) < std::abs(lam[best] - (*accurate)[a])))
          best = b;
      used[best] = true;
      l2[a] = (*accurate)[a];
      V2.col(a) = V.col(best);
    }
    lam = l2;
    V = V2;
  }
  sort_by_modulus(lam, &V);
  for (int i = 0; i < 4; ++i) V.col(i).normalize();
  r.multipliers = lam;
  r.eigenvectors = V;
  r.jacobian = J;
  r.exponents.clear();
  for (const auto& l : lam)
    r.exponents.push_back(l == 0.0
                              ? std::complex<double>(-std::numeric_limits<double>::infinity(), 0.0)
                              : std::log(l) / r.period);
  // Trivial 0: the eigenvector off the guard's tangent plane.
  double best = -1.0;
  for (int i = 0; i < 4; ++i) {
    const double a = std::abs(n.cast<std::complex<double>>().dot(V.col(i))) / n.norm();
    if (a > best) {
      best = a;
      r.trivial_index = i;
    }
  }
  r.section_trivial = std::abs(lam[r.trivial_index]);
  std::vector<int> rest;
  for (int i = 0; i < 4; ++i)
    if (i != r.trivial_index) rest.push_back(i);
  std::vector<std::complex<double>> nontrivial;
  if (w_energy != nullptr) {
    // dH0^T = sum_i c_i u_i^T in the left eigenvectors u_i (rows of V^-1), c_i = dH0 . v_i.
    // H0 conserved (dH0^T J = dH0^T) puts dH0 in the left eigenspace of 1: c_i = 0 for every
    // lambda_i != 1. lambda_E is the multiplier with the largest contribution |c_i| |u_i|.
    const Eigen::MatrixXcd U = V.inverse();
    double ab = -1.0;
    for (int i : rest) {
      const double a =
          std::abs(w_energy->cast<std::complex<double>>().dot(V.col(i))) * U.row(i).norm();
      if (a > ab) {
        ab = a;
        r.energy_index = i;
      }
    }
    r.energy_trivial = std::abs(lam[r.energy_index] - 1.0);
    std::vector<std::complex<double>> pair;
    for (int i : rest)
      if (i != r.energy_index) pair.push_back(lam[i]);
    const double target = anti_symplectic_pair ? -1.0 : 1.0;
    r.pair_defect = std::abs(pair[0] * pair[1] - target);
    nontrivial = pair;
    r.certificate = std::max({r.section_trivial, r.energy_trivial, r.pair_defect});
  } else {
    for (int i : rest) nontrivial.push_back(lam[i]);
    r.certificate = r.section_trivial;
  }
  r.classification = classify(nontrivial, r.conservative, opt.unit_tol);
}

/// grad g of the touchdown guard q1 + q2 - 2 slope, in canonical and velocity form.
Eigen::Vector4d touchdown_normal() {
  return Eigen::Vector4d(1.0, 1.0, 0.0, 0.0);
}

/// dH0/dz in canonical coordinates at z.
Eigen::Vector4d energy_gradient(const CompassParams& P, const State4<double>& z) {
  State4<Jet4> zj;
  for (int i = 0; i < 4; ++i) zj[i] = Jet4(z[i], i);
  const Jet4 H = compass::energy(P, compass::to_velocity(P, zj));
  Eigen::Vector4d w;
  for (int i = 0; i < 4; ++i) w[i] = H.v[i];
  return w;
}

FloquetResult failed(FloquetStatus status, const std::string& cause, const std::string& message,
                     FloquetMethod m) {
  FloquetResult r;
  r.ok = false;
  r.status = status;
  r.cause = cause;
  r.message = message;
  r.method = m;
  return r;
}

/// Saltation-route fields shared by both entry points: the full-state monodromy and det.
void fill_full(const MonodromyResult<4>& m, bool pqr, FloquetResult& r) {
  r.monodromy_full = m.full();
  r.full_multipliers = detail::product_eigenvalues<4>(m.full_factors(), pqr);
  double d = 1.0;
  for (const auto& F : m.full_factors()) d *= F.determinant();
  r.det_full = d;
  double ft = std::numeric_limits<double>::infinity();
  for (const auto& l : r.full_multipliers) ft = std::min(ft, std::abs(l - 1.0));
  r.full_trivial = ft;
}

}  // namespace

FloquetResult stride_floquet(const CompassParams& P, const State4<double>& z, StrideReset pre,
                             int k, const FloquetOptions& opt) {
  P.validate();
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 strides");
  for (int i = 0; i < 4; ++i) require_finite("z[" + std::to_string(i) + "]", z[i]);
  if (opt.method == FloquetMethod::Cvodes) {
    // The fourth route: CVODES forward sensitivities of the stride map (stride_sensitivity.h),
    // with the integrator settings of opt.map (tolerance at least 1e-12 for CVODES).
    SensitivityOptions so;
    so.rtol = so.atol = std::max(opt.map.rtol, 1e-12);
    so.t_max = opt.map.t_max;
    so.max_steps = opt.map.max_steps;
    so.h_min = opt.map.h_min;
    so.event_time_tol = opt.map.event_time_tol;
    FloquetResult c = stride_floquet_cvodes(P, z, pre, k, opt, so);
    c.method = FloquetMethod::Cvodes;
    return c;
  }
  const StrideResult<double> s = stride_map(P, z, pre, opt.map, k);
  if (!s.ok())
    return failed(FloquetStatus::StrideFailure, to_string(s.status), s.message, opt.method);
  FloquetResult r;
  r.method = opt.method;
  r.period = s.period;
  r.closure = norm2(s.z, z);
  r.conservative = pre == StrideReset::Mirror && P.slope == 0.0;
  r.det_full = std::numeric_limits<double>::quiet_NaN();
  if (!(r.closure <= opt.closure_tol)) {
    FloquetResult f = failed(FloquetStatus::NotClosed, "",
                             "|S(z) - z| = " + format_double(r.closure) +
                                 " > closure_tol = " + format_double(opt.closure_tol),
                             opt.method);
    f.period = r.period;
    f.closure = r.closure;
    return f;
  }
  const Eigen::Vector4d n = touchdown_normal();
  const Eigen::Vector4d w = energy_gradient(P, z);
  Mat4 J;
  std::vector<std::complex<double>> accurate;
  if (opt.method == FloquetMethod::Saltation) {
    const PassiveCompass sys{P, pre};  // orbits/stride_map.h
    const State4<double> x = compass::to_velocity(P, z);
    const MonodromyResult<4> m = hybrid_monodromy(sys, x, 0, k, opt.map);
    if (!m.ok)
      return failed(FloquetStatus::MonodromyFailure, m.status_text(), m.message, opt.method);
    // C = d(to_canonical)/dx at x (the orbit starts and ends there).
    State4<Jet4> xj;
    for (int i = 0; i < 4; ++i) xj[i] = Jet4(x[i], i);
    const State4<Jet4> cj = compass::to_canonical(P, xj);
    Mat4 C;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) C(i, j) = cj[i].v[j];
    J = C * m.section() * C.inverse();
    std::vector<Mat4> fac = m.section_factors();
    accurate = detail::product_eigenvalues<4>(fac, opt.periodic_qr);
    fill_full(m, opt.periodic_qr, r);
  } else {
    const auto map = [&](const auto& zz, auto& out, std::string& why) {
      const auto sz = stride_map(P, zz, pre, opt.map, k);
      why = sz.message;
      out = sz.z;
      return sz.ok();
    };
    std::string why;
    if (!detail::floquet_jacobian<4>(opt.method, z, opt.fd_step, map, J, why))
      return failed(FloquetStatus::StrideFailureInDerivative, "", why, opt.method);
  }
  if (!J.allFinite())
    return failed(FloquetStatus::NonFinite, "", "the Jacobian is not finite", opt.method);
  analyse(J, accurate.empty() ? nullptr : &accurate, n, r.conservative ? &w : nullptr,
          pre == StrideReset::Mirror, opt, r);
  r.ok = true;
  r.status = FloquetStatus::Ok;
  return r;
}

void analyse_stride_jacobian(const CompassParams& P, const State4<double>& z, StrideReset pre,
                             const Eigen::Matrix4d& J, const FloquetOptions& opt,
                             FloquetResult& r) {
  const Eigen::Vector4d w = energy_gradient(P, z);
  analyse(J, nullptr, touchdown_normal(), r.conservative ? &w : nullptr, pre == StrideReset::Mirror,
          opt, r);
}

FloquetResult system_floquet(const CompassSystem& sys, const State4<double>& x, int guard, int k,
                             const FloquetOptions& opt) {
  // The generic computation (floquet.h, return_map_floquet), then the compass's certificates.
  const detail::FloquetCore<4> c = detail::floquet_core(sys, x, guard, k, opt, IdentityChart<4>{});
  if (!c.ok) {
    FloquetResult f = failed(c.status, c.cause, c.message, opt.method);
    if (c.status == FloquetStatus::NotClosed) {
      f.period = c.period;
      f.closure = c.closure;
    }
    return f;
  }
  FloquetResult r;
  r.method = opt.method;
  r.period = c.period;
  r.closure = c.closure;
  const auto& cfg = sys.config();
  r.conservative = cfg.controller == ControllerKind::None && cfg.reset == ResetKind::Ideal &&
                   cfg.model.slope == 0.0;
  r.det_full = c.det_full;
  if (opt.method == FloquetMethod::Saltation) {
    r.monodromy_full = c.full;
    r.full_multipliers = c.full_multipliers;
    r.full_trivial = c.full_trivial;
  }
  Eigen::Vector4d w;
  {
    State4<Jet4> xj;
    for (int i = 0; i < 4; ++i) xj[i] = Jet4(x[i], i);
    const Jet4 H = compass::energy(cfg.model, xj);
    for (int i = 0; i < 4; ++i) w[i] = H.v[i];
  }
  const Eigen::Vector4d n = c.grad_g;
  analyse(c.J, c.accurate.empty() ? nullptr : &c.accurate, n, r.conservative ? &w : nullptr,
          cfg.reset == ResetKind::Ideal, opt, r);
  r.ok = true;
  r.status = FloquetStatus::Ok;
  return r;
}

}  // namespace swc::orbits
