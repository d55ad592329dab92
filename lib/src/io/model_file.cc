#include "swc/io/model_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/number.h"
#include "swc/io/tree_model_file.h"

namespace swc::io {
namespace {

using nlohmann::json;

constexpr const char* kCompassKeys = "m1, m2, L, b, g, slope";
constexpr const char* kWheelKeys = "m, l, spokes, g, slope";
constexpr const char* kKinds = "compass, rimless_wheel, five_link, tree";
constexpr const char* kTreeKeys = "g, slope, mu (the rest of a tree is set in its file)";

/// The member of CompassParams called `key`, or nullptr.
double* field(CompassParams& p, std::string_view key) {
  if (key == "m1") return &p.m1;
  if (key == "m2") return &p.m2;
  if (key == "L") return &p.L;
  if (key == "b") return &p.b;
  if (key == "g") return &p.g;
  if (key == "slope") return &p.slope;
  return nullptr;
}

/// The double member of RimlessWheelModel called `key`, or nullptr (spokes is an int: see
/// set_spokes).
double* field(RimlessWheelModel& w, std::string_view key) {
  if (key == "m") return &w.m;
  if (key == "l") return &w.l;
  if (key == "g") return &w.g;
  if (key == "slope") return &w.slope;
  return nullptr;
}

std::string spokes_range() {
  return "an integer " + std::to_string(RimlessWheelModel::kMinSpokes) +
         " <= spokes <= " + std::to_string(RimlessWheelModel::kMaxSpokes);
}

/// w.spokes = v if v is an integer in range; else throws, `where` prefixing the message.
void set_spokes(RimlessWheelModel& w, double v, const std::string& where) {
  if (!(std::isfinite(v) && v == std::floor(v) && v >= RimlessWheelModel::kMinSpokes &&
        v <= RimlessWheelModel::kMaxSpokes))
    throw InvalidArgument(where + "spokes = " + format_double(v) + " is invalid: expected " +
                          spokes_range());
  w.spokes = static_cast<int>(v);
}

/// Sets parameter `key` of m's kind to v; false if the kind has no such parameter.
bool set_parameter(ModelSpec& m, std::string_view key, double v, const std::string& where) {
  if (auto* p = std::get_if<CompassParams>(&m.params)) {
    double* f = field(*p, key);
    if (f == nullptr) return false;
    *f = v;
    return true;
  }
  if (auto* p = std::get_if<FiveLinkParams>(&m.params)) {
    double* f = p->find(key);
    if (f == nullptr) return false;
    *f = v;
    return true;
  }
  if (auto* t = std::get_if<TreeModelRef>(&m.params)) {
    const auto names = tree_parameter_names(*t->spec);
    if (std::find(names.begin(), names.end(), key) == names.end()) return false;
    try {
      t->spec =
          std::make_shared<const TreeRobotSpec>(with_tree_parameter(*t->spec, std::string(key), v));
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(where + std::string(key) + " = " + format_double(v) + ": " + e.what());
    }
    return true;
  }
  auto& w = std::get<RimlessWheelModel>(m.params);
  if (key == "spokes") {
    set_spokes(w, v, where);
    return true;
  }
  double* f = field(w, key);
  if (f == nullptr) return false;
  *f = v;
  return true;
}

/// Whether m's kind has a parameter called `key`.
bool has_parameter(const ModelSpec& m, std::string_view key) {
  if (m.kind() == ModelKind::Compass) {
    CompassParams p;
    return field(p, key) != nullptr;
  }
  if (m.kind() == ModelKind::FiveLink) return FiveLinkParams{}.find(key) != nullptr;
  if (const auto* t = std::get_if<TreeModelRef>(&m.params)) {
    const auto names = tree_parameter_names(*t->spec);
    return std::find(names.begin(), names.end(), key) != names.end();
  }
  RimlessWheelModel w;
  return key == "spokes" || field(w, key) != nullptr;
}

/// "unknown key 'K' [for kind K] (expected one of ...)".
std::string unknown_key(const ModelSpec& m, std::string_view key) {
  const std::string kind_note =
      m.kind() == ModelKind::Compass ? "" : std::string(" for kind ") + to_string(m.kind());
  return "unknown key '" + std::string(key) + "'" + kind_note + " (expected one of " +
         m.key_list() + ")";
}

/// Strips nlohmann's "[json.exception.parse_error.101] " prefix.
std::string parser_message(const json::exception& e) {
  std::string s = e.what();
  if (!s.empty() && s.front() == '[') {
    const auto end = s.find("] ");
    if (end != std::string::npos) s.erase(0, end + 2);
  }
  return s;
}

}  // namespace

const char* to_string(ModelKind k) {
  switch (k) {
    case ModelKind::Compass: return "compass";
    case ModelKind::RimlessWheel: return "rimless_wheel";
    case ModelKind::FiveLink: return "five_link";
    case ModelKind::Tree: return "tree";
  }
  return "unknown";
}

std::optional<ModelKind> parse_model_kind(std::string_view name) {
  if (name == "compass") return ModelKind::Compass;
  if (name == "rimless_wheel") return ModelKind::RimlessWheel;
  if (name == "five_link") return ModelKind::FiveLink;
  if (name == "tree") return ModelKind::Tree;
  return std::nullopt;
}

void RimlessWheelModel::validate() const {
  require_finite("m", m);
  require_finite("l", l);
  require_finite("g", g);
  require_finite("slope", slope);
  require(m > 0.0, "m", m, "m > 0 [kg]");
  require(l > 0.0, "l", l, "l > 0 [m]");
  require(spokes >= kMinSpokes && spokes <= kMaxSpokes, "spokes", spokes, spokes_range());
  require(g > 0.0, "g", g, "g > 0 [m/s^2]");
  require(slope >= 0.0 && slope < std::numbers::pi / 2, "slope", slope, "0 <= slope < pi/2 [rad]");
}

RimlessWheelParams RimlessWheelModel::params() const {
  RimlessWheelParams p;
  p.l = l;
  p.alpha = std::numbers::pi / spokes;
  p.gamma = slope;
  p.g = g;
  return p;
}

ModelKind ModelSpec::kind() const {
  if (std::holds_alternative<CompassParams>(params)) return ModelKind::Compass;
  if (std::holds_alternative<FiveLinkParams>(params)) return ModelKind::FiveLink;
  if (std::holds_alternative<TreeModelRef>(params)) return ModelKind::Tree;
  return ModelKind::RimlessWheel;
}

std::string ModelSpec::key_list() const {
  switch (kind()) {
    case ModelKind::Compass: return kCompassKeys;
    case ModelKind::RimlessWheel: return kWheelKeys;
    case ModelKind::FiveLink: return five_link_parameter_list();
    case ModelKind::Tree: {
      const auto& t = std::get<TreeModelRef>(params);
      if (t.spec->parameters.empty()) return kTreeKeys;
      std::string l = "g, slope, mu";
      for (const auto& p : t.spec->parameters) l += ", " + p.first;
      return l + " (the file's parameters; the rest of a tree is set in its file)";
    }
  }
  return "";
}

void ModelSpec::validate() const {
  std::visit([](const auto& p) { p.validate(); }, params);
}

namespace {
[[noreturn]] void wrong_kind(const ModelSpec& m, std::string_view who, ModelKind wanted) {
  const char* what = wanted == ModelKind::Compass        ? "compass"
                     : wanted == ModelKind::RimlessWheel ? "rimless wheel"
                     : wanted == ModelKind::FiveLink     ? "five-link"
                                                         : "tree";
  throw InvalidArgument(
      std::string(who) + " needs a " + what + " model (kind " + to_string(wanted) + "); " +
      (m.source.empty() ? std::string("the model") : m.source) + " is kind " + to_string(m.kind()));
}
}  // namespace

const CompassParams& ModelSpec::compass(std::string_view who) const {
  if (const auto* p = std::get_if<CompassParams>(&params)) return *p;
  wrong_kind(*this, who, ModelKind::Compass);
}

const RimlessWheelModel& ModelSpec::rimless_wheel(std::string_view who) const {
  if (const auto* w = std::get_if<RimlessWheelModel>(&params)) return *w;
  wrong_kind(*this, who, ModelKind::RimlessWheel);
}

const FiveLinkParams& ModelSpec::five_link(std::string_view who) const {
  if (const auto* p = std::get_if<FiveLinkParams>(&params)) return *p;
  wrong_kind(*this, who, ModelKind::FiveLink);
}

void TreeModelRef::validate() const {
  spec->validate();
}

const TreeRobotSpec& ModelSpec::tree(std::string_view who) const {
  if (const auto* t = std::get_if<TreeModelRef>(&params)) return *t->spec;
  wrong_kind(*this, who, ModelKind::Tree);
}

ModelSpec parse_model_spec(std::string_view text, std::string_view source) {
  const std::string where = "model file '" + std::string(source) + "'";
  std::set<std::string> seen;
  std::string duplicate;
  // Duplicate keys are legal JSON but almost always a mistake; nlohmann keeps the last silently.
  const json::parser_callback_t detect_duplicates = [&](int depth, json::parse_event_t event,
                                                        json& parsed) {
    if (event == json::parse_event_t::key && depth == 1 && parsed.is_string()) {
      const auto& k = parsed.get_ref<const std::string&>();
      if (!seen.insert(k).second && duplicate.empty()) duplicate = k;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text.begin(), text.end(), detect_duplicates);
  } catch (const json::exception& e) {
    throw InvalidArgument(where + ": malformed JSON: " + parser_message(e));
  }
  if (!j.is_object())
    throw InvalidArgument(where + ": expected a JSON object {\"m1\": ..., ...}, got a " +
                          std::string(j.type_name()));
  if (!duplicate.empty())
    throw InvalidArgument(where + ": key '" + duplicate + "' appears more than once");

  ModelSpec m;
  m.source = std::string(source);
  if (j.contains("kind")) {
    const json& k = j["kind"];
    if (!k.is_string())
      throw InvalidArgument(where + ": kind must be a string (one of " + kKinds + "), got " +
                            k.dump());
    const auto kind = parse_model_kind(k.get_ref<const std::string&>());
    if (!kind)
      throw InvalidArgument(where + ": kind = " + k.dump() + " is invalid: expected one of " +
                            kKinds);
    if (*kind == ModelKind::RimlessWheel) m.params = RimlessWheelModel{};
    if (*kind == ModelKind::FiveLink) m.params = FiveLinkParams{};  // every key optional
    if (*kind == ModelKind::Tree) {  // nested: its own reader (io/tree_model_file.h)
      m.params =
          TreeModelRef{std::make_shared<const TreeRobotSpec>(parse_tree_model(text, source))};
      return m;
    }
  }
  for (const auto& [key, value] : j.items()) {
    if (key == "kind") continue;
    if (!has_parameter(m, key)) throw InvalidArgument(where + ": " + unknown_key(m, key));
    if (!value.is_number())
      throw InvalidArgument(where + ": " + key + " must be a number, got " + value.dump());
    set_parameter(m, key, value.get<double>(), where + ": ");
  }
  if (m.kind() == ModelKind::Compass) {
    for (const char* required : {"m1", "m2", "L", "b"})
      if (!j.contains(required))
        throw InvalidArgument(where + ": missing required key '" + required +
                              "' (required: m1, m2, L, b; optional: g = 9.81, slope = 0)");
    auto& p = std::get<CompassParams>(m.params);
    if (!j.contains("g")) p.g = 9.81;
    if (!j.contains("slope")) p.slope = 0.0;
  } else if (m.kind() == ModelKind::RimlessWheel) {
    for (const char* required : {"m", "l", "spokes"})
      if (!j.contains(required))
        throw InvalidArgument(where + ": missing required key '" + required +
                              "' for kind rimless_wheel (required: m, l, spokes; optional: g = "
                              "9.81, slope = 0)");
    auto& w = std::get<RimlessWheelModel>(m.params);
    if (!j.contains("g")) w.g = 9.81;
    if (!j.contains("slope")) w.slope = 0.0;
  }
  return m;
}

ModelSpec read_model_spec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument("model file '" + path + "' cannot be read (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InvalidArgument("model file '" + path + "' cannot be read");
  return parse_model_spec(text.str(), path);
}

void apply_override(ModelSpec& m, std::string_view assignment) {
  const std::string a(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw InvalidArgument("--set '" + a + "' is invalid: expected KEY=VALUE with KEY one of " +
                          m.key_list());
  const std::string key(assignment.substr(0, eq));
  const std::string_view text = assignment.substr(eq + 1);
  if (key == "kind")
    throw InvalidArgument("--set " + a +
                          ": the kind is set by the model file, not by --set (expected KEY one "
                          "of " +
                          m.key_list() + ")");
  if (!has_parameter(m, key)) throw InvalidArgument("--set: " + unknown_key(m, key));
  const auto v = to_double(text);  // io/number.h: the one number parser
  if (!v)
    throw InvalidArgument("--set " + a + ": " + key + " = '" + std::string(text) +
                          "' is invalid: expected a finite number");
  set_parameter(m, key, *v, "--set ");
}

ModelSpec load_model_spec(const std::string& path, const std::vector<std::string>& overrides) {
  ModelSpec m = read_model_spec(path);
  for (const auto& o : overrides) apply_override(m, o);
  m.validate();
  return m;
}

CompassParams parse_model_json(std::string_view text, std::string_view source) {
  return parse_model_spec(text, source).compass("a compass model reader");
}

CompassParams read_model_file(const std::string& path) {
  return read_model_spec(path).compass("a compass model reader");
}

void apply_override(CompassParams& p, std::string_view assignment) {
  ModelSpec m;
  m.params = p;
  apply_override(m, assignment);
  p = std::get<CompassParams>(m.params);
}

CompassParams load_model(const std::string& path, const std::vector<std::string>& overrides) {
  return load_model_spec(path, overrides).compass("a compass model reader");
}

std::string to_json(const CompassParams& p) {
  // nlohmann prints doubles in the shortest form that round-trips.
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["m1"] = p.m1;
  j["m2"] = p.m2;
  j["L"] = p.L;
  j["b"] = p.b;
  j["g"] = p.g;
  j["slope"] = p.slope;
  return j.dump();
}

std::string to_json(const RimlessWheelModel& w) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["kind"] = to_string(ModelKind::RimlessWheel);
  j["m"] = w.m;
  j["l"] = w.l;
  j["spokes"] = w.spokes;
  j["g"] = w.g;
  j["slope"] = w.slope;
  return j.dump();
}

std::string to_json(const FiveLinkParams& p) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["kind"] = to_string(ModelKind::FiveLink);
  for (const char* name : FiveLinkParams::kNames) j[name] = *p.find(name);
  return j.dump();
}

std::string to_json(const TreeModelRef& t) {
  return to_json(*t.spec);
}

std::string to_json(const ModelSpec& m) {
  return std::visit([](const auto& p) { return to_json(p); }, m.params);
}

}  // namespace swc::io
