// swc/integrate/event_application.h — applying an event, written once for every backend: the
// DOP853 driver (integrate/hybrid_lane.h) and the CVODES event loop
// (lib/src/integrate/cvodes_event_loop.cc) call apply_event with the event that rule 2 or the
// search of integrate/event_search.h chose, and supply the arithmetic of their states.
//
// The order (event_rules.h rules 3-5, IntegratorOptions):
//   1. stop_before_reset (the orbit maps, the CVODES sensitivity routes): the run ends at the
//      event, x_final = x_minus, the reset not applied (a terminal guard with its termination,
//      any other with ReachedTEnd);
//   2. max_events resets applied already: MaxEvents, at x_minus, the event not applied;
//   3. a terminal guard: its termination at x_minus (the event recorded with x_plus = x_minus);
//   4. the reset x_plus = R(t, x_minus); a non-finite x_plus ends the run with NonFiniteState at
//      x_minus;
//   5. the reset is applied (recorded, counted) and the run goes on from (t, x_plus), unless
//      rule 5 (the accumulation detector, zeno_accumulation.h) fires: StoppedAtLimitSet, with the
//      accumulation time, ratio and state; or, after it, rule 4 (RecentEvents): Zeno.
// The messages are the same for every backend; a backend may append its counters (" after ...").
#pragma once

#include <string>

#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/integrate/zeno_accumulation.h"

namespace swc::events {

/// The bookkeeping of a run's applied events: their count (max_events), the times of the last
/// zeno_events (rule 4) and the accumulation detector (rule 5).
class EventBook {
 public:
  explicit EventBook(int dim) : accumulation_(dim) {}
  int applied() const { return applied_; }
  const AccumulationDetector& accumulation() const { return accumulation_; }

  /// Counts an applied reset at t with post-reset state x (dim entries) and returns the
  /// termination rules 5 and 4 give (ReachedTEnd: none, the run goes on).
  Termination applied_reset(double t, const double* x, const IntegratorOptions& opt) {
    ++applied_;
    recent_.push(t);
    if (accumulation_.push(t, x, opt)) return Termination::StoppedAtLimitSet;
    if (recent_.is_zeno(opt)) return Termination::Zeno;
    return Termination::ReachedTEnd;
  }

 private:
  int applied_ = 0;
  RecentEvents recent_;
  AccumulationDetector accumulation_;
};

inline std::string at_time(double t) {
  return "t = " + format_double(t);
}

/// Applies the event of guard `spec` at time t (see the top of this header); at_start: it fired at
/// a segment start (rule 2). Returns false when the run ends. The backend b provides:
///   b.end_at_event(why, message)   the run ends at the event: record it (x_plus = x_minus) and
///                                  the state x_minus, finish there with `why`
///   b.end_before(why, message)     the run ends at x_minus, nothing recorded
///   b.reset()                      computes x_plus = R(t, x_minus); false when it is not finite
///   b.apply()                      records the event (x_minus, x_plus) and both states, and
///                                  continues from (t, x_plus)
///   b.post_reset_values()          x_plus as dim doubles (after apply)
///   b.end_after(why, message)      the run ends at (t, x_plus) with `why`
///   b.note_accumulation(detector)  rule 5 fired: keep its estimates in the result
///   b.counters()                   appended to the messages: "" or " after <counts>"
template <class Backend>
bool apply_event(EventBook& book, const IntegratorOptions& opt, const GuardSpec& spec, double t,
                 bool at_start, bool stop_before_reset, Backend& b) {
  const bool terminal = spec.action == GuardAction::Terminate;
  // Messages are composed only where a run ends (an applied reset costs no formatting).
  const auto fired = [&] { return "guard '" + spec.name + "' fired at " + at_time(t); };
  if (stop_before_reset) {
    b.end_at_event(terminal ? spec.termination : Termination::ReachedTEnd,
                   fired() + (at_start ? " (segment start)" : "") + b.counters() +
                       (terminal ? "" : "; stopped before its reset"));
    return false;
  }
  if (book.applied() >= opt.max_events) {
    b.end_before(Termination::MaxEvents, "max_events = " + std::to_string(opt.max_events) +
                                             " used up: guard '" + spec.name +
                                             "' would fire again at " + at_time(t) + b.counters());
    return false;
  }
  if (terminal) {
    b.end_at_event(spec.termination, fired() + b.counters());
    return false;
  }
  if (!b.reset()) {
    b.end_before(
        Termination::NonFiniteState,
        "the reset of guard '" + spec.name + "' gave a state that is not finite at " + at_time(t));
    return false;
  }
  b.apply();
  const Termination why = book.applied_reset(t, b.post_reset_values(), opt);
  if (why == Termination::StoppedAtLimitSet) {
    b.note_accumulation(book.accumulation());
    b.end_after(why, accumulation_message(book.accumulation(), spec.name, at_time(t)));
    return false;
  }
  if (why == Termination::Zeno) {
    b.end_after(why, std::to_string(opt.zeno_events) +
                         " events within zeno_window = " + format_double(opt.zeno_window) +
                         " s, the last (guard '" + spec.name + "') at " + at_time(t));
    return false;
  }
  return true;
}

}  // namespace swc::events
