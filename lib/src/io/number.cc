#include "swc/io/number.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <system_error>

#include "swc/core/error.h"

namespace swc::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
  return true;
}

}  // namespace

std::optional<double> to_double(std::string_view text, bool allow_nonfinite) {
  std::string_view s = trim(text);
  bool negative = false;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  if (s.empty() || s.front() == '+' || s.front() == '-') return std::nullopt;
  if (iequals(s, "nan") || iequals(s, "inf") || iequals(s, "infinity")) {
    if (!allow_nonfinite) return std::nullopt;
    const double v = iequals(s, "nan") ? std::numeric_limits<double>::quiet_NaN()
                                       : std::numeric_limits<double>::infinity();
    return negative ? -v : v;
  }
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (end != s.data() + s.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports both overflow and underflow; only an overflow is refused.
    const std::string copy(s);
    const double strtod_v = std::strtod(copy.c_str(), nullptr);
    if (std::isinf(strtod_v)) return std::nullopt;
    v = strtod_v;
  } else if (ec != std::errc()) {
    return std::nullopt;
  }
  if (!std::isfinite(v)) return std::nullopt;
  return negative ? -v : v;
}

double parse_number(std::string_view text, std::string_view what, std::string_view expected) {
  if (const auto v = to_double(text)) return *v;
  throw InvalidArgument(std::string(what) + " = '" + std::string(text) + "' is invalid: expected " +
                        std::string(expected));
}

long parse_count(std::string_view text, std::string_view what, long lo, long hi) {
  const auto v = to_double(text);
  if (!v || *v != std::floor(*v) || *v < static_cast<double>(lo) || *v > static_cast<double>(hi))
    throw InvalidArgument(std::string(what) + " = '" + std::string(text) +
                          "' is invalid: expected an integer " + std::to_string(lo) +
                          " <= n <= " + std::to_string(hi));
  return static_cast<long>(*v);
}

}  // namespace swc::io
