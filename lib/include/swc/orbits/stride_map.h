// swc/orbits/stride_map.h — the stride map F of eq. (10) and its compositions F∘R, F∘R1, (F∘R)^k,
// on any scalar type (double or ceres::Jet), with the derivative through the event time.
//
// F (eq. 10). z = (q1, q2, p1, p2) in canonical form (p = M(q) qd). F(z) = phi_T(z): the passive
// flow (no hip torque) of compass.h from z until the touchdown guard
//   g(x) = q1 + q2 - 2 slope   crosses zero Rising  with  q1 - q2 > 0  (swing foot ahead),
// i.e. guard 0 "touchdown" of CompassSystem with controller None. Rising crossings with
// q1 - q2 <= 0 (the crossing at the start of a stride after R, and any other swing-behind one) are
// skipped and counted; falling crossings (the mid-stance legs-together passage) never fire.
// T = T(z) > 0 is the touchdown time. The run ends without a touchdown when |q1 - slope| reaches
// pi/2 (the hip hits the ground: status Fell), when t exceeds t_max (NoTouchdown), or on a
// numerical failure (StepFailure).
//
// Compositions (pre = the reset applied before each flow):
//   F∘R   : z -> F(R(z)),   R(q, p) = (2 slope - q, p)          (eq. 9, compass::mirror_reset)
//   F∘R1  : z -> F(R1(z)),  R1 the heel-strike impact (eq. 16, compass::impact_reset)
//   k-fold: (F∘pre)^k, the period is the sum of the k flow times.
//
// The flow is the one event driver of every swc run (orbits/section_map.h, flow_to_event, on
// integrate/hybrid_lane.h) applied to PassiveCompass below: the touchdown guard (admissible with
// the swing foot ahead) and the terminal fall guard g = -cos(q1 - slope), Rising. The start of a
// stride lies on the touchdown surface after R or R1 and never fires (the touchdown guard is
// the one just reset). Every decision is taken on the value part, and the event time is refined
// by one Newton step in T arithmetic, so for T = ceres::Jet the derivative is that of the
// computed map with the step sequence frozen (exact to about the integration tolerance, through
// the event time by the implicit function theorem:
//   dt*/dx0 = -(dg/dx . dx/dx0) / (dg/dt)   and   dx(t*)/dx0 = dx/dx0 + f dt*/dx0).
//
//   MapOptions opt;                                   // rtol = atol = 1e-13
//   auto r = swc::orbits::stride_map(P, z, StrideReset::Mirror, opt);   // F(R(z))
//   if (r.ok()) { r.z; r.period; }
//   // with T = ceres::Jet<double, 4>, zj[k] = Jet(z[k], k): r.z[i].v[j] = d(F∘R)_i / dz_j
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"
#include "swc/orbits/map_options.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

enum class StrideStatus {
  Ok,                ///< touchdown reached
  Fell,              ///< |q1 - slope| reached pi/2 before touchdown
  NoTouchdown,       ///< t_max passed without an admissible touchdown
  StepFailure,       ///< non-finite state, step-size underflow or max_steps
  EventTimeFailure,  ///< the touchdown time could not be refined (grazing touchdown)
};
/// "ok", "fell", "no_touchdown", "step_failure", "event_time_failure".
const char* to_string(StrideStatus s);

enum class StrideReset { None, Mirror, Impact };

template <class T>
struct StrideResult {
  StrideStatus status = StrideStatus::Ok;
  State4<T> z{};        ///< end state, canonical form (the last state reached on failure)
  T period = T(0.0);    ///< total flow time [s] (sum over the k strides)
  long steps = 0;       ///< accepted steps
  std::string message;  ///< empty when ok
  bool ok() const { return status == StrideStatus::Ok; }
};

namespace detail {

inline bool touchdown_admissible(double q1, double q2) {
  return q1 - q2 > 0.0;
}

}  // namespace detail

/// The passive compass (no hip torque) in velocity form x = (q1, q2, qd1, qd2), with the reset
/// `pre` at touchdown, as a hybrid system: guard 0 "touchdown" g = q1 + q2 - 2 slope, Rising,
/// admissible when q1 - q2 > 0 (swing foot ahead); guard 1 "fall" g = -cos(q1 - slope), Rising,
/// terminal (Fell). Its first-event map from R(x) or R1(x) is the stride map. S is the scalar
/// of the parameters (a Jet for exact parameter derivatives).
template <class S = double>
struct BasicPassiveCompass {
  static constexpr int kDim = 4;
  static constexpr int kMaxGuards = 2;
  BasicCompassParams<S> P;
  StrideReset pre = StrideReset::Mirror;

  int num_guards() const { return 2; }
  const GuardSpec& guard(int i) const {
    static const GuardSpec specs[2] = {
        {"touchdown", Direction::Rising, GuardAction::Reset, Termination::Fell},
        {"fall", Direction::Rising, GuardAction::Terminate, Termination::Fell}};
    return specs[i];
  }
  template <class T>
  State4<T> rhs(const T& /*t*/, const State4<T>& x) const {
    return compass::flow(P, x, T(0.0));
  }
  template <class T>
  std::array<T, 2> guards(const T& /*t*/, const State4<T>& x) const {
    return {x[0] + x[1] - param_cast<T>(2.0 * P.slope), -math::cos(x[0] - param_cast<T>(P.slope))};
  }
  bool admissible(int i, double /*t*/, const State4<double>& x) const {
    return i != 0 || detail::touchdown_admissible(x[0], x[1]);
  }
  template <class T>
  State4<T> reset(int /*i*/, const T& /*t*/, const State4<T>& x) const {
    if (pre == StrideReset::Mirror) return compass::mirror_reset(P, x);
    if (pre == StrideReset::Impact) return compass::impact_reset(P, x);
    return x;
  }
};
using PassiveCompass = BasicPassiveCompass<double>;

/// (F∘pre)^k(z), z canonical (see the top of this header). k >= 1. Throws swc::InvalidArgument
/// for invalid options or k < 1; a failing stride is reported in the status, not thrown.
template <class T, class S = double>
StrideResult<T> stride_map(const BasicCompassParams<S>& P, const State4<T>& z, StrideReset pre,
                           const MapOptions& opt, int k = 1) {
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 strides");
  const BasicPassiveCompass<S> sys{P, pre};
  StrideResult<T> total;
  State4<T> zc = z;
  for (int i = 0; i < k; ++i) {
    const State4<T> x = sys.reset(0, T(0.0), compass::to_velocity(P, zc));
    const auto ev = flow_to_event(sys, 0.0, x, std::optional<int>(0), opt);
    total.steps += ev.steps;
    total.period = total.period + ev.t;
    zc = compass::to_canonical(P, ev.x);
    StrideStatus st = StrideStatus::Ok;
    switch (ev.status) {
      case SectionStatus::Ok: break;
      case SectionStatus::Terminal: st = StrideStatus::Fell; break;
      case SectionStatus::EventAtStart:
        st = ev.guard == 1 ? StrideStatus::Fell : StrideStatus::StepFailure;
        break;
      case SectionStatus::NoEvent: st = StrideStatus::NoTouchdown; break;
      case SectionStatus::EventTimeFailure: st = StrideStatus::EventTimeFailure; break;
      default: st = StrideStatus::StepFailure;
    }
    if (st != StrideStatus::Ok) {
      total.status = st;
      total.message =
          "stride: " + ev.message +
          (k > 1 ? " (stride " + std::to_string(i + 1) + " of " + std::to_string(k) + ")"
                 : std::string());
      total.z = zc;
      return total;
    }
  }
  total.z = zc;
  return total;
}

/// F(z) = stride_map(P, z, StrideReset::None, opt).
template <class T>
StrideResult<T> stride_F(const CompassParams& P, const State4<T>& z, const MapOptions& opt) {
  return stride_map(P, z, StrideReset::None, opt);
}
/// F(R(z)), eq. (9)-(10).
template <class T>
StrideResult<T> stride_FR(const CompassParams& P, const State4<T>& z, const MapOptions& opt,
                          int k = 1) {
  return stride_map(P, z, StrideReset::Mirror, opt, k);
}
/// F(R1(z)), eq. (16).
template <class T>
StrideResult<T> stride_FR1(const CompassParams& P, const State4<T>& z, const MapOptions& opt,
                           int k = 1) {
  return stride_map(P, z, StrideReset::Impact, opt, k);
}

}  // namespace swc::orbits
