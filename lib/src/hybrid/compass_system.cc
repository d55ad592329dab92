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
  return k == ResetKind::Ideal ? "ideal" : "impact";
}

void CompassSystemConfig::validate() const {
  model.validate();
  require(model.b > 0.0, "b", model.b,
          "b > 0 for the dynamics (b = 0 makes the swing leg massless and M(q) singular)");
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

namespace {

double* parameter_slot(CompassSystemConfig& c, const std::string& name) {
  if (name == "m1") return &c.model.m1;
  if (name == "m2") return &c.model.m2;
  if (name == "L") return &c.model.L;
  if (name == "b") return &c.model.b;
  if (name == "g") return &c.model.g;
  if (name == "slope") return &c.model.slope;
  if (name == "qbar") return &c.qbar;
  if (name == "kp") return &c.gains.kp;
  if (name == "kd") return &c.gains.kd;
  throw InvalidArgument("parameter = \"" + name +
                        "\" is invalid: expected one of m1, m2, L, b, g, slope, qbar, kp, kd "
                        "(compass)");
}

}  // namespace

std::vector<std::string> CompassSystem::parameter_names() const {
  return {"m1", "m2", "L", "b", "g", "slope", "qbar", "kp", "kd"};
}

double CompassSystem::parameter(const std::string& name) const {
  CompassSystemConfig c = cfg_;
  return *parameter_slot(c, name);
}

CompassSystem CompassSystem::with_parameter(const std::string& name, double v) const {
  CompassSystemConfig c = cfg_;
  *parameter_slot(c, name) = v;
  if (name == "qbar") {
    require_finite("qbar", v);
    require(v > 0.0 && v < std::numbers::pi / 2, "qbar", v, "0 < qbar < pi/2 [rad]");
  } else if (name == "kp" || name == "kd") {
    require_finite(name, v);
    require(v >= 0.0, name, v, name + " >= 0");
  }
  return CompassSystem(c);
}

}  // namespace swc
