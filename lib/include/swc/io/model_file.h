// swc/io/model_file.h — model files: a JSON object naming the model's kind and its parameters,
// plus --set overrides.
//
// File format: one JSON object; "kind" (a string) selects the model and the other keys are its
// parameters, all numbers. Without "kind" the model is a compass, so every compass file written
// before kinds existed reads unchanged (docs/models.md).
//
//   "kind": "compass" (default)
//     {"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2, "g": 9.81, "slope": 0}
//     m1, m2 [kg], L, b [m]   required;  g [m/s^2], slope [rad]  optional, default 9.81 and 0.
//     Ranges: CompassParams::validate (models/compass.h).
//   "kind": "rimless_wheel"
//     {"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8, "g": 9.81, "slope": 0.08}
//     m [kg] > 0, l [m] > 0, spokes an integer 3 <= spokes <= 1000   required;
//     g [m/s^2] > 0 (default 9.81), slope [rad] 0 <= slope < pi/2 (default 0)  optional.
//     A point mass m at the hub on massless spokes of length l; neighbouring spokes are
//     2 alpha = 2 pi / spokes apart (models/rimless_wheel.h, with gamma = slope). The mass does
//     not enter the dynamics: the state (phi, omega), the flow omega' = (g/l) sin phi and the
//     heel-strike reset omega+ = cos(2 alpha) omega- are the same for every m > 0. It is read,
//     validated and recorded so that a file describes a physical wheel.
//   "kind": "five_link"
//     {"kind": "five_link", "r0": 0.4, "m_h": 1, "m_t": 3, "c": 0.2, "I_t": 0.04, "m_u": 0.8,
//      "b_u": 0.1, "I_u": 0.004, "m_l": 0.4, "d_l": 0.15, "I_l": 0.002, "k_l": 2000, "c_l": 0,
//      "mu": 0.7, "g": 9.81, "slope": 0}
//     The five-link robot of Fig. 6 (models/five_link.h): every key is one member of
//     FiveLinkParams, all optional, each defaulting to FiveLinkParams{} (the values above).
//     Units kg, m, s, rad (I_* kg m^2, k_l N/m, c_l N s/m). Ranges: FiveLinkParams::validate.
//   "kind": "tree"
//     A walking robot described as a kinematic tree: bodies, joints, feet, springs, actuated
//     joints, impact (io/tree_model_file.h; docs/bring-your-own-model.md). Read by
//     io::parse_tree_model (keys, types, names at every depth), validated by
//     TreeRobotSpec::validate (models/tree_robot.h). --set takes g, slope, mu and the names of
//     the file's "parameters" object (the file is then read again with that value).
// Keys are case-sensitive. Unknown keys (for the file's kind), duplicate keys, non-number values,
// a non-string or unknown kind are rejected.
//
// Overrides: "KEY=VALUE" with KEY one of the parameter names of the file's kind ("kind" itself
// cannot be set) and VALUE a finite number as io/number.h reads it ("0.25", "+2.5e-1", " 0.25";
// not "0.25x", "nan", "inf", "1e400"); for spokes an integer.
//
// Every rejection throws swc::InvalidArgument naming the source (file name or "--set"), the key,
// the value given and what was expected; malformed JSON gives the parser's line and column.
//
//   ModelSpec m = io::load_model_spec("rw.json", {"slope=0.1"});  // read, set, validate
//   if (m.kind() == ModelKind::RimlessWheel) RimlessWheel wheel(m.rimless_wheel("me").params());
//   CompassParams p = io::load_model("data/models/fig5.json", {"b=0.25"});  // compass only
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "swc/models/compass.h"
#include "swc/models/five_link.h"
#include "swc/models/rimless_wheel.h"

namespace swc {
struct TreeRobotSpec;  // models/tree_robot.h (kept out of this header: io/tree_model_file.h)
}

namespace swc::io {

enum class ModelKind { Compass, RimlessWheel, FiveLink, Tree };
/// "compass", "rimless_wheel", "five_link", "tree": the value of the "kind" key.
const char* to_string(ModelKind k);
/// The kind named `name`, or nullopt.
std::optional<ModelKind> parse_model_kind(std::string_view name);

/// The rimless wheel as a model file describes it (see the top of this header).
struct RimlessWheelModel {
  double m = 1.0;      ///< hub mass [kg], > 0; does not enter the dynamics
  double l = 1.0;      ///< spoke length [m], > 0
  int spokes = 8;      ///< number of spokes, 3 <= spokes <= kMaxSpokes; alpha = pi / spokes
  double g = 9.81;     ///< gravity [m/s^2], > 0
  double slope = 0.0;  ///< slope gamma [rad], 0 <= slope < pi/2
  static constexpr int kMinSpokes = 3;
  static constexpr int kMaxSpokes = 1000;
  /// Throws swc::InvalidArgument naming the first parameter out of range.
  void validate() const;
  /// The parameters of the dynamics: l, alpha = pi / spokes, gamma = slope, g.
  RimlessWheelParams params() const;
};

/// A tree model (kind "tree"), shared and immutable (an override copies it).
struct TreeModelRef {
  std::shared_ptr<const TreeRobotSpec> spec;
  /// TreeRobotSpec::validate (throws swc::InvalidArgument).
  void validate() const;
};

/// A model read from a file: its kind and its parameters.
struct ModelSpec {
  std::variant<CompassParams, RimlessWheelModel, FiveLinkParams, TreeModelRef> params;
  std::string source;  ///< where it came from (file name), for messages

  ModelKind kind() const;
  /// The parameter names of this kind, in file order ("m1, m2, L, b, g, slope"); for a tree
  /// g, slope, mu and the file's named parameters.
  std::string key_list() const;
  /// Validates the parameters of its kind (throws swc::InvalidArgument).
  void validate() const;
  /// The compass parameters. Throws swc::InvalidArgument("<who> needs a compass model (kind
  /// compass); <source> is kind rimless_wheel") for another kind.
  const CompassParams& compass(std::string_view who) const;
  /// The rimless wheel; throws like compass() for another kind.
  const RimlessWheelModel& rimless_wheel(std::string_view who) const;
  /// The five-link robot's parameters; throws like compass() for another kind.
  const FiveLinkParams& five_link(std::string_view who) const;
  /// The tree description (include io/tree_model_file.h to use it); throws like compass().
  const TreeRobotSpec& tree(std::string_view who) const;
};

/// Parses the JSON text of a model of any kind; `source` names it in error messages. Does not
/// validate the ranges (see load_model_spec).
ModelSpec parse_model_spec(std::string_view text, std::string_view source);
/// Reads and parses the model file at `path` (no range validation).
ModelSpec read_model_spec(const std::string& path);
/// Applies one "KEY=VALUE" override, KEY a parameter of m's kind.
void apply_override(ModelSpec& m, std::string_view assignment);
/// read_model_spec(path), then every override in order, then ModelSpec::validate().
ModelSpec load_model_spec(const std::string& path, const std::vector<std::string>& overrides);

/// The compass-only forms of the four above: a file of another kind is rejected, naming it.
CompassParams parse_model_json(std::string_view text, std::string_view source);
CompassParams read_model_file(const std::string& path);
void apply_override(CompassParams& p, std::string_view assignment);
CompassParams load_model(const std::string& path, const std::vector<std::string>& overrides);

/// The model as a one-line JSON object, numbers round-trip exact; parsing it gives the model
/// back. The compass form has the six keys and no "kind" (the default); the rimless wheel's
/// starts with "kind": "rimless_wheel", the five-link robot's with "kind": "five_link" followed
/// by all 16 parameters in FiveLinkParams::kNames order; the tree's is io/tree_model_file.h's.
std::string to_json(const CompassParams& p);
std::string to_json(const RimlessWheelModel& w);
std::string to_json(const FiveLinkParams& p);
std::string to_json(const TreeModelRef& t);
std::string to_json(const ModelSpec& m);

}  // namespace swc::io
