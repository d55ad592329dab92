// CVODES forward sensitivities of the compass stride map (swc/orbits/stride_sensitivity.h): a thin
// wrapper over the generic route of orbits/section_sensitivity.h on the passive CompassSystem, so
// the CVODES event loop and its sensitivities exist once (integrate/cvodes_event_loop.h).
#include "swc/orbits/stride_sensitivity.h"

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/erased_system.h"
#include "swc/models/compass_impact.h"

namespace swc::orbits {
namespace {

using Jet4 = ceres::Jet<double, 4>;

/// The 4 x 4 Jacobian of a map State4 -> State4 at x, from one Jet run.
template <class Fn>
Eigen::Matrix4d jacobian4(const Fn& fn, const State4<double>& x) {
  State4<Jet4> xj;
  for (int k = 0; k < 4; ++k) xj[k] = Jet4(x[k], k);
  const State4<Jet4> y = fn(xj);
  Eigen::Matrix4d J;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) J(i, j) = y[i].v[j];
  return J;
}

StrideStatus stride_status(SensitivityStatus s) {
  switch (s) {
    case SensitivityStatus::Ok: return StrideStatus::Ok;
    case SensitivityStatus::Terminal: return StrideStatus::Fell;
    case SensitivityStatus::NoEvent: return StrideStatus::NoTouchdown;
    default: return StrideStatus::StepFailure;
  }
}

}  // namespace

SensitivityResult stride_jacobian_cvodes(const CompassParams& P, const State4<double>& z,
                                         StrideReset pre, int k, const SensitivityOptions& opt) {
  P.validate();
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 strides");
  for (int i = 0; i < 4; ++i) require_finite("z[" + std::to_string(i) + "]", z[i]);
  CompassSystemConfig cfg;
  cfg.model = P;
  cfg.controller = ControllerKind::None;  // the passive flow: touchdown (0) and fall (1)
  const CompassSystem sys(cfg);
  const ErasedSystem view = erase(sys);
  constexpr int kTouchdown = 0;

  SensitivityResult out;
  out.jacobian = Eigen::Matrix4d::Identity();
  State4<double> zc = z;
  for (int s = 0; s < k; ++s) {
    const auto v = [&](const State4<Jet4>& w) { return compass::to_velocity(P, w); };
    const auto reset = [&](const State4<Jet4>& w) {
      if (pre == StrideReset::Mirror) return compass::mirror_reset(P, w);
      if (pre == StrideReset::Impact) return compass::impact_reset(P, w);
      return w;
    };
    const auto c = [&](const State4<Jet4>& w) { return compass::to_canonical(P, w); };
    const State4<double> zin = zc;
    const State4<double> xv = compass::to_velocity(P, zin);
    State4<double> x0 = xv;
    if (pre == StrideReset::Mirror) x0 = compass::mirror_reset(P, xv);
    if (pre == StrideReset::Impact) x0 = compass::impact_reset(P, xv);
    // The stride starts on the touchdown surface after a reset: touchdown is the guard just fired.
    const sensitivity_detail::Erased st =
        sensitivity_detail::event_jacobian(view, 0.0, x0.data(), kTouchdown, nullptr, opt);
    out.steps += st.steps;
    out.rhs_evals += st.rhs_evaluations;
    out.sens_rhs_evals += st.sens_rhs_evaluations;
    out.skipped_crossings += st.skipped_crossings;
    out.period += st.period;
    const State4<double> xe{st.x[0], st.x[1], st.x[2], st.x[3]};
    zc = compass::to_canonical(P, xe);
    StrideStatus status = stride_status(st.status);
    std::string message = st.message;
    if (status == StrideStatus::Ok && st.guard != kTouchdown) {
      status = StrideStatus::StepFailure;
      message = "guard " + std::to_string(st.guard) + " fired instead of the touchdown";
    }
    if (status != StrideStatus::Ok) {
      out.status = status;
      out.message = "stride (cvodes): " + message +
                    (k > 1 ? " (stride " + std::to_string(s + 1) + " of " + std::to_string(k) + ")"
                           : std::string());
      out.z = zc;
      return out;
    }
    const Eigen::Matrix4d dx = Eigen::Map<const Eigen::Matrix4d>(st.jacobian.data());
    const Eigen::Matrix4d Js = jacobian4(c, xe) * dx * jacobian4(reset, xv) * jacobian4(v, zin);
    out.jacobian = Js * out.jacobian;
  }
  out.z = zc;
  return out;
}

FloquetResult stride_floquet_cvodes(const CompassParams& P, const State4<double>& z,
                                    StrideReset pre, int k, const FloquetOptions& fo,
                                    const SensitivityOptions& so) {
  fo.validate();
  so.validate();
  FloquetResult r;
  r.method = FloquetMethod::Cvodes;
  r.ok = false;
  r.det_full = std::numeric_limits<double>::quiet_NaN();
  r.conservative = pre == StrideReset::Mirror && P.slope == 0.0;
  const StrideResult<double> s = stride_map(P, z, pre, fo.map, k);  // validates P, k, z
  if (!s.ok()) {
    r.status = FloquetStatus::StrideFailure;
    r.cause = to_string(s.status);
    r.message = s.message;
    return r;
  }
  r.period = s.period;
  double c2 = 0.0;
  for (int i = 0; i < 4; ++i) c2 += (s.z[i] - z[i]) * (s.z[i] - z[i]);
  r.closure = std::sqrt(c2);
  if (!(r.closure <= fo.closure_tol)) {
    r.status = FloquetStatus::NotClosed;
    r.message = "|S(z) - z| = " + format_double(r.closure) +
                " > closure_tol = " + format_double(fo.closure_tol);
    return r;
  }
  const SensitivityResult c = stride_jacobian_cvodes(P, z, pre, k, so);
  if (!c.ok()) {
    r.status = FloquetStatus::CvodesFailure;
    r.cause = to_string(c.status);
    r.message = c.message;
    return r;
  }
  const Eigen::Matrix4d& J = c.jacobian;
  if (!J.allFinite()) {
    r.status = FloquetStatus::NonFinite;
    r.message = "the CVODES Jacobian is not finite";
    return r;
  }
  analyse_stride_jacobian(P, z, pre, J, fo, r);
  r.ok = true;
  r.status = FloquetStatus::Ok;
  return r;
}

}  // namespace swc::orbits
