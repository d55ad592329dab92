// swc/hybrid/guard.h — guards: a signed function of the state and a crossing direction.
//
// A guard g fires at the first time t* > t0 at which g(x(t)) crosses zero in its direction:
//   Rising   from g < 0 to g >= 0,
//   Falling  from g > 0 to g <= 0,
//   Either   both.
// A crossing counts only where the system says the guard is admissible there (e.g. touchdown only
// with the swing foot ahead of the stance foot, which excludes the legs-together crossing). When a
// guard fires, its action is taken: apply the reset and continue, or end the run with the
// guard's termination reason.
//
// A terminal guard may be a constraint (GuardSpec::constraint): the firing side of g is a state
// the run must not be in at all, such as a stance foot that the ground would have to pull
// (g = -fn). Such a guard also fires where a segment starts (t0, or just after a reset) strictly
// on its firing side: a reset that leaves the state outside its constraint ends the run there,
// with no crossing to detect. A section (a Poincare return, a time to stop at) is no constraint:
// where it starts says nothing.
#pragma once

#include <string>

namespace swc {

enum class Direction { Rising, Falling, Either };

/// Why a hybrid run ended.
enum class Termination {
  ReachedTEnd,        ///< t reached t_end
  Fell,               ///< a terminal "fall" guard fired (the hip reached the ground)
  Zeno,               ///< too many events in too little time
  StepSizeUnderflow,  ///< the step size fell below the minimum
  MaxEvents,          ///< the event budget was used up
  MaxSteps,           ///< the step budget was used up
  NonFiniteState,     ///< the state or its derivative became NaN or infinite
  SolverFailure,      ///< a backend (e.g. CVODES) reported an error; see the message
  StoppedAtLimitSet,  ///< reserved for the Zeno accumulation detector (stopped_at_L+)
  EventTimeFailure,   ///< the refined event time failed its checks (non-transversal crossing,
                      ///< a Newton step outside the bracket, or a non-finite value)
  Slipped,            ///< a contact guard fired: the stance foot would slide (|ft| > mu fn)
  LiftedOff,          ///< a contact guard fired: the ground would have to pull (fn < 0)
};

/// snake_case name used in CSV and JSON ("reached_t_end", "fell", "zeno", ..., "slipped",
/// "lifted_off").
const char* to_string(Termination t);

enum class GuardAction { Reset, Terminate };

struct GuardSpec {
  std::string name;  ///< e.g. "touchdown", "exchange+", "fall"; printed in event logs
  Direction direction = Direction::Rising;
  GuardAction action = GuardAction::Reset;
  Termination termination = Termination::Fell;  ///< used when action == Terminate
  /// A constraint (see the top of this header): fires also at a segment start strictly beyond
  /// zero on its firing side. Only with action == Terminate and direction Rising or Falling.
  bool constraint = false;
};

}  // namespace swc
