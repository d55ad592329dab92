// Bifurcations of hybrid return maps located by orbits/continuation.h, against closed forms.
//
// The bouncing ball on a vibrating table (tests/common/canonical_systems.h, VibratingTableBall):
// table s(t) = A sin(omega t), restitution e. Section: just after an impact, x = (theta, v)
// (impact time, ball velocity); S maps it to the next impact, with theta shifted back by n table
// periods. A period-1 orbit with flight time T = 2 pi n / omega leaves at phase phi with
//   v+ = g T / 2            (it lands at the same table height after T),
//   v- = -g T / 2,  v+ = (1 + e) s' - e v-   =>   s'(phi) = A omega cos phi = g T (1 - e) / (2 (1 +
//   e)),
// so it exists iff A >= A_fold = g T (1 - e) / (2 omega (1 + e)) (the fold, phi = 0).
// Linearising the impact condition Phi = s(t_k) + v_k tau - g tau^2 / 2 - s(t_k+1) = 0 and the
// impact law at the orbit (c = s'(t*), a = s''(t*) = -A omega^2 sin phi, D = c + g T / 2):
//   dt_k+1 = dt_k + (T / D) dv_k,
//   dv_k+1 = (1 + e) a dt_k + (((1 + e) a + e g) T / D - e) dv_k,
// so det DS = e (g T / 2 - c) / D = e^2 (using g T / 2 - c = e D), and with D = g T / (1 + e) the
// period doubling 1 + tr + det = 0 is at a = -2 g (1 + e^2) / (1 + e)^2, i.e.
//   A_pd = sqrt(A_fold^2 + (2 g (1 + e^2) / (omega^2 (1 + e)^2))^2)      (sin phi > 0 branch).
// At the fold the multipliers are 1 and e^2. (The exact map, no high-bounce approximation; it is
// the classical result of Holmes 1982 / Luck & Mehta 1993 in Gamma = A omega^2 / g.)
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "common/canonical_systems.h"
#include "common/compass_orbits.h"
#include "swc/hybrid/compass_charts.h"
#include "swc/hybrid/compass_system.h"
#include "swc/orbits/continuation.h"
#include "swc/orbits/event_map.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/return_map_problem.h"
#include "swc/orbits/symmetric_family.h"

namespace swc::orbits {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::VibratingTableBall;

/// S^k of the impact map, in fixed-point form, parameter A. n_periods: table periods per cycle.
ContinuationProblem ball_problem(const VibratingTableBall& base, int n_periods, int k) {
  ContinuationProblem p;
  p.n = 2;
  p.param_name = "A";
  p.fixed_point_form = true;
  p.period = k;
  p.eval = [base, n_periods, k](const VectorXd& x, double A) {
    ContinuationEval e;
    VibratingTableBall sys = base;
    sys.A = A;
    const double shift = 2.0 * std::numbers::pi * n_periods / sys.omega;
    EventMapOptions o;
    using J2 = ceres::Jet<double, 2>;
    std::array<J2, 3> s{J2(0.0), J2(x[1], 1), J2(x[0], 0)};
    for (int i = 0; i < k; ++i) {
      s[0] = J2(A) * math::sin(J2(sys.omega) * s[2]);
      const auto r = first_event_map(sys, s, 0, o);
      if (!r.ok) {
        e.failure = "event_map_failed";
        return e;
      }
      s = r.x;
      s[2] = s[2] - J2(shift);
    }
    e.DS.resize(2, 2);
    for (int j = 0; j < 2; ++j) {
      e.DS(0, j) = s[2].v[j];
      e.DS(1, j) = s[1].v[j];
    }
    e.G = Eigen::Vector2d(s[2].a - x[0], s[1].a - x[1]);
    e.Gx = e.DS - MatrixXd::Identity(2, 2);
    // dG/dA by central differences of the double map.
    const auto G_at = [&](double a) {
      VibratingTableBall q = base;
      q.A = a;
      std::array<double, 3> d{0.0, x[1], x[0]};
      for (int i = 0; i < k; ++i) {
        d[0] = a * std::sin(q.omega * d[2]);
        const auto r = first_event_map(q, d, 0, o);
        d = r.x;
        d[2] -= shift;
      }
      return Eigen::Vector2d(d[2] - x[0], d[1] - x[1]);
    };
    const double h = 1e-6;
    e.Gmu = (G_at(A + h) - G_at(A - h)) / (2.0 * h);
    return e;
  };
  return p;
}

const SpecialPoint* find(const ContinuationResult& r, PointType type) {
  for (const auto& s : r.special)
    if (s.type == type) return &s;
  return nullptr;
}

struct BallStart {
  VectorXd x;
  double A;
};
BallStart ball_start(const VibratingTableBall& b, double A, double sign) {
  const double T = b.flight_time(1);
  const double phi = sign * std::acos(b.amplitude_fold(1) / A);
  return {Eigen::Vector2d(phi / b.omega, 0.5 * b.g * T), A};
}

TEST(Bifurcation, BouncingBallFoldAndPeriodDoublingMatchClosedForm) {
  const VibratingTableBall ball;  // g 9.81, e 0.5, omega 2 pi
  const double A_fold = ball.amplitude_fold(1), A_pd = ball.amplitude_period_doubling(1);
  ASSERT_NEAR(A_fold, 9.81 * 0.5 / (2.0 * 2.0 * std::numbers::pi * 1.5), 1e-15);
  const ContinuationProblem p = ball_problem(ball, 1, 1);
  ContinuationOptions o;
  o.mu_min = 0.2;
  o.mu_max = 0.45;
  o.ds_initial = 0.01;
  o.ds_max = 0.03;
  const BallStart st = ball_start(ball, 0.3, +1.0);
  // The closed-form start is a fixed point already (to the integration error).
  const ContinuationEval e0 = p.eval(st.x, st.A);
  EXPECT_LE(e0.G.norm(), 1e-11);
  // det DS = e^2 along the branch (closed form above).
  EXPECT_NEAR(e0.DS.determinant(), 0.25, 1e-10);

  const ContinuationResult up = continue_branch(p, st.x, st.A, o);
  EXPECT_EQ(up.status, BranchStatus::ReachedBound);
  const SpecialPoint* pd = find(up, PointType::PeriodDoubling);
  ASSERT_NE(pd, nullptr);
  EXPECT_TRUE(pd->located);
  EXPECT_NEAR(pd->point.mu, A_pd, 1e-8);
  EXPECT_NEAR(pd->crossing.at(0).real(), -1.0, 1e-7);
  EXPECT_EQ(find(up, PointType::Fold), nullptr);
  EXPECT_EQ(up.points.front().stability, Stability::Stable);
  EXPECT_EQ(up.points.back().stability, Stability::Unstable);
  for (const auto& q : up.points) {
    if (!q.converged()) continue;
    // every point is the closed-form orbit: v = g T / 2, cos(omega theta) = A_fold / A
    EXPECT_NEAR(q.x[1], 0.5 * ball.g, 1e-9);
    EXPECT_NEAR(std::cos(ball.omega * q.x[0]), A_fold / q.mu, 1e-9);
    EXPECT_NEAR(std::abs(q.multipliers[0] * q.multipliers[1]), 0.25, 1e-9);
  }

  o.direction = -1;
  const ContinuationResult down = continue_branch(p, st.x, st.A, o);
  const SpecialPoint* lp = find(down, PointType::Fold);
  ASSERT_NE(lp, nullptr);
  EXPECT_NEAR(lp->point.mu, A_fold, 1e-8);
  EXPECT_NEAR(lp->crossing.at(0).real(), 1.0, 1e-4);
  // Past the fold: the phi < 0 branch, a saddle (one multiplier > 1), going up in A.
  EXPECT_EQ(down.points.back().stability, Stability::Unstable);
  EXPECT_LT(down.points.back().x[0], 0.0);
}

TEST(Bifurcation, BouncingBallPeriodTwoOrbitFromTheSwitch) {
  const VibratingTableBall ball;
  const ContinuationProblem p1 = ball_problem(ball, 1, 1), p2 = ball_problem(ball, 1, 2);
  ContinuationOptions o;
  o.mu_min = 0.3;
  o.mu_max = 0.42;
  o.ds_initial = 0.01;
  o.ds_max = 0.02;
  const BallStart st = ball_start(ball, 0.35, +1.0);
  const ContinuationResult r = continue_branch(p1, st.x, st.A, o);
  const SpecialPoint* pd = find(r, PointType::PeriodDoubling);
  ASSERT_NE(pd, nullptr);
  const SwitchResult sw = switch_at_period_doubling(p2, *pd, o);
  ASSERT_TRUE(sw.ok) << sw.status_text();
  EXPECT_LE(p2.eval(sw.start.x, sw.start.mu).G.norm(), 1e-10);
  const double gap = p1.eval(sw.start.x, sw.start.mu).G.norm();  // |z2 - z1|
  EXPECT_GT(gap, 1e-4);
  o.max_points = 12;
  const ContinuationResult r2 = continue_from_point(p2, sw.start, sw.tangent, o);
  int genuine = 0;
  for (const auto& q : r2.points) {
    if (!q.converged()) continue;
    EXPECT_LE(q.residual, 1e-10);
    if (p1.eval(q.x, q.mu).G.norm() > 1e-4) ++genuine;
  }
  EXPECT_GE(genuine, 5);
}

// The passive compass gait (m1 = 10, m2 = 5, L = 1, b = 0.5, g = 9.81, impact R1) continued in the
// slope from 3 deg on the generic tools (return_map_problem of the passive CompassSystem's
// touchdown guard in CompassTouchdownChart, y = (q1, p1, p2)): its first period doubling (about
// 4.39 deg), cross-checked by an independent route (return_map_floquet, variational equations with
// saltation matrices: the multiplier there is -1 to 1e-6), by a second integration tolerance (the
// location moves by < 1e-7), and the switch onto the period-2 branch (residual <= 1e-10 on S^2,
// two distinct touchdown states).
TEST(Bifurcation, PassiveCompassFirstPeriodDoubling) {
  CompassParams P;
  P.m1 = 10.0;
  P.m2 = 5.0;
  P.L = 1.0;
  P.b = 0.5;
  P.g = 9.81;
  P.slope = 3.0 * std::numbers::pi / 180.0;
  const CompassSystem walker = testing::passive_compass(P, ResetKind::Impact);
  const MapOptions so;
  // The 3 deg gait: a guess after the impact flowed to touchdown (F alone), then 40 strides.
  State4<double> z = compass::to_canonical(P, State4<double>{-0.2, 0.3, 1.1, 0.3});
  z = testing::canonical_stride(testing::passive_compass(P, ResetKind::None), z).x;
  for (int i = 0; i < 40; ++i) z = testing::canonical_stride(walker, z).x;
  const std::array<double, 3> y{z[0], z[2], z[3]};
  const Eigen::Vector3d y0(y[0], y[1], y[2]);
  ContinuationOptions o;
  o.mu_min = P.slope;
  o.mu_max = 4.6 * std::numbers::pi / 180.0;
  o.ds_initial = 0.02;
  o.ds_max = 0.2;
  ReturnMapProblemOptions po;
  po.map = so;
  const auto problem = [&](const ReturnMapProblemOptions& opt) {
    return return_map_problem(walker, "slope", 0, y, opt, CompassTouchdownChart{});
  };
  const auto pr = problem(po);
  // The section chart: three unknowns, no trivial multiplier (no section 0).
  ASSERT_EQ(pr.n, 3);
  EXPECT_TRUE(pr.trivial_multipliers.empty());
  EXPECT_TRUE(pr.fixed_point_form);
  const ContinuationResult r = continue_branch(pr, y0, P.slope, o);
  EXPECT_EQ(r.status, BranchStatus::ReachedBound);
  ASSERT_EQ(r.special.size(), 1u);
  const SpecialPoint& pd = r.special[0];
  ASSERT_EQ(pd.type, PointType::PeriodDoubling);
  EXPECT_LE(pd.accuracy, 1e-8);
  EXPECT_GT(pd.point.mu * 180.0 / std::numbers::pi, 4.0);  // Goswami et al.: between 4 and 5 deg
  EXPECT_LT(pd.point.mu * 180.0 / std::numbers::pi, 5.0);
  // Independent multipliers at the located point: saltation matrices along the orbit, in the
  // canonical chart at z = (q1, 2 slope - q1, p1, p2).
  CompassParams Q = P;
  Q.slope = pd.point.mu;
  const CompassSystem at_pd = testing::passive_compass(Q, ResetKind::Impact);
  const std::array<double, 4> zpd{pd.point.x[0], 2.0 * Q.slope - pd.point.x[0], pd.point.x[1],
                                  pd.point.x[2]};
  FloquetOptions fo;
  fo.method = FloquetMethod::Saltation;
  const FloquetResult f = return_map_floquet(at_pd, zpd, 0, 1, fo, CompassCanonicalChart{});
  ASSERT_TRUE(f.ok) << f.status_text();
  double nearest = 1e9;
  for (const auto& l : f.multipliers) nearest = std::min(nearest, std::abs(l + 1.0));
  EXPECT_LE(nearest, 1e-6);
  // A second tolerance (1e-12 instead of 1e-13): the located slope is that of the computed map;
  // the shift between the two tolerances estimates its integration error.
  ReturnMapProblemOptions po12 = po;
  po12.map.rtol = po12.map.atol = 1e-12;
  const ContinuationResult r12 = continue_branch(problem(po12), y0, P.slope, o);
  ASSERT_EQ(r12.special.size(), 1u);
  EXPECT_LE(std::abs(r12.special[0].point.mu - pd.point.mu), 1e-7);
  // The period-2 branch.
  ReturnMapProblemOptions po2 = po;
  po2.k = 2;
  const auto p2 = problem(po2);
  const SwitchResult sw = switch_at_period_doubling(p2, pd, o);
  ASSERT_TRUE(sw.ok) << sw.status_text();
  EXPECT_LE(p2.eval(sw.start.x, sw.start.mu).G.norm(), 1e-10);
  EXPECT_GT(pr.eval(sw.start.x, sw.start.mu).G.norm(), 1e-4);  // |z2 - z1|
  EXPECT_GT(sw.start.mu, pd.point.mu);  // supercritical: the period-2 gait exists above the PD
}

// Symmetric orbits of F∘R on level ground: F∘R is an involution of the section (R∘F∘R = F^-1),
// so (F∘R)^2 = id even away from its fixed points, and at a fixed point the multipliers are
// {1, 1, -1}; along the family of fixed q1* the energy has a minimum (a fold in H0). The family
// is symmetric_family_problem of the passive CompassSystem (reset R = ResetKind::Ideal) in
// CompassTouchdownChart.
TEST(Bifurcation, SymmetricOrbitsOfTheMirrorMapAreInvolutionFixedPoints) {
  CompassParams P;  // Fig. 3: m1 2, m2 1.2, L 0.4, b 0.2, level ground
  const CompassSystem level = testing::passive_compass(P, ResetKind::Ideal);
  const MapOptions so;
  // A section point from Fix(R): w = (0, 0, p) flowed to touchdown is a fixed point of F∘R.
  const State4<double> w = compass::to_canonical(P, State4<double>{0.0, 0.0, 1.2, -5.0});
  const State4<double> z =
      testing::canonical_stride(testing::passive_compass(P, ResetKind::None), w).x;
  const auto S = [&](const State4<double>& a) { return testing::canonical_stride(level, a); };
  // Off the fixed set: F∘R moves the point, (F∘R)^2 brings it back.
  State4<double> y = z;
  y[2] += 0.05;
  const auto s1 = S(y);
  ASSERT_TRUE(s1.ok());
  const auto s2 = S(s1.x);
  ASSERT_TRUE(s2.ok());
  double d1 = 0.0, d2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    d1 += std::pow(s1.x[i] - y[i], 2);
    d2 += std::pow(s2.x[i] - y[i], 2);
  }
  EXPECT_GT(std::sqrt(d1), 1e-3);
  EXPECT_LE(std::sqrt(d2), 1e-10);
  // The family along H0 at this q1*: multipliers {1, 1, -1} and one fold (the minimum of H0).
  const double H = level.energy(compass::to_velocity(P, z));
  SymmetricFamilyOptions fo;
  fo.component = 0;
  fo.parameter = FamilyParameter::Energy;
  fo.fixed = z[0];
  fo.map = so;
  const auto pe = symmetric_family_problem(level, 0, fo, CompassTouchdownChart{});
  EXPECT_EQ(pe.n, 2);
  EXPECT_EQ(pe.trivial_multipliers, (std::vector<double>{1.0, 1.0, -1.0}));
  ContinuationOptions o;
  o.mu_min = H - 2.0;
  o.mu_max = H + 1.0;
  o.direction = -1;
  o.ds_initial = 0.05;
  o.ds_max = 0.3;
  o.max_points = 60;
  const ContinuationResult r = continue_branch(pe, Eigen::Vector2d(z[2], z[3]), H, o);
  ASSERT_TRUE(r.any_converged());
  int folds = 0;
  for (const auto& s : r.special) {
    EXPECT_EQ(s.type, PointType::Fold);
    ++folds;
  }
  EXPECT_EQ(folds, 1);
  for (const auto& q : r.points) {
    if (!q.converged() || q.period > 1.0) continue;
    ASSERT_EQ(q.multipliers.size(), 3u);
    const auto nt = nontrivial_multipliers(q.multipliers, {1.0, 1.0, -1.0});
    EXPECT_TRUE(nt.empty());
    EXPECT_NEAR(std::abs(q.multipliers[0]), 1.0, 1e-7);
    EXPECT_NEAR(std::abs(q.multipliers[2]), 1.0, 1e-7);
    std::complex<double> prod = q.multipliers[0] * q.multipliers[1] * q.multipliers[2];
    EXPECT_NEAR(prod.real(), -1.0, 1e-7);
    EXPECT_LE(q.map_residual, 1e-9);
    // The point is on its family: q1* held, the energy at the continued H0.
    ASSERT_EQ(q.state.size(), 3);
    EXPECT_EQ(q.state[0], z[0]);
    const std::array<double, 3> yq{q.state[0], q.state[1], q.state[2]};
    EXPECT_NEAR(level.energy(CompassTouchdownChart{}.to_state(level, yq)), q.mu, 1e-9);
  }
}

// The family continued in q1* at a fixed energy (FamilyParameter::Component): every point is a
// symmetric orbit (|S(z) - z| <= 1e-9) at q1* = mu with the energy held, its multipliers the
// trivial {1, 1, -1}.
TEST(Bifurcation, SymmetricFamilyAlongQ1HoldsTheEnergy) {
  CompassParams P;  // Fig. 3
  const CompassSystem level = testing::passive_compass(P, ResetKind::Ideal);
  const State4<double> w = compass::to_canonical(P, State4<double>{0.0, 0.0, 1.2, -5.0});
  const State4<double> z =
      testing::canonical_stride(testing::passive_compass(P, ResetKind::None), w).x;
  const double H = level.energy(compass::to_velocity(P, z));
  SymmetricFamilyOptions fo;
  fo.component = 0;
  fo.parameter = FamilyParameter::Component;
  fo.fixed = H;
  const auto pq = symmetric_family_problem(level, 0, fo, CompassTouchdownChart{});
  ContinuationOptions o;
  o.mu_min = z[0] - 0.1;
  o.mu_max = z[0] + 0.1;
  o.ds_initial = 0.01;
  o.ds_max = 0.02;
  o.max_points = 12;
  const ContinuationResult r = continue_branch(pq, Eigen::Vector2d(z[2], z[3]), z[0], o);
  int converged = 0;
  for (const auto& q : r.points) {
    if (!q.converged()) continue;
    ++converged;
    ASSERT_EQ(q.state.size(), 3);
    EXPECT_EQ(q.state[0], q.mu);
    const std::array<double, 3> yq{q.state[0], q.state[1], q.state[2]};
    EXPECT_NEAR(level.energy(CompassTouchdownChart{}.to_state(level, yq)), H, 1e-9);
    EXPECT_LE(q.map_residual, 1e-9);
    EXPECT_TRUE(nontrivial_multipliers(q.multipliers, pq.trivial_multipliers).empty());
  }
  EXPECT_GE(converged, 5);
}

// The family problem's premises: a system that does not conserve its energy (the impact reset, a
// slope) is refused, and so are invalid options.
TEST(Bifurcation, SymmetricFamilyProblemRefusesANonConservativeSystem) {
  CompassParams P;
  const CompassTouchdownChart chart;
  SymmetricFamilyOptions fo;
  fo.fixed = 0.5;
  EXPECT_THROW(
      symmetric_family_problem(testing::passive_compass(P, ResetKind::Impact), 0, fo, chart),
      InvalidArgument);
  CompassParams sloped = P;
  sloped.slope = 0.05;
  EXPECT_THROW(
      symmetric_family_problem(testing::passive_compass(sloped, ResetKind::Ideal), 0, fo, chart),
      InvalidArgument);
  SymmetricFamilyOptions bad = fo;
  bad.component = 3;
  EXPECT_THROW(
      symmetric_family_problem(testing::passive_compass(P, ResetKind::Ideal), 0, bad, chart),
      InvalidArgument);
  bad = fo;
  bad.fixed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(
      symmetric_family_problem(testing::passive_compass(P, ResetKind::Ideal), 0, bad, chart),
      InvalidArgument);
}

}  // namespace
}  // namespace swc::orbits
