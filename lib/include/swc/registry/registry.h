// swc/registry/registry.h — the model registry: what each model kind is, what it supports, and
// the kind's own tools behind type-erased interfaces, so that a front end (the command line, the
// Python module) asks the registry instead of branching on the kind.
//
// Each kind registers itself ONCE, in one file next to its physics' translation units:
// lib/src/registry/kinds/<kind>.cc, ending in SWC_REGISTER_KIND(<kind>, make). The build collects
// every file of that folder (lib/CMakeLists.txt), so a new kind adds a file and edits nothing
// shared. A registration says
//   - its name (the model file's "kind") and a one-line summary;
//   - its model file's reader (io/model_reader.h): the keys, --set, the ranges, the JSON form;
//   - its state names for a model value (the names of --x0 and of every state column);
//   - per subcommand, whether the kind goes through it, the --controller values it accepts there
//     (the first is the default) and the route that serves it (Route below);
//   - the options of the shared option sets it does not take, each with the reason given to a
//     user who passes one ("--reset is not supported for kind tree: a tree has its own reset");
//   - its passive orbit tools (registry/orbit_ops.h): the variants it offers (the five-link
//     robot's legs springy or locked), the components held by default, its continuation
//     parameters and how a parameter is set;
//   - its simulate: one run of a registry::RunRequest (registry/run_request.h: the closed loop,
//     the initial state and its chart, the integrator options) as an io::RunRecord
//     (io/run_record.h), with the kind's own trajectory and event columns, summary fields and
//     report clauses; its batch: many runs of a loop, one table row each;
//   - after SWC_REGISTER_KIND, one line per system of the kind saying what the build compiles
//     for it: its batch step kernels, its orbit tools' instances (registry/kind_system.h).
//
// Routes. A route names the code that serves a subcommand for a kind. Route::Generic is the one
// every new kind takes: the subcommand runs on the registration's type-erased tools alone
// (simulate for simulate, batch for batch, the orbit tools for fixed-point, floquet and continue)
// and no code outside the registration knows the kind. The other routes are the hand-written paths
// of the kinds that predate the registry (the compass's orbit commands and swc region: the stride
// convention and the Fix(F∘R) surface; the rimless wheel's closed forms; the five-link robot under
// SWC with speed control); they are kept while their outputs are the reference the generic path
// is checked against.
//
//   const registry::Kind& k = registry::kind_of(spec);
//   registry::refuse_options(k, spec, registry::Command::FixedPoint, "none", given);  // throws
//   if (k.route(registry::Command::FixedPoint, "none") == registry::Route::Generic) {
//     registry::OrbitOps ops = k.orbits->make(spec, {{"legs", "springy"}});
//     ...
//   }
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swc/integrate/hybrid_run.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/io/run_record.h"
#include "swc/registry/kind_system.h"
#include "swc/registry/orbit_ops.h"
#include "swc/registry/run_request.h"
#include "swc/registry/run_row.h"

namespace swc {
struct BatchOptions;  // integrate/batch.h
}

namespace swc::registry {

/// The subcommands a kind may go through.
enum class Command { Simulate, Batch, FixedPoint, Floquet, Continue, Region, Convergence };
/// "simulate", "batch", "fixed-point", "floquet", "continue", "region", "convergence".
const char* to_string(Command c);

/// The code that serves a subcommand for a kind (see the top of this header).
enum class Route {
  Generic,       ///< the registration's type-erased tools (no kind-specific code elsewhere)
  Compass,       ///< the compass biped's hand-written path (canonical coordinates, Fix(F∘R))
  RimlessWheel,  ///< the rimless wheel's hand-written path (closed-form checks)
  FiveLinkSwc,   ///< the five-link robot under SWC with speed control
};
const char* to_string(Route r);

/// How a kind goes through one subcommand under a set of controllers.
struct CommandEntry {
  Command command;
  /// The --controller values of this entry; the first is the kind's default for the command.
  /// "none" is the passive robot.
  std::vector<std::string> controllers;
  Route route = Route::Generic;
};

/// Options of the shared option sets (spelled as on the command line, "--reset") that a kind
/// does not take in some subcommands, and why.
struct Refusal {
  std::vector<Command> commands;  ///< where it applies; empty: every subcommand
  /// Applies only under these controllers; empty: under every controller.
  std::vector<std::string> controllers;
  std::vector<std::string> options;
  /// Completes "--X is not supported for kind K: <why>"; "{states}" is replaced by the model's
  /// state names joined with ",".
  std::string why;
};

/// A variant option of the orbit tools ("legs": "springy" or "locked"), with its default.
struct OrbitVariantOption {
  std::string name;                 ///< as on the command line without "--", e.g. "legs"
  std::vector<std::string> values;  ///< the first is the default
};

/// The passive orbit tools of a kind (Route::Generic for fixed-point, floquet, continue).
struct OrbitTools {
  std::vector<OrbitVariantOption> variants;
  /// The orbit tools for the model and the variant values (every variant named; registry
  /// fills in defaults before calling).
  std::function<OrbitOps(const io::ModelSpec&, const std::map<std::string, std::string>&)> make;
  /// What `--hold auto` holds for this model (state names); empty when nothing must be held.
  std::function<std::vector<std::string>(const io::ModelSpec&,
                                         const std::map<std::string, std::string>&)>
      auto_hold;
  /// One phrase for the reports, e.g. "five-link robot, legs springy".
  std::function<std::string(const std::map<std::string, std::string>&)> description;
  /// The names `continue --param` takes.
  std::function<std::vector<std::string>(const io::ModelSpec&)> parameter_names;
  /// The model with parameter `name` set to `value` (validated: swc::InvalidArgument naming it).
  std::function<io::ModelSpec(const io::ModelSpec&, const std::string& name, double value)>
      with_parameter;
};

/// `swc batch --grid NAME=A:B:N,...` for a kind that takes its starts on a grid of its state
/// names (the other components from --x0, default 0), and `--manifold`.
struct BatchGrid {
  /// --manifold: the components it sets from the others (the compass: q2, qd2), the rule in words
  /// ("q2 = -q1 and qd2 = -qd1") and the rule itself; `manifold_sets` empty: no --manifold.
  std::vector<std::string> manifold_sets;
  std::string manifold_rule;
  std::function<void(std::vector<double>& x)> to_manifold;
};

/// The columns of `swc batch`'s table after index and termination, and one row's cells in them.
struct BatchTable {
  std::vector<std::string> columns;
  std::function<void(const RunRowX&, std::vector<io::CsvCell>& cells)> cells;  ///< appends
};

/// `swc batch` on Route::Generic: many runs of the closed loop `loop` (the passive robot:
/// controller "none") on the batched integrator, one table row each (registry/run_row.h).
struct BatchTools {
  /// Checks one start (throws swc::InvalidArgument naming `what`).
  std::function<void(const io::ModelSpec&, const LoopRequest& loop, const std::vector<double>& x0,
                     const std::string& what)>
      check_state;
  /// The runs of one block of starts, in input order; bitwise the scalar runs.
  std::function<std::vector<RunRowX>(const io::ModelSpec&, const LoopRequest& loop,
                                     std::span<const std::vector<double>>, const BatchOptions&)>
      run;
  /// The lane width `requested` resolves to (0: the widest the CPU runs).
  std::function<int(const io::ModelSpec&, int requested)> width;
  /// The table's provenance lines after the model (the integrator, the controller, the columns).
  std::function<std::vector<std::string>(const io::ModelSpec&, const LoopRequest& loop,
                                         const BatchOptions&)>
      provenance;
  /// --grid and --manifold, when the kind takes them (else --x0-csv only).
  std::optional<BatchGrid> grid;
  /// The table's columns, when the kind gives its own (the compass: t_final, q1, q2, qd1, qd2,
  /// events, steps, H0, Hc); empty: t_final, the state names, events, heel_strikes, steps, E0, E.
  std::function<BatchTable(const io::ModelSpec&)> table;
};

/// One registered model kind.
struct Kind {
  std::string name;     ///< the model file's "kind"
  std::string summary;  ///< e.g. "the rimless wheel (a point mass on spokes)"
  /// How a model of this kind is read from its model file, set by --set, validated and written
  /// as JSON (io/model_reader.h; reader->kind == name). Required.
  std::shared_ptr<const io::ModelReader> reader;
  std::vector<CommandEntry> commands;
  std::vector<Refusal> refusals;
  /// Said after "expected none" when a command takes only the passive robot and another
  /// --controller is given, e.g. "the robot runs passive, its joint springs and dampers acting";
  /// may be empty.
  std::string controller_note;
  /// The state names of a model of this kind (the names of --x0 and of the state columns).
  std::function<std::vector<std::string>(const io::ModelSpec&)> state_names;
  /// What the state means, completing "missing initial state: give --x0 <names> <state_help>",
  /// e.g. "(the stance spoke's angle from the vertical [rad], its rate [rad/s])".
  std::string state_help;
  /// The names of a second chart of the initial state (StateChart::Canonical, `--z0`), when the
  /// kind has one (the compass's canonical coordinates q1,q2,p1,p2); empty otherwise.
  std::function<std::vector<std::string>(const io::ModelSpec&)> canonical_names;
  /// Checks a closed loop's parameters, first of all the checks of `swc simulate` and `swc batch`
  /// (throws swc::InvalidArgument naming the parameter); empty when the kind reads none.
  std::function<void(const io::ModelSpec&, const LoopRequest&)> check_loop;
  /// Checks simulate's initial state (its chart, the physics' ranges, the guards) before the
  /// integrator options are read, so that a bad start is the first error named; simulate checks
  /// it again. Empty: simulate alone checks it.
  std::function<void(const io::ModelSpec&, const LoopRequest&, const InitialState&)> check_start;
  /// The passive orbit tools, when the kind has them.
  std::optional<OrbitTools> orbits;
  /// `swc simulate` on Route::Generic: the run of the request's loop from its initial state
  /// (registry/run_request.h), with the kind's columns, summary fields and report clauses
  /// (io/run_record.h). Validates the loop and the start first (throws swc::InvalidArgument naming
  /// the parameter or start.what, e.g. "--x0", before integrating); the request's options are
  /// validated by the caller. Empty when the kind's simulate has another route.
  std::function<io::RunRecord(const io::ModelSpec&, const RunRequest&)> simulate;
  /// `swc batch` on Route::Generic, when the kind has it.
  std::optional<BatchTools> batch;

  /// The entry of `command` that accepts `controller`; nullptr when there is none.
  const CommandEntry* entry(Command command, std::string_view controller) const;
  /// The --controller values `command` accepts for this kind, in entry order (the first is the
  /// default); empty when the kind does not go through `command`.
  std::vector<std::string> controllers(Command command) const;
  /// The default --controller of `command` for this kind ("none" when it has no entry).
  std::string default_controller(Command command) const;
  bool supports(Command command) const { return !controllers(command).empty(); }
};

/// Every registered kind, in name order.
const std::vector<const Kind*>& kinds();
/// The kind named `name`, or nullptr.
const Kind* find_kind(std::string_view name);
/// The kind of a model read from a file (io/model_file.h).
const Kind& kind_of(const io::ModelSpec& spec);

/// Registers `kind` at run time, beside the kinds of lib/src/registry/kinds/: a kind defined by
/// a program or a test (tests/registry/model_reader_test.cc registers a toy kind). Throws
/// swc::InvalidArgument when the name is taken or the reader is missing or reads another kind.
/// Not thread-safe: register before other threads use the registry; pointers from kinds() and
/// find_kind stay valid.
void register_kind(Kind kind);
/// Removes a kind that register_kind added (a test's, when it is done); pointers to it dangle.
/// Throws swc::InvalidArgument for a kind of lib/src/registry/kinds/ or an unknown name.
void unregister_kind(std::string_view name);

/// The entry that serves `command` for `kind` under `controller`. Throws swc::InvalidArgument,
/// naming the command, the kind and what is expected, when the kind does not go through the
/// command ("swc convergence does not take kind tree: expected a model of kind five_link") or
/// not under that controller ("--controller swc-pd is not supported for kind tree in swc batch:
/// expected none").
const CommandEntry& require_entry(const Kind& kind, Command command, std::string_view controller);

/// Throws swc::InvalidArgument("--X is not supported for kind K: why") for the first option of
/// kind's refusals for (command, controller) that `given` reports as given on the command line.
void refuse_options(const Kind& kind, const io::ModelSpec& spec, Command command,
                    std::string_view controller,
                    const std::function<bool(const std::string&)>& given);

/// The orbit tools of `spec` with the variant values in `variants` (names the kind does not
/// offer refused, values checked, defaults filled in). Throws swc::InvalidArgument naming the
/// option ("--legs = bent: expected springy or locked"), or when the kind has no orbit tools.
OrbitOps make_orbit_ops(const Kind& kind, const io::ModelSpec& spec,
                        std::map<std::string, std::string> variants,
                        std::map<std::string, std::string>* resolved = nullptr);

namespace detail {
/// The registration hook (SWC_REGISTER_KIND); one per file in lib/src/registry/kinds/.
using KindFactory = Kind (*)();
}  // namespace detail

}  // namespace swc::registry

/// Defines the registration function of kind `id` (an identifier, e.g. rimless_wheel) from
/// `factory`, a function returning the registry::Kind; lib/src/registry/registry.cc collects it.
#define SWC_REGISTER_KIND(id, factory)             \
  ::swc::registry::Kind swc_registry_kind_##id() { \
    return factory();                              \
  }
