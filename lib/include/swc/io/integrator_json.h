// swc/io/integrator_json.h — the integrator options of a run as the JSON object every summary
// carries under "integrator" (backend, t_end, tolerances, step bounds, budgets, event and Zeno
// settings, output_dt; non-finite numbers as null), written once for every kind's summary.
#pragma once

#include <nlohmann/json.hpp>

#include "swc/integrate/hybrid_run.h"

namespace swc::io {

/// The object, keys in the order above.
nlohmann::ordered_json integrator_json(const IntegratorOptions& options);

}  // namespace swc::io
