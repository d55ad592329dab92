#include "swc/core/validate.h"

#include <charconv>
#include <cmath>

#include "swc/core/error.h"

namespace swc {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that round-trips
  return std::string(buf, r.ptr);
}

void require(bool ok, std::string_view name, double value, std::string_view expected) {
  if (ok) return;
  throw InvalidArgument(std::string(name) + " = " + format_double(value) +
                        " is invalid: expected " + std::string(expected));
}

void require_finite(std::string_view name, double v) {
  require(std::isfinite(v), name, v, "a finite number");
}

}  // namespace swc
