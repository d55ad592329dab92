// swc/analysis/design.h — choosing qbar and the PD gains (Kp, Kd) of eq. (22) with NLopt.
//
//   DesignOptions o;  o.tau_max = 30;  o.max_evaluations = 20;
//   DesignResult r = analysis::optimize_design(P, o);
//   // r.qbar, r.kp, r.kd, r.safe_fraction, r.history (one row per evaluation)
//
// Problem. For parameters theta = (qbar, Kp, Kd) inside the box [lower, upper], run the grid of
// initial states on the manifold (q = f qbar for f on q_frac, p_c on pc, region.h) under the PD
// with R1 and measure
//   A(theta)    the fraction of safe outcomes (region.h is_safe: no fall, no contact loss, no slip,
//               no numerical failure),
//   tau(theta)  the largest |tau| over every run's checks (samples every sample_dt and the states
//               before and after every exchange).
// Maximise A subject to tau <= tau_max, with a derivative-free NLopt method:
//   cobyla   LN_COBYLA, tau(theta) - tau_max <= 0 as an inequality constraint;
//   bobyqa   LN_BOBYQA,  objective A - penalty * max(0, tau / tau_max - 1) (no constraints);
//   sbplx    LN_SBPLX,   same penalised objective.
// The optimiser works on theta scaled to [0, 1]^3 (the box). A is piecewise constant in theta (a
// grid count), so a local derivative-free method stops on a plateau; the result is the best
// feasible evaluation seen, which need not be a global optimum. The starting point is `start`.
// Every NLopt return code is checked: a negative one (failure) is reported in `status`, with the
// best evaluation seen so far; a positive one names why NLopt stopped.
// Exceptions. NLopt is C: an exception must not unwind through its frames. An exception thrown by
// an evaluation is caught inside the callback, NLopt is stopped (nlopt_force_stop), no further
// evaluation runs, and the exception is rethrown from optimize_design after NLopt has returned.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "swc/analysis/region.h"
#include "swc/models/compass.h"

namespace swc::analysis {

/// The NLopt algorithm of the design search: COBYLA takes the torque bound as a constraint,
/// BOBYQA and Sbplx as a penalty.
enum class DesignAlgorithm { Cobyla, Bobyqa, Sbplx };
/// "cobyla", "bobyqa", "sbplx".
const char* to_string(DesignAlgorithm a);
/// The algorithm named `name` (as to_string spells it), or nullopt.
std::optional<DesignAlgorithm> parse_design_algorithm(std::string_view name);

struct DesignOptions {
  std::array<double, 3> lower{0.1, 5.0, 0.2};     ///< (qbar [rad], Kp [N m/rad], Kd [N m s/rad])
  std::array<double, 3> upper{0.5, 800.0, 80.0};  ///< upper > lower; qbar < pi/4; Kp, Kd > 0
  std::array<double, 3> start{0.3, 100.0, 4.0};   ///< inside the box
  double tau_max = 40.0;                          ///< torque bound [N m], > 0
  DesignAlgorithm algorithm = DesignAlgorithm::Cobyla;
  int max_evaluations = 20;       ///< >= 1
  double penalty = 1.0;           ///< weight of the torque excess (bobyqa, sbplx)
  double initial_step = 0.15;     ///< first step in the scaled box, (0, 1]
  GridAxis q_frac{-0.8, 0.8, 5};  ///< design grid, q = f qbar
  GridAxis pc{-2.5, 2.5, 7};      ///< design grid, p_c [kg m^2/s]
  RegionOptions region = [] {
    RegionOptions r;
    r.tmax = 3.0;
    return r;
  }();

  std::string invalid_reason() const;
  void validate() const;
};

struct DesignEvaluation {
  int index = 0;
  double qbar = 0.0, kp = 0.0, kd = 0.0;
  double safe_fraction = 0.0;
  double max_abs_tau = 0.0;
  bool feasible = false;   ///< max_abs_tau <= tau_max
  double objective = 0.0;  ///< what NLopt saw (A, or the penalised A)
  ClassCounts counts;
};

struct DesignResult {
  double qbar = 0.0, kp = 0.0, kd = 0.0;  ///< the best feasible evaluation (or the best one
                                          ///< overall when none was feasible; see found_feasible)
  double safe_fraction = 0.0, max_abs_tau = 0.0;
  bool found_feasible = false;
  int nlopt_code = 0;  ///< NLopt's return code
  std::string status;  ///< "success", "xtol_reached", "maxeval_reached", ... or the failure
  bool ok = false;     ///< NLopt returned a non-failure code and a feasible point was found
  std::vector<DesignEvaluation> history;  ///< every evaluation, in order
};

/// Evaluates one design (A, tau) on the options' grid.
DesignEvaluation evaluate_design(const CompassParams& P, double qbar, double kp, double kd,
                                 const DesignOptions& o);

/// The optimisation (see the top). Throws swc::InvalidArgument for bad options.
DesignResult optimize_design(const CompassParams& P, const DesignOptions& o);

/// One evaluation of the design (qbar, kp, kd); optimize_design(P, o) uses evaluate_design(P, ...,
/// o). It fills safe_fraction, max_abs_tau, feasible and counts; it may throw (see the top).
using DesignEvaluator = std::function<DesignEvaluation(double qbar, double kp, double kd)>;

/// The optimisation with another evaluation (a cheaper model, a test double). Validates o, not P.
DesignResult optimize_design(const DesignOptions& o, const DesignEvaluator& evaluate);

}  // namespace swc::analysis
