// apps/swc/dispatch.h — how a subcommand finds the code for a model: it asks the registry
// (swc/registry/registry.h) for the model's kind, the --controller in effect and the route that
// serves the subcommand, and refuses the options the kind does not take, before anything is
// computed or written.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "swc/io/model_file.h"
#include "swc/registry/registry.h"

namespace swc::cli {

struct Dispatch {
  const registry::Kind* kind = nullptr;
  std::string controller;  ///< --controller as given, else the kind's default for the command
  registry::Route route = registry::Route::Generic;
};

/// The kind of spec, the controller in effect (`controller` when --controller is on cmd's
/// command line, else the kind's default for `command`) and the route serving them. Refuses the
/// kind's options that do not apply (registry::refuse_options), then a kind or controller the
/// command does not take (registry::require_entry); throws swc::InvalidArgument naming them.
Dispatch dispatch(const io::ModelSpec& spec, registry::Command command, const CLI::App& cmd,
                  const std::string& controller);

}  // namespace swc::cli
