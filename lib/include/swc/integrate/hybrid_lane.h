// swc/integrate/hybrid_lane.h — the control logic of one DOP853 hybrid run, apart from the
// arithmetic of its steps.
//
// A HybridLane is one trajectory's state machine: step-size control, the clipping of the last
// step, guard crossings, their location on the dense output, resets, the event rules of
// integrate/event_rules.h, terminations, recording and counters. It does not evaluate the
// Runge–Kutta stages itself; a driver does:
//
//   HybridLane<Sys> lane(sys, opt, t0, x0);
//   StepRequest<N> rq;
//   while (lane.begin_step(rq)) {          // false once the run has ended
//     StepOutcome<N, G> out = ...;         // trial step of length rq.h from (rq.t, rq.x, rq.k0)
//     lane.end_step(rq, out);
//   }
//   HybridRunResult<N> r = lane.take_result();
//
// The scalar driver (dop853_hybrid.h) computes the outcome with double arithmetic; the batched
// driver (batch.h) computes the outcomes of W lanes at once on SIMD batches and hands each lane
// its own. Both run this same logic, so a trajectory's result differs between them only by the
// rounding of the arithmetic kernels, and not at all between batch widths or thread counts.
//
// The outcome of a step (StepOutcome) must hold: err, Hairer's error norm of the trial (any value
// when !finite); finite, whether the trial solution y1 and, when err <= 1, k12 = f(t_new, y1) are
// finite; and, when finite and err <= 1, y1, k12, the dense output of the step (build_dense) and
// the guard values at theta = j / kGuardSubintervals, j = 1..kGuardSubintervals, of the dense
// output (the last one at (t_new, y1)), where t_new = rq.t_new.
//
// Semantics (unchanged from the scalar integrator, see dop853_hybrid.h for the full statement):
// Hairer's controller (safety 0.9, h_new/h in [0.333, 6]); Hairer's initial step at every segment
// start; the last step clipped to end exactly at t_end (stretched when it would end within 1 % of
// its length before t_end); a non-finite trial retried with h / 10; guards sampled at the step's
// ends and kGuardSubintervals - 1 interior points; crossings located by Anderson–Björck false
// position to event_time_tol; inadmissible crossings skipped; simultaneous crossings resolved by
// rule 3; resets, rule 2 at segment starts (the guard that just fired excluded), the Zeno
// accumulation detector (rule 5, zeno_accumulation.h), Zeno (rule 4), max_events, max_steps,
// step-size underflow, non-finite states.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/integrate/zeno_accumulation.h"

namespace swc::dop853 {

/// Guards are sampled at the ends of every accepted step and at this many minus one interior
/// points of its dense output.
inline constexpr int kGuardSubintervals = 4;

/// Locates a crossing of a guard g in direction d inside [a, b], given ga = g(a) and gb = g(b)
/// with events::crosses(d, ga, gb). Returns t in (a, b] with crosses(d, ga, g(t)) (the firing side)
/// at most tol (or one ulp) after a point found on the non-firing side. Anderson–Björck false
/// position; every trial point keeps tol/4 from the bracket's ends (so a one-sided approach
/// closes the bracket), and bisection is used whenever two iterations have not halved it.
template <class G>
double locate_crossing(const G& g, Direction d, double a, double ga, double b, double gb,
                       double tol) {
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
    if (events::crosses(d, g_left, gc)) {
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
  return b;
}

/// The step a lane asks for: length h from (t, x) with k0 = f(t, x); t_new is where it ends
/// (t + h, or exactly t_end for the last step).
template <int N>
struct StepRequest {
  double t = 0.0, h = 0.0, t_new = 0.0;
  double err_old = 1e-4;  ///< the controller's memory: max(err, 1e-4) of the last accepted step
  bool last = false;
  std::array<double, N> x{}, k0{};
};

/// What a driver computed for a StepRequest (see the top of this header).
template <int N, int G>
struct StepOutcome {
  double err = 0.0;
  bool finite = true;
  /// h_new / h: accept_factor(err, rq.err_old) when err <= 1, else reject_factor(err), with
  /// Hairer's default ControllerParams (the driver computes it, vectorised where it can).
  double h_factor = 1.0;
  std::array<double, N> y1{}, k12{};
  DenseOutput<double, N> dense;
  std::array<std::array<double, G>, kGuardSubintervals> g;  ///< g[j-1]: at theta = j / M
  long rhs_evaluations = 0;  ///< evaluations of f the driver spent on this step
};

/// One hybrid run's control logic (see the top of this header).
template <class Sys>
class HybridLane {
 public:
  static constexpr int N = Sys::kDim;
  static constexpr int G = Sys::kMaxGuards;
  static constexpr int M = kGuardSubintervals;
  using State = std::array<double, N>;

  /// Starts the run at (t0, x0): records x0 and applies rule 2. The options must outlive the lane.
  HybridLane(const Sys& sys, const IntegratorOptions& opt, double t0, const State& x0)
      : sys_(&sys), opt_(&opt), t0_(t0), t_(t0), x_(x0) {
    record(t_, x_);
    start_segment(true, std::nullopt);
  }

  bool done() const { return done_; }
  double t() const { return t_; }
  const State& x() const { return x_; }

  /// Fills rq with the next step, or ends the run (budgets, underflow) and returns false.
  bool begin_step(StepRequest<N>& rq) {
    if (done_) return false;
    if (r_.steps + r_.rejected_steps >= opt_->max_steps) {
      finish(Termination::MaxSteps, t_, x_,
             "max_steps = " + std::to_string(opt_->max_steps) + " used up at " + at(t_) +
                 " after " + counts());
      return false;
    }
    const double t_end = opt_->t_end;
    double h = std::min(h_, h_max_);
    bool last = false;
    if (t_ + 1.01 * h >= t_end) {
      h = t_end - t_;
      last = true;
    } else if (h < opt_->h_min * std::max(1.0, std::abs(t_))) {
      if (non_finite_) {
        finish(Termination::NonFiniteState, t_, x_,
               "the state or its derivative is not finite in every step beyond " + at(t_) +
                   " down to h = " + format_double(h) + ", after " + counts());
      } else {
        finish(Termination::StepSizeUnderflow, t_, x_,
               "step size h = " + format_double(h) + " fell below h_min max(1, |t|) = " +
                   format_double(opt_->h_min * std::max(1.0, std::abs(t_))) + " at " + at(t_) +
                   " after " + counts());
      }
      return false;
    }
    rq.t = t_;
    rq.h = h;
    rq.last = last;
    rq.t_new = last ? t_end : t_ + h;
    rq.err_old = err_old_;
    rq.x = x_;
    rq.k0 = k0_;
    return true;
  }

  /// Consumes the outcome of the step rq (see StepOutcome).
  void end_step(const StepRequest<N>& rq, const StepOutcome<N, G>& out) {
    r_.rhs_evaluations += out.rhs_evaluations;
    const double h = rq.h;
    if (!out.finite) {
      ++r_.rejected_steps;
      h_ = h * kNonFiniteShrink;
      last_rejected_ = non_finite_ = true;
      return;
    }
    if (out.err > 1.0) {
      ++r_.rejected_steps;
      h_ = h * out.h_factor;
      last_rejected_ = true;
      non_finite_ = false;
      return;
    }
    double h_next = h * out.h_factor;
    if (last_rejected_) h_next = std::min(h_next, h);
    err_old_ = std::max(out.err, 1e-4);
    last_rejected_ = non_finite_ = false;
    ++r_.steps;
    h_ = h_next;
    dense_ = &out.dense;
    const double t_new = rq.t_new;
    if (sys_->num_guards() > 0) {
      if (const std::optional<Found> ev = find_event(rq, out)) {
        if (opt_->output_dt > 0.0) {
          sample_until(ev->t, false, t_new, out.y1);
          while (t0_ + static_cast<double>(next_sample_) * opt_->output_dt <= ev->t) ++next_sample_;
        }
        if (fire(ev->guard, ev->t, ev->x)) start_segment(false, ev->guard);
        dense_ = nullptr;
        return;
      }
      departing_.fill(false);
    }
    if (opt_->output_dt > 0.0)
      sample_until(t_new, true, t_new, out.y1);
    else if (!rq.last)
      record(t_new, out.y1);
    dense_ = nullptr;
    t_ = t_new;
    x_ = out.y1;
    g_ = out.g[M - 1];
    k0_ = out.k12;
    if (rq.last) finish_at_end();
  }

  /// The result; call once, after done().
  HybridRunResult<N> take_result() {
    if (opt_->record_trajectory &&
        (r_.t.empty() || r_.t.back() != r_.t_final || r_.x.back() != r_.x_final))
      record(r_.t_final, r_.x_final);
    return std::move(r_);
  }

 private:
  struct Found {
    int guard;
    double t;
    State x;
  };

  std::string at(double t) const { return "t = " + format_double(t); }

  std::string counts() const {
    return std::to_string(r_.steps) + " steps (" + std::to_string(r_.rejected_steps) +
           " rejected), " + std::to_string(applied_) + " resets";
  }

  void finish(Termination why, double t, const State& x, std::string message) {
    r_.termination = why;
    r_.message = std::move(message);
    r_.t_final = t;
    r_.x_final = x;
    done_ = true;
  }

  void record(double t, const State& x) {
    if (!opt_->record_trajectory) return;
    r_.t.push_back(t);
    r_.x.push_back(x);
  }

  /// Output samples t0 + k output_dt inside (t_a, t] (or (t_a, t) when !inclusive); none within
  /// 1e-12 max(1, |t_end|) of t_end, whose state is recorded at the end of the run.
  void sample_until(double t, bool inclusive, double t_b, const State& x_b) {
    if (!opt_->record_trajectory || opt_->output_dt <= 0.0) return;
    const double t_last = opt_->t_end - 1e-12 * std::max(1.0, std::abs(opt_->t_end));
    for (;; ++next_sample_) {
      const double ts = t0_ + static_cast<double>(next_sample_) * opt_->output_dt;
      if (ts > t || (!inclusive && ts == t) || ts >= t_last) break;
      record(ts, ts == t_b ? x_b : dense_->at_time(ts));
    }
  }

  /// Applies the event of guard i at (t, x_minus). Returns false when the run ends.
  bool fire(int i, double t, const State& x_minus) {
    const GuardSpec& g = sys_->guard(i);
    if (applied_ >= opt_->max_events) {
      finish(Termination::MaxEvents, t, x_minus,
             "max_events = " + std::to_string(opt_->max_events) + " used up: guard '" + g.name +
                 "' would fire again at " + at(t) + " after " + counts());
      return false;
    }
    if (g.action == GuardAction::Terminate) {
      if (opt_->record_events) r_.events.push_back({t, i, x_minus, x_minus});
      record(t, x_minus);
      finish(g.termination, t, x_minus,
             "guard '" + g.name + "' fired at " + at(t) + " after " + counts());
      return false;
    }
    const State x_plus = sys_->reset(i, t, x_minus);
    if (!all_finite(x_plus)) {
      finish(Termination::NonFiniteState, t, x_minus,
             "the reset of guard '" + g.name + "' gave a state that is not finite at " + at(t));
      return false;
    }
    ++applied_;
    const EventRecord<N> ev{t, i, x_minus, x_plus};
    if (opt_->record_events) r_.events.push_back(ev);
    recent_.push(t);
    record(t, x_minus);
    record(t, x_plus);
    t_ = t;
    x_ = x_plus;
    if (accumulation_.push(t, x_plus.data(), *opt_)) {
      r_.accumulation_time = accumulation_.time();
      r_.accumulation_ratio = accumulation_.ratio();
      for (int k = 0; k < N; ++k) r_.accumulation_state[k] = accumulation_.state()[k];
      finish(Termination::StoppedAtLimitSet, t, x_plus,
             "the events accumulate (rule 5): interval ratio " +
                 format_double(accumulation_.ratio()) +
                 ", accumulation at t_inf = " + format_double(accumulation_.time()) + " s, " +
                 format_double(accumulation_.remaining()) + " s after the last event (guard '" +
                 g.name + "') at " + at(t));
      return false;
    }
    if (recent_.is_zeno(*opt_)) {
      finish(Termination::Zeno, t, x_plus,
             std::to_string(opt_->zeno_events) +
                 " events within zeno_window = " + format_double(opt_->zeno_window) +
                 " s, the last (guard '" + g.name + "') at " + at(t));
      return false;
    }
    return true;
  }

  /// Rule 2 at (t_, x_), then f, the guards and a first step. just_fired is the guard whose reset
  /// produced x_ (excluded from rule 2), or none at t0.
  void start_segment(bool first, std::optional<int> just_fired) {
    while (const std::optional<int> i = events::fires_at_segment_start(*sys_, t_, x_, just_fired)) {
      if (!fire(*i, t_, x_)) return;
      just_fired = *i;
    }
    const auto f = [this](double t, const State& x) {
      ++r_.rhs_evaluations;
      return sys_->rhs(t, x);
    };
    k0_ = f(t_, x_);
    if (!all_finite(k0_)) {
      finish(Termination::NonFiniteState, t_, x_,
             "the derivative f(t, x) is not finite at " + at(t_) + " after " + counts());
      return;
    }
    g_ = sys_->guards(t_, x_);
    mark_departing_guards();
    h_max_ = opt_->h_max > 0.0 ? opt_->h_max : opt_->t_end - t0_;
    if (first && opt_->h_initial > 0.0) {
      h_ = opt_->h_initial;
    } else if (t_ < opt_->t_end) {
      h_ = initial_step(f, t_, x_, k0_, h_max_, opt_->rtol, opt_->atol, 1.0);
    }
    err_old_ = 1e-4;
    last_rejected_ = non_finite_ = false;
    if (t_ >= opt_->t_end) finish_at_end();
  }

  /// A guard that is on its surface (|g| <= kOnGuardTol) at a segment start with its rate strictly
  /// towards its non-firing side is departing: just after the start it is on the non-firing side,
  /// whatever the sign of its rounded value. In the first accepted step its start counts as that
  /// side, so that a return to the surface inside the first subinterval (a short excursion, as in
  /// the accumulating leg exchanges near L+) is seen as a crossing (see find_event).
  void mark_departing_guards() {
    departing_.fill(false);
    bool any = false;
    for (int i = 0; i < sys_->num_guards(); ++i) any |= std::abs(g_[i]) <= events::kOnGuardTol;
    if (!any) return;
    const auto rate = events::guard_rates(*sys_, t_, x_);
    for (int i = 0; i < sys_->num_guards(); ++i) {
      if (!(std::abs(g_[i]) <= events::kOnGuardTol)) continue;
      const Direction d = sys_->guard(i).direction;
      departing_[i] =
          (d == Direction::Rising && rate[i] < 0.0) || (d == Direction::Falling && rate[i] > 0.0);
    }
  }

  void finish_at_end() {
    finish(Termination::ReachedTEnd, opt_->t_end, x_,
           "reached t_end = " + format_double(opt_->t_end) + " after " + counts());
  }

  /// Earliest admissible crossing in the accepted step (rules 1 and 3).
  std::optional<Found> find_event(const StepRequest<N>& rq, const StepOutcome<N, G>& out) const {
    std::array<double, M + 1> ts;
    ts[0] = rq.t;
    for (int j = 1; j < M; ++j) ts[j] = rq.t + rq.h * (static_cast<double>(j) / M);
    ts[M] = rq.t_new;
    const auto g_at = [&](int j, int i) { return j == 0 ? g_[i] : out.g[j - 1][i]; };
    const double tol = opt_->event_time_tol;
    std::optional<Found> best;
    for (int i = 0; i < sys_->num_guards(); ++i) {
      const Direction d = sys_->guard(i).direction;
      const bool terminal = sys_->guard(i).action == GuardAction::Terminate;
      const auto gi = [&](double t) { return sys_->guards(t, out.dense.at_time(t))[i]; };
      for (int j = 0; j < M; ++j) {
        if (best && ts[j] > best->t + tol) break;  // cannot be earlier or simultaneous
        double a = ts[j], ga = g_at(j, i);
        if (j == 0 && departing_[i]) {
          // The start counts as the non-firing side; find a sampled point that really is on it
          // by halving towards the start (within 60 halvings it is, unless the excursion is
          // below the rounding of g, in which case the guard fires at once).
          const double side = d == Direction::Rising ? -1.0 : 1.0;
          if (!events::crosses(d, side, g_at(1, i))) continue;
          double tau = ts[1] - ts[0];
          for (int k = 0; k < 60; ++k) {
            tau *= 0.5;
            ga = gi(ts[0] + tau);
            a = ts[0] + tau;
            if (!events::crosses(d, side, ga)) break;
          }
          if (events::crosses(d, side, ga)) {
            const State xr = out.dense.at_time(a);
            if (sys_->admissible(i, a, xr) && (!best || a < best->t - tol)) best = Found{i, a, xr};
            break;
          }
        } else if (!events::crosses(d, ga, g_at(j + 1, i))) {
          continue;
        }
        const double tr = locate_crossing(gi, d, a, ga, ts[j + 1], g_at(j + 1, i), tol);
        const State xr = tr == rq.t_new ? out.y1 : out.dense.at_time(tr);
        if (!sys_->admissible(i, tr, xr)) continue;
        bool take = !best || tr < best->t - tol;
        if (best && std::abs(tr - best->t) <= tol)
          take = terminal && sys_->guard(best->guard).action != GuardAction::Terminate;
        if (take) best = Found{i, tr, xr};
        break;
      }
    }
    return best;
  }

  const Sys* sys_;
  const IntegratorOptions* opt_;
  double t0_;
  double t_;
  State x_;
  State k0_{};                                     ///< f(t_, x_)
  std::array<double, G> g_{};                      ///< guard values at (t_, x_)
  std::array<bool, G> departing_{};                ///< see mark_departing_guards
  const DenseOutput<double, N>* dense_ = nullptr;  ///< the current step's, inside end_step
  double h_ = 0.0, h_max_ = 0.0, err_old_ = 1e-4;
  bool last_rejected_ = false, non_finite_ = false, done_ = false;
  int applied_ = 0;
  long next_sample_ = 1;
  events::RecentEvents recent_;                   ///< times of the last applied events (rule 4)
  events::AccumulationDetector accumulation_{N};  ///< rule 5
  HybridRunResult<N> r_;
};

}  // namespace swc::dop853
