// apps/swc/loop_request.h — the shared loop flags (common.h: LoopArgs) as the registry's request
// (registry/run_request.h), for the subcommands on the generic route (simulate, batch).
#pragma once

#include <string>

#include "common.h"
#include "swc/registry/run_request.h"

namespace swc::cli {

/// The closed loop of `a` under `controller` (the --controller in effect: as given, else the
/// kind's default; dispatch.h). --reset is "ideal" or "impact" (CLI11 checks it).
inline registry::LoopRequest loop_request(const LoopArgs& a, const std::string& controller) {
  registry::LoopRequest loop;
  loop.controller = controller;
  loop.reset = a.reset == "ideal" ? registry::LoopReset::Ideal : registry::LoopReset::Impact;
  loop.qbar = a.qbar;
  loop.kp = a.gains.kp;
  loop.kd = a.gains.kd;
  return loop;
}

}  // namespace swc::cli
