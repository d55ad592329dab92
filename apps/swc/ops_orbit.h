// apps/swc/ops_orbit.h — `swc fixed-point`, `swc floquet` and `swc continue` on any model kind that
// hands out its orbit tools (registry::OrbitTools of its registration, swc/registry/registry.h;
// Route::Generic): today the passive five-link robot and robots described as trees. The state is
// named by ops.state_names in every input (--x0, --orbit columns) and output column, and is the
// one just AFTER the reset of the return guard (swc/orbits/post_reset.h).
//
// fixed-point columns: the state names (just after the reset), T, residual, status,
// lambda{1..N-1}_{re,im}, modulus{1..N-1}, classification, certificate, floquet_status,
// iterations, rank (over the free components), method.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "fixed_point.h"
#include "swc/io/model_file.h"
#include "swc/registry/orbit_ops.h"
#include "swc/registry/registry.h"

namespace swc::cli {

/// A validated orbit solve on a kind's orbit tools.
struct OpsOrbitSetup {
  std::string description;            ///< e.g. "five-link robot, legs springy", "tree robot"
  std::string event = "heel strike";  ///< the return guard's event, for messages
  std::string kind;                   ///< the model kind, for messages ("five_link", "tree")
  std::vector<int> hold;              ///< held component indices
  std::vector<double> guess;          ///< --x0 (after the reset); empty when not given
  int period = 1;
  orbits::FixedPointOptions solve;
  orbits::FloquetOptions floquet;
};

/// Validates the solver flags every kind shares (--period, --max-iterations, --tol, --rtol,
/// --method saltation|jet|fd|cvodes) and parses --x0 against ops.state_names (mandatory when
/// `require_x0`); throws swc::InvalidArgument naming the flag.
OpsOrbitSetup ops_orbit_setup(const registry::OrbitOps& ops, const OrbitSolveArgs& a,
                              std::vector<int> hold, std::string description, std::string kind,
                              bool require_x0);

/// Resolves --hold: none or a list of state names (`extra` adds values such as "auto" to the
/// message); throws swc::InvalidArgument naming --hold.
std::vector<int> resolve_hold(const std::string& hold, const std::vector<std::string>& names,
                              const std::string& expected_values = "none");

/// A kind's orbit tools with the validated solve.
struct KindOrbit {
  registry::OrbitOps ops;
  OpsOrbitSetup orbit;
};

/// The values of the kind's orbit variants from the orbit commands' flags (--legs); empty for
/// a kind without variants.
std::map<std::string, std::string> orbit_variants(const registry::Kind& kind,
                                                  const std::string& legs);

/// Resolves --hold for the kind's orbit tools: "auto" is what the kind holds by default
/// (registry::OrbitTools::auto_hold), else none or a list of the state names.
std::vector<int> resolve_orbit_hold(const std::string& hold, const registry::Kind& kind,
                                    const io::ModelSpec& spec,
                                    const std::map<std::string, std::string>& variants,
                                    const std::vector<std::string>& names);

/// The orbit tools of spec's kind (Route::Generic: the kind's registry::OrbitTools) with the
/// variant flags and --hold resolved and the solve's flags validated (throws
/// swc::InvalidArgument naming the flag); `require_x0` makes --x0 mandatory. The flags the kind
/// does not take were refused by dispatch() (dispatch.h).
KindOrbit kind_orbit(const OrbitSolveArgs& a, const io::ModelSpec& spec, const registry::Kind& kind,
                     bool require_x0);

/// The header of `swc fixed-point`'s CSV on orbit tools with these state names (the columns
/// above); run_ops_fixed_point and --columns take it from here.
std::vector<std::string> ops_fixed_point_columns(const std::vector<std::string>& names);

/// `swc fixed-point` on ops (the columns above); the exit code.
int run_ops_fixed_point(const registry::OrbitOps& ops, const OpsOrbitSetup& s,
                        const std::string& method, const std::string& out,
                        const io::ModelSpec& spec, const Context& ctx);

/// The names joined with ",".
std::string joined_names(const std::vector<std::string>& v);

}  // namespace swc::cli
