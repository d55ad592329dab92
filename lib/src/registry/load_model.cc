#include "swc/registry/load_model.h"

#include "swc/core/error.h"
#include "swc/registry/registry.h"

namespace swc::registry {

io::ModelReaders model_readers() {
  io::ModelReaders r;
  for (const Kind* k : kinds()) r.push_back(k->reader);
  return r;
}

std::shared_ptr<const io::ModelReader> model_reader(std::string_view kind) {
  const Kind* k = find_kind(kind);
  if (!k) throw InvalidArgument("model kind '" + std::string(kind) + "' is not registered");
  return k->reader;
}

io::ModelSpec parse_model_spec(std::string_view text, std::string_view source) {
  return io::parse_model_spec(text, source, model_readers());
}

io::ModelSpec read_model_spec(const std::string& path) {
  return io::read_model_spec(path, model_readers());
}

io::ModelSpec load_model_spec(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_model_spec(path, overrides, model_readers());
}

CompassParams parse_model_json(std::string_view text, std::string_view source) {
  return parse_model_spec(text, source).compass("a compass model reader");
}

CompassParams read_model_file(const std::string& path) {
  return read_model_spec(path).compass("a compass model reader");
}

void apply_override(CompassParams& p, std::string_view assignment) {
  io::ModelSpec m = model_spec(p);
  io::apply_override(m, assignment);
  p = m.compass("a compass model reader");
}

CompassParams load_model(const std::string& path, const std::vector<std::string>& overrides) {
  return load_model_spec(path, overrides).compass("a compass model reader");
}

}  // namespace swc::registry
