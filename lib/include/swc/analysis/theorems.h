// swc/analysis/theorems.h — numerical verification of Theorems 3.1 and 3.2 (Hyon & Emura), on the
// reduced model (hybrid/reduced_system.h) and on the full 4-DOF compass under exact SWC
// (hybrid/compass_system.h, ControllerKind::SwcExact), from random initial states.
//
// Regions (derived; docs/derivation.md §6). On the reduced phase plane (q, p) = (q1, p1 + p2),
// with M_c = (m1 + 2 m2) L^2 - 2 m2 b L, G = (m1 + 2 m2) g L and the separatrix through the saddle
// at the origin, p_s(q) = sqrt(2 M_c G (1 - cos q)) (level H_c = G):
//   M_i  = {|q| <= qbar}                               (Lemma 3.1)
//   M_i1 = M_i ∩ {|p| > p_s(q)} = M_i ∩ {H_c > G}      (regions I ∪ III: walks over the top)
//   M_i2 = M_i ∩ {|p| < p_s(q)} = M_i ∩ {H_c < G}      (regions II ∪ IV: rocks back)
// The paper prints the boundary |p| = sqrt(2 M (m1 + 2 m2) g L (1 + cos q)), which misses the
// saddle (it is 2 sqrt(M_c G) at q = 0), and its M_c is too small by m2 L^2. Every state of M_i
// has H_c >= G cos q >= G cos qbar, with equality only at L+; a state of M_i2 cannot pass q = 0
// (H_c < G) and gravity pushes it outward (pdot = G sin q), so it reaches the exchange surface of
// its side, as M_i1's states reach the one ahead.
//   L+ = {(qbar, -qbar, 0, 0), (-qbar, qbar, 0, 0)}, on the reduced plane {(qbar, 0), (-qbar, 0)},
//   the level H_c = G cos qbar at the exchange surface (Theorem 3.2).
//
// Theorem 3.1 (ideal reset R, exact output zeroing): a state of M_i1 returns to itself after one
// exchange, a state of M_i2 after two. Checked by integrating each sample, with a terminal
// "return" guard (the section x_s = x_s(0) crossed in the direction of the flow there, s the
// state component whose rate at x0 is largest in magnitude, so that the section is transverse
// and the residual no larger than the error of the event's location; admissible only after the
// required number of exchanges), and measuring the return residual |x(t_return) - x0|_inf in the
// model's state (reduced: (q, p_c); full: (q1, q2, qd1, qd2)); a sample passes when the return
// guard fired after exactly 1 (resp. 2) exchanges and the residual is <= return_tol.
//
// Theorem 3.2 (impact R1): along every run
//   (a) H_c is constant between exchanges (checked at every accepted step against the value after
//       the last exchange, relative to G),
//   (b) H_c does not increase at an exchange, and drops by exactly the closed form
//       H_c+ - G cos qbar = cos^2(2 qbar) (H_c- - G cos qbar)   (p_c+ = cos(2 qbar) p_c-),
//   (c) the run ends by the accumulation detector (Termination::StoppedAtLimitSet) with the
//       accumulation point within limit_tol of L+ and H_c there within limit_tol G of G cos qbar,
//   (d) from states on the exchange surface (-qbar, P0), P0 < p_s(qbar), the estimated
//       accumulation time agrees with the closed-form series
//         t_inf = sum_{k>=0} T(c^k P0),  c = cos(2 qbar),
//         T(P) = 2 int_0^P dp / (G sqrt(1 - u(p)^2)),  u(p) = cos qbar + (P^2 - p^2)/(2 M_c G)
//       (the excursion from the surface and back, with momentum magnitude P at both ends),
//       evaluated by Gauss–Legendre quadrature, to within accumulation_tol.
//
// Distribution (run/session.h). The runs of each check are a map of the current run::Session
// over its samples in blocks of TheoremOptions::block: a block integrates its samples (all
// threads) and reduces every run to the few figures its check needs (residual, event count,
// termination, the energy and limit-set figures), so no trajectory leaves the process that
// computed it; the checks then aggregate these in sample order. TheoremCheck::seconds is the
// calling process's wall time of the map.
//
//   TheoremOptions o;  o.samples = 1000;
//   TheoremReport rep = verify_theorems(o);
//   for (const TheoremCheck& c : rep.checks) ...;  rep.all_passed();
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "swc/models/compass.h"
#include "swc/models/reduced_swc.h"

namespace swc::analysis {

enum class ReducedRegion { I1, I2, Boundary };  ///< M_i1, M_i2, on the separatrix
/// The region of (q, p) with |q| <= qbar (throws swc::InvalidArgument for |q| > qbar).
ReducedRegion classify_reduced(const reduced::ReducedParams& R, double qbar, double q, double p);

/// T(P): the time from the exchange surface |q| = qbar, entering M_i with |p| = P, back to the
/// same surface (0 < P < p_s(qbar)). Gauss–Legendre quadrature of the smooth p-integral above.
double excursion_time(const reduced::ReducedParams& R, double qbar, double P);
/// The closed-form accumulation time from the surface with |p| = P0 just after an exchange, under
/// R1: sum_k T(cos(2 qbar)^k P0), summed until the terms are below 1e-17 of the sum.
double accumulation_time_closed_form(const reduced::ReducedParams& R, double qbar, double P0);

struct TheoremOptions {
  CompassParams model{2.0, 1.2, 0.4, 0.2, 9.81, 0.0};  ///< Fig. 3/4's robot
  double qbar = 0.3;                                   ///< [rad], 0 < qbar < pi/2
  /// Theorem 3.1: random states in each of M_i1 and M_i2; Theorem 3.2 (a)-(c): ceil(samples/2)
  /// of each region's (so about `samples` states in all); (d): ceil(samples/2) surface states.
  int samples = 1000;
  std::uint64_t seed = 1;  ///< std::mt19937_64 seed
  bool reduced = true;     ///< check the reduced model
  bool full = true;        ///< check the full 4-DOF model
  /// Samples keep this relative distance from the separatrix in energy (|H_c - G| >= margin dH,
  /// dH = G (1 - cos qbar)), from L+ (H_c - G cos qbar >= margin dH) and from the turning points
  /// (|p| >= margin sqrt(2 M_c dH)); 0 < margin < 0.5.
  double margin = 0.02;
  double energy_max = 8.0;         ///< M_i1 samples have H_c <= G + energy_max dH (> 1 + margin)
  double return_tol = 1e-9;        ///< Theorem 3.1 return residual
  double energy_tol = 1e-9;        ///< Theorem 3.2 (a), (b): H_c changes relative to G
  double limit_tol = 1e-6;         ///< Theorem 3.2 (c)
  double accumulation_tol = 1e-7;  ///< Theorem 3.2 (d) [s]
  double t_max = 200.0;            ///< [s] per run
  double rtol = 1e-12, atol = 1e-12;
  int threads = 0;  ///< worker threads (0 = all cores)
  int width = 0;    ///< SIMD width (0 = widest)
  /// Samples per block of the session maps (one map per check and model: see Distribution
  /// above; results do not depend on it), >= 1.
  int block = 256;

  std::string invalid_reason() const;
  void validate() const;
};

/// One claim checked on one model.
struct TheoremCheck {
  std::string theorem;  ///< "3.1" or "3.2"
  std::string model;    ///< "reduced" or "full"
  std::string claim;    ///< e.g. "M_i1_period_one_return"
  int samples = 0;      ///< initial states checked
  int passed = 0;       ///< of them, those satisfying the claim
  int failed_runs = 0;  ///< of them, runs that ended in a numerical failure (counted as not passed)
  double max_value = std::numeric_limits<double>::quiet_NaN();  ///< worst residual / violation
  double tolerance = 0.0;                                       ///< what max_value is held to
  long events = 0;       ///< events integrated over all samples
  double seconds = 0.0;  ///< wall time of the runs
  std::string worst;     ///< the worst sample: index, initial state, events, end (no commas)
  bool ok() const { return samples > 0 && passed == samples; }
};

struct TheoremReport {
  std::vector<TheoremCheck> checks;
  bool all_passed() const {
    for (const auto& c : checks)
      if (!c.ok()) return false;
    return !checks.empty();
  }
};

/// Runs every check (throws swc::InvalidArgument for invalid options).
TheoremReport verify_theorems(const TheoremOptions& o);

}  // namespace swc::analysis
