// swc/registry/run_row_of.h — the part of a `swc batch` table row (registry/run_row.h) that every
// kind fills the same way from its run: termination, whether it is physical, t_final, the final
// state, the event count and the step count. A kind's BatchTools::run adds what is its own (heel
// strikes, energies).
//
//   RunRowX row = registry::run_row_of(run);
//   row.E = energy(run.x_final);
#pragma once

#include "swc/integrate/hybrid_run.h"
#include "swc/registry/run_row.h"

namespace swc::registry {

template <int N>
RunRowX run_row_of(const HybridRunResult<N>& run) {
  RunRowX row;
  row.termination = run.termination;
  row.physical = run.physical();
  row.t_final = run.t_final;
  row.x_final.assign(run.x_final.begin(), run.x_final.end());
  row.events = static_cast<long>(run.events.size());
  row.steps = run.steps;
  return row;
}

}  // namespace swc::registry
