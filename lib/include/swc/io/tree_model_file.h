// swc/io/tree_model_file.h — model files of kind "tree": a walking robot described as a kinematic
// tree of rigid bodies (models/tree_robot.h), read into a TreeRobotSpec and built into
// multibody::Model trees. The schema, every key and an example: docs/bring-your-own-model.md.
//
// Top-level keys (case-sensitive; * required):
//   "kind": "tree"*            "description": text         "planar": true (default) | false
//   "g": 9.81 [m/s^2] > 0      "slope": 0 [rad], |s| < pi/4    "mu": 0.7 > 0
//   "bodies"*: [ {"name"*, "parent"* (a body name, "world", or an index, -1 = world),
//                 "joint"*: {"type"*: "revolute" | "prismatic", "axis"*: [x, y, z] (unit),
//                            "name" (default: the body's name), "origin": [x, y, z] [m],
//                            "rotation": [[r00, r01, r02], [r10, ...], [...]] (R: columns are the
//                            joint frame's axes in the parent frame) or "angle" [rad] about z},
//                 "mass"* [kg], "com": [x, y, z] [m],
//                 "inertia" [kg m^2]: Izz | [Ixx, Iyy, Izz] | 3 x 3 rows, about the CoM} ]
//   "stance_foot"*, "swing_foot"*: {"body"*: name, "point": [x, y, z] [m]}
//   "fall_points": [ {"name"*, "body"*, "point"} ]          (at most kMaxTreeFallPoints)
//   "springs": [ {"joint"*: joint name, "stiffness"*, "natural", "damping"} ]
//   "actuated": [joint names]                                (input order)
//   "impact": {"locked": [joint names], "relabel": N rows of N numbers (theta+ = R theta-)}
//   "parameters": {"NAME": number, ...}  named numbers (NAME a C identifier, not g, slope, mu
//                              or pi); wherever the file writes a number below (not g, slope, mu,
//                              which are parameters themselves) it may write an expression of
//                              them as a string: numbers, names, pi, + - * /, parentheses, e.g.
//                              "mass": "m1 + m2", "com": [0, "(m1 * L + m2 * (L - b)) / (m1 + m2)",
//                              0]
// Parents must be listed before their children (the joint coordinates follow the file's order).
//
// parse_tree_model rejects malformed JSON (line and column), duplicate keys at any depth, unknown
// keys (naming the path, e.g. bodies[2].joint.axes, and the expected keys), values of the wrong
// type, unknown body and joint names, and missing required keys; then TreeRobotSpec::validate
// checks the ranges and the mechanics (parent cycles, order, unit axes, masses, inertias, the
// stance foot pinned at the origin, M positive definite, the relabelling). Every message names the
// model file, the key path, the value and what was expected (swc::InvalidArgument).
//
//   const TreeRobotSpec spec = io::read_tree_model("data/models/skipper_tree.json");  // validated
//   const auto model = io::tree_model<5>(spec);         // multibody::Model<double, 5>
//   std::string line = io::to_json(spec);               // one line; parses back to spec
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swc/models/tree_robot.h"
#include "swc/multibody/tree.h"

namespace swc::io {

/// Parses the JSON text of a tree model ("kind": "tree"); `source` names it in messages. Checks
/// keys, types and names, not the ranges (call TreeRobotSpec::validate). `values` replaces the
/// values of named parameters of the file (each name must be one of them).
TreeRobotSpec parse_tree_model(std::string_view text, std::string_view source,
                               const std::vector<std::pair<std::string, double>>& values = {});
/// The names --set and continuation take: g, slope, mu, then the file's named parameters.
std::vector<std::string> tree_parameter_names(const TreeRobotSpec& spec);
/// The current value of parameter `name` (throws swc::InvalidArgument for an unknown name).
double tree_parameter(const TreeRobotSpec& spec, const std::string& name);
/// spec with parameter `name` = value: g, slope and mu set directly; a named parameter by reading
/// the file's text again with the other parameters' current values (g, slope, mu kept). Not
/// validated. Throws swc::InvalidArgument naming an unknown parameter.
TreeRobotSpec with_tree_parameter(const TreeRobotSpec& spec, const std::string& name, double value);
/// Reads, parses and validates the tree model file at `path`.
TreeRobotSpec read_tree_model(const std::string& path);
/// The description as one line of JSON ("kind": "tree" first); numbers round-trip exactly.
std::string to_json(const TreeRobotSpec& spec);

/// The stance-pinned multibody tree of a validated description; N must equal spec.dof().
template <int N>
multibody::Model<double, N> tree_model(const TreeRobotSpec& spec) {
  if (spec.dof() != N)
    throw InvalidArgument("the tree has " + std::to_string(spec.dof()) + " joints: expected " +
                          std::to_string(N));
  return tree_robot::build_model<N>(spec, 0);
}

}  // namespace swc::io
