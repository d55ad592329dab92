#include "swc/orbits/periodic_schur.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::orbits {

const char* to_string(PeriodicQrStatus s) {
  switch (s) {
    case PeriodicQrStatus::Converged: return "converged";
    case PeriodicQrStatus::MaxSweeps: return "max_sweeps";
  }
  return "unknown";
}

std::string PeriodicQrOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (max_sweeps < 1) return bad("max_sweeps", max_sweeps, "max_sweeps >= 1");
  if (!(split_tol > 0.0 && split_tol < 1.0))
    return bad("split_tol", split_tol, "0 < split_tol < 1");
  if (patience < 1) return bad("patience", patience, "patience >= 1");
  return {};
}

void PeriodicQrOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("PeriodicQrOptions: " + why);
}

namespace {

/// QR of A with diag(R) >= 0.
void qr_positive(const Eigen::MatrixXd& A, Eigen::MatrixXd& Q, Eigen::MatrixXd& R) {
  const int n = static_cast<int>(A.rows());
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  R = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int j = 0; j < n; ++j)
    if (R(j, j) < 0.0) {
      R.row(j) *= -1.0;
      Q.col(j) *= -1.0;
    }
}

/// max |B(r, c)| over r > j >= c: the coupling across the boundary between j and j + 1.
double coupling(const Eigen::MatrixXd& B, int j) {
  const int n = static_cast<int>(B.rows());
  return B.block(j + 1, 0, n - j - 1, j + 1).cwiseAbs().maxCoeff();
}

}  // namespace

PeriodicQrResult periodic_eigenvalues(const std::vector<Eigen::MatrixXd>& factors,
                                      const PeriodicQrOptions& opt) {
  opt.validate();
  require(!factors.empty(), "factors", 0.0, "at least one factor");
  const int n = static_cast<int>(factors[0].rows());
  require(n >= 1, "factor rows", n, "n >= 1");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const auto& F = factors[i];
    require(F.rows() == n && F.cols() == n, "factor " + std::to_string(i) + " size",
            static_cast<double>(F.rows()), "n x n with n = " + std::to_string(n));
    require(F.allFinite(), "factor " + std::to_string(i) + " entries", std::nan(""),
            "finite entries");
  }
  const int m = static_cast<int>(factors.size());
  PeriodicQrResult out;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n), B = Q;
  std::vector<Eigen::MatrixXd> R(m);
  std::vector<double> best(std::max(n - 1, 0), std::numeric_limits<double>::infinity());
  std::vector<int> stall(std::max(n - 1, 0), 0);
  std::vector<bool> split(std::max(n - 1, 0), false);
  for (int sweep = 1; sweep <= opt.max_sweeps; ++sweep) {
    Eigen::MatrixXd Qc = Q, Qn;
    for (int i = 0; i < m; ++i) {
      qr_positive(factors[i] * Qc, Qn, R[i]);
      Qc = Qn;
    }
    B = Q.transpose() * Qc;
    out.sweeps = sweep;
    bool done = true, resolved = true;
    for (int j = 0; j + 1 < n; ++j) {
      const double c = coupling(B, j);
      split[j] = c <= opt.split_tol;
      if (c < 0.99 * best[j]) {
        best[j] = c;
        stall[j] = 0;
      } else {
        ++stall[j];
      }
      if (!split[j] && stall[j] < opt.patience) done = false;
      if (!split[j] && stall[j] < opt.patience) resolved = false;
    }
    if (done || sweep == opt.max_sweeps) {
      out.converged = resolved;
      out.status = resolved ? PeriodicQrStatus::Converged : PeriodicQrStatus::MaxSweeps;
      break;
    }
    Q = Qc;
  }
  out.Q = Q;
  // Blocks between the split boundaries.
  int start = 0;
  for (int j = 0; j < n; ++j) {
    if (j + 1 < n && !split[j]) continue;
    const int size = j - start + 1;
    out.blocks.push_back(size);
    if (size == 1) {
      double logm = std::log(std::abs(B(start, start)));
      bool zero = false;
      for (int i = 0; i < m; ++i) {
        if (R[i](start, start) == 0.0) zero = true;
        logm += std::log(R[i](start, start));
      }
      const double sign = B(start, start) < 0.0 ? -1.0 : 1.0;
      out.eigenvalues.emplace_back(zero ? 0.0 : sign * std::exp(logm), 0.0);
      out.log_moduli.push_back(zero ? -std::numeric_limits<double>::infinity() : logm);
    } else {
      Eigen::MatrixXd Rb = Eigen::MatrixXd::Identity(size, size);
      double log_scale = 0.0;
      for (int i = 0; i < m; ++i) {
        Rb = (R[i].block(start, start, size, size) * Rb).eval();
        const double s = Rb.cwiseAbs().maxCoeff();
        if (s > 0.0) {
          Rb /= s;
          log_scale += std::log(s);
        }
      }
      const Eigen::MatrixXd Mb = B.block(start, start, size, size) * Rb;
      const Eigen::EigenSolver<Eigen::MatrixXd> es(Mb, false);
      for (int r = 0; r < size; ++r) {
        const std::complex<double> mu = es.eigenvalues()[r];
        const double lm = std::log(std::abs(mu)) + log_scale;
        out.eigenvalues.push_back(mu * std::exp(log_scale));
        out.log_moduli.push_back(lm);
      }
    }
    start = j + 1;
  }
  return out;
}

}  // namespace swc::orbits
