// tests/common/canonical_systems.h — small hybrid systems with answers in closed form, shared by
// every integrator's test suite (one conformance fixture, as Drake's integrator tests do).
//
// Each implements the hybrid-system concept of swc/hybrid/compass_system.h (kDim, kMaxGuards,
// num_guards, guard, rhs, guards, admissible, reset), with rhs, guards and resets templated on the
// scalar type so that they also run on ceres::Jet. Time is in seconds, lengths in metres.
//
//   WallOscillator     x'' = -x, an elastic wall at x = 0 (or a see-through marker), an optional
//                      terminal stop at t_stop; events at pi/2 + k pi from (1, 0).
//   BouncingBall       y'' = -g, floor y = 0 with restitution e; impacts accumulate at t_inf.
//   CeilingBall        y'' = -g thrown up from the floor: an elastic ceiling, then a terminal
//   floor. DoubleCrossing     x' = 1 with the guard (x - r1)(x - r2): two crossings, opposite
//   directions. TwoLevels          x' = 1 with a reset guard at x = l0 (jump by `jump`) and a
//   terminal one at l1.
//   BlowUp             x' = x^2: blows up in finite time (step-size underflow).
//
// A note on rule 2 of integrate/event_rules.h: right after a reset a guard that is zero and whose
// rate points in its firing direction fires at once, except the guard whose reset it was. A reset
// that leaves the state on its own guard moving outward (the identity on the oscillator's wall,
// WallOscillator::Reset::Identity) therefore lets the motion pass through the guard.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "swc/core/math.h"
#include "swc/hybrid/guard.h"

namespace swc::testing {

/// x'' = -x, state (x, v). Guard 0 "wall": g = x in direction wall.direction (Falling by default).
/// Reset: v -> -v (Reflect) or the identity (Identity). Guard 1 "stop": g = t - t_stop, Rising,
/// terminal (present only when t_stop is finite). Crossings of the wall count only for
/// t > t_admissible.
/// Closed form: between events x = x0 cos t + v0 sin t. From (1, 0) with Reflect and Falling the
/// solution is x = |cos t| with events at t_k = pi/2 + k pi, x_minus = (0, -1).
struct WallOscillator {
  enum class Reset { Reflect, Identity };
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 2;

  GuardSpec wall{"wall", Direction::Falling, GuardAction::Reset, Termination::Fell};
  GuardSpec stop{"stop", Direction::Rising, GuardAction::Terminate, Termination::Fell};
  Reset reset_kind = Reset::Reflect;
  double t_admissible = -std::numeric_limits<double>::infinity();
  double t_stop = std::numeric_limits<double>::infinity();

  int num_guards() const { return std::isfinite(t_stop) ? 2 : 1; }
  const GuardSpec& guard(int i) const { return i == 0 ? wall : stop; }
  template <class T>
  std::array<T, 2> rhs(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[1], -x[0]};
  }
  template <class T>
  std::array<T, 2> guards(const T& t, const std::array<T, 2>& x) const {
    return {x[0], std::isfinite(t_stop) ? t - T(t_stop) : T(-1.0)};
  }
  bool admissible(int i, double t, const std::array<double, 2>& /*x*/) const {
    return i != 0 || t > t_admissible;
  }
  template <class T>
  std::array<T, 2> reset(int /*i*/, const T& /*t*/, const std::array<T, 2>& x) const {
    if (reset_kind == Reset::Identity) return x;
    return {x[0], -x[1]};
  }

  /// The smooth flow x(t) from x(0) = x0 (no events).
  static std::array<double, 2> flow(const std::array<double, 2>& x0, double t) {
    return {x0[0] * std::cos(t) + x0[1] * std::sin(t), -x0[0] * std::sin(t) + x0[1] * std::cos(t)};
  }
  /// Event k (k = 0, 1, ...) from (1, 0) with Reflect and Falling: pi/2 + k pi.
  static double reflect_event_time(int k) { return std::numbers::pi * (0.5 + k); }
};

/// A ball y'' = -g, state (y, v), bouncing on the floor y = 0 with restitution 0 < e < 1:
/// guard 0 "floor": g = y, Falling, reset v -> -e v.
/// Closed form from (y0 >= 0, v0): the first impact at t_1 = (v0 + w)/g with speed w =
/// sqrt(v0^2 + 2 g y0); the flights after it last 2 e^k w / g, so the k-th impact (k >= 1) is at
///   t_k = t_1 + (2 e w / g) (1 - e^(k-1)) / (1 - e),
/// and the impacts accumulate at the Zeno time t_inf = t_1 + 2 e w / (g (1 - e)).
struct BouncingBall {
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 1;
  double g = 9.81;  ///< [m/s^2]
  double e = 0.8;   ///< restitution

  int num_guards() const { return 1; }
  const GuardSpec& guard(int /*i*/) const { return spec_; }
  template <class T>
  std::array<T, 2> rhs(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[1], T(-g)};
  }
  template <class T>
  std::array<T, 1> guards(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0]};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int /*i*/, const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0], T(-e) * x[1]};
  }

  double impact_speed(double y0, double v0) const { return std::sqrt(v0 * v0 + 2.0 * g * y0); }
  /// t_k, k >= 1.
  double impact_time(double y0, double v0, int k) const {
    const double w = impact_speed(y0, v0), t1 = (v0 + w) / g;
    return t1 + 2.0 * e * w / g * (1.0 - std::pow(e, k - 1)) / (1.0 - e);
  }
  double zeno_time(double y0, double v0) const {
    const double w = impact_speed(y0, v0);
    return (v0 + w) / g + 2.0 * e * w / (g * (1.0 - e));
  }

 private:
  GuardSpec spec_{"floor", Direction::Falling, GuardAction::Reset, Termination::Fell};
};

/// A ball y'' = -g, state (y, v), thrown up from the floor: guard 0 "ceiling": g = y - h_ceiling,
/// Rising, reset v -> -v (elastic); guard 1 "floor": g = y, Falling, terminal (Termination::Fell).
/// Closed form from (0, v0) with v0^2 > 2 g h_ceiling: the ceiling is hit at
/// t_c = (v0 - sqrt(v0^2 - 2 g h_ceiling)) / g and, by symmetry, the floor at 2 t_c with speed v0.
struct CeilingBall {
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 2;
  double g = 9.81;
  double h_ceiling = 3.0;

  int num_guards() const { return 2; }
  const GuardSpec& guard(int i) const { return specs_[i]; }
  template <class T>
  std::array<T, 2> rhs(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[1], T(-g)};
  }
  template <class T>
  std::array<T, 2> guards(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0] - T(h_ceiling), x[0]};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int /*i*/, const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0], -x[1]};
  }
  double ceiling_time(double v0) const {
    return (v0 - std::sqrt(v0 * v0 - 2.0 * g * h_ceiling)) / g;
  }

 private:
  GuardSpec specs_[2] = {{"ceiling", Direction::Rising, GuardAction::Reset, Termination::Fell},
                         {"floor", Direction::Falling, GuardAction::Terminate, Termination::Fell}};
};

/// x' = 1 (so x = x0 + t), one terminal guard "parabola": g = (x - r1)(x - r2), r1 < r2, in
/// direction spec.direction (Rising by default); from x0 < r1 it falls through zero at x = r1 and
/// rises at x = r2, and g > 0 at both ends of any interval containing both. Crossings count only
/// where x > x_admissible. The flow is exact for any Runge–Kutta method, so one step can be made
/// arbitrarily long.
struct DoubleCrossing {
  static constexpr int kDim = 1;
  static constexpr int kMaxGuards = 1;
  double r1 = 1.0, r2 = 3.0;
  GuardSpec spec{"parabola", Direction::Rising, GuardAction::Terminate, Termination::Fell};
  double x_admissible = -std::numeric_limits<double>::infinity();

  int num_guards() const { return 1; }
  const GuardSpec& guard(int /*i*/) const { return spec; }
  template <class T>
  std::array<T, 1> rhs(const T& /*t*/, const std::array<T, 1>& /*x*/) const {
    return {T(1.0)};
  }
  template <class T>
  std::array<T, 1> guards(const T& /*t*/, const std::array<T, 1>& x) const {
    return {(x[0] - T(r1)) * (x[0] - T(r2))};
  }
  bool admissible(int, double, const std::array<double, 1>& x) const { return x[0] > x_admissible; }
  template <class T>
  std::array<T, 1> reset(int /*i*/, const T& /*t*/, const std::array<T, 1>& x) const {
    return x;
  }
};

/// x' = 1 with guard 0 "level0": g = x - l0, Rising, reset x -> x + jump (jump > 0 moves the state
/// off the guard), and guard 1 "level1": g = x - l1, Rising, terminal (Termination::Fell).
/// From x0 = 0 with l0 < l1 - jump: events at t = l0 and t = l1 - jump. With l0 = l1 both guards
/// fire together and the terminal one wins (rule 3).
struct TwoLevels {
  static constexpr int kDim = 1;
  static constexpr int kMaxGuards = 2;
  double l0 = 1.0, l1 = 3.0, jump = 0.5;

  int num_guards() const { return 2; }
  const GuardSpec& guard(int i) const { return specs_[i]; }
  template <class T>
  std::array<T, 1> rhs(const T& /*t*/, const std::array<T, 1>& /*x*/) const {
    return {T(1.0)};
  }
  template <class T>
  std::array<T, 2> guards(const T& /*t*/, const std::array<T, 1>& x) const {
    return {x[0] - T(l0), x[0] - T(l1)};
  }
  bool admissible(int, double, const std::array<double, 1>&) const { return true; }
  template <class T>
  std::array<T, 1> reset(int /*i*/, const T& /*t*/, const std::array<T, 1>& x) const {
    return {x[0] + T(jump)};
  }

 private:
  GuardSpec specs_[2] = {{"level0", Direction::Rising, GuardAction::Reset, Termination::Fell},
                         {"level1", Direction::Rising, GuardAction::Terminate, Termination::Fell}};
};

/// dx/dt = x^2, no guards: x = 1 / (t_b - t) from x(0) = 1 / t_b blows up at t_b (from x(0) = 1
/// at t = 1).
struct BlowUp {
  static constexpr int kDim = 1;
  static constexpr int kMaxGuards = 1;
  GuardSpec spec{"never", Direction::Rising, GuardAction::Reset, Termination::Fell};
  int num_guards() const { return 0; }
  const GuardSpec& guard(int) const { return spec; }
  template <class T>
  std::array<T, 1> rhs(const T&, const std::array<T, 1>& x) const {
    return {x[0] * x[0]};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 1>&) const {
    return {T(-1.0)};
  }
  bool admissible(int, double, const std::array<double, 1>&) const { return true; }
  template <class T>
  std::array<T, 1> reset(int, const T&, const std::array<T, 1>& x) const {
    return x;
  }
};

/// dx/dt = 1, except that f is NaN once x > x_nan (a test-only branch on the value;
/// x_nan = -inf: everywhere).
struct NanFlow {
  static constexpr int kDim = 1;
  static constexpr int kMaxGuards = 1;
  double x_nan = 0.5;
  GuardSpec spec{"never", Direction::Rising, GuardAction::Reset, Termination::Fell};
  int num_guards() const { return 0; }
  const GuardSpec& guard(int) const { return spec; }
  template <class T>
  std::array<T, 1> rhs(const T&, const std::array<T, 1>& x) const {
    if (x[0] > T(x_nan)) return {T(std::numeric_limits<double>::quiet_NaN())};
    return {T(1.0)};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 1>&) const {
    return {T(-1.0)};
  }
  bool admissible(int, double, const std::array<double, 1>&) const { return true; }
  template <class T>
  std::array<T, 1> reset(int, const T&, const std::array<T, 1>& x) const {
    return x;
  }
};

/// A ball on a table that oscillates vertically, s(t) = A sin(omega t), autonomous with the time
/// as a state: x = (y, v, theta), y' = v, v' = -g, theta' = 1. Guard 0 "table":
/// g = y - A sin(omega theta), Falling; reset (impact with restitution e, table much heavier):
///   v+ = (1 + e) s'(theta) - e v-,   s'(theta) = A omega cos(omega theta).
/// Closed form (derived in tests/orbits/bifurcation_test.cc): the period-1 orbits with one impact
/// every n table periods, T = 2 pi n / omega, leave at phase phi = omega theta* with
/// cos phi = A_fold / A and v+ = g T / 2; they exist for A >= A_fold (a fold, multiplier 1) and
/// the branch with sin phi > 0 is stable up to its period doubling at A_pd (multiplier -1).
struct VibratingTableBall {
  static constexpr int kDim = 3;
  static constexpr int kMaxGuards = 1;
  double g = 9.81, e = 0.5, omega = 2.0 * std::numbers::pi, A = 0.3;
  GuardSpec spec{"table", Direction::Falling, GuardAction::Reset, Termination::Fell};
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const { return spec; }
  template <class T>
  std::array<T, 3> rhs(const T&, const std::array<T, 3>& x) const {
    return {x[1], T(-g), T(1.0)};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 3>& x) const {
    return {x[0] - T(A) * swc::math::sin(T(omega) * x[2])};
  }
  bool admissible(int, double, const std::array<double, 3>&) const { return true; }
  template <class T>
  std::array<T, 3> reset(int, const T&, const std::array<T, 3>& x) const {
    const T sdot = T(A * omega) * swc::math::cos(T(omega) * x[2]);
    return {x[0], T(1.0 + e) * sdot - T(e) * x[1], x[2]};
  }
  double flight_time(int n) const { return 2.0 * std::numbers::pi * n / omega; }
  /// A_fold = g T (1 - e) / (2 omega (1 + e)).
  double amplitude_fold(int n) const {
    return g * flight_time(n) * (1.0 - e) / (2.0 * omega * (1.0 + e));
  }
  /// A_pd = sqrt(A_fold^2 + (2 g (1 + e^2) / (omega^2 (1 + e)^2))^2).
  double amplitude_period_doubling(int n) const {
    const double c = 2.0 * g * (1.0 + e * e) / (omega * omega * (1.0 + e) * (1.0 + e));
    return std::hypot(amplitude_fold(n), c);
  }
};

}  // namespace swc::testing
