// swc/integrate/zeno_accumulation.h — detecting a Zeno accumulation of events from the event
// sequence, and estimating where and when it accumulates (rule 5 of integrate/event_rules.h).
//
// A hybrid run whose resets come ever faster, with inter-event intervals d_k = t_k - t_{k-1}
// shrinking geometrically (d_{k+1} / d_k -> r < 1), has infinitely many events before the finite
// time t_inf = t_n + d_n r / (1 - r). Examples: the bouncing ball (r = e exactly), and SWC with
// the impact R1 near L+ (Theorem 3.2): on the reduced model every exchange multiplies the momentum
// by c = cos(2 qbar), and an excursion from the exchange surface with momentum P lasts
//   T(P) = 2 int_0^P dp / (G |sin q(p)|),  cos q(p) = cos qbar + (P^2 - p^2) / (2 M_c G),
//        = 2 P / (G sin qbar) (1 + O(P^2)),
// so d_{k+1} / d_k -> c, the limit being the point (+-qbar, 0) of L+.
//
// The rule. After every applied reset (times t_k, post-reset states x_k) the detector looks at the
// last K = IntegratorOptions::accumulation_events events, i.e. K - 1 intervals, and their stride-2
// ratios s_j = d_j / d_{j-2} (stride 2 so that resets alternating between two guards, as the
// exchanges '+' and '-' near L+, are treated alike; for a geometric sequence s = r^2). It fires
// when all of
//   (a) every d_j > 0 and every s_j lies in (0, 1),
//   (b) max_j |s_j - s_last| <= accumulation_ratio_tol (the ratios have converged),
//   (c) the remaining time t_inf - t_n (below) is positive and at most accumulation_window,
// hold. Then, with the stride-2 subsequence u_0..u_4 = t_{n-8}, t_{n-6}, ..., t_n,
//   t_inf = Aitken^2(u):  A_j = Aitken(u_j, u_{j+1}, u_{j+2}), t_inf = Aitken(A_0, A_1, A_2),
//   x_inf = Aitken(x_{n-4}, x_{n-2}, x_n) componentwise,
//   ratio = sqrt((u_4 - u_3) / (u_3 - u_2))         (the per-event ratio r),
// where Aitken(v0, v1, v2) = v2 - (v2 - v1)^2 / ((v2 - v1) - (v1 - v0)) when the increments have
// one sign and shrink, else v2 (so a converged or constant component is kept as it is). The second
// Aitken pass removes the next geometric component of t_k: on the reduced SWC model
// t_inf - t_k = a c^k + b c^{3k} + ... (T(P) = alpha P + beta P^3 + ...), and a single pass
// leaves an error of order 1e-7 s at the default window, the iterated one about 1e-10 s
// (tests/integrate/zeno_accumulation_test.cc measures it against the closed-form series). The run
// ends with Termination::StoppedAtLimitSet ("stopped_at_L+") at (t_n, x_n), the last state
// actually integrated; t_inf and x_inf are reported in HybridRunResult::accumulation_time and
// accumulation_state. Both are exact for an exactly geometric sequence of intervals and of state
// increments (the bouncing ball).
// Condition (c) keeps periodic gaits and slowly converging walkers (r -> 1) out: their remaining
// "time" is unbounded.
//
//   events::AccumulationDetector acc(n);
//   ... after every reset: if (acc.push(t, x_plus, opt)) { use acc.time(), acc.state(); stop }
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "swc/core/validate.h"
#include "swc/integrate/hybrid_run.h"

namespace swc::events {

class AccumulationDetector {
 public:
  explicit AccumulationDetector(int dim) : dim_(dim) {}

  /// Told of every applied reset (time t, post-reset state x of dim entries). Returns true when
  /// the accumulation rule fires; the estimates are then available. Always false when
  /// opt.accumulation_events == 0.
  bool push(double t, const double* x, const IntegratorOptions& opt) {
    const int k_events = opt.accumulation_events;
    if (k_events == 0) return false;
    if (times_.empty()) {
      times_.assign(static_cast<std::size_t>(k_events), 0.0);
      states_.assign(kStates * static_cast<std::size_t>(dim_), 0.0);
    }
    const std::size_t cap = times_.size();
    times_[count_ % cap] = t;
    double* slot = state_at(count_);
    for (int i = 0; i < dim_; ++i) slot[i] = x[i];
    ++count_;
    if (count_ < cap) return false;
    const auto time_at = [&](std::size_t age) {  // age 0 = newest
      return times_[(count_ - 1 - age) % cap];
    };
    const std::size_t nd = cap - 1;  // intervals in the window
    const auto d = [&](std::size_t age) { return time_at(age) - time_at(age + 1); };
    for (std::size_t a = 0; a < nd; ++a)
      if (!(d(a) > 0.0)) return false;
    const double s_last = d(0) / d(2);
    if (!(s_last > 0.0 && s_last < 1.0)) return false;
    for (std::size_t a = 0; a + 2 < nd; ++a) {
      const double s = d(a) / d(a + 2);
      if (!(s > 0.0 && s < 1.0)) return false;
      if (!(std::abs(s - s_last) <= opt.accumulation_ratio_tol)) return false;
    }
    // Stride-2 subsequence u_0..u_4 = t_{n-8}, ..., t_{n-2}, t_n; Aitken on it, twice.
    std::array<double, 5> u;
    for (int j = 0; j < 5; ++j) u[j] = time_at(static_cast<std::size_t>(2 * (4 - j)));
    std::array<double, 3> a1;
    for (int j = 0; j < 3; ++j) a1[j] = aitken(u[j], u[j + 1], u[j + 2], u[j + 2]);
    const double t_inf = aitken(a1[0], a1[1], a1[2], a1[2]);
    const double remaining = t_inf - t;
    if (!(remaining > 0.0 && remaining <= opt.accumulation_window)) return false;
    s_ = (u[4] - u[3]) / (u[3] - u[2]);
    remaining_ = remaining;
    t_inf_ = t_inf;
    const double* x_n = slot;
    const double* x_n2 = state_at(count_ - 3);
    const double* x_n4 = state_at(count_ - 5);
    x_inf_.resize(static_cast<std::size_t>(dim_));
    for (int i = 0; i < dim_; ++i) x_inf_[i] = aitken(x_n4[i], x_n2[i], x_n[i], x_n[i]);
    return true;
  }

  /// The estimates of the last firing of push().
  double time() const { return t_inf_; }           ///< t_inf [s]
  double remaining() const { return remaining_; }  ///< t_inf - t_n [s]
  double ratio() const { return std::sqrt(s_); }   ///< per-event ratio r of the intervals
  const std::vector<double>& state() const { return x_inf_; }  ///< x_inf

  /// Aitken's Delta^2 limit of v0, v1, v2 when they converge monotonically (the increments have
  /// one sign and shrink), else `otherwise`.
  static double aitken(double v0, double v1, double v2, double otherwise) {
    const double d1 = v1 - v0, d2 = v2 - v1;
    if (!(d1 * d2 > 0.0 && std::abs(d2) < std::abs(d1))) return otherwise;
    return v2 - d2 * (d2 / (d2 - d1));
  }

 private:
  static constexpr std::size_t kStates = 5;  ///< post-reset states kept: x_{n-4} .. x_n
  double* state_at(std::size_t k) {
    return &states_[(k % kStates) * static_cast<std::size_t>(dim_)];
  }

  int dim_;
  std::vector<double> times_;   ///< ring of the last K event times
  std::vector<double> states_;  ///< ring of the last kStates post-reset states
  std::size_t count_ = 0;
  double s_ = 0.0, remaining_ = 0.0, t_inf_ = 0.0;
  std::vector<double> x_inf_;
};

/// The message of a run that rule 5 ended: the detector's estimates and the last event (guard
/// `guard_name` at `where`, e.g. "t = 4.7"). One text for every backend.
inline std::string accumulation_message(const AccumulationDetector& acc,
                                        const std::string& guard_name, const std::string& where) {
  return "the events accumulate (rule 5): interval ratio " + format_double(acc.ratio()) +
         ", accumulation at t_inf = " + format_double(acc.time()) + " s, " +
         format_double(acc.remaining()) + " s after the last event (guard '" + guard_name +
         "') at " + where;
}

}  // namespace swc::events
