// swc/orbits/map_options.h — the integrator options of every orbit map (stride, section and
// first-event maps, shooting, Floquet, continuation): DOP853 on the one event driver
// (integrate/hybrid_lane.h) for at most t_max per flow.
#pragma once

#include <string>

namespace swc::orbits {

struct MapOptions {
  double rtol = 1e-13;            ///< DOP853 relative tolerance, 0 < rtol < 1
  double atol = 1e-13;            ///< absolute tolerance, > 0
  double t_max = 20.0;            ///< longest flow time of one stride [s], > 0
  long max_steps = 200000;        ///< accepted + rejected steps per stride, > 0
  double event_time_tol = 1e-14;  ///< crossing bracket width on the value part [s], > 0
  double h_min = 1e-14;           ///< a step below h_min max(1, |t|) fails, 0 < h_min < 1
  /// Empty when valid, else what is wrong (names the option, the value and the expectation).
  std::string invalid_reason() const;
  /// Throws swc::InvalidArgument with invalid_reason().
  void validate() const;
};

}  // namespace swc::orbits
