#include "swc/io/run_record.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "swc/io/csv_writer.h"
#include "swc/io/run_record_columns.h"

namespace swc::io {
namespace {

Provenance provenance_of(const RunRecord& r, const std::string& command_line) {
  return {command_line, r.info.model_json, r.provenance};
}

/// SummaryLayout::Flat: nlohmann::json keeps its keys in name order.
std::string flat_summary_json(const RunRecord& r, const std::string& command_line) {
  using Json = nlohmann::json;
  const auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json j = Json::object();
  j["command"] = command_line;
  j["kind"] = r.info.kind;
  j["termination"] = to_string(r.view.termination);
  j["message"] = r.view.message;
  j["t_final"] = number(r.view.t_final);
  Json x = Json::array();
  for (double v : r.view.x_final) x.push_back(number(v));
  j["x_final"] = x;
  for (const auto& [name, v] : r.summary_fields) j[name] = number(v);
  for (const auto& [name, n] : r.summary_counts) j[name] = n;
  for (const auto& [name, text] : r.summary_json) j[name] = Json::parse(text);
  return j.dump(2) + "\n";
}

}  // namespace

void check_record(const RunRecord& r) {
  const std::size_t n = r.info.state_names.size();
  if (r.view.x.size() != r.view.t.size() * n)
    throw std::logic_error("RunRecord: samples do not match the state names");
  if (r.trajectory_values.size() != r.view.t.size() * r.trajectory_columns.size())
    throw std::logic_error("RunRecord: trajectory hook values do not match its columns");
  if (r.event_values.size() != r.view.events.size() * r.event_columns.size())
    throw std::logic_error("RunRecord: event hook values do not match its columns");
  if (r.trajectory_leading_values.size() != r.view.t.size() * r.trajectory_leading_columns.size())
    throw std::logic_error("RunRecord: leading trajectory values do not match their columns");
  for (int i : r.trajectory_states)
    if (i < 0 || static_cast<std::size_t>(i) >= n)
      throw std::logic_error("RunRecord: trajectory state index " + std::to_string(i) +
                             " out of range");
}

namespace {

/// The state components the trajectory CSV writes, in order.
std::vector<std::size_t> written_states(const RunRecord& r) {
  std::vector<std::size_t> states;
  for (int i : r.trajectory_states) states.push_back(static_cast<std::size_t>(i));
  if (r.trajectory_states.empty())
    for (std::size_t i = 0; i < r.info.state_names.size(); ++i) states.push_back(i);
  return states;
}

}  // namespace

std::vector<std::string> trajectory_csv_columns(const RunRecord& r) {
  std::vector<std::string> head{"t"};
  head.insert(head.end(), r.trajectory_leading_columns.begin(), r.trajectory_leading_columns.end());
  for (std::size_t i : written_states(r)) head.push_back(r.info.state_names[i]);
  head.insert(head.end(), r.trajectory_columns.begin(), r.trajectory_columns.end());
  return head;
}

std::vector<std::string> events_csv_columns(const RunRecord& r) {
  std::vector<std::string> head{"t", "guard"};
  if (r.event_states == EventStates::MinusPlus) {
    for (const auto& s : r.info.state_names) head.push_back(s + "_minus");
    for (const auto& s : r.info.state_names) head.push_back(s + "_plus");
  }
  head.insert(head.end(), r.event_columns.begin(), r.event_columns.end());
  return head;
}

std::string csv_columns_text(const RunRecord& r) {
  const auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& c : v) s += (s.empty() ? "" : ",") + c;
    return s;
  };
  return "trajectory: " + join(trajectory_csv_columns(r)) +
         "\nevents: " + join(events_csv_columns(r)) + "\n";
}

void write_run_trajectory_csv(const std::string& path, const RunRecord& r,
                              const std::string& command_line) {
  check_record(r);
  const std::size_t n = r.info.state_names.size(), m = r.trajectory_columns.size();
  const std::size_t l = r.trajectory_leading_columns.size();
  const std::vector<std::size_t> states = written_states(r);
  CsvWriter w(path, provenance_of(r, command_line));
  w.header(trajectory_csv_columns(r));
  std::vector<CsvCell> cells;
  for (std::size_t k = 0; k < r.view.t.size(); ++k) {
    cells.clear();
    cells.emplace_back(r.view.t[k]);
    for (std::size_t i = 0; i < l; ++i) cells.emplace_back(r.trajectory_leading_values[k * l + i]);
    for (std::size_t i : states) cells.emplace_back(r.view.x[k * n + i]);
    for (std::size_t i = 0; i < m; ++i) cells.emplace_back(r.trajectory_values[k * m + i]);
    w.row(cells);
  }
  w.commit();
}

void write_run_events_csv(const std::string& path, const RunRecord& r,
                          const std::string& command_line) {
  check_record(r);
  const std::size_t m = r.event_columns.size();
  CsvWriter w(path, provenance_of(r, command_line));
  const bool with_states = r.event_states == EventStates::MinusPlus;
  w.header(events_csv_columns(r));
  std::vector<std::string> names;
  for (const auto& e : r.view.events)
    names.push_back(e.guard >= 0 && e.guard < static_cast<int>(r.info.guard_names.size())
                        ? r.info.guard_names[static_cast<std::size_t>(e.guard)]
                        : "guard" + std::to_string(e.guard));
  std::vector<CsvCell> cells;
  for (std::size_t k = 0; k < r.view.events.size(); ++k) {
    const auto& e = r.view.events[k];
    cells.clear();
    cells.emplace_back(e.t);
    cells.emplace_back(names[k]);
    if (with_states) {
      for (double v : e.x_minus) cells.emplace_back(v);
      for (double v : e.x_plus) cells.emplace_back(v);
    }
    for (std::size_t i = 0; i < m; ++i) cells.emplace_back(r.event_values[k * m + i]);
    w.row(cells);
  }
  w.commit();
}

std::string run_summary_json(const RunRecord& r, const std::string& command_line,
                             const std::vector<std::pair<std::string, std::string>>& outputs) {
  using Json = nlohmann::ordered_json;
  if (r.summary_layout == SummaryLayout::Flat) return flat_summary_json(r, command_line);
  if (r.summary_layout == SummaryLayout::Entries) {
    Json j;
    j["swc_version"] = SWC_VERSION;
    j["command"] = command_line;
    for (const auto& [name, text] : r.summary_json) j[name] = Json::parse(text);
    Json out = Json::object();
    for (const auto& [kind, path] : outputs) out[kind] = path;
    j["outputs"] = out;
    return j.dump(2) + "\n";
  }
  RunView view = r.view;
  view.options = &r.options;
  if (r.summary_fields.empty() && r.summary_counts.empty() && r.summary_json.empty())
    return system_run_summary_json(r.info, view, command_line, outputs);
  const Json base = Json::parse(system_run_summary_json(r.info, view, command_line, outputs));
  Json j = Json::object();
  for (const auto& [key, value] : base.items()) {
    j[key] = value;
    if (key == "x_final") {
      for (const auto& [name, v] : r.summary_fields)
        j[name] = std::isfinite(v) ? Json(v) : Json(nullptr);
      for (const auto& [name, text] : r.summary_json) j[name] = Json::parse(text);
    }
    if (key == "counts")
      for (const auto& [name, n] : r.summary_counts) j[key][name] = n;
  }
  return j.dump(2) + "\n";
}

}  // namespace swc::io
