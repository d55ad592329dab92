// CVODES forward sensitivities of the compass's stride maps on the generic route
// (section_jacobian_cvodes of orbits/section_sensitivity.h on the passive CompassSystem, taken to
// the canonical chart) against the Jet derivative of the same stride map through DOP853 (an
// independent integrator and derivative route), on a symmetric orbit of F∘R and on the passive
// compass gait on a 3 degree slope (F∘R1); their multipliers (return_map_floquet, method Cvodes,
// in the canonical chart) against the saltation route; failure statuses and option checks.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <vector>

#include "common/compass_orbits.h"
#include "swc/core/error.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/section_sensitivity.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::orbits {
namespace {

using J4 = ceres::Jet<double, 4>;
using testing::canonical_stride;
using testing::canonical_stride_jacobian;
using testing::passive_compass;

// data/models/compass_slope.json: m1 10, m2 5, L 1, b 0.5, g 9.81, slope 3 degrees.
CompassParams slope_model() {
  return CompassParams{10.0, 5.0, 1.0, 0.5, 9.81, 3.0 * std::numbers::pi / 180.0};
}

// The passive gait's touchdown state z* (before R1), solved from a post-impact guess.
State4<double> slope_gait(const CompassParams& P) {
  const State4<double> post{P.slope - 0.25, P.slope + 0.25, 1.0, 0.0};
  const SectionResult<double, 4> f =
      canonical_stride(passive_compass(P, ResetKind::None), compass::to_canonical(P, post));
  EXPECT_TRUE(f.ok()) << f.message;
  const FixedPointSummary<4> s =
      testing::canonical_fixed_point(passive_compass(P, ResetKind::Impact), f.x, {});
  EXPECT_TRUE(s.converged()) << to_string(s.status) << " " << s.message;
  return s.x;
}

// A point of Fix(F∘R) of the Fig. 3 model (level ground): the touchdown after a Fix(R) start.
State4<double> symmetric_point(const CompassParams& P) {
  const State4<double> w = compass::to_canonical(P, State4<double>{0.0, 0.0, 0.75, -5.5});
  return canonical_stride(passive_compass(P, ResetKind::None), w).x;
}

/// D f(x) of a map State4 -> State4 from one Jet run.
template <class Fn>
Eigen::Matrix4d jacobian4(const Fn& fn, const State4<double>& x) {
  State4<J4> xj;
  for (int k = 0; k < 4; ++k) xj[k] = J4(x[k], k);
  const State4<J4> y = fn(xj);
  Eigen::Matrix4d J;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) J(i, j) = y[i].v[j];
  return J;
}

/// The CVODES route in the canonical chart: the return map of the touchdown guard and its
/// Jacobian dP/dx by section_jacobian_cvodes at x = to_velocity(z), taken to canonical
/// coordinates by the chain rule, dS/dz = D to_canonical(P(x)) dP/dx D to_velocity(z).
struct CanonicalSensitivity {
  EventJacobianResult<4> r;  ///< the velocity-form result
  State4<double> z{};        ///< S(z), canonical
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();
  bool ok() const { return r.ok(); }
  std::string message;
};
CanonicalSensitivity canonical_jacobian_cvodes(const CompassSystem& sys, const State4<double>& z,
                                               int k, const SensitivityOptions& o) {
  const CompassCanonicalChart chart;
  CanonicalSensitivity c;
  c.r = section_jacobian_cvodes(sys, chart.to_state(sys, z), 0, k, o);
  c.message = c.r.message;
  c.z = chart.to_chart(sys, c.r.x);
  if (c.r.ok())
    c.jacobian = jacobian4([&](const auto& x) { return chart.to_chart(sys, x); }, c.r.x) *
                 c.r.jacobian * jacobian4([&](const auto& y) { return chart.to_state(sys, y); }, z);
  return c;
}

FloquetOptions with(FloquetMethod m) {
  FloquetOptions o;
  o.method = m;
  return o;
}

std::string diff(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  std::ostringstream s;
  s.precision(10);
  s << "cvodes:\n" << a << "\njet:\n" << b << "\ndifference:\n" << (a - b);
  return s.str();
}

double max_abs(const Eigen::Matrix4d& m) {
  return m.cwiseAbs().maxCoeff();
}

struct Case {
  const char* name;
  CompassParams P;
  State4<double> z;
  ResetKind pre;
};

std::vector<Case> cases() {
  const CompassParams fig3{};  // m1 2, m2 1.2, L 0.4, b 0.2, level
  const CompassParams sl = slope_model();
  return {{"symmetric F∘R (Fig. 3 model)", fig3, symmetric_point(fig3), ResetKind::Ideal},
          {"passive gait F∘R1, 3 degree slope", sl, slope_gait(sl), ResetKind::Impact}};
}

TEST(StrideSensitivity, JacobianAgreesWithJetStrideMap) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const CompassSystem sys = passive_compass(c.P, c.pre);
    const CanonicalSensitivity r = canonical_jacobian_cvodes(sys, c.z, 1, SensitivityOptions{});
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::Matrix4d J = canonical_stride_jacobian(sys, c.z);
    const double e = max_abs(r.jacobian - J) / std::max(1.0, max_abs(J));
    std::printf("  %s: max |J_cvodes - J_jet| / max(1, |J|) = %.3e (|J| = %.3g), %ld steps\n",
                c.name, e, max_abs(J), r.r.steps);
    EXPECT_LT(e, 1e-7) << diff(r.jacobian, J);
    // The end state and flow time agree with the stride map (DOP853 at 1e-13).
    const SectionResult<double, 4> s = canonical_stride(sys, c.z);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.z[i], s.x[i], 1e-8) << i;
    EXPECT_NEAR(r.r.period, s.period, 1e-9);
    // The trivial structure: S maps into the guard, so (1, 1, 0, 0) J = 0 for every route.
    EXPECT_LT((Eigen::RowVector4d(1, 1, 0, 0) * r.jacobian).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(StrideSensitivity, TwoStridesAgreeWithJet) {
  const CompassParams P = slope_model();
  const CompassSystem sys = passive_compass(P, ResetKind::Impact);
  const State4<double> z = slope_gait(P);
  const CanonicalSensitivity r = canonical_jacobian_cvodes(sys, z, 2, {});
  ASSERT_TRUE(r.ok()) << r.message;
  const Eigen::Matrix4d J = canonical_stride_jacobian(sys, z, 2);
  EXPECT_LT(max_abs(r.jacobian - J) / std::max(1.0, max_abs(J)), 1e-7) << diff(r.jacobian, J);
  const CanonicalSensitivity r1 = canonical_jacobian_cvodes(sys, z, 1, {});
  // At the fixed point the two-stride Jacobian is the square of the one-stride one.
  EXPECT_LT(max_abs(r.jacobian - r1.jacobian * r1.jacobian), 1e-7);
}

TEST(StrideSensitivity, MultipliersAgreeWithSaltation) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const CompassSystem sys = passive_compass(c.P, c.pre);
    const FloquetResult s =
        return_map_floquet(sys, c.z, 0, 1, with(FloquetMethod::Saltation), CompassCanonicalChart{});
    ASSERT_TRUE(s.ok) << s.status_text() << " " << s.message;
    const FloquetResult v =
        return_map_floquet(sys, c.z, 0, 1, with(FloquetMethod::Cvodes), CompassCanonicalChart{});
    ASSERT_TRUE(v.ok) << v.status_text() << " " << v.message;
    EXPECT_EQ(v.method, FloquetMethod::Cvodes);
    ASSERT_EQ(v.multipliers.size(), s.multipliers.size());
    // Nearest-neighbour matching (equal moduli may be ordered differently).
    std::vector<bool> used(4, false);
    double worst = 0.0;
    for (const auto& l : v.multipliers) {
      int best = -1;
      for (int j = 0; j < 4; ++j)
        if (!used[j] &&
            (best < 0 || std::abs(s.multipliers[j] - l) < std::abs(s.multipliers[best] - l)))
          best = j;
      used[best] = true;
      worst = std::max(worst, std::abs(s.multipliers[best] - l));
    }
    std::printf("  %s: max |lambda_cvodes - lambda_saltation| = %.3e, certificate %.2e, %s\n",
                c.name, worst, v.certificate, to_string(v.classification));
    EXPECT_LT(worst, 1e-7);
    EXPECT_EQ(v.classification, s.classification);
    EXPECT_EQ(v.conservative, s.conservative);
    EXPECT_LT(v.section_trivial, 1e-8);
  }
}

TEST(StrideSensitivity, SlopeGaitIsStableWithComplexPair) {
  // Independent of the routes: the gait's largest multiplier is inside the unit circle (the
  // passive compass gait on 3 degrees is stable, Goswami et al. 1998), and it is the period-1
  // gait with post-impact state (-0.2187, 0.3234, 1.0924, 0.3774) reported there (their angles
  // (theta_ns, theta_s) = (0.3234, -0.2187), rates (-0.3772, -1.0918) in their sign convention).
  const CompassParams P = slope_model();
  const State4<double> z = slope_gait(P);
  const State4<double> x = compass::impact_reset(P, compass::to_velocity(P, z));
  EXPECT_NEAR(x[0], -0.2187, 1e-4);
  EXPECT_NEAR(x[1], 0.3234, 1e-4);
  EXPECT_NEAR(x[2], 1.0924, 1e-3);
  EXPECT_NEAR(x[3], 0.3772, 1e-3);
  const FloquetResult v = return_map_floquet(passive_compass(P, ResetKind::Impact), z, 0, 1,
                                             with(FloquetMethod::Cvodes), CompassCanonicalChart{});
  ASSERT_TRUE(v.ok) << v.status_text();
  EXPECT_EQ(v.classification, FloquetClass::Stable);
  EXPECT_LT(std::abs(v.multipliers[0]), 1.0);
}

TEST(StrideSensitivity, FailuresAreStatuses) {
  const CompassParams P = slope_model();
  const CompassSystem sys = passive_compass(P, ResetKind::Impact);
  const State4<double> z = slope_gait(P);
  SensitivityOptions o;
  o.t_max = 0.01;
  const CanonicalSensitivity r = canonical_jacobian_cvodes(sys, z, 1, o);
  EXPECT_EQ(r.r.status, SensitivityStatus::NoEvent) << r.message;
  EXPECT_FALSE(r.message.empty());
  // Falling: standing still with both legs together, leaning far back.
  const State4<double> lean = compass::to_canonical(P, State4<double>{-1.2, -1.2, 0.0, 0.0});
  const CanonicalSensitivity f =
      canonical_jacobian_cvodes(passive_compass(P, ResetKind::None), lean, 1, {});
  EXPECT_EQ(f.r.status, SensitivityStatus::Terminal) << to_string(f.r.status) << " " << f.message;
  // A point that is not a fixed point: the Floquet route reports not_closed.
  State4<double> zz = z;
  zz[2] += 1e-3;
  const FloquetResult nc =
      return_map_floquet(sys, zz, 0, 1, with(FloquetMethod::Cvodes), CompassCanonicalChart{});
  EXPECT_FALSE(nc.ok);
  EXPECT_EQ(nc.status, FloquetStatus::NotClosed);
}

TEST(StrideSensitivity, BadInputThrows) {
  const CompassParams P = slope_model();
  const CompassSystem sys = passive_compass(P, ResetKind::Impact);
  const State4<double> z = slope_gait(P);
  SensitivityOptions o;
  o.rtol = 0.0;
  EXPECT_THROW(canonical_jacobian_cvodes(sys, z, 1, o), InvalidArgument);
  EXPECT_THROW(canonical_jacobian_cvodes(sys, z, 0, {}), InvalidArgument);
  State4<double> bad = z;
  bad[1] = NAN;
  EXPECT_THROW(canonical_jacobian_cvodes(sys, bad, 1, {}), InvalidArgument);
  CompassParams Q = P;
  Q.m1 = -1.0;
  EXPECT_THROW(passive_compass(Q, ResetKind::Impact), InvalidArgument);
}

// F∘R is an involution near a symmetric fixed point (R∘F = F^-1∘R, symmetric_surface.h): on the
// guard's tangent space its Jacobian squares to the identity, so its multipliers are +-1. Checked
// with the Jet and the CVODES Jacobians.
TEST(SymmetricMultipliers, FRIsAnInvolution) {
  const CompassParams P{};
  const State4<double> z = symmetric_point(P);
  Eigen::Matrix<double, 4, 3> E;  // a basis of the guard's tangent space (dq1 + dq2 = 0)
  E << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 1;
  const CompassSystem sys = passive_compass(P, ResetKind::Ideal);
  const Eigen::Matrix4d Jj = canonical_stride_jacobian(sys, z);
  const CanonicalSensitivity c = canonical_jacobian_cvodes(sys, z, 1, {});
  ASSERT_TRUE(c.ok()) << c.message;
  const double dj = (Jj * Jj * E - E).cwiseAbs().maxCoeff();
  const double dc = (c.jacobian * c.jacobian * E - E).cwiseAbs().maxCoeff();
  std::printf("  max |J^2 E - E|: jet %.3e, cvodes %.3e (|J| = %.3g)\n", dj, dc, max_abs(Jj));
  EXPECT_LT(dj, 1e-9);
  EXPECT_LT(dc, 1e-9);
}

// The surface's multiplier columns: every converged grid point of a small Fig. 3 surface has its
// three section multipliers at +1, +1, -1 (to 1e-8), class parabolic; none inside the circle.
TEST(SymmetricMultipliers, SurfacePointsAreParabolic) {
  SurfaceOptions o;
  o.scan_n1 = 41;
  o.scan_n2 = 81;
  o.n_q1 = 4;
  o.n_family = 5;
  o.n_cross_checks = 2;
  o.threads = 1;
  const SurfaceResult r = symmetric_surface(CompassParams{}, o);
  ASSERT_GE(r.grid_converged, 8);  // of 20 (the CLI test: >= 10)
  EXPECT_EQ(r.floquet_ok, r.grid_converged);
  EXPECT_EQ(r.n_parabolic, r.grid_converged);
  EXPECT_EQ(r.n_inside, 0);
  EXPECT_LT(r.max_unit_defect, 1e-8);
  for (const SurfacePoint& s : r.grid) {
    if (!s.converged) {
      EXPECT_EQ(s.floquet_status, FloquetStatus::NotComputed);
      EXPECT_TRUE(std::isnan(s.lambda[0].real()));
      continue;
    }
    ASSERT_EQ(s.floquet_status, FloquetStatus::Ok);
    int minus = 0, plus = 0;
    for (const auto& l : s.lambda) {
      if (std::abs(l + 1.0) < 1e-8) ++minus;
      if (std::abs(l - 1.0) < 1e-8) ++plus;
    }
    EXPECT_EQ(minus, 1) << s.lambda[0] << s.lambda[1] << s.lambda[2];
    EXPECT_EQ(plus, 2);
    EXPECT_EQ(s.classification, FloquetClass::Parabolic);
    EXPECT_LT(s.certificate, 1e-8);
  }
  for (const SurfacePoint& s : r.cross_shoot)
    EXPECT_EQ(s.floquet_status, FloquetStatus::NotComputed);
}

}  // namespace
}  // namespace swc::orbits
