#include "swc/hybrid/compass_system.h"

#include <numbers>

#include "swc/core/validate.h"

namespace swc {

const char* to_string(ControllerKind k) {
  switch (k) {
    case ControllerKind::None: return "none";
    case ControllerKind::SwcExact: return "swc-exact";
    case ControllerKind::SwcPd: return "swc-pd";
  }
  return "unknown";
}

const char* to_string(ResetKind k) {
  return k == ResetKind::Ideal ? "ideal" : "impact";
}

void CompassSystemConfig::validate() const {
  model.validate();  // b > 0 included: M(q) is singular at b = 0
  if (controller != ControllerKind::None) {
    require_finite("qbar", qbar);
    require(qbar > 0.0 && qbar < std::numbers::pi / 2, "qbar", qbar, "0 < qbar < pi/2 [rad]");
    require_finite("kp", gains.kp);
    require_finite("kd", gains.kd);
    const bool pd = controller == ControllerKind::SwcPd;
    require(pd ? gains.kp > 0.0 : gains.kp >= 0.0, "kp", gains.kp,
            pd ? "kp > 0 [N m/rad]" : "kp >= 0 [N m/rad]");
    require(pd ? gains.kd > 0.0 : gains.kd >= 0.0, "kd", gains.kd,
            pd ? "kd > 0 [N m s/rad]" : "kd >= 0 [N m s/rad]");
  }
}

CompassSystem::CompassSystem(const CompassSystemConfig& config) : cfg_(config) {
  cfg_.validate();
  const GuardSpec fall{"fall", Direction::Rising, GuardAction::Terminate, Termination::Fell};
  if (is_swc()) {
    specs_ = {{"exchange+", Direction::Rising, GuardAction::Reset, Termination::Fell},
              {"exchange-", Direction::Rising, GuardAction::Reset, Termination::Fell},
              fall};
  } else {
    specs_ = {{"touchdown", Direction::Rising, GuardAction::Reset, Termination::Fell}, fall};
  }
}

}  // namespace swc
