#include "swc/orbits/map_options.h"

#include <cmath>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::orbits {

std::string MapOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (!(rtol > 0.0 && rtol < 1.0)) return bad("rtol", rtol, "0 < rtol < 1");
  if (!(atol > 0.0 && std::isfinite(atol))) return bad("atol", atol, "atol > 0");
  if (!(t_max > 0.0 && std::isfinite(t_max))) return bad("t_max", t_max, "t_max > 0 [s]");
  if (!(max_steps > 0)) return bad("max_steps", static_cast<double>(max_steps), "max_steps > 0");
  if (!(event_time_tol > 0.0 && std::isfinite(event_time_tol)))
    return bad("event_time_tol", event_time_tol, "event_time_tol > 0 [s]");
  if (!(h_min > 0.0 && h_min < 1.0)) return bad("h_min", h_min, "0 < h_min < 1");
  return {};
}

void MapOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("MapOptions: " + why);
}

}  // namespace swc::orbits
