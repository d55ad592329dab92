// Region classification (swc/analysis/region.h) on initial states whose class follows from a
// hand argument on the reduced model (docs/derivation.md §5–§7) or from the contact forces
// (models/contact_forces.h). Fig. 3's robot (m1 = 2, m2 = 1.2, L = 0.4, b = 0.2), qbar = 0.3,
// impact R1. The classes that follow from the reduced model (steps, rocking, walking backward) are
// tested under exact zeroing, where the reduced model is exact; the force and fall detectors under
// the PD of eq. (22).
#include "swc/analysis/region.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "swc/core/error.h"
#include "swc/integrate/integrate.h"
#include "swc/models/contact_forces.h"
#include "swc/models/reduced_swc.h"

namespace swc::analysis {
namespace {

CompassSystemConfig pd_config(double qbar = 0.3, SwcGains g = {400.0, 40.0},
                              ControllerKind k = ControllerKind::SwcPd) {
  CompassSystemConfig c;
  c.controller = k;
  c.reset = ResetKind::Impact;
  c.qbar = qbar;
  c.gains = g;
  return c;
}

CompassSystemConfig exact_config() {
  return pd_config(0.3, {400.0, 40.0}, ControllerKind::SwcExact);
}

RegionOutcome classify_one(const CompassSystemConfig& cfg, const State4<double>& x0,
                           const RegionOptions& o = {}) {
  const std::vector<State4<double>> v{x0};
  auto r = classify_states(cfg, v, o);
  std::cout << "[ measured ] " << to_string(r[0].cls) << ": fwd " << r[0].forward_steps << " bwd "
            << r[0].backward_steps << " rock " << r[0].rocking_exchanges << " time " << r[0].time
            << " amplitude " << r[0].amplitude << " first violation " << r[0].t_first_violation
            << " min F_n " << r[0].min_normal_force << " max |F_t|/F_n " << r[0].max_friction_ratio
            << " max |tau| " << r[0].max_abs_tau << " | " << r[0].detail << "\n";
  return r[0];
}

/// Forward steps predicted by the reduced model with the impact map p -> cos(2 qbar) p, from
/// (q0, p0) with p0 > 0: the robot passes the top q = 0 while H_c > G.
int reduced_forward_steps(const CompassParams& P, double qbar, double q0, double p0) {
  const double Mc = P.Mc(), G = P.Gc();
  double H = p0 * p0 / (2 * Mc) + G * std::cos(q0);
  if (q0 < 0.0 && H <= G) return 0;
  int n = 0;
  for (;;) {
    const double pex2 = 2 * Mc * (H - G * std::cos(qbar));  // at q = qbar
    ++n;
    const double c = std::cos(2 * qbar);
    H = c * c * pex2 / (2 * Mc) + G * std::cos(qbar);  // after the exchange, at q = -qbar
    if (H <= G) return n;
  }
}

TEST(Region, StateFromKeepsReducedMomentumAndOffsets) {
  const CompassParams P;
  for (double y : {-0.3, 0.0, 0.2})
    for (double yd : {-2.0, 0.0, 1.5}) {
      const State4<double> x = state_from(P, 0.17, 0.8, y, yd);
      EXPECT_DOUBLE_EQ(x[0], 0.17);
      EXPECT_NEAR(compass::output_y(x), y, 1e-15);
      EXPECT_NEAR(compass::output_ydot(x), yd, 1e-14);
      EXPECT_NEAR(compass::reduced_momentum(P, x), 0.8, 1e-14);
    }
  const auto on = state_from(P, -0.2, 1.1);
  const auto lift = reduced::lift(P, -0.2, 1.1);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(on[k], lift[k], 1e-15);
}

// p_c < 0 with H_c > G at q = 0.1: it passes the top backwards and completes backward steps.
TEST(Region, AboveSeparatrixMovingBackwardWalksBackward) {
  const CompassParams P;
  const double pc = -0.9;
  ASSERT_GT(pc * pc / (2 * P.Mc()) + P.Gc() * std::cos(0.1), P.Gc());
  const auto r = classify_one(exact_config(), state_from(P, 0.1, pc));
  EXPECT_EQ(r.cls, RegionClass::WalksBackward);
  EXPECT_GE(r.backward_steps, 1);
  EXPECT_EQ(r.forward_steps, 0);
  EXPECT_EQ(r.backward_steps, reduced_forward_steps(P, 0.3, -0.1, 0.9));  // mirror image
}

// The mirror image walks forward; the number of steps matches the reduced model's count, then it
// comes to rest near L+.
TEST(Region, AboveSeparatrixMovingForwardStopsAfterTheReducedModelsSteps) {
  const CompassParams P;
  const auto r = classify_one(exact_config(), state_from(P, -0.1, 0.9));
  EXPECT_EQ(r.cls, RegionClass::StoppedAfterSteps);
  EXPECT_EQ(r.forward_steps, reduced_forward_steps(P, 0.3, -0.1, 0.9));
  EXPECT_EQ(r.backward_steps, 0);
  EXPECT_LE(r.amplitude, RegionOptions{}.stop_amplitude);
  EXPECT_GT(r.time, 0.0);
  EXPECT_LT(r.time, r.t_final);
}

// Deep inside M_i2 (H_c well below G): it rocks back without passing the top, 0 forward steps.
TEST(Region, DeepInsideMi2RocksAndStops) {
  const CompassParams P;
  const double q = -0.25, pc = 0.3;
  ASSERT_LT(pc, 0.5 * reduced::separatrix_momentum(reduced::ReducedParams::from(P), q));
  const auto r = classify_one(exact_config(), state_from(P, q, pc));
  EXPECT_EQ(r.cls, RegionClass::StoppedAfterRocking);
  EXPECT_EQ(r.forward_steps, 0);
  EXPECT_EQ(r.backward_steps, 0);
  EXPECT_GE(r.rocking_exchanges, 2);
}

// At the top of the manifold F_n = (m1 + 2 m2) g - [m1 L + 2 m2 (L - b)] w^2: above the critical
// momentum the foot would have to pull on the ground at t = 0.
TEST(Region, HugeMomentumLosesContactAtTheCentripetalLimit) {
  const CompassParams P;
  const double pc_star = compass::contact_loss_momentum_at_top(P);
  const auto above = classify_one(pd_config(), state_from(P, 0.0, 1.02 * pc_star));
  EXPECT_EQ(above.cls, RegionClass::ContactLost);
  EXPECT_EQ(above.t_first_violation, 0.0);
  EXPECT_LT(above.min_normal_force, 0.0);
  const auto below = classify_one(pd_config(), state_from(P, 0.0, 0.98 * pc_star));
  EXPECT_GT(below.t_first_violation, 0.0);  // not at t = 0; later, as the speed grows downhill
  RegionOptions sticky;
  sticky.mu = 1e6;
  const auto below_sticky = classify_one(pd_config(), state_from(P, 0.0, 0.98 * pc_star), sticky);
  EXPECT_EQ(below_sticky.cls, RegionClass::ContactLost);
  EXPECT_GT(below_sticky.t_first_violation, 0.0);
}

// Leaning at q with the torque 0 (on the manifold) the reaction leans like the leg: for a point
// pendulum |F_t| / F_n = |tan q|. A friction coefficient below the ratio at t = 0 slips at once.
TEST(Region, SmallFrictionSlips) {
  const CompassParams P;
  const State4<double> x0 = state_from(P, -0.25, 0.3);
  const auto f = compass::contact_force(P, x0, 0.0);
  const double ratio0 = std::abs(f.tangent) / f.normal;
  std::cout << "[ measured ] |F_t|/F_n at t = 0: " << ratio0 << " (tan 0.25 = " << std::tan(0.25)
            << ")\n";
  EXPECT_GT(ratio0, 0.5 * std::tan(0.25));
  EXPECT_LT(ratio0, 1.5 * std::tan(0.25));
  RegionOptions o;
  o.mu = 0.5 * ratio0;
  const auto r = classify_one(pd_config(), x0, o);
  EXPECT_EQ(r.cls, RegionClass::Slips);
  EXPECT_EQ(r.t_first_violation, 0.0);
}

// A nearly passive hip (Kp = Kd = 1e-3) and the swing leg ahead in angle (q2 = 0.42 > q1 = 0.28,
// i.e. its foot behind the stance foot) while the robot moves forward fast: at the exchange
// q1 = qbar the swing foot is still behind, so the "step" would land on the wrong side.
TEST(Region, SwingFootBehindAtForwardExchangeFalls) {
  const CompassParams P;
  const State4<double> x0 = state_from(P, 0.28, 1.5, 0.7);
  ASSERT_GT(x0[1], x0[0]);
  ASSERT_GT(compass::contact_force(P, x0, 0.0).normal, 0.0);
  const auto r = classify_one(pd_config(0.3, {1e-3, 1e-3}), x0);
  EXPECT_EQ(r.cls, RegionClass::Falls);
  EXPECT_GT(r.t_first_violation, 0.0);
  EXPECT_LT(r.t_first_violation, 0.02);
  EXPECT_NE(r.detail.find("legs crossed"), std::string::npos) << r.detail;
}

// Measured, not derived: under the PD at swc's default gains (Kp = 400, Kd = 40; the paper gives
// none for (22)) the first exchange makes ydot jump, the derivative term answers with
// |tau| = Kd |ydot+| (65 N m here, against 2 N m before), and the reaction needs the new stance
// foot to pull on the ground: contact is lost at the first exchange (not before).
TEST(Region, PdAtDefaultGainsLosesContactAtFirstExchange) {
  const CompassParams P;
  const CompassSystemConfig cfg = pd_config();
  const State4<double> x0 = state_from(P, -0.25, 0.3);
  const auto r = classify_one(cfg, x0);
  EXPECT_EQ(r.cls, RegionClass::ContactLost);
  const CompassSystem sys(cfg);
  IntegratorOptions io = region_integrator_options(RegionOptions{});
  io.max_events = 1;
  const auto run = integrate(sys, 0.0, x0, io);
  ASSERT_FALSE(run.events.empty());
  EXPECT_EQ(r.t_first_violation, run.events[0].t);
  EXPECT_GT(r.max_abs_tau, 50.0);
}

TEST(Region, ShortRunDoesNotFinishAndBudgetFailureIsKept) {
  const CompassParams P;
  RegionOptions o;
  o.tmax = 0.05;
  EXPECT_EQ(classify_one(pd_config(), state_from(P, -0.1, 0.9), o).cls, RegionClass::DidNotFinish);
  RegionOptions b;
  b.max_events = 1;
  const auto r = classify_one(pd_config(), state_from(P, -0.1, 0.9), b);
  EXPECT_EQ(r.cls, RegionClass::NumericalFailure);
  EXPECT_EQ(r.termination, Termination::MaxEvents);
}

// The batch classifier equals the scalar run classified afterwards, state by state.
TEST(Region, BatchEqualsScalar) {
  const CompassParams P;
  const auto cfg = pd_config();
  RegionOptions o;
  o.tmax = 1.5;
  const auto grid = manifold_grid(P, {-0.25, 0.25, 3}, {-1.5, 1.5, 3});
  const auto r = classify_states(cfg, grid, o);
  ASSERT_EQ(r.size(), grid.size());
  const CompassSystem sys(cfg);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const auto s =
        classify_run(sys, grid[i], integrate(sys, 0.0, grid[i], region_integrator_options(o)), o);
    EXPECT_EQ(s.cls, r[i].cls) << i;
    EXPECT_EQ(s.t_final, r[i].t_final) << i;
    EXPECT_EQ(s.Hc_final, r[i].Hc_final) << i;
    EXPECT_EQ(s.forward_steps, r[i].forward_steps) << i;
  }
}

TEST(Region, BadInput) {
  EXPECT_THROW(parse_axis("1:0:3", "--q"), InvalidArgument);
  EXPECT_THROW(parse_axis("0:1", "--q"), InvalidArgument);
  EXPECT_THROW(parse_axis("0:1:2.5", "--q"), InvalidArgument);
  EXPECT_THROW(parse_axis("0:nan:3", "--q"), InvalidArgument);
  const GridAxis a = parse_axis("-1:1:5", "--q");
  EXPECT_EQ(a.n, 5);
  EXPECT_DOUBLE_EQ(a.at(4), 1.0);
  RegionOptions o;
  o.mu = -1;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.sample_dt = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  CompassSystemConfig passive;
  const std::vector<State4<double>> x{{0, 0, 0, 0}};
  EXPECT_THROW(classify_states(passive, x, RegionOptions{}), InvalidArgument);
}

}  // namespace
}  // namespace swc::analysis
