#include "swc/orbits/continuation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::orbits {

const char* to_string(Stability s) {
  switch (s) {
    case Stability::Stable: return "stable";
    case Stability::Unstable: return "unstable";
    case Stability::Neutral: return "neutral";
    case Stability::NotAvailable: return "n/a";
  }
  return "unknown";
}

const char* to_string(PointType t) {
  switch (t) {
    case PointType::Start: return "start";
    case PointType::Regular: return "regular";
    case PointType::End: return "end";
    case PointType::Fold: return "fold";
    case PointType::BranchPoint: return "branch_point";
    case PointType::PeriodDoubling: return "period_doubling";
    case PointType::NeimarkSacker: return "neimark_sacker";
  }
  return "unknown";
}

const char* to_string(Symmetry s) {
  switch (s) {
    case Symmetry::Symmetric: return "symmetric";
    case Symmetry::Antisymmetric: return "antisymmetric";
    case Symmetry::Mixed: return "mixed";
    case Symmetry::NotAvailable: return "n/a";
  }
  return "unknown";
}

const char* to_string(CorrectorStatus s) {
  switch (s) {
    case CorrectorStatus::Converged: return "converged";
    case CorrectorStatus::NoConvergence: return "no_convergence";
    case CorrectorStatus::Diverged: return "diverged";
    case CorrectorStatus::SingularJacobian: return "singular_jacobian";
    case CorrectorStatus::EvalFailure: return "eval_failure";
    case CorrectorStatus::TangentTurned: return "tangent_turned";
    case CorrectorStatus::NoTangent: return "no_tangent";
    case CorrectorStatus::NotAPeriodDoubling: return "not_a_period_doubling";
    case CorrectorStatus::StartFailure: return "start_failure";
  }
  return "unknown";
}

std::string status_text(CorrectorStatus s, const std::string& failure) {
  if (s == CorrectorStatus::EvalFailure) return std::string(to_string(s)) + ": " + failure;
  if (s == CorrectorStatus::StartFailure && !failure.empty()) return failure;
  return to_string(s);
}

const char* to_string(BranchStatus s) {
  switch (s) {
    case BranchStatus::ReachedBound: return "reached_bound";
    case BranchStatus::MaxPoints: return "max_points";
    case BranchStatus::CorrectorFailure: return "corrector_failure";
    case BranchStatus::StartFailure: return "start_failure";
    case BranchStatus::SwitchFailure: return "switch_failure";
  }
  return "unknown";
}

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using cplx = std::complex<double>;

bool finite(const VectorXd& v) {
  return v.allFinite();
}

int sgn(double v) {
  return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}

struct Ctx {
  const ContinuationProblem& p;
  const ContinuationOptions& o;
  int* evals;
};

ContinuationEval evaluate(const Ctx& c, const VectorXd& x, double mu) {
  ++*c.evals;
  ContinuationEval e = c.p.eval(x, mu);
  if (!e.ok()) return e;
  const int n = c.p.n;
  SWC_CHECK(e.G.size() == n && e.Gx.rows() == n && e.Gx.cols() == n && e.Gmu.size() == n,
            "continuation: eval returned sizes that do not match n = " + std::to_string(n));
  if (!finite(e.G) || !e.Gx.allFinite() || !finite(e.Gmu)) e.failure = "non_finite_residual";
  return e;
}

MatrixXd jac(const ContinuationEval& e) {
  const int n = static_cast<int>(e.G.size());
  MatrixXd J(n, n + 1);
  J.leftCols(n) = e.Gx;
  J.col(n) = e.Gmu;
  return J;
}

/// Unit null vector of [Gx Gmu]; oriented by prev (prev . t > 0) when given.
bool tangent_of(const ContinuationEval& e, const VectorXd* prev, VectorXd* t) {
  const MatrixXd J = jac(e);
  const int n = static_cast<int>(J.rows());
  if (prev) {
    MatrixXd A(n + 1, n + 1);
    A.topRows(n) = J;
    A.row(n) = prev->transpose();
    VectorXd rhs = VectorXd::Zero(n + 1);
    rhs[n] = 1.0;
    *t = A.fullPivLu().solve(rhs);
  } else {
    Eigen::JacobiSVD<MatrixXd> svd(J, Eigen::ComputeFullV);
    *t = svd.matrixV().col(n);
  }
  const double nt = t->norm();
  if (!(nt > 0.0) || !std::isfinite(nt)) return false;
  *t /= nt;
  return true;
}

struct Corr {
  bool ok = false;
  VectorXd y;
  ContinuationEval e;
  int iterations = 0;
  double residual = std::numeric_limits<double>::infinity();
  CorrectorStatus status = CorrectorStatus::NoConvergence;
  std::string failure;  ///< EvalFailure: the evaluation's failure
};

/// Newton on G = 0, ta . (y - ya) = sigma, from ya + sigma ta (or from y_start when given).
Corr correct(const Ctx& c, const VectorXd& ya, const VectorXd& ta, double sigma,
             const VectorXd* y_start = nullptr) {
  const int n = c.p.n;
  Corr r;
  r.y = y_start ? *y_start : VectorXd(ya + sigma * ta);
  double last_step = std::numeric_limits<double>::infinity(), res_prev = 0.0;
  for (int it = 0;; ++it) {
    r.e = evaluate(c, r.y.head(n), r.y[n]);
    r.iterations = it;
    if (!r.e.ok()) {
      r.status = CorrectorStatus::EvalFailure;
      r.failure = r.e.failure;
      return r;
    }
    r.residual = r.e.G.norm();
    const double cres = ta.dot(r.y - ya) - sigma;
    if (r.residual <= c.o.residual_tol && std::abs(cres) <= c.o.step_tol &&
        (it > 0 ? last_step <= c.o.step_tol : r.residual <= 1e-3 * c.o.residual_tol)) {
      r.ok = true;
      r.status = CorrectorStatus::Converged;
      return r;
    }
    if (it >= c.o.max_newton) {
      r.status = CorrectorStatus::NoConvergence;
      return r;
    }
    if (it > 1 && r.residual > 1e2 * res_prev && r.residual > 1e-6) {
      r.status = CorrectorStatus::Diverged;
      return r;
    }
    res_prev = r.residual;
    MatrixXd A(n + 1, n + 1);
    A.topRows(n) = jac(r.e);
    A.row(n) = ta.transpose();
    VectorXd b(n + 1);
    b.head(n) = -r.e.G;
    b[n] = -cres;
    const VectorXd dy = A.fullPivLu().solve(b);
    if (!finite(dy)) {
      r.status = CorrectorStatus::SingularJacobian;
      return r;
    }
    r.y += dy;
    last_step = dy.lpNorm<Eigen::Infinity>();
  }
}

/// Newton on G(x, mu) = 0 in x alone.
Corr correct_fixed_mu(const Ctx& c, const VectorXd& x0, double mu) {
  const int n = c.p.n;
  Corr r;
  r.y.resize(n + 1);
  r.y.head(n) = x0;
  r.y[n] = mu;
  double last_step = std::numeric_limits<double>::infinity(), res_prev = 0.0;
  for (int it = 0;; ++it) {
    r.e = evaluate(c, r.y.head(n), mu);
    r.iterations = it;
    if (!r.e.ok()) {
      r.status = CorrectorStatus::EvalFailure;
      r.failure = r.e.failure;
      return r;
    }
    r.residual = r.e.G.norm();
    if (r.residual <= c.o.residual_tol &&
        (it > 0 ? last_step <= c.o.step_tol : r.residual <= 1e-3 * c.o.residual_tol)) {
      r.ok = true;
      r.status = CorrectorStatus::Converged;
      return r;
    }
    if (it >= c.o.max_newton + 10) {
      r.status = CorrectorStatus::NoConvergence;
      return r;
    }
    if (it > 2 && r.residual > 1e2 * res_prev && r.residual > 1e-6) {
      r.status = CorrectorStatus::Diverged;
      return r;
    }
    res_prev = r.residual;
    const VectorXd dx = r.e.Gx.fullPivLu().solve(-r.e.G);
    if (!finite(dx)) {
      r.status = CorrectorStatus::SingularJacobian;
      return r;
    }
    r.y.head(n) += dx;
    last_step = dx.lpNorm<Eigen::Infinity>();
  }
}

double psi_pd_of(const std::vector<cplx>& nt) {
  cplx v = 1.0;
  for (const auto& l : nt) v *= 1.0 + l;
  return v.real();
}
double psi_ns_of(const std::vector<cplx>& nt) {
  cplx v = 1.0;
  for (std::size_t i = 0; i < nt.size(); ++i)
    for (std::size_t j = i + 1; j < nt.size(); ++j) v *= nt[i] * nt[j] - 1.0;
  return v.real();
}

/// Fills a BranchPoint from a converged y, its evaluation and its tangent.
BranchPoint make_point(const Ctx& c, const VectorXd& y, const ContinuationEval& e,
                       const VectorXd& t, int iterations) {
  const int n = c.p.n;
  BranchPoint b;
  b.x = y.head(n);
  b.mu = y[n];
  b.state = e.state.size() > 0 ? e.state : b.x;
  b.period = e.period;
  b.tangent = t;
  b.residual = e.G.norm();
  b.map_residual = std::isfinite(e.map_residual) ? e.map_residual : b.residual;
  b.iterations = iterations;
  b.psi_lp = t[n];
  MatrixXd A(n + 1, n + 1);
  A.topRows(n) = jac(e);
  A.row(n) = t.transpose();
  b.psi_bp = A.partialPivLu().determinant();
  if (e.DS.size() > 0) {
    b.multipliers = sorted_multipliers(e.DS);
    const auto nt = nontrivial_multipliers(b.multipliers, c.p.trivial_multipliers);
    b.stability = stability_of(nt, c.o.multiplier_tol);
    b.psi_pd = nt.empty() ? std::numeric_limits<double>::quiet_NaN() : psi_pd_of(nt);
    b.psi_ns = nt.size() < 2 ? std::numeric_limits<double>::quiet_NaN() : psi_ns_of(nt);
  } else {
    b.stability = Stability::NotAvailable;
    b.psi_pd = b.psi_ns = std::numeric_limits<double>::quiet_NaN();
  }
  return b;
}

VectorXd yvec(const BranchPoint& b) {
  VectorXd y(b.x.size() + 1);
  y.head(b.x.size()) = b.x;
  y[b.x.size()] = b.mu;
  return y;
}

double psi(const BranchPoint& b, int kind) {
  switch (kind) {
    case 0: return b.psi_bp;
    case 1: return b.psi_lp;
    case 2: return b.psi_pd;
    default: return b.psi_ns;
  }
}
PointType kind_type(int kind) {
  static const PointType types[] = {PointType::BranchPoint, PointType::Fold,
                                    PointType::PeriodDoubling, PointType::NeimarkSacker};
  return types[kind];
}

Symmetry symmetry_of(const MatrixXd& R, const VectorXd& phi) {
  if (R.rows() != phi.size() || phi.size() == 0) return Symmetry::NotAvailable;
  const VectorXd u = phi / phi.norm();
  const double s = (R * u - u).norm(), a = (R * u + u).norm();
  if (s <= 1e-4) return Symmetry::Symmetric;
  if (a <= 1e-4) return Symmetry::Antisymmetric;
  return Symmetry::Mixed;
}

/// Locates the zero of test function `kind` between a and b (b corrected from a with sigma_b).
bool locate(const Ctx& c, const BranchPoint& a, const BranchPoint& b, double sigma_b, int kind,
            SpecialPoint* sp) {
  const VectorXd ya = yvec(a);
  const VectorXd& ta = a.tangent;
  double lo = 0.0, hi = sigma_b, flo = psi(a, kind), fhi = psi(b, kind);
  BranchPoint plo = a, phi_ = b;
  int side = 0, solves = 0;
  double w_prev = std::abs(hi - lo) * 2.0;
  const auto accuracy = [&]() {
    const double w = std::abs(hi - lo);
    return std::max(std::abs(phi_.mu - plo.mu),
                    std::max(std::abs(plo.tangent[c.p.n]), std::abs(phi_.tangent[c.p.n])) * w);
  };
  bool located = false;
  for (int it = 0; it < c.o.max_location_iterations; ++it) {
    if (accuracy() <= c.o.location_tol || std::abs(hi - lo) <= 1e-15 * std::abs(sigma_b)) {
      located = true;
      break;
    }
    const double w = hi - lo;
    double s = hi - fhi * (hi - lo) / (fhi - flo);
    const bool bisect = !std::isfinite(s) || (it % 3 == 2 && std::abs(w) > 0.5 * w_prev);
    if (bisect || std::abs(s - lo) < 1e-3 * std::abs(w) || std::abs(hi - s) < 1e-3 * std::abs(w))
      s = 0.5 * (lo + hi);
    if (it % 3 == 2) w_prev = std::abs(w);
    Corr r = correct(c, ya, ta, s);
    ++solves;
    if (!r.ok) {
      s = 0.5 * (lo + hi);
      r = correct(c, ya, ta, s);
      ++solves;
      if (!r.ok) break;
    }
    VectorXd t;
    if (!tangent_of(r.e, &ta, &t)) break;
    BranchPoint pc = make_point(c, r.y, r.e, t, r.iterations);
    const double fc = psi(pc, kind);
    if (!std::isfinite(fc)) break;
    if (fc == 0.0) {
      plo = phi_ = pc;
      lo = hi = s;
      located = true;
      break;
    }
    if (sgn(fc) == sgn(flo)) {
      lo = s;
      flo = fc;
      plo = pc;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = s;
      fhi = fc;
      phi_ = pc;
      if (side == +1) flo *= 0.5;
      side = +1;
    }
  }
  sp->type = kind_type(kind);
  sp->point = std::abs(psi(plo, kind)) <= std::abs(psi(phi_, kind)) ? plo : phi_;
  sp->point.type = sp->type;
  sp->accuracy = accuracy();
  sp->iterations = solves;
  sp->located = located;
  return true;
}

/// Fills crossing multipliers, null vector and symmetry; false if the special point is rejected.
bool classify(const Ctx& c, SpecialPoint* sp, ContinuationResult* res) {
  const BranchPoint& q = sp->point;
  const auto nt = nontrivial_multipliers(q.multipliers, c.p.trivial_multipliers);
  const double tol = c.o.multiplier_tol;
  const auto nearest = [&](cplx target) {
    int best = -1;
    for (int i = 0; i < static_cast<int>(nt.size()); ++i)
      if (best < 0 || std::abs(nt[i] - target) < std::abs(nt[best] - target)) best = i;
    return best;
  };
  if (sp->type == PointType::PeriodDoubling) {
    const int i = nearest(-1.0);
    if (i < 0 || std::abs(nt[i] + 1.0) > tol) {
      ++res->rejected_special;
      return false;
    }
    sp->crossing = {nt[i]};
  } else if (sp->type == PointType::NeimarkSacker) {
    int best = -1;
    for (int i = 0; i < static_cast<int>(nt.size()); ++i)
      if (nt[i].imag() > tol &&
          (best < 0 || std::abs(std::abs(nt[i]) - 1.0) < std::abs(std::abs(nt[best]) - 1.0)))
        best = i;
    if (best < 0 || std::abs(std::abs(nt[best]) - 1.0) > tol) {
      ++res->neutral_saddles;
      return false;
    }
    sp->crossing = {nt[best], std::conj(nt[best])};
  } else {
    const int i = nearest(1.0);
    if (i >= 0) sp->crossing = {nt[i]};
  }
  // Null vector / critical eigenvector (x part).
  Ctx cc = c;
  const ContinuationEval e = evaluate(cc, q.x, q.mu);
  if (!e.ok()) return true;
  if (sp->type == PointType::PeriodDoubling && e.DS.size() > 0) {
    Eigen::EigenSolver<MatrixXd> es(e.DS);
    int best = 0;
    for (int i = 1; i < es.eigenvalues().size(); ++i)
      if (std::abs(es.eigenvalues()[i] + 1.0) < std::abs(es.eigenvalues()[best] + 1.0)) best = i;
    VectorXd v = es.eigenvectors().col(best).real();
    if (v.norm() > 0.0) v /= v.norm();
    // orient: largest component positive (a reproducible sign)
    Eigen::Index imax = 0;
    v.cwiseAbs().maxCoeff(&imax);
    if (v[imax] < 0.0) v = -v;
    sp->null_vector = v;
    sp->symmetry = symmetry_of(c.p.reversor, v);
  } else if (sp->type == PointType::BranchPoint || sp->type == PointType::Fold) {
    Eigen::JacobiSVD<MatrixXd> svd(e.Gx, Eigen::ComputeFullV);
    sp->null_vector = svd.matrixV().col(c.p.n - 1);
    if (sp->type == PointType::BranchPoint)
      sp->symmetry = symmetry_of(c.p.reversor, sp->null_vector);
  }
  return true;
}

void check_problem(const ContinuationProblem& p) {
  require(p.n >= 1, "problem.n", p.n, "n >= 1 unknowns");
  if (!p.eval) throw InvalidArgument("continuation problem: no eval function");
}

}  // namespace

std::string ContinuationOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const std::string& what) {
    return std::string(name) + " = " + format_double(v) + " is invalid: expected " + what;
  };
  if (std::isnan(mu_min) || std::isnan(mu_max) || !(mu_min < mu_max))
    return bad("mu_min", mu_min, "mu_min < mu_max = " + format_double(mu_max));
  if (direction != 1 && direction != -1) return bad("direction", direction, "+1 or -1");
  if (!(ds_initial > 0.0) || !std::isfinite(ds_initial)) return bad("ds", ds_initial, "ds > 0");
  if (!(ds_min > 0.0) || !(ds_min <= ds_initial))
    return bad("ds_min", ds_min, "0 < ds_min <= ds = " + format_double(ds_initial));
  if (!(ds_max >= ds_initial) || !std::isfinite(ds_max))
    return bad("ds_max", ds_max, "ds_max >= ds = " + format_double(ds_initial));
  if (!(grow >= 1.0) || !std::isfinite(grow)) return bad("grow", grow, "grow >= 1");
  if (easy_iterations < 0) return bad("easy_iterations", easy_iterations, ">= 0");
  if (max_points < 2) return bad("max_points", max_points, "max_points >= 2");
  if (max_newton < 1) return bad("max_newton", max_newton, "max_newton >= 1");
  if (!(residual_tol > 0.0)) return bad("residual_tol", residual_tol, "residual_tol > 0");
  if (!(step_tol > 0.0)) return bad("step_tol", step_tol, "step_tol > 0");
  if (!(max_turn_deg > 0.0 && max_turn_deg <= 180.0))
    return bad("max_turn_deg", max_turn_deg, "0 < max_turn_deg <= 180");
  if (!(location_tol > 0.0)) return bad("location_tol", location_tol, "location_tol > 0");
  if (max_location_iterations < 1)
    return bad("max_location_iterations", max_location_iterations, ">= 1");
  if (!(multiplier_tol > 0.0 && multiplier_tol < 1.0))
    return bad("multiplier_tol", multiplier_tol, "0 < multiplier_tol < 1");
  if (!(switch_amplitude > 0.0) || !std::isfinite(switch_amplitude))
    return bad("switch_amplitude", switch_amplitude, "switch_amplitude > 0");
  return {};
}

void ContinuationOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument(why);
}

bool ContinuationResult::any_converged() const {
  return std::any_of(points.begin(), points.end(),
                     [](const BranchPoint& p) { return p.converged(); });
}

std::vector<cplx> sorted_multipliers(const Eigen::MatrixXd& DS) {
  std::vector<cplx> v;
  if (DS.size() == 0) return v;
  Eigen::EigenSolver<MatrixXd> es(DS, false);
  for (int i = 0; i < es.eigenvalues().size(); ++i) v.push_back(es.eigenvalues()[i]);
  std::sort(v.begin(), v.end(), [](const cplx& a, const cplx& b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) > std::abs(b);
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  return v;
}

std::vector<cplx> nontrivial_multipliers(const std::vector<cplx>& all,
                                         const std::vector<double>& trivial) {
  std::vector<cplx> v = all;
  for (double t : trivial) {
    if (v.empty()) break;
    auto it = std::min_element(v.begin(), v.end(), [&](const cplx& a, const cplx& b) {
      return std::abs(a - t) < std::abs(b - t);
    });
    v.erase(it);
  }
  return v;
}

Stability stability_of(const std::vector<cplx>& nt, double tol) {
  bool any_out = false, all_in = true;
  for (const auto& l : nt) {
    if (std::abs(l) > 1.0 + tol) any_out = true;
    if (!(std::abs(l) < 1.0 - tol)) all_in = false;
  }
  if (any_out) return Stability::Unstable;
  if (all_in && !nt.empty()) return Stability::Stable;
  return Stability::Neutral;
}

BranchPoint correct_at_fixed_parameter(const ContinuationProblem& p, const Eigen::VectorXd& x0,
                                       double mu, const ContinuationOptions& opt, int direction) {
  check_problem(p);
  require(x0.size() == p.n, "x0 size", static_cast<double>(x0.size()),
          "the problem's n = " + std::to_string(p.n));
  int evals = 0;
  const Ctx c{p, opt, &evals};
  Corr r = correct_fixed_mu(c, x0, mu);
  BranchPoint b;
  if (!r.ok) {
    b.x = r.y.head(p.n);
    b.mu = mu;
    b.state = r.e.state.size() > 0 ? r.e.state : b.x;
    b.status = r.status;
    b.failure = r.failure;
    b.residual = r.residual;
    b.iterations = r.iterations;
    b.type = PointType::Start;
    return b;
  }
  VectorXd t;
  if (!tangent_of(r.e, nullptr, &t)) {
    b.x = r.y.head(p.n);
    b.mu = mu;
    b.state = r.e.state.size() > 0 ? r.e.state : b.x;
    b.status = CorrectorStatus::NoTangent;
    b.type = PointType::Start;
    return b;
  }
  if ((direction > 0 && t[p.n] < 0.0) || (direction < 0 && t[p.n] > 0.0) ||
      (direction == 0 && t[p.n] < 0.0))
    t = -t;
  b = make_point(c, r.y, r.e, t, r.iterations);
  b.type = PointType::Start;
  return b;
}

ContinuationResult continue_from_point(const ContinuationProblem& p, const BranchPoint& start,
                                       const Eigen::VectorXd& tangent,
                                       const ContinuationOptions& opt) {
  opt.validate();
  check_problem(p);
  require(tangent.size() == p.n + 1, "tangent size", static_cast<double>(tangent.size()),
          "n + 1 = " + std::to_string(p.n + 1));
  const auto t0 = std::chrono::steady_clock::now();
  ContinuationResult res;
  const Ctx c{p, opt, &res.evaluations};
  BranchPoint a = start;
  a.tangent = tangent / tangent.norm();
  a.type = PointType::Start;
  res.points.push_back(a);
  double ds = opt.ds_initial;
  const double cos_turn = std::cos(opt.max_turn_deg * std::numbers::pi / 180.0);
  res.status = BranchStatus::MaxPoints;
  while (static_cast<int>(res.points.size()) < opt.max_points) {
    const VectorXd ya = yvec(a);
    Corr r = correct(c, ya, a.tangent, ds);
    VectorXd t;
    bool ok = r.ok && tangent_of(r.e, &a.tangent, &t);
    if (ok && t.dot(a.tangent) < cos_turn) {
      ok = false;
      r.status = CorrectorStatus::TangentTurned;
    }
    if (!ok) {
      ++res.corrector_failures;
      ds *= 0.5;
      if (ds < opt.ds_min) {
        BranchPoint f;
        f.x = r.y.head(p.n);
        f.mu = r.y[p.n];
        f.state = r.e.state.size() > 0 ? r.e.state : f.x;
        f.status = r.status;
        f.failure = r.failure;
        f.residual = r.residual;
        f.iterations = r.iterations;
        f.type = PointType::End;
        f.arclength = a.arclength + ds * 2.0;
        res.points.push_back(f);
        res.status = BranchStatus::CorrectorFailure;
        res.message = "the corrector failed with ds < ds_min = " + format_double(opt.ds_min) +
                      " after mu = " + format_double(a.mu) + ": " + f.status_text();
        break;
      }
      continue;
    }
    BranchPoint b = make_point(c, r.y, r.e, t, r.iterations);
    double sigma_b = ds;
    bool at_bound = false;
    if (b.mu > opt.mu_max || b.mu < opt.mu_min) {
      const double bound = b.mu > opt.mu_max ? opt.mu_max : opt.mu_min;
      const double f = (bound - a.mu) / (b.mu - a.mu);
      const VectorXd xg = a.x + f * (b.x - a.x);
      Corr rb = correct_fixed_mu(c, xg, bound);
      VectorXd tb;
      if (rb.ok && tangent_of(rb.e, &a.tangent, &tb)) {
        b = make_point(c, rb.y, rb.e, tb, rb.iterations);
        sigma_b = a.tangent.dot(rb.y - ya);
      }
      at_bound = true;
    }
    b.arclength = a.arclength + (yvec(b) - ya).norm();
    if (opt.detect) {
      std::vector<std::pair<double, SpecialPoint>> found;
      bool bp_changed = false;
      for (int kind = 0; kind < 4; ++kind) {
        const double fa = psi(a, kind), fb = psi(b, kind);
        if (!std::isfinite(fa) || !std::isfinite(fb) || sgn(fa) * sgn(fb) >= 0) continue;
        if (kind == 0) bp_changed = true;
        if (kind == 1 && bp_changed) continue;
        SpecialPoint sp;
        locate(c, a, b, sigma_b, kind, &sp);
        if (!classify(c, &sp, &res)) continue;
        sp.index = static_cast<int>(res.points.size()) - 1;
        sp.point.arclength = a.arclength + (yvec(sp.point) - ya).norm();
        found.emplace_back(a.tangent.dot(yvec(sp.point) - ya), sp);
      }
      std::sort(found.begin(), found.end(),
                [](const auto& u, const auto& v) { return u.first < v.first; });
      for (auto& f : found) {
        res.special.push_back(f.second);
        res.points.push_back(f.second.point);
      }
    }
    b.type = at_bound ? PointType::End : PointType::Regular;
    res.points.push_back(b);
    a = b;
    if (at_bound) {
      res.status = BranchStatus::ReachedBound;
      break;
    }
    if (r.iterations <= opt.easy_iterations) ds = std::min(ds * opt.grow, opt.ds_max);
  }
  if (res.status == BranchStatus::MaxPoints) res.points.back().type = PointType::End;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

ContinuationResult continue_branch(const ContinuationProblem& p, const Eigen::VectorXd& x0,
                                   double mu0, const ContinuationOptions& opt,
                                   const Eigen::VectorXd* tangent0) {
  opt.validate();
  check_problem(p);
  const auto t0 = std::chrono::steady_clock::now();
  BranchPoint s = correct_at_fixed_parameter(p, x0, mu0, opt, opt.direction);
  if (!s.converged()) {
    ContinuationResult res;
    res.points.push_back(s);
    res.status = BranchStatus::StartFailure;
    res.message = "the start did not converge at " + p.param_name + " = " + format_double(mu0) +
                  ": " + s.status_text() + " (residual " + format_double(s.residual) + ")";
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }
  const VectorXd t = tangent0 ? *tangent0 : s.tangent;
  ContinuationResult res = continue_from_point(p, s, t, opt);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

namespace {

SwitchResult finish_switch(const Ctx& c, const Corr& r, const VectorXd& dir,
                           const VectorXd& y_special) {
  SwitchResult s;
  s.status = r.status;
  s.failure = r.failure;
  if (!r.ok) return s;
  VectorXd t;
  if (!tangent_of(r.e, nullptr, &t)) {
    s.status = CorrectorStatus::NoTangent;
    return s;
  }
  // Orient away from the special point along the switching direction.
  if (t.dot(dir) < 0.0) t = -t;
  s.start = make_point(c, r.y, r.e, t, r.iterations);
  s.start.type = PointType::Start;
  s.tangent = t;
  s.distance = (r.y.head(c.p.n) - y_special.head(c.p.n)).norm();
  s.ok = true;
  return s;
}

}  // namespace

SwitchResult switch_at_period_doubling(const ContinuationProblem& doubled, const SpecialPoint& pd,
                                       const ContinuationOptions& opt) {
  opt.validate();
  check_problem(doubled);
  int evals = 0;
  const Ctx c{doubled, opt, &evals};
  SwitchResult s;
  if (pd.type != PointType::PeriodDoubling || pd.null_vector.size() != doubled.n) {
    s.status = CorrectorStatus::NotAPeriodDoubling;
    return s;
  }
  const VectorXd ya = yvec(pd.point);
  VectorXd dir = VectorXd::Zero(doubled.n + 1);
  dir.head(doubled.n) = pd.null_vector / pd.null_vector.norm();
  const Corr r = correct(c, ya, dir, opt.switch_amplitude);
  return finish_switch(c, r, dir, ya);
}

SwitchResult switch_at_branch_point(const ContinuationProblem& p, const SpecialPoint& bp,
                                    const ContinuationOptions& opt) {
  opt.validate();
  check_problem(p);
  int evals = 0;
  const Ctx c{p, opt, &evals};
  SwitchResult s;
  const ContinuationEval e = evaluate(c, bp.point.x, bp.point.mu);
  if (!e.ok()) {
    s.status = CorrectorStatus::EvalFailure;
    s.failure = e.failure;
    return s;
  }
  Eigen::JacobiSVD<MatrixXd> svd(jac(e), Eigen::ComputeFullV);
  const MatrixXd V2 = svd.matrixV().rightCols(2);
  const Eigen::Vector2d cc = V2.transpose() * bp.point.tangent;
  VectorXd dir = V2 * Eigen::Vector2d(-cc[1], cc[0]);
  dir /= dir.norm();
  const VectorXd ya = yvec(bp.point);
  const Corr r = correct(c, ya, dir, opt.switch_amplitude);
  return finish_switch(c, r, dir, ya);
}

}  // namespace swc::orbits
