// swc/integrate/dop853_hybrid.h — a hybrid run with DOP853: adaptive 8(5,3) steps, guard
// crossings located on the 7th-order dense output, resets, and the event rules of
// integrate/event_rules.h.
//
//   CompassSystem sys(config);
//   IntegratorOptions opt;  opt.t_end = 3.0;  opt.rtol = 1e-12;  opt.atol = 1e-14;
//   HybridRunResult<4> r = swc::integrate_dop853(sys, 0.0, x0, opt);
//
// Flow. Between events dx/dt = f(t, x) is integrated by the stepper of integrate/dop853.h with
// Hairer's error norm and step-size controller (safety 0.9, h_new/h in [0.333, 6], no PI term),
// Hairer's initial step at every segment start (opt.h_initial, when > 0, for the first segment
// only), steps no longer than h_max (0: t_end - t0), and the last step clipped to end exactly at
// t_end (a step that would end within 1% of its length before t_end is stretched to it).
//
// Events (event_rules.h). On every accepted step [t_a, t_b] the guards are evaluated at the two
// ends and at kGuardSubintervals - 1 interior points of the dense output, so that a guard that
// crosses and re-crosses inside one step is seen unless both crossings fall into one quarter of
// the step. In each subinterval where a guard crosses in its direction, the crossing is located
// on the dense output by the Anderson–Björck (Illinois-type) false position with a bisection
// safeguard until the bracket is opt.event_time_tol wide (or one ulp of t); the event time is the
// bracket's end on the firing side, so g(x_minus) lies on the firing side (rule 1). The state
// there is the dense output's: its error against the computed solution is the interpolation error
// (O(h^8)), and the event time's error against the exact solution is about the global error of x
// divided by |dg/dt|. An inadmissible crossing is skipped and the search goes on in the later
// subintervals. Among the guards' earliest admissible crossings the earliest wins; crossings
// within event_time_tol of it are simultaneous (rule 3: terminal first, then the smallest index).
// After a reset the integration restarts at the event time from x_plus: rule 2 (segment start) is
// checked there and at t0, then a new first step is chosen.
//
// Terminations: ReachedTEnd; a terminal guard's termination (the event is recorded with
// x_plus = x_minus); Zeno (rule 4, on the applied resets, after the reset); MaxEvents (when
// max_events resets have been applied and another guard fires: that event is not applied and the
// run ends at its time with x_final = x_minus); MaxSteps (accepted + rejected steps reach
// max_steps); StepSizeUnderflow (the controller asks for h < h_min max(1, |t|) short of t_end);
// NonFiniteState (f(t0, x0), a reset, or a step that stays non-finite down to that minimum step;
// a non-finite trial step is retried with h / 10). The message says what happened, where and
// after how many steps.
//
// Output (IntegratorOptions): output_dt = 0 records x0 and every accepted step; output_dt > 0
// records samples at t0 + k output_dt from the dense output; both record the states just before
// and after every event and the final state. Counters: steps = accepted steps, rejected_steps =
// error-test and non-finite rejections, rhs_evaluations = every call of f (12 per accepted step
// plus 3 for the dense output when the system has guards or output_dt > 0, 11 per rejected step,
// 2 per segment start, 1 when opt.h_initial gives the first step).
//
// @throws swc::InvalidArgument  invalid options, t_end <= t0 or a non-finite t0 or x0.
// Exceptions thrown by the system's functions propagate unchanged.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

namespace dop853 {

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

/// One hybrid run (the implementation of integrate_dop853).
template <class Sys>
class HybridRun {
 public:
  static constexpr int N = Sys::kDim;
  static constexpr int G = Sys::kMaxGuards;
  using State = std::array<double, N>;

  HybridRun(const Sys& sys, double t0, const State& x0, const IntegratorOptions& opt)
      : sys_(sys), opt_(opt), t0_(t0), t_(t0), x_(x0) {}

  HybridRunResult<N> run() {
    record(t_, x_);
    if (start_segment(true)) {
      while (!done_) step();
    }
    if (opt_.record_trajectory &&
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

  auto rhs() {
    return [this](double t, const State& x) {
      ++r_.rhs_evaluations;
      return sys_.rhs(t, x);
    };
  }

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
    if (!opt_.record_trajectory) return;
    r_.t.push_back(t);
    r_.x.push_back(x);
  }

  /// Output samples t0 + k output_dt inside (t_a, t] (or (t_a, t) when !inclusive); none within
  /// 1e-12 max(1, |t_end|) of t_end, whose state is recorded at the end of the run.
  void sample_until(double t, bool inclusive, double t_b, const State& x_b) {
    if (!opt_.record_trajectory || opt_.output_dt <= 0.0) return;
    const double t_last = opt_.t_end - 1e-12 * std::max(1.0, std::abs(opt_.t_end));
    for (;; ++next_sample_) {
      const double ts = t0_ + static_cast<double>(next_sample_) * opt_.output_dt;
      if (ts > t || (!inclusive && ts == t) || ts >= t_last) break;
      record(ts, ts == t_b ? x_b : dense_.at_time(ts));
    }
  }

  /// Applies the event of guard i at (t, x_minus). Returns false when the run ends.
  bool fire(int i, double t, const State& x_minus) {
    const GuardSpec& g = sys_.guard(i);
    if (applied_ >= opt_.max_events) {
      finish(Termination::MaxEvents, t, x_minus,
             "max_events = " + std::to_string(opt_.max_events) + " used up: guard '" + g.name +
                 "' would fire again at " + at(t) + " after " + counts());
      return false;
    }
    if (g.action == GuardAction::Terminate) {
      if (opt_.record_events) r_.events.push_back({t, i, x_minus, x_minus});
      record(t, x_minus);
      finish(g.termination, t, x_minus,
             "guard '" + g.name + "' fired at " + at(t) + " after " + counts());
      return false;
    }
    const State x_plus = sys_.reset(i, t, x_minus);
    if (!dop853::all_finite(x_plus)) {
      finish(Termination::NonFiniteState, t, x_minus,
             "the reset of guard '" + g.name + "' gave a state that is not finite at " + at(t));
      return false;
    }
    ++applied_;
    const EventRecord<N> ev{t, i, x_minus, x_plus};
    if (opt_.record_events) r_.events.push_back(ev);
    recent_.push_back(ev);
    if (recent_.size() > static_cast<std::size_t>(opt_.zeno_events)) recent_.erase(recent_.begin());
    record(t, x_minus);
    record(t, x_plus);
    t_ = t;
    x_ = x_plus;
    if (events::is_zeno(recent_, opt_)) {
      finish(Termination::Zeno, t, x_plus,
             std::to_string(opt_.zeno_events) +
                 " events within zeno_window = " + format_double(opt_.zeno_window) +
                 " s, the last (guard '" + g.name + "') at " + at(t));
      return false;
    }
    return true;
  }

  /// Rule 2 at (t_, x_), then f, the guards and a first step. Returns false when the run ends.
  bool start_segment(bool first) {
    while (const std::optional<int> i = events::fires_at_segment_start(sys_, t_, x_)) {
      if (!fire(*i, t_, x_)) return false;
    }
    auto f = rhs();
    w_.k[0] = f(t_, x_);
    if (!dop853::all_finite(w_.k[0])) {
      finish(Termination::NonFiniteState, t_, x_,
             "the derivative f(t, x) is not finite at " + at(t_) + " after " + counts());
      return false;
    }
    g_ = sys_.guards(t_, x_);
    h_max_ = opt_.h_max > 0.0 ? opt_.h_max : opt_.t_end - t0_;
    if (first && opt_.h_initial > 0.0) {
      h_ = opt_.h_initial;
    } else if (t_ < opt_.t_end) {
      h_ = dop853::initial_step(f, t_, x_, w_.k[0], h_max_, opt_.rtol, opt_.atol, 1.0);
    }
    err_old_ = 1e-4;
    last_rejected_ = non_finite_ = false;
    if (t_ >= opt_.t_end) finish_at_end();
    return !done_;
  }

  void finish_at_end() {
    finish(Termination::ReachedTEnd, opt_.t_end, x_,
           "reached t_end = " + format_double(opt_.t_end) + " after " + counts());
  }

  /// Earliest admissible crossing in the accepted step [t_, t_b] (rules 1 and 3).
  std::optional<Found> find_event(double t_b, const State& x_b,
                                  const std::array<double, G>& g_b) const {
    constexpr int M = kGuardSubintervals;
    std::array<double, M + 1> ts;
    std::array<std::array<double, G>, M + 1> gs;
    ts[0] = t_;
    gs[0] = g_;
    ts[M] = t_b;
    gs[M] = g_b;
    for (int j = 1; j < M; ++j) {
      ts[j] = t_ + (t_b - t_) * (static_cast<double>(j) / M);
      gs[j] = sys_.guards(ts[j], dense_.at_time(ts[j]));
    }
    const double tol = opt_.event_time_tol;
    std::optional<Found> best;
    for (int i = 0; i < sys_.num_guards(); ++i) {
      const Direction d = sys_.guard(i).direction;
      const bool terminal = sys_.guard(i).action == GuardAction::Terminate;
      for (int j = 0; j < M; ++j) {
        if (best && ts[j] > best->t + tol) break;  // cannot be earlier or simultaneous
        if (!events::crosses(d, gs[j][i], gs[j + 1][i])) continue;
        const auto gi = [&](double t) { return sys_.guards(t, dense_.at_time(t))[i]; };
        const double tr = locate_crossing(gi, d, ts[j], gs[j][i], ts[j + 1], gs[j + 1][i], tol);
        const State xr = tr == t_b ? x_b : dense_.at_time(tr);
        if (!sys_.admissible(i, tr, xr)) continue;
        bool take = !best || tr < best->t - tol;
        if (best && std::abs(tr - best->t) <= tol)
          take = terminal && sys_.guard(best->guard).action != GuardAction::Terminate;
        if (take) best = Found{i, tr, xr};
        break;
      }
    }
    return best;
  }

  void step() {
    if (r_.steps + r_.rejected_steps >= opt_.max_steps) {
      finish(Termination::MaxSteps, t_, x_,
             "max_steps = " + std::to_string(opt_.max_steps) + " used up at " + at(t_) + " after " +
                 counts());
      return;
    }
    const double t_end = opt_.t_end;
    double h = std::min(h_, h_max_);
    bool last = false;
    if (t_ + 1.01 * h >= t_end) {
      h = t_end - t_;
      last = true;
    } else if (h < opt_.h_min * std::max(1.0, std::abs(t_))) {
      if (non_finite_) {
        finish(Termination::NonFiniteState, t_, x_,
               "the state or its derivative is not finite in every step beyond " + at(t_) +
                   " down to h = " + format_double(h) + ", after " + counts());
      } else {
        finish(Termination::StepSizeUnderflow, t_, x_,
               "step size h = " + format_double(h) + " fell below h_min max(1, |t|) = " +
                   format_double(opt_.h_min * std::max(1.0, std::abs(t_))) + " at " + at(t_) +
                   " after " + counts());
      }
      return;
    }
    auto f = rhs();
    dop853::trial_step(f, t_, h, x_, w_);
    const double err = dop853::error_norm(x_, w_.y1, w_.err5, w_.err3, opt_.rtol, opt_.atol);
    const double t_new = last ? t_end : t_ + h;
    bool finite = std::isfinite(err) && dop853::all_finite(w_.y1);
    if (finite && err <= 1.0) {
      w_.k[12] = f(t_new, w_.y1);
      finite = dop853::all_finite(w_.k[12]);
    }
    if (!finite) {
      ++r_.rejected_steps;
      h_ = h * dop853::kNonFiniteShrink;
      last_rejected_ = non_finite_ = true;
      return;
    }
    if (err > 1.0) {
      ++r_.rejected_steps;
      h_ = h * dop853::reject_factor(err, ctrl_);
      last_rejected_ = true;
      non_finite_ = false;
      return;
    }
    double h_next = h * dop853::accept_factor(err, err_old_, ctrl_);
    if (last_rejected_) h_next = std::min(h_next, h);
    err_old_ = std::max(err, 1e-4);
    last_rejected_ = non_finite_ = false;
    ++r_.steps;
    h_ = h_next;

    const bool need_dense =
        sys_.num_guards() > 0 || (opt_.record_trajectory && opt_.output_dt > 0.0);
    if (need_dense) dop853::build_dense(f, t_, h, x_, w_, dense_);
    const State x_b = w_.y1;
    std::optional<Found> ev;
    std::array<double, G> g_b{};
    if (sys_.num_guards() > 0) {
      g_b = sys_.guards(t_new, x_b);
      ev = find_event(t_new, x_b, g_b);
    }
    if (ev) {
      if (opt_.output_dt > 0.0) {
        sample_until(ev->t, false, t_new, x_b);
        while (t0_ + static_cast<double>(next_sample_) * opt_.output_dt <= ev->t) ++next_sample_;
      }
      if (fire(ev->guard, ev->t, ev->x)) start_segment(false);
      return;
    }
    if (opt_.output_dt > 0.0)
      sample_until(t_new, true, t_new, x_b);
    else if (!last)
      record(t_new, x_b);
    t_ = t_new;
    x_ = x_b;
    g_ = g_b;
    w_.k[0] = w_.k[12];
    if (last) finish_at_end();
  }

  const Sys& sys_;
  const IntegratorOptions& opt_;
  const dop853::ControllerParams ctrl_{};
  const double t0_;
  double t_;
  State x_;
  std::array<double, G> g_{};  ///< guard values at (t_, x_)
  dop853::Workspace<double, N> w_{};
  dop853::DenseOutput<double, N> dense_{};
  double h_ = 0.0, h_max_ = 0.0, err_old_ = 1e-4;
  bool last_rejected_ = false, non_finite_ = false, done_ = false;
  int applied_ = 0;
  long next_sample_ = 1;
  std::vector<EventRecord<N>> recent_;  ///< the last zeno_events applied events (rule 4)
  HybridRunResult<N> r_;
};

}  // namespace dop853

/// A hybrid run of sys from (t0, x0) to opt.t_end with DOP853 (see the top of this header).
template <class Sys>
HybridRunResult<Sys::kDim> integrate_dop853(const Sys& sys, double t0,
                                            const std::array<double, Sys::kDim>& x0,
                                            const IntegratorOptions& opt) {
  opt.validate();
  require_finite("t0", t0);
  require(opt.t_end > t0, "t_end", opt.t_end, "t_end > t0 = " + format_double(t0));
  for (int k = 0; k < Sys::kDim; ++k) require_finite("x0[" + std::to_string(k) + "]", x0[k]);
  return dop853::HybridRun<Sys>(sys, t0, x0, opt).run();
}

}  // namespace swc
