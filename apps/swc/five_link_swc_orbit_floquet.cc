// The Floquet multipliers of the five-link SWC closed loop (five_link_swc_orbit.h): every route
// of orbits/floquet.h (saltation, Jets, central differences, CVODES) on the 16-state system, in
// its own translation unit for compile time.
#include "five_link_swc_orbit.h"

namespace swc::cli {

orbits::HybridFloquetResult<16> five_link_swc_floquet(const FiveLinkSwcSystem& sys,
                                                      const std::array<double, 16>& x_pre,
                                                      int guard, int k,
                                                      const orbits::FloquetOptions& opt) {
  return orbits::return_map_floquet(sys, x_pre, guard, k, opt);
}

}  // namespace swc::cli
