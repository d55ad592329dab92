#include "swc/core/validate.h"

#include <cmath>
#include <cstdio>

#include "swc/core/error.h"

namespace swc {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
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
