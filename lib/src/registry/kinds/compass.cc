// The compass biped's registration (registry/registry.h): the paper's two-link walker under
// symmetric walking control (models/compass.h, hybrid/compass_system.h). `swc simulate` and
// `swc batch` run generically (Route::Generic) on the closed loop of the request
// (--controller none | swc-exact | swc-pd, none the default; --reset, --qbar, --kp, --kd), from a
// state in velocity form (--x0 q1,q2,qd1,qd2) or canonical form (--z0 q1,q2,p1,p2); their columns
// (the canonical state first, the energies, the output and the torque, the impact of every heel
// strike), the summary and the batch table are in registry/compass_run.h. The orbit commands and
// swc region keep their own front ends (Route::Compass: the stride convention, the Fix(F∘R)
// surface), thin uses of the generic orbit tools in the compass's charts (hybrid/compass_charts.h).
#include "swc/io/model_reader.h"
#include "swc/registry/compass_run.h"
#include "swc/registry/registry.h"

namespace {

using namespace swc::registry;

/// The model file's reader (io/model_reader.h): {"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2,
/// "g": 9.81, "slope": 0}, m1, m2, L, b required; the default kind, so "kind" may be left out.
std::shared_ptr<const swc::io::ModelReader> reader() {
  using P = swc::CompassParams;
  swc::io::NumberModel<P> m;
  m.listed = 0;
  m.keys = {{"m1", &P::m1}, {"m2", &P::m2}, {"L", &P::L},
            {"b", &P::b},   {"g", &P::g},   {"slope", &P::slope}};
  m.required = {"m1", "m2", "L", "b"};
  m.to_json = [](const P& p) { return swc::io::to_json(p); };  // also printed from P alone
  return swc::io::number_model_reader(std::move(m));
}

Kind make() {
  Kind k;
  k.name = "compass";
  k.summary = "the compass biped: two legs and a hip mass, under symmetric walking control";
  k.reader = reader();
  k.state_names = [](const swc::io::ModelSpec&) {
    return std::vector<std::string>{"q1", "q2", "qd1", "qd2"};
  };
  k.canonical_names = [](const swc::io::ModelSpec&) {
    return std::vector<std::string>{"q1", "q2", "p1", "p2"};
  };
  k.check_loop = [](const swc::io::ModelSpec& spec, const LoopRequest& loop) {
    compass_loop(spec.compass("swc"), loop);
  };
  k.check_start = [](const swc::io::ModelSpec& spec, const LoopRequest& loop,
                     const InitialState& start) {
    compass_start(swc::CompassSystem(compass_loop(spec.compass("swc"), loop)), start);
  };
  k.simulate = compass_simulate;
  k.batch = compass_batch_tools();
  // Every command that offers the passive robot defaults to it, as every other kind does
  // (--controller swc-pd gives the paper's PD law (22)); swc region takes only the closed loop,
  // whose region of attraction it classifies, and defaults to the PD law.
  for (Command c : {Command::Simulate, Command::Batch})
    k.commands.push_back({c, {"none", "swc-exact", "swc-pd"}, Route::Generic});
  for (Command c : {Command::FixedPoint, Command::Floquet, Command::Continue})
    k.commands.push_back({c, {"none", "swc-exact", "swc-pd"}, Route::Compass});
  k.commands.push_back({Command::Region, {"swc-pd", "swc-exact"}, Route::Compass});
  k.refusals = {
      {{Command::FixedPoint, Command::Floquet, Command::Continue},
       {},
       {"--legs", "--hold"},
       "they are the five-link robot's"},
  };
  return k;
}

}  // namespace

SWC_REGISTER_KIND(compass, make)

// What the build compiles for the compass's system (registry/kind_system.h).
SWC_KIND_SYSTEM(CompassSystem, "swc/hybrid/compass_system.h", BATCH_KERNELS | ORBIT_TOOLS)
SWC_KIND_SYSTEM_CHARTS(CompassSystem, "swc/hybrid/compass_charts.h", CompassCanonicalChart,
                       CompassTouchdownChart)
