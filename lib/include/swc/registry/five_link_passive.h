// swc/registry/five_link_passive.h — the passive five-link robot's simulate and batch for its
// registration (kinds/five_link.cc): one run as an io::RunRecord with the kind's columns (after
// the state E = T + V_g + V_s and the stance foot's reaction fn, ft; in the events E before and
// after and the heel strike's impulses, friction-cone flag, trailing foot speed and lift-off),
// its counts and report clause, and the batch tools of `swc batch`.
#pragma once

#include <string>
#include <vector>

#include "swc/integrate/hybrid_run.h"
#include "swc/io/model_file.h"
#include "swc/io/run_record.h"
#include "swc/registry/registry.h"

namespace swc::registry::five_link_passive {

/// One passive run from x0 = (q1..q5, qd1..qd5); validates x0 (throws swc::InvalidArgument naming
/// `what`) before integrating.
io::RunRecord simulate(const io::ModelSpec& spec, const std::vector<double>& x0,
                       const IntegratorOptions& options, const std::string& what);
/// `swc batch --x0-csv` for the passive robot.
BatchTools batch_tools();

}  // namespace swc::registry::five_link_passive
