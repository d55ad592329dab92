// swc/io/model_reader.h — how one model kind is read from its model file: its reader.
//
// A model kind's reader turns the JSON object of a model file into the kind's model value and
// back, and sets one parameter (--set KEY=VALUE). io::parse_model_spec (io/model_file.h) does
// what every kind shares (the JSON syntax, one object, no duplicate key at the top, the "kind"
// key naming a known kind) and hands the text to the reader of the kind it names; every kind's
// registration supplies its reader (registry::Kind::reader, lib/src/registry/kinds/<kind>.cc).
//
// The model value is any copyable type T of the kind's own; ModelValue<T> names its kind (the
// file's "kind") and the noun of messages ("swc region needs a compass model (kind compass); x.json
// is kind toy"). Specialize it beside T, in namespace swc::io:
//
//   template <> struct ModelValue<ToyModel> {
//     static constexpr const char* kind = "toy";
//     static constexpr const char* noun = "toy spring";
//   };
//
// Most kinds' files are one flat object of numbers; number_model_reader builds the whole reader
// from a table of the keys (names, how each is got and set, which are required), with the
// messages every such kind gives (unknown key, a value that is not a number, a missing key):
//
//   io::NumberModel<ToyModel> m;
//   m.keys = {{"k", &ToyModel::k}, {"c", &ToyModel::c}};   // file order, as --set lists them
//   m.required = {"k"};                                      // c keeps ToyModel{}'s value
//   std::shared_ptr<const io::ModelReader> reader = io::number_model_reader(std::move(m));
//
// A kind with a nested file (the tree) writes the six members itself (make_model_reader).
#pragma once

#include <any>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swc/core/error.h"

namespace swc::io {

/// The kind whose model value is T: `kind` (the model file's "kind", the registry's
/// Kind::name) and `noun` (the phrase of "needs a <noun> model"). Specialized beside T; each
/// value type belongs to one kind.
template <class T>
struct ModelValue;

/// The reader of one model kind, over its model value held in a std::any (always of the kind's
/// value type). Every member is required.
struct ModelReader {
  std::string kind;  ///< the model file's "kind"
  /// Where the kind stands in the kind list of a message ("kind = \"biped\" is invalid: expected
  /// one of compass, rimless_wheel, five_link, tree"): ascending, ties by name. The built-in
  /// kinds are 0 to 3, in the order they came; a new kind keeps the default.
  int listed = 100;
  /// The model value from the model file's text, a JSON object whose "kind" (when it has one)
  /// names this kind; parse_model_spec has checked the syntax, that it is an object and that no
  /// top-level key repeats. Checks keys and types, not ranges; throws swc::InvalidArgument
  /// beginning "model file '<source>': ".
  std::function<std::any(std::string_view text, std::string_view source)> parse;
  /// The names --set takes, as messages list them ("m, l, spokes, g, slope").
  std::function<std::string(const std::any& value)> key_list;
  /// Whether `key` is one of them.
  std::function<bool(const std::any& value, std::string_view key)> has_key;
  /// Sets parameter `key` (has_key) to v. A value outside the key's own domain (spokes = 8.5)
  /// throws swc::InvalidArgument, `where` ("--set " or "model file 'x': ") prefixing the message.
  std::function<void(std::any& value, std::string_view key, double v, const std::string& where)>
      set;
  /// Checks the ranges (throws swc::InvalidArgument naming the parameter).
  std::function<void(const std::any& value)> validate;
  /// The model as one line of JSON that parse reads back; numbers round-trip exactly.
  std::function<std::string(const std::any& value)> to_json;
};

/// The members of ModelReader on the value type T itself; make_model_reader erases them.
template <class T>
struct TypedModelReader {
  int listed = 100;
  std::function<T(std::string_view text, std::string_view source)> parse;
  std::function<std::string(const T&)> key_list;
  std::function<bool(const T&, std::string_view key)> has_key;
  std::function<void(T&, std::string_view key, double v, const std::string& where)> set;
  std::function<void(const T&)> validate;
  std::function<std::string(const T&)> to_json;
};

/// The reader of kind ModelValue<T>::kind from its typed members.
template <class T>
std::shared_ptr<const ModelReader> make_model_reader(TypedModelReader<T> t) {
  auto r = std::make_shared<ModelReader>();
  r->kind = ModelValue<T>::kind;
  r->listed = t.listed;
  r->parse = [f = std::move(t.parse)](std::string_view text, std::string_view source) {
    return std::any(f(text, source));
  };
  r->key_list = [f = std::move(t.key_list)](const std::any& v) {
    return f(std::any_cast<const T&>(v));
  };
  r->has_key = [f = std::move(t.has_key)](const std::any& v, std::string_view key) {
    return f(std::any_cast<const T&>(v), key);
  };
  r->set = [f = std::move(t.set)](std::any& v, std::string_view key, double x,
                                  const std::string& where) {
    f(std::any_cast<T&>(v), key, x, where);
  };
  r->validate = [f = std::move(t.validate)](const std::any& v) { f(std::any_cast<const T&>(v)); };
  r->to_json = [f = std::move(t.to_json)](const std::any& v) {
    return f(std::any_cast<const T&>(v));
  };
  return r;
}

/// One key of a flat model file: a number read into the model value and written back.
template <class T>
struct NumberKey {
  std::string name;
  std::function<double(const T&)> get;
  /// Sets the value; may refuse one outside the key's own domain (throws swc::InvalidArgument,
  /// `where` prefixing the message).
  std::function<void(T&, double v, const std::string& where)> set;
  /// The value is an integer, written without a decimal point.
  bool integer = false;

  /// A double member of T.
  NumberKey(std::string key, double T::*member)
      : name(std::move(key)),
        get([member](const T& t) { return t.*member; }),
        set([member](T& t, double v, const std::string&) { t.*member = v; }) {}
  NumberKey(std::string key, std::function<double(const T&)> getter,
            std::function<void(T&, double, const std::string&)> setter, bool is_integer = false)
      : name(std::move(key)), get(std::move(getter)), set(std::move(setter)), integer(is_integer) {}
};

/// A kind whose model file is one flat JSON object of numbers (besides "kind").
template <class T>
struct NumberModel {
  int listed = 100;                   ///< ModelReader::listed
  std::vector<NumberKey<T>> keys;     ///< every parameter, in file order (messages, to_json)
  std::vector<std::string> required;  ///< the keys a file must give; the others keep `defaults`'
  T defaults{};                       ///< the value before the file's keys are read
  /// The range check; T::validate() when empty.
  std::function<void(const T&)> validate;
  /// The JSON form; when empty, {"kind": K, then every key in order} ("kind" left out for the
  /// default kind, kDefaultModelKind in io/model_file.h).
  std::function<std::string(const T&)> to_json;
};

namespace detail {
/// number_model_reader on the value held in a std::any (lib/src/io/model_reader.cc).
struct AnyNumberKey {
  std::string name;
  std::function<double(const std::any&)> get;
  std::function<void(std::any&, double, const std::string&)> set;
  bool integer = false;
};
std::shared_ptr<const ModelReader> number_model_reader(
    std::string kind, int listed, std::vector<AnyNumberKey> keys, std::vector<std::string> required,
    std::any defaults, std::function<void(const std::any&)> validate,
    std::function<std::string(const std::any&)> to_json);
}  // namespace detail

/// The reader of a flat kind, ModelValue<T>::kind. parse starts from m.defaults and reads the
/// keys in name order: a key not in m.keys is refused ("unknown key 'M' for kind K (expected one
/// of ...)", without "for kind" for the default kind), a value that is not a JSON number too
/// ("m1 must be a number, got \"2\""), then each key's set; then the first missing required key
/// ("missing required key 'm' for kind K (required: m, l, spokes; optional: g = 9.81, slope =
/// 0)", the optional keys with their defaults).
template <class T>
std::shared_ptr<const ModelReader> number_model_reader(NumberModel<T> m) {
  std::vector<detail::AnyNumberKey> keys;
  for (NumberKey<T>& k : m.keys)
    keys.push_back(
        {k.name,
         [get = std::move(k.get)](const std::any& v) { return get(std::any_cast<const T&>(v)); },
         [set = std::move(k.set)](std::any& v, double x, const std::string& where) {
           set(std::any_cast<T&>(v), x, where);
         },
         k.integer});
  if (!m.validate) {
    if constexpr (requires(const T& t) { t.validate(); })
      m.validate = [](const T& t) { t.validate(); };
    else
      throw InternalError(std::string("the reader of kind ") + ModelValue<T>::kind +
                          " has no validate (and its value type no validate())");
  }
  std::function<void(const std::any&)> validate = [f = std::move(m.validate)](const std::any& v) {
    f(std::any_cast<const T&>(v));
  };
  std::function<std::string(const std::any&)> to_json;
  if (m.to_json)
    to_json = [f = std::move(m.to_json)](const std::any& v) {
      return f(std::any_cast<const T&>(v));
    };
  return detail::number_model_reader(ModelValue<T>::kind, m.listed, std::move(keys),
                                     std::move(m.required), std::any(std::move(m.defaults)),
                                     std::move(validate), std::move(to_json));
}

}  // namespace swc::io
