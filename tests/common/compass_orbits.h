// tests/common/compass_orbits.h — the passive compass on the generic orbit tools, as the tests of
// its stride maps, shooting and Floquet multipliers use it.
//
// A stride convention is a CompassSystem with controller None and a reset: Ideal (the mirror R of
// eq. 9), Impact (the heel strike R1 of eq. 16) or None (the identity: the stride map F of eq. 10
// alone). Guard 0 is the touchdown q1 + q2 = 2 slope (swing foot ahead), guard 1 the fall. The
// stride map of the paper on canonical states z = (q1, q2, p1, p2), p = M(q) qd, is the return map
// of the touchdown guard in the canonical chart (orbits/chart.h, hybrid/compass_charts.h):
//   (F∘pre)^k(z) = to_canonical(section_map(sys, to_velocity(z), 0, k)),
// z on the touchdown surface before the reset (F alone: any z). The symmetric fixed points of
// F∘R are the library's orbits::symmetric_fixed_point (orbits/symmetric_surface.h).
#pragma once

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "swc/hybrid/compass_charts.h"
#include "swc/hybrid/compass_system.h"
#include "swc/models/compass.h"
#include "swc/orbits/map_options.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/section_map.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::testing {

/// The passive compass (controller None) of model P with the reset `reset` at touchdown.
inline CompassSystem passive_compass(const CompassParams& P, ResetKind reset) {
  CompassSystemConfig c;
  c.model = P;
  c.controller = ControllerKind::None;
  c.reset = reset;
  return CompassSystem(c);
}

/// (F∘pre)^k(z) in canonical coordinates: chart_map (orbits/section_map.h) of guard 0 in
/// CompassCanonicalChart, with x in canonical coordinates (on failure: the last state reached).
template <class T>
orbits::SectionResult<T, 4> canonical_stride(const CompassSystem& sys, const State4<T>& z,
                                             int k = 1,
                                             const orbits::MapOptions& o = orbits::MapOptions{}) {
  const CompassCanonicalChart chart;
  State4<T> y{};
  orbits::SectionResult<T, 4> r = orbits::chart_map(sys, chart, z, 0, k, o, &y);
  r.x = r.ok() ? y : chart.to_chart(sys, r.x);
  return r;
}

/// d(F∘pre)^k/dz at z from one Jet run of canonical_stride (its value run in *value).
inline Eigen::Matrix4d canonical_stride_jacobian(
    const CompassSystem& sys, const State4<double>& z, int k = 1,
    orbits::SectionResult<double, 4>* value = nullptr) {
  using J4 = ceres::Jet<double, 4>;
  State4<J4> zj;
  for (int i = 0; i < 4; ++i) zj[i] = J4(z[i], i);
  const orbits::SectionResult<J4, 4> r = canonical_stride(sys, zj, k);
  EXPECT_TRUE(r.ok()) << r.message;
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) A(i, j) = r.x[i].v[j];
  if (value != nullptr) {
    value->status = r.status;
    value->message = r.message;
    value->steps = r.steps;
    value->period = r.period.a;
    for (int i = 0; i < 4; ++i) value->x[i] = r.x[i].a;
  }
  return A;
}

/// The points z, S(z), ..., S^{k-1}(z) of the orbit of S = F∘pre through z (a multiple-shooting
/// guess); stops at the first failing stride.
inline std::vector<State4<double>> canonical_orbit_points(const CompassSystem& sys,
                                                          const State4<double>& z, int k) {
  std::vector<State4<double>> pts{z};
  for (int i = 1; i < k; ++i) {
    const orbits::SectionResult<double, 4> s = canonical_stride(sys, pts.back());
    EXPECT_TRUE(s.ok()) << s.message;
    if (!s.ok()) break;
    pts.push_back(s.x);
  }
  return pts;
}

/// Single shooting of (F∘pre)^k in the canonical chart from z0, the components `fixed` held.
/// max_iterations 30: the budget of the compass's own solve that these tests were written for.
inline orbits::FixedPointSummary<4> canonical_fixed_point(const CompassSystem& sys,
                                                          const State4<double>& z0,
                                                          std::vector<int> fixed, int k = 1,
                                                          int max_iterations = 30) {
  orbits::FixedPointOptions o;
  o.k = k;
  o.fixed = std::move(fixed);
  o.max_iterations = max_iterations;
  return orbits::return_map_fixed_point(sys, z0, 0, o, CompassCanonicalChart{});
}

/// orbits::symmetric_fixed_point (orbits/symmetric_surface.h), the symmetric fixed point
/// z* = (q1, 2 slope - q1, p1*, p2) of F∘R from the guess p1_guess (q1, q2 and the family
/// parameter p2 held), with the surface's shooting options and max_iterations.
inline orbits::FixedPointSummary<4> symmetric_fixed_point(const CompassParams& P, double q1,
                                                          double p2, double p1_guess,
                                                          int max_iterations = 30) {
  orbits::FixedPointOptions o = orbits::SurfaceOptions::default_shooting();
  o.max_iterations = max_iterations;
  return orbits::symmetric_fixed_point(P, q1, p2, p1_guess, o);
}

}  // namespace swc::testing
