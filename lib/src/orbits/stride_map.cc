#include "swc/orbits/stride_map.h"

#include "swc/core/error.h"

namespace swc::orbits {

const char* to_string(StrideStatus s) {
  switch (s) {
    case StrideStatus::Ok: return "ok";
    case StrideStatus::Fell: return "fell";
    case StrideStatus::NoTouchdown: return "no_touchdown";
    case StrideStatus::StepFailure: return "step_failure";
    case StrideStatus::EventTimeFailure: return "event_time_failure";
  }
  return "unknown";
}

std::string StrideOptions::invalid_reason() const {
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

void StrideOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("StrideOptions: " + why);
}

}  // namespace swc::orbits
