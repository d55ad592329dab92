// swc/io/run_record.h — one run of any model kind as the front ends receive it: the run in the
// system's state coordinates (io/system_run_io.h's RunView and SystemRunInfo) plus the kind's own
// columns, summary fields, provenance lines and report clauses (the per-model column hooks), and
// the one writer set for its trajectory CSV, events CSV and JSON summary.
//
// Trajectory CSV:  t,<trajectory_leading_columns>,<state names>,<trajectory_columns>
//                  one row per sample; the state names are those of `trajectory_states` (every
//                  component when it is empty)
// Events CSV:      t,guard,<name>_minus...,<name>_plus...,<event_columns>   one row per event;
//                  t,guard,<event_columns> with event_states = EventStates::None
// Summary JSON:    SummaryLayout::System (the default): io::system_run_summary_json with
//                  `summary_fields`, then `summary_json`, inserted after "x_final" and
//                  `summary_counts` appended to "counts" (non-finite numbers as null).
//                  SummaryLayout::Flat: one object of "command", "kind", "termination",
//                  "message", "t_final", "x_final" and every summary_fields, summary_counts and
//                  summary_json entry, keys in name order (the five-link SWC runs' form).
//                  SummaryLayout::Entries: "swc_version", "command", the summary_json entries
//                  in their order, "outputs" (the compass's form).
// Every file carries the provenance comments (the command line, "# model: {...}", then
// `provenance`) and is written atomically.
//
// A kind's simulate (registry/registry.h, Kind::simulate) fills a RunRecord; `swc simulate` and
// the Python module write or return it without knowing the kind.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "swc/integrate/hybrid_run.h"
#include "swc/io/system_run_io.h"

namespace swc::io {

/// Whether the events CSV has the state before and after each event.
enum class EventStates {
  MinusPlus,  ///< <name>_minus..., <name>_plus... after the guard (the default)
  None,       ///< no state columns: the kind's event_columns describe the event
};

/// The summary JSON's form (see the top of this header).
enum class SummaryLayout {
  System,  ///< io::system_run_summary_json and the kind's fields (the default)
  Flat,    ///< the run's outcome and the kind's fields in one object, keys in name order
  /// "swc_version", "command", then the summary_json entries in their order, then "outputs":
  /// the kind gives the whole summary (the compass's, registry/compass_run.h)
  Entries,
};

struct RunRecord {
  SystemRunInfo info;         ///< state names, guard names and actions, model JSON, kind
  RunView view;               ///< the run (view.options is not used: see `options`)
  IntegratorOptions options;  ///< the options it ran with
  /// Columns after the state in the trajectory CSV, and their values: view.t.size() rows of
  /// trajectory_columns.size() values, row-major.
  std::vector<std::string> trajectory_columns;
  std::vector<double> trajectory_values;
  /// Columns after x_minus, x_plus in the events CSV: view.events.size() rows, row-major.
  std::vector<std::string> event_columns;
  std::vector<double> event_values;
  /// Summary fields (after "x_final") and further "counts" entries, in order.
  std::vector<std::pair<std::string, double>> summary_fields;
  std::vector<std::pair<std::string, long>> summary_counts;
  std::vector<std::string> provenance;  ///< further comment lines, e.g. "integrator: dop853"
  std::vector<std::string> notes;       ///< clauses of the one-line report, e.g. "2 of 5 ..."
  /// Columns between t and the state in the trajectory CSV, and their values: view.t.size() rows
  /// of trajectory_leading_columns.size() values, row-major.
  std::vector<std::string> trajectory_leading_columns;
  std::vector<double> trajectory_leading_values;
  /// The state components the trajectory CSV writes, in order (indices into
  /// info.state_names); empty: every component.
  std::vector<int> trajectory_states;
  EventStates event_states = EventStates::MinusPlus;
  SummaryLayout summary_layout = SummaryLayout::System;
  /// Summary entries whose values are JSON text (a string, array or object), after
  /// summary_fields: e.g. {"wall", R"({"x": 4.65})"}.
  std::vector<std::pair<std::string, std::string>> summary_json;
  /// The event count of the report (default: every event).
  long reported_events() const { return static_cast<long>(view.events.size()); }
};

/// Throws std::logic_error when the hook columns do not match the run (rows x columns) or a
/// trajectory_states index is out of range.
void check_record(const RunRecord& r);
/// The three files; throw swc::InvalidArgument for a failed write (see CsvWriter).
void write_run_trajectory_csv(const std::string& path, const RunRecord& r,
                              const std::string& command_line);
void write_run_events_csv(const std::string& path, const RunRecord& r,
                          const std::string& command_line);
/// outputs: e.g. {"trajectory", "traj.csv"}.
std::string run_summary_json(const RunRecord& r, const std::string& command_line,
                             const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace swc::io
