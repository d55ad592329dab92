// CVODES forward sensitivities of the stride map (orbits/stride_sensitivity.h) against the Jet
// derivative of stride_map (an independent integrator and derivative route), on a symmetric orbit
// of F∘R and on the passive compass gait on a 3 degree slope (F∘R1); their multipliers against
// the saltation route of orbits/floquet.h; failure statuses and option checks.
#include "swc/orbits/stride_sensitivity.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/shooting.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::orbits {
namespace {

using J4 = ceres::Jet<double, 4>;

// data/models/compass_slope.json: m1 10, m2 5, L 1, b 0.5, g 9.81, slope 3 degrees.
CompassParams slope_model() {
  return CompassParams{10.0, 5.0, 1.0, 0.5, 9.81, 3.0 * std::numbers::pi / 180.0};
}

// The passive gait's touchdown state z* (before R1), solved from a post-impact guess.
State4<double> slope_gait(const CompassParams& P) {
  const State4<double> post{P.slope - 0.25, P.slope + 0.25, 1.0, 0.0};
  const StrideResult<double> f = stride_F(P, compass::to_canonical(P, post), StrideOptions{});
  EXPECT_TRUE(f.ok()) << f.message;
  ShootingOptions o;
  o.reset = StrideReset::Impact;
  o.free = {true, true, true, true};
  const ShootingSummary s = solve_fixed_point(P, f.z, o);
  EXPECT_TRUE(s.converged) << s.status_text() << " " << s.message;
  return s.z;
}

// A point of Fix(F∘R) of the Fig. 3 model (level ground): the touchdown after a Fix(R) start.
State4<double> symmetric_point(const CompassParams& P) {
  const State4<double> w = compass::to_canonical(P, State4<double>{0.0, 0.0, 0.75, -5.5});
  return stride_F(P, w, StrideOptions{}).z;
}

Eigen::Matrix4d jet_jacobian(const CompassParams& P, const State4<double>& z, StrideReset pre,
                             int k) {
  State4<J4> zj;
  for (int i = 0; i < 4; ++i) zj[i] = J4(z[i], i);
  const StrideResult<J4> r = stride_map(P, zj, pre, StrideOptions{}, k);
  EXPECT_TRUE(r.ok()) << r.message;
  Eigen::Matrix4d J;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) J(i, j) = r.z[i].v[j];
  return J;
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
  StrideReset pre;
};

std::vector<Case> cases() {
  const CompassParams fig3{};  // m1 2, m2 1.2, L 0.4, b 0.2, level
  const CompassParams sl = slope_model();
  return {{"symmetric F∘R (Fig. 3 model)", fig3, symmetric_point(fig3), StrideReset::Mirror},
          {"passive gait F∘R1, 3 degree slope", sl, slope_gait(sl), StrideReset::Impact}};
}

TEST(StrideSensitivity, JacobianAgreesWithJetStrideMap) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const SensitivityResult r = stride_jacobian_cvodes(c.P, c.z, c.pre, 1, SensitivityOptions{});
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::Matrix4d J = jet_jacobian(c.P, c.z, c.pre, 1);
    const double e = max_abs(r.jacobian - J) / std::max(1.0, max_abs(J));
    std::printf("  %s: max |J_cvodes - J_jet| / max(1, |J|) = %.3e (|J| = %.3g), %ld steps\n",
                c.name, e, max_abs(J), r.steps);
    EXPECT_LT(e, 1e-7) << diff(r.jacobian, J);
    // The end state and flow time agree with stride_map (DOP853 at 1e-13).
    const StrideResult<double> s = stride_map(c.P, c.z, c.pre, StrideOptions{}, 1);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.z[i], s.z[i], 1e-8) << i;
    EXPECT_NEAR(r.period, s.period, 1e-9);
    // The trivial structure: S maps into the guard, so (1, 1, 0, 0) J = 0 for every route.
    EXPECT_LT((Eigen::RowVector4d(1, 1, 0, 0) * r.jacobian).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(StrideSensitivity, TwoStridesAgreeWithJet) {
  const CompassParams P = slope_model();
  const State4<double> z = slope_gait(P);
  const SensitivityResult r = stride_jacobian_cvodes(P, z, StrideReset::Impact, 2, {});
  ASSERT_TRUE(r.ok()) << r.message;
  const Eigen::Matrix4d J = jet_jacobian(P, z, StrideReset::Impact, 2);
  EXPECT_LT(max_abs(r.jacobian - J) / std::max(1.0, max_abs(J)), 1e-7) << diff(r.jacobian, J);
  const SensitivityResult r1 = stride_jacobian_cvodes(P, z, StrideReset::Impact, 1, {});
  // At the fixed point the two-stride Jacobian is the square of the one-stride one.
  EXPECT_LT(max_abs(r.jacobian - r1.jacobian * r1.jacobian), 1e-7);
}

TEST(StrideSensitivity, MultipliersAgreeWithSaltation) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    FloquetOptions fo;  // saltation
    const FloquetResult s = stride_floquet(c.P, c.z, c.pre, 1, fo);
    ASSERT_TRUE(s.ok) << s.status_text() << " " << s.message;
    const FloquetResult v = stride_floquet_cvodes(c.P, c.z, c.pre, 1, fo, SensitivityOptions{});
    ASSERT_TRUE(v.ok) << v.status_text() << " " << v.message;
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
  const FloquetResult v = stride_floquet_cvodes(P, z, StrideReset::Impact, 1, FloquetOptions{}, {});
  ASSERT_TRUE(v.ok) << v.status_text();
  EXPECT_EQ(v.classification, FloquetClass::Stable);
  EXPECT_LT(std::abs(v.multipliers[0]), 1.0);
}

TEST(StrideSensitivity, FailuresAreStatuses) {
  const CompassParams P = slope_model();
  const State4<double> z = slope_gait(P);
  SensitivityOptions o;
  o.t_max = 0.01;
  const SensitivityResult r = stride_jacobian_cvodes(P, z, StrideReset::Impact, 1, o);
  EXPECT_EQ(r.status, StrideStatus::NoTouchdown) << r.message;
  EXPECT_FALSE(r.message.empty());
  // Falling: standing still with both legs together, leaning far back.
  const State4<double> lean = compass::to_canonical(P, State4<double>{-1.2, -1.2, 0.0, 0.0});
  const SensitivityResult f = stride_jacobian_cvodes(P, lean, StrideReset::None, 1, {});
  EXPECT_EQ(f.status, StrideStatus::Fell) << to_string(f.status) << " " << f.message;
  // A point that is not a fixed point: the Floquet route reports not_closed.
  State4<double> zz = z;
  zz[2] += 1e-3;
  const FloquetResult nc =
      stride_floquet_cvodes(P, zz, StrideReset::Impact, 1, FloquetOptions{}, {});
  EXPECT_FALSE(nc.ok);
  EXPECT_EQ(nc.status, FloquetStatus::NotClosed);
}

TEST(StrideSensitivity, BadInputThrows) {
  const CompassParams P = slope_model();
  const State4<double> z = slope_gait(P);
  SensitivityOptions o;
  o.rtol = 0.0;
  EXPECT_THROW(stride_jacobian_cvodes(P, z, StrideReset::Impact, 1, o), InvalidArgument);
  EXPECT_THROW(stride_jacobian_cvodes(P, z, StrideReset::Impact, 0, {}), InvalidArgument);
  State4<double> bad = z;
  bad[1] = NAN;
  EXPECT_THROW(stride_jacobian_cvodes(P, bad, StrideReset::Impact, 1, {}), InvalidArgument);
  CompassParams Q = P;
  Q.m1 = -1.0;
  EXPECT_THROW(stride_jacobian_cvodes(Q, z, StrideReset::Impact, 1, {}), InvalidArgument);
}

// F∘R is an involution near a symmetric fixed point (R∘F = F^-1∘R, symmetric_surface.h): on the
// guard's tangent space its Jacobian squares to the identity, so its multipliers are +-1. Checked
// with the Jet and the CVODES Jacobians.
TEST(SymmetricMultipliers, FRIsAnInvolution) {
  const CompassParams P{};
  const State4<double> z = symmetric_point(P);
  Eigen::Matrix<double, 4, 3> E;  // a basis of the guard's tangent space (dq1 + dq2 = 0)
  E << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 1;
  const Eigen::Matrix4d Jj = jet_jacobian(P, z, StrideReset::Mirror, 1);
  const SensitivityResult c = stride_jacobian_cvodes(P, z, StrideReset::Mirror, 1, {});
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
