#include "swc/hybrid/guard.h"

namespace swc {

const char* to_string(Termination t) {
  switch (t) {
    case Termination::ReachedTEnd: return "reached_t_end";
    case Termination::Fell: return "fell";
    case Termination::Zeno: return "zeno";
    case Termination::StepSizeUnderflow: return "step_size_underflow";
    case Termination::MaxEvents: return "max_events";
    case Termination::MaxSteps: return "max_steps";
    case Termination::NonFiniteState: return "non_finite_state";
    case Termination::SolverFailure: return "solver_failure";
    case Termination::StoppedAtLimitSet: return "stopped_at_L+";
    case Termination::EventTimeFailure: return "event_time_failure";
    case Termination::Slipped: return "slipped";
    case Termination::LiftedOff: return "lifted_off";
  }
  return "unknown";
}

}  // namespace swc
