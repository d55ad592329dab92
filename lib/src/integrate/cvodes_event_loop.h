// lib/src/integrate/cvodes_event_loop.h (private) — the one CVODES event loop of swc: hybrid runs
// (integrate/cvodes.h) and forward sensitivities (orbits/section_sensitivity.h) are options of
// it.
//
// The loop integrates dx/dt = f(t, x) step by step with CVode (CV_ONE_STEP), samples the guards
// on each accepted step's interpolant and takes the first admissible crossing in its direction
// (events::earliest_event of integrate/event_search.h, with the segment-start sides), then
// applies it (events::apply_event, integrate/event_application.h: resets and re-initialises
// CVODES, or stops). The full statement of the rules is at the top of swc/integrate/cvodes.h.
//
// Sensitivities (LoopOptions::sensitivities). The loop also integrates S = dx/dx0 (n x n, from
// S(t0) = LoopOptions::s0) by CVodeSensInit (CV_STAGGERED, S in the error test, tolerances from
// the state's), with dS/dt = Df(t, x) S. At an event of guard i at t* with state x- and S- = S(t*):
//   tau = dt*/dx0 = -(dg/dx S-) / gdot,       gdot = dg/dx f(t*, x-) + dg/dt   (a row, 1 x n)
//   E   = S- + f(t*, x-) tau                  the derivative of the event state x-(t*(x0))
// and, when the reset x+ = R(t*, x-) is applied,
//   S+  = dR/dx E + dR/dt tau - f(t*, x+) tau (the saltation: S just after the event, t fixed).
// Where the loop stops at an event (a terminal guard, or any guard with stop_at_event), the
// returned sensitivity is E, the derivative of x_final = x- along the event. A crossing that is
// not transversal (events::is_transversal: |gdot| <= kGrazingTol (|dg/dx| |f| + |dg/dt|), the
// one grazing threshold of integrate/event_rules.h) is a grazing event: the derivative does not
// exist, and sensitivity_ok is false with a message naming the guard and the time.
#pragma once

#include <string>
#include <vector>

#include "swc/integrate/cvodes.h"
#include "swc/integrate/cvodes_solver.h"

namespace swc::cvodes_detail {

struct LoopOptions {
  CvodesMethod method = CvodesMethod::Bdf;
  CvodesIteration iteration = CvodesIteration::Newton;  ///< FixedPoint: not with sensitivities
  bool sensitivities = false;
  std::vector<double> s0;      ///< S(t0), n x n column-major; empty: the identity
  int just_fired = -1;         ///< the guard whose reset produced x0 (rule 2 excludes it), or -1
  bool stop_at_event = false;  ///< stop just before the first event (reset not applied)
};

struct LoopResult : RunResult {
  /// The guard of the event the loop stopped at (stop_at_event, or a terminal guard), else -1.
  int stop_guard = -1;
  bool stopped_at_start = false;    ///< that event fired at a segment start (rule 2)
  std::vector<double> sensitivity;  ///< dx_final/dx0, n x n column-major (sensitivities only)
  bool sensitivity_ok = true;       ///< false after a grazing event (sensitivity_message says)
  std::string sensitivity_message;
  int skipped_crossings = 0;      ///< inadmissible crossings skipped (rule 1)
  long sens_rhs_evaluations = 0;  ///< calls of the sensitivity right-hand side
};

/// The loop (see the top of this header). x0 has sys.dim entries. Validates opt, t0, x0 and the
/// loop options (swc::InvalidArgument); SUNDIALS set-up failures throw swc::InternalError naming
/// the function; integration failures are terminations.
LoopResult event_loop(const ErasedSystem& sys, double t0, const double* x0,
                      const IntegratorOptions& opt, const LoopOptions& lo);

}  // namespace swc::cvodes_detail
