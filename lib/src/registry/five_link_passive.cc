#include "swc/registry/five_link_passive.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/integrate.h"
#include "swc/io/csv_writer.h"
#include "swc/io/system_run_io.h"
#include "swc/registry/five_link_ops.h"
#include "swc/registry/run_row_of.h"

namespace swc::registry::five_link_passive {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

const swc::GuardSpec& checked_guard(const swc::FiveLinkSystem& sys, int guard) {
  SWC_CHECK(guard >= 0 && guard < sys.num_guards(),
            "event with guard index " + std::to_string(guard) + " out of range");
  return sys.guard(guard);
}

/// The impact columns of one event (all nan unless it is a heel strike): the ground impulse on
/// the striking foot along the normal and the tangent [N s]; the generalised impulses that lock
/// the leg lengths q3, q4 [N s]; in_friction_cone = 1 if impulse_n > 0 and |impulse_t| <=
/// mu impulse_n, else 0; trailing_foot_vn = the old stance foot's normal velocity after the
/// impact [m/s]; liftoff = 1 if trailing_foot_vn > 0, else 0; kinetic_energy_loss = T- - T+ [J]
/// (five_link::impact at x_minus, models/five_link_impact.h).
struct ImpactColumns {
  double impulse_n, impulse_t;
  double lock_impulse_q3, lock_impulse_q4;
  double in_friction_cone;
  double trailing_foot_vn;
  double liftoff;
  double kinetic_energy_loss;
};
ImpactColumns impact_columns(const swc::FiveLinkSystem& sys, const swc::EventRecord<10>& ev) {
  if (checked_guard(sys, ev.guard).action != swc::GuardAction::Reset)
    return {kNan, kNan, kNan, kNan, kNan, kNan, kNan, kNan};
  const auto imp = swc::five_link::impact(sys.robot(), ev.x_minus);
  return {imp.foot_impulse.normal,
          imp.foot_impulse.tangent,
          imp.lock_impulse[0],
          imp.lock_impulse[1],
          swc::five_link::in_friction_cone(imp.foot_impulse) ? 1.0 : 0.0,
          imp.trailing_foot_vn,
          imp.trailing_foot_vn > 0.0 ? 1.0 : 0.0,
          imp.kinetic_energy_loss};
}

/// Counts over a run's events.
struct EventCounts {
  long heel_strikes = 0;
  long outside_friction_cone = 0;  ///< heel strikes whose foot impulse is outside the cone
  long without_liftoff = 0;        ///< heel strikes after which the trailing foot does not lift
};
EventCounts count_events(const swc::FiveLinkSystem& sys, const swc::HybridRunResult<10>& r) {
  EventCounts c;
  for (const auto& ev : r.events) {
    if (checked_guard(sys, ev.guard).action != swc::GuardAction::Reset) continue;
    ++c.heel_strikes;
    const ImpactColumns k = impact_columns(sys, ev);
    if (k.in_friction_cone != 1.0) ++c.outside_friction_cone;
    if (k.liftoff != 1.0) ++c.without_liftoff;
  }
  return c;
}

/// The provenance lines after the model: the controller and the integrator options.
std::vector<std::string> provenance(const swc::IntegratorOptions& opt) {
  return {"controller: none (passive; leg springs k_l, r0, dampers c_l)",
          std::string("integrator: ") + swc::to_string(opt.backend) + ", rtol " +
              swc::format_double(opt.rtol) + ", atol " + swc::format_double(opt.atol) + ", t_end " +
              swc::format_double(opt.t_end) + " s, output_dt " + swc::format_double(opt.output_dt) +
              " s"};
}

}  // namespace

/// One passive run from x0 = (q1..q5, qd1..qd5): the state, then E = T + V_g + V_s and the
/// stance foot's ground reaction fn, ft (u = 0); in the events E before and after and the
/// heel strike's impact (impact_columns above).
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
  rec.info = swc::io::system_run_info(sys, five_link_state_names(false),
                                      swc::io::to_json(sys.params()), "five_link");
  rec.view = swc::io::run_view(r, 0.0, x0, o);
  rec.options = o;
  rec.provenance = provenance(o);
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
    const ImpactColumns k = impact_columns(sys, ev);
    rec.event_values.insert(rec.event_values.end(),
                            {energy(ev.x_minus), energy(ev.x_plus), k.impulse_n, k.impulse_t,
                             k.lock_impulse_q3, k.lock_impulse_q4, k.in_friction_cone,
                             k.trailing_foot_vn, k.liftoff, k.kinetic_energy_loss});
  }
  const EventCounts n = count_events(sys, r);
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

namespace {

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

}  // namespace

BatchTools batch_tools() {
  BatchTools b;
  b.check_state = [](const swc::io::ModelSpec& spec, const LoopRequest&,
                     const std::vector<double>& x, const std::string& what) {
    check_state(swc::FiveLinkSystem(spec.five_link("swc batch")), state10(x), what);
  };
  b.run = [](const swc::io::ModelSpec& spec, const LoopRequest&,
             std::span<const std::vector<double>> starts, const swc::BatchOptions& bo) {
    const swc::FiveLinkSystem sys(spec.five_link("swc batch"));
    std::vector<std::array<double, 10>> x0;
    for (const auto& v : starts) x0.push_back(state10(v));
    auto r = swc::integrate_batch(sys, 0.0, std::span<const std::array<double, 10>>(x0), bo,
                                  [&](std::size_t i, const swc::HybridRunResult<10>& run) {
                                    RunRowX row = run_row_of(run);
                                    row.heel_strikes = count_events(sys, run).heel_strikes;
                                    row.E0 = swc::five_link::energy(sys.robot(), x0[i]);
                                    row.E = swc::five_link::energy(sys.robot(), run.x_final);
                                    return row;
                                  });
    return std::move(r.classes);
  };
  b.width = [](const swc::io::ModelSpec&, int requested) {
    return swc::resolve_batch_width<swc::FiveLinkSystem>(requested);
  };
  b.provenance = [](const swc::io::ModelSpec& spec, const LoopRequest&,
                    const swc::BatchOptions& bo) {
    (void)swc::FiveLinkSystem(spec.five_link("swc batch"));  // validates, as before
    return provenance(bo.integrator);
  };
  return b;
}

}  // namespace swc::registry::five_link_passive
