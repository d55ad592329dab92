// The five-link robot's registration (registry/registry.h): the planar robot of the paper's
// Fig. 6 (models/five_link.h). The passive robot's simulate and batch (below) and orbit commands
// (registry/five_link_ops.h) run generically (Route::Generic); under SWC with speed control
// (--controller swc-exact | swc-pd) the closed loop keeps its hand-written path
// (Route::FiveLinkSwc, hybrid/five_link_swc_system.h).
#include <fmt/format.h>

#include <array>
#include <string>
#include <variant>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/integrate.h"
#include "swc/io/five_link_run_io.h"
#include "swc/registry/five_link_ops.h"
#include "swc/registry/registry.h"

namespace {

using namespace swc::registry;
using swc::FiveLinkParams;

bool locked(const std::map<std::string, std::string>& v) {
  return v.at("legs") == "locked";
}

/// One passive run from x0 = (q1..q5, qd1..qd5): the state, then E = T + V_g + V_s and the
/// stance foot's ground reaction fn, ft (u = 0); in the events E before and after and the
/// heel strike's impact (io/five_link_run_io.h: five_link_impact_columns).
swc::io::RunRecord simulate(const swc::io::ModelSpec& spec, const std::vector<double>& v,
                            const swc::IntegratorOptions& o, const std::string& what) {
  const swc::FiveLinkSystem sys(spec.five_link("swc simulate"));
  std::array<double, 10> x0{};
  std::copy(v.begin(), v.end(), x0.begin());
  swc::require(x0[2] > 0.0, what + " q3", x0[2], "q3 > 0 [m] (the stance-leg length)");
  swc::require(x0[3] > 0.0, what + " q4", x0[3], "q4 > 0 [m] (the swing-leg length)");
  swc::require_initial_state(sys, 0.0, x0, what);
  const swc::HybridRunResult<10> r = swc::integrate(sys, 0.0, x0, o);

  swc::io::RunRecord rec;
  const swc::io::Provenance prov = swc::io::five_link_provenance(sys, o, "");
  rec.info =
      swc::io::system_run_info(sys, swc::io::five_link_state_names(), prov.model_json, "five_link");
  rec.view = swc::io::run_view(r, 0.0, x0, o);
  rec.options = o;
  rec.provenance = prov.extra;
  const auto energy = [&](const std::array<double, 10>& x) {
    return swc::five_link::energy(sys.robot(), x);
  };
  rec.trajectory_columns = {"E", "fn", "ft"};
  const swc::five_link::Input4<double> u{0.0, 0.0, 0.0, 0.0};
  for (const auto& x : r.x) {
    const auto f = swc::five_link::ground_reaction(sys.robot(), swc::five_link::positions(x),
                                                   swc::five_link::rates(x), u);
    rec.trajectory_values.insert(rec.trajectory_values.end(), {energy(x), f.normal, f.tangent});
  }
  rec.event_columns = {"E_minus",          "E_plus",
                       "impulse_n",        "impulse_t",
                       "lock_impulse_q3",  "lock_impulse_q4",
                       "in_friction_cone", "trailing_foot_vn",
                       "liftoff",          "kinetic_energy_loss"};
  for (const auto& ev : r.events) {
    const swc::io::FiveLinkImpactColumns k = swc::io::five_link_impact_columns(sys, ev);
    rec.event_values.insert(rec.event_values.end(),
                            {energy(ev.x_minus), energy(ev.x_plus), k.impulse_n, k.impulse_t,
                             k.lock_impulse_q3, k.lock_impulse_q4, k.in_friction_cone,
                             k.trailing_foot_vn, k.liftoff, k.kinetic_energy_loss});
  }
  const swc::io::FiveLinkEventCounts n = swc::io::count_five_link_events(sys, r);
  rec.summary_fields = {{"E0", energy(x0)}, {"E_final", energy(r.x_final)}};
  rec.summary_counts = {{"heel_strikes", n.heel_strikes},
                        {"impacts_outside_friction_cone", n.outside_friction_cone},
                        {"impacts_without_liftoff", n.without_liftoff}};
  if (n.outside_friction_cone > 0)
    rec.notes.push_back(fmt::format("{} of {} heel strikes outside the friction cone",
                                    n.outside_friction_cone, n.heel_strikes));
  if (n.without_liftoff > 0)
    rec.notes.push_back(
        fmt::format("{} of {} heel strikes without lift-off", n.without_liftoff, n.heel_strikes));
  return rec;
}

/// The starts of `swc batch`: legs of positive length, no guard beyond its surface.
void check_state(const swc::FiveLinkSystem& sys, const std::array<double, 10>& x,
                 const std::string& what) {
  swc::require(x[2] > 0.0, what + " q3", x[2], "q3 > 0 [m] (the stance-leg length)");
  swc::require(x[3] > 0.0, what + " q4", x[3], "q4 > 0 [m] (the swing-leg length)");
  swc::require_initial_state(sys, 0.0, x, what + " (q1,...,qd5)");
}

std::array<double, 10> state10(const std::vector<double>& v) {
  std::array<double, 10> x{};
  std::copy(v.begin(), v.end(), x.begin());
  return x;
}

BatchTools batch_tools() {
  BatchTools b;
  b.check_state = [](const swc::io::ModelSpec& spec, const std::vector<double>& x,
                     const std::string& what) {
    check_state(swc::FiveLinkSystem(spec.five_link("swc batch")), state10(x), what);
  };
  b.run = [](const swc::io::ModelSpec& spec, std::span<const std::vector<double>> starts,
             const swc::BatchOptions& bo) {
    const swc::FiveLinkSystem sys(spec.five_link("swc batch"));
    std::vector<std::array<double, 10>> x0;
    for (const auto& v : starts) x0.push_back(state10(v));
    auto r = swc::integrate_batch(sys, 0.0, std::span<const std::array<double, 10>>(x0), bo,
                                  [&](std::size_t i, const swc::HybridRunResult<10>& run) {
                                    RunRowX row;
                                    row.termination = run.termination;
                                    row.physical = run.physical();
                                    row.t_final = run.t_final;
                                    row.x_final.assign(run.x_final.begin(), run.x_final.end());
                                    row.events = static_cast<long>(run.events.size());
                                    row.heel_strikes =
                                        swc::io::count_five_link_events(sys, run).heel_strikes;
                                    row.steps = run.steps;
                                    row.E0 = swc::five_link::energy(sys.robot(), x0[i]);
                                    row.E = swc::five_link::energy(sys.robot(), run.x_final);
                                    return row;
                                  });
    return std::move(r.classes);
  };
  b.width = [](const swc::io::ModelSpec&, int requested) {
    return swc::resolve_batch_width<swc::FiveLinkSystem>(requested);
  };
  b.provenance = [](const swc::io::ModelSpec& spec, const swc::BatchOptions& bo) {
    return swc::io::five_link_provenance(swc::FiveLinkSystem(spec.five_link("swc batch")),
                                         bo.integrator, "")
        .extra;
  };
  return b;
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
    swc::io::ModelSpec at = spec;
    FiveLinkParams& P = std::get<FiveLinkParams>(at.params);
    double* field = P.find(name);
    if (!field)
      throw swc::InvalidArgument("param = " + name +
                                 " is invalid for kind five_link: expected one of " +
                                 swc::five_link_parameter_list());
    *field = value;
    P.validate();
    return at;
  };
  return t;
}

Kind make() {
  Kind k;
  k.name = "five_link";
  k.summary = "the five-link robot of the paper's Fig. 6: telescopic spring legs and a torso";
  k.controller_note = "the robot runs passive, its leg springs k_l, r0 and dampers c_l acting";
  k.state_names = [](const swc::io::ModelSpec&) { return five_link_state_names(false); };
  k.state_help = "(leg angles [rad], leg lengths [m], torso angle [rad], their rates)";
  k.simulate = simulate;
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
  k.batch = batch_tools();
  return k;
}

}  // namespace

SWC_REGISTER_KIND(five_link, make)

// What the build compiles for the five-link systems (registry/kind_system.h): the passive robot
// with springy and with locked legs, and the SWC closed loop.
SWC_KIND_SYSTEM(FiveLinkSystem, "swc/hybrid/five_link_system.h", BATCH_KERNELS | ORBIT_TOOLS)
SWC_KIND_SYSTEM(FiveLinkRigidLegSystem, "swc/hybrid/five_link_rigid_leg_system.h", ORBIT_TOOLS)
SWC_KIND_SYSTEM(FiveLinkSwcSystem, "swc/hybrid/five_link_swc_system.h", BATCH_KERNELS | ORBIT_TOOLS)
