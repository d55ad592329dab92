// swc/control/swc_controller.h — symmetric walking control: output zeroing of y = q1 + q2.
//
// Two hip-torque laws (tau on the swing leg, generalised force (-tau, tau); see models/compass.h):
//
//   SwcPd     the model-free PD of eq. (22):   tau = -Kp y - Kd ydot.
//   SwcExact  model-based output zeroing by feedback linearisation. With
//               ydd = a0(x) + c(x) tau,   c = (M11 - M22) / det M > 0,
//             tau = (v - a0) / c imposes ydd = v = -Kp y - Kd ydot. On y = ydot = 0 this is exact
//             zeroing (v = 0); the Kp, Kd terms only remove numerical drift.
//             At every leg exchange the exact controller also applies an impulsive hip torque that
//             restores ydot = 0 (exact_zeroing_projection): an internal impulse, so it keeps the
//             angular momentum about the stance foot p_c = p1 + p2. The pair (R1, projection) is
//             the reset of the reduced model, p_c -> cos(2 qbar) p_c.
//
// The switching logic (eq. 12) lives in hybrid/compass_system.h.
#pragma once

#include <cmath>

#include "swc/models/compass.h"

namespace swc {

enum class ControllerKind { None, SwcExact, SwcPd };

/// Gains of the output-zeroing loop [N m / rad, N m s / rad]. Both must be >= 0 (> 0 for PD).
/// S as for BasicCompassParams (double, or a Jet for exact derivatives in a gain).
template <class S = double>
struct BasicSwcGains {
  S kp = S(400.0);
  S kd = S(40.0);
};
using SwcGains = BasicSwcGains<double>;

namespace control {

/// tau of the PD law, eq. (22).
template <class T, class S>
T swc_pd_torque(const BasicSwcGains<S>& K, const State4<T>& x) {
  return param_cast<T>(-K.kp) * compass::output_y(x) -
         param_cast<T>(K.kd) * compass::output_ydot(x);
}

/// tau of exact output zeroing with drift correction ydd = -Kp y - Kd ydot.
template <class T, class S>
T swc_exact_torque(const BasicCompassParams<S>& P, const BasicSwcGains<S>& K, const State4<T>& x) {
  const Mass2<T> M = compass::mass_matrix(P, x[0], x[1]);
  const auto h = compass::bias_forces(P, x);
  const auto a = M.solve(-h[0], -h[1]);  // accelerations with tau = 0
  const T a0 = a[0] + a[1];
  const T c = (M.m11 - M.m22) / M.det();  // d(ydd)/d(tau)
  const T v =
      param_cast<T>(-K.kp) * compass::output_y(x) - param_cast<T>(K.kd) * compass::output_ydot(x);
  return (v - a0) / c;
}

template <class T, class S>
T hip_torque(ControllerKind kind, const BasicCompassParams<S>& P, const BasicSwcGains<S>& K,
             const State4<T>& x) {
  switch (kind) {
    case ControllerKind::SwcPd: return swc_pd_torque(K, x);
    case ControllerKind::SwcExact: return swc_exact_torque(P, K, x);
    case ControllerKind::None: break;
  }
  return T(0.0);
}

/// The exact controller's impulsive correction: qd -> (p_c / M_c, -p_c / M_c), which keeps
/// p_c = p1 + p2 (for qd2 = -qd1, p1 + p2 = M_c qd1 at any q) and sets ydot = 0.
template <class T, class S>
State4<T> exact_zeroing_projection(const BasicCompassParams<S>& P, const State4<T>& x) {
  const T qd = compass::reduced_momentum(P, x) / param_cast<T>(P.Mc());
  return {x[0], x[1], qd, -qd};
}

}  // namespace control
}  // namespace swc
