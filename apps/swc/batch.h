// apps/swc/batch.h — `swc batch`: many closed-loop runs of the compass biped at once (SIMD across
// trajectories, all cores: swc::integrate_batch), one CSV row per trajectory.
//
// The loop and integrator flags are those of `swc simulate` (common.h). Initial states come from
// a CSV file (--x0-csv: columns q1,q2,qd1,qd2 found by header name, other columns ignored, '#'
// lines skipped) or from a grid (--grid q1=A:B:N,qd1=C:D:M: the listed coordinates take N
// evenly spaced values from A to B, the first listed varies slowest; the others come from --x0,
// default 0; --manifold sets q2 = -q1, qd2 = -qd1). Everything is validated before the one
// integrate_batch call; then the table is written (index,termination,t_final,q1,q2,qd1,qd2,
// events,steps,H0,Hc: the final state, in input order) and a one-line report with the counts per
// termination goes to stderr. Exit codes: see common.h (1 if any run failed numerically; the
// table is still written).
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <string>
#include <vector>

#include "common.h"

namespace swc::cli {

/// Adds the `batch` subcommand to app; its callback stores the exit code in *exit_code.
void add_batch_command(CLI::App& app, const Context& ctx, int* exit_code);

/// The initial states of a CSV file (see the top of this header). Throws swc::InvalidArgument
/// naming the file and line of the first malformed row or non-finite number.
std::vector<std::array<double, 4>> read_states_csv(const std::string& path);

/// The states of a grid specification "q1=A:B:N,qd1=C:D:M" around base (see the top of this
/// header); with on_manifold, q2 = -q1 and qd2 = -qd1 (q2, qd2 may then not be listed).
std::vector<std::array<double, 4>> grid_states(const std::string& spec,
                                               const std::array<double, 4>& base, bool on_manifold);

}  // namespace swc::cli
