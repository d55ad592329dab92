// swc/io/system_run_io.h — the output files of one run of any hybrid system: trajectory CSV,
// events CSV and JSON summary, in the system's own state coordinates (io/run_record.h adds a
// kind's own columns and summary entries to them, e.g. the compass's canonical momenta).
//
// Trajectory CSV (io/csv_writer.h layout):  t,<state names>            one row per sample
// Events CSV:  t,guard,<name>_minus...,<name>_plus...                  one row per event; guard is
//              GuardSpec::name, and x_plus = x_minus for a terminal guard
// Summary JSON (pretty-printed, ends with a newline):
//   {"swc_version", "command", "kind", "termination", "physical", "message", "t0", "t_final",
//    "state_names": [...], "x0": [...], "x_final": [...],
//    "counts": {"steps", "rejected_steps", "rhs_evaluations", "samples", "events", "resets",
//               "events_by_guard": {"heelstrike": 12, ...}},
//    "model": {...}, "integrator": {...}, "outputs": {...}}
// Non-finite numbers are written as null.
//
//   const auto info = io::system_run_info(wheel, {"phi", "omega"}, io::to_json(m),
//   "rimless_wheel"); io::write_system_trajectory_csv("traj.csv", info, io::run_view(r, 0.0, x0,
//   opt), prov);
#pragma once

#include <array>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "swc/hybrid/hybrid_system.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/io/csv_writer.h"

namespace swc::io {

/// What the writers need to know about the system beside the run.
struct SystemRunInfo {
  std::vector<std::string> state_names;    ///< one per state component (CSV columns)
  std::vector<std::string> guard_names;    ///< GuardSpec::name of each guard
  std::vector<GuardAction> guard_actions;  ///< GuardSpec::action of each guard
  std::string model_json;                  ///< the model as a JSON object (io::to_json)
  std::string kind;                        ///< the model's kind, e.g. "rimless_wheel"
};

template <HybridSystem Sys>
SystemRunInfo system_run_info(const Sys& sys, std::vector<std::string> state_names,
                              std::string model_json, std::string kind) {
  SystemRunInfo info{std::move(state_names), {}, {}, std::move(model_json), std::move(kind)};
  for (int i = 0; i < sys.num_guards(); ++i) {
    info.guard_names.push_back(sys.guard(i).name);
    info.guard_actions.push_back(sys.guard(i).action);
  }
  return info;
}

/// The run, flattened for the non-template writers (row-major states); options must outlive it.
struct RunView {
  const IntegratorOptions* options = nullptr;
  Termination termination = Termination::ReachedTEnd;
  bool physical = true;
  std::string message;
  double t0 = 0.0, t_final = 0.0;
  std::vector<double> x0, x_final;
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  std::vector<double> t;  ///< sample times
  std::vector<double> x;  ///< samples, t.size() x dim
  struct Event {
    double t;
    int guard;
    std::vector<double> x_minus, x_plus;
  };
  std::vector<Event> events;
};

template <int N>
RunView run_view(const HybridRunResult<N>& r, double t0,
                 const std::type_identity_t<std::array<double, N>>& x0,
                 const IntegratorOptions& opt) {
  RunView v;
  v.options = &opt;
  v.termination = r.termination;
  v.physical = r.physical();
  v.message = r.message;
  v.t0 = t0;
  v.t_final = r.t_final;
  v.x0.assign(x0.begin(), x0.end());
  v.x_final.assign(r.x_final.begin(), r.x_final.end());
  v.steps = r.steps;
  v.rejected_steps = r.rejected_steps;
  v.rhs_evaluations = r.rhs_evaluations;
  v.t = r.t;
  for (const auto& s : r.x) v.x.insert(v.x.end(), s.begin(), s.end());
  for (const auto& e : r.events)
    v.events.push_back(
        {e.t, e.guard, {e.x_minus.begin(), e.x_minus.end()}, {e.x_plus.begin(), e.x_plus.end()}});
  return v;
}

/// Throws swc::InvalidArgument for a failed write (see CsvWriter).
void write_system_trajectory_csv(const std::string& path, const SystemRunInfo& info,
                                 const RunView& run, const Provenance& provenance);
void write_system_events_csv(const std::string& path, const SystemRunInfo& info, const RunView& run,
                             const Provenance& provenance);
/// outputs: e.g. {"trajectory", "traj.csv"}.
std::string system_run_summary_json(
    const SystemRunInfo& info, const RunView& run, const std::string& command_line,
    const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace swc::io
