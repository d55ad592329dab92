#include "common.h"

#include <charconv>
#include <cmath>
#include <filesystem>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/atomic_file.h"
#include "swc/io/model_file.h"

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
  for (int i = 0; i < 4; ++i) {
    std::string_view s = parts[i];
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x[i]);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      throw InvalidArgument(opt + ": " + names[i] + " = '" + std::string(parts[i]) +
                            "' is invalid: expected a finite number");
    require_finite(opt + " " + names[i], x[i]);
  }
  return x;
}

void require_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, fs::path>> seen;
  for (const auto& [option, path] : outputs) {
    if (path.empty()) continue;
    io::require_writable_path(path, option);
    std::error_code ec;
    const fs::path absolute = fs::absolute(path);
    fs::path canonical = fs::weakly_canonical(absolute, ec);
    if (ec) canonical = absolute.lexically_normal();
    for (const auto& [other, p] : seen)
      if (p == canonical)
        throw InvalidArgument(option + " '" + path + "' is the same file as " + other +
                              ": expected distinct output files");
    seen.emplace_back(option, canonical);
  }
}

}  // namespace swc::cli
