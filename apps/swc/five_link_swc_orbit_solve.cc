// The fixed-point solve of the five-link SWC closed loop (five_link_swc_orbit.h): Ceres on
// ceres::Jet<double, 16> of the return map, in its own translation unit for compile time.
#include "five_link_swc_orbit.h"
#include "swc/orbits/section_map.h"

namespace swc::cli {

PostResetOrbit<16> five_link_swc_solve(const FiveLinkSwcSystem& sys,
                                       const std::array<double, 16>& x_post, int guard,
                                       const orbits::FixedPointOptions& opt) {
  return solve_from_post(sys, x_post, guard, opt);
}

PreState<16> five_link_swc_pre_of_post(const FiveLinkSwcSystem& sys,
                                       const std::array<double, 16>& x_post, int guard,
                                       const orbits::StrideOptions& map) {
  return pre_of_post(sys, x_post, guard, map);
}

bool five_link_swc_relax(const FiveLinkSwcSystem& sys, std::array<double, 16>& x_pre, int guard,
                         int k, int times, const orbits::StrideOptions& map) {
  for (int i = 0; i < times; ++i) {
    const auto r = orbits::section_map(sys, x_pre, guard, k, map);
    if (!r.ok()) return false;
    x_pre = r.x;
  }
  return true;
}

}  // namespace swc::cli
