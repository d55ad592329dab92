// The model registry (registry/registry.h): every kind of io/model_file.h registered once, each
// registration consistent (a route for every command it lists, orbit tools wherever the generic
// route serves an orbit command, refusals naming options of the commands they apply to), the
// messages that name the kind, the command and what is expected, and the generic orbit tools
// giving the same bits as the kind's own factory they wrap.
#include "swc/registry/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/expect_invalid.h"
#include "swc/io/model_file.h"
#include "swc/registry/five_link_ops.h"
#include "swc/registry/load_model.h"
#include "swc/registry/tree_ops.h"

namespace swc::registry {
namespace {

const std::string kModels = SWC_SOURCE_DIR "/data/models/";

io::ModelSpec model(const std::string& file) {
  return load_model_spec(kModels + file, {});
}

/// The passive run from x0 (state coordinates) under o.
RunRequest request(std::vector<double> x0, const IntegratorOptions& o) {
  RunRequest r;
  r.start.values = std::move(x0);
  r.options = o;
  return r;
}

io::ModelSpec rimless_wheel() {
  return parse_model_spec(R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8})", "rw");
}

TEST(Registry, EveryModelKindIsRegisteredOnceInNameOrder) {
  std::vector<std::string> names;
  for (const Kind* k : kinds()) names.push_back(k->name);
  EXPECT_EQ(names, (std::vector<std::string>{"compass", "five_link", "rimless_wheel", "tree"}));
  for (io::ModelKind m : {io::ModelKind::Compass, io::ModelKind::RimlessWheel,
                          io::ModelKind::FiveLink, io::ModelKind::Tree}) {
    const Kind* k = find_kind(io::to_string(m));
    ASSERT_NE(k, nullptr) << io::to_string(m);
    EXPECT_EQ(k->name, io::to_string(m));
    EXPECT_FALSE(k->summary.empty());
  }
  EXPECT_EQ(find_kind("biped"), nullptr);
  EXPECT_EQ(&kind_of(model("skipper.json")), find_kind("five_link"));
  EXPECT_EQ(&kind_of(model("skipper_tree.json")), find_kind("tree"));
  EXPECT_EQ(&kind_of(model("fig5.json")), find_kind("compass"));
  EXPECT_EQ(&kind_of(rimless_wheel()), find_kind("rimless_wheel"));
}

TEST(Registry, RegistrationsAreConsistent) {
  for (const Kind* k : kinds()) {
    SCOPED_TRACE(k->name);
    std::set<std::pair<Command, std::string>> seen;
    for (const CommandEntry& e : k->commands) {
      EXPECT_FALSE(e.controllers.empty());
      for (const std::string& c : e.controllers)
        EXPECT_TRUE(seen.insert({e.command, c}).second)
            << to_string(e.command) << " " << c << " served twice";
      const bool orbit = e.command == Command::FixedPoint || e.command == Command::Floquet ||
                         e.command == Command::Continue;
      if (e.route == Route::Generic && orbit) {
        EXPECT_TRUE(k->orbits.has_value()) << "the generic route needs the orbit tools";
      }
      if (e.route == Route::Generic && e.command == Command::Simulate) {
        EXPECT_TRUE(static_cast<bool>(k->simulate)) << "the generic simulate needs the hook";
      }
      if (e.route == Route::Generic && e.command == Command::Batch) {
        ASSERT_TRUE(k->batch.has_value()) << "the generic batch needs the batch tools";
        EXPECT_TRUE(k->batch->check_state && k->batch->run && k->batch->width &&
                    k->batch->provenance);
        if (k->batch->grid && !k->batch->grid->manifold_sets.empty()) {
          EXPECT_TRUE(static_cast<bool>(k->batch->grid->to_manifold));
          EXPECT_FALSE(k->batch->grid->manifold_rule.empty());
        }
      }
    }
    for (const Refusal& r : k->refusals) {
      EXPECT_FALSE(r.options.empty());
      EXPECT_FALSE(r.why.empty());
      for (const std::string& o : r.options) EXPECT_EQ(o.rfind("--", 0), 0u) << o;
      for (Command c : r.commands) EXPECT_TRUE(k->supports(c)) << to_string(c);
    }
    if (k->orbits) {
      EXPECT_TRUE(k->orbits->make && k->orbits->auto_hold && k->orbits->description &&
                  k->orbits->parameter_names && k->orbits->with_parameter);
      for (const OrbitVariantOption& v : k->orbits->variants) EXPECT_FALSE(v.values.empty());
    }
  }
}

TEST(Registry, DefaultControllersPerKindAndCommand) {
  // One default: the passive robot, wherever a command offers it (swc simulate and swc batch
  // --help print "=none" for every kind); swc region takes only the closed loop (swc-pd first)
  // and the five-link convergence only SWC (swc-exact first).
  for (const Kind* k : kinds())
    for (Command c : {Command::Simulate, Command::Batch, Command::FixedPoint, Command::Floquet,
                      Command::Continue, Command::Region, Command::Convergence}) {
      const std::vector<std::string> offered = k->controllers(c);
      if (std::find(offered.begin(), offered.end(), "none") != offered.end()) {
        EXPECT_EQ(k->default_controller(c), "none") << k->name << " " << to_string(c);
      }
    }
  const Kind& compass = *find_kind("compass");
  EXPECT_EQ(compass.default_controller(Command::Simulate), "none");
  EXPECT_EQ(compass.default_controller(Command::Batch), "none");
  EXPECT_EQ(compass.default_controller(Command::FixedPoint), "none");
  EXPECT_EQ(compass.default_controller(Command::Region), "swc-pd");
  EXPECT_EQ(find_kind("five_link")->default_controller(Command::Convergence), "swc-exact");
  for (Command c : {Command::Simulate, Command::Batch})
    for (const char* controller : {"swc-pd", "swc-exact", "none"})
      EXPECT_EQ(compass.entry(c, controller)->route, Route::Generic) << controller;
  const Kind& five = *find_kind("five_link");
  EXPECT_EQ(five.default_controller(Command::Simulate), "none");
  EXPECT_EQ(five.entry(Command::Simulate, "swc-exact")->route, Route::FiveLinkSwc);
  EXPECT_EQ(five.entry(Command::FixedPoint, "none")->route, Route::Generic);
  EXPECT_EQ(five.entry(Command::Batch, "swc-pd"), nullptr);
  EXPECT_EQ(find_kind("tree")->controllers(Command::Simulate), std::vector<std::string>{"none"});
  EXPECT_FALSE(find_kind("tree")->supports(Command::Convergence));
}

TEST(Registry, RefusalsNameTheKindTheCommandAndWhatIsExpected) {
  const Kind& tree = *find_kind("tree");
  EXPECT_INVALID(require_entry(tree, Command::Convergence, "swc-exact"),
                 "swc convergence does not take kind tree: expected a model of kind five_link");
  EXPECT_INVALID(require_entry(tree, Command::Simulate, "swc-pd"),
                 "--controller swc-pd is not supported for kind tree in swc simulate: expected "
                 "none (the robot runs passive");
  EXPECT_INVALID(require_entry(*find_kind("rimless_wheel"), Command::Batch, "none"),
                 "swc batch does not take kind rimless_wheel: expected a model of kind compass, "
                 "five_link or tree");
  EXPECT_EQ(&require_entry(tree, Command::Floquet, "none"), tree.entry(Command::Floquet, "none"));

  const io::ModelSpec spec = model("skipper_tree.json");
  const auto given = [](std::string flag) {
    return [flag](const std::string& f) { return f == flag; };
  };
  // {states} is the model's state names.
  EXPECT_INVALID(refuse_options(tree, spec, Command::Batch, "none", given("--grid")),
                 "--grid is not supported for kind tree: give the initial states as --x0-csv FILE "
                 "with columns stance_ankle,stance_leg,",
                 "swing_leg_dot");
  EXPECT_NO_THROW(refuse_options(tree, spec, Command::Simulate, "none", given("--grid")));
  // A refusal for the passive robot does not apply under SWC, and the reverse.
  const Kind& five = *find_kind("five_link");
  const io::ModelSpec skipper = model("skipper.json");
  EXPECT_INVALID(refuse_options(five, skipper, Command::FixedPoint, "none", given("--qbar")),
                 "--qbar is not supported for kind five_link: the five-link orbits here are the "
                 "passive robot's");
  EXPECT_NO_THROW(refuse_options(five, skipper, Command::FixedPoint, "swc-pd", given("--qbar")));
  EXPECT_INVALID(refuse_options(five, skipper, Command::Floquet, "swc-pd", given("--legs")),
                 "--legs is not supported for kind five_link: they are the passive robot's");
  EXPECT_NO_THROW(refuse_options(five, skipper, Command::Floquet, "none", given("--legs")));
}

TEST(Registry, OrbitToolsThroughTheRegistryAreTheKindsOwn) {
  const Kind& five = *find_kind("five_link");
  const io::ModelSpec skipper = model("skipper.json");
  std::map<std::string, std::string> used;
  const OrbitOps ops = make_orbit_ops(five, skipper, {{"legs", "locked"}}, &used);
  EXPECT_EQ(used.at("legs"), "locked");
  EXPECT_EQ(ops.state_names, five_link_state_names(true));
  EXPECT_EQ(five.orbits->description(used), "five-link robot, legs locked");
  const OrbitOps by_default = make_orbit_ops(five, skipper, {}, &used);
  EXPECT_EQ(used.at("legs"), "springy");
  EXPECT_EQ(by_default.state_names, five_link_state_names(false));
  EXPECT_INVALID(make_orbit_ops(five, skipper, {{"legs", "bent"}}),
                 "--legs = bent: expected springy or locked");
  EXPECT_INVALID(
      make_orbit_ops(*find_kind("tree"), model("skipper_tree.json"), {{"legs", "locked"}}),
      "--legs is not supported for kind tree");
  EXPECT_INVALID(make_orbit_ops(*find_kind("compass"), model("fig5.json"), {}),
                 "kind compass has no orbit tools");

  // The same bits as the kind's own factory: one return-map step from the same state.
  const OrbitOps own = five_link_orbit_ops(skipper.five_link("test"), false);
  const std::vector<double> x = {-0.2, 0.3, 0.4, 0.4, 0.0, 1.1, 0.37, 0.0, 0.0, 0.0};
  const auto a = by_default.pre_of_post(x, {});
  const auto b = own.pre_of_post(x, {});
  ASSERT_TRUE(a.ok) << a.status << ": " << a.message;
  ASSERT_TRUE(b.ok);
  EXPECT_EQ(a.x, b.x);  // bitwise
}

TEST(Registry, ParametersAreSetThroughTheKind) {
  const Kind& five = *find_kind("five_link");
  const io::ModelSpec skipper = model("skipper.json");
  const auto names = five.orbits->parameter_names(skipper);
  EXPECT_NE(std::find(names.begin(), names.end(), "k_l"), names.end());
  const io::ModelSpec stiffer = five.orbits->with_parameter(skipper, "k_l", 2500.0);
  EXPECT_EQ(stiffer.five_link("test").k_l, 2500.0);
  EXPECT_EQ(skipper.five_link("test").k_l, FiveLinkParams{}.k_l);
  EXPECT_INVALID(five.orbits->with_parameter(skipper, "k_l", -1.0), "k_l");
  EXPECT_INVALID(five.orbits->with_parameter(skipper, "spring", 1.0),
                 "param = spring is invalid for kind five_link: expected one of r0, m_h");

  const Kind& tree = *find_kind("tree");
  const io::ModelSpec compass_tree = model("compass_slope_tree.json");
  const auto tn = tree.orbits->parameter_names(compass_tree);
  for (const char* n : {"g", "slope", "mu", "m1", "L"})
    EXPECT_NE(std::find(tn.begin(), tn.end(), n), tn.end()) << n;
  const io::ModelSpec steeper = tree.orbits->with_parameter(compass_tree, "slope", 0.05);
  EXPECT_EQ(io::to_json(steeper),
            io::to_json(load_model_spec(kModels + "compass_slope_tree.json", {"slope=0.05"})));
  EXPECT_TRUE(tree.orbits->auto_hold(compass_tree, {}).empty());
  EXPECT_EQ(tree.state_names(compass_tree), tree_state_names(compass_tree.tree("test")));
}

TEST(Registry, GenericSimulateRecordsTheKindsColumns) {
  // The rimless wheel through its registration: every heel strike maps omega- to
  // cos(2 alpha) omega- (models/rimless_wheel.h), phi- = slope + alpha to phi+ = slope - alpha.
  const Kind& wheel = *find_kind("rimless_wheel");
  const io::ModelSpec rw = parse_model_spec(
      R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8, "slope": 0.08})", "rw");
  IntegratorOptions o;
  o.t_end = 5.0;
  o.record_trajectory = true;
  o.record_events = true;
  const io::RunRecord rec = wheel.simulate(rw, request({-0.3, 1.2}, o));
  EXPECT_NO_THROW(io::check_record(rec));
  EXPECT_EQ(rec.info.state_names, (std::vector<std::string>{"phi", "omega"}));
  ASSERT_GE(rec.view.events.size(), 3u);
  const double alpha = std::numbers::pi / 8;
  for (const auto& e : rec.view.events) {
    if (rec.info.guard_names[static_cast<std::size_t>(e.guard)] != "heelstrike") continue;
    EXPECT_NEAR(e.x_minus[0], 0.08 + alpha, 1e-9);
    EXPECT_NEAR(e.x_plus[0], 0.08 - alpha, 1e-9);
    EXPECT_NEAR(e.x_plus[1], std::cos(2 * alpha) * e.x_minus[1], 1e-12);
  }
  EXPECT_INVALID(wheel.simulate(rw, request({-0.5, 1.2}, o)), "--x0 phi = -0.5",
                 "slope - pi/spokes <= phi < slope + pi/spokes");

  // The five-link robot's hook columns: E, fn, ft per sample; the impact per event.
  const Kind& five = *find_kind("five_link");
  o.t_end = 1.0;
  const io::RunRecord r5 = five.simulate(
      model("skipper.json"), request({0.12, -0.08, 0.4, 0.38, 0.05, 0.3, 0, 0, 0, 0}, o));
  EXPECT_NO_THROW(io::check_record(r5));
  EXPECT_EQ(r5.trajectory_columns, (std::vector<std::string>{"E", "fn", "ft"}));
  EXPECT_EQ(r5.event_values.size(), r5.view.events.size() * r5.event_columns.size());
  EXPECT_INVALID(five.simulate(model("skipper.json"),
                               request({0.12, -0.08, 0, 0.38, 0.05, 0.3, 0, 0, 0, 0}, o)),
                 "--x0 q3 = 0", "q3 > 0");
  io::RunRecord broken = r5;
  broken.trajectory_values.pop_back();
  EXPECT_THROW(io::check_record(broken), std::logic_error);
}

}  // namespace
}  // namespace swc::registry
