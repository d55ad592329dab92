// Model files of kind "tree" (io/tree_model_file.h, models/tree_robot.h): the shipped files read,
// the model kind through io/model_file.h, --set, the JSON round trip, and every bad input named.
#include "swc/io/tree_model_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/expect_invalid.h"
#include "io/temp_dir.h"
#include "swc/core/error.h"
#include "swc/io/model_file.h"
#include "swc/multibody/crba.h"
#include "swc/registry/load_model.h"

namespace swc::io {
namespace {

using nlohmann::json;
using registry::load_model_spec;
using registry::parse_model_spec;
using registry::read_model_spec;
using swc::testing::TempDir;
using swc::testing::write_all;

const std::string kSkipper = SWC_SOURCE_DIR "/data/models/skipper_tree.json";
const std::string kCompass = SWC_SOURCE_DIR "/data/models/compass_tree.json";

json file_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

/// Parses and validates a modified compass tree.
void load(const json& j) {
  parse_tree_model(j.dump(), "t.json").validate();
}

TEST(TreeModelFile, SkipperTreeIsAKindAndItsNamesAreRead) {
  const ModelSpec m = load_model_spec(kSkipper, {});
  ASSERT_EQ(m.kind(), ModelKind::Tree);
  EXPECT_STREQ(to_string(m.kind()), "tree");
  const TreeRobotSpec& s = m.tree("test");
  ASSERT_EQ(s.dof(), 5);
  EXPECT_EQ(s.joint_names(), (std::vector<std::string>{"stance_ankle", "stance_leg", "torso_hip",
                                                       "swing_hip", "swing_leg"}));
  EXPECT_EQ(s.bodies[3].parent, 1);
  EXPECT_EQ(s.bodies[1].joint, multibody::JointType::Prismatic);
  EXPECT_EQ(s.springs.size(), 2u);
  EXPECT_EQ(s.impact_locked, (std::vector<int>{1, 4}));
  EXPECT_EQ(s.actuated, (std::vector<int>{1, 4, 2, 3}));
  ASSERT_TRUE(s.relabel.has_value());
  EXPECT_EQ((*s.relabel)[2], (std::vector<double>{0, 0, 1, -1, 0}));
  EXPECT_EQ(s.fall_points.size(), 2u);
  EXPECT_EQ(s.fall_points[1].name, "torso_fall");
  EXPECT_DOUBLE_EQ(s.fall_points[1].point.y, 0.2);
  EXPECT_THROW((void)m.compass("swc region"), InvalidArgument);
  EXPECT_INVALID(load_model_spec(SWC_SOURCE_DIR "/data/models/skipper.json", {}).tree("who"),
                 "who needs a tree model (kind tree)", "is kind five_link");
}

TEST(TreeModelFile, RoundTripGivesTheSameTree) {
  const TreeRobotSpec s = read_tree_model(kSkipper);
  const std::string line = to_json(s);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const ModelSpec back = parse_model_spec(line, "line");
  ASSERT_EQ(back.kind(), ModelKind::Tree);
  EXPECT_EQ(to_json(back), line);
  const auto a = tree_model<5>(s), b = tree_model<5>(back.tree("t"));
  const multibody::Vector<double, 5> q{0.1, 0.42, -0.3, 0.2, 0.37};
  EXPECT_EQ(multibody::mass_matrix(a, q), multibody::mass_matrix(b, q));
  EXPECT_NO_THROW(back.validate());
}

TEST(TreeModelFile, SetTakesGravitySlopeAndFrictionOnly) {
  const ModelSpec m = load_model_spec(kSkipper, {"g=5", "slope=0.1", "mu=0.4"});
  EXPECT_EQ(m.tree("t").g, 5.0);
  EXPECT_EQ(m.tree("t").slope, 0.1);
  EXPECT_EQ(m.tree("t").mu, 0.4);
  EXPECT_EQ(read_model_spec(kSkipper).tree("t").g, 9.81);  // the file's own copy is untouched
  EXPECT_INVALID(load_model_spec(kSkipper, {"m_t=4"}), "unknown key 'm_t' for kind tree",
                 "g, slope, mu");
  EXPECT_INVALID(load_model_spec(kSkipper, {"slope=1"}), "slope = 1 is invalid", "|slope| < pi/4");
}

// The tree's reader (kinds/tree.cc) gives the key list and the messages the binary before it
// did, byte for byte.
TEST(TreeModelFile, TheReadersMessagesAreUnchanged) {
  const std::string file = SWC_SOURCE_DIR "/data/models/compass_slope_tree.json";
  const ModelSpec t = load_model_spec(file, {});
  EXPECT_EQ(t.key_list(),
            "g, slope, mu, L, b, m1, m2 (the file's parameters; the rest of a tree is set in its "
            "file)");
  EXPECT_EQ(load_model_spec(kSkipper, {}).key_list(),
            "g, slope, mu (the rest of a tree is set in its file)");
  const auto message = [](const std::function<void()>& f) {
    return swc::testing::invalid_message(f);
  };
  EXPECT_EQ(message([&] { load_model_spec(file, {"m2=-1"}); }),
            "bodies[1] 'swing_leg': mass = -1 is invalid: expected mass >= 0 [kg]");
  EXPECT_EQ(message([&] { load_model_spec(file, {"c=1"}); }),
            "--set: unknown key 'c' for kind tree (expected one of g, slope, mu, L, b, m1, m2 (the "
            "file's parameters; the rest of a tree is set in its file))");
  EXPECT_EQ(message([&] { load_model_spec(kSkipper, {"kind=tree"}); }),
            "--set kind=tree: the kind is set by the model file, not by --set (expected KEY one of "
            "g, slope, mu (the rest of a tree is set in its file))");
  EXPECT_EQ(message([&] { load_model_spec(kSkipper, {"slope=1"}); }),
            "slope = 1 is invalid: expected |slope| < pi/4 [rad]");
  ModelSpec m = load_model_spec(file, {});
  EXPECT_EQ(message([&] { apply_override(m, "m2=x"); }),
            "--set m2=x: m2 = 'x' is invalid: expected a finite number");
  EXPECT_EQ(m.tree("t").bodies[1].mass, 5.0) << "a rejected override leaves the model as it was";
}

TEST(TreeModelFile, CompassTreeReads) {
  const TreeRobotSpec s = read_tree_model(kCompass);
  EXPECT_EQ(s.dof(), 2);
  EXPECT_TRUE(s.springs.empty());
  EXPECT_DOUBLE_EQ(s.bodies[1].origin.y, 0.4);
}

TEST(TreeModelFile, EveryBadInputIsNamed) {
  const json base = file_json(kCompass);
  EXPECT_NO_THROW(load(base));
  auto with = [&](auto change) {
    json j = base;
    change(j);
    return j;
  };
  // Syntax and keys.
  EXPECT_INVALID(parse_tree_model("{\"kind\": \"tree\", ", "t.json"), "t.json", "malformed JSON");
  EXPECT_INVALID(
      parse_tree_model(R"({"kind": "tree", "bodies": [{"name": "a", "name": "b"}]})", "t.json"),
      "key 'name' appears more than once");
  EXPECT_INVALID(load(with([](json& j) { j["gravity"] = 9.81; })), "unknown key 'gravity'",
                 "expected one of kind, description");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][1]["joint"]["axes"] = {0, 0, 1};
                 })),
                 "unknown key 'axes' in bodies[1].joint", "type, axis");
  EXPECT_INVALID(load(with([](json& j) { j.erase("stance_foot"); })),
                 "missing required key 'stance_foot'");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][0].erase("mass"); })),
                 "missing required key 'mass' in bodies[0]");
  // Types.
  // (A string is an expression of the file's parameters: see BadExpressionsAndParametersAreNamed.)
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][0]["mass"] = true; })),
                 "bodies[0].mass must be a number, got true");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][0]["mass"] = "6.2 kg"; })),
                 "bodies[0].mass = \"6.2 kg\" is invalid: unexpected 'k' at character 5",
                 "the file has no parameters");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][0]["com"] = {0, 1};
                 })),
                 "bodies[0].com must be an array of 3 numbers");
  EXPECT_INVALID(load(with([](json& j) { j["planar"] = 1; })), "planar must be true or false");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][0]["joint"]["type"] = "ball"; })),
                 "bodies[0].joint.type = \"ball\" is invalid", "\"revolute\" or \"prismatic\"");
  // Values.
  EXPECT_INVALID(parse_tree_model(
                     [&] {
                       std::string t = base.dump();
                       const auto p = t.find("\"mass\":1.2");
                       return t.replace(p, 10, "\"mass\":1e400");
                     }(),
                     "t.json")
                     .validate(),
                 "t.json", "malformed JSON: number overflow", "1e400");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][1]["mass"] = -1; })),
                 "bodies[1] 'swing_leg': mass = -1 is invalid", "expected mass >= 0");
  EXPECT_INVALID(load(with([](json& j) { j["mu"] = 0; })), "mu = 0 is invalid", "mu > 0");
  EXPECT_INVALID(load(with([](json& j) { j["g"] = -9.81; })), "g = -9.81 is invalid");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][1]["joint"]["axis"] = {0, 0, -2};
                 })),
                 "joint.axis = (0, 0, -2) is invalid", "unit vector");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][1]["joint"]["axis"] = {1, 0, 0};
                 })),
                 "invalid for a planar tree", "(0, 0, +-1)");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][1]["inertia"] = {{0, 1, 0}, {0, 0, 0}, {0, 0, 0}};
                 })),
                 "'swing_leg'", "inertia");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][1]["joint"]["rotation"] = {{1, 0, 0}, {0, 2, 0}, {0, 0, 1}};
                 })),
                 "bodies[1] 'swing_leg': joint.rotation is not a rotation");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][1]["joint"]["rotation"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
                   j["bodies"][1]["joint"]["angle"] = 0.1;
                 })),
                 "both rotation and angle given");
  // Parents: bad index, unknown name, self, cycle, order.
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][1]["parent"] = 5; })),
                 "bodies[1].parent = 5 is invalid", "-1 (the world) .. 1");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][1]["parent"] = "thigh"; })),
                 "bodies[1].parent = 'thigh' is not a body", "stance_leg, swing_leg");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][1]["parent"] = "swing_leg"; })),
                 "parent is the body itself");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][0]["parent"] = "swing_leg"; })),
                 "the parents form a cycle", "'stance_leg' -> 'swing_leg' -> 'stance_leg'");
  EXPECT_INVALID(load(with([](json& j) { std::swap(j["bodies"][0], j["bodies"][1]); })),
                 "parent 'stance_leg' is listed after it", "every parent before its children");
  // Names.
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][1]["name"] = "stance_leg"; })),
                 "bodies[1].name = 'stance_leg' is invalid", "unique body names");
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][1]["joint"]["name"] = "E"; })),
                 "joint.name = 'E' is invalid");
  // Feet.
  EXPECT_INVALID(load(with([](json& j) {
                   j["stance_foot"]["point"] = {0, 0.1, 0};
                 })),
                 "stance_foot", "expected it at the world origin");
  EXPECT_INVALID(load(with([](json& j) {
                   j["swing_foot"] = {{"body", "stance_leg"}};
                 })),
                 "swing_foot", "stays at the stance foot");
  EXPECT_INVALID(load(with([](json& j) { j["swing_foot"]["body"] = "foot"; })),
                 "swing_foot.body = 'foot' is not a body");
  EXPECT_INVALID(load(with([](json& j) { j["fall_points"][0]["name"] = "heel_strike"; })),
                 "fall_points[0].name = 'heel_strike' is invalid");
  // Springs, actuated, locked.
  EXPECT_INVALID(load(with([](json& j) {
                   j["springs"] = json::array({{{"joint", "hip"}, {"stiffness", -1}}});
                 })),
                 "springs[0].stiffness = -1 is invalid", "stiffness >= 0");
  EXPECT_INVALID(load(with([](json& j) {
                   j["springs"] = json::array({{{"joint", "knee"}, {"stiffness", 1}}});
                 })),
                 "springs[0].joint = 'knee' is not a joint", "stance_angle, hip");
  EXPECT_INVALID(load(with([](json& j) {
                   j["springs"] = json::array({{{"joint", "hip"}, {"stiffness", 1}},
                                               {{"joint", "hip"}, {"stiffness", 2}}});
                 })),
                 "springs[1]", "has a spring already");
  EXPECT_INVALID(load(with([](json& j) {
                   j["actuated"] = {"hip", "hip"};
                 })),
                 "actuated: joint 'hip' is listed twice");
  // Relabelling.
  EXPECT_INVALID(load(with([](json& j) {
                   j["impact"]["relabel"] = {{1, 0}};
                 })),
                 "impact.relabel has 1 rows: expected 2 rows");
  EXPECT_INVALID(load(with([](json& j) {
                   j["impact"]["relabel"] = {{1, 1}, {0, 1}};
                 })),
                 "impact.relabel is not an involution");
  EXPECT_INVALID(load(with([](json& j) {
                   j["impact"]["relabel"] = {{1, 0}, {0, 1}};
                 })),
                 "impact.relabel does not exchange the feet");
  EXPECT_INVALID(load(with([](json& j) {
                   j["bodies"][1]["com"] = {0, -0.25, 0};
                 })),
                 "impact.relabel does not map the robot onto itself", "centre of mass");
  // A joint that moves nothing: a massless swing leg.
  EXPECT_INVALID(load(with([](json& j) { j["bodies"][1]["mass"] = 0; })),
                 "the mass matrix is singular", "joint 'hip' moves no mass");
  // Non-planar trees are accepted when declared.
  EXPECT_NO_THROW(load(with([](json& j) {
    j["planar"] = false;
    j["impact"].erase("relabel");
  })));
  // Declared spatial, the compass's lumped stance leg (only Izz given) does not match the swing
  // leg about the in-plane axes: the 3-D check sees it.
  EXPECT_INVALID(load(with([](json& j) { j["planar"] = false; })), "rotational inertia",
                 "entry (0, 0)");
}

/// compass_tree.json with its numbers written as expressions of m1, m2, L, b.
json parametrised_compass() {
  json j = file_json(kCompass);
  j["parameters"] = {{"m1", 5}, {"m2", 1.2}, {"L", 0.4}, {"b", 0.2}};
  j["bodies"][0]["mass"] = "m1 + m2";
  j["bodies"][0]["com"] = json::array({0, "(m1 * L + m2 * (L - b)) / (m1 + m2)", 0});
  j["bodies"][0]["inertia"] = "m1 * m2 * b * b / (m1 + m2)";
  j["bodies"][1]["joint"]["origin"] = json::array({0, "L", 0});
  j["bodies"][1]["mass"] = "m2";
  j["bodies"][1]["com"] = json::array({0, "-b", 0});
  j["swing_foot"]["point"] = json::array({0, "-L", 0});
  j["fall_points"][0]["point"] = json::array({0, "+L", 0});
  return j;
}

TEST(TreeModelFile, NamedParametersInExpressionsGiveTheSameTree) {
  const TreeRobotSpec plain = read_tree_model(kCompass);
  const TreeRobotSpec s = parse_tree_model(parametrised_compass().dump(), "p.json");
  EXPECT_NO_THROW(s.validate());
  ASSERT_EQ(s.parameters.size(), 4u);  // by name
  EXPECT_EQ(s.parameters[0].first, "L");
  EXPECT_EQ(tree_parameter_names(s),
            (std::vector<std::string>{"g", "slope", "mu", "L", "b", "m1", "m2"}));
  EXPECT_EQ(tree_parameter(s, "b"), 0.2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(s.bodies[i].mass, plain.bodies[i].mass, 1e-15) << i;
    EXPECT_NEAR(s.bodies[i].com.y, plain.bodies[i].com.y, 1e-15) << i;
    EXPECT_NEAR(s.bodies[i].inertia(2, 2), plain.bodies[i].inertia(2, 2), 1e-15) << i;
    EXPECT_EQ(s.bodies[i].origin.y, plain.bodies[i].origin.y) << i;
  }
  EXPECT_EQ(s.swing_foot.point.y, -0.4);
  EXPECT_EQ(s.fall_points[0].point.y, 0.4);
  const auto a = tree_model<2>(s), b = tree_model<2>(plain);
  const multibody::Vector<double, 2> q{0.1, 0.42};
  const auto Ma = multibody::mass_matrix(a, q), Mb = multibody::mass_matrix(b, q);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(Ma[r][c], Mb[r][c], 1e-14);
}

TEST(TreeModelFile, SetTakesTheNamedParametersAndReadsTheFileAgain) {
  TempDir dir;
  const std::string path = dir.file("p.json");
  write_all(path, parametrised_compass().dump(1));
  const ModelSpec m = load_model_spec(path, {"slope=0.05", "b=0.25"});
  const TreeRobotSpec& s = m.tree("t");
  EXPECT_EQ(s.slope, 0.05);  // kept when the file is read again for b
  EXPECT_EQ(tree_parameter(s, "b"), 0.25);
  EXPECT_EQ(s.bodies[1].com.y, -0.25);
  EXPECT_NEAR(s.bodies[0].inertia(2, 2), 5 * 1.2 * 0.25 * 0.25 / 6.2, 1e-15);
  EXPECT_EQ(m.key_list().rfind("g, slope, mu, L, b, m1, m2", 0), 0u) << m.key_list();
  // The model line parses back to the same tree, its parameters at their set values.
  const std::string line = to_json(m);
  EXPECT_NE(line.find("\"parameters\":{\"L\":0.4,\"b\":0.25,"), std::string::npos) << line;
  EXPECT_EQ(to_json(parse_model_spec(line, "line")), line);
  const TreeRobotSpec again = with_tree_parameter(s, "b", 0.2);
  EXPECT_EQ(again.bodies[1].com.y, -0.2);
  EXPECT_EQ(again.slope, 0.05);
  EXPECT_INVALID(load_model_spec(path, {"c=1"}), "unknown key 'c' for kind tree",
                 "g, slope, mu, L, b, m1, m2");
  EXPECT_INVALID(load_model_spec(path, {"m2=-1"}), "mass = -1 is invalid");  // validated after
  EXPECT_INVALID(with_tree_parameter(read_tree_model(kCompass), "b", 1.0),
                 "parameter b is not one of the tree's: expected one of g, slope, mu");
}

TEST(TreeModelFile, BadExpressionsAndParametersAreNamed) {
  const json base = parametrised_compass();
  auto bad = [&](auto change) {
    json j = base;
    change(j);
    return j;
  };
  EXPECT_INVALID(load(bad([](json& j) { j["bodies"][0]["mass"] = "m1 +"; })),
                 "bodies[0].mass = \"m1 +\" is invalid: missing a number or name at character 5",
                 "expression of L, b, m1, m2, pi");
  EXPECT_INVALID(load(bad([](json& j) { j["bodies"][0]["mass"] = "m1 * x"; })),
                 "bodies[0].mass = \"m1 * x\" is invalid: 'x' is not a parameter of the file at "
                 "character 6");
  EXPECT_INVALID(load(bad([](json& j) { j["bodies"][0]["com"][1] = "(L - b"; })),
                 "bodies[0].com[1] = \"(L - b\" is invalid: missing ')'");
  EXPECT_INVALID(load(bad([](json& j) { j["bodies"][0]["mass"] = "m1 m2"; })), "unexpected 'm'");
  EXPECT_INVALID(load(bad([](json& j) { j["bodies"][0]["mass"] = "m1 / (b - 0.2)"; })),
                 "bodies[0].mass = \"m1 / (b - 0.2)\" is ", ": expected a finite number");
  EXPECT_INVALID(load(bad([](json& j) { j["bodies"][0]["mass"] = ""; })),
                 "missing a number or name");
  EXPECT_INVALID(load(bad([](json& j) { j["bodies"][0]["mass"] = "1e400"; })),
                 "expected a number, a name or '('");
  EXPECT_INVALID(load(bad([](json& j) { j["parameters"]["2a"] = 1; })),
                 "parameters.2a is an invalid name");
  EXPECT_INVALID(load(bad([](json& j) { j["parameters"]["g"] = 1; })),
                 "parameters.g is an invalid name", "other than g, slope, mu");
  EXPECT_INVALID(load(bad([](json& j) { j["parameters"]["pi"] = 3; })),
                 "parameters.pi is an invalid name");
  EXPECT_INVALID(load(bad([](json& j) { j["parameters"]["L"] = "0.4"; })),
                 "parameters.L must be a number");
  EXPECT_INVALID(load(bad([](json& j) { j["parameters"] = json::array({1}); })),
                 "parameters must be an object");
  EXPECT_INVALID(load(bad([](json& j) { j["slope"] = "0.1 * L"; })), "slope must be a number");
  // pi and unary signs.
  json ok = base;
  ok["bodies"][0]["joint"]["angle"] = "-pi / 2 + pi / 2";
  EXPECT_NO_THROW(load(ok));
  EXPECT_INVALID(parse_tree_model(base.dump(), "p.json", {{"c", 1.0}}),
                 "parameter c is not one of the file's (expected one of L, b, m1, m2)");
}

TEST(TreeModelFile, MissingFileIsNamed) {
  TempDir dir;
  EXPECT_INVALID(read_tree_model(dir.file("none.json")), "none.json", "cannot be read");
  const std::string bad = dir.file("bad.json");
  write_all(bad, R"({"kind": "tree", "bodies": [], "stance_foot": {}, "swing_foot": {}})");
  EXPECT_INVALID(read_tree_model(bad), "bad.json", "bodies is empty");
  EXPECT_INVALID(load_model_spec(bad, {}), "bad.json", "bodies is empty");
}

}  // namespace
}  // namespace swc::io
