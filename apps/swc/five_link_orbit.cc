#include "five_link_orbit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::cli {

std::vector<int> resolve_five_link_hold(const std::string& hold, const FiveLinkParams& P,
                                        bool locked) {
  const auto names = registry::five_link_state_names(locked);
  if (hold != "auto") return resolve_hold(hold, names, "auto, none");
  if (P.m_t * P.c != 0.0) return {};
  const auto index = [&](const char* n) {
    return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  return {index("q5"), index("qd5")};
}

FiveLinkOrbitSetup five_link_orbit_setup(const OrbitSolveArgs& a, const io::ModelSpec& spec,
                                         const CLI::App& cmd, bool require_x0) {
  FiveLinkOrbitSetup s;
  s.P = spec.five_link(a.model.command);
  refuse_flags(cmd, {"--reset"}, spec.kind(),
               "the five-link robot has its own reset (the heel-strike impact)");
  refuse_flags(cmd, {"--controller", "--kp", "--kd", "--qbar"}, spec.kind(),
               "the five-link orbits here are the passive robot's");
  if (a.legs != "springy" && a.legs != "locked")
    throw InvalidArgument("--legs = " + a.legs + ": expected springy or locked");
  s.locked = a.legs == "locked";
  std::vector<int> hold = resolve_five_link_hold(a.hold, s.P, s.locked);
  s.ops = registry::five_link_orbit_ops(s.P, s.locked);
  s.orbit = ops_orbit_setup(s.ops, a, std::move(hold), "five-link robot, legs " + a.legs,
                            "five_link", require_x0);
  return s;
}

}  // namespace swc::cli
