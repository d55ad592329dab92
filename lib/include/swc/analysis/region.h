// swc/analysis/region.h — invariance regions of the SWC closed loop: what the full 4-DOF compass
// under the model-free PD of eq. (22) (finite gains, physical impact R1) does from each initial
// state of a grid.
//
//   CompassSystemConfig cfg;  cfg.model = P;  cfg.controller = ControllerKind::SwcPd;
//   cfg.reset = ResetKind::Impact;  cfg.qbar = 0.3;  cfg.gains = {400, 40};
//   RegionOptions o;  o.mu = 0.7;  o.tmax = 6;
//   auto x0s = analysis::manifold_grid(P, {-0.29, 0.29, 21}, {-2, 2, 21});
//   std::vector<RegionOutcome> r = analysis::classify_states(cfg, x0s, o);
//
// Initial states. On the constraint manifold y = ydot = 0 a state is (q, p_c) (reduced::lift).
// Off it, at given (q, p_c), (y, ydot) are added keeping q1 = q and p_c = p1 + p2 fixed:
//   q2 = y - q,  qd1 = (p_c - (M12 + M22) ydot) / M_c,  qd2 = ydot - qd1,
// which holds because p1 + p2 = (M11 - M22) qd1 + (M12 + M22) ydot and M11 - M22 = M_c.
//
// Segments and steps. Between leg exchanges (guards "exchange+" at q1 = qbar and "exchange-" at
// q1 = -qbar) the run is a segment. A segment that starts with p_c >= 0 and ends at exchange+ is
// a forward step; one that starts with p_c <= 0 and ends at exchange- is a backward step; any
// other exchange (the motion reversed inside the segment, the robot rocked back) is a rocking
// exchange. p_c is the angular momentum about the stance foot (the hip torque is internal), so its
// sign is the direction in which the robot is moving over the foot.
//
// Checks along the run, on the samples every sample_dt seconds and on the states just before and
// after every event (a violation shorter than sample_dt between two samples can be missed):
//   contact lost  F_n < 0 (models/contact_forces.h), or at an exchange a normal impulse <= 0 or
//                 a trailing foot that does not lift off after R1 (trailing_foot_vn <= 0,
//                 models/compass_impact.h). The impulse is the jump of the total linear momentum
//                 across the whole reset (for exact zeroing, R1 and the impulsive hip torque of
//                 its projection together);
//   slips         |F_t| > mu F_n with F_n >= 0, or at an exchange |impulse_t| > mu impulse_n;
//   falls         the hip reaches the ground (Termination::Fell, or hip height < 0 at a sample),
//                 or the legs cross the wrong way: at exchange+ the swing foot is not ahead of the
//                 stance foot (q1 - q2 <= 0), at exchange- it is not behind (q1 - q2 >= 0) — the
//                 "step" would put the new stance foot on the wrong side.
// The time of the first violation is the earliest of these.
//
// Stopped near L+. L+ is the set q = +-qbar, p_c = 0 of the reduced model, where the robot comes
// to rest leaning on both legs. With exact zeroing the exchanges accumulate there in finite time
// (Zeno). With the PD at finite gains the tracking offset y = O(tau / Kp) at the exchange leaves
// the new stance leg slightly inside |q1| < qbar, gravity re-accelerates it, and the state settles
// on a small rocking cycle around L+ instead (its amplitude is measured by `amplitude`). A run is
// "stopped near L+" when it ended by Zeno accumulation, StoppedAtLimitSet or at tmax, its last two
// exchanges were rocking exchanges, and the rocking amplitude
//   a = (H_c(x) - G cos qbar) / (G sin qbar)  [rad]
// (the largest excursion from |q| = qbar that H_c allows on the reduced model) is <= stop_amplitude
// at the last exchange. stop_time is the first exchange from which every later exchange is a
// rocking exchange with a <= stop_amplitude.
//
// Classes (the earliest physical violation wins; then the outcome):
//   contact_lost, slips, falls      as above;
//   walks_backward                  at least one backward step (no violation);
//   stopped_after_steps             stopped near L+ after n >= 1 forward steps;
//   stopped_after_rocking           stopped near L+ after 0 forward steps;
//   did_not_finish                  reached tmax (or Zeno) without stopping near L+;
//   numerical_failure               the integrator failed (termination recorded; never dropped).
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "swc/hybrid/compass_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/models/compass.h"

namespace swc {
class ByteWriter;
class ByteReader;
}  // namespace swc

namespace swc::analysis {

enum class RegionClass {
  StoppedAfterSteps,
  StoppedAfterRocking,
  WalksBackward,
  Falls,
  ContactLost,
  Slips,
  DidNotFinish,
  NumericalFailure,
};
inline constexpr int kNumRegionClasses = 8;

/// "stopped_after_steps", "stopped_after_rocking", "walks_backward", "falls", "contact_lost",
/// "slips", "did_not_finish", "numerical_failure".
const char* to_string(RegionClass c);

/// True for the classes in which the robot keeps its feet and does not fall: stopped_after_steps,
/// stopped_after_rocking, walks_backward. did_not_finish is not safe: a run still going at tmax
/// has shown nothing (counting it would let a hip too weak to stop the robot score as safe).
bool is_safe(RegionClass c);

struct RegionOptions {
  double mu = 0.7;               ///< Coulomb friction coefficient at the stance foot, > 0
  double tmax = 6.0;             ///< end time of every run [s], > 0
  double sample_dt = 0.002;      ///< interval of the force checks [s], 0 < sample_dt <= tmax
  double stop_amplitude = 0.01;  ///< rocking amplitude that counts as stopped near L+ [rad], > 0
  double rtol = 1e-9;            ///< integrator tolerances, > 0
  double atol = 1e-11;
  int max_events = 100000;  ///< event budget per run, >= 1
  int threads = 0;          ///< 0 = all cores
  std::size_t block = 256;  ///< runs integrated (and held in memory) at once, >= 1
  /// In a distributed run (run/session.h): false = the outcomes are returned on rank 0 only
  /// (the others get an empty vector and hold no copy), for a caller that only writes them.
  bool results_everywhere = true;

  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument naming the option
};

/// What one initial state did.
struct RegionOutcome {
  State4<double> x0{};
  RegionClass cls = RegionClass::NumericalFailure;
  Termination termination = Termination::ReachedTEnd;
  int forward_steps = 0;
  int backward_steps = 0;
  int rocking_exchanges = 0;
  double time = 0.0;     ///< stop_time for the stopped classes, else the time of the violation
                         ///< (violation classes) or t_final
  double t_final = 0.0;  ///< where the run ended [s]
  double Hc_final = 0.0;
  double amplitude = std::numeric_limits<double>::quiet_NaN();  ///< at the last exchange [rad]
  double t_first_violation = std::numeric_limits<double>::quiet_NaN();
  double min_normal_force = std::numeric_limits<double>::infinity();  ///< over the checks [N]
  double max_friction_ratio = 0.0;  ///< max |F_t| / F_n over checks with F_n > 0
  double max_abs_tau = 0.0;         ///< max |tau| over the checks [N m]
  std::string detail;               ///< what the violation was, or the run's message
};

/// Classifies one finished run of `sys` from x0 (pure; used as the batch classifier). The run
/// must have been recorded with output_dt = o.sample_dt and record_events.
RegionOutcome classify_run(const CompassSystem& sys, const State4<double>& x0,
                           const HybridRunResult<4>& run, const RegionOptions& o);

/// The integrator options classify_states uses (t_end = tmax, output_dt = sample_dt, ...).
IntegratorOptions region_integrator_options(const RegionOptions& o);

/// Exact encoding of an outcome (core/bytes.h: every field, doubles bit for bit), with which
/// classify_states' results travel between processes and into journals (run/session.h).
void encode(ByteWriter& w, const RegionOutcome& r);
RegionOutcome decode_region_outcome(ByteReader& r);

/// Runs and classifies every initial state (batched, all cores; results in input order). The
/// states are a map of the current run::Session (run/session.h) in blocks of o.block: spread over
/// the processes of a distributed run and journaled when the session says so.
/// cfg must be an SWC controller (SwcPd or SwcExact); throws swc::InvalidArgument otherwise, and
/// for a state beyond a guard (|q1| > qbar, the hip below the ground: hybrid/initial_state.h).
std::vector<RegionOutcome> classify_states(const CompassSystemConfig& cfg,
                                           std::span<const State4<double>> x0s,
                                           const RegionOptions& o);

/// A uniform axis: n points from min to max inclusive (n = 1: min only).
struct GridAxis {
  double min = 0.0, max = 0.0;
  int n = 1;
  double at(int i) const { return n == 1 ? min : min + (max - min) * i / (n - 1); }
  /// Throws swc::InvalidArgument naming `name` unless finite, n >= 1, and min <= max.
  void validate(const std::string& name) const;
};
/// Parses "A:B:N" (A <= B, N >= 1 integer); `option` names the flag in the message.
GridAxis parse_axis(const std::string& text, const std::string& option);

/// The full state with q1 = q, reduced momentum p_c and output offsets (y, ydot) (see above).
State4<double> state_from(const CompassParams& P, double q, double pc, double y = 0.0,
                          double ydot = 0.0);

/// Grid on the manifold, q-major: index i * pc.n + j is (q.at(i), pc.at(j)).
std::vector<State4<double>> manifold_grid(const CompassParams& P, const GridAxis& q,
                                          const GridAxis& pc);
/// Grid off the manifold at (q, p_c), y-major: index i * ydot.n + j is (y.at(i), ydot.at(j)).
std::vector<State4<double>> offset_grid(const CompassParams& P, double q, double pc,
                                        const GridAxis& y, const GridAxis& ydot);

/// Counts per class (indexed by RegionClass) and the fraction of safe outcomes (is_safe).
struct ClassCounts {
  std::array<int, kNumRegionClasses> n{};
  int total = 0;
  double fraction(RegionClass c) const { return total ? double(n[int(c)]) / total : 0.0; }
  double safe_fraction() const;
};
ClassCounts count_classes(std::span<const RegionOutcome> r);

}  // namespace swc::analysis
