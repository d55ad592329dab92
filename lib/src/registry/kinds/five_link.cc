// The five-link robot's registration (registry/registry.h): the planar robot of the paper's
// Fig. 6 (models/five_link.h). The passive robot's simulate and batch
// (registry/five_link_passive.h) and orbit commands (registry/five_link_ops.h) run generically
// (Route::Generic); under SWC with speed control (--controller swc-exact | swc-pd) the closed
// loop keeps its hand-written path (Route::FiveLinkSwc, hybrid/five_link_swc_system.h; its
// simulate's run and records: registry/five_link_swc_run.h, written by the one writer set of
// io/run_record.h).
#include <map>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/io/model_file.h"
#include "swc/io/model_reader.h"
#include "swc/registry/five_link_ops.h"
#include "swc/registry/five_link_passive.h"
#include "swc/registry/registry.h"

namespace {

using namespace swc::registry;
using swc::FiveLinkParams;

bool locked(const std::map<std::string, std::string>& v) {
  return v.at("legs") == "locked";
}

OrbitTools orbit_tools() {
  OrbitTools t;
  t.variants = {{"legs", {"springy", "locked"}}};
  t.make = [](const swc::io::ModelSpec& spec, const std::map<std::string, std::string>& v) {
    return five_link_orbit_ops(spec.five_link("the five-link orbit tools"), locked(v));
  };
  // Without a torso moment (m_t c = 0) the torso angle and rate are a neutral family of the
  // return map: held at the guess's values (docs/five-link-orbits.md).
  t.auto_hold = [](const swc::io::ModelSpec& spec, const std::map<std::string, std::string>&) {
    const FiveLinkParams& P = spec.five_link("the five-link orbit tools");
    return P.m_t * P.c != 0.0 ? std::vector<std::string>{} : std::vector<std::string>{"q5", "qd5"};
  };
  t.description = [](const std::map<std::string, std::string>& v) {
    return "five-link robot, legs " + v.at("legs");
  };
  t.parameter_names = [](const swc::io::ModelSpec&) {
    return std::vector<std::string>(FiveLinkParams::kNames.begin(), FiveLinkParams::kNames.end());
  };
  t.with_parameter = [](const swc::io::ModelSpec& spec, const std::string& name, double value) {
    FiveLinkParams P = spec.five_link("the five-link orbit tools");
    double* field = P.find(name);
    if (!field)
      throw swc::InvalidArgument("param = " + name +
                                 " is invalid for kind five_link: expected one of " +
                                 swc::five_link_parameter_list());
    *field = value;
    P.validate();
    return spec.with(P);
  };
  return t;
}

/// The model file's reader (io/model_reader.h): {"kind": "five_link", "r0": 0.4, ...}, every
/// FiveLinkParams member a key (kNames order), all optional with FiveLinkParams{}'s values.
std::shared_ptr<const swc::io::ModelReader> reader() {
  swc::io::NumberModel<FiveLinkParams> m;
  m.listed = 2;
  for (const char* name : FiveLinkParams::kNames)
    m.keys.push_back(
        {name, [name](const FiveLinkParams& p) { return *p.find(name); },
         [name](FiveLinkParams& p, double v, const std::string&) { *p.find(name) = v; }});
  m.to_json = [](const FiveLinkParams& p) { return swc::io::to_json(p); };  // also from P alone
  return swc::io::number_model_reader(std::move(m));
}

Kind make() {
  Kind k;
  k.name = "five_link";
  k.summary = "the five-link robot of the paper's Fig. 6: telescopic spring legs and a torso";
  k.reader = reader();
  k.controller_note = "the robot runs passive, its leg springs k_l, r0 and dampers c_l acting";
  k.state_names = [](const swc::io::ModelSpec&) { return five_link_state_names(false); };
  k.state_help = "(leg angles [rad], leg lengths [m], torso angle [rad], their rates)";
  k.simulate = [](const swc::io::ModelSpec& spec, const RunRequest& req) {
    return five_link_passive::simulate(spec, req.start.values, req.options, req.start.what);
  };
  const std::vector<std::string> swc = {"swc-exact", "swc-pd"};
  k.commands = {
      {Command::Simulate, {"none"}, Route::Generic},
      {Command::Simulate, swc, Route::FiveLinkSwc},
      {Command::Batch, {"none"}, Route::Generic},
      {Command::FixedPoint, {"none"}, Route::Generic},
      {Command::FixedPoint, swc, Route::FiveLinkSwc},
      {Command::Floquet, {"none"}, Route::Generic},
      {Command::Floquet, swc, Route::FiveLinkSwc},
      {Command::Continue, {"none"}, Route::Generic},
      {Command::Continue, swc, Route::FiveLinkSwc},
      {Command::Convergence, swc, Route::FiveLinkSwc},
  };
  const std::vector<Command> orbit = {Command::FixedPoint, Command::Floquet, Command::Continue};
  k.refusals = {
      {{Command::Simulate},
       {"none"},
       {"--kp", "--kd", "--reset", "--qbar", "--z0"},
       "the five-link robot runs passive (--controller none), with its own heel-strike impact, "
       "and its state is --x0 q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5"},
      {{Command::Simulate},
       swc,
       {"--reset", "--z0"},
       "the five-link SWC robot has its own exchange (push-off, heel strike, projection) and its "
       "state is --x0 q1,...,qd5 (or the standstill)"},
      {{Command::Batch},
       {},
       {"--kp", "--kd", "--reset", "--qbar"},
       "the five-link robot runs passive (--controller none), with its own heel-strike impact"},
      {{Command::Batch},
       {},
       {"--grid", "--manifold", "--x0"},
       "give the initial states as --x0-csv FILE with columns {states}"},
      {orbit,
       {"none"},
       {"--reset"},
       "the five-link robot has its own reset (the heel-strike impact)"},
      {{Command::Continue},
       {"none"},
       {"--fixed"},
       "it is the compass families' (--param q1, H0); hold components with --hold"},
      {orbit,
       {"none"},
       {"--controller", "--kp", "--kd", "--qbar"},
       "the five-link orbits here are the passive robot's"},
      {{Command::Continue},
       {"none"},
       {"--start"},
       "give --x0 (the state just after the heel strike)"},
      {orbit,
       swc,
       {"--reset"},
       "the SWC closed loop has its own exchange (push-off, heel strike, projection)"},
      {orbit,
       swc,
       {"--legs", "--hold"},
       "they are the passive robot's (the SWC closed loop has springy legs and solves for every "
       "component)"},
      {orbit,
       swc,
       {"--lean0"},
       "it is `swc simulate`'s standstill start; give --x0 (or none: a settled run)"},
      {{Command::Continue},
       swc,
       {"--fixed"},
       "it is the compass families' (--param q1, H0); the SWC orbits solve for every component"},
      {{Command::Continue},
       swc,
       {"--start"},
       "give --x0 (the state just after the exchange) or nothing (a settled run)"},
  };
  k.orbits = orbit_tools();
  k.batch = five_link_passive::batch_tools();
  return k;
}

}  // namespace

SWC_REGISTER_KIND(five_link, make)

// What the build compiles for the five-link systems (registry/kind_system.h): the passive robot
// with springy and with locked legs, and the SWC closed loop.
SWC_KIND_SYSTEM(FiveLinkSystem, "swc/hybrid/five_link_system.h", BATCH_KERNELS | ORBIT_TOOLS)
SWC_KIND_SYSTEM(FiveLinkRigidLegSystem, "swc/hybrid/five_link_rigid_leg_system.h", ORBIT_TOOLS)
SWC_KIND_SYSTEM(FiveLinkSwcSystem, "swc/hybrid/five_link_swc_system.h", BATCH_KERNELS | ORBIT_TOOLS)
