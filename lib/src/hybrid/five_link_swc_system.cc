#include "swc/hybrid/five_link_swc_system.h"

#include <numbers>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc {

const char* to_string(PushLaw p) {
  switch (p) {
    case PushLaw::None: return "none";
    case PushLaw::Exact: return "exact";
    case PushLaw::Proportional: return "proportional";
  }
  return "unknown";
}

const char* to_string(FiveLinkControlLaw k) {
  return k == FiveLinkControlLaw::SwcExact ? "swc-exact" : "swc-pd";
}

void FiveLinkSwcConfig::validate() const {
  model.validate();
  const double qb = shape.qbar;
  require_finite("qbar", qb);
  require(qb > 0.0 && qb < std::numbers::pi / 2, "qbar", qb, "0 < qbar < pi/2 [rad]");
  require_finite("retraction", shape.retraction);
  require(shape.retraction >= 0.0 && shape.retraction < model.r0 - model.d_l, "retraction",
          shape.retraction,
          "0 <= retraction < r0 - d_l = " + format_double(model.r0 - model.d_l) + " [m]");
  if (law == FiveLinkControlLaw::SwcExact) {
    require_finite("kp", gains.kp_exact);
    require(gains.kp_exact >= 0.0, "kp", gains.kp_exact, "kp >= 0 [1/s^2]");
    require_finite("kd", gains.kd_exact);
    require(gains.kd_exact >= 0.0, "kd", gains.kd_exact, "kd >= 0 [1/s]");
  } else {
    for (int i = 0; i < 4; ++i) {
      const std::string kp = "kp" + std::to_string(i + 1), kd = "kd" + std::to_string(i + 1);
      require_finite(kp, gains.kp_pd[i]);
      require(gains.kp_pd[i] > 0.0, kp, gains.kp_pd[i], kp + " > 0");
      require_finite(kd, gains.kd_pd[i]);
      require(gains.kd_pd[i] > 0.0, kd, gains.kd_pd[i], kd + " > 0");
    }
  }
  require_finite("speed_filter_time", speed_filter_time);
  require(speed_filter_time > 0.0, "speed_filter_time", speed_filter_time,
          "speed_filter_time > 0 [s]");
  require_finite("q5_max", q5_max);
  require(q5_max > 0.0 && q5_max < std::numbers::pi / 2, "q5_max", q5_max,
          "0 < q5_max < pi/2 [rad]");
  require_finite("q5d_fixed", q5d_fixed);
  require(std::abs(q5d_fixed) < q5_max, "q5d_fixed", q5d_fixed,
          "|q5d_fixed| < q5_max = " + format_double(q5_max) + " [rad]");
  require_finite("gamma1", gamma1);
  require(gamma1 >= 0.0, "gamma1", gamma1, "gamma1 >= 0 [rad/(m/s)]");
  require_finite("gamma_i", gamma_i);
  require(gamma_i >= 0.0, "gamma_i", gamma_i, "gamma_i >= 0 [rad/m]");
  require_finite("torso_omega", torso_omega);
  require(torso_omega > 0.0, "torso_omega", torso_omega, "torso_omega > 0 [rad/s]");
  require_finite("gamma_push", gamma_push);
  require(gamma_push >= 0.0, "gamma_push", gamma_push, "gamma_push >= 0 [N s/(m/s)]");
  if (speed_profile.empty())
    throw InvalidArgument("speed_profile is invalid: expected at least one (time, speed) point");
  for (std::size_t k = 0; k < speed_profile.size(); ++k) {
    const std::string name = "speed_profile[" + std::to_string(k) + "]";
    require_finite(name + ".t", speed_profile[k].t);
    require_finite(name + ".speed", speed_profile[k].speed);
    if (k > 0)
      require(speed_profile[k].t > speed_profile[k - 1].t, name + ".t", speed_profile[k].t,
              "a time after speed_profile[" + std::to_string(k - 1) +
                  "].t = " + format_double(speed_profile[k - 1].t) + " (strictly increasing)");
  }
}

double FiveLinkSwcConfig::speed_command(double t) const {
  double xd = speed_profile.front().speed;
  for (std::size_t k = 1; k < speed_profile.size(); ++k)
    if (t >= speed_profile[k].t) xd = speed_profile[k].speed;
  return xd;
}

FiveLinkSwcSystem::State<double> FiveLinkSwcSystem::on_manifold(double q1, double qd1,
                                                                double v) const {
  const double r0 = cfg_.model.r0;
  const auto q = five_link_swc::manifold_point(cfg_.shape, r0, q1, cfg_.q5d_fixed);
  const auto n = five_link_swc::manifold_tangent(cfg_.shape, r0, q1);
  State<double> x{};
  for (int i = 0; i < 5; ++i) {
    x[i] = q[i];
    x[5 + i] = n[i] * qd1;
  }
  x[kV] = v;
  x[kQ5d] = cfg_.q5d_fixed;
  return x;
}

namespace five_link_swc_detail {

const std::vector<GuardSpec>& guard_specs() {
  static const std::vector<GuardSpec> specs = {
      {"exchange+", Direction::Rising, GuardAction::Reset, Termination::Fell},
      {"exchange-", Direction::Rising, GuardAction::Reset, Termination::Fell},
      {"fall", Direction::Rising, GuardAction::Terminate, Termination::Fell},
      {"torso_fall", Direction::Rising, GuardAction::Terminate, Termination::Fell},
      // Constraints: an exchange that leaves fn < 0 or |ft| > mu fn ends the run at once.
      {"lift_off", Direction::Rising, GuardAction::Terminate, Termination::LiftedOff, true},
      {"slip", Direction::Rising, GuardAction::Terminate, Termination::Slipped, true},
  };
  return specs;
}

namespace {
const char* const kControllerNames[] = {"qbar",      "retraction",  "speed_filter_time",
                                        "q5d_fixed", "gamma1",      "gamma_i",
                                        "q5_max",    "torso_omega", "gamma_push"};
double* controller_slot(FiveLinkSwcConfig& c, const std::string& name) {
  if (name == "qbar") return &c.shape.qbar;
  if (name == "retraction") return &c.shape.retraction;
  if (name == "speed_filter_time") return &c.speed_filter_time;
  if (name == "q5d_fixed") return &c.q5d_fixed;
  if (name == "gamma1") return &c.gamma1;
  if (name == "gamma_i") return &c.gamma_i;
  if (name == "q5_max") return &c.q5_max;
  if (name == "torso_omega") return &c.torso_omega;
  if (name == "gamma_push") return &c.gamma_push;
  return c.model.find(name);
}
}  // namespace

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n(FiveLinkParams::kNames.begin(), FiveLinkParams::kNames.end());
    for (const char* s : kControllerNames) n.emplace_back(s);
    n.emplace_back("speed");
    return n;
  }();
  return names;
}

namespace {
/// The one speed of a constant command (parameter "speed"); throws for a profile.
void require_constant_speed(const FiveLinkSwcConfig& c) {
  if (c.speed_profile.size() != 1)
    throw InvalidArgument("parameter = \"speed\" is invalid with a speed profile of " +
                          std::to_string(c.speed_profile.size()) +
                          " breakpoints: expected a constant command (one breakpoint)");
}
}  // namespace

double get_parameter(const FiveLinkSwcConfig& c, const std::string& name) {
  if (name == "speed") {
    require_constant_speed(c);
    return c.speed_profile.front().speed;
  }
  FiveLinkSwcConfig copy = c;
  const double* p = controller_slot(copy, name);
  if (p == nullptr)
    throw InvalidArgument("parameter = \"" + name + "\" is invalid: expected one of " +
                          five_link_parameter_list() +
                          ", qbar, retraction, speed_filter_time, q5d_fixed, gamma1, gamma_i, "
                          "q5_max, torso_omega, gamma_push, speed (five-link SWC)");
  return *p;
}

void set_parameter(FiveLinkSwcConfig& c, const std::string& name, double v) {
  get_parameter(c, name);  // throws for an unknown name or speed with a profile
  if (name == "speed") {
    c.speed_profile.front().speed = v;
    return;
  }
  *controller_slot(c, name) = v;
}

}  // namespace five_link_swc_detail

}  // namespace swc
