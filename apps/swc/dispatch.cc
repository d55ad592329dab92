#include "dispatch.h"

namespace swc::cli {

Dispatch dispatch(const io::ModelSpec& spec, registry::Command command, const CLI::App& cmd,
                  const std::string& controller) {
  Dispatch d;
  d.kind = &registry::kind_of(spec);
  d.controller = cmd.count("--controller") > 0 ? controller : d.kind->default_controller(command);
  registry::refuse_options(*d.kind, spec, command, d.controller, [&](const std::string& flag) {
    const CLI::Option* o = cmd.get_option_no_throw(flag);
    return o != nullptr && o->count() > 0;
  });
  d.route = registry::require_entry(*d.kind, command, d.controller).route;
  return d;
}

}  // namespace swc::cli
