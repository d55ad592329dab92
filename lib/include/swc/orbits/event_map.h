// swc/orbits/event_map.h — the first-event map of any system of the hybrid-system concept
// (hybrid/hybrid_system.h) on any scalar type, with the derivative through the event time, used
// for return maps of test systems (e.g. the bouncing ball on a vibrating table of
// tests/common/canonical_systems.h).
//
// P(x0) = reset_i(phi_t*(x0)): the flow of sys.rhs from x0 (t = 0) to the first admissible
// crossing of guard `guard` in its direction, then that guard's reset (when apply_reset). Other
// guards are ignored: the flow is that of SingleGuard<Sys> (the system seen through guard `guard`
// only) by orbits/section_map.h's flow_to_event, i.e. the one event driver with its rules
// (integrate/hybrid_lane.h): a start on the guard's surface does not fire (the guard counts as
// just reset), the last step is clipped at t_max, and the event time is refined by one checked
// Newton step in T arithmetic, so for T = ceres::Jet the derivative is that of the computed map
// (dt*/dx0 = -(dg . dx/dx0) / (dg/dt), the saltation of the event) to first order exactly.
//
//   EventMapOptions o;
//   auto r = first_event_map(sys, x0, 0, o);        // T = double or ceres::Jet<double, N>
//   if (r.ok) use(r.x, r.t);
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "swc/core/error.h"
#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/map_options.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

struct EventMapOptions {
  double rtol = 1e-13, atol = 1e-13;  ///< DOP853 tolerances, 0 < rtol < 1, atol > 0
  double t_max = 100.0;               ///< longest flow [time units], > 0
  long max_steps = 200000;            ///< accepted + rejected steps, > 0
  double event_time_tol = 1e-14;      ///< crossing bracket on the value part, > 0
  double h_min = 1e-14;               ///< a step below h_min max(1, |t|) fails, 0 < h_min < 1
  bool apply_reset = true;            ///< apply the guard's reset at the event
  /// The same integrator settings as orbit-map options.
  MapOptions map_options() const {
    MapOptions o;
    o.rtol = rtol;
    o.atol = atol;
    o.t_max = t_max;
    o.max_steps = max_steps;
    o.event_time_tol = event_time_tol;
    o.h_min = h_min;
    return o;
  }
  /// Empty when valid, else what is wrong (names the option, the value and the expectation).
  std::string invalid_reason() const { return map_options().invalid_reason(); }
  /// Throws swc::InvalidArgument naming the option.
  void validate() const {
    const std::string why = invalid_reason();
    if (!why.empty()) throw InvalidArgument("EventMapOptions: " + why);
  }
};

/// Sys seen through one of its guards: guard 0 of SingleGuard is guard `index` of Sys.
template <HybridSystem Sys>
struct SingleGuard {
  static constexpr int kDim = Sys::kDim;
  static constexpr int kMaxGuards = 1;
  const Sys* sys;
  int index;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int /*i*/) const { return sys->guard(index); }
  template <class T>
  std::array<T, kDim> rhs(const T& t, const std::array<T, kDim>& x) const {
    return sys->rhs(t, x);
  }
  template <class T>
  std::array<T, 1> guards(const T& t, const std::array<T, kDim>& x) const {
    return {sys->guards(t, x)[index]};
  }
  bool admissible(int /*i*/, double t, const std::array<double, kDim>& x) const {
    return sys->admissible(index, t, x);
  }
  template <class T>
  std::array<T, kDim> reset(int /*i*/, const T& t, const std::array<T, kDim>& x) const {
    return sys->reset(index, t, x);
  }
};

template <class T, std::size_t N>
struct EventMapResult {
  bool ok = false;
  std::array<T, N> x{};  ///< the state after the event (before it when !apply_reset)
  T t = T(0.0);          ///< the event time
  long steps = 0;
  std::string message;  ///< why not ok
};

/// See the top of this header. @throws swc::InvalidArgument for invalid options or a guard index
/// that is not one of sys's guards; a failed flow is reported in `ok` and `message`.
template <HybridSystem Sys, class T>
EventMapResult<T, Sys::kDim> first_event_map(const Sys& sys, const std::array<T, Sys::kDim>& x0,
                                             int guard, const EventMapOptions& opt) {
  opt.validate();
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  const SingleGuard<Sys> one{&sys, guard};
  const auto ev = flow_to_event(one, 0.0, x0, std::optional<int>(0), opt.map_options());
  EventMapResult<T, Sys::kDim> res;
  res.steps = ev.steps;
  res.t = ev.t;
  if (ev.status != SectionStatus::Ok && ev.status != SectionStatus::Terminal) {
    res.message = ev.message;
    res.x = ev.x;
    return res;
  }
  res.x = opt.apply_reset && sys.guard(guard).action == GuardAction::Reset
              ? sys.reset(guard, res.t, ev.x)
              : ev.x;
  res.ok = true;
  return res;
}

}  // namespace swc::orbits
