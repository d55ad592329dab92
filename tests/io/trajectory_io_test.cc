// The run writers on a hand-made HybridRunResult, so they are tested without any integrator.
#include "swc/io/trajectory_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "io/temp_dir.h"
#include "swc/io/model_file.h"
#include "swc/io/run_summary.h"
#include "swc/models/compass_impact.h"

namespace swc::io {
namespace {

using swc::testing::read_all;
using swc::testing::TempDir;

struct Table {
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string c; std::getline(in, c, ',');) out.push_back(c);
  return out;
}

Table read_table(const std::string& path) {
  Table t;
  std::istringstream in(read_all(path));
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("# ", 0) == 0 && t.header.empty())
      t.comments.push_back(l);
    else if (t.header.empty())
      t.header = split(l);
    else
      t.rows.push_back(split(l));
  }
  return t;
}

double num(const std::string& s) {
  return std::strtod(s.c_str(), nullptr);
}

CompassSystemConfig fig5(ResetKind reset) {
  CompassSystemConfig c;
  c.model = {5.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcPd;
  c.reset = reset;
  c.qbar = 0.2;
  return c;
}

/// Three samples, a forward leg exchange at q1 = qbar, and a fall.
HybridRunResult<4> fake_run(const CompassSystem& sys) {
  HybridRunResult<4> r;
  r.termination = Termination::Fell;
  r.message = "hip reached the ground";
  const State4<double> xa{-0.2, 0.2, 1.1, -1.1}, xm{0.2, -0.2, 0.9, -0.95};
  const State4<double> xp = sys.reset(0, 0.4, xm);
  r.t = {0.0, 0.4, 0.4};
  r.x = {xa, xm, xp};
  r.events.push_back({0.4, 0, xm, xp});
  const State4<double> xf{1.5707963267948966, 0.1, 3.0, 0.0};
  r.events.push_back({0.9, 2, xf, xf});
  r.t_final = 0.9;
  r.x_final = xf;
  r.steps = 123;
  return r;
}

TEST(TrajectoryIo, TrajectoryColumnsComeFromTheModel) {
  TempDir dir;
  const CompassSystem sys(fig5(ResetKind::Impact));
  const auto r = fake_run(sys);
  IntegratorOptions opt;
  write_trajectory_csv(dir.file("t.csv"), sys, r, run_provenance(sys, opt, "swc simulate"));
  const Table t = read_table(dir.file("t.csv"));
  EXPECT_EQ(t.header, (std::vector<std::string>{"t", "q1", "q2", "p1", "p2", "qd1", "qd2", "H0",
                                                "Hc", "y", "tau"}));
  ASSERT_GE(t.comments.size(), 3u);
  EXPECT_EQ(t.comments[1], "# command: swc simulate");
  EXPECT_EQ(t.comments[2], "# model: " + to_json(sys.model()));
  ASSERT_EQ(t.rows.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& x = r.x[k];
    const auto z = compass::to_canonical(sys.model(), x);
    const auto& row = t.rows[k];
    ASSERT_EQ(row.size(), 11u);
    EXPECT_EQ(num(row[0]), r.t[k]);
    EXPECT_EQ(num(row[1]), x[0]);
    EXPECT_EQ(num(row[2]), x[1]);
    EXPECT_EQ(num(row[3]), z[2]);
    EXPECT_EQ(num(row[4]), z[3]);
    EXPECT_EQ(num(row[5]), x[2]);
    EXPECT_EQ(num(row[6]), x[3]);
    EXPECT_EQ(num(row[7]), compass::energy(sys.model(), x));
    EXPECT_EQ(num(row[8]), compass::controlled_energy(sys.model(), x));
    EXPECT_EQ(num(row[9]), x[0] + x[1]);
    EXPECT_EQ(num(row[10]), sys.torque(x));
  }
}

TEST(TrajectoryIo, EventsWithImpactColumns) {
  TempDir dir;
  const CompassSystem sys(fig5(ResetKind::Impact));
  const auto r = fake_run(sys);
  write_events_csv(dir.file("e.csv"), sys, r, {});
  const Table t = read_table(dir.file("e.csv"));
  EXPECT_EQ(t.header, (std::vector<std::string>{"t", "guard", "q1_minus", "q2_minus", "p1_minus",
                                                "p2_minus", "q1_plus", "q2_plus", "p1_plus",
                                                "p2_plus", "Hc_minus", "Hc_plus", "impulse_n",
                                                "impulse_t", "trailing_foot_vn", "liftoff"}));
  ASSERT_EQ(t.rows.size(), 2u);
  const auto& ex = t.rows[0];
  ASSERT_EQ(ex.size(), 16u);
  EXPECT_EQ(ex[1], "exchange+");
  const auto& ev = r.events[0];
  const auto zm = compass::to_canonical(sys.model(), ev.x_minus);
  const auto zp = compass::to_canonical(sys.model(), ev.x_plus);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(num(ex[2 + i]), zm[i]);
    EXPECT_EQ(num(ex[6 + i]), zp[i]);
  }
  EXPECT_EQ(num(ex[10]), compass::controlled_energy(sys.model(), ev.x_minus));
  EXPECT_EQ(num(ex[11]), compass::controlled_energy(sys.model(), ev.x_plus));
  const auto rep = compass::impact_report(sys.model(), ev.x_minus);
  EXPECT_EQ(num(ex[12]), rep.impulse_normal);
  EXPECT_EQ(num(ex[13]), rep.impulse_tangent);
  EXPECT_EQ(num(ex[14]), rep.trailing_foot_vn);
  const bool liftoff = rep.trailing_foot_vn > 0.0 && rep.impulse_normal > 0.0;
  EXPECT_EQ(ex[15], liftoff ? "1" : "0");

  const auto& fall = t.rows[1];
  EXPECT_EQ(fall[1], "fall");
  for (int c = 12; c < 16; ++c) EXPECT_EQ(fall[c], "nan");
  EXPECT_EQ(fall[2], fall[6]);  // terminal: plus = minus
}

TEST(TrajectoryIo, IdealResetsHaveNoImpactColumns) {
  TempDir dir;
  const CompassSystem sys(fig5(ResetKind::Ideal));
  const auto r = fake_run(sys);
  write_events_csv(dir.file("e.csv"), sys, r, {});
  const Table t = read_table(dir.file("e.csv"));
  ASSERT_EQ(t.rows.size(), 2u);
  for (const auto& row : t.rows)
    for (int c = 12; c < 16; ++c) EXPECT_EQ(row[c], "nan");
  const auto n = count_events(sys, r);
  EXPECT_EQ(n.events, 2);
  EXPECT_EQ(n.resets, 1);
  EXPECT_EQ(n.impacts, 0);
  EXPECT_EQ(n.impacts_without_liftoff, 0);
}

TEST(TrajectoryIo, CountsImpactsWithoutLiftoff) {
  const CompassSystem sys(fig5(ResetKind::Impact));
  auto r = fake_run(sys);
  // A second exchange whose trailing foot is driven into the ground: qd1- = 0 gives no lift-off.
  const State4<double> xm{0.2, -0.2, 0.0, 0.0};
  r.events.insert(r.events.begin() + 1, {0.5, 0, xm, sys.reset(0, 0.5, xm)});
  const auto n = count_events(sys, r);
  EXPECT_EQ(n.events, 3);
  EXPECT_EQ(n.resets, 2);
  EXPECT_EQ(n.impacts, 2);
  long expected = 0;
  for (const auto& ev : r.events)
    if (ev.guard == 0 && impact_columns(sys, ev).liftoff == 0.0) ++expected;
  EXPECT_GE(expected, 1);
  EXPECT_EQ(n.impacts_without_liftoff, expected);
  EXPECT_EQ(n.by_kind.at("exchange+"), 2);
  EXPECT_EQ(n.by_kind.at("fall"), 1);
}

TEST(RunSummary, RecordsTerminationCountsAndOptions) {
  const CompassSystem sys(fig5(ResetKind::Impact));
  const auto r = fake_run(sys);
  IntegratorOptions opt;
  opt.t_end = 5.0;
  opt.backend = Backend::Cvodes;
  RunContext ctx{
      "swc simulate --model fig5.json", 0.0, {0.2, -0.2, 1.0, -1.0}, {{"trajectory", "out.csv"}}};
  const auto j = nlohmann::json::parse(run_summary_json(sys, opt, r, ctx));
  EXPECT_EQ(j["termination"], "fell");
  EXPECT_EQ(j["physical"], true);
  EXPECT_EQ(j["message"], r.message);
  EXPECT_EQ(j["t_final"].get<double>(), 0.9);
  EXPECT_EQ(j["x_final"][0].get<double>(), r.x_final[0]);
  EXPECT_EQ(j["counts"]["steps"], 123);
  EXPECT_EQ(j["counts"]["events"], 2);
  EXPECT_EQ(j["counts"]["resets"], 1);
  EXPECT_EQ(j["counts"]["events_by_guard"]["exchange+"], 1);
  EXPECT_EQ(j["counts"]["events_by_guard"]["exchange-"], 0);
  EXPECT_TRUE(j["counts"].contains("impacts_without_liftoff"));
  EXPECT_EQ(j["model"]["m1"].get<double>(), 5.0);
  EXPECT_EQ(j["controller"], "swc-pd");
  EXPECT_EQ(j["reset"], "impact");
  EXPECT_EQ(j["qbar"].get<double>(), 0.2);
  EXPECT_EQ(j["kp"].get<double>(), 400.0);
  EXPECT_EQ(j["kd"].get<double>(), 40.0);
  EXPECT_EQ(j["integrator"]["backend"], "cvodes");
  EXPECT_EQ(j["integrator"]["t_end"].get<double>(), 5.0);
  EXPECT_EQ(j["outputs"]["trajectory"], "out.csv");
  EXPECT_EQ(j["command"], ctx.command_line);
}

TEST(RunSummary, NonFiniteNumbersAreNull) {
  const CompassSystem sys(fig5(ResetKind::Impact));
  HybridRunResult<4> r;
  r.termination = Termination::NonFiniteState;
  r.x_final = {NAN, 0.0, 0.0, 0.0};
  const auto j = nlohmann::json::parse(run_summary_json(sys, IntegratorOptions{}, r, {}));
  EXPECT_EQ(j["physical"], false);
  EXPECT_EQ(j["termination"], "non_finite_state");
  EXPECT_TRUE(j["x_final"][0].is_null());
}

}  // namespace
}  // namespace swc::io
