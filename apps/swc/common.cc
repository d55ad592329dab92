#include "common.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/model_file.h"
#include "swc/io/number.h"
#include "swc/registry/load_model.h"

namespace swc::cli {

std::string join_command_line(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (i > 0) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyz"
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_=+.,/:@%") == std::string_view::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char c : a) {
      if (c == '\'')
        out += "'\\''";
      else
        out += c;
    }
    out += '\'';
  }
  return out;
}

void add_model_options(CLI::App& cmd, ModelArgs& args) {
  args.command = "swc " + cmd.get_name();
  cmd.add_option("--model", args.file,
                 "Model file (JSON, docs/models.md). Compass (the default kind): {\"m1\": kg, "
                 "\"m2\": kg, \"L\": m, \"b\": m, \"g\": m/s^2, \"slope\": rad}, g and slope "
                 "optional (9.81, 0); rimless wheel: {\"kind\": \"rimless_wheel\", \"m\": kg, "
                 "\"l\": m, \"spokes\": integer >= 3, \"g\": m/s^2, \"slope\": rad}; "
                 "five-link robot: {\"kind\": \"five_link\", ...} with any of r0, m_h, m_t, c, "
                 "I_t, m_u, b_u, I_u, m_l, d_l, I_l, k_l, c_l, mu, g, slope "
                 "(data/models/skipper.json)")
      ->required()
      ->type_name("FILE");
  cmd.add_option("--set", args.sets,
                 "Override one model parameter, e.g. --set b=0.25 (KEY a parameter of the file's "
                 "kind: m1, m2, L, b, g, slope for a compass; m, l, spokes, g, slope for a "
                 "rimless wheel; r0, m_h, m_t, ..., slope for the five-link robot, e.g. --set "
                 "m_t=4; units as in the model file); repeatable, applied in order")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

io::ModelSpec load_model_spec(const ModelArgs& args) {
  return registry::load_model_spec(args.file, args.sets);
}

CompassParams load_model(const ModelArgs& args) {
  return load_model_spec(args).compass(args.command.empty() ? "swc" : args.command);
}

int exit_code_for(std::exception_ptr e, const CLI::App& app, std::string_view help,
                  std::string& error) {
  try {
    std::rethrow_exception(e);
  } catch (const CLI::Success& s) {
    return app.exit(s);  // --help, --help-all, --version
  } catch (const CLI::ParseError& p) {
    error = fmt::format("swc: error: {} (see {})\n", p.what(), help);
    return kExitBadInput;
  } catch (const InvalidArgument& i) {
    error = fmt::format("swc: error: {}\n", i.what());
    return kExitBadInput;
  } catch (const std::exception& x) {
    error = fmt::format("swc: internal error: {}\n", x.what());
    return kExitInternal;
  } catch (...) {
    error = "swc: internal error: unknown exception\n";
    return kExitInternal;
  }
}

void refuse_flags(const CLI::App& cmd, const std::vector<std::string>& flags, std::string_view kind,
                  std::string_view why) {
  for (const auto& f : flags)
    if (cmd.count(f) > 0)
      throw InvalidArgument(f + " is not supported for kind " + std::string(kind) + ": " +
                            std::string(why));
}

void add_loop_options(CLI::App& cmd, LoopArgs& a) {
  add_model_options(cmd, a.model);
  cmd.add_option("--controller", a.controller,
                 "Hip controller: none (passive), swc-exact (model-based output zeroing of "
                 "y = q1 + q2), swc-pd (PD of eq. 22, tau = -kp y - kd ydot)")
      ->check(CLI::IsMember({"none", "swc-exact", "swc-pd"}))
      ->capture_default_str();
  cmd.add_option("--kp", a.gains.kp, "Proportional gain [N m/rad]")->capture_default_str();
  cmd.add_option("--kd", a.gains.kd, "Derivative gain [N m s/rad]")->capture_default_str();
  cmd.add_option("--reset", a.reset,
                 "Reset at leg exchange: ideal (the mirror R of eq. 9; also spelled mirror, as "
                 "in the orbit commands) or impact (heel strike R1, eq. 16)")
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"mirror", "ideal"}}))
      ->check(CLI::IsMember({"ideal", "impact"}))
      ->capture_default_str();
  cmd.add_option("--qbar", a.qbar, "Switching angle of SWC, 0 < qbar < pi/2 [rad]")
      ->capture_default_str();
}

CompassSystemConfig loop_config(const LoopArgs& a) {
  CompassSystemConfig c;
  c.model = load_model(a.model);
  c.controller = a.controller == "none"        ? ControllerKind::None
                 : a.controller == "swc-exact" ? ControllerKind::SwcExact
                                               : ControllerKind::SwcPd;
  c.reset = a.reset == "ideal" ? ResetKind::Ideal : ResetKind::Impact;
  c.qbar = a.qbar;
  c.gains = a.gains;
  // qbar and the gains are recorded even when --controller none ignores them: keep them sane.
  require(a.qbar > 0.0 && a.qbar < std::numbers::pi / 2, "qbar", a.qbar, "0 < qbar < pi/2 [rad]");
  require_finite("kp", a.gains.kp);
  require_finite("kd", a.gains.kd);
  c.validate();
  return c;
}

void add_integration_options(CLI::App& cmd, IntegrationArgs& a, bool with_integrator,
                             const std::function<void()>& options_after_tolerances) {
  cmd.add_option("--tmax", a.tmax, "End time [s] (the run starts at t = 0)")->capture_default_str();
  if (with_integrator)
    cmd.add_option("--integrator", a.integrator,
                   "dop853 (explicit Dormand-Prince 8(5,3)) or cvodes (SUNDIALS BDF, for stiff "
                   "loops)")
        ->check(CLI::IsMember({"dop853", "cvodes"}))
        ->capture_default_str();
  cmd.add_option("--rtol", a.rtol, "Relative tolerance, 0 < rtol < 1")->capture_default_str();
  cmd.add_option("--atol", a.atol, "Absolute tolerance, > 0 [state units]")->capture_default_str();
  if (options_after_tolerances) options_after_tolerances();
  cmd.add_option("--max-events", a.max_events,
                 "Event budget; the run ends with max_events (exit 1) when it is used up")
      ->capture_default_str();
}

IntegratorOptions integration_options(const IntegrationArgs& a) {
  IntegratorOptions o;
  o.backend = a.integrator == "cvodes" ? Backend::Cvodes : Backend::Dop853;
  require(std::isfinite(a.tmax) && a.tmax > 0.0, "tmax", a.tmax, "tmax > 0 [s]");
  require(a.max_events > 0, "max-events", a.max_events, "max-events > 0");
  o.t_end = a.tmax;
  o.rtol = a.rtol;
  o.atol = a.atol;
  o.max_events = a.max_events;
  return o;
}

std::vector<double> parse_state(const std::string& text, std::string_view option,
                                const std::vector<std::string>& names) {
  const std::string opt(option);
  std::string expect;
  for (const auto& n : names) expect += (expect.empty() ? "" : ",") + n;
  std::vector<std::string_view> parts;
  std::string_view rest = text;
  while (true) {
    const auto comma = rest.find(',');
    parts.push_back(rest.substr(0, comma));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (parts.size() != names.size())
    throw InvalidArgument(opt + " '" + text + "' has " + std::to_string(parts.size()) +
                          " values: expected " + std::to_string(names.size()) +
                          " comma-separated numbers " + expect);
  std::vector<double> x(names.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    x[i] = io::parse_number(parts[i], opt + ": " + names[i]);  // io/number.h
  return x;
}

std::array<double, 4> parse_state4(const std::string& text, std::string_view option,
                                   const std::array<const char*, 4>& names) {
  const std::vector<double> v = parse_state(text, option, {names[0], names[1], names[2], names[3]});
  return {v[0], v[1], v[2], v[3]};
}

void require_sample_interval(std::string_view option, double dt, double tmax) {
  if (dt > 0.0 && !(tmax / dt <= kMaxSamples))
    require(false, option, dt,
            "dt = 0 (every step) or dt >= tmax / 1e7 = " + format_double(tmax / kMaxSamples) +
                " [s] (at most 1e7 samples)");
}

void require_passive_state(const CompassParams& P, const State4<double>& x, std::string_view what,
                           GuardsChecked which) {
  CompassSystemConfig c;
  c.model = P;
  c.controller = ControllerKind::None;
  require_initial_state(CompassSystem(c), 0.0, x, what, which);
}

namespace {

namespace fs = std::filesystem;

/// The file that `path` names: absolute, symbolic links followed (a dangling link to its target),
/// then ".", ".." and repeated separators resolved against the existing directories.
fs::path resolve_path(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = fs::path(path);
  for (int hops = 0; hops < 40; ++hops) {
    if (!fs::is_symlink(fs::symlink_status(p, ec))) break;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

/// Same resolved path, or (both exist) the same device and inode: a hard link.
bool same_file(const fs::path& a, const fs::path& b) {
  if (a == b) return true;
  std::error_code ec;
  const bool eq = fs::equivalent(a, b, ec);
  return !ec && eq;
}

}  // namespace

void require_outputs(const std::vector<FileOption>& outputs,
                     const std::vector<FileOption>& inputs) {
  std::vector<std::pair<const FileOption*, fs::path>> in, seen;
  for (const auto& f : inputs)
    if (!f.second.empty()) in.emplace_back(&f, resolve_path(f.second));
  for (const auto& f : outputs) {
    const auto& [option, path] = f;
    if (path.empty()) continue;
    const fs::path resolved = resolve_path(path);
    for (const auto& [input, p] : in)
      if (same_file(resolved, p))
        throw InvalidArgument(option + " '" + path + "' names the input " + input->first + " '" +
                              input->second +
                              "': expected an output file that is not one of the inputs");
    for (const auto& [other, p] : seen)
      if (same_file(resolved, p))
        throw InvalidArgument(option + " '" + path + "' is the same file as " + other->first +
                              " '" + other->second + "': expected distinct output files");
    io::require_writable_path(path, option);
    seen.emplace_back(&f, resolved);
  }
}

std::string shipped_data_file(const std::string& relative) {
  namespace fs = std::filesystem;
  std::vector<fs::path> places;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) places.push_back(exe.parent_path().parent_path() / "share" / "swc" / relative);
  places.push_back(fs::path(SWC_SOURCE_DATA_DIR) / relative);
  std::string looked;
  for (const auto& p : places) {
    if (fs::is_regular_file(p, ec)) return p.string();
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  throw InvalidArgument("the shipped data file " + relative + " is not at " + looked +
                        ": give the file explicitly (e.g. --model FILE)");
}

}  // namespace swc::cli
