#include "common.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/model_file.h"
#include "swc/io/number.h"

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
  cmd.add_option("--model", args.file,
                 "Model file (JSON): {\"m1\": kg, \"m2\": kg, \"L\": m, \"b\": m, \"g\": m/s^2, "
                 "\"slope\": rad}; g and slope are optional (9.81, 0)")
      ->required()
      ->type_name("FILE");
  cmd.add_option("--set", args.sets,
                 "Override one model parameter, e.g. --set b=0.25 (KEY one of m1, m2, L, b, g, "
                 "slope; units as in the model file); repeatable, applied in order")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

CompassParams load_model(const ModelArgs& args) {
  return io::load_model(args.file, args.sets);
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
                 "Reset at leg exchange: ideal (mirror R, eq. 9) or impact (heel strike R1, "
                 "eq. 16)")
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

std::array<double, 4> parse_state4(const std::string& text, std::string_view option,
                                   const std::array<const char*, 4>& names) {
  const std::string opt(option);
  const std::string expect =
      std::string(names[0]) + "," + names[1] + "," + names[2] + "," + names[3];
  std::vector<std::string_view> parts;
  std::string_view rest = text;
  while (true) {
    const auto comma = rest.find(',');
    parts.push_back(rest.substr(0, comma));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (parts.size() != 4)
    throw InvalidArgument(opt + " '" + text + "' has " + std::to_string(parts.size()) +
                          " values: expected 4 comma-separated numbers " + expect);
  std::array<double, 4> x{};
  for (int i = 0; i < 4; ++i) x[i] = io::parse_number(parts[i], opt + ": " + names[i]);
  return x;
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

}  // namespace swc::cli
