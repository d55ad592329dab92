// swc/orbits/stride_sensitivity.h — the Jacobian of the stride map S = (F∘pre)^k by CVODES
// forward sensitivity analysis: an independent route to dS/dz (orbits/stride_map.h gets it from
// ceres::Jet through DOP853; orbits/floquet.h from the saltation matrices).
//
// A thin compass wrapper over the generic CVODES route of orbits/section_sensitivity.h (one CVODES
// event loop for runs and sensitivities). Per stride, with z canonical (q1, q2, p1, p2) and
// x = (q1, q2, qd1, qd2) the velocity form:
//   x0 = pre(v(z)),                 v = compass::to_velocity, pre = R (eq. 9), R1 (eq. 16) or id,
//   x* = the first event of the passive CompassSystem (hybrid/compass_system.h, controller None)
//        from x0, with the touchdown guard just reset (rule 2): touchdown g = q1 + q2 - 2 slope
//        (Rising; crossings with q1 - q2 <= 0 are skipped, as in stride_map) or the fall (Fell),
// and event_jacobian_cvodes gives dx*/dx0 = S - f (grad g . S) / (grad g . f) (the event-time
// correction; S = dx/dx0 integrated by CVODES, Adams, with S in the error test). The stride's
// Jacobian in canonical form is
//   dS_stride/dz = Dc(x*) (dx*/dx0) Dpre(v(z)) Dv(z),     c = compass::to_canonical,
// with Dc, Dpre, Dv from Jets. The k strides' Jacobians are multiplied in order. t_max and
// max_steps (accepted + rejected) are per stride.
//
// Accuracy. CVODES' local error control on x and S with rtol = atol = 1e-12 gives dS/dz to about
// 1e-8..1e-7 (tolerance-limited, unlike the Jet route whose derivative is exact for the computed
// map); the end state agrees with stride_map to about the same.
//
//   SensitivityOptions o;                               // rtol = atol = 1e-12
//   SensitivityResult r = stride_jacobian_cvodes(P, z, StrideReset::Impact, 1, o);
//   if (r.ok()) use(r.jacobian);                        // d(F∘R1)/dz at z, 4 x 4
//
// The CVODES Floquet route. stride_floquet_cvodes analyses this Jacobian exactly as
// orbits/floquet.h does for its Jet and CentralDifference routes: eigenvalues of the formed 4x4 J
// (Eigen), sorted by decreasing modulus; the trivial 0 is the one whose eigenvector has the
// largest component along grad g; for conservative orbits (Mirror on level ground) lambda_E
// carries the largest part of dH0/dz in the left eigenbasis (|dH0 . v_i| |u_i|, as floquet.cc)
// and the other two give pair_defect |lambda_a lambda_b + 1|; certificate, exponents and
// classification as in floquet.h. FloquetResult::method stays at its default (the enum has no
// CVODES value): callers label the route themselves.
#pragma once

#include <Eigen/Core>
#include <string>

#include "swc/models/compass.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/section_sensitivity.h"
#include "swc/orbits/stride_map.h"

namespace swc::orbits {

struct SensitivityResult {
  StrideStatus status = StrideStatus::Ok;
  std::string message;  ///< empty when ok
  State4<double> z{};   ///< S(z), canonical (the last state reached on failure)
  double period = 0.0;  ///< total flow time [s]
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();  ///< dS/dz (canonical), valid when ok()
  long steps = 0;                                      ///< accepted CVODES steps, all strides
  long rhs_evals = 0;                                  ///< f evaluations (state and Newton)
  long sens_rhs_evals = 0;                             ///< sensitivity right-hand side evaluations
  int skipped_crossings = 0;  ///< rising crossings with q1 - q2 <= 0 skipped
  bool ok() const { return status == StrideStatus::Ok; }
};

/// dS/dz of S = (F∘pre)^k at z (see the top of this header). k >= 1.
/// @throws swc::InvalidArgument for invalid options, model, k < 1 or a non-finite z;
/// swc::InternalError when a SUNDIALS set-up call fails. Integration failures are a status.
SensitivityResult stride_jacobian_cvodes(const CompassParams& P, const State4<double>& z,
                                         StrideReset pre, int k, const SensitivityOptions& opt);

/// The Floquet analysis of the period-k orbit through z (before the reset, as in floquet.h) from
/// the CVODES Jacobian. Uses fo.unit_tol, fo.closure_tol and fo.map (closure check with
/// stride_map); failures give ok = false with status "stride_<status>", "not_closed",
/// "cvodes_<status>" or "non_finite".
/// @throws swc::InvalidArgument for invalid options, model, k < 1 or a non-finite z.
FloquetResult stride_floquet_cvodes(const CompassParams& P, const State4<double>& z,
                                    StrideReset pre, int k, const FloquetOptions& fo,
                                    const SensitivityOptions& so);

}  // namespace swc::orbits
