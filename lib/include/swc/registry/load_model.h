// swc/registry/load_model.h — model files of every registered kind: the readers the registry
// holds (registry::Kind::reader) handed to io's parse functions (io/model_file.h).
//
// io reads model files without knowing the kinds (it is the layer below the registry); these
// are the forms a program calls. Each takes the readers of the kinds registered when it is
// called, so a kind added by register_kind reads like a built-in one.
//
//   io::ModelSpec m = registry::load_model_spec("data/models/skipper.json", {"m_t=4"});
//   CompassParams p = registry::load_model("data/models/fig5.json", {"b=0.25"});  // compass only
//   io::ModelSpec s = registry::model_spec(CompassParams{});  // a value as a model of its kind
#pragma once

#include <any>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swc/io/model_file.h"

namespace swc::registry {

/// The readers of every registered kind, in name order.
io::ModelReaders model_readers();
/// The reader of kind `kind`; throws swc::InvalidArgument when no such kind is registered.
std::shared_ptr<const io::ModelReader> model_reader(std::string_view kind);

/// io::parse_model_spec, read_model_spec and load_model_spec over model_readers().
io::ModelSpec parse_model_spec(std::string_view text, std::string_view source);
io::ModelSpec read_model_spec(const std::string& path);
io::ModelSpec load_model_spec(const std::string& path, const std::vector<std::string>& overrides);

/// `value` as a model of its kind (ModelValue<T>::kind), e.g. for io::to_json or --set.
template <class T>
io::ModelSpec model_spec(T value, std::string source = {}) {
  return io::ModelSpec(model_reader(io::ModelValue<T>::kind), std::any(std::move(value)),
                       std::move(source));
}

/// The compass-only forms: a file of another kind is refused, naming it ("a compass model
/// reader needs a compass model (kind compass); rw.json is kind rimless_wheel").
CompassParams parse_model_json(std::string_view text, std::string_view source);
CompassParams read_model_file(const std::string& path);
/// One "KEY=VALUE" override of a compass's parameters (io::apply_override).
void apply_override(CompassParams& p, std::string_view assignment);
CompassParams load_model(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace swc::registry
