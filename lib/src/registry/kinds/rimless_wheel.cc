// The rimless wheel's registration (registry/registry.h): a point mass on massless spokes
// (models/rimless_wheel.h, io/model_file.h). `swc simulate` runs it generically (the file's
// simulate below, Route::Generic); the orbit commands keep their hand-written path, with the
// closed forms of one step checked in every report (Route::RimlessWheel).
#include "swc/models/rimless_wheel.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/integrate.h"
#include "swc/io/model_reader.h"
#include "swc/registry/registry.h"

namespace {

using namespace swc::registry;
using swc::format_double;

/// One run of the wheel from x0 = (phi, omega): the state columns only.
swc::io::RunRecord simulate(const swc::io::ModelSpec& spec, const RunRequest& req) {
  const std::vector<double>& v = req.start.values;
  const swc::IntegratorOptions& o = req.options;
  const std::string& what = req.start.what;
  const swc::RimlessWheel wheel(spec.rimless_wheel("swc simulate").params());
  const std::array<double, 2> x0{v.at(0), v.at(1)};
  const double alpha = wheel.params().alpha, gamma = wheel.params().gamma;
  swc::require(x0[0] >= gamma - alpha && x0[0] < gamma + alpha, what + " phi", x0[0],
               "slope - pi/spokes <= phi < slope + pi/spokes, [" + format_double(gamma - alpha) +
                   ", " + format_double(gamma + alpha) +
                   ") [rad]: the stance spoke between the touchdowns of its neighbours");
  swc::require_initial_state(wheel, 0.0, x0, what);
  const swc::HybridRunResult<2> r = swc::integrate(wheel, 0.0, x0, o);
  swc::io::RunRecord rec;
  rec.info =
      swc::io::system_run_info(wheel, {"phi", "omega"}, swc::io::to_json(spec), "rimless_wheel");
  rec.view = swc::io::run_view(r, 0.0, x0, o);
  rec.options = o;
  rec.provenance = {std::string("integrator: ") + swc::to_string(o.backend)};
  return rec;
}

/// The model file's reader (io/model_reader.h): {"kind": "rimless_wheel", "m": 1, "l": 1,
/// "spokes": 8, "g": 9.81, "slope": 0.08}, m, l and spokes required, spokes an integer.
std::shared_ptr<const swc::io::ModelReader> reader() {
  using W = swc::io::RimlessWheelModel;
  swc::io::NumberModel<W> m;
  m.listed = 1;
  const auto spokes = [](W& w, double v, const std::string& where) {
    if (!(std::isfinite(v) && v == std::floor(v) && v >= W::kMinSpokes && v <= W::kMaxSpokes))
      throw swc::InvalidArgument(where + "spokes = " + format_double(v) + " is invalid: expected " +
                                 W::spokes_range());
    w.spokes = static_cast<int>(v);
  };
  m.keys = {{"m", &W::m},
            {"l", &W::l},
            {"spokes", [](const W& w) { return double(w.spokes); }, spokes, /*integer=*/true},
            {"g", &W::g},
            {"slope", &W::slope}};
  m.required = {"m", "l", "spokes"};
  return swc::io::number_model_reader(std::move(m));
}

Kind make() {
  Kind k;
  k.name = "rimless_wheel";
  k.summary = "the rimless wheel: a point mass on massless spokes, rolling down a slope";
  k.reader = reader();
  k.state_names = [](const swc::io::ModelSpec&) {
    return std::vector<std::string>{"phi", "omega"};
  };
  k.state_help = "(stance-spoke angle from the vertical [rad], its rate [rad/s])";
  k.simulate = simulate;
  k.commands.push_back({Command::Simulate, {"none"}, Route::Generic});
  for (Command c : {Command::FixedPoint, Command::Floquet, Command::Continue})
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

// What the build compiles for the wheel's system (registry/kind_system.h).
SWC_KIND_SYSTEM(RimlessWheel, "swc/models/rimless_wheel.h", ORBIT_TOOLS)
