// swc/integrate/integrate.h — one entry point for the scalar hybrid integrators.
//
//   CompassSystem sys(config);
//   IntegratorOptions opt;  opt.t_end = 5.0;  opt.backend = Backend::Dop853;
//   HybridRunResult<4> r = swc::integrate(sys, 0.0, x0, opt);
//   if (r.termination != Termination::ReachedTEnd) ...;
//
// Backends: Backend::Dop853 (explicit 8(5,3) Dormand–Prince with 7th-order dense output, our own)
// and Backend::Cvodes (SUNDIALS CVODES, BDF with dense Newton, for stiff closed loops). Both
// follow the event semantics of integrate/event_rules.h. Options are validated here
// (throws swc::InvalidArgument).
#pragma once

#include <array>

#include "swc/integrate/cvodes.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

template <class Sys>
HybridRunResult<Sys::kDim> integrate(const Sys& sys, double t0,
                                     const std::array<double, Sys::kDim>& x0,
                                     const IntegratorOptions& opt) {
  opt.validate();
  if (opt.backend == Backend::Cvodes) return integrate_cvodes(sys, t0, x0, opt);
  return integrate_dop853(sys, t0, x0, opt);
}

}  // namespace swc
