#include "swc/hybrid/compass_system.h"

#include <numbers>

#include "swc/core/error.h"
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
  switch (k) {
    case ResetKind::Ideal: return "ideal";
    case ResetKind::Impact: return "impact";
    case ResetKind::None: return "none";
  }
  return "unknown";
}

template <>
void BasicCompassSystemConfig<double>::validate() const {
  model.validate();  // b > 0 included: M(q) is singular at b = 0
  if (controller != ControllerKind::None) {
    if (reset == ResetKind::None)
      throw InvalidArgument(
          "reset = none is invalid: expected impact or ideal under SWC (the exchange needs a "
          "reset)");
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

namespace compass_detail {

const std::vector<GuardSpec>& guard_specs(ControllerKind controller) {
  static const GuardSpec fall{"fall", Direction::Rising, GuardAction::Terminate, Termination::Fell};
  static const std::vector<GuardSpec> swc = {
      {"exchange+", Direction::Rising, GuardAction::Reset, Termination::Fell},
      {"exchange-", Direction::Rising, GuardAction::Reset, Termination::Fell},
      fall};
  static const std::vector<GuardSpec> passive = {
      {"touchdown", Direction::Rising, GuardAction::Reset, Termination::Fell}, fall};
  return controller == ControllerKind::None ? passive : swc;
}

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names = {"m1",    "m2",   "L",  "b", "g",
                                                 "slope", "qbar", "kp", "kd"};
  return names;
}

void check_controller_parameter(const std::string& name, double v) {
  if (name == "qbar") {
    require_finite("qbar", v);
    require(v > 0.0 && v < std::numbers::pi / 2, "qbar", v, "0 < qbar < pi/2 [rad]");
  } else if (name == "kp" || name == "kd") {
    require_finite(name, v);
    require(v >= 0.0, name, v, name + " >= 0");
  }
}

}  // namespace compass_detail

}  // namespace swc
