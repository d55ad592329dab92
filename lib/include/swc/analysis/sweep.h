// swc/analysis/sweep.h — sweeps of the switching angle qbar, the only parameter of SWC.
//
//   SweepOptions o;  o.qbar = {0.1, 0.5, 9};
//   std::vector<SweepPoint> s = analysis::sweep_qbar(P, {400, 40}, o);
//
// Per qbar value, with the full model under the PD of eq. (22) (or exact zeroing, `controller`)
// and the impact R1:
//   contraction   p_c+ / p_c- at the first exchange from the reference state (q0, pc0) on the
//                 manifold, measured with the PD (contraction_pd) and with exact zeroing
//                 (contraction_exact), against the closed form cos(2 qbar) (docs/derivation.md §7:
//                 on y = ydot = 0, p_c+ = cos(q1- - q2-) p_c-).
//   energy lost   at that exchange: the drop of H_c (dHc_pd; closed form on the manifold
//                 (1 - cos^2 2qbar) p_ex^2 / (2 M_c), p_ex^2 = pc0^2 + 2 M_c G (cos q0 - cos qbar),
//                 dHc_closed_form) and the kinetic energy the impact dissipates (impact_loss_pd).
//   from the reference state: class, forward steps and the time to stop near L+ (region.h).
//   class fractions over a grid on the manifold: q = f qbar for f on q_frac, p_c on pc.
//   largest disturbances of the reference state that keep it safe (region.h is_safe: no fall,
//                 no contact loss, no slip, no numerical failure): in p_c (added to pc0, both
//                 signs) and in y (q2 offset at fixed q1 and p_c, both signs). A search of
//                 `search_points` values per round over [0, max], `search_rounds` rounds, each
//                 round refining the bracket between the last safe value and the first unsafe
//                 one: the result is the largest value d with every sampled value in [0, d] safe
//                 (resolution max / (search_points - 1)^search_rounds). When every sampled value
//                 up to max is safe, the result is max and `*_capped` is set.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "swc/analysis/region.h"
#include "swc/control/swc_controller.h"
#include "swc/models/compass.h"

namespace swc::analysis {

struct SweepOptions {
  GridAxis qbar{0.1, 0.5, 5};  ///< switching angles [rad], 0 < qbar < pi/4 (R1 keeps the sign
                               ///< of p_c only for qbar < pi/4)
  double q0 = 0.0;             ///< reference state on the manifold [rad], |q0| < qbar for all qbar
  double pc0 = 1.0;            ///< [kg m^2/s], > 0 (walking forward)
  GridAxis q_frac{-0.9, 0.9, 9};  ///< class grid: q = f qbar, |f| < 1
  GridAxis pc{-3.0, 3.0, 13};     ///< class grid: p_c [kg m^2/s]
  double dpc_max = 4.0;           ///< disturbance search range in p_c [kg m^2/s], > 0
  double dy_max = 1.0;            ///< disturbance search range in y [rad], > 0
  int search_points = 9;          ///< >= 3
  int search_rounds = 3;          ///< >= 1
  RegionOptions region;           ///< mu, tmax, ... of every run
  /// Controller of the reference run, the class grid and the disturbance search (SwcPd or
  /// SwcExact); contraction_pd, dHc_pd and impact_loss_pd always use the PD, contraction_exact
  /// exact zeroing.
  ControllerKind controller = ControllerKind::SwcPd;

  std::string invalid_reason() const;
  void validate() const;
};

struct SweepPoint {
  double qbar = 0.0;
  double contraction_closed_form = 0.0, contraction_exact = 0.0, contraction_pd = 0.0;
  double dHc_closed_form = 0.0, dHc_pd = 0.0, impact_loss_pd = 0.0;
  RegionOutcome reference;      ///< the PD run from the reference state
  bool exchange_found = false;  ///< false: no exchange from the reference state (status says why)
  ClassCounts grid;
  double dpc_plus = 0.0, dpc_minus = 0.0, dy_plus = 0.0, dy_minus = 0.0;
  std::array<bool, 4> capped{};  ///< dpc_plus, dpc_minus, dy_plus, dy_minus reached the range end
  std::string status = "ok";     ///< "ok" or why a figure is missing
};

/// The sweep (see the top of this header). Throws swc::InvalidArgument for bad options.
std::vector<SweepPoint> sweep_qbar(const CompassParams& P, const SwcGains& gains,
                                   const SweepOptions& o);

/// The largest d in [0, max] with every sampled value of safe(d') for d' in [0, d] true (the
/// search of the header). safe_batch gets a vector of d values and returns one bool per value.
/// Returns {d, capped}.
template <class SafeBatch>
std::pair<double, bool> largest_safe(double max, int points, int rounds,
                                     const SafeBatch& safe_batch) {
  double lo = 0.0, hi = max;
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> d(points);
    for (int k = 0; k < points; ++k) d[k] = lo + (hi - lo) * k / (points - 1);
    const std::vector<bool> s = safe_batch(d);
    int first_bad = -1;
    for (int k = 0; k < points; ++k)
      if (!s[k]) {
        first_bad = k;
        break;
      }
    if (first_bad < 0) return {hi, r == 0};  // everything up to hi is safe
    if (first_bad == 0) return {lo, false};  // lo itself (checked safe before) is the bound
    lo = d[first_bad - 1];
    hi = d[first_bad];
  }
  return {lo, false};
}

}  // namespace swc::analysis
