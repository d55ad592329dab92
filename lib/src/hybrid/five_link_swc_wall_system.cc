#include "swc/hybrid/five_link_swc_wall_system.h"

#include <cmath>

#include "swc/core/validate.h"

namespace swc {

void FiveLinkSwcWallConfig::validate() const {
  require(!std::isnan(wall.x) && wall.x > -std::numeric_limits<double>::infinity(), "wall_x",
          wall.x, "a finite wall position [m] (+inf: no wall)");
  require_finite("wall_stiffness", wall.stiffness);
  require(wall.stiffness > 0.0, "wall_stiffness", wall.stiffness, "wall_stiffness > 0 [N/m^1.5]");
  require_finite("wall_damping", wall.damping);
  require(wall.damping >= 0.0, "wall_damping", wall.damping, "wall_damping >= 0 [s/m]");
  require(!std::isnan(t_remove) && t_remove > -std::numeric_limits<double>::infinity(), "t_remove",
          t_remove, "a finite removal time [s] (+inf: never)");
  require_finite("hold_force", hold_force);
  require(hold_force >= 0.0, "hold_force", hold_force, "hold_force >= 0 [N] (0: off)");
}

const GuardSpec& FiveLinkSwcWallSystem::guard(int i) const {
  static const std::vector<GuardSpec> specs = [] {
    std::vector<GuardSpec> s = five_link_swc_detail::guard_specs();
    s.push_back({"wall_contact", Direction::Rising, GuardAction::Reset, Termination::Fell});
    s.push_back({"wall_removed", Direction::Rising, GuardAction::Reset, Termination::Fell});
    return s;
  }();
  return specs[i];
}

}  // namespace swc
