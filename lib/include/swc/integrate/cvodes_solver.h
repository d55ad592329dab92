// swc/integrate/cvodes_solver.h — CVODES configurations of a hybrid run: the linear multistep
// family and the iteration that solves each step's corrector equation.
//
//   IntegratorOptions opt;  opt.t_end = 3.0;  opt.rtol = 1e-10;  opt.atol = 1e-12;
//   HybridRunResult<4> r = swc::integrate_cvodes(sys, 0.0, x0, opt,
//                                                {CvodesMethod::Adams,
//                                                CvodesIteration::FixedPoint});
//
// integrate_cvodes(sys, t0, x0, opt) of integrate/cvodes.h is the configuration {Bdf, Newton}.
// Every configuration is the same hybrid run (the one CVODES event loop, the same event rules,
// budgets, terminations and counters, integrate/cvodes.h); only the flow between events differs:
//   method    CvodesMethod::Bdf: BDF of orders 1..5 (CV_BDF), for stiff flows;
//             CvodesMethod::Adams: Adams–Moulton of orders 1..12 (CV_ADAMS), for non-stiff ones.
//   iteration CvodesIteration::Newton: Newton iteration with a dense SUNMatrix, the dense direct
//             SUNLinearSolver and the exact Jacobian df/dx from a ceres::Jet pass through the
//             system's rhs; CvodesIteration::FixedPoint: fixed-point (functional) iteration,
//             SUNNonlinSol_FixedPoint without acceleration, no Jacobian and no linear solve (the
//             usual choice for a non-stiff flow with Adams; it converges only while h |df/dx| is
//             small, so a stiff flow takes tiny steps). rhs_evaluations counts every call of f.
// The sensitivity routes (integrate_cvodes_sensitivity, orbits/section_sensitivity.h) always use
// Newton.
#pragma once

#include <array>

#include "swc/integrate/cvodes.h"

namespace swc {

/// How the corrector equation of each step is solved (see the top of this header).
enum class CvodesIteration { Newton, FixedPoint };
const char* to_string(CvodesMethod m);     ///< "bdf", "adams"
const char* to_string(CvodesIteration i);  ///< "newton", "fixed_point"

/// The CVODES configuration of a hybrid run.
struct CvodesSolver {
  CvodesMethod method = CvodesMethod::Bdf;
  CvodesIteration iteration = CvodesIteration::Newton;
};

namespace cvodes_detail {
/// The backend with a configuration (lib/src/integrate/cvodes_event_loop.cc).
RunResult run(const ErasedSystem& sys, double t0, const double* x0, const IntegratorOptions& opt,
              const CvodesSolver& solver);
}  // namespace cvodes_detail

/// A hybrid run of sys from (t0, x0) to opt.t_end with CVODES configured by `solver`.
template <class Sys>
HybridRunResult<Sys::kDim> integrate_cvodes(const Sys& sys, double t0,
                                            const std::array<double, Sys::kDim>& x0,
                                            const IntegratorOptions& opt,
                                            const CvodesSolver& solver) {
  return cvodes_detail::typed_run<Sys::kDim>(
      cvodes_detail::run(erase(sys), t0, x0.data(), opt, solver));
}

}  // namespace swc
