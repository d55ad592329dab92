// Event and return-map Jacobians by CVODES forward sensitivities (swc/orbits/section_sensitivity.h)
// on the one CVODES event loop (integrate/cvodes_event_loop.h): each flow is one loop run with
// sensitivities on that stops before the first event.
#include "swc/orbits/section_sensitivity.h"

#include <cmath>
#include <string>
#include <vector>

#include "../integrate/cvodes_event_loop.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::orbits {

const char* to_string(SensitivityStatus s) {
  switch (s) {
    case SensitivityStatus::Ok: return "ok";
    case SensitivityStatus::Terminal: return "terminal";
    case SensitivityStatus::OtherGuard: return "other_guard";
    case SensitivityStatus::EventAtStart: return "event_at_start";
    case SensitivityStatus::NoEvent: return "no_event";
    case SensitivityStatus::MaxSteps: return "max_steps";
    case SensitivityStatus::StepSizeUnderflow: return "step_size_underflow";
    case SensitivityStatus::NonFinite: return "non_finite";
    case SensitivityStatus::Grazing: return "grazing";
    case SensitivityStatus::SolverFailure: return "solver_failure";
  }
  return "unknown";
}

std::string SensitivityOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (!(rtol > 0.0 && rtol < 1.0)) return bad("rtol", rtol, "0 < rtol < 1");
  if (!(atol > 0.0 && std::isfinite(atol))) return bad("atol", atol, "atol > 0");
  if (!(t_max > 0.0 && std::isfinite(t_max))) return bad("t_max", t_max, "t_max > 0");
  if (max_steps < 1) return bad("max_steps", static_cast<double>(max_steps), "max_steps >= 1");
  if (!(h_min > 0.0 && h_min < 1e-3)) return bad("h_min", h_min, "0 < h_min < 1e-3");
  if (!(event_time_tol > 0.0 && event_time_tol < 1e-3))
    return bad("event_time_tol", event_time_tol, "0 < event_time_tol < 1e-3 [s]");
  return {};
}

void SensitivityOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("SensitivityOptions: " + why);
}

namespace sensitivity_detail {
namespace {

bool all_finite(const double* p, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(p[k])) return false;
  return true;
}

SensitivityStatus status_of(Termination t) {
  switch (t) {
    case Termination::ReachedTEnd: return SensitivityStatus::NoEvent;
    case Termination::MaxSteps: return SensitivityStatus::MaxSteps;
    case Termination::StepSizeUnderflow: return SensitivityStatus::StepSizeUnderflow;
    case Termination::NonFiniteState: return SensitivityStatus::NonFinite;
    default: return SensitivityStatus::SolverFailure;
  }
}

}  // namespace

Erased event_jacobian(const ErasedSystem& sys, double t0, const double* x0, int just_fired,
                      const double* s0, const SensitivityOptions& opt) {
  opt.validate();
  IntegratorOptions io;
  io.backend = Backend::Cvodes;
  io.t_end = t0 + opt.t_max;
  io.rtol = opt.rtol;
  io.atol = opt.atol;
  io.h_min = opt.h_min;
  io.max_steps = opt.max_steps;
  io.event_time_tol = opt.event_time_tol;
  io.record_trajectory = false;
  io.record_events = false;
  cvodes_detail::LoopOptions lo;
  lo.method = opt.method;
  lo.sensitivities = true;
  lo.just_fired = just_fired;
  lo.stop_at_event = true;
  const std::size_t nn = static_cast<std::size_t>(sys.dim) * sys.dim;
  if (s0 != nullptr) lo.s0.assign(s0, s0 + nn);
  cvodes_detail::LoopResult r = cvodes_detail::event_loop(sys, t0, x0, io, lo);

  Erased e;
  e.x = std::move(r.x_final);
  e.t = r.t_final;
  e.period = r.t_final - t0;
  e.steps = r.steps;
  e.rejected_steps = r.rejected_steps;
  e.rhs_evaluations = r.rhs_evaluations;
  e.sens_rhs_evaluations = r.sens_rhs_evaluations;
  e.skipped_crossings = r.skipped_crossings;
  e.guard = r.stop_guard;
  if (r.stop_guard < 0) {
    e.status = status_of(r.termination);
    e.message = "event_jacobian_cvodes: " + r.message;
    return e;
  }
  const GuardSpec& g = sys.specs[r.stop_guard];
  if (r.stopped_at_start) {
    e.status = SensitivityStatus::EventAtStart;
    e.message = "event_jacobian_cvodes: guard '" + g.name +
                "' fires at the segment start t = " + format_double(r.t_final);
  } else if (g.action == GuardAction::Terminate) {
    e.status = SensitivityStatus::Terminal;
    e.message = "event_jacobian_cvodes: terminal " + r.message;
  } else if (!r.sensitivity_ok) {
    e.status = SensitivityStatus::Grazing;
    e.message = "event_jacobian_cvodes: " + r.sensitivity_message;
  } else {
    e.jacobian = std::move(r.sensitivity);
  }
  return e;
}

Erased section_jacobian(const ErasedSystem& sys, const double* x, int guard, int k,
                        const SensitivityOptions& opt) {
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 events");
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.specs[guard].action == GuardAction::Reset, "guard", guard, "a reset guard");
  const int n = sys.dim;
  for (int i = 0; i < n; ++i) require_finite("x[" + std::to_string(i) + "]", x[i]);
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  std::vector<double> xc(x, x + n), xp(n), rx(nn), rt(n), s0(nn);
  std::vector<double> jac(nn, 0.0);  // dP^j/dx so far
  for (int i = 0; i < n; ++i) jac[i + n * i] = 1.0;
  Erased out;
  double t = 0.0;
  for (int j = 0; j < k; ++j) {
    sys.reset(guard, t, xc.data(), xp.data());
    sys.reset_jacobian(guard, t, xc.data(), rx.data(), rt.data());
    const std::string which =
        k > 1 ? " (event " + std::to_string(j + 1) + " of " + std::to_string(k) + ")" : "";
    if (!all_finite(xp.data(), n) || !all_finite(rx.data(), n * n)) {
      out.status = SensitivityStatus::NonFinite;
      out.message = "section_jacobian_cvodes: the reset of guard '" + sys.specs[guard].name +
                    "' is not finite" + which;
      out.x = xc;
      return out;
    }
    // S(t) = dR/dx dP^j/dx: the flow starts from the reset of the previous event state.
    for (int c = 0; c < n; ++c)
      for (int r = 0; r < n; ++r) {
        double v = 0.0;
        for (int q = 0; q < n; ++q) v += rx[r + n * q] * jac[q + n * c];
        s0[r + n * c] = v;
      }
    Erased ev = event_jacobian(sys, t, xp.data(), guard, s0.data(), opt);
    out.steps += ev.steps;
    out.rejected_steps += ev.rejected_steps;
    out.rhs_evaluations += ev.rhs_evaluations;
    out.sens_rhs_evaluations += ev.sens_rhs_evaluations;
    out.skipped_crossings += ev.skipped_crossings;
    out.period += ev.period;
    out.guard = ev.guard;
    out.t = ev.t;
    xc = ev.x;
    if (ev.status == SensitivityStatus::Ok && ev.guard != guard) {
      ev.status = SensitivityStatus::OtherGuard;
      ev.message = "section_jacobian_cvodes: guard '" + sys.specs[ev.guard].name +
                   "' fired instead of '" + sys.specs[guard].name + "'";
    }
    if (ev.status != SensitivityStatus::Ok) {
      out.status = ev.status;
      out.message = ev.message + which;
      out.x = xc;
      return out;
    }
    jac = std::move(ev.jacobian);
    t = ev.t;
  }
  out.x = xc;
  out.jacobian = std::move(jac);
  return out;
}

}  // namespace sensitivity_detail
}  // namespace swc::orbits
