#include "swc/registry/compass_run.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/integrate.h"
#include "swc/io/integrator_json.h"
#include "swc/io/model_file.h"
#include "swc/models/compass_impact.h"
#include "swc/registry/run_row_of.h"

namespace swc::registry {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool is_impact(const CompassSystem& sys, int guard) {
  return sys.config().reset == ResetKind::Impact && sys.guard(guard).action == GuardAction::Reset;
}

const GuardSpec& checked_guard(const CompassSystem& sys, int guard) {
  SWC_CHECK(guard >= 0 && guard < sys.num_guards(),
            "event with guard index " + std::to_string(guard) + " out of range");
  return sys.guard(guard);
}

/// JSON has no nan or inf: null for them.
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json vec(const std::array<double, 4>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}

State4<double> state4(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 4)
    throw InvalidArgument(what + " has " + std::to_string(v.size()) +
                          " values: expected the 4 of a compass state");
  return {v[0], v[1], v[2], v[3]};
}

/// The summary's entries between "command" and "outputs" (see compass_run.h).
std::vector<std::pair<std::string, std::string>> summary_entries(const CompassSystem& sys,
                                                                 const HybridRunResult<4>& r,
                                                                 const State4<double>& x0,
                                                                 const IntegratorOptions& opt) {
  const auto& c = sys.config();
  const CompassParams& P = c.model;
  const CompassEventCounts ec = count_compass_events(sys, r);
  Json j;
  j["termination"] = to_string(r.termination);
  j["physical"] = r.physical();
  j["message"] = r.message;
  j["t0"] = number(0.0);
  j["t_final"] = number(r.t_final);
  j["x_final"] = vec(r.x_final);
  j["z_final"] = vec(compass::to_canonical(P, r.x_final));
  j["x0"] = vec(x0);
  j["z0"] = vec(compass::to_canonical(P, x0));
  // Rule 5 (integrate/zeno_accumulation.h): null unless termination is stopped_at_L+.
  j["accumulation"] = {{"time", number(r.accumulation_time)},
                       {"ratio", number(r.accumulation_ratio)},
                       {"state", vec(r.accumulation_state)},
                       {"Hc", number(compass::controlled_energy(P, r.accumulation_state))}};
  Json by_kind = Json::object();
  for (int i = 0; i < sys.num_guards(); ++i) by_kind[sys.guard(i).name] = 0;
  for (const auto& [name, n] : ec.by_kind) by_kind[name] = n;
  j["counts"] = {{"steps", r.steps},
                 {"rejected_steps", r.rejected_steps},
                 {"rhs_evaluations", r.rhs_evaluations},
                 {"samples", r.t.size()},
                 {"events", ec.events},
                 {"resets", ec.resets},
                 {"impacts", ec.impacts},
                 {"impacts_without_liftoff", ec.impacts_without_liftoff},
                 {"events_by_guard", by_kind}};
  j["model"] = {{"m1", number(P.m1)}, {"m2", number(P.m2)}, {"L", number(P.L)},
                {"b", number(P.b)},   {"g", number(P.g)},   {"slope", number(P.slope)}};
  j["controller"] = to_string(c.controller);
  j["reset"] = to_string(c.reset);
  j["qbar"] = number(c.qbar);
  j["kp"] = number(c.gains.kp);
  j["kd"] = number(c.gains.kd);
  j["integrator"] = io::integrator_json(opt);
  std::vector<std::pair<std::string, std::string>> entries;
  for (const auto& [key, value] : j.items()) entries.emplace_back(key, value.dump());
  return entries;
}

/// The report clauses (see compass_run.h).
std::vector<std::string> notes(const HybridRunResult<4>& r, const CompassEventCounts& n) {
  std::vector<std::string> out;
  if (n.impacts_without_liftoff > 0)
    out.push_back(
        fmt::format("{} of {} impacts without lift-off", n.impacts_without_liftoff, n.impacts));
  if (r.termination == Termination::StoppedAtLimitSet)
    out.push_back(fmt::format(
        "accumulation at t_inf={:.12g} (interval ratio {:.9g}), x_inf=({:.9g}, {:.9g}, {:.3g}, "
        "{:.3g})",
        r.accumulation_time, r.accumulation_ratio, r.accumulation_state[0], r.accumulation_state[1],
        r.accumulation_state[2], r.accumulation_state[3]));
  return out;
}

}  // namespace

CompassSystemConfig compass_loop(const CompassParams& P, const LoopRequest& loop) {
  CompassSystemConfig c;
  c.model = P;
  if (loop.controller == "none")
    c.controller = ControllerKind::None;
  else if (loop.controller == "swc-exact")
    c.controller = ControllerKind::SwcExact;
  else if (loop.controller == "swc-pd")
    c.controller = ControllerKind::SwcPd;
  else
    throw InvalidArgument("--controller = " + loop.controller +
                          " is invalid for kind compass: expected swc-pd, swc-exact or none");
  c.reset = loop.reset == LoopReset::Ideal ? ResetKind::Ideal : ResetKind::Impact;
  c.qbar = loop.qbar;
  c.gains = {loop.kp, loop.kd};
  // qbar and the gains are recorded even when --controller none ignores them: keep them sane.
  require(loop.qbar > 0.0 && loop.qbar < std::numbers::pi / 2, "qbar", loop.qbar,
          "0 < qbar < pi/2 [rad]");
  require_finite("kp", loop.kp);
  require_finite("kd", loop.kd);
  c.validate();
  return c;
}

State4<double> compass_start(const CompassSystem& sys, const InitialState& start) {
  const State4<double> given = state4(start.values, start.what);
  if (start.chart == StateChart::State) {
    require_initial_state(sys, 0.0, given, start.what);
    return given;
  }
  const State4<double> x0 = compass::to_velocity(sys.model(), given);
  require_initial_state(sys, 0.0, x0, start.what + " (as q1,q2,qd1,qd2)");
  return x0;
}

CompassImpactColumns compass_impact_columns(const CompassSystem& sys, const EventRecord<4>& ev) {
  checked_guard(sys, ev.guard);
  if (!is_impact(sys, ev.guard)) return {kNan, kNan, kNan, kNan};
  const auto rep = compass::impact_report(sys.model(), ev.x_minus);
  const bool liftoff = rep.trailing_foot_vn > 0.0 && rep.impulse_normal > 0.0;
  return {rep.impulse_normal, rep.impulse_tangent, rep.trailing_foot_vn, liftoff ? 1.0 : 0.0};
}

CompassEventCounts count_compass_events(const CompassSystem& sys, const HybridRunResult<4>& r) {
  CompassEventCounts c;
  for (const auto& ev : r.events) {
    const GuardSpec& g = checked_guard(sys, ev.guard);
    ++c.events;
    ++c.by_kind[g.name];
    if (g.action != GuardAction::Reset) continue;
    ++c.resets;
    if (!is_impact(sys, ev.guard)) continue;
    ++c.impacts;
    if (compass_impact_columns(sys, ev).liftoff != 1.0) ++c.impacts_without_liftoff;
  }
  return c;
}

std::vector<std::string> compass_provenance(const CompassSystem& sys, const IntegratorOptions& o) {
  const auto& c = sys.config();
  return {
      std::string("controller: ") + to_string(c.controller),
      std::string("reset: ") + to_string(c.reset),
      "qbar: " + format_double(c.qbar) + " rad",
      "kp: " + format_double(c.gains.kp) + " N m/rad, kd: " + format_double(c.gains.kd) +
          " N m s/rad",
      std::string("integrator: ") + to_string(o.backend) + ", rtol " + format_double(o.rtol) +
          ", atol " + format_double(o.atol) + ", t_end " + format_double(o.t_end) +
          " s, output_dt " + format_double(o.output_dt) + " s",
  };
}

io::RunRecord compass_run_record(const CompassSystem& sys, const HybridRunResult<4>& r,
                                 const State4<double>& x0, const IntegratorOptions& o) {
  SWC_CHECK(r.t.size() == r.x.size(), "trajectory has " + std::to_string(r.t.size()) +
                                          " times but " + std::to_string(r.x.size()) + " states");
  const CompassParams& P = sys.model();
  io::RunRecord rec;
  rec.info = io::system_run_info(sys, {"q1", "q2", "qd1", "qd2"}, io::to_json(P), "compass");
  rec.view = io::run_view(r, 0.0, x0, o);
  rec.options = o;
  rec.provenance = compass_provenance(sys, o);

  // t, the canonical state z, then qd, H0, Hc, y, tau.
  rec.trajectory_leading_columns = {"q1", "q2", "p1", "p2"};
  rec.trajectory_states = {2, 3};
  rec.trajectory_columns = {"H0", "Hc", "y", "tau"};
  for (const State4<double>& x : r.x) {
    const State4<double> z = compass::to_canonical(P, x);
    rec.trajectory_leading_values.insert(rec.trajectory_leading_values.end(),
                                         {x[0], x[1], z[2], z[3]});
    rec.trajectory_values.insert(rec.trajectory_values.end(),
                                 {compass::energy(P, x), compass::controlled_energy(P, x),
                                  compass::output_y(x), sys.torque(x)});
  }

  rec.event_states = io::EventStates::None;
  rec.event_columns = {"q1_minus",  "q2_minus",  "p1_minus",         "p2_minus", "q1_plus",
                       "q2_plus",   "p1_plus",   "p2_plus",          "Hc_minus", "Hc_plus",
                       "impulse_n", "impulse_t", "trailing_foot_vn", "liftoff"};
  for (const auto& ev : r.events) {
    const State4<double> zm = compass::to_canonical(P, ev.x_minus);
    const State4<double> zp = compass::to_canonical(P, ev.x_plus);
    const CompassImpactColumns ic = compass_impact_columns(sys, ev);
    rec.event_values.insert(
        rec.event_values.end(),
        {zm[0], zm[1], zm[2], zm[3], zp[0], zp[1], zp[2], zp[3],
         compass::controlled_energy(P, ev.x_minus), compass::controlled_energy(P, ev.x_plus),
         ic.impulse_n, ic.impulse_t, ic.trailing_foot_vn, ic.liftoff});
  }

  rec.summary_layout = io::SummaryLayout::Entries;
  rec.summary_json = summary_entries(sys, r, x0, o);
  rec.notes = notes(r, count_compass_events(sys, r));
  return rec;
}

io::RunRecord compass_simulate(const io::ModelSpec& spec, const RunRequest& request) {
  const CompassSystem sys(compass_loop(spec.compass("swc simulate"), request.loop));
  const State4<double> x0 = compass_start(sys, request.start);
  const HybridRunResult<4> r = swc::integrate(sys, 0.0, x0, request.options);
  return compass_run_record(sys, r, x0, request.options);
}

BatchTools compass_batch_tools() {
  BatchTools b;
  b.check_state = [](const io::ModelSpec& spec, const LoopRequest& loop,
                     const std::vector<double>& x, const std::string& what) {
    const CompassSystem sys(compass_loop(spec.compass("swc batch"), loop));
    require_initial_state(sys, 0.0, state4(x, what), what + " (q1,q2,qd1,qd2)");
  };
  b.run = [](const io::ModelSpec& spec, const LoopRequest& loop,
             std::span<const std::vector<double>> starts, const BatchOptions& bo) {
    const CompassSystem sys(compass_loop(spec.compass("swc batch"), loop));
    std::vector<State4<double>> x0;
    x0.reserve(starts.size());
    for (const auto& v : starts) x0.push_back(state4(v, "a start of swc batch"));
    auto r =
        integrate_batch(sys, 0.0, std::span<const State4<double>>(x0), bo,
                        [](std::size_t, const HybridRunResult<4>& run) { return run_row_of(run); });
    return std::move(r.classes);
  };
  b.width = [](const io::ModelSpec&, int requested) {
    return resolve_batch_width<CompassSystem>(requested);
  };
  b.provenance = [](const io::ModelSpec& spec, const LoopRequest& loop, const BatchOptions& bo) {
    return compass_provenance(CompassSystem(compass_loop(spec.compass("swc batch"), loop)),
                              bo.integrator);
  };
  // --manifold: y = ydot = 0.
  b.grid = BatchGrid{{"q2", "qd2"}, "q2 = -q1 and qd2 = -qd1", [](std::vector<double>& x) {
                       x[1] = -x[0];
                       x[3] = -x[2];
                     }};
  b.table = [](const io::ModelSpec& spec) {
    const CompassParams P = spec.compass("swc batch");
    return BatchTable{{"t_final", "q1", "q2", "qd1", "qd2", "events", "steps", "H0", "Hc"},
                      [P](const RunRowX& run, std::vector<io::CsvCell>& cells) {
                        const State4<double> x = state4(run.x_final, "a row of swc batch");
                        cells.emplace_back(run.t_final);
                        for (double v : x) cells.emplace_back(v);
                        cells.emplace_back(run.events);
                        cells.emplace_back(run.steps);
                        cells.emplace_back(compass::energy(P, x));
                        cells.emplace_back(compass::controlled_energy(P, x));
                      }};
  };
  return b;
}

}  // namespace swc::registry
