// The rimless wheel's registration (registry/registry.h): a point mass on massless spokes
// (models/rimless_wheel.h, io/model_file.h). Its subcommands keep their hand-written path, with
// the closed forms of one step checked in every report (Route::RimlessWheel).
#include "swc/registry/registry.h"

namespace {

using namespace swc::registry;

Kind make() {
  Kind k;
  k.name = "rimless_wheel";
  k.summary = "the rimless wheel: a point mass on massless spokes, rolling down a slope";
  k.state_names = [](const swc::io::ModelSpec&) {
    return std::vector<std::string>{"phi", "omega"};
  };
  for (Command c : {Command::Simulate, Command::FixedPoint, Command::Floquet, Command::Continue})
    k.commands.push_back({c, {"none"}, Route::RimlessWheel});
  const std::vector<Command> orbit = {Command::FixedPoint, Command::Floquet, Command::Continue};
  k.refusals = {
      {{Command::Simulate},
       {},
       {"--controller", "--kp", "--kd", "--reset", "--qbar", "--z0"},
       "the rimless wheel is passive, with its own heel-strike reset, and its state is --x0 "
       "phi,omega"},
      {orbit,
       {},
       {"--reset"},
       "the rimless wheel has its own reset (the heel strike of the next "
       "spoke)"},
      {{Command::Continue}, {}, {"--fixed"}, "it is the compass families' (--param q1, H0)"},
      {orbit, {}, {"--controller", "--kp", "--kd", "--qbar"}, "the rimless wheel is passive"},
      {{Command::Continue},
       {},
       {"--start"},
       "give --x0 phi,omega (just after the impact) or nothing (the closed form)"},
      {orbit, {}, {"--legs", "--hold"}, "they are the five-link robot's"},
  };
  return k;
}

}  // namespace

SWC_REGISTER_KIND(rimless_wheel, make)
