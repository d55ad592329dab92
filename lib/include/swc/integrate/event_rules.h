// swc/integrate/event_rules.h — the event semantics shared by every backend, and the pieces of
// them that are not tied to a step: the tolerances, the crossing test, guard rates, rule 2 at a
// segment start and rule 4's ring. The rest is written once beside it: the search of a step
// (segment-start sides, location, the earliest admissible candidate: integrate/event_search.h)
// and the application of an event (reset, terminal, rules 3-5: integrate/event_application.h).
// The DOP853 driver (integrate/hybrid_lane.h: the scalar, batched and Jet runs) and the CVODES
// event loop (lib/src/integrate/cvodes_event_loop.h) both call them; they differ only in how a
// step is taken and sampled (docs/event-rules.md).
//
// 1. Crossing. Guard i fires in a step [t_a, t_b] at the first t* in (t_a, t_b] where g_i crosses
//    zero in its direction (guard.h) and sys.admissible(i, t*, x(t*)) holds. Inadmissible
//    crossings are skipped and the search goes on after them.
// 2. Segment start. At t0 and right after every reset, a guard whose value is zero to within
//    kOnGuardTol and whose rate dg/dt = grad g . f points in its firing direction (strictly), and
//    which is admissible there, fires at once (event time = segment start). This is how a run
//    that starts on the exchange surface moving outward (the paper's Fig. 5 initial state) gets
//    its first leg exchange. The rate is computed exactly by a one-direction Jet. Right after a
//    reset, the guard whose reset it was is excluded (a reset that leaves the state on its own
//    guard, such as a velocity reversal at a wall, must not fire again at the same instant).
//    A constraint guard (GuardSpec::constraint, terminal) that is admissible and strictly on its
//    firing side there (beyond kOnGuardTol) fires at once as well: the state is outside the
//    constraint without having crossed it (a contact force that an impact left negative).
//    Every other guard on its surface counts as being on the side its rate points to until it
//    has left the surface (event_search.h, StartSides).
// 3. Simultaneous events. When several guards fire at the same time (to event_time_tol), the one
//    with the smallest index is taken; a terminal guard takes precedence over a reset guard.
// 4. Zeno. When the last IntegratorOptions::zeno_events events span less than zeno_window
//    seconds the run ends with Termination::Zeno.
// 5. Zeno accumulation (checked before rule 4, after every applied reset). When the last
//    IntegratorOptions::accumulation_events event times form a converged geometric sequence
//    whose remaining sum is at most accumulation_window, the run ends with
//    Termination::StoppedAtLimitSet, with the accumulation time and state estimated
//    (integrate/zeno_accumulation.h).
// Grazing. Where a derivative through an event is taken (the orbit maps' event-time refinement,
// the CVODES sensitivities, the saltation matrices of orbits/monodromy.h), the crossing must be
// transversal (is_transversal, kGrazingTol); a grazing crossing is reported, never used.
#pragma once

#include <ceres/jet.h>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/hybrid_run.h"

namespace swc::events {

/// A guard is on its surface where |g| <= kOnGuardTol (rule 2): the rounding of g at a state that
/// a reset put on the guard. In the units of g.
inline constexpr double kOnGuardTol = 1e-12;

/// The one grazing threshold. A crossing of guard g at (t, x) with rate
///   gdot = grad_x g . f(t, x) + dg/dt|_x
/// is transversal when |gdot| > kGrazingTol (|grad_x g| |f(t, x)| + |dg/dt|_x|): relative to the
/// largest rate the guard could have for this speed of the flow, i.e. (for a guard that does not
/// depend on t) the cosine of the angle between the flow and the guard's normal. Dimensionless.
/// Below it the event time's derivative -(grad_x g . dx) / gdot amplifies a state perturbation
/// more than 1e10 times the guard's own sensitivity, and a crossing tangential to rounding
/// (an inflection, a turning point on the surface) has no derivative at all.
inline constexpr double kGrazingTol = 1e-10;

/// The grazing test above: rate = gdot, scale = |grad_x g| |f| + |dg/dt|_x|.
inline bool is_transversal(double rate, double scale) {
  return std::isfinite(rate) && std::abs(rate) > kGrazingTol * scale;
}

/// True when g moved from the non-firing side to the firing side (or onto zero) between a and b.
inline bool crosses(Direction d, double ga, double gb) {
  const bool up = ga < 0.0 && gb >= 0.0;
  const bool down = ga > 0.0 && gb <= 0.0;
  switch (d) {
    case Direction::Rising: return up;
    case Direction::Falling: return down;
    case Direction::Either: return up || down;
  }
  return false;
}

/// Rates dg_i/dt = grad g_i . f(t, x) of all guards, by a one-direction Jet.
template <class Sys>
std::array<double, Sys::kMaxGuards> guard_rates(const Sys& sys, double t,
                                                const std::array<double, Sys::kDim>& x) {
  using J = ceres::Jet<double, 1>;
  const auto f = sys.rhs(t, x);
  std::array<J, Sys::kDim> xj;
  for (int k = 0; k < Sys::kDim; ++k) {
    xj[k].a = x[k];
    xj[k].v[0] = f[k];
  }
  J tj(t, 0);  // dt/dt = 1
  const auto gj = sys.guards(tj, xj);
  std::array<double, Sys::kMaxGuards> r{};
  for (int i = 0; i < Sys::kMaxGuards; ++i) r[i] = gj[i].v[0];
  return r;
}

/// A system whose guards read only the first Sys::kGuardHead components of the state (the
/// variational system of orbits/monodromy.h: x of (x, Phi)) and offers them on that head as
/// head_guards(t, head). crossing_rate differentiates them in kGuardHead directions instead of
/// kDim: the same numbers (the other components of grad_x g are exactly zero), and a Jet of n
/// directions instead of n + n^2 to compile.
template <class Sys>
concept GuardsReadHead = requires {
  Sys::kGuardHead;
}
&&(Sys::kGuardHead < Sys::kDim);

/// The rate of guard i at (t, x) and the scale of the grazing test (kGrazingTol): rate is
/// guard_rates(sys, t, x)[i] (bit for bit), scale = |grad_x g_i| |f(t, x)| + |dg_i/dt|_x|, by a
/// kDim-direction Jet (x; kGuardHead directions for GuardsReadHead) and a one-direction Jet (t).
struct CrossingRate {
  double rate = 0.0, scale = 0.0;
  bool transversal() const { return is_transversal(rate, scale); }
};
template <class Sys>
CrossingRate crossing_rate(const Sys& sys, int i, double t,
                           const std::array<double, Sys::kDim>& x) {
  constexpr int n = Sys::kDim;
  constexpr int m = [] {
    if constexpr (GuardsReadHead<Sys>)
      return Sys::kGuardHead;
    else
      return n;
  }();
  using Jm = ceres::Jet<double, m>;
  using J1 = ceres::Jet<double, 1>;
  CrossingRate c;
  c.rate = guard_rates(sys, t, x)[i];
  std::array<Jm, m> xm;
  std::array<J1, n> x1;
  for (int k = 0; k < m; ++k) xm[k] = Jm(x[k], k);
  for (int k = 0; k < n; ++k) x1[k] = J1(x[k]);
  const Jm gx = [&] {
    if constexpr (GuardsReadHead<Sys>)
      return sys.head_guards(Jm(t), xm)[i];
    else
      return sys.guards(Jm(t), xm)[i];
  }();
  const J1 gt = sys.guards(J1(t, 0), x1)[i];
  const auto f = sys.rhs(t, x);
  double g2 = 0.0, f2 = 0.0;
  for (int k = 0; k < m; ++k) g2 += gx.v[k] * gx.v[k];
  for (int k = 0; k < n; ++k) f2 += f[k] * f[k];
  c.scale = std::sqrt(g2) * std::sqrt(f2) + std::abs(gt.v[0]);
  return c;
}

/// Rule 2: the guard that fires at a segment start, if any (terminal guards first). just_fired is
/// the guard whose reset produced x (excluded), or none at t0.
template <class Sys>
std::optional<int> fires_at_segment_start(const Sys& sys, double t,
                                          const std::array<double, Sys::kDim>& x,
                                          std::optional<int> just_fired = std::nullopt) {
  const auto g = sys.guards(t, x);
  std::optional<int> rates_ready;
  std::array<double, Sys::kMaxGuards> r{};
  std::optional<int> best;
  for (int i = 0; i < sys.num_guards(); ++i) {
    if (just_fired && *just_fired == i) continue;
    const GuardSpec& spec = sys.guard(i);
    if (spec.constraint &&
        (spec.action != GuardAction::Terminate || spec.direction == Direction::Either))
      throw InvalidArgument("guard '" + spec.name +
                            "' is marked as a constraint: expected a terminal guard with "
                            "direction Rising or Falling");
    const bool beyond = (spec.direction == Direction::Rising && g[i] > kOnGuardTol) ||
                        (spec.direction == Direction::Falling && g[i] < -kOnGuardTol);
    // A constraint strictly outside fires where admissible, whatever its rate; any other guard
    // only on its surface, moving in its firing direction.
    if (!(spec.constraint && beyond)) {
      if (!(std::abs(g[i]) <= kOnGuardTol)) continue;
      if (!rates_ready) {
        r = guard_rates(sys, t, x);
        rates_ready = 1;
      }
      const Direction d = spec.direction;
      const bool outward = (d == Direction::Rising && r[i] > 0.0) ||
                           (d == Direction::Falling && r[i] < 0.0) ||
                           (d == Direction::Either && r[i] != 0.0);
      if (!outward) continue;
    }
    if (!sys.admissible(i, t, x)) continue;
    const bool terminal = spec.action == GuardAction::Terminate;
    if (!best || (terminal && sys.guard(*best).action != GuardAction::Terminate)) best = i;
  }
  return best;
}

/// Rule 4: the times of the last zeno_events applied events, in a ring.
class RecentEvents {
 public:
  void push(double t) {
    if (times_.size() < kCapacity) {
      times_.push_back(t);
    } else {
      times_[next_] = t;
    }
    next_ = (next_ + 1) % kCapacity;
    ++count_;
  }
  /// True when the last opt.zeno_events events span less than opt.zeno_window.
  bool is_zeno(const IntegratorOptions& opt) const {
    const std::size_t n = static_cast<std::size_t>(opt.zeno_events);  // <= kMaxZenoEvents
    if (count_ < n) return false;
    const double newest = times_[(next_ + kCapacity - 1) % kCapacity];
    const double oldest = times_[(next_ + kCapacity - n) % kCapacity];
    return newest - oldest < opt.zeno_window;
  }

 private:
  static constexpr std::size_t kCapacity = IntegratorOptions::kMaxZenoEvents;
  std::vector<double> times_;
  std::size_t next_ = 0, count_ = 0;
};

}  // namespace swc::events
