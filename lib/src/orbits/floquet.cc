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
    case FloquetStatus::SectionFailure: return "section_failure";
    case FloquetStatus::NotClosed: return "not_closed";
    case FloquetStatus::MonodromyFailure: return "monodromy_failure";
    case FloquetStatus::CvodesFailure: return "cvodes_failure";
    case FloquetStatus::SectionFailureInDerivative: return "section_failure_in_derivative";
    case FloquetStatus::NonFinite: return "non_finite";
    case FloquetStatus::EventMismatch: return "event_mismatch";
  }
  return "unknown";
}

std::string status_text(FloquetStatus s, const std::string& cause) {
  if (!cause.empty()) {
    switch (s) {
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

namespace detail {

std::vector<int> analyse_vectors(std::vector<std::complex<double>> lam, Eigen::MatrixXcd V,
                                 const std::vector<std::complex<double>>& accurate,
                                 const Eigen::VectorXcd& nc, double n_norm, FloquetResult& r) {
  const int N = static_cast<int>(lam.size());
  if (accurate.size() == static_cast<std::size_t>(N)) {
    // Pair each accurate eigenvalue with the closest of Eigen's (greedy), keep its vector.
    std::vector<bool> used(N, false);
    Eigen::MatrixXcd V2(N, N);
    for (int a = 0; a < N; ++a) {
      int best = -1;
      for (int b = 0; b < N; ++b)
        if (!used[b] &&
            (best < 0 || std::abs(lam[b] - accurate[a]) < std::abs(lam[best] - accurate[a])))
          best = b;
      used[best] = true;
      V2.col(a) = V.col(best);
    }
    lam = accurate;
    V = V2;
  }
  sort_by_modulus(lam, &V);
  for (int i = 0; i < N; ++i) V.col(i).normalize();
  r.multipliers = lam;
  r.eigenvectors = V;
  r.exponents.clear();
  for (const auto& l : lam)
    r.exponents.push_back(l == 0.0
                              ? std::complex<double>(-std::numeric_limits<double>::infinity(), 0.0)
                              : std::log(l) / r.period);
  // Trivial 0: the eigenvector off the guard's tangent plane.
  double best = -1.0;
  for (int i = 0; i < N; ++i) {
    const double a = std::abs(nc.dot(V.col(i))) / std::max(n_norm, 1e-300);
    if (a > best) {
      best = a;
      r.trivial_index = i;
    }
  }
  r.section_trivial = std::abs(lam[r.trivial_index]);
  std::vector<int> rest;
  for (int i = 0; i < N; ++i)
    if (i != r.trivial_index) rest.push_back(i);
  return rest;
}

void analyse_classes(const std::vector<int>& rest, const std::vector<double>& w_dot, double pair,
                     const FloquetOptions& opt, FloquetResult& r) {
  const std::vector<std::complex<double>>& lam = r.multipliers;
  std::vector<std::complex<double>> nontrivial;
  if (!w_dot.empty() && rest.size() >= 2) {
    // dH^T = sum_i c_i u_i^T in the left eigenvectors u_i (rows of V^-1), c_i = dH . v_i.
    // H conserved (dH^T J = dH^T) puts dH in the left eigenspace of 1: c_i = 0 for every
    // lambda_i != 1. lambda_E is the multiplier with the largest contribution |c_i| |u_i|.
    const Eigen::MatrixXcd U = r.eigenvectors.inverse();
    double ab = -1.0;
    for (int i : rest) {
      const double a = w_dot[i] * U.row(i).norm();
      if (a > ab) {
        ab = a;
        r.energy_index = i;
      }
    }
    r.energy_trivial = std::abs(lam[r.energy_index] - 1.0);
    for (int i : rest)
      if (i != r.energy_index) nontrivial.push_back(lam[i]);
    std::complex<double> prod = 1.0;
    for (const auto& l : nontrivial) prod *= l;
    r.pair_defect = std::abs(prod - pair);
    r.certificate = std::max({r.section_trivial, r.energy_trivial, r.pair_defect});
  } else {
    for (int i : rest) nontrivial.push_back(lam[i]);
    r.certificate = r.section_trivial;
  }
  r.classification = classify(nontrivial, r.conservative, opt.unit_tol);
}

}  // namespace detail

}  // namespace swc::orbits
