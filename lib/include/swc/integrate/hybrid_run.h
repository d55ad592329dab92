// swc/integrate/hybrid_run.h — what every hybrid integrator takes and returns.
//
// A run integrates a hybrid system (the concept of hybrid/compass_system.h) from (t0, x0) until
// one of the termination reasons of hybrid/guard.h. Between events the flow is integrated by the
// backend; each guard crossing is located on the backend's continuous output, the reset is
// applied and the run continues. Every run returns a Termination; a run that did not reach t_end
// says why, and what it computed up to then is still returned (and marked by the termination).
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "swc/hybrid/guard.h"

namespace swc {

enum class Backend { Dop853, Cvodes };
const char* to_string(Backend b);  ///< "dop853", "cvodes"

struct IntegratorOptions {
  Backend backend = Backend::Dop853;
  double t_end = 10.0;     ///< [s], > t0
  double rtol = 1e-10;     ///< relative tolerance, > 0
  double atol = 1e-12;     ///< absolute tolerance, > 0
  double h_initial = 0.0;  ///< first step [s]; 0 = chosen automatically
  double h_max = 0.0;      ///< largest step [s]; 0 = unbounded
  double h_min = 1e-14;    ///< a step below this (relative to max(1,|t|)) ends the run
  long max_steps = 10'000'000;
  int max_events = 100'000;
  double event_time_tol = 1e-13;  ///< event times are located to this absolute accuracy [s]
  /// Zeno guard: a run in which zeno_events consecutive events fall inside a time window of
  /// zeno_window seconds ends with Termination::Zeno. 2 <= zeno_events <= kMaxZenoEvents.
  static constexpr int kMaxZenoEvents = 1024;
  int zeno_events = 64;
  double zeno_window = 1e-2;
  /// Zeno accumulation detector (integrate/zeno_accumulation.h, rule 5 of event_rules.h): when
  /// the last accumulation_events event times shrink geometrically (stride-2 interval ratios in
  /// (0, 1) agreeing to accumulation_ratio_tol) and the geometric series has at most
  /// accumulation_window seconds left, the run ends with Termination::StoppedAtLimitSet and
  /// reports the accumulation time and state. It is checked before rule 4. On by default for
  /// every system; 0 switches it off (9 <= accumulation_events <= kMaxZenoEvents otherwise).
  int accumulation_events = 12;
  double accumulation_ratio_tol = 1e-3;
  double accumulation_window = 1e-2;
  /// Output: 0 records every accepted step; > 0 records samples every output_dt seconds (dense
  /// output) plus the states just before and after every event.
  double output_dt = 0.0;
  bool record_trajectory = true;
  bool record_events = true;

  /// Empty when valid, else a message naming the first offending option and what is expected.
  std::string invalid_reason() const;
  /// Throws swc::InvalidArgument with invalid_reason() if non-empty.
  void validate() const;
};

template <int N>
struct EventRecord {
  double t;   ///< located crossing time
  int guard;  ///< index into the system's guards
  std::array<double, N> x_minus;
  std::array<double, N> x_plus;  ///< equal to x_minus for terminal guards
};

template <int N>
struct HybridRunResult {
  Termination termination = Termination::ReachedTEnd;
  std::string message;  ///< human-readable detail (why it stopped, where)
  double t_final = 0.0;
  std::array<double, N> x_final{};
  std::vector<double> t;                 ///< recorded times (see IntegratorOptions::output_dt)
  std::vector<std::array<double, N>> x;  ///< recorded states
  std::vector<EventRecord<N>> events;
  long steps = 0;  ///< accepted steps
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  /// Termination::StoppedAtLimitSet only (else NaN): the estimated accumulation time t_inf, the
  /// estimated accumulation point x_inf and the per-event ratio r of the inter-event intervals
  /// (integrate/zeno_accumulation.h). t_final and x_final are the last event's, where the
  /// integration stopped.
  double accumulation_time = std::numeric_limits<double>::quiet_NaN();
  double accumulation_ratio = std::numeric_limits<double>::quiet_NaN();
  std::array<double, N> accumulation_state = [] {
    std::array<double, N> a;
    a.fill(std::numeric_limits<double>::quiet_NaN());
    return a;
  }();
  /// True when the run ended at t_end or at a terminal guard: the result describes the
  /// system's behaviour. False for numerical failures (underflow, non-finite, budgets, solver).
  bool physical() const {
    return termination == Termination::ReachedTEnd || termination == Termination::Fell ||
           termination == Termination::Slipped || termination == Termination::LiftedOff ||
           termination == Termination::Zeno || termination == Termination::StoppedAtLimitSet;
  }
};

}  // namespace swc
