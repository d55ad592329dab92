// swc/io/model_file.h — model files: a JSON object naming the model's kind and its parameters,
// plus --set overrides; ModelSpec, a model read from one.
//
// File format: one JSON object; "kind" (a string) selects the model and the other keys are its
// parameters. Without "kind" the model is a compass (kDefaultModelKind), so every compass file
// written before kinds existed reads unchanged (docs/models.md). Keys are case-sensitive.
//
// Who reads what. This header and lib/src/io/model_file.cc do what every kind shares: malformed
// JSON (the parser's line and column), a value that is not an object, a top-level key given twice,
// a non-string or unknown "kind", the --set syntax ("KEY=VALUE", "kind" not settable, KEY one of
// the kind's parameters, VALUE a finite number as io/number.h reads it: "0.25", "+2.5e-1",
// " 0.25"; not "0.25x", "nan", "inf", "1e400"), and the messages that name the kind and its key
// list. Everything else is the kind's reader (io/model_reader.h), which its registration
// supplies (registry::Kind::reader, lib/src/registry/kinds/<kind>.cc): its keys and their types,
// its defaults, one override, the ranges (validate) and the one-line JSON form (to_json, printed
// in every output's provenance line "# model: {...}").
//
// Layering. io does not know the kinds: the parse functions below take the readers to choose
// from. The registry lists them (registry::model_readers()) and offers the forms every caller
// uses, registry::load_model_spec(path, overrides) and friends (registry/load_model.h). A
// ModelSpec carries its kind's reader, so validate, key_list, apply_override and to_json need no
// list.
//
// The kinds built in (their keys: docs/models.md, and the registration files):
//   "compass" (default)   {"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2, "g": 9.81, "slope": 0}
//       m1, m2, L, b required; g, slope optional. CompassParams (models/compass.h).
//   "rimless_wheel"       {"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8, "g": 9.81,
//                          "slope": 0.08}; m, l, spokes (an integer) required. RimlessWheelModel.
//   "five_link"           {"kind": "five_link", "r0": 0.4, ...}: every FiveLinkParams member
//                          (models/five_link.h) a key, all optional. FiveLinkParams.
//   "tree"                a kinematic tree: bodies, joints, feet, springs, impact, named
//                          parameters (io/tree_model_file.h); --set takes g, slope, mu and the
//                          file's "parameters" (the file is then read again). TreeModelRef.
//
// Every rejection throws swc::InvalidArgument naming the source (file name or "--set"), the key,
// the value given and what was expected.
//
//   io::ModelSpec m = registry::load_model_spec("rw.json", {"slope=0.1"});  // read, set, validate
//   const io::RimlessWheelModel& w = m.as<io::RimlessWheelModel>("swc simulate");  // or throws
//   std::string line = io::to_json(m);  // {"kind":"rimless_wheel","m":1,...,"slope":0.1}
#pragma once

#include <any>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "swc/io/model_reader.h"
#include "swc/models/compass.h"
#include "swc/models/five_link.h"
#include "swc/models/rimless_wheel.h"

namespace swc {
struct TreeRobotSpec;  // models/tree_robot.h (kept out of this header: io/tree_model_file.h)
}

namespace swc::io {

/// The kind of a model file without "kind".
inline constexpr const char* kDefaultModelKind = "compass";

/// The kinds built in; Other is a kind registered beyond them (its name: ModelSpec::kind_name).
enum class ModelKind { Compass, RimlessWheel, FiveLink, Tree, Other };
/// "compass", "rimless_wheel", "five_link", "tree" (the value of the "kind" key), "other".
const char* to_string(ModelKind k);
/// The built-in kind named `name`, or nullopt.
std::optional<ModelKind> parse_model_kind(std::string_view name);

/// The rimless wheel as a model file describes it (its reader: kinds/rimless_wheel.cc).
/// A point mass m at the hub on massless spokes of length l; neighbouring spokes are
/// 2 alpha = 2 pi / spokes apart (models/rimless_wheel.h, with gamma = slope). The mass does not
/// enter the dynamics (the flow omega' = (g/l) sin phi and the heel strike omega+ = cos(2 alpha)
/// omega- are the same for every m > 0); it is read, validated and recorded so that a file
/// describes a physical wheel.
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
  /// "an integer 3 <= spokes <= 1000", the expected value of messages.
  static std::string spokes_range();
};

/// A tree model (kind "tree"), shared and immutable (an override copies it).
struct TreeModelRef {
  std::shared_ptr<const TreeRobotSpec> spec;
  /// TreeRobotSpec::validate (throws swc::InvalidArgument).
  void validate() const;
};

template <>
struct ModelValue<CompassParams> {
  static constexpr const char* kind = "compass";
  static constexpr const char* noun = "compass";
};
template <>
struct ModelValue<RimlessWheelModel> {
  static constexpr const char* kind = "rimless_wheel";
  static constexpr const char* noun = "rimless wheel";
};
template <>
struct ModelValue<FiveLinkParams> {
  static constexpr const char* kind = "five_link";
  static constexpr const char* noun = "five-link";
};
template <>
struct ModelValue<TreeModelRef> {
  static constexpr const char* kind = "tree";
  static constexpr const char* noun = "tree";
};

/// A model read from a file: its kind's reader, its value (of the kind's value type) and where
/// it came from. Copies share the reader and copy the value.
class ModelSpec {
 public:
  std::string source;  ///< where it came from (file name), for messages

  /// No model: kind_name() is empty and every other query throws.
  ModelSpec() = default;
  /// A model of the kind `reader` reads; `value` holds that kind's value type.
  ModelSpec(std::shared_ptr<const ModelReader> reader, std::any value, std::string source);

  /// The kind's name, the file's "kind" ("rimless_wheel").
  const std::string& kind_name() const;
  /// The built-in kind, or ModelKind::Other.
  ModelKind kind() const;
  /// The parameter names of this kind, in file order ("m1, m2, L, b, g, slope"); for a tree
  /// g, slope, mu and the file's named parameters.
  std::string key_list() const;
  /// Validates the parameters of its kind (throws swc::InvalidArgument).
  void validate() const;
  const ModelReader& reader() const;
  const std::any& value() const { return value_; }

  /// The model value of kind ModelValue<T>::kind. Throws swc::InvalidArgument("<who> needs a
  /// <noun> model (kind <kind>); <source> is kind rimless_wheel") for a model of another kind.
  template <class T>
  const T& as(std::string_view who) const {
    if (const T* v = std::any_cast<T>(&value_)) return *v;
    wrong_kind(who, ModelValue<T>::kind, ModelValue<T>::noun);
  }
  /// This model (kind, source) with the value `value`, of the same type (else InternalError).
  template <class T>
  ModelSpec with(T value) const {
    if (value_.type() != typeid(T)) wrong_value_type(typeid(T).name());
    return ModelSpec(reader_, std::any(std::move(value)), source);
  }

  /// as<CompassParams>(who), and so on, for the built-in kinds.
  const CompassParams& compass(std::string_view who) const;
  const RimlessWheelModel& rimless_wheel(std::string_view who) const;
  const FiveLinkParams& five_link(std::string_view who) const;
  /// The tree description (include io/tree_model_file.h to use it).
  const TreeRobotSpec& tree(std::string_view who) const;

 private:
  friend void apply_override(ModelSpec& m, std::string_view assignment);
  [[noreturn]] void wrong_kind(std::string_view who, std::string_view kind,
                               std::string_view noun) const;
  [[noreturn]] void wrong_value_type(const char* type) const;
  std::shared_ptr<const ModelReader> reader_;
  std::any value_;
};

/// The readers a model file's "kind" chooses from (registry::model_readers()).
using ModelReaders = std::vector<std::shared_ptr<const ModelReader>>;

/// Parses the JSON text of a model of one of the kinds `readers` read; `source` names it in
/// error messages. Without "kind" the kind is kDefaultModelKind. Does not validate the ranges.
ModelSpec parse_model_spec(std::string_view text, std::string_view source,
                           const ModelReaders& readers);
/// Reads and parses the model file at `path` (no range validation).
ModelSpec read_model_spec(const std::string& path, const ModelReaders& readers);
/// Applies one "KEY=VALUE" override, KEY a parameter of m's kind. A rejected override leaves m
/// as it was.
void apply_override(ModelSpec& m, std::string_view assignment);
/// read_model_spec(path), then every override in order, then ModelSpec::validate().
ModelSpec load_model_spec(const std::string& path, const std::vector<std::string>& overrides,
                          const ModelReaders& readers);

/// The model as a one-line JSON object (its reader's to_json); numbers round-trip exactly and
/// parsing it gives the model back. The compass form has the six keys and no "kind" (the
/// default); the five-link robot's starts with "kind": "five_link", then all 16 parameters in
/// FiveLinkParams::kNames order; the tree's is io/tree_model_file.h's.
std::string to_json(const ModelSpec& m);
/// The compass's and the five-link robot's forms, for writers that hold the parameters alone
/// (their readers write these).
std::string to_json(const CompassParams& p);
std::string to_json(const FiveLinkParams& p);

}  // namespace swc::io
