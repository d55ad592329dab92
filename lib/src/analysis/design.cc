#include "swc/analysis/design.h"

#include <nlopt.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::analysis {

const char* to_string(DesignAlgorithm a) {
  switch (a) {
    case DesignAlgorithm::Cobyla: return "cobyla";
    case DesignAlgorithm::Bobyqa: return "bobyqa";
    case DesignAlgorithm::Sbplx: return "sbplx";
  }
  return "?";
}

std::optional<DesignAlgorithm> parse_design_algorithm(std::string_view name) {
  for (DesignAlgorithm a :
       {DesignAlgorithm::Cobyla, DesignAlgorithm::Bobyqa, DesignAlgorithm::Sbplx})
    if (name == to_string(a)) return a;
  return std::nullopt;
}

std::string DesignOptions::invalid_reason() const {
  const char* names[3] = {"qbar", "kp", "kd"};
  for (int i = 0; i < 3; ++i) {
    const std::string n = names[i];
    if (!(std::isfinite(lower[i]) && lower[i] > 0.0))
      return n + " lower bound = " + format_double(lower[i]) + " is invalid: expected > 0";
    if (!(std::isfinite(upper[i]) && upper[i] > lower[i]))
      return n + " upper bound = " + format_double(upper[i]) +
             " is invalid: expected > the lower bound " + format_double(lower[i]);
    if (!(std::isfinite(start[i]) && start[i] >= lower[i] && start[i] <= upper[i]))
      return n + " start = " + format_double(start[i]) + " is invalid: expected inside [" +
             format_double(lower[i]) + ", " + format_double(upper[i]) + "]";
  }
  if (!(upper[0] < std::numbers::pi / 4))
    return "qbar upper bound = " + format_double(upper[0]) + " is invalid: expected < pi/4";
  if (!(std::isfinite(tau_max) && tau_max > 0.0))
    return "tau_max = " + format_double(tau_max) + " is invalid: expected tau_max > 0 [N m]";
  if (max_evaluations < 1)
    return "max_evaluations = " + std::to_string(max_evaluations) + " is invalid: expected >= 1";
  if (!(std::isfinite(penalty) && penalty >= 0.0))
    return "penalty = " + format_double(penalty) + " is invalid: expected >= 0";
  if (!(std::isfinite(initial_step) && initial_step > 0.0 && initial_step <= 1.0))
    return "initial_step = " + format_double(initial_step) + " is invalid: expected in (0, 1]";
  try {
    q_frac.validate("q_frac");
    pc.validate("pc");
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  const double runs = static_cast<double>(q_frac.n) * pc.n * max_evaluations;
  if (!(runs <= kMaxGridPoints))
    return "runs = " + format_double(runs) +
           " is invalid: expected q_frac n x pc n x max_evaluations <= 1e7";
  if (!(q_frac.min > -1.0 && q_frac.max < 1.0))
    return "q_frac = " + format_double(q_frac.min <= -1.0 ? q_frac.min : q_frac.max) +
           " is invalid: expected -1 < f < 1";
  return region.invalid_reason();
}

void DesignOptions::validate() const {
  if (const std::string r = invalid_reason(); !r.empty()) throw InvalidArgument(r);
}

DesignEvaluation evaluate_design(const CompassParams& P, double qbar, double kp, double kd,
                                 const DesignOptions& o) {
  CompassSystemConfig cfg;
  cfg.model = P;
  cfg.controller = ControllerKind::SwcPd;
  cfg.reset = ResetKind::Impact;
  cfg.qbar = qbar;
  cfg.gains = {kp, kd};
  std::vector<State4<double>> grid;
  for (int i = 0; i < o.q_frac.n; ++i)
    for (int j = 0; j < o.pc.n; ++j)
      grid.push_back(state_from(P, o.q_frac.at(i) * qbar, o.pc.at(j)));
  const auto r = classify_states(cfg, grid, o.region);
  DesignEvaluation e;
  e.qbar = qbar;
  e.kp = kp;
  e.kd = kd;
  e.counts = count_classes(r);
  e.safe_fraction = e.counts.safe_fraction();
  for (const auto& x : r) e.max_abs_tau = std::max(e.max_abs_tau, x.max_abs_tau);
  e.feasible = e.max_abs_tau <= o.tau_max;
  return e;
}

namespace {

/// RAII for nlopt_opt; every call's return code goes through check().
class Opt {
 public:
  Opt(nlopt_algorithm a, unsigned n) : h_(nlopt_create(a, n)) {
    if (!h_) throw InternalError("nlopt_create failed (out of memory or bad algorithm)");
  }
  ~Opt() { nlopt_destroy(h_); }
  Opt(const Opt&) = delete;
  Opt& operator=(const Opt&) = delete;
  nlopt_opt get() const { return h_; }
  static void check(nlopt_result r, const char* fn) {
    if (r < 0) throw InternalError(std::string(fn) + " failed: " + nlopt_result_to_string(r));
  }

 private:
  nlopt_opt h_;
};

struct Problem {
  nlopt_opt handle = nullptr;  ///< to stop NLopt from inside a callback
  std::exception_ptr error;    ///< the first exception of an evaluation, rethrown after NLopt
  const DesignEvaluator* evaluate;
  const DesignOptions* o;
  std::vector<DesignEvaluation>* history;
  bool constrained;
  // The last evaluation (COBYLA asks for the objective and the constraint at the same point).
  std::array<double, 3> last_x{};
  bool have_last = false;
  DesignEvaluation last;

  std::array<double, 3> unscale(const double* u) const {
    std::array<double, 3> th;
    for (int i = 0; i < 3; ++i)
      th[i] = o->lower[i] + std::clamp(u[i], 0.0, 1.0) * (o->upper[i] - o->lower[i]);
    return th;
  }
  const DesignEvaluation& at(const double* u) {
    const std::array<double, 3> th = unscale(u);
    if (have_last && th == last_x) return last;
    last = (*evaluate)(th[0], th[1], th[2]);
    last.index = static_cast<int>(history->size());
    last.objective =
        constrained
            ? last.safe_fraction
            : last.safe_fraction - o->penalty * std::max(0.0, last.max_abs_tau / o->tau_max - 1.0);
    history->push_back(last);
    last_x = th;
    have_last = true;
    return last;
  }
};

/// Runs f(problem) inside an NLopt callback. NLopt is C: an exception must not unwind through
/// its frames (it would skip NLopt's clean-up and is undefined behaviour). The first exception is
/// stored, NLopt is told to stop (nlopt_force_stop: nlopt_optimize returns NLOPT_FORCED_STOP at
/// its next check), and every later call returns at once without evaluating; optimize_design
/// rethrows the stored exception after nlopt_optimize has returned.
template <class F>
double guarded(void* data, F&& f) noexcept {
  auto* p = static_cast<Problem*>(data);
  if (p->error) return 0.0;
  try {
    return f(*p);
  } catch (...) {
    p->error = std::current_exception();
    nlopt_force_stop(p->handle);
    return 0.0;
  }
}

double objective(unsigned, const double* u, double* grad, void* data) {
  if (grad) return 0.0;  // derivative-free algorithms never ask
  return guarded(data, [&](Problem& p) { return p.at(u).objective; });
}

double torque_constraint(unsigned, const double* u, double* grad, void* data) {
  if (grad) return 0.0;
  return guarded(data, [&](Problem& p) {
    return p.at(u).max_abs_tau / p.o->tau_max - 1.0;  // <= 0
  });
}

}  // namespace

DesignResult optimize_design(const CompassParams& P, const DesignOptions& o) {
  P.validate();
  o.validate();
  return optimize_design(
      o, [&](double qbar, double kp, double kd) { return evaluate_design(P, qbar, kp, kd, o); });
}

DesignResult optimize_design(const DesignOptions& o, const DesignEvaluator& evaluate) {
  o.validate();
  DesignResult res;
  const nlopt_algorithm alg = o.algorithm == DesignAlgorithm::Cobyla   ? NLOPT_LN_COBYLA
                              : o.algorithm == DesignAlgorithm::Bobyqa ? NLOPT_LN_BOBYQA
                                                                       : NLOPT_LN_SBPLX;
  Problem prob;
  prob.evaluate = &evaluate;
  prob.o = &o;
  prob.history = &res.history;
  prob.constrained = o.algorithm == DesignAlgorithm::Cobyla;
  Opt opt(alg, 3);
  prob.handle = opt.get();
  const double lb[3] = {0.0, 0.0, 0.0}, ub[3] = {1.0, 1.0, 1.0};
  Opt::check(nlopt_set_lower_bounds(opt.get(), lb), "nlopt_set_lower_bounds");
  Opt::check(nlopt_set_upper_bounds(opt.get(), ub), "nlopt_set_upper_bounds");
  Opt::check(nlopt_set_max_objective(opt.get(), objective, &prob), "nlopt_set_max_objective");
  if (prob.constrained)
    Opt::check(nlopt_add_inequality_constraint(opt.get(), torque_constraint, &prob, 1e-6),
               "nlopt_add_inequality_constraint");
  Opt::check(nlopt_set_maxeval(opt.get(), o.max_evaluations), "nlopt_set_maxeval");
  Opt::check(nlopt_set_xtol_rel(opt.get(), 1e-3), "nlopt_set_xtol_rel");
  double dx[3] = {o.initial_step, o.initial_step, o.initial_step};
  Opt::check(nlopt_set_initial_step(opt.get(), dx), "nlopt_set_initial_step");
  double u[3];
  for (int i = 0; i < 3; ++i) u[i] = (o.start[i] - o.lower[i]) / (o.upper[i] - o.lower[i]);
  double f = 0.0;
  const nlopt_result rc = nlopt_optimize(opt.get(), u, &f);
  if (prob.error) std::rethrow_exception(prob.error);  // NLopt has returned: safe to unwind now
  res.nlopt_code = static_cast<int>(rc);
  res.status = nlopt_result_to_string(rc);
  std::transform(res.status.begin(), res.status.end(), res.status.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });

  // The best evaluation seen: feasible first, then the largest safe fraction, then the smallest
  // torque.
  const DesignEvaluation* best = nullptr;
  for (const auto& e : res.history) {
    if (!best) {
      best = &e;
      continue;
    }
    const auto key = [](const DesignEvaluation& d) {
      return std::tuple(d.feasible, d.safe_fraction, -d.max_abs_tau);
    };
    if (key(e) > key(*best)) best = &e;
  }
  if (best) {
    res.qbar = best->qbar;
    res.kp = best->kp;
    res.kd = best->kd;
    res.safe_fraction = best->safe_fraction;
    res.max_abs_tau = best->max_abs_tau;
    res.found_feasible = best->feasible;
  }
  res.ok = rc > 0 && res.found_feasible;
  if (rc < 0) res.status = "nlopt failed: " + res.status;
  return res;
}

}  // namespace swc::analysis
