// apps/swc/five_link_swc_orbit_args.h — the flags of the five-link SWC orbits
// (five_link_swc_orbit.h) that `swc fixed-point`, `swc floquet` and `swc continue` add: those of
// `swc simulate`'s closed loop (FiveLinkSwcArgs, simulate_five_link_swc.h) but --lean0, and
//   --ground check|ignore   lift_off and slip terminate (check) or never fire (ignore)
//   --settle S              [s] the run that gives the default guess (no --x0), > 0
//   --samples N             dense-output samples per step of the ground reaction, 10..100000
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "simulate_five_link_swc.h"

namespace swc::cli {

/// The flags the SWC orbits add to fixed-point, floquet and continue (FiveLinkSwcArgs of
/// `swc simulate` but --lean0, plus --ground, --settle, --samples).
struct FiveLinkSwcOrbitArgs {
  FiveLinkSwcArgs swc;
  std::string ground = "check";  ///< check | ignore
  double settle = 20.0;          ///< [s], the run of the default guess
  int samples = 400;             ///< dense-output samples per step of the ground reaction
};

/// Adds the flags of FiveLinkSwcOrbitArgs to cmd.
void add_five_link_swc_orbit_options(CLI::App& cmd, FiveLinkSwcOrbitArgs& a);
/// Their names (for refuse_flags on the other kinds and controllers).
const std::vector<std::string>& five_link_swc_orbit_flags();

}  // namespace swc::cli
