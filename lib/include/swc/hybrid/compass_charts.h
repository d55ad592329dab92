// swc/hybrid/compass_charts.h — the compass's coordinates for the orbit tools (orbits/chart.h):
// canonical coordinates (q, p) and the touchdown section (q1, p1, p2).
//
// The compass's state x = (q1, q2, qd1, qd2) is what CompassSystem integrates; its gaits are
// stated in canonical form z = (q1, q2, p1, p2), p = M(q) qd (models/compass.h, to_canonical and
// to_velocity), in which the paper writes the stride map F (eq. 10), the mirror R (eq. 9) and the
// energy H0 (Fix(F∘R), Sec. III-A).
//
//   CompassCanonicalChart   M = 4: y = z. The passive stride map (F∘pre)^k of canonical z, the
//                           map the paper studies, is the return map of guard 0 ("touchdown") of
//                           CompassSystem{controller None, reset pre} in this chart:
//                           to_canonical(section_map(sys, to_velocity(z), 0, k)).
//   CompassTouchdownChart   M = 3: y = (q1, p1, p2) on the touchdown guard q1 + q2 = 2 slope
//                           (q2 = 2 slope - q1), the independent coordinates of the section;
//                           to_chart drops q2 of to_canonical(x). Its return map has no trivial
//                           multiplier 0. Continuation uses it (orbits/return_map_problem.h).
// Both read the model from the system (sys.model()), on the system's scalar, so with Jet
// parameters (with_parameter_as) the chart is differentiated in them too, e.g. in the slope
// through q2 = 2 slope - q1.
//
//   CompassSystem sys(CompassSystemConfig{P, ControllerKind::None, ResetKind::Impact});
//   auto s = orbits::return_map_fixed_point(sys, z0, 0, options, CompassCanonicalChart{});
//   // s.x = z* (canonical, on the touchdown guard before the heel strike)
#pragma once

#include <array>

#include "swc/core/scalar.h"
#include "swc/models/compass.h"

namespace swc {

/// y = (q1, q2, p1, p2), p = M(q) qd (see the top of this header).
struct CompassCanonicalChart {
  static constexpr int kDim = 4;
  template <class Sys, class T>
  std::array<T, 4> to_state(const Sys& sys, const std::array<T, 4>& y) const {
    return compass::to_velocity(sys.model(), y);
  }
  template <class Sys, class T>
  std::array<T, 4> to_chart(const Sys& sys, const std::array<T, 4>& x) const {
    return compass::to_canonical(sys.model(), x);
  }
};

/// y = (q1, p1, p2) on the touchdown guard q1 + q2 = 2 slope (see the top of this header).
struct CompassTouchdownChart {
  static constexpr int kDim = 3;
  /// The canonical touchdown state z = (q1, 2 slope - q1, p1, p2) of y on a slope (S: the
  /// model's scalar).
  template <class T, class S>
  static std::array<T, 4> canonical(const S& slope, const std::array<T, 3>& y) {
    return {y[0], param_cast<T>(2.0 * slope) - y[0], y[1], y[2]};
  }
  template <class Sys, class T>
  std::array<T, 4> to_state(const Sys& sys, const std::array<T, 3>& y) const {
    return compass::to_velocity(sys.model(), canonical(sys.model().slope, y));
  }
  template <class Sys, class T>
  std::array<T, 3> to_chart(const Sys& sys, const std::array<T, 4>& x) const {
    const std::array<T, 4> z = compass::to_canonical(sys.model(), x);
    return {z[0], z[2], z[3]};
  }
};

}  // namespace swc
