// The continuation problem of the five-link SWC closed loop (five_link_swc_orbit.h):
// orbits/return_map_problem.h on ceres::Jet<double, 16>, in its own translation unit for compile
// time.
#include "five_link_swc_orbit.h"

namespace swc::cli {

orbits::ContinuationProblem five_link_swc_problem(const FiveLinkSwcSystem& sys,
                                                  const std::string& param, int guard,
                                                  const std::array<double, 16>& x_pre,
                                                  const orbits::ReturnMapProblemOptions& opt) {
  return orbits::return_map_problem(sys, param, guard, x_pre, opt);
}

}  // namespace swc::cli
