// swc/orbits/symmetric_orbit.h — symmetric periodic orbits Fix(F∘R) of a hybrid system whose
// reset on a guard is the reversing involution R that the system declares.
//
// Structure. A ReversibleSystem (hybrid/hybrid_system.h) declares R = reverse(x) with R∘R = id and
// R∘phi_t = phi_{-t}∘R. When the reset of guard `guard` is R, the return map is P = F∘R (F: flow
// to the next firing) and every fixed point x* = P(x*) is a symmetric orbit: R maps the segment
// phi_t(R x*), 0 <= t <= T, onto itself with time reversed, so its midpoint
//   x_mid = phi_{T/2}(R x*)   lies in Fix(R):  R(x_mid) = x_mid.
// The fixed points form families (for the passive compass on level ground Fix(F∘R) is a 2-D
// surface: orbits/symmetric_surface.h); FixedPointOptions::fixed holds the family coordinates.
//
// symmetric_orbit(sys, y0, guard, opt, chart) solves P_C(y) = y by return_map_fixed_point
// (orbits/periodic_orbit.h; opt.k must be 1) in the coordinates of the chart C (orbits/chart.h;
// the identity by default: y = x), so that y0, opt.fixed and the summary `orbit` are in chart
// coordinates. At a converged y*, with x* = C.to_state(y*) the orbit's state on the guard, it
// integrates R(x*) for T/2 (flow_to_event with a terminal time guard) and reports, in the
// system's state coordinates (R acts there),
//   reversibility_residual = |R(x_mid) - x_mid|_2   (independent of the solve: it measures the
//                            reversibility of the computed flow at the orbit),
//   reset_defect           = |reset(x*) - R(x*)|_2   (0 when the reset is the reversor there;
//                            a nonzero value says the premise does not hold).
// symmetric() is converged && both are <= tol.
//
//   FixedPointOptions o;  o.fixed = {0, 3};             // family coordinates held
//   SymmetricOrbitSummary<4> s = symmetric_orbit(passive_level_compass, x0, 0, o);
//   if (s.symmetric(1e-10)) use(s.orbit.x, s.midpoint);
//   // the compass in canonical coordinates z = (q, p): the family coordinates q1, q2, p2 held
//   o.fixed = {0, 1, 3};
//   auto c = symmetric_orbit(passive_level_compass, z0, 0, o, CompassCanonicalChart{});
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/chart.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

/// M: the chart's dimension (the solve's coordinates), N: the system's (the state's).
template <int M, int N = M>
struct SymmetricOrbitSummary {
  FixedPointSummary<M> orbit;  ///< the solve of P_C(y) = y (status, y*, period, rank, DP_C)
  SectionStatus midpoint_status = SectionStatus::NoEvent;  ///< of the flow to T/2 (Ok: reached)
  std::array<double, N> midpoint{};                        ///< x_mid = phi_{T/2}(R x*), state
  double reversibility_residual = std::numeric_limits<double>::infinity();  ///< |R x_mid - x_mid|
  double reset_defect = std::numeric_limits<double>::infinity();            ///< |reset x* - R x*|
  bool symmetric(double tol) const {
    return orbit.converged() && reversibility_residual <= tol && reset_defect <= tol;
  }
};

namespace detail {

/// sys with one more guard, t - t_stop (Rising, terminal): flows for a given time. The stop guard
/// sits at index Sys::kMaxGuards; the slots sys->num_guards() .. Sys::kMaxGuards - 1 that sys
/// leaves unused are inert (g = -1, never admissible) and have their own spec, so that guard(i) is
/// valid for every i < num_guards() even when sys has fewer live guards than its kMaxGuards.
template <class Sys>
struct StopAt {
  static constexpr int kDim = Sys::kDim;
  static constexpr int kMaxGuards = Sys::kMaxGuards + 1;
  const Sys* sys;
  double t_stop;
  GuardSpec stop{"stop", Direction::Rising, GuardAction::Terminate, Termination::ReachedTEnd};
  GuardSpec unused{"unused", Direction::Rising, GuardAction::Terminate, Termination::ReachedTEnd};
  int num_guards() const { return kMaxGuards; }
  const GuardSpec& guard(int i) const {
    if (i == Sys::kMaxGuards) return stop;
    return i < sys->num_guards() ? sys->guard(i) : unused;
  }
  template <class T>
  std::array<T, kDim> rhs(const T& t, const std::array<T, kDim>& x) const {
    return sys->rhs(t, x);
  }
  template <class T>
  std::array<T, kMaxGuards> guards(const T& t, const std::array<T, kDim>& x) const {
    const auto g = sys->guards(t, x);
    std::array<T, kMaxGuards> out;
    for (int i = 0; i < Sys::kMaxGuards; ++i) out[i] = i < sys->num_guards() ? g[i] : T(-1.0);
    out[Sys::kMaxGuards] = t - T(t_stop);
    return out;
  }
  bool admissible(int i, double t, const std::array<double, kDim>& x) const {
    return i == Sys::kMaxGuards || (i < sys->num_guards() && sys->admissible(i, t, x));
  }
  template <class T>
  std::array<T, kDim> reset(int i, const T& t, const std::array<T, kDim>& x) const {
    return sys->reset(i, t, x);
  }
};

}  // namespace detail

/// See the top of this header.
/// @throws swc::InvalidArgument as return_map_fixed_point, and for opt.k != 1.
template <ReversibleSystem Sys, class Chart = IdentityChart<Sys::kDim>>
requires ChartOf<Chart, Sys> SymmetricOrbitSummary<Chart::kDim, Sys::kDim> symmetric_orbit(
    const Sys& sys, const std::array<double, Chart::kDim>& y0, int guard,
    const FixedPointOptions& opt, const Chart& chart = Chart{}) {
  constexpr int N = Sys::kDim;
  require(opt.k == 1, "k", opt.k, "k = 1 (one firing of the reversing reset per period)");
  SymmetricOrbitSummary<Chart::kDim, N> out;
  out.orbit = return_map_fixed_point(sys, y0, guard, opt, chart);
  if (!out.orbit.converged()) return out;
  const std::array<double, N> x = chart.to_state(sys, out.orbit.x);
  const auto norm_diff = [](const std::array<double, N>& a, const std::array<double, N>& b) {
    double s = 0.0;
    for (int i = 0; i < N; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
  };
  out.reset_defect = norm_diff(sys.reset(guard, 0.0, x), sys.reverse(x));
  const detail::StopAt<Sys> half{&sys, 0.5 * out.orbit.period};
  const auto ev = flow_to_event(half, 0.0, sys.reverse(x), std::optional<int>(guard), opt.map);
  const bool stopped = ev.status == SectionStatus::Terminal && ev.guard == Sys::kMaxGuards;
  out.midpoint_status = stopped ? SectionStatus::Ok : ev.status;
  out.midpoint = ev.x;
  if (stopped) out.reversibility_residual = norm_diff(sys.reverse(ev.x), ev.x);
  return out;
}

}  // namespace swc::orbits
