// swc/integrate/hybrid_lane.h — THE event driver of swc: the control logic of one DOP853 hybrid
// run, apart from the arithmetic of its steps. Every DOP853 run goes through it: the scalar
// integrator (integrate_dop853), every lane of the batched integrator (integrate_batch), and the
// stride, section and first-event maps of the orbit tools on double and on ceres::Jet
// (orbits/section_map.h: flow_to_event runs a HybridLane<Sys, Jet> with stop_at_first_event and
// refine_event_time). One rule set for all of them, and for the CVODES loop too: event_rules.h,
// the step's search of event_search.h (segment-start sides, the earliest admissible candidate)
// and the application of event_application.h; h_min and max_steps from IntegratorOptions, the
// last step clipped at t_end.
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
// The scalar driver (dop853_hybrid.h: compute_step, run_lane) computes the outcome with double or
// Jet arithmetic; the batched driver (batch.h) computes the outcomes of W lanes at once on SIMD
// batches and hands each lane its own. Both run this same logic, so a trajectory's result differs
// between them only by the rounding of the arithmetic kernels, and not at all between batch widths
// or thread counts.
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
// ends and kGuardSubintervals - 1 interior points; the search of event_search.h (crossings
// located by Anderson–Björck false position to event_time_tol, inadmissible crossings skipped,
// simultaneous crossings resolved by rule 3, the segment-start sides); rule 2 at segment starts
// (the guard that just fired excluded); events applied by event_application.h (resets, terminal
// guards, max_events, the Zeno accumulation detector of rule 5, Zeno of rule 4); max_steps,
// step-size underflow, non-finite states.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/event_application.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/event_search.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/integrate/step_block.h"  // kGuardSubintervals
#include "swc/integrate/zeno_accumulation.h"

namespace swc::dop853 {

/// The step a lane asks for: length h from (t, x) with k0 = f(t, x); t_new is where it ends
/// (t + h, or exactly t_end for the last step). T is the lane's state scalar (double, or a
/// ceres::Jet for the derivative routes); times and step sizes are always double.
template <int N, class T = double>
struct StepRequest {
  double t = 0.0, h = 0.0, t_new = 0.0;
  double err_old = 1e-4;  ///< the controller's memory: max(err, 1e-4) of the last accepted step
  bool last = false;
  std::array<T, N> x{}, k0{};
};

namespace lane_detail {
struct NoValueDense {};
}  // namespace lane_detail

/// What a driver computed for a StepRequest (see the top of this header).
template <int N, int G, class T = double>
struct StepOutcome {
  double err = 0.0;
  bool finite = true;
  /// h_new / h: accept_factor(err, rq.err_old) when err <= 1, else reject_factor(err), with
  /// Hairer's default ControllerParams (the driver computes it, vectorised where it can).
  double h_factor = 1.0;
  std::array<T, N> y1{}, k12{};
  DenseOutput<T, N> dense;
  /// The value part of `dense` (T a Jet only; for double, `dense` itself is the value part).
  [[no_unique_address]] std::conditional_t<std::is_same_v<T, double>, lane_detail::NoValueDense,
                                           DenseOutput<double, N>>
      dense_value;
  std::array<std::array<double, G>, kGuardSubintervals> g;  ///< g[j-1]: at theta = j / M
  long rhs_evaluations = 0;  ///< evaluations of f the driver spent on this step
  /// false: the driver has checked that no guard can have crossed in this step (every
  /// consecutive pair of the samples guard_values(), g[0..M-1] has a product > 0) and that no
  /// guard of the lane counts as on a side (departing()); the lane then skips the event search, and
  /// `dense` (unless output_dt > 0) and g[0..M-2] need not be set. The search would have found
  /// nothing, so the result is the same either way; true (the default) always searches.
  bool search = true;

  const DenseOutput<double, N>& value_dense() const {
    if constexpr (std::is_same_v<T, double>)
      return dense;
    else
      return dense_value;
  }
};

/// How a lane treats events beyond the rules every run follows.
template <class T = double>
struct LaneControl {
  /// End the run at the first event (the reset is NOT applied; a terminal guard ends the run as
  /// always). The event is then in HybridLane::first_event(). The orbit maps use this.
  bool stop_at_first_event = false;
  /// Refine the located event time by one Newton step in T arithmetic on the step's dense output
  /// (the implicit-function step that gives a Jet the derivative of the event time, and puts a
  /// double event on the guard to rounding); see HybridLane::refine_event.
  bool refine_event_time = false;
  /// The guard whose reset produced x0 (excluded from rule 2 at the start), if any.
  std::optional<int> just_fired;
  /// The derivative part of the start time t0 (a Jet with zero value; 0 for double): the
  /// event time of the reset that produced x0 when that carries derivatives.
  T time_shift = T(0.0);
};

/// The first event of a run with LaneControl::stop_at_first_event.
template <int N, class T = double>
struct FirstEvent {
  int guard = -1;
  T t = T(0.0);           ///< event time (refined when LaneControl::refine_event_time)
  std::array<T, N> x{};   ///< the state just before the event
  bool at_start = false;  ///< fired by rule 2 at the segment start
};

/// One hybrid run's control logic (see the top of this header). T is the state scalar: double
/// (every integrator), or ceres::Jet (the derivative routes; every decision is taken on the value
/// part, so the Jet carries the derivative of the computed map with the steps frozen).
template <class Sys, class T = double>
class HybridLane {
 public:
  static constexpr int N = Sys::kDim;
  static constexpr int G = Sys::kMaxGuards;
  static constexpr int M = kGuardSubintervals;
  static constexpr bool kIsDouble = std::is_same_v<T, double>;
  using State = std::array<T, N>;
  using Values = std::array<double, N>;

  /// Starts the run at (t0, x0): records x0 and applies rule 2. The options must outlive the lane.
  HybridLane(const Sys& sys, const IntegratorOptions& opt, double t0, const State& x0,
             LaneControl<T> control = {})
      : sys_(&sys), opt_(&opt), ctl_(std::move(control)), t0_(t0), t_(t0), x_(x0) {
    shift_ = ctl_.time_shift;
    record(t_, values(x_));
    start_segment(true, ctl_.just_fired);
  }

  bool done() const { return done_; }
  double t() const { return t_; }
  const State& x() const { return x_; }
  /// The derivative part of the current segment's start time (zero value; see LaneControl).
  const T& time_shift() const { return shift_; }
  /// The event that ended a run with stop_at_first_event (none if it ended otherwise).
  const std::optional<FirstEvent<N, T>>& first_event() const { return first_; }
  /// The state where the run ended, in T (x_final of the result is its value).
  const State& final_state() const { return x_final_; }
  /// The guard values at (t(), x()): the first of a step's guard samples.
  const std::array<double, G>& guard_values() const { return g_; }
  /// Whether some guard still counts as on the side its rate pointed to at the segment start
  /// (event_search.h, StartSides): such a step always needs the event search
  /// (StepOutcome::search).
  bool departing() const { return sides_.active(); }

  /// Fills rq with the next step, or ends the run (budgets, underflow) and returns false.
  bool begin_step(StepRequest<N, T>& rq) {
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
  void end_step(const StepRequest<N, T>& rq, const StepOutcome<N, G, T>& out) {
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
    dense_ = &out.value_dense();
    const double t_new = rq.t_new;
    if (sys_->num_guards() > 0 && out.search) {
      if (const std::optional<Found> ev = find_event(rq, out)) {
        if (opt_->output_dt > 0.0) {
          sample_until(ev->t, false, t_new, values(out.y1));
          while (t0_ + static_cast<double>(next_sample_) * opt_->output_dt <= ev->t) ++next_sample_;
        }
        T t_event = T(ev->t);
        State x_minus;
        if (!event_state(rq, out, *ev, t_event, x_minus)) {
          dense_ = nullptr;
          return;
        }
        if (fire(ev->guard, value_of(t_event), t_event, x_minus, false))
          start_segment(false, ev->guard);
        dense_ = nullptr;
        return;
      }
      sides_.end_of_step(sys_->num_guards());
    }
    if (opt_->output_dt > 0.0)
      sample_until(t_new, true, t_new, values(out.y1));
    else if (!rq.last)
      record(t_new, values(out.y1));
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
  using Found = events::Candidate<Values>;  ///< guard, located t, t_left, the value state at t

  static Values values(const State& x) {
    if constexpr (kIsDouble)
      return x;
    else
      return dop853::values(x);
  }

  std::string at(double t) const { return "t = " + format_double(t); }

  std::string counts() const {
    return std::to_string(r_.steps) + " steps (" + std::to_string(r_.rejected_steps) +
           " rejected), " + std::to_string(book_.applied()) + " resets";
  }

  void finish(Termination why, double t, const State& x, std::string message) {
    r_.termination = why;
    r_.message = std::move(message);
    r_.t_final = t;
    r_.x_final = values(x);
    x_final_ = x;
    done_ = true;
  }

  void record(double t, const Values& x) {
    if (!opt_->record_trajectory) return;
    r_.t.push_back(t);
    r_.x.push_back(x);
  }

  /// Output samples t0 + k output_dt inside (t_a, t] (or (t_a, t) when !inclusive); none within
  /// 1e-12 max(1, |t_end|) of t_end, whose state is recorded at the end of the run.
  void sample_until(double t, bool inclusive, double t_b, const Values& x_b) {
    if (!opt_->record_trajectory || opt_->output_dt <= 0.0) return;
    const double t_last = opt_->t_end - 1e-12 * std::max(1.0, std::abs(opt_->t_end));
    for (;; ++next_sample_) {
      const double ts = t0_ + static_cast<double>(next_sample_) * opt_->output_dt;
      if (ts > t || (!inclusive && ts == t) || ts >= t_last) break;
      record(ts, ts == t_b ? x_b : dense_->at_time(ts));
    }
  }

  /// The state just before the located event ev (and, refined, its time): the dense output at the
  /// located time (y1 at the step's end), or refine_event's Newton step. False (the run ended
  /// with EventTimeFailure) when the refinement fails its checks.
  bool event_state(const StepRequest<N, T>& rq, const StepOutcome<N, G, T>& out, const Found& ev,
                   T& t_event, State& x_minus) {
    if (ctl_.refine_event_time) return refine_event(rq, out, ev, t_event, x_minus);
    if constexpr (kIsDouble) {
      x_minus = ev.x;
    } else {
      x_minus = ev.t == rq.t_new ? out.y1 : out.dense.at_time(ev.t);
    }
    t_event = T(ev.t) + shift_;
    return true;
  }

  /// The implicit-function step for the event time. With theta_r = (t_r - t_a) / h the located
  /// point on the step's dense output x(theta) and the value rate r = dg/dtheta at theta_r
  /// (event_rules.h, guard_rates, times h), one Newton correction in T arithmetic
  ///   theta* = theta_r - g(t(theta_r), x(theta_r)) / r,    t* = t_a + theta* h,
  ///   x_minus = x(theta*)   (dense output at the T-valued theta*),
  /// which for a Jet gives dt*/dx0 = -(dg/dx . dx/dx0 + dg/dt dt_a/dx0) / gdot and
  /// dx_minus/dx0 = dx/dx0 + f dt*/dx0, first-order exact. Checked: the crossing transversal
  /// (events::is_transversal: |dg/dt| > kGrazingTol (|grad_x g| |f| + |dg/dt|_x|) at the
  /// located point), g finite, theta* finite and t* inside the located bracket widened by
  /// max(event_time_tol, 1e-10 |h|) on each side (a larger step means a grazing or
  /// ill-conditioned crossing). A failed check ends the run with Termination::EventTimeFailure.
  bool refine_event(const StepRequest<N, T>& rq, const StepOutcome<N, G, T>& out, const Found& ev,
                    T& t_event, State& x_minus) {
    const double h = rq.h;
    const double theta_r = (ev.t - rq.t) / h;
    const events::CrossingRate cr = events::crossing_rate(*sys_, ev.guard, ev.t, ev.x);
    const double rate = cr.rate * h;
    const std::array<T, N> xr = out.dense.at_theta(theta_r);
    const T gr = sys_->guards(T(ev.t) + shift_, xr)[ev.guard];
    const GuardSpec& spec = sys_->guard(ev.guard);
    const auto failed = [&](const std::string& why) {
      finish(Termination::EventTimeFailure, ev.t, xr,
             "the event time of guard '" + spec.name + "' located at " + at(ev.t) +
                 " could not be refined: " + why + " (after " + counts() + ")");
      return false;
    };
    if (!cr.transversal())
      return failed("the crossing is not transversal: dg/dt = " + format_double(cr.rate) +
                    ", |dg/dt| <= " + format_double(events::kGrazingTol) +
                    " x (|grad_x g| |f| + |dg/dt|_x|) = " + format_double(cr.scale));
    if (!std::isfinite(value_of(gr))) return failed("g is not finite at the located time");
    const T theta = T(theta_r) - gr / T(rate);
    const double t_star = rq.t + value_of(theta) * h;
    const double slack = std::max(opt_->event_time_tol, 1e-10 * std::abs(h));
    if (!std::isfinite(t_star) || t_star < ev.t_left - slack || t_star > ev.t + slack)
      return failed("the Newton step to t = " + format_double(t_star) + " leaves the bracket [" +
                    format_double(ev.t_left) + ", " + format_double(ev.t) +
                    "] (a grazing or ill-conditioned crossing)");
    x_minus = out.dense.at_theta(theta);
    t_event = T(rq.t) + theta * T(h) + shift_;
    return true;
  }

  /// The lane's part of events::apply_event (event_application.h) for one event.
  struct Apply {
    HybridLane* lane;
    int i;
    double t;
    const T& t_event;
    const State& x_minus;
    bool at_start;
    State x_plus{};
    Values xp{};

    void end_at_event(Termination why, std::string message) {
      HybridLane& l = *lane;
      const Values xm = values(x_minus);
      if (l.ctl_.stop_at_first_event) l.first_ = FirstEvent<N, T>{i, t_event, x_minus, at_start};
      if (l.opt_->record_events) l.r_.events.push_back({t, i, xm, xm});
      l.record(t, xm);
      l.finish(why, t, x_minus, std::move(message));
    }
    void end_before(Termination why, std::string message) {
      lane->finish(why, t, x_minus, std::move(message));
    }
    bool reset() {
      x_plus = lane->sys_->reset(i, t_event, x_minus);
      xp = values(x_plus);
      return all_finite(xp);
    }
    void apply() {
      HybridLane& l = *lane;
      const Values xm = values(x_minus);
      if (l.opt_->record_events) l.r_.events.push_back(EventRecord<N>{t, i, xm, xp});
      l.record(t, xm);
      l.record(t, xp);
      l.t_ = t;
      l.x_ = x_plus;
      if constexpr (!kIsDouble) l.shift_ = t_event - T(t);
    }
    const double* post_reset_values() const { return xp.data(); }
    void end_after(Termination why, std::string message) {
      lane->finish(why, t, x_plus, std::move(message));
    }
    void note_accumulation(const events::AccumulationDetector& a) {
      HybridRunResult<N>& r = lane->r_;
      r.accumulation_time = a.time();
      r.accumulation_ratio = a.ratio();
      for (int k = 0; k < N; ++k) r.accumulation_state[k] = a.state()[k];
    }
    std::string counters() const { return " after " + lane->counts(); }
  };

  /// Applies the event of guard i at time t (t_event in T) with the state x_minus just before
  /// it (event_application.h). Returns false when the run ends.
  bool fire(int i, double t, const T& t_event, const State& x_minus, bool at_start) {
    Apply b{this, i, t, t_event, x_minus, at_start};
    return events::apply_event(book_, *opt_, sys_->guard(i), t, at_start, ctl_.stop_at_first_event,
                               b);
  }

  /// f(t, x) in the lane's scalar, at the segment's (possibly derivative-carrying) time.
  State rhs_at(double t, const State& x) {
    ++r_.rhs_evaluations;
    if constexpr (kIsDouble)
      return sys_->rhs(t, x);
    else
      return sys_->rhs(T(t) + shift_, x);
  }

  /// Rule 2 at (t_, x_), then f, the guards and a first step. just_fired is the guard whose reset
  /// produced x_ (excluded from rule 2), or none at t0.
  void start_segment(bool first, std::optional<int> just_fired) {
    while (const std::optional<int> i =
               events::fires_at_segment_start(*sys_, t_, values(x_), just_fired)) {
      if (!fire(*i, t_, T(t_) + shift_, x_, true)) return;
      just_fired = *i;
    }
    k0_ = rhs_at(t_, x_);
    const Values xv = values(x_), k0v = values(k0_);
    if (!all_finite(k0v)) {
      finish(Termination::NonFiniteState, t_, x_,
             "the derivative f(t, x) is not finite at " + at(t_) + " after " + counts());
      return;
    }
    g_ = sys_->guards(t_, xv);
    sides_.mark(sys_->num_guards(), g_.data(), [&] { return events::guard_rates(*sys_, t_, xv); });
    h_max_ = opt_->h_max > 0.0 ? opt_->h_max : opt_->t_end - t0_;
    if (first && opt_->h_initial > 0.0) {
      h_ = opt_->h_initial;
    } else if (t_ < opt_->t_end) {
      const auto f = [this](double t, const Values& x) {
        ++r_.rhs_evaluations;
        return sys_->rhs(t, x);
      };
      h_ = initial_step(f, t_, xv, k0v, h_max_, opt_->rtol, opt_->atol, 1.0);
    }
    err_old_ = 1e-4;
    last_rejected_ = non_finite_ = false;
    if (t_ >= opt_->t_end) finish_at_end();
  }

  void finish_at_end() {
    finish(Termination::ReachedTEnd, opt_->t_end, x_,
           "reached t_end = " + format_double(opt_->t_end) + " after " + counts());
  }

  /// The lane's view of an accepted step for events::earliest_event (event_search.h), on the
  /// value part of its dense output.
  struct StepView {
    const HybridLane* lane;
    const StepRequest<N, T>& rq;
    const StepOutcome<N, G, T>& out;
    const DenseOutput<double, N>& dense;

    int num_guards() const { return lane->sys_->num_guards(); }
    const GuardSpec& spec(int i) const { return lane->sys_->guard(i); }
    double sample(int j, int i) const { return j == 0 ? lane->g_[i] : out.g[j - 1][i]; }
    double value(int i, double t) const { return lane->sys_->guards(t, dense.at_time(t))[i]; }
    Values state(double t) const { return t == rq.t_new ? values(out.y1) : dense.at_time(t); }
    bool admissible(int i, double t, const Values& x) const {
      return lane->sys_->admissible(i, t, x);
    }
    void skipped(double) const {}
  };

  /// Earliest admissible crossing in the accepted step (rules 1-3, event_search.h).
  std::optional<Found> find_event(const StepRequest<N, T>& rq, const StepOutcome<N, G, T>& out) {
    std::array<double, M + 1> ts;
    ts[0] = rq.t;
    for (int j = 1; j < M; ++j) ts[j] = rq.t + rq.h * (static_cast<double>(j) / M);
    ts[M] = rq.t_new;
    StepView step{this, rq, out, out.value_dense()};
    return events::earliest_event(ts, opt_->event_time_tol, sides_, step);
  }

  const Sys* sys_;
  const IntegratorOptions* opt_;
  LaneControl<T> ctl_;
  double t0_;
  double t_;
  State x_;
  T shift_ = T(0.0);           ///< derivative part of the segment start time
  State k0_{};                 ///< f(t_, x_)
  std::array<double, G> g_{};  ///< guard values at (t_, x_)
  events::StartSides<std::array<signed char, G>> sides_;  ///< rule 2's sides (event_search.h)
  const DenseOutput<double, N>* dense_ = nullptr;         ///< the current step's, inside end_step
  double h_ = 0.0, h_max_ = 0.0, err_old_ = 1e-4;
  bool last_rejected_ = false, non_finite_ = false, done_ = false;
  long next_sample_ = 1;
  events::EventBook book_{N};  ///< applied resets, rules 4 and 5 (event_application.h)
  std::optional<FirstEvent<N, T>> first_;
  State x_final_{};
  HybridRunResult<N> r_;
};

}  // namespace swc::dop853
