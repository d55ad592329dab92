// The registration of robots described as kinematic trees (registry/registry.h): a model file of
// bodies, joints, feet, springs and an impact section (io/tree_model_file.h,
// docs/bring-your-own-model.md). Simulate, batch and the orbit commands run on its tools
// (registry/tree_ops.h, registry/tree_batch.h; Route::Generic).
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <string>

#include "swc/core/validate.h"
#include "swc/integrate/batch.h"
#include "swc/io/model_reader.h"
#include "swc/io/tree_model_file.h"
#include "swc/registry/registry.h"
#include "swc/registry/tree_batch.h"
#include "swc/registry/tree_ops.h"

namespace {

using namespace swc::registry;

OrbitTools orbit_tools() {
  OrbitTools t;
  t.make = [](const swc::io::ModelSpec& spec, const std::map<std::string, std::string>&) {
    return tree_orbit_ops(spec.tree("the tree orbit tools"));
  };
  t.auto_hold = [](const swc::io::ModelSpec&, const std::map<std::string, std::string>&) {
    return std::vector<std::string>{};
  };
  t.description = [](const std::map<std::string, std::string>&) {
    return std::string("tree robot");
  };
  // g, slope, mu and the names of the file's "parameters" object.
  t.parameter_names = [](const swc::io::ModelSpec& spec) {
    return tree_orbit_ops(spec.tree("the tree orbit tools")).parameter_names;
  };
  t.with_parameter = [](const swc::io::ModelSpec& spec, const std::string& name, double value) {
    swc::io::ModelSpec at = spec;
    swc::io::apply_override(at, name + "=" + fmt::format("{:.17g}", value));
    at.validate();
    return at;
  };
  return t;
}

BatchTools batch_tools() {
  BatchTools b;
  b.check_state = [](const swc::io::ModelSpec& spec, const LoopRequest&,
                     const std::vector<double>& x, const std::string& what) {
    require_tree_initial_state(spec.tree("swc batch"), x, what);
  };
  b.run = [](const swc::io::ModelSpec& spec, const LoopRequest&,
             std::span<const std::vector<double>> x0, const swc::BatchOptions& bo) {
    return tree_batch(spec.tree("swc batch"), x0, bo).rows;
  };
  b.width = [](const swc::io::ModelSpec& spec, int requested) {
    return tree_batch_width(spec.tree("swc batch"), requested);
  };
  b.provenance = [](const swc::io::ModelSpec&, const LoopRequest&, const swc::BatchOptions& bo) {
    return std::vector<std::string>{
        std::string("integrator: ") + swc::to_string(bo.integrator.backend) + " (batched), rtol " +
            swc::format_double(bo.integrator.rtol) + ", atol " +
            swc::format_double(bo.integrator.atol),
        "controller: none (passive: joint springs and dampers only)",
        "x_final: the state at t_final; E0, E: the energy T + V_g + V_s at the start and at "
        "t_final [J]"};
  };
  return b;
}

/// The model file's reader (io/model_reader.h): the nested file of io/tree_model_file.h; --set
/// takes g, slope, mu and the file's named parameters (the file is then read again).
std::shared_ptr<const swc::io::ModelReader> reader() {
  using swc::io::TreeModelRef;
  swc::io::TypedModelReader<TreeModelRef> r;
  r.listed = 3;
  r.parse = [](std::string_view text, std::string_view source) {
    return TreeModelRef{
        std::make_shared<const swc::TreeRobotSpec>(swc::io::parse_tree_model(text, source))};
  };
  r.key_list = [](const TreeModelRef& t) {
    if (t.spec->parameters.empty())
      return std::string("g, slope, mu (the rest of a tree is set in its file)");
    std::string l = "g, slope, mu";
    for (const auto& p : t.spec->parameters) l += ", " + p.first;
    return l + " (the file's parameters; the rest of a tree is set in its file)";
  };
  r.has_key = [](const TreeModelRef& t, std::string_view key) {
    const auto names = swc::io::tree_parameter_names(*t.spec);
    return std::find(names.begin(), names.end(), key) != names.end();
  };
  r.set = [](TreeModelRef& t, std::string_view key, double v, const std::string& where) {
    try {
      t.spec = std::make_shared<const swc::TreeRobotSpec>(
          swc::io::with_tree_parameter(*t.spec, std::string(key), v));
    } catch (const swc::InvalidArgument& e) {
      throw swc::InvalidArgument(where + std::string(key) + " = " + swc::format_double(v) + ": " +
                                 e.what());
    }
  };
  r.validate = [](const TreeModelRef& t) { t.validate(); };
  r.to_json = [](const TreeModelRef& t) { return swc::io::to_json(*t.spec); };
  return swc::io::make_model_reader(std::move(r));
}

Kind make() {
  Kind k;
  k.name = "tree";
  k.summary = "a walking robot described as a kinematic tree in its model file";
  k.reader = reader();
  k.controller_note = "the robot runs passive, its joint springs and dampers acting";
  k.state_names = [](const swc::io::ModelSpec& spec) {
    return tree_state_names(spec.tree("the tree's state names"));
  };
  k.state_help = "(the joint coordinates [rad or m] and their rates, in the file's body order)";
  k.simulate = [](const swc::io::ModelSpec& spec, const RunRequest& req) {
    return tree_simulate(spec.tree("swc simulate"), swc::io::to_json(spec), req.start.values,
                         req.options, req.start.what);
  };
  k.commands = {
      {Command::Simulate, {"none"}, Route::Generic},   {Command::Batch, {"none"}, Route::Generic},
      {Command::FixedPoint, {"none"}, Route::Generic}, {Command::Floquet, {"none"}, Route::Generic},
      {Command::Continue, {"none"}, Route::Generic},
  };
  const std::vector<Command> orbit = {Command::FixedPoint, Command::Floquet, Command::Continue};
  k.refusals = {
      {{Command::Simulate},
       {},
       {"--kp", "--kd", "--reset", "--qbar", "--z0"},
       "a tree robot runs passive (--controller none), with its own heel-strike impact, and its "
       "state is --x0 with the joint coordinates and rates named in the file"},
      {{Command::Batch},
       {},
       {"--kp", "--kd", "--reset", "--qbar"},
       "a tree runs passive (--controller none), with its own heel-strike impact"},
      {{Command::Batch},
       {},
       {"--grid", "--manifold", "--x0"},
       "give the initial states as --x0-csv FILE with columns {states}"},
      {orbit, {}, {"--reset"}, "a tree has its own reset (the heel strike of its impact section)"},
      {{Command::Continue},
       {},
       {"--fixed"},
       "it is the compass families' (--param q1, H0); hold components with --hold"},
      {orbit,
       {},
       {"--controller", "--kp", "--kd", "--qbar"},
       "the tree's orbits here are the passive robot's"},
      {{Command::Continue}, {}, {"--start"}, "give --x0 (the state just after the heel strike)"},
      {orbit, {}, {"--legs"}, "it is the five-link robot's"},
  };
  k.orbits = orbit_tools();
  k.batch = batch_tools();
  return k;
}

}  // namespace

SWC_REGISTER_KIND(tree, make)
