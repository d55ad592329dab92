// swc/registry/run_row.h — one passive run of a robot as a row of `swc batch`'s table, at run
// time size: what a kind's batch (registry/registry.h, BatchTools) returns for every start.
#pragma once

#include <limits>
#include <vector>

#include "swc/integrate/hybrid_run.h"

namespace swc::registry {

/// What one run gives a table row.
struct RunRowX {
  Termination termination = Termination::ReachedTEnd;
  bool physical = true;  ///< HybridRunResult::physical()
  double t_final = 0.0;
  std::vector<double> x_final;  ///< the state at t_final (the kind's state names)
  long events = 0;              ///< every event (the integrator must record them)
  long heel_strikes = 0;        ///< of them, heel strikes
  int steps = 0;
  double E0 = std::numeric_limits<double>::quiet_NaN();  ///< energy at the start [J]
  double E = std::numeric_limits<double>::quiet_NaN();   ///< at the end [J]
  /// Every field of r, in one order, for encode and decode alike.
  template <class Row, class F>
  static void fields(Row& r, F&& f) {
    f(r.termination);
    f(r.physical);
    f(r.t_final);
    f(r.x_final);
    f(r.events);
    f(r.heel_strikes);
    f(r.steps);
    f(r.E0);
    f(r.E);
  }
};

}  // namespace swc::registry
