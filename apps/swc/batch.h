// apps/swc/batch.h — `swc batch`: many closed-loop runs of a robot at once (SIMD across
// trajectories, all cores: the kind's registry::BatchTools over swc::integrate_batch), one CSV row
// per trajectory.
//
// The loop and integrator flags are those of `swc simulate` (common.h). Initial states come from
// a CSV file (--x0-csv: columns named by the kind's state names, e.g. q1,q2,qd1,qd2 for the
// compass, found by header name, other columns ignored, '#' lines skipped) or, for a kind with a
// grid (the compass), from a grid (--grid q1=A:B:N,qd1=C:D:M: the listed coordinates take N
// evenly spaced values from A to B, the first listed varies slowest; the others come from --x0,
// default 0; --manifold puts every state on the kind's symmetric set, the compass's q2 = -q1,
// qd2 = -qd1). Everything is validated before the first run; then the table is written (index,
// termination, then the kind's columns: the compass's t_final,q1,q2,qd1,qd2,events,steps,H0,Hc
// of the final state, in input order) and a one-line report with the counts per termination goes
// to stderr. Exit codes: see common.h (1 if any run failed numerically; the table is still
// written).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common.h"
#include "swc/registry/registry.h"

namespace swc::cli {

/// Adds the `batch` subcommand to app; its callback stores the exit code in *exit_code.
void add_batch_command(CLI::App& app, const Context& ctx, int* exit_code);

/// The states of a grid specification "q1=A:B:N,qd1=C:D:M" over the state `names` around base
/// (see the top of this header); with `manifold` (a kind's BatchGrid, registry/registry.h) every
/// state is moved onto it, and the components it sets may not be listed. Throws
/// swc::InvalidArgument naming --grid.
std::vector<std::vector<double>> grid_states(const std::string& spec,
                                             const std::vector<std::string>& names,
                                             const std::vector<double>& base,
                                             const registry::BatchGrid* manifold);

}  // namespace swc::cli
