// swc/analysis/speed_convergence.h — global convergence of the speed-controlled five-link robot,
// measured: many random initial states, one run each (the batched integrator), and what each run
// did — reached the commanded speed, fell, lost contact, slipped, stopped, or none of these.
// Hyon & Emura's claim (abstract, Sec. IV): solutions from any point converge to a stable limit
// cycle with the commanded energy, and the robot does not fall. User page:
// docs/speed-convergence.md.
//
//   StartDistribution d;                                  // the documented defaults
//   auto starts = analysis::sample_starts(d, qbar, q5_max, 10000, 1);
//   ConvergenceOptions o;  o.tmax = 20;
//   auto records = analysis::run_convergence(sys, starts, o);  // in input order
//   ConvergenceSummary s = analysis::summarise(records);
//
// The start distribution. Start i uses words 6i .. 6i+5 of std::mt19937_64 seeded with `seed`
// (so the first m of n starts are the starts of n = m); each word w becomes u = (w >> 11) 2^-53 in
// [0, 1), and every number below is an affine map of one u (no std::*_distribution: the starts
// are the same with every standard library).
//   word 0  the kind: standstill with probability standstill_weight / W, walking forward with
//           forward_weight / W, walking backward with backward_weight / W (W the sum of the three);
//   standstill  q1 = -qbar + 1e-9, q2 = qbar (at rest at L+, both feet at the ground level;
//           FiveLinkSwcSystem::standstill), every rate 0, the torso at q5 = lean, lean uniform in
//           [-standstill_lean, standstill_lean] (word 1); d5 = 0 (the lean is the torso's offset);
//   walking  on the zero manifold at q1 uniform in [-q1_fraction qbar, q1_fraction qbar] (word 2)
//           with the stance-leg rate |qd1| uniform in [rate_min, rate_max] (word 3), qd1 > 0
//           forward, < 0 backward (FiveLinkSwcSystem::on_manifold: q2 = -q1, q4 = r_d(-q1),
//           qd = n qd1, qd5 = 0); the torso nominally upright (lean 0), then q5 = d5, d5 uniform
//           in [-torso_disturbance, torso_disturbance] [rad] (word 1);
//   legs (every kind)  q3 = r0 + d3, d3 uniform in [-leg_disturbance, leg_disturbance] [m]
//           (word 4: the stance spring compressed or stretched); q4 = its manifold value - d4,
//           d4 = max(0, -d3) + leg_disturbance u (word 5: the swing leg shortened; max(0, -d3)
//           keeps the swing foot at or above its manifold height, so never below the ground: it
//           is d3 cos q1 + d4 cos q2 above it, (d3 + d4) cos q1 walking).
// The state of a start under a law (start_state): (q, qd) as above; the speed estimate v = the
// CoM's horizontal velocity at t = 0 (the filter starts settled); q5d = lean under torso control
// (the command starts where the torso was put, as `swc simulate` does), q5d_fixed otherwise;
// w5d = I = s = X = 0. The physical state is the same for every law.
//
// A start on the far side of a terminal guard at t = 0 (e.g. a fast start whose stance foot would
// already be pulled off the ground, fn < 0) is classified by that guard at t = 0 and not
// integrated (no integrator fires a guard at t0: hybrid/initial_state.h).
//
// Steps and the settling criterion. The exchanges (guards exchange+ and exchange-) of a run cut it
// into segments; a step is a segment that begins at an exchange and ends at the next (the partial
// segment from t = 0 to the first exchange is not a step). Its mean speed is X / s at the event's
// x_minus (the CoM displacement over the step time; FiveLinkSwcSystem). A step is on speed when
// |X/s - xdot_d| <= rel_tol |xdot_d|. The run reaches the command when `steps` consecutive steps
// are on speed (defaults: 5 steps within 5 %); its settling time is the time of the exchange
// that ends the first of them, confirmed_time that of the exchange ending the last. It is held at
// the end when the run reached t_end and its last `steps` steps are all on speed.
//
// Outcomes (in this order of precedence):
//   numerical_failure  the integrator failed (HybridRunResult::physical() false; never dropped);
//   fell               the run ended at the terminal guard 'fall' (hip at the ground) or
//                      'torso_fall' (torso CoM at the ground);
//   lift_off           ended at 'lift_off' (the stance foot would be pulled, fn < 0);
//   slip               ended at 'slip' (|ft| > mu fn);
//   reached            reached the command as above (by tmax; a run that reached it and then
//                      fell counts as fell, with its settling time recorded);
//   stopped            ended at a Zeno accumulation of exchanges (termination zeno or
//                      stopped_at_L+): the robot came to rest at L+ without reaching the command;
//   not_reached        reached tmax without reaching the command.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "swc/hybrid/five_link_swc_system.h"
#include "swc/integrate/hybrid_run.h"

namespace swc::analysis {

enum class StartKind { Standstill, Forward, Backward };
inline constexpr int kNumStartKinds = 3;
const char* to_string(StartKind k);  ///< "standstill", "forward", "backward"

/// The random start distribution (see the top). Defaults documented in docs/speed-convergence.md.
struct StartDistribution {
  double standstill_weight = 0.2, forward_weight = 0.4, backward_weight = 0.4;  ///< >= 0, sum > 0
  double standstill_lean = 0.8;    ///< |q5| of a standstill <= this [rad], 0 <= . < q5_max
  double q1_fraction = 0.9;        ///< walking starts |q1| <= q1_fraction qbar, 0 <= . < 1
  double rate_min = 0.2;           ///< walking starts |qd1| in [rate_min, rate_max] [rad/s]
  double rate_max = 2.5;           ///< 0 <= rate_min <= rate_max, finite
  double leg_disturbance = 0.01;   ///< D of d3, d4 [m], 0 <= D <= 0.05
  double torso_disturbance = 0.2;  ///< |d5| <= this [rad], 0 <= . < q5_max

  /// Throws swc::InvalidArgument naming the first bad field (q5_max: the torso limit of the
  /// configurations the starts are meant for).
  void validate(double q5_max) const;
};

/// One start, as drawn (the numbers that describe it; start_state makes the state).
struct ConvergenceStart {
  StartKind kind = StartKind::Standstill;
  double q1 = 0.0;    ///< [rad] (standstill: -qbar + 1e-9)
  double qd1 = 0.0;   ///< [rad/s] (standstill: 0)
  double lean = 0.0;  ///< the torso's nominal angle [rad] (standstill: the lean; walking: 0)
  double d3 = 0.0, d4 = 0.0, d5 = 0.0;  ///< the disturbances [m, m, rad]
};

/// n starts of distribution d (validated) for a robot with switching angle qbar [rad] and torso
/// limit q5_max [rad]; deterministic for seed (see the top).
std::vector<ConvergenceStart> sample_starts(const StartDistribution& d, double qbar, double q5_max,
                                            std::size_t n, std::uint64_t seed);

/// The state of start s under sys's law (see the top).
FiveLinkSwcSystem::State<double> start_state(const FiveLinkSwcSystem& sys,
                                             const ConvergenceStart& s);

enum class SpeedOutcome { Reached, Fell, LiftOff, Slip, Stopped, NotReached, NumericalFailure };
inline constexpr int kNumSpeedOutcomes = 7;
/// "reached", "fell", "lift_off", "slip", "stopped", "not_reached", "numerical_failure".
const char* to_string(SpeedOutcome o);

struct SettlingCriterion {
  double rel_tol = 0.05;  ///< a step is on speed within rel_tol |xdot_d|, 0 < . < 1
  int steps = 5;          ///< consecutive steps on speed, >= 1
  void validate() const;  ///< throws swc::InvalidArgument naming the field
};

/// What one run did (classify_speed_run).
struct ConvergenceRecord {
  SpeedOutcome outcome = SpeedOutcome::NumericalFailure;
  Termination termination = Termination::ReachedTEnd;
  int last_guard = -1;  ///< the last event's guard index (-1 without events)
  double settling_time = std::numeric_limits<double>::quiet_NaN();   ///< see the top [s]
  double confirmed_time = std::numeric_limits<double>::quiet_NaN();  ///< [s]
  bool held = false;  ///< the last `steps` steps on speed at t_end
  int exchanges = 0;  ///< exchange+ and exchange- events
  int forward = 0;    ///< exchange+ events
  int backward = 0;   ///< exchange- events
  double last_speed = std::numeric_limits<double>::quiet_NaN();  ///< mean of the last (up to)
                                                                 ///< `steps` steps' speeds [m/s]
  double t_final = 0.0;
  std::array<double, FiveLinkSwcSystem::kDim> x_final{};
  bool integrated = true;  ///< false: classified at t = 0 by a terminal guard (see the top)
};

/// Classifies a finished run (its termination and events, time-ordered, as the integrators record
/// them) for the command xdot_d = speed (finite, != 0). Pure; the batch's classifier.
ConvergenceRecord classify_speed_run(const HybridRunResult<FiveLinkSwcSystem::kDim>& run,
                                     double speed, const SettlingCriterion& c);

struct ConvergenceOptions {
  double tmax = 20.0;  ///< end time of every run [s], > 0 (the measured figures: 20 s)
  double rtol = 1e-9, atol = 1e-10;
  int max_events = 100000;
  SettlingCriterion criterion;
  int threads = 0;           ///< 0 = all cores
  int width = 0;             ///< batch lane width: 0 widest, 1, 4, 8 (integrate/batch.h)
  std::size_t block = 1024;  ///< runs held in memory at once (their events), >= 1
  void validate() const;     ///< throws swc::InvalidArgument naming the option
};

/// The integrator options of every run (t_end = tmax, events recorded, no trajectory).
IntegratorOptions convergence_integrator_options(const ConvergenceOptions& o);

/// What run_convergence used (resolved).
struct ConvergenceRunInfo {
  int width = 1, threads = 1;
};

/// Runs every start under sys (the batched integrator, in blocks of o.block) and classifies it for
/// sys's command at t = 0 (a speed profile with one entry; else swc::InvalidArgument). Records in
/// input order. Bitwise equal to integrate_dop853 + classify_speed_run start by start.
std::vector<ConvergenceRecord> run_convergence(const FiveLinkSwcSystem& sys,
                                               std::span<const ConvergenceStart> starts,
                                               const ConvergenceOptions& o,
                                               ConvergenceRunInfo* info = nullptr);

/// Counts and settling-time quantiles of one law's records.
struct ConvergenceSummary {
  std::size_t n = 0;
  std::array<std::size_t, kNumSpeedOutcomes> counts{};
  std::size_t held = 0;  ///< records with held (any outcome)
  /// Settling times of the reached records: nearest-rank quantiles (the ceil(p m)-th smallest of
  /// m), NaN when none reached.
  double settling_median = std::numeric_limits<double>::quiet_NaN();
  double settling_p90 = std::numeric_limits<double>::quiet_NaN();
  double settling_max = std::numeric_limits<double>::quiet_NaN();
  double fraction(SpeedOutcome o) const {
    return n == 0 ? 0.0 : static_cast<double>(counts[static_cast<int>(o)]) / static_cast<double>(n);
  }
  /// Per kind of start (StartKind order): how many, and their outcome counts; filled by the
  /// overload of summarise that takes the starts (zeros otherwise).
  struct ByStartKind {
    std::size_t n = 0;
    std::array<std::size_t, kNumSpeedOutcomes> counts{};
  };
  std::array<ByStartKind, kNumStartKinds> by_start_kind{};
};
ConvergenceSummary summarise(std::span<const ConvergenceRecord> records);
/// The same with the counts per kind of start; records[i] is the run from starts[i] (sizes
/// equal, else swc::InvalidArgument).
ConvergenceSummary summarise(std::span<const ConvergenceRecord> records,
                             std::span<const ConvergenceStart> starts);

/// The nearest-rank p-quantile (0 < p <= 1) of the values (any order): the ceil(p m)-th smallest
/// of m; NaN for none.
double nearest_rank_quantile(std::vector<double> values, double p);

}  // namespace swc::analysis
