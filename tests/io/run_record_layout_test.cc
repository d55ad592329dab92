// The layout hooks of io/run_record.h on a hand-made record: leading trajectory columns and a
// chosen subset of the state, events without their state columns, the flat summary (keys in name
// order, non-finite as null, JSON-text entries parsed) and JSON-text entries in the system
// summary; the default layout unchanged; check_record refusing hooks that do not match the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/temp_dir.h"
#include "swc/io/run_record.h"

namespace swc::io {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// Two samples of a 3-state run with one reset event.
RunRecord toy() {
  RunRecord r;
  r.info = {{"a", "b", "c"}, {"hit"}, {GuardAction::Reset}, R"({"kind":"toy"})", "toy"};
  r.view.t = {0.0, 1.0};
  r.view.x = {1, 2, 3, 4, 5, 6};
  r.view.x0 = {1, 2, 3};
  r.view.x_final = {4, 5, 6};
  r.view.t_final = 1.0;
  r.view.events = {{0.5, 0, {1, 2, 3}, {4, 5, 6}}};
  return r;
}

/// The lines of a CSV file that are not provenance comments.
std::vector<std::string> table(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(swc::testing::read_all(path));
  for (std::string line; std::getline(in, line);)
    if (!line.starts_with("#")) out.push_back(line);
  return out;
}

TEST(RunRecordLayout, DefaultLayoutIsTheStateAfterTime) {
  swc::testing::TempDir dir;
  const RunRecord r = toy();
  write_run_trajectory_csv(dir.file("t.csv"), r, "cmd");
  write_run_events_csv(dir.file("e.csv"), r, "cmd");
  EXPECT_EQ(table(dir.file("t.csv")), (std::vector<std::string>{"t,a,b,c", "0,1,2,3", "1,4,5,6"}));
  EXPECT_EQ(table(dir.file("e.csv")),
            (std::vector<std::string>{"t,guard,a_minus,b_minus,c_minus,a_plus,b_plus,c_plus",
                                      "0.5,hit,1,2,3,4,5,6"}));
  const auto j = nlohmann::ordered_json::parse(run_summary_json(r, "cmd", {}));
  EXPECT_EQ(j.begin().key(), "swc_version");
  EXPECT_TRUE(j.contains("counts"));
}

TEST(RunRecordLayout, LeadingColumnsAndAStateSubset) {
  swc::testing::TempDir dir;
  RunRecord r = toy();
  r.trajectory_leading_columns = {"L"};
  r.trajectory_leading_values = {10, 20};
  r.trajectory_states = {2, 0};
  r.trajectory_columns = {"h"};
  r.trajectory_values = {7, 8};
  write_run_trajectory_csv(dir.file("t.csv"), r, "cmd");
  EXPECT_EQ(table(dir.file("t.csv")),
            (std::vector<std::string>{"t,L,c,a,h", "0,10,3,1,7", "1,20,6,4,8"}));
}

TEST(RunRecordLayout, EventsWithoutStates) {
  swc::testing::TempDir dir;
  RunRecord r = toy();
  r.event_states = EventStates::None;
  r.event_columns = {"e1", "e2"};
  r.event_values = {9, kNan};
  write_run_events_csv(dir.file("e.csv"), r, "cmd");
  EXPECT_EQ(table(dir.file("e.csv")), (std::vector<std::string>{"t,guard,e1,e2", "0.5,hit,9,nan"}));
}

TEST(RunRecordLayout, FlatSummaryInNameOrder) {
  RunRecord r = toy();
  r.summary_layout = SummaryLayout::Flat;
  r.summary_fields = {{"zeta", kNan}, {"alpha", 1.5}};
  r.summary_counts = {{"n", 3}};
  r.summary_json = {{"obj", R"({"y": 1, "x": null})"}, {"label", R"("fig9")"}};
  const std::string text = run_summary_json(r, "swc simulate --x", {{"trajectory", "t.csv"}});
  EXPECT_EQ(text.substr(0, 21), "{\n  \"alpha\": 1.5,\n  \"");
  EXPECT_EQ(text.back(), '\n');
  const auto j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"alpha", "command", "kind", "label", "message", "n",
                                            "obj", "t_final", "termination", "x_final", "zeta"}));
  EXPECT_EQ(j["command"], "swc simulate --x");
  EXPECT_EQ(j["kind"], "toy");
  EXPECT_EQ(j["termination"], "reached_t_end");
  EXPECT_EQ(j["n"], 3);
  EXPECT_TRUE(j["n"].is_number_integer());
  EXPECT_TRUE(j["zeta"].is_null());
  EXPECT_EQ(j["label"], "fig9");
  EXPECT_EQ(j["obj"].begin().key(), "x");  // nested objects in name order too
  EXPECT_EQ(j["x_final"], nlohmann::ordered_json::parse("[4.0, 5.0, 6.0]"));
}

TEST(RunRecordLayout, JsonEntriesFollowTheFieldsInTheSystemSummary) {
  RunRecord r = toy();
  r.summary_fields = {{"E0", 2.0}};
  r.summary_json = {{"extra", "[1, 2]"}};
  r.summary_counts = {{"hits", 1}};
  const auto j = nlohmann::ordered_json::parse(run_summary_json(r, "cmd", {}));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const auto at = [&](const std::string& k) {
    return std::find(keys.begin(), keys.end(), k) - keys.begin();
  };
  EXPECT_EQ(at("E0"), at("x_final") + 1);
  EXPECT_EQ(at("extra"), at("E0") + 1);
  EXPECT_EQ(j["extra"], nlohmann::ordered_json::parse("[1, 2]"));
  EXPECT_EQ(j["counts"]["hits"], 1);
}

TEST(RunRecordLayout, CheckRecordRefusesHooksThatDoNotMatch) {
  RunRecord r = toy();
  r.trajectory_leading_columns = {"L"};
  r.trajectory_leading_values = {1.0};  // one row short
  EXPECT_THROW(check_record(r), std::logic_error);
  r.trajectory_leading_values = {1.0, 2.0};
  EXPECT_NO_THROW(check_record(r));
  r.trajectory_states = {0, 3};
  EXPECT_THROW(check_record(r), std::logic_error);
  r.trajectory_states = {-1};
  EXPECT_THROW(check_record(r), std::logic_error);
  swc::testing::TempDir dir;
  EXPECT_THROW(write_run_trajectory_csv(dir.file("t.csv"), r, "cmd"), std::logic_error);
  EXPECT_EQ(dir.entries(), 0);
}

}  // namespace
}  // namespace swc::io
