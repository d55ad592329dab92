#include "swc/io/model_reader.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/model_file.h"

namespace swc::io::detail {
namespace {

/// The shared reader of a flat kind (number_model_reader), its keys on a std::any.
struct NumberReader {
  std::string kind;
  std::vector<AnyNumberKey> keys;
  std::vector<std::string> required;
  std::any defaults;

  const AnyNumberKey* find(std::string_view name) const {
    for (const AnyNumberKey& k : keys)
      if (k.name == name) return &k;
    return nullptr;
  }
  /// " for kind K", empty for the default kind.
  std::string kind_note() const { return kind == kDefaultModelKind ? "" : " for kind " + kind; }
  std::string key_list() const {
    std::string s;
    for (const AnyNumberKey& k : keys) s += (s.empty() ? "" : ", ") + k.name;
    return s;
  }
  /// "(required: m, l, spokes; optional: g = 9.81, slope = 0)".
  std::string required_note() const {
    std::string req, opt;
    for (const std::string& r : required) req += (req.empty() ? "" : ", ") + r;
    for (const AnyNumberKey& k : keys)
      if (std::find(required.begin(), required.end(), k.name) == required.end())
        opt += (opt.empty() ? "" : ", ") + k.name + " = " + format_double(k.get(defaults));
    return "(required: " + req + "; optional: " + opt + ")";
  }

  std::any parse(std::string_view text, std::string_view source) const {
    const std::string where = "model file '" + std::string(source) + "'";
    const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end());
    std::any v = defaults;
    for (const auto& [key, value] : j.items()) {  // in name order
      if (key == "kind") continue;
      const AnyNumberKey* k = find(key);
      if (k == nullptr)
        throw InvalidArgument(where + ": unknown key '" + key + "'" + kind_note() +
                              " (expected one of " + key_list() + ")");
      if (!value.is_number())
        throw InvalidArgument(where + ": " + key + " must be a number, got " + value.dump());
      k->set(v, value.get<double>(), where + ": ");
    }
    for (const std::string& r : required)
      if (!j.contains(r))
        throw InvalidArgument(where + ": missing required key '" + r + "'" + kind_note() + " " +
                              required_note());
    return v;
  }

  std::string to_json(const std::any& v) const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    if (kind != kDefaultModelKind) j["kind"] = kind;
    for (const AnyNumberKey& k : keys) {
      const double x = k.get(v);
      if (k.integer)
        j[k.name] = static_cast<long long>(x);
      else
        j[k.name] = x;
    }
    return j.dump();
  }
};

}  // namespace

std::shared_ptr<const ModelReader> number_model_reader(
    std::string kind, int listed, std::vector<AnyNumberKey> keys, std::vector<std::string> required,
    std::any defaults, std::function<void(const std::any&)> validate,
    std::function<std::string(const std::any&)> to_json) {
  auto n = std::make_shared<NumberReader>();
  n->kind = kind;
  n->keys = std::move(keys);
  n->required = std::move(required);
  n->defaults = std::move(defaults);
  for (const std::string& r : n->required)
    if (!n->find(r))
      throw InternalError("kind " + kind + ": required key '" + r + "' is not one of its keys");
  auto r = std::make_shared<ModelReader>();
  r->kind = std::move(kind);
  r->listed = listed;
  r->parse = [n](std::string_view text, std::string_view source) { return n->parse(text, source); };
  r->key_list = [n](const std::any&) { return n->key_list(); };
  r->has_key = [n](const std::any&, std::string_view key) { return n->find(key) != nullptr; };
  r->set = [n](std::any& v, std::string_view key, double x, const std::string& where) {
    const AnyNumberKey* k = n->find(key);
    if (!k) throw InternalError("kind " + n->kind + " has no key '" + std::string(key) + "'");
    k->set(v, x, where);
  };
  r->validate = std::move(validate);
  if (to_json)
    r->to_json = std::move(to_json);
  else
    r->to_json = [n](const std::any& v) { return n->to_json(v); };
  return r;
}

}  // namespace swc::io::detail
