#include <cmath>
#include <string>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

const char* to_string(Backend b) {
  return b == Backend::Dop853 ? "dop853" : "cvodes";
}

namespace {
std::string bad(const char* name, double v, const char* expected) {
  return std::string(name) + " = " + format_double(v) + " is invalid: expected " + expected;
}
}  // namespace

std::string IntegratorOptions::invalid_reason() const {
  if (!std::isfinite(t_end)) return bad("t_end", t_end, "a finite number of seconds");
  if (!(rtol > 0.0 && rtol < 1.0)) return bad("rtol", rtol, "0 < rtol < 1");
  if (!(atol > 0.0 && std::isfinite(atol))) return bad("atol", atol, "atol > 0");
  if (!(h_initial >= 0.0 && std::isfinite(h_initial)))
    return bad("h_initial", h_initial, "h_initial >= 0 [s] (0 = automatic)");
  if (!(h_max >= 0.0 && std::isfinite(h_max)))
    return bad("h_max", h_max, "h_max >= 0 [s] (0 = unbounded)");
  if (!(h_min > 0.0 && h_min < 1e-3)) return bad("h_min", h_min, "0 < h_min < 1e-3");
  if (max_steps <= 0) return bad("max_steps", double(max_steps), "max_steps > 0");
  if (max_events <= 0) return bad("max_events", max_events, "max_events > 0");
  if (!(event_time_tol > 0.0 && event_time_tol < 1e-3))
    return bad("event_time_tol", event_time_tol, "0 < event_time_tol < 1e-3 [s]");
  if (zeno_events < 2 || zeno_events > kMaxZenoEvents)
    return bad("zeno_events", zeno_events, "2 <= zeno_events <= 1024");
  if (!(zeno_window > 0.0 && std::isfinite(zeno_window)))
    return bad("zeno_window", zeno_window, "zeno_window > 0 [s]");
  if (accumulation_events != 0 && (accumulation_events < 9 || accumulation_events > kMaxZenoEvents))
    return bad("accumulation_events", accumulation_events,
               "0 (off) or 9 <= accumulation_events <= 1024");
  if (!(accumulation_ratio_tol > 0.0 && accumulation_ratio_tol < 1.0))
    return bad("accumulation_ratio_tol", accumulation_ratio_tol, "0 < accumulation_ratio_tol < 1");
  if (!(accumulation_window > 0.0 && std::isfinite(accumulation_window)))
    return bad("accumulation_window", accumulation_window, "accumulation_window > 0 [s]");
  if (!(output_dt >= 0.0 && std::isfinite(output_dt)))
    return bad("output_dt", output_dt, "output_dt >= 0 [s]");
  return {};
}

void IntegratorOptions::validate() const {
  const std::string r = invalid_reason();
  if (!r.empty()) throw InvalidArgument(r);
}

}  // namespace swc
