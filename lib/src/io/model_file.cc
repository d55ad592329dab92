#include "swc/io/model_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/number.h"

namespace swc::io {
namespace {

using nlohmann::json;

constexpr const char* kKeyList = "m1, m2, L, b, g, slope";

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

CompassParams parse_model_json(std::string_view text, std::string_view source) {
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

  CompassParams p;
  for (const auto& [key, value] : j.items()) {
    double* f = field(p, key);
    if (f == nullptr)
      throw InvalidArgument(where + ": unknown key '" + key + "' (expected one of " + kKeyList +
                            ")");
    if (!value.is_number())
      throw InvalidArgument(where + ": " + key + " must be a number, got " + value.dump());
    *f = value.get<double>();
  }
  for (const char* required : {"m1", "m2", "L", "b"}) {
    if (!j.contains(required))
      throw InvalidArgument(where + ": missing required key '" + required +
                            "' (required: m1, m2, L, b; optional: g = 9.81, slope = 0)");
  }
  if (!j.contains("g")) p.g = 9.81;
  if (!j.contains("slope")) p.slope = 0.0;
  return p;
}

CompassParams read_model_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument("model file '" + path + "' cannot be read (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InvalidArgument("model file '" + path + "' cannot be read");
  return parse_model_json(text.str(), path);
}

void apply_override(CompassParams& p, std::string_view assignment) {
  const std::string a(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw InvalidArgument("--set '" + a + "' is invalid: expected KEY=VALUE with KEY one of " +
                          kKeyList);
  const std::string_view key = assignment.substr(0, eq);
  const std::string_view text = assignment.substr(eq + 1);
  double* f = field(p, key);
  if (f == nullptr)
    throw InvalidArgument("--set: unknown key '" + std::string(key) + "' (expected one of " +
                          kKeyList + ")");
  const auto v = to_double(text);
  if (!v)
    throw InvalidArgument("--set " + a + ": " + std::string(key) + " = '" + std::string(text) +
                          "' is invalid: expected a finite number");
  *f = *v;
}

CompassParams load_model(const std::string& path, const std::vector<std::string>& overrides) {
  CompassParams p = read_model_file(path);
  for (const auto& o : overrides) apply_override(p, o);
  p.validate();
  return p;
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

}  // namespace swc::io
