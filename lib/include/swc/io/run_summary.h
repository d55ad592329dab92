// swc/io/run_summary.h — the JSON summary of one compass run.
//
//   {
//     "swc_version": "0.1.0", "command": "swc simulate ...",
//     "termination": "reached_t_end", "physical": true, "message": "...",
//     "t0": 0, "t_final": 5, "x_final": [q1, q2, qd1, qd2], "z_final": [q1, q2, p1, p2],
//     "x0": [...], "z0": [...],
//     "counts": {"steps", "rejected_steps", "rhs_evaluations", "samples", "events", "resets",
//                "impacts", "impacts_without_liftoff", "events_by_guard": {"exchange+": 9, ...}},
//     "model": {"m1", "m2", "L", "b", "g", "slope"},
//     "controller": "swc-pd", "reset": "impact", "qbar": 0.3, "kp": 400, "kd": 40,
//     "integrator": {"backend", "t_end", "rtol", "atol", "h_initial", "h_max", "h_min",
//                    "max_steps", "max_events", "event_time_tol", "zeno_events", "zeno_window",
//                    "output_dt"},
//     "outputs": {"trajectory": "out.csv", ...}
//   }
// termination is to_string(Termination); physical is HybridRunResult::physical(). Numbers
// round-trip; a non-finite number is written as null (JSON has no nan).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "swc/hybrid/compass_system.h"
#include "swc/integrate/hybrid_run.h"

namespace swc::io {

struct RunContext {
  std::string command_line;
  double t0 = 0.0;
  std::array<double, 4> x0{};                                ///< initial state, velocity form
  std::vector<std::pair<std::string, std::string>> outputs;  ///< e.g. {"trajectory", "out.csv"}
};

/// The summary as pretty-printed JSON text (ends with a newline).
std::string run_summary_json(const CompassSystem& sys, const IntegratorOptions& opt,
                             const HybridRunResult<4>& r, const RunContext& ctx);

}  // namespace swc::io
