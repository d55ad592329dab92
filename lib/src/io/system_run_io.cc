#include "swc/io/system_run_io.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "swc/core/error.h"
#include "swc/io/integrator_json.h"

namespace swc::io {
namespace {

using Json = nlohmann::ordered_json;

Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json vec(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}

std::string guard_name(const SystemRunInfo& info, int i) {
  return i >= 0 && i < static_cast<int>(info.guard_names.size()) ? info.guard_names[i]
                                                                 : "guard" + std::to_string(i);
}

}  // namespace

nlohmann::ordered_json integrator_json(const IntegratorOptions& opt) {
  return {{"backend", to_string(opt.backend)},  {"t_end", number(opt.t_end)},
          {"rtol", number(opt.rtol)},           {"atol", number(opt.atol)},
          {"h_initial", number(opt.h_initial)}, {"h_max", number(opt.h_max)},
          {"h_min", number(opt.h_min)},         {"max_steps", opt.max_steps},
          {"max_events", opt.max_events},       {"event_time_tol", number(opt.event_time_tol)},
          {"zeno_events", opt.zeno_events},     {"zeno_window", number(opt.zeno_window)},
          {"output_dt", number(opt.output_dt)}};
}

void write_system_trajectory_csv(const std::string& path, const SystemRunInfo& info,
                                 const RunView& run, const Provenance& provenance) {
  const std::size_t n = info.state_names.size();
  if (run.x.size() != run.t.size() * n)
    throw std::logic_error("write_system_trajectory_csv: samples do not match the state names");
  CsvWriter w(path, provenance);
  std::vector<std::string> head{"t"};
  head.insert(head.end(), info.state_names.begin(), info.state_names.end());
  w.header(head);
  std::vector<CsvCell> cells;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    cells.clear();
    cells.emplace_back(run.t[k]);
    for (std::size_t i = 0; i < n; ++i) cells.emplace_back(run.x[k * n + i]);
    w.row(cells);
  }
  w.commit();
}

void write_system_events_csv(const std::string& path, const SystemRunInfo& info, const RunView& run,
                             const Provenance& provenance) {
  CsvWriter w(path, provenance);
  std::vector<std::string> head{"t", "guard"};
  for (const auto& s : info.state_names) head.push_back(s + "_minus");
  for (const auto& s : info.state_names) head.push_back(s + "_plus");
  w.header(head);
  std::vector<std::string> names;
  for (const auto& e : run.events) names.push_back(guard_name(info, e.guard));
  std::vector<CsvCell> cells;
  for (std::size_t k = 0; k < run.events.size(); ++k) {
    const auto& e = run.events[k];
    cells.clear();
    cells.emplace_back(e.t);
    cells.emplace_back(names[k]);
    for (double v : e.x_minus) cells.emplace_back(v);
    for (double v : e.x_plus) cells.emplace_back(v);
    w.row(cells);
  }
  w.commit();
}

std::string system_run_summary_json(
    const SystemRunInfo& info, const RunView& run, const std::string& command_line,
    const std::vector<std::pair<std::string, std::string>>& outputs) {
  Json j;
  j["swc_version"] = SWC_VERSION;
  j["command"] = command_line;
  j["kind"] = info.kind;
  j["termination"] = to_string(run.termination);
  j["physical"] = run.physical;
  j["message"] = run.message;
  j["t0"] = number(run.t0);
  j["t_final"] = number(run.t_final);
  j["state_names"] = info.state_names;
  j["x0"] = vec(run.x0);
  j["x_final"] = vec(run.x_final);
  Json by_guard = Json::object();
  for (const auto& g : info.guard_names) by_guard[g] = 0;
  int resets = 0;
  for (const auto& e : run.events) {
    const std::string g = guard_name(info, e.guard);
    by_guard[g] = by_guard.value(g, 0) + 1;
    if (e.guard >= 0 && e.guard < static_cast<int>(info.guard_actions.size()) &&
        info.guard_actions[e.guard] == GuardAction::Reset)
      ++resets;
  }
  j["counts"] = {{"steps", run.steps},
                 {"rejected_steps", run.rejected_steps},
                 {"rhs_evaluations", run.rhs_evaluations},
                 {"samples", run.t.size()},
                 {"events", run.events.size()},
                 {"resets", resets},
                 {"events_by_guard", by_guard}};
  j["model"] = info.model_json.empty() ? Json::object() : Json::parse(info.model_json);
  if (run.options != nullptr) {
    const IntegratorOptions& opt = *run.options;
    j["integrator"] = integrator_json(opt);
  }
  Json out = Json::object();
  for (const auto& [kind, path] : outputs) out[kind] = path;
  j["outputs"] = out;
  return j.dump(2) + "\n";
}

}  // namespace swc::io
