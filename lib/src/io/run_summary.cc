#include "swc/io/run_summary.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "swc/io/trajectory_io.h"
#include "swc/models/compass.h"

namespace swc::io {
namespace {

using Json = nlohmann::ordered_json;

/// JSON has no nan or inf: write null for them (nlohmann would too, but say so explicitly).
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json vec(const std::array<double, 4>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}

}  // namespace

std::string run_summary_json(const CompassSystem& sys, const IntegratorOptions& opt,
                             const HybridRunResult<4>& r, const RunContext& ctx) {
  const auto& c = sys.config();
  const CompassParams& P = c.model;
  const EventCounts ec = count_events(sys, r);

  Json j;
  j["swc_version"] = SWC_VERSION;
  j["command"] = ctx.command_line;
  j["termination"] = to_string(r.termination);
  j["physical"] = r.physical();
  j["message"] = r.message;
  j["t0"] = number(ctx.t0);
  j["t_final"] = number(r.t_final);
  j["x_final"] = vec(r.x_final);
  j["z_final"] = vec(compass::to_canonical(P, r.x_final));
  j["x0"] = vec(ctx.x0);
  j["z0"] = vec(compass::to_canonical(P, ctx.x0));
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
  j["integrator"] = {
      {"backend", to_string(opt.backend)},  {"t_end", number(opt.t_end)},
      {"rtol", number(opt.rtol)},           {"atol", number(opt.atol)},
      {"h_initial", number(opt.h_initial)}, {"h_max", number(opt.h_max)},
      {"h_min", number(opt.h_min)},         {"max_steps", opt.max_steps},
      {"max_events", opt.max_events},       {"event_time_tol", number(opt.event_time_tol)},
      {"zeno_events", opt.zeno_events},     {"zeno_window", number(opt.zeno_window)},
      {"output_dt", number(opt.output_dt)}};
  Json outputs = Json::object();
  for (const auto& [kind, path] : ctx.outputs) outputs[kind] = path;
  j["outputs"] = outputs;
  return j.dump(2) + "\n";
}

}  // namespace swc::io
