// swc/integrate/event_search.h — the event search of one accepted step, written once for every
// backend: the sides of guards that start on their surface (rule 2 of integrate/event_rules.h),
// the location of a crossing (rule 1) and the choice of the earliest admissible candidate
// (rules 1 and 3). The DOP853 driver (integrate/hybrid_lane.h: scalar, every SIMD lane, the Jet
// maps) runs it on a step's 7th-order dense output; the CVODES event loop
// (lib/src/integrate/cvodes_event_loop.cc) on CVODES' interpolating polynomial. A backend differs
// only in how it samples: it hands earliest_event the sample times of the step and a view of the
// step (the Step requirements below).
//
// Segment-start sides (StartSides). At a segment start (t0, and right after every reset) every
// guard within kOnGuardTol of its surface whose rate dg/dt is nonzero counts as being on the side
// s = sign(dg/dt) its rate points to, until it has left its surface: while its later samples
// (in this step and the following ones) are within kOnGuardTol of zero and not on side s, they
// count as on side s (the rounding of g cannot tell the sides apart there, and the state has not
// yet moved past it); the first sample on side s, or beyond kOnGuardTol on the other side, ends
// the assumption. So
//   * the start itself is never a crossing, whatever the sign of the rounded g (a reset that
//     leaves the state on a guard, such as a velocity reversal at a wall);
//   * a return to the surface, however soon, is one: from an assumed sample, a point really on
//     side s is found by halving towards it (at most 60 times), and the crossing is located from
//     there; when there is none (an excursion below the rounding of g), the guard fires where the
//     halving ended;
//   * the assumption depends on the values of g only, not on the step sizes, so a backend whose
//     first steps after a reset are shorter than the rounding of g divided by its rate (CVODES at
//     order 1) sees the same events as one whose first step is long (DOP853).
// A zero rate (a grazing start) leaves the samples as they are.
//
// The earliest candidate (earliest_event). For each guard i and each subinterval [ts_j, ts_j+1]
// whose (side-corrected) samples cross zero in the guard's direction (events::crosses), the
// crossing is located by Anderson–Björck false position (locate_crossing) to `tol`; the located
// time is the end of the final bracket on the firing side (so g(x_minus) lies on the firing side).
// An inadmissible crossing is skipped (Step::skipped is told of it) and the search of that guard
// goes on in its later subintervals. The earliest admissible crossing over all guards wins; one
// within `tol` of it replaces it only when it is terminal and the earlier one is not (rule 3).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "swc/hybrid/guard.h"
#include "swc/integrate/event_rules.h"

namespace swc::events {

/// Locates a crossing of a guard g in direction d inside [a, b], given ga = g(a) and gb = g(b)
/// with crosses(d, ga, gb). Returns t in (a, b] with crosses(d, ga, g(t)) (the firing side) at
/// most tol (or one ulp) after a point found on the non-firing side (that point in *a_out).
/// Anderson–Björck false position; every trial point keeps tol/4 from the bracket's ends (so a
/// one-sided approach closes the bracket), and bisection is used whenever two iterations have not
/// halved it.
template <class G>
double locate_crossing(const G& g, Direction d, double a, double ga, double b, double gb,
                       double tol, double* a_out = nullptr) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double g_left = ga;
  double fa = ga, fb = gb;
  int side = 0;                 // which end moved last: -1 a, +1 b
  double w1 = kInf, w2 = kInf;  // the bracket's width one and two iterations ago
  for (int it = 0; it < 400 && b - a > tol; ++it) {
    const double width = b - a, margin = 0.25 * tol;
    double c = a + 0.5 * width;
    if (width <= 0.5 * w2 && fb != fa) {
      const double s = b - fb * (width / (fb - fa));
      if (s > a && s < b) c = std::clamp(s, a + margin, b - margin);
    }
    if (!(c > a && c < b)) break;  // a and b are neighbouring doubles
    const double gc = g(c);
    if (crosses(d, g_left, gc)) {
      if (side == +1) {  // a kept twice: scale its value
        const double m = 1.0 - gc / fb;
        fa *= m > 0.0 ? m : 0.5;
      }
      b = c;
      fb = gc;
      side = +1;
    } else {
      if (side == -1) {
        const double m = 1.0 - gc / fa;
        fb *= m > 0.0 ? m : 0.5;
      }
      a = c;
      fa = gc;
      side = -1;
    }
    w2 = w1;
    w1 = width;
  }
  if (a_out != nullptr) *a_out = a;
  return b;
}

/// The segment-start sides of the guards (see the top of this header). Flags holds one signed
/// char per guard: std::array<signed char, G> for a fixed guard count, std::vector<signed char>
/// for a runtime one.
template <class Flags>
class StartSides {
 public:
  /// At a segment start with guard values g[0..m-1]: marks every guard within kOnGuardTol of its
  /// surface with the sign of its rate. rates() returns the m rates dg_i/dt (indexable); it is
  /// called only when some guard is on its surface.
  template <class Rates>
  void mark(int m, const double* g, const Rates& rates) {
    if constexpr (requires(Flags f) { f.assign(std::size_t{}, 0); }) {
      side_.assign(static_cast<std::size_t>(m), 0);
      left_.assign(static_cast<std::size_t>(m), 0);
    } else {
      side_.fill(0);
      left_.fill(0);
    }
    active_ = false;
    bool any = false;
    for (int i = 0; i < m; ++i) any |= std::abs(g[i]) <= kOnGuardTol;
    if (!any) return;
    const auto r = rates();
    for (int i = 0; i < m; ++i) {
      if (!(std::abs(g[i]) <= kOnGuardTol)) continue;
      side_[i] = r[i] > 0.0 ? 1 : r[i] < 0.0 ? -1 : 0;
      active_ |= side_[i] != 0;
    }
  }

  /// Whether some guard still counts as on its side (a step then always needs the search).
  bool active() const { return active_; }
  /// The side guard i counts as being on (+1, -1), or 0.
  int side(int i) const { return side_[i]; }

  /// The values the crossing test sees for guard i in a step with samples v[0..M] (v[0] at the
  /// step's start): a marked guard's assumed samples are replaced by its side (assumed[j] =
  /// true), up to the first sample that ends the assumption (which is then noted for
  /// end_of_step).
  template <std::size_t K>
  void apply(int i, std::array<double, K>& v, std::array<bool, K>& assumed) {
    if (side_[i] == 0) return;
    const double s = side_[i];
    v[0] = s;
    assumed[0] = true;
    for (std::size_t j = 1; j < K; ++j) {
      if (v[j] * s > 0.0 || !(std::abs(v[j]) <= kOnGuardTol)) {
        left_[i] = 1;  // on its side, or beyond the surface on the other one
        return;
      }
      v[j] = s;
      assumed[j] = true;
    }
  }

  /// After an accepted step without an event: the guards that left their surface in it are no
  /// longer marked.
  void end_of_step(int m) {
    if (!active_) return;
    active_ = false;
    for (int i = 0; i < m; ++i) {
      if (left_[i] != 0) side_[i] = 0;
      left_[i] = 0;
      active_ |= side_[i] != 0;
    }
  }

 private:
  Flags side_{}, left_{};
  bool active_ = false;
};

/// A candidate event: guard, located time t (the bracket's end on the firing side), t_left (its
/// end on the non-firing side, t_left <= t) and the state X at t.
template <class X>
struct Candidate {
  int guard;
  double t;
  double t_left;
  X x;
};

/// Halvings towards an assumed sample in search of a point really on the guard's side.
inline constexpr int kSideHalvings = 60;

/// The earliest admissible crossing in one accepted step (see the top of this header), or none.
/// ts[0..M] are the step's sample times (ts[0] its start, ts[M] its end); tol = event_time_tol.
/// The step view provides, for guards i < step.num_guards() and samples j = 0..M:
///   step.spec(i)             const GuardSpec&
///   step.sample(j, i)        g_i at ts[j] (j = 0: the value at the step's start)
///   step.value(i, t)         g_i(t) on the step's interpolant, t in [ts[0], ts[M]]
///   step.state(t)            the state at t (a value type X; at ts[M] the step's end state)
///   step.admissible(i, t, x) whether a crossing of guard i at (t, x) counts
///   step.skipped(t)          told of every inadmissible crossing (its time)
template <std::size_t K, class Flags, class Step>
auto earliest_event(const std::array<double, K>& ts, double tol, StartSides<Flags>& sides,
                    Step& step) -> std::optional<Candidate<decltype(step.state(0.0))>> {
  using X = decltype(step.state(0.0));
  constexpr int M = static_cast<int>(K) - 1;
  std::optional<Candidate<X>> best;
  for (int i = 0; i < step.num_guards(); ++i) {
    const GuardSpec& spec = step.spec(i);
    const Direction d = spec.direction;
    const bool terminal = spec.action == GuardAction::Terminate;
    std::array<double, K> v;
    std::array<bool, K> assumed{};
    for (int j = 0; j <= M; ++j) v[j] = step.sample(j, i);
    sides.apply(i, v, assumed);
    const auto gi = [&step, i](double t) { return step.value(i, t); };
    for (int j = 0; j < M; ++j) {
      if (best && ts[j] > best->t + tol) break;  // cannot be earlier or simultaneous
      double a = ts[j], ga = v[j];
      if (!crosses(d, ga, v[j + 1])) continue;
      if (assumed[j]) {
        // A return from the side the rate points to: locate it from a point that really is on
        // that side, found by halving towards ts[j].
        const double side = sides.side(i);
        double tau = ts[j + 1] - ts[j];
        for (int k = 0; k < kSideHalvings; ++k) {
          tau *= 0.5;
          a = ts[j] + tau;
          ga = gi(a);
          if (!crosses(d, side, ga)) break;
        }
        if (crosses(d, side, ga)) {  // an excursion below the rounding of g: fires here
          X xr = step.state(a);
          if (!step.admissible(i, a, xr)) {
            step.skipped(a);
          } else if (!best || a < best->t - tol) {
            best = Candidate<X>{i, a, ts[j], std::move(xr)};
          }
          break;
        }
      }
      double t_left = a;
      const double tr = locate_crossing(gi, d, a, ga, ts[j + 1], v[j + 1], tol, &t_left);
      X xr = step.state(tr);
      if (!step.admissible(i, tr, xr)) {
        step.skipped(tr);
        continue;
      }
      bool take = !best || tr < best->t - tol;
      if (best && std::abs(tr - best->t) <= tol)
        take = terminal && step.spec(best->guard).action != GuardAction::Terminate;
      if (take) best = Candidate<X>{i, tr, t_left, std::move(xr)};
      break;
    }
  }
  return best;
}

}  // namespace swc::events
