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
#include "swc/models/tree_robot.h"

namespace swc::io {
namespace {

using nlohmann::json;

/// "unknown key 'K'[ for kind K] (expected one of ...)": the default kind is not named.
std::string unknown_key(const ModelSpec& m, std::string_view key) {
  const std::string kind_note =
      m.kind_name() == kDefaultModelKind ? "" : " for kind " + m.kind_name();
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

/// The kinds of `readers`, by ModelReader::listed then name: "compass, rimless_wheel, ...".
std::string kind_list(const ModelReaders& readers) {
  std::vector<const ModelReader*> r;
  for (const auto& p : readers) r.push_back(p.get());
  std::sort(r.begin(), r.end(), [](const ModelReader* a, const ModelReader* b) {
    return a->listed != b->listed ? a->listed < b->listed : a->kind < b->kind;
  });
  std::string s;
  for (const ModelReader* p : r) s += (s.empty() ? "" : ", ") + p->kind;
  return s;
}

std::shared_ptr<const ModelReader> find_reader(const ModelReaders& readers, std::string_view kind) {
  for (const auto& r : readers)
    if (r->kind == kind) return r;
  return nullptr;
}

}  // namespace

const char* to_string(ModelKind k) {
  switch (k) {
    case ModelKind::Compass: return "compass";
    case ModelKind::RimlessWheel: return "rimless_wheel";
    case ModelKind::FiveLink: return "five_link";
    case ModelKind::Tree: return "tree";
    case ModelKind::Other: return "other";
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

std::string RimlessWheelModel::spokes_range() {
  return "an integer " + std::to_string(kMinSpokes) + " <= spokes <= " + std::to_string(kMaxSpokes);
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

void TreeModelRef::validate() const {
  spec->validate();
}

ModelSpec::ModelSpec(std::shared_ptr<const ModelReader> reader, std::any value, std::string src)
    : source(std::move(src)), reader_(std::move(reader)), value_(std::move(value)) {
  if (!reader_) throw InternalError("a ModelSpec needs its kind's reader");
}

const std::string& ModelSpec::kind_name() const {
  static const std::string none;
  return reader_ ? reader_->kind : none;
}

ModelKind ModelSpec::kind() const {
  return parse_model_kind(kind_name()).value_or(ModelKind::Other);
}

const ModelReader& ModelSpec::reader() const {
  if (!reader_) throw InternalError("an empty ModelSpec (no model read) was used");
  return *reader_;
}

std::string ModelSpec::key_list() const {
  return reader().key_list(value_);
}

void ModelSpec::validate() const {
  reader().validate(value_);
}

void ModelSpec::wrong_kind(std::string_view who, std::string_view kind,
                           std::string_view noun) const {
  throw InvalidArgument(
      std::string(who) + " needs a " + std::string(noun) + " model (kind " + std::string(kind) +
      "); " + (source.empty() ? std::string("the model") : source) + " is kind " + kind_name());
}

void ModelSpec::wrong_value_type(const char* type) const {
  throw InternalError("a model of kind " + kind_name() + " cannot hold a value of type " + type);
}

const CompassParams& ModelSpec::compass(std::string_view who) const {
  return as<CompassParams>(who);
}

const RimlessWheelModel& ModelSpec::rimless_wheel(std::string_view who) const {
  return as<RimlessWheelModel>(who);
}

const FiveLinkParams& ModelSpec::five_link(std::string_view who) const {
  return as<FiveLinkParams>(who);
}

const TreeRobotSpec& ModelSpec::tree(std::string_view who) const {
  return *as<TreeModelRef>(who).spec;
}

ModelSpec parse_model_spec(std::string_view text, std::string_view source,
                           const ModelReaders& readers) {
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

  std::shared_ptr<const ModelReader> reader;
  if (j.contains("kind")) {
    const json& k = j["kind"];
    if (!k.is_string())
      throw InvalidArgument(where + ": kind must be a string (one of " + kind_list(readers) +
                            "), got " + k.dump());
    reader = find_reader(readers, k.get_ref<const std::string&>());
    if (!reader)
      throw InvalidArgument(where + ": kind = " + k.dump() + " is invalid: expected one of " +
                            kind_list(readers));
  } else {
    reader = find_reader(readers, kDefaultModelKind);
    if (!reader)
      throw InternalError(std::string("the default model kind ") + kDefaultModelKind +
                          " has no reader");
  }
  return ModelSpec(reader, reader->parse(text, source), std::string(source));
}

ModelSpec read_model_spec(const std::string& path, const ModelReaders& readers) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument("model file '" + path + "' cannot be read (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InvalidArgument("model file '" + path + "' cannot be read");
  return parse_model_spec(text.str(), path, readers);
}

void apply_override(ModelSpec& m, std::string_view assignment) {
  const ModelReader& reader = m.reader();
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
  if (!reader.has_key(m.value_, key)) throw InvalidArgument("--set: " + unknown_key(m, key));
  const auto v = to_double(text);  // io/number.h: the one number parser
  if (!v)
    throw InvalidArgument("--set " + a + ": " + key + " = '" + std::string(text) +
                          "' is invalid: expected a finite number");
  std::any value = m.value_;  // a rejected value leaves m as it was
  reader.set(value, key, *v, "--set ");
  m.value_ = std::move(value);
}

ModelSpec load_model_spec(const std::string& path, const std::vector<std::string>& overrides,
                          const ModelReaders& readers) {
  ModelSpec m = read_model_spec(path, readers);
  for (const auto& o : overrides) apply_override(m, o);
  m.validate();
  return m;
}

std::string to_json(const ModelSpec& m) {
  return m.reader().to_json(m.value());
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

std::string to_json(const FiveLinkParams& p) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["kind"] = "five_link";
  for (const char* name : FiveLinkParams::kNames) j[name] = *p.find(name);
  return j.dump();
}

}  // namespace swc::io
