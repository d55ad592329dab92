// The compass's runs behind the registry (registry/compass_run.h): the record of a hand-made
// HybridRunResult written by the one writer set of io/run_record.h (so the columns, the summary
// and the counts are tested without any integrator), the loop and start checks, and the kind's
// simulate and batch tools against the integrators they call.
#include "swc/registry/compass_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "io/expect_invalid.h"
#include "io/temp_dir.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/integrate.h"
#include "swc/io/model_file.h"
#include "swc/models/compass_impact.h"
#include "swc/registry/load_model.h"

namespace swc::registry {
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

const State4<double> kX0{0.2, -0.2, 1.0, -1.0};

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

io::RunRecord record(const CompassSystem& sys, const HybridRunResult<4>& r,
                     const IntegratorOptions& opt = {}) {
  return compass_run_record(sys, r, kX0, opt);
}

TEST(CompassRun, TrajectoryColumnsComeFromTheModel) {
  TempDir dir;
  const CompassSystem sys(fig5(ResetKind::Impact));
  const auto r = fake_run(sys);
  io::write_run_trajectory_csv(dir.file("t.csv"), record(sys, r), "swc simulate");
  const Table t = read_table(dir.file("t.csv"));
  EXPECT_EQ(t.header, (std::vector<std::string>{"t", "q1", "q2", "p1", "p2", "qd1", "qd2", "H0",
                                                "Hc", "y", "tau"}));
  ASSERT_GE(t.comments.size(), 8u);
  EXPECT_EQ(t.comments[1], "# command: swc simulate");
  EXPECT_EQ(t.comments[2], "# model: " + io::to_json(sys.model()));
  EXPECT_EQ(t.comments[3], "# controller: swc-pd");
  EXPECT_EQ(t.comments[4], "# reset: impact");
  EXPECT_EQ(t.comments[5], "# qbar: 0.2 rad");
  EXPECT_EQ(t.comments[6], "# kp: 400 N m/rad, kd: 40 N m s/rad");
  EXPECT_EQ(t.comments[7].rfind("# integrator: dop853, rtol ", 0), 0u) << t.comments[7];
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

TEST(CompassRun, EventsWithImpactColumns) {
  TempDir dir;
  const CompassSystem sys(fig5(ResetKind::Impact));
  const auto r = fake_run(sys);
  io::write_run_events_csv(dir.file("e.csv"), record(sys, r), "");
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

TEST(CompassRun, IdealResetsHaveNoImpactColumns) {
  TempDir dir;
  const CompassSystem sys(fig5(ResetKind::Ideal));
  const auto r = fake_run(sys);
  io::write_run_events_csv(dir.file("e.csv"), record(sys, r), "");
  const Table t = read_table(dir.file("e.csv"));
  ASSERT_EQ(t.rows.size(), 2u);
  for (const auto& row : t.rows)
    for (int c = 12; c < 16; ++c) EXPECT_EQ(row[c], "nan");
  const auto n = count_compass_events(sys, r);
  EXPECT_EQ(n.events, 2);
  EXPECT_EQ(n.resets, 1);
  EXPECT_EQ(n.impacts, 0);
  EXPECT_EQ(n.impacts_without_liftoff, 0);
  EXPECT_TRUE(record(sys, r).notes.empty());
}

TEST(CompassRun, CountsImpactsWithoutLiftoff) {
  const CompassSystem sys(fig5(ResetKind::Impact));
  auto r = fake_run(sys);
  // A second exchange whose trailing foot is driven into the ground: qd1- = 0 gives no lift-off.
  const State4<double> xm{0.2, -0.2, 0.0, 0.0};
  r.events.insert(r.events.begin() + 1, {0.5, 0, xm, sys.reset(0, 0.5, xm)});
  const auto n = count_compass_events(sys, r);
  EXPECT_EQ(n.events, 3);
  EXPECT_EQ(n.resets, 2);
  EXPECT_EQ(n.impacts, 2);
  long expected = 0;
  for (const auto& ev : r.events)
    if (ev.guard == 0 && compass_impact_columns(sys, ev).liftoff == 0.0) ++expected;
  EXPECT_GE(expected, 1);
  EXPECT_EQ(n.impacts_without_liftoff, expected);
  EXPECT_EQ(n.by_kind.at("exchange+"), 2);
  EXPECT_EQ(n.by_kind.at("fall"), 1);
  // The report's clause.
  const io::RunRecord rec = record(sys, r);
  ASSERT_EQ(rec.notes.size(), 1u);
  EXPECT_EQ(rec.notes[0], std::to_string(expected) + " of 2 impacts without lift-off");
  EXPECT_EQ(rec.reported_events(), 3);
}

TEST(CompassRun, AccumulationIsReported) {
  const CompassSystem sys(fig5(ResetKind::Impact));
  auto r = fake_run(sys);
  r.events.pop_back();
  r.termination = Termination::StoppedAtLimitSet;
  r.accumulation_time = 4.705943484;
  r.accumulation_ratio = 0.25;
  r.accumulation_state = {0.2, -0.2, 0.0, 0.0};
  const io::RunRecord rec = record(sys, r);
  ASSERT_FALSE(rec.notes.empty());
  EXPECT_EQ(rec.notes.back(),
            "accumulation at t_inf=4.705943484 (interval ratio 0.25), x_inf=(0.2, -0.2, 0, 0)");
  const auto j = nlohmann::json::parse(io::run_summary_json(rec, "swc simulate", {}));
  EXPECT_EQ(j["accumulation"]["time"].get<double>(), 4.705943484);
  EXPECT_EQ(j["accumulation"]["state"][1].get<double>(), -0.2);
}

TEST(CompassRun, SummaryRecordsTerminationCountsAndOptions) {
  const CompassSystem sys(fig5(ResetKind::Impact));
  const auto r = fake_run(sys);
  IntegratorOptions opt;
  opt.t_end = 5.0;
  opt.backend = Backend::Cvodes;
  const std::string command = "swc simulate --model fig5.json";
  const std::string text =
      io::run_summary_json(record(sys, r, opt), command, {{"trajectory", "out.csv"}});
  const auto j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{
                "swc_version", "command",    "termination", "physical", "message", "t0",
                "t_final",     "x_final",    "z_final",     "x0",       "z0",      "accumulation",
                "counts",      "model",      "controller",  "reset",    "qbar",    "kp",
                "kd",          "integrator", "outputs"}));
  EXPECT_EQ(j["termination"], "fell");
  EXPECT_EQ(j["physical"], true);
  EXPECT_EQ(j["message"], r.message);
  EXPECT_EQ(j["t_final"].get<double>(), 0.9);
  EXPECT_EQ(j["x_final"][0].get<double>(), r.x_final[0]);
  EXPECT_EQ(j["x0"][2].get<double>(), kX0[2]);
  EXPECT_EQ(j["z0"][2].get<double>(), compass::to_canonical(sys.model(), kX0)[2]);
  EXPECT_TRUE(j["accumulation"]["time"].is_null());  // not stopped_at_L+
  EXPECT_EQ(j["counts"]["steps"], 123);
  EXPECT_EQ(j["counts"]["events"], 2);
  EXPECT_EQ(j["counts"]["resets"], 1);
  EXPECT_EQ(j["counts"]["samples"], 3);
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
  EXPECT_EQ(j["command"], command);
  EXPECT_EQ(text.back(), '\n');
}

TEST(CompassRun, NonFiniteNumbersAreNull) {
  const CompassSystem sys(fig5(ResetKind::Impact));
  HybridRunResult<4> r;
  r.termination = Termination::NonFiniteState;
  r.x_final = {NAN, 0.0, 0.0, 0.0};
  const auto j = nlohmann::json::parse(io::run_summary_json(record(sys, r), "", {}));
  EXPECT_EQ(j["physical"], false);
  EXPECT_EQ(j["termination"], "non_finite_state");
  EXPECT_TRUE(j["x_final"][0].is_null());
}

TEST(CompassRun, LoopAndStartAreChecked) {
  const CompassParams P = fig5(ResetKind::Impact).model;
  LoopRequest loop;
  loop.controller = "swc-exact";
  loop.reset = LoopReset::Ideal;
  loop.qbar = 0.25;
  const CompassSystemConfig c = compass_loop(P, loop);
  EXPECT_EQ(c.controller, ControllerKind::SwcExact);
  EXPECT_EQ(c.reset, ResetKind::Ideal);
  EXPECT_EQ(c.qbar, 0.25);
  loop.qbar = 1.6;
  EXPECT_INVALID(compass_loop(P, loop), "qbar = 1.6", "0 < qbar < pi/2");
  loop.controller = "none";  // qbar is recorded even so
  EXPECT_INVALID(compass_loop(P, loop), "qbar = 1.6");
  loop.qbar = 0.2;
  loop.kd = NAN;
  EXPECT_INVALID(compass_loop(P, loop), "kd");

  // The canonical chart: converted to velocity form, named as such when refused.
  const CompassSystem sys(fig5(ResetKind::Impact));
  const State4<double> z = compass::to_canonical(P, kX0);
  const State4<double> x =
      compass_start(sys, {{z[0], z[1], z[2], z[3]}, StateChart::Canonical, "--z0"});
  EXPECT_EQ(x, compass::to_velocity(P, z));
  EXPECT_INVALID(compass_start(sys, {{0.3, -0.3, 1.0, -1.0}, StateChart::Canonical, "--z0"}),
                 "--z0 (as q1,q2,qd1,qd2)");
  EXPECT_INVALID(compass_start(sys, {{0.3, -0.3, 1.0, -1.0}, StateChart::State, "--x0"}), "--x0");
  EXPECT_INVALID(compass_start(sys, {{0.1, -0.1, 1.0}, StateChart::State, "--x0"}), "--x0",
                 "3 values");
}

TEST(CompassRun, KindRunsAreTheIntegratorsRuns) {
  const Kind& compass = *find_kind("compass");
  const io::ModelSpec spec = model_spec(fig5(ResetKind::Impact).model);
  RunRequest req;
  req.loop.controller = "swc-pd";
  req.loop.qbar = 0.2;
  req.start = {{0.2, -0.2, 1.2, -0.2}, StateChart::Canonical, "--z0"};
  req.options.t_end = 2.0;
  req.options.record_trajectory = true;
  req.options.record_events = true;
  const io::RunRecord rec = compass.simulate(spec, req);
  EXPECT_NO_THROW(io::check_record(rec));

  const CompassSystem sys(compass_loop(spec.compass("test"), req.loop));
  const State4<double> x0 = compass::to_velocity(sys.model(), State4<double>{0.2, -0.2, 1.2, -0.2});
  const HybridRunResult<4> r = swc::integrate(sys, 0.0, x0, req.options);
  ASSERT_GT(r.events.size(), 1u);
  EXPECT_EQ(rec.view.x_final, std::vector<double>(r.x_final.begin(), r.x_final.end()));  // bitwise
  EXPECT_EQ(rec.view.events.size(), r.events.size());
  EXPECT_EQ(rec.trajectory_leading_values.size(), 4 * r.t.size());

  // The batch tools: the same run on a block, the kind's table, the manifold y = ydot = 0.
  const BatchTools& b = *compass.batch;
  BatchOptions bo;
  bo.integrator = req.options;
  bo.integrator.record_trajectory = false;
  const std::vector<std::vector<double>> starts = {{x0[0], x0[1], x0[2], x0[3]},
                                                   {0.1, -0.1, 1.1, -1.1}};
  const std::vector<RunRowX> rows = b.run(spec, req.loop, starts, bo);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].x_final, rec.view.x_final);  // bitwise
  EXPECT_EQ(rows[0].events, static_cast<long>(r.events.size()));
  const BatchTable table = b.table(spec);
  std::vector<io::CsvCell> cells;
  table.cells(rows[0], cells);
  EXPECT_EQ(cells.size(), table.columns.size());
  EXPECT_EQ(table.columns.back(), "Hc");
  ASSERT_TRUE(b.grid.has_value());
  std::vector<double> on{0.15, 7.0, 1.3, 7.0};
  b.grid->to_manifold(on);
  EXPECT_EQ(on, (std::vector<double>{0.15, -0.15, 1.3, -1.3}));
  EXPECT_INVALID(b.check_state(spec, req.loop, {0.3, -0.3, 1.0, -1.0}, "--grid state 0"),
                 "--grid state 0 (q1,q2,qd1,qd2)");
}

}  // namespace
}  // namespace swc::registry
