#include "swc/hybrid/five_link_system.h"

namespace swc::five_link_detail {

const std::vector<GuardSpec>& guard_specs() {
  static const std::vector<GuardSpec> specs = {
      {"heel_strike", Direction::Rising, GuardAction::Reset, Termination::Fell},
      {"fall", Direction::Rising, GuardAction::Terminate, Termination::Fell},
      {"torso_fall", Direction::Rising, GuardAction::Terminate, Termination::Fell},
  };
  return specs;
}

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names(FiveLinkParams::kNames.begin(),
                                              FiveLinkParams::kNames.end());
  return names;
}

}  // namespace swc::five_link_detail
