// The five-link SWC runs as io::RunRecord (registry/five_link_swc_run.h): the columns of the
// trajectory and events files, the stance foot accumulated over the exchanges (each step
// 2 r0 sin(qbar) on the zero manifold, the CoM's world x continuous through every exchange), the
// tally behind the summary and the report, the wall's columns, rows and summary entries, the
// provenance lines, and a run whose event names no guard refused.
#include "swc/registry/five_link_swc_run.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/temp_dir.h"
#include "swc/io/run_record.h"

namespace swc::registry {
namespace {

using Sys = FiveLinkSwcSystem;
using Wall = FiveLinkSwcWallSystem;

FiveLinkSwcConfig walking_config() {
  FiveLinkSwcConfig c;  // data/models/skipper.json = FiveLinkParams{}
  c.law = FiveLinkControlLaw::SwcExact;
  c.shape.qbar = 0.25;
  c.torso_control = true;
  c.speed_profile = {{0.0, 0.5}};
  return c;
}

/// On the zero manifold at q1 = 0, qd1 = 1 rad/s (as swc simulate --x0 0,0,0.4,0.36,0,1,-1,0,0,0).
Sys::State<double> walking_start(const Sys& sys) {
  return five_link_swc_state(sys, {0, 0, 0.4, 0.36, 0, 1, -1, 0, 0, 0});
}

IntegratorOptions options(double t_end) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.output_dt = 0.01;
  o.record_trajectory = true;
  return o;
}

/// The header row of a written CSV (the first line that is not a comment).
std::string header_of(const std::string& path) {
  std::istringstream in(swc::testing::read_all(path));
  for (std::string line; std::getline(in, line);)
    if (!line.starts_with("#")) return line;
  return "";
}

/// Column `name` of the record's events.
std::vector<double> event_column(const io::RunRecord& r, const std::string& name) {
  const auto it = std::find(r.event_columns.begin(), r.event_columns.end(), name);
  EXPECT_NE(it, r.event_columns.end()) << name;
  const std::size_t j = static_cast<std::size_t>(it - r.event_columns.begin());
  const std::size_t m = r.event_columns.size();
  std::vector<double> v;
  for (std::size_t k = 0; k < r.view.events.size(); ++k) v.push_back(r.event_values[k * m + j]);
  return v;
}

const std::string& guard_of(const io::RunRecord& r, std::size_t k) {
  return r.info.guard_names[static_cast<std::size_t>(r.view.events[k].guard)];
}

TEST(FiveLinkSwcRun, StateFromTheMechanicalOnes) {
  FiveLinkSwcConfig c = walking_config();
  const five_link::State10<double> x10{0.1, -0.1, 0.4, 0.37, 0.2, 0.8, -0.7, 0.01, -0.02, 0.3};
  const auto x = five_link_swc_state(Sys(c), x10);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(x[i], x10[i]) << i;
  const Sys sys(c);
  EXPECT_EQ(x[Sys::kV], five_link::com_velocity(sys.robot(), Sys::q_of(x), Sys::qd_of(x))[0]);
  EXPECT_GT(x[Sys::kV], 0.0);
  EXPECT_EQ(x[Sys::kQ5d], 0.2);  // torso control: the command starts at the torso angle
  for (int i : {Sys::kW5d, Sys::kI, Sys::kS, Sys::kX}) EXPECT_EQ(x[i], 0.0) << i;
  c.torso_control = false;
  c.q5d_fixed = 0.05;
  EXPECT_EQ(five_link_swc_state(Sys(c), x10)[Sys::kQ5d], 0.05);
}

TEST(FiveLinkSwcRun, WalkingRunHasTheTablesColumns) {
  const Sys sys(walking_config());
  const FiveLinkSwcRun run = simulate_five_link_swc(sys, walking_start(sys), options(4.0));
  const io::RunRecord& r = run.record;
  EXPECT_NO_THROW(io::check_record(r));
  ASSERT_EQ(r.view.termination, Termination::ReachedTEnd);
  swc::testing::TempDir dir;
  io::write_run_trajectory_csv(dir.file("t.csv"), r, "cmd");
  io::write_run_events_csv(dir.file("e.csv"), r, "cmd");
  EXPECT_EQ(header_of(dir.file("t.csv")),
            "t,x,xdot,xdot_d,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,v,q5d,w5d,I,rho1,rho2,tau1,tau2,E,"
            "fn,ft,y_max,Hz");
  EXPECT_EQ(header_of(dir.file("e.csv")),
            "t,guard,step_time,step_length,mean_step_speed,v,xdot_d,q5d,rho_hat,push_impulse_n,"
            "push_impulse_t,push_in_friction_cone,impulse_n,impulse_t,impact_in_friction_cone,"
            "trailing_foot_vn,swing_foot_height,E_minus,E_plus,Hz_minus,Hz_plus,x_foot");
  const auto prov = five_link_swc_provenance(sys, options(4.0));
  ASSERT_EQ(prov.size(), 3u);
  EXPECT_TRUE(prov[0].starts_with("controller: swc-exact, qbar 0.25"));
  EXPECT_TRUE(prov[1].starts_with("speed control: torso on"));
  EXPECT_TRUE(prov[2].starts_with("integrator: dop853"));
  EXPECT_EQ(r.provenance, five_link_swc_provenance(sys, r.options));
}

TEST(FiveLinkSwcRun, StanceFootAccumulatesOverTheExchanges) {
  const Sys sys(walking_config());
  const FiveLinkSwcRun run = simulate_five_link_swc(sys, walking_start(sys), options(4.0));
  const io::RunRecord& r = run.record;
  const auto step = event_column(r, "step_length"), foot = event_column(r, "x_foot");
  const auto speed = event_column(r, "mean_step_speed");
  ASSERT_GE(r.view.events.size(), 5u);
  double x_foot = 0.0, sum = 0.0;
  long exchanges = 0;
  for (std::size_t k = 0; k < r.view.events.size(); ++k) {
    const bool exchange = guard_of(r, k).starts_with("exchange");
    ASSERT_TRUE(exchange) << guard_of(r, k);  // a walk without a fall
    ++exchanges;
    // Each step is the swing foot's offset 2 r0 sin(qbar) at the exchange (on the manifold).
    EXPECT_NEAR(step[k], 2 * 0.4 * std::sin(0.25), 1e-8) << k;
    x_foot += step[k];
    EXPECT_EQ(foot[k], x_foot) << k;
  }
  EXPECT_EQ(run.tally.exchanges, exchanges);
  for (std::size_t k = r.view.events.size() - 5; k < r.view.events.size(); ++k) sum += speed[k];
  EXPECT_EQ(run.tally.last_speed, sum / 5);
  EXPECT_EQ(run.tally.push_outside, 0);  // no push law

  // The trajectory's x is the stance foot plus the CoM's offset: the CoM's world position does
  // not jump where an exchange moves the stance foot (both samples at the event's time).
  const std::size_t l = r.trajectory_leading_columns.size();
  int checked = 0;
  for (const auto& e : r.view.events)
    for (std::size_t i = 0; i + 1 < r.view.t.size(); ++i)
      if (r.view.t[i] == e.t && r.view.t[i + 1] == e.t) {
        EXPECT_NEAR(r.trajectory_leading_values[i * l], r.trajectory_leading_values[(i + 1) * l],
                    1e-9)
            << "x at the exchange at t = " << e.t;
        ++checked;
      }
  EXPECT_EQ(checked, exchanges);
  const double x_last = r.trajectory_leading_values[(r.view.t.size() - 1) * l];
  EXPECT_GT(x_last, 1.0);
  EXPECT_LT(std::abs(x_last - foot.back()), 0.4);

  const auto j = nlohmann::json::parse(io::run_summary_json(r, "cmd", {}));
  EXPECT_EQ(j["kind"], "five_link_swc");
  EXPECT_EQ(j["exchanges"], exchanges);
  EXPECT_EQ(j["x_foot_final"], foot.back());
  EXPECT_EQ(j["mean_step_speed_last5"], run.tally.last_speed);
  EXPECT_FALSE(j.contains("wall"));
  EXPECT_FALSE(j.contains("counts"));

  EXPECT_NEAR(run.tally.last_speed, 0.5, 0.02);
  EXPECT_EQ(five_link_swc_report(run, "swc simulate", {"a.csv", "b.csv"}),
            fmt::format("swc simulate: reached_t_end at t=4 after {} exchanges ({} steps); mean "
                        "step speed {:.4g} m/s; wrote a.csv, b.csv",
                        exchanges, r.view.steps, run.tally.last_speed));
}

TEST(FiveLinkSwcRun, WallRunHasItsColumnsRowsAndSummary) {
  FiveLinkSwcConfig c = walking_config();
  c.model.mu = 1.0;  // at 0.7 the exchange next to this wall slips (tests/cli/scenario_test.sh)
  FiveLinkSwcWallConfig w;
  w.wall.x = 1.09;
  w.t_remove = 8.0;
  const Wall sys(c, w);
  const FiveLinkSwcRun run =
      simulate_five_link_swc_wall(sys, sys.extend(walking_start(sys.base())), options(10.0));
  const io::RunRecord& r = run.record;
  EXPECT_NO_THROW(io::check_record(r));
  ASSERT_EQ(r.view.termination, Termination::ReachedTEnd) << r.view.message;
  const std::vector<std::string> tail(r.trajectory_columns.end() - 3, r.trajectory_columns.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"stance_x", "wall_force", "wall"}));
  const std::size_t m = r.trajectory_columns.size();
  for (std::size_t i = 0; i < r.view.t.size(); ++i) {
    const double wall = r.trajectory_values[i * m + m - 1],
                 force = r.trajectory_values[i * m + m - 2];
    EXPECT_GE(force, 0.0);
    if (r.view.t[i] < 8.0) {
      EXPECT_EQ(wall, 1.0) << r.view.t[i];
    }
    if (r.view.t[i] > 8.0) {
      EXPECT_EQ(wall, 0.0) << r.view.t[i];
      EXPECT_EQ(force, 0.0) << r.view.t[i];
    }
  }
  const auto step = event_column(r, "step_length"), foot = event_column(r, "x_foot");
  int contacts = 0, removals = 0;
  for (std::size_t k = 0; k < r.view.events.size(); ++k) {
    EXPECT_EQ(foot[k], r.view.events[k].x_plus[Wall::kXFoot]) << k;
    if (guard_of(r, k) == "wall_contact" || guard_of(r, k) == "wall_removed") {
      EXPECT_TRUE(std::isnan(step[k])) << k;
      if (guard_of(r, k) == "wall_contact") {
        if (contacts++ == 0) {
          EXPECT_EQ(run.wall_impact_t, r.view.events[k].t);
        }
      } else {
        ++removals;
        EXPECT_EQ(run.wall_remove_t, r.view.events[k].t);
      }
    }
  }
  EXPECT_GE(contacts, 1);
  EXPECT_EQ(removals, 1);
  EXPECT_NEAR(run.wall_remove_t, 8.0, 1e-9);
  EXPECT_GT(run.wall_impact_t, 1.0);
  EXPECT_LT(run.wall_impact_t, 6.0);

  const auto j = nlohmann::json::parse(io::run_summary_json(r, "cmd", {}));
  EXPECT_EQ(j["wall_contacts"], contacts);
  EXPECT_EQ(j["wall_x"], 1.09);
  EXPECT_EQ(j["t_remove"], 8.0);
  EXPECT_EQ(j["mu"], 1.0);
  EXPECT_EQ(j["x_foot_final"], r.view.x_final[Wall::kXFoot]);
  EXPECT_EQ(j["wall"], nlohmann::json::parse(
                           R"({"x": 1.09, "t_remove": 8.0, "stiffness": )" +
                           nlohmann::json(w.wall.stiffness).dump() + R"(, "damping": )" +
                           nlohmann::json(w.wall.damping).dump() + R"(, "hold_force": 0.1})"));
  const auto prov = five_link_swc_wall_provenance(sys, r.options);
  ASSERT_EQ(prov.size(), 4u);
  EXPECT_TRUE(prov[3].starts_with("wall: x 1.09 m, removed at t 8 s")) << prov[3];
  const std::string line = five_link_swc_report(run, "swc scenario fig9", {});
  EXPECT_NE(line.find("; wall met at t="), std::string::npos) << line;
  EXPECT_NE(line.find(", removed at t=8;"), std::string::npos) << line;

  // Without a wall and without a removal the summary says null.
  const Wall none(c, FiveLinkSwcWallConfig{});
  const FiveLinkSwcRun free =
      simulate_five_link_swc_wall(none, none.extend(walking_start(none.base())), options(1.0));
  const auto jn = nlohmann::json::parse(io::run_summary_json(free.record, "cmd", {}));
  EXPECT_TRUE(jn["wall_x"].is_null());
  EXPECT_TRUE(jn["wall_impact_t"].is_null());
  EXPECT_TRUE(jn["wall"]["t_remove"].is_null());
  EXPECT_EQ(five_link_swc_wall_provenance(none, free.record.options).back(), "wall: none");
}

TEST(FiveLinkSwcRun, AnEventOfNoGuardIsRefused) {
  const Sys sys(walking_config());
  HybridRunResult<16> r;
  const auto x = walking_start(sys);
  r.events.push_back({0.1, Sys::kMaxGuards, x, x});
  EXPECT_THROW(five_link_swc_run(sys, r, x, options(1.0)), std::logic_error);
  r.events.back().guard = -1;
  EXPECT_THROW(five_link_swc_run(sys, r, x, options(1.0)), std::logic_error);
  r.t = {0.0};  // a sample without its state
  r.events.clear();
  EXPECT_THROW(five_link_swc_run(sys, r, x, options(1.0)), std::logic_error);
}

}  // namespace
}  // namespace swc::registry
