// swc/integrate/dop853_flow.h — small pieces shared by the DOP853 drivers: the value part and
// finiteness of a state on any scalar, the step cut after a non-finite trial, and the summary of
// a smooth flow map (integrate/flow_map.h).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "swc/core/error.h"
#include "swc/core/scalar.h"
#include "swc/core/validate.h"
#include "swc/hybrid/guard.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

/// How a flow map ended (ReachedTEnd on success).
struct FlowMapSummary {
  Termination termination = Termination::ReachedTEnd;
  std::string message;
  double t_reached = 0.0;  ///< t1 on success, else the time of the last accepted step
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  bool ok() const { return termination == Termination::ReachedTEnd; }
};

namespace dop853 {

/// After a trial whose result was not finite the step is cut by this factor.
inline constexpr double kNonFiniteShrink = 0.1;

/// value_of of every component.
template <class T, std::size_t N>
Vec<double, N> values(const Vec<T, N>& x) {
  Vec<double, N> v;
  for (std::size_t n = 0; n < N; ++n) v[n] = value_of(x[n]);
  return v;
}

template <class T, std::size_t N>
bool all_finite(const Vec<T, N>& x) {
  for (std::size_t n = 0; n < N; ++n)
    if (!std::isfinite(value_of(x[n]))) return false;
  return true;
}

}  // namespace dop853

}  // namespace swc
