// CVODES forward sensitivities of the stride map (swc/orbits/stride_sensitivity.h). SUNDIALS stays
// inside this file: handles are RAII, every set-up call goes through check_flag (the pattern of
// integrate/cvodes.cc), and the outcome of each CVode() call becomes a StrideStatus.
#include "swc/orbits/stride_sensitivity.h"

#include <ceres/jet.h>
#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>

#include "../integrate/sundials_handles.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/models/compass_impact.h"

namespace swc::orbits {
namespace {

using Jet4 = ceres::Jet<double, 4>;

std::string cv_flag_name(int flag) {
  char* p = CVodeGetReturnFlagName(flag);
  std::string s = p != nullptr ? p : "flag " + std::to_string(flag);
  std::free(p);
  return s;
}

void check_flag(int flag, const char* function) {
  if (flag >= 0) return;
  throw InternalError(std::string("SUNDIALS ") + function + " failed: " + cv_flag_name(flag) +
                      " (" + std::to_string(flag) + ")");
}

template <class P>
P check_created(P p, const char* function) {
  if (p == nullptr) throw InternalError(std::string("SUNDIALS ") + function + " returned NULL");
  return p;
}

struct ContextFree {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
using Context = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree>;
using sundials::all_finite;
using sundials::CvodeMemory;
using sundials::LinearSolver;
using sundials::Matrix;
using sundials::Vector;

/// N_Vector arrays from N_VCloneVectorArray.
class VectorArray {
 public:
  VectorArray(int n, N_Vector like) : n_(n), v_(N_VCloneVectorArray(n, like)) {
    check_created(v_, "N_VCloneVectorArray");
  }
  ~VectorArray() { N_VDestroyVectorArray(v_, n_); }
  VectorArray(const VectorArray&) = delete;
  VectorArray& operator=(const VectorArray&) = delete;
  N_Vector* get() const { return v_; }
  double* col(int j) const { return N_VGetArrayPointer(v_[j]); }

 private:
  int n_;
  N_Vector* v_;
};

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

Eigen::Matrix4d flow_jacobian(const CompassParams& P, const State4<double>& x) {
  return jacobian4([&](const State4<Jet4>& v) { return compass::flow(P, v, Jet4(0.0)); }, x);
}

State4<double> load(N_Vector y) {
  const double* p = N_VGetArrayPointer(y);
  return {p[0], p[1], p[2], p[3]};
}

// --- callbacks (user_data = const CompassParams*); nothing here throws ---------------------

int rhs_cb(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* ud) {
  const auto& P = *static_cast<const CompassParams*>(ud);
  const State4<double> f = compass::flow(P, load(y), 0.0);
  double* o = N_VGetArrayPointer(ydot);
  for (int i = 0; i < 4; ++i) o[i] = f[i];
  return all_finite(o, 4) ? 0 : 1;  // recoverable: CVODES retries with a smaller step
}

int jac_cb(sunrealtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* ud, N_Vector,
           N_Vector, N_Vector) {
  const auto& P = *static_cast<const CompassParams*>(ud);
  const Eigen::Matrix4d D = flow_jacobian(P, load(y));
  double* o = SUNDenseMatrix_Data(jac);  // column-major
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) o[j * 4 + i] = D(i, j);
  return all_finite(o, 16) ? 0 : 1;
}

/// s_i' = Df(x) s_i (CVodeSensInit1: one column at a time).
int sens_cb(int /*Ns*/, sunrealtype /*t*/, N_Vector y, N_Vector /*ydot*/, int /*iS*/, N_Vector yS,
            N_Vector ySdot, void* ud, N_Vector, N_Vector) {
  const auto& P = *static_cast<const CompassParams*>(ud);
  const Eigen::Matrix4d D = flow_jacobian(P, load(y));
  const Eigen::Map<const Eigen::Vector4d> s(N_VGetArrayPointer(yS));
  Eigen::Map<Eigen::Vector4d> o(N_VGetArrayPointer(ySdot));
  o = D * s;
  return all_finite(o.data(), 4) ? 0 : 1;
}

/// g0 = q1 + q2 - 2 slope (touchdown, Rising), g1 = cos(q1 - slope) (the hip reaches the ground).
int roots_cb(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* ud) {
  const auto& P = *static_cast<const CompassParams*>(ud);
  const State4<double> x = load(y);
  g[0] = x[0] + x[1] - 2.0 * P.slope;
  g[1] = std::cos(x[0] - P.slope);
  return std::isfinite(g[0]) && std::isfinite(g[1]) ? 0 : 1;
}

/// The touchdown rule of stride_map: swing foot ahead, q1 - q2 > 0 (relative to the slope).
bool admissible(const State4<double>& x, const CompassParams& P) {
  return detail::touchdown_admissible(x[0] - P.slope, x[1] - P.slope);
}

void silent_errors(int, const char*, const char*, char*, void*) {}

struct Stride {
  StrideStatus status = StrideStatus::Ok;
  std::string message;
  State4<double> x{};    ///< end state (velocity form)
  double t = 0.0;        ///< flow time
  Eigen::Matrix4d dx{};  ///< dx*/dx0 with the event-time correction
  long steps = 0, nfe = 0, nfse = 0;
  int skipped = 0;
};

/// One flow from x0 to the first admissible touchdown, with sensitivities.
Stride flow_stride(const CompassParams& P, const State4<double>& x0, const SensitivityOptions& o) {
  Stride r;
  Context ctx;
  {
    SUNContext c = nullptr;
    check_flag(SUNContext_Create(nullptr, &c), "SUNContext_Create");
    ctx.reset(c);
  }
  Vector y(check_created(N_VNew_Serial(4, ctx.get()), "N_VNew_Serial"));
  for (int i = 0; i < 4; ++i) N_VGetArrayPointer(y.get())[i] = x0[i];
  VectorArray yS(4, y.get());
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) yS.col(j)[i] = i == j ? 1.0 : 0.0;
  Matrix A(check_created(SUNDenseMatrix(4, 4, ctx.get()), "SUNDenseMatrix"));
  LinearSolver ls(check_created(SUNLinSol_Dense(y.get(), A.get(), ctx.get()), "SUNLinSol_Dense"));
  CvodeMemory mem(check_created(CVodeCreate(CV_ADAMS, ctx.get()), "CVodeCreate"));
  void* m = mem.get();
  auto* ud = const_cast<CompassParams*>(&P);
  check_flag(CVodeSetErrHandlerFn(m, silent_errors, nullptr), "CVodeSetErrHandlerFn");
  check_flag(CVodeInit(m, rhs_cb, 0.0, y.get()), "CVodeInit");
  check_flag(CVodeSetUserData(m, ud), "CVodeSetUserData");
  check_flag(CVodeSStolerances(m, o.rtol, o.atol), "CVodeSStolerances");
  check_flag(CVodeSetLinearSolver(m, ls.get(), A.get()), "CVodeSetLinearSolver");
  check_flag(CVodeSetJacFn(m, jac_cb), "CVodeSetJacFn");
  check_flag(CVodeSetMaxNumSteps(m, o.max_steps), "CVodeSetMaxNumSteps");
  check_flag(CVodeSetStopTime(m, o.t_max), "CVodeSetStopTime");
  check_flag(CVodeSensInit1(m, 4, CV_STAGGERED, sens_cb, yS.get()), "CVodeSensInit1");
  check_flag(CVodeSensEEtolerances(m), "CVodeSensEEtolerances");
  check_flag(CVodeSetSensErrCon(m, SUNTRUE), "CVodeSetSensErrCon");

  long steps0 = 0, nfe0 = 0, nfse0 = 0;  // of the first step (CVodeReInit zeroes the counters)
  const auto counters = [&] {
    check_flag(CVodeGetNumSteps(m, &r.steps), "CVodeGetNumSteps");
    check_flag(CVodeGetNumRhsEvals(m, &r.nfe), "CVodeGetNumRhsEvals");
    check_flag(CVodeGetSensNumRhsEvals(m, &r.nfse), "CVodeGetSensNumRhsEvals");
    r.steps += steps0;
    r.nfe += nfe0;
    r.nfse += nfse0;
  };
  // After a reset the start lies on the guard (|g| ~ 1e-17, either sign), where CVODES'
  // rootfinding stops with CV_ILL_INPUT. So take one internal step without rootfinding (that
  // crossing is the start of the stride and never admissible: q1 - q2 < 0 after R and R1), then
  // restart at t1 with the state and sensitivities reached and switch rootfinding on.
  {
    double t1 = 0.0;
    const int flag = CVode(m, o.t_max, y.get(), &t1, CV_ONE_STEP);
    if (flag < 0) {
      r.x = load(y.get());
      r.status = StrideStatus::StepFailure;
      r.message = "stride (cvodes): CVode returned " + cv_flag_name(flag) + " on the first step";
      counters();
      return r;
    }
    check_flag(CVodeGetSens(m, &t1, yS.get()), "CVodeGetSens");
    counters();
    steps0 = r.steps;
    nfe0 = r.nfe;
    nfse0 = r.nfse;
    check_flag(CVodeReInit(m, t1, y.get()), "CVodeReInit");
    check_flag(CVodeSensReInit(m, CV_STAGGERED, yS.get()), "CVodeSensReInit");
  }
  check_flag(CVodeRootInit(m, 2, roots_cb), "CVodeRootInit");
  int dir[2] = {1, -1};
  check_flag(CVodeSetRootDirection(m, dir), "CVodeSetRootDirection");
  check_flag(CVodeSetNoInactiveRootWarn(m), "CVodeSetNoInactiveRootWarn");

  for (;;) {
    double t = 0.0;
    const int flag = CVode(m, o.t_max, y.get(), &t, CV_NORMAL);
    r.x = load(y.get());
    r.t = t;
    if (flag == CV_ROOT_RETURN) {
      int info[2] = {0, 0};
      check_flag(CVodeGetRootInfo(m, info), "CVodeGetRootInfo");
      if (info[1] != 0) {
        r.status = StrideStatus::Fell;
        r.message = "stride (cvodes): the hip reached the ground at t = " + format_double(t);
        counters();
        return r;
      }
      if (info[0] == 1) {
        if (admissible(r.x, P)) {
          double tt = 0.0;
          check_flag(CVodeGetSens(m, &tt, yS.get()), "CVodeGetSens");
          Eigen::Matrix4d S;
          for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) S(i, j) = yS.col(j)[i];
          const State4<double> fs = compass::flow(P, r.x, 0.0);
          const Eigen::Vector4d f(fs[0], fs[1], fs[2], fs[3]);
          const Eigen::RowVector4d gg(1.0, 1.0, 0.0, 0.0);  // grad g
          const double gf = f[0] + f[1];                    // grad g . f > 0 (Rising)
          r.dx = S - f * (gg * S) / gf;
          counters();
          return r;
        }
        ++r.skipped;
      }
      continue;
    }
    if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) {
      r.status = StrideStatus::NoTouchdown;
      r.message = "stride (cvodes): no touchdown before t_max at t = " + format_double(t);
      counters();
      return r;
    }
    r.status = StrideStatus::StepFailure;
    r.message =
        "stride (cvodes): CVode returned " + cv_flag_name(flag) + " at t = " + format_double(t);
    counters();
    return r;
  }
}

}  // namespace

std::string SensitivityOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (!(rtol > 0.0 && rtol < 1.0)) return bad("rtol", rtol, "0 < rtol < 1");
  if (!(atol > 0.0 && std::isfinite(atol))) return bad("atol", atol, "atol > 0");
  if (!(t_max > 0.0 && std::isfinite(t_max))) return bad("t_max", t_max, "t_max > 0");
  if (max_steps < 1) return bad("max_steps", static_cast<double>(max_steps), "max_steps >= 1");
  return {};
}

void SensitivityOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("SensitivityOptions: " + why);
}

SensitivityResult stride_jacobian_cvodes(const CompassParams& P, const State4<double>& z,
                                         StrideReset pre, int k, const SensitivityOptions& opt) {
  P.validate();
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 strides");
  for (int i = 0; i < 4; ++i) require_finite("z[" + std::to_string(i) + "]", z[i]);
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
    const Stride st = flow_stride(P, x0, opt);
    out.steps += st.steps;
    out.rhs_evals += st.nfe;
    out.sens_rhs_evals += st.nfse;
    out.skipped_crossings += st.skipped;
    out.period += st.t;
    zc = compass::to_canonical(P, st.x);
    if (st.status != StrideStatus::Ok) {
      out.status = st.status;
      out.message = st.message +
                    (k > 1 ? " (stride " + std::to_string(s + 1) + " of " + std::to_string(k) + ")"
                           : std::string());
      out.z = zc;
      return out;
    }
    const Eigen::Matrix4d Js =
        jacobian4(c, st.x) * st.dx * jacobian4(reset, xv) * jacobian4(v, zin);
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
  r.ok = false;
  r.det_full = std::numeric_limits<double>::quiet_NaN();
  r.conservative = pre == StrideReset::Mirror && P.slope == 0.0;
  const StrideResult<double> s = stride_map(P, z, pre, fo.stride, k);  // validates P, k, z
  if (!s.ok()) {
    r.status = std::string("stride_") + to_string(s.status);
    r.message = s.message;
    return r;
  }
  r.period = s.period;
  double c2 = 0.0;
  for (int i = 0; i < 4; ++i) c2 += (s.z[i] - z[i]) * (s.z[i] - z[i]);
  r.closure = std::sqrt(c2);
  if (!(r.closure <= fo.closure_tol)) {
    r.status = "not_closed";
    r.message = "|S(z) - z| = " + format_double(r.closure) +
                " > closure_tol = " + format_double(fo.closure_tol);
    return r;
  }
  const SensitivityResult c = stride_jacobian_cvodes(P, z, pre, k, so);
  if (!c.ok()) {
    r.status = std::string("cvodes_") + to_string(c.status);
    r.message = c.message;
    return r;
  }
  const Eigen::Matrix4d& J = c.jacobian;
  if (!J.allFinite()) {
    r.status = "non_finite";
    r.message = "the CVODES Jacobian is not finite";
    return r;
  }
  analyse_stride_jacobian(P, z, pre, J, fo, r);
  r.ok = true;
  r.status = "ok";
  return r;
}

}  // namespace swc::orbits
