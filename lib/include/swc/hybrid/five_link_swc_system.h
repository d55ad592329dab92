// swc/hybrid/five_link_swc_system.h — the five-link robot under symmetric walking control with
// speed control (Hyon & Emura, Sec. III-IV, eqs. 12, 18-22) as one hybrid system: its flow,
// guards and resets, with the controller states in the state. Derivation: docs/speed-control.md;
// the control laws: control/five_link_swc.h.
//
// State (kDim = 16), every entry periodic on a limit cycle (no absolute positions):
//   0-4   q1..q5         configuration (models/five_link.h) [rad, rad, m, m, rad]
//   5-9   qd1..qd5       rates
//   10    v              walking-speed estimate: the CoM's horizontal velocity, low-passed,
//                        dv/dt = (xdot_com - v) / T_v  [m/s]
//   11    q5d            torso command [rad]
//   12    w5d            dq5d/dt [rad/s]; (q5d, w5d) is a critically damped 2nd-order filter
//                        d(w5d)/dt = omega^2 (q5d_ref - q5d) - 2 omega w5d, so y stays a function
//                        of the state, of relative degree 2, and d^2 q5d/dt^2 is a state function
//   13    I              integral of the speed error, dI/dt = Gamma_I (xdot_d(t) - v) [rad]
//   14    s              time since the last exchange [s] (reset to 0)
//   15    X              CoM displacement since the last exchange [m], dX/dt = xdot_com (reset
//                        to 0): the step's mean speed is X / s just before an exchange
// Torso command (eq. 21 with integral action and a smooth saturation, |sat| < q5_max < pi/2):
//   torso control on:  q5d_ref = sat(-Gamma1 (v - xdot_d(t)) + I),  sat(z) = z / sqrt(1 +
//   (z/q5_max)^2) torso control off: q5d_ref = q5d_fixed, dI/dt = 0.
// xdot_d(t): a piecewise-constant profile (SpeedBreakpoint: the speed from t_k on; before t_0
// the first speed).
//
// Guards (eq. 12 and the terminal checks):
//   0 "exchange+"   q1 - qbar, Rising       forward step completes            reset
//   1 "exchange-"   -q1 - qbar, Rising      backward step completes           reset
//   2 "fall"        -hip_height, Rising     the hip reaches the ground        terminal (Fell)
//   3 "torso_fall"  -torso_com_height       the torso CoM reaches the ground  terminal (Fell)
//   4 "lift_off"    -fn, Rising             the stance foot would be pulled   terminal (LiftedOff)
//   5 "slip"        |ft| - mu fn, Rising    the stance foot would slide       terminal (Slipped)
// (fn, ft: the stance-foot ground reaction with the controller's actual inputs.) lift_off and
// slip are constraints (hybrid/guard.h): an exchange that leaves fn < 0 or |ft| > mu fn ends the
// run at the exchange, as does a start outside the friction cone. With
// ground_guards = false, lift_off and slip are held at -1 (never fire): the foot stays pinned
// whatever force it needs, so that the orbit tools can follow a gait past the ground-reaction limit
// and report where it needs the ground to pull (fn <= 0) or to hold more than mu fn
// (docs/speed-limit-cycles.md).
// Reset of an exchange (in this order): the push-off impulse rho_hat along the stance (trailing)
// leg, stance foot pinned (PushLaw); the heel-strike KKT impact with the legs locked
// (models/five_link_impact.h) and relabelling; for SwcExact the impulsive projection onto
// ydot = 0; s, X -> 0 (v, q5d, w5d, I are continuous).
// Push laws: Exact (R2 of eq. 19): rho_hat such that the reduced energy H_z after the exchange
// equals H_z before (p after is affine in rho_hat); Proportional (eq. 20):
// rho_hat = Gamma_push max(0, dir (xdot_d - v)), dir = +1 at exchange+, -1 at exchange- (a push
// only ever speeds the robot up in the direction it is stepping, so backward walking is pushed
// while it is slower backward than commanded).
//
// rhs and guards are templates on T (double, ceres::Jet, swc::Batch<W>); reset on double and Jet.
//
//   FiveLinkSwcConfig c;  c.torso_control = true;  c.speed_profile = {{0.0, 0.5}};
//   const FiveLinkSwcSystem sys(c);
//   auto r = swc::integrate_dop853(sys, 0.0, sys.standstill(0.3), IntegratorOptions{});
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "swc/control/five_link_swc.h"
#include "swc/hybrid/guard.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/models/five_link.h"
#include "swc/models/five_link_impact.h"

namespace swc {

enum class PushLaw { None, Exact, Proportional };
const char* to_string(PushLaw p);             ///< "none", "exact", "proportional"
const char* to_string(FiveLinkControlLaw k);  ///< "swc-exact", "swc-pd"

/// xdot_d = speed [m/s] from time t [s] on.
struct SpeedBreakpoint {
  double t;
  double speed;
};

/// Everything that defines one closed loop (constant during a run).
struct FiveLinkSwcConfig {
  FiveLinkParams model;
  FiveLinkControlLaw law = FiveLinkControlLaw::SwcExact;
  FiveLinkSwcShape shape;  ///< qbar, retraction
  FiveLinkSwcGains gains;
  double speed_filter_time = 0.4;  ///< T_v [s], > 0
  bool torso_control = false;
  double q5d_fixed = 0.0;    ///< torso command without torso control [rad], |.| < q5_max
  double gamma1 = 1.0;       ///< Gamma1 [rad/(m/s)], >= 0
  double gamma_i = 0.5;      ///< Gamma_I [rad/m], >= 0 (0: no integral action)
  double q5_max = 1.2;       ///< torso limit [rad], 0 < q5_max < pi/2
  double torso_omega = 5.0;  ///< omega of the q5d filter [rad/s], > 0
  PushLaw push = PushLaw::None;
  double gamma_push = 2.0;  ///< Gamma of eq. (20) [N s/(m/s)], >= 0
  std::vector<SpeedBreakpoint> speed_profile = {{0.0, 0.5}};  ///< times strictly increasing
  bool ground_guards = true;  ///< false: lift_off and slip never fire (see the guards above)

  /// Throws swc::InvalidArgument naming the first bad parameter, its value and the range.
  void validate() const;
  /// xdot_d(t) [m/s] (double).
  double speed_command(double t) const;
};

/// What one exchange did (FiveLinkSwcSystem::exchange).
template <class T>
struct FiveLinkExchange {
  T rho_hat;                                ///< push-off impulse along the stance leg [N s]
  five_link::GroundForce<T> push_impulse;   ///< ground impulse of the push on the stance foot
  five_link::FiveLinkImpact<T> impact;      ///< the heel strike (after the push)
  five_link::Input4<T> projection_impulse;  ///< exact law's actuator impulse (0 for PD)
  T swing_foot_height;                      ///< at x- [m] (0 on the zero manifold, level ground)
  T momentum_minus, momentum_plus;          ///< p about the old / the new stance foot
  std::array<T, 16> x_plus;
};

namespace five_link_swc_detail {
const std::vector<GuardSpec>& guard_specs();
const std::vector<std::string>& parameter_names();
double get_parameter(const FiveLinkSwcConfig& c, const std::string& name);
void set_parameter(FiveLinkSwcConfig& c, const std::string& name, double v);
}  // namespace five_link_swc_detail

class FiveLinkSwcSystem {
 public:
  static constexpr int kDim = 16;
  static constexpr int kMaxGuards = 6;
  static constexpr int kExchangeForward = 0, kExchangeBackward = 1, kFall = 2, kTorsoFall = 3,
                       kLiftOff = 4, kSlip = 5;
  static constexpr int kV = 10, kQ5d = 11, kW5d = 12, kI = 13, kS = 14, kX = 15;
  template <class T>
  using State = std::array<T, kDim>;

  /// Validates the configuration (throws swc::InvalidArgument) and builds the robot.
  explicit FiveLinkSwcSystem(const FiveLinkSwcConfig& c)
      : cfg_(c), robot_((c.validate(), c.model)) {}

  const FiveLinkSwcConfig& config() const { return cfg_; }
  const FiveLinkModel& robot() const { return robot_; }

  /// The model's keys (FiveLinkParams::kNames), qbar, retraction, speed_filter_time, q5d_fixed,
  /// gamma1, gamma_i, q5_max, torso_omega, gamma_push, and speed: the constant command xdot_d
  /// [m/s] (a one-breakpoint profile; get and set throw swc::InvalidArgument for a profile with
  /// several breakpoints).
  std::vector<std::string> parameter_names() const {
    return five_link_swc_detail::parameter_names();
  }
  double parameter(const std::string& name) const {
    return five_link_swc_detail::get_parameter(cfg_, name);
  }
  /// A validated copy with parameter `name` = v. @throws swc::InvalidArgument.
  FiveLinkSwcSystem with_parameter(const std::string& name, double v) const {
    FiveLinkSwcConfig c = cfg_;
    five_link_swc_detail::set_parameter(c, name, v);
    return FiveLinkSwcSystem(c);
  }

  int num_guards() const { return kMaxGuards; }
  const GuardSpec& guard(int i) const { return five_link_swc_detail::guard_specs()[i]; }
  bool admissible(int /*i*/, double /*t*/, const State<double>& /*x*/) const { return true; }

  /// The state at rest in double support at L+ (q1 = -qbar, q2 = qbar, q3 = q4 = r0), the torso
  /// and its command at q5, every controller state 0 but q5d = q5. q1 is placed kStandstillInset
  /// (1e-9 rad) inside the exchange surface, so that a first rock backwards crosses exchange-
  /// (a run starting exactly on a guard at rest would not see a crossing: event_rules.h, rule 2).
  static constexpr double kStandstillInset = 1e-9;
  State<double> standstill(double q5 = 0.0) const {
    const double qb = cfg_.shape.qbar, r0 = cfg_.model.r0;
    return {-qb + kStandstillInset, qb, r0, r0, q5, 0, 0, 0, 0, 0, 0, q5, 0, 0, 0, 0};
  }

  /// The state on the zero manifold at q1 with rate qd1 (q5 = q5d = q5d_fixed, w5d = 0, v as
  /// given, other controller states 0).
  State<double> on_manifold(double q1, double qd1, double v = 0.0) const;

  /// xdot_d(t) on any scalar (branch-free select chain over the profile).
  template <class T>
  T speed_command(const T& t) const {
    T xd = T(cfg_.speed_profile.front().speed);
    for (std::size_t k = 1; k < cfg_.speed_profile.size(); ++k)
      xd = select(t >= T(cfg_.speed_profile[k].t), T(cfg_.speed_profile[k].speed), xd);
    return xd;
  }

  /// q5d_ref, d(w5d)/dt and dI/dt at (t, x).
  template <class T>
  std::array<T, 3> torso_command(const T& t, const State<T>& x) const {
    using std::sqrt;
    const T xd = speed_command(t);
    T ref, dI;
    if (cfg_.torso_control) {
      const T z = T(-cfg_.gamma1) * (x[kV] - xd) + x[kI];
      const T zr = z / T(cfg_.q5_max);
      ref = z / sqrt(T(1.0) + zr * zr);
      dI = T(cfg_.gamma_i) * (xd - x[kV]);
    } else {
      ref = T(cfg_.q5d_fixed);
      dI = T(0.0);
    }
    const double w = cfg_.torso_omega;
    const T dw = T(w * w) * (ref - x[kQ5d]) - T(2.0 * w) * x[kW5d];
    return {ref, dw, dI};
  }

  /// The controller's inputs, accelerations and output at (t, x).
  template <class T>
  five_link_swc::ClosedLoop<T> closed_loop(const T& t, const State<T>& x) const {
    const auto tc = torso_command(t, x);
    return five_link_swc::closed_loop(robot_, cfg_.law, cfg_.shape, cfg_.gains, q_of(x), qd_of(x),
                                      x[kQ5d], x[kW5d], tc[1]);
  }

  template <class T>
  State<T> rhs(const T& t, const State<T>& x) const {
    const auto tc = torso_command(t, x);
    const auto q = q_of(x), qd = qd_of(x);
    const auto cl = five_link_swc::closed_loop(robot_, cfg_.law, cfg_.shape, cfg_.gains, q, qd,
                                               x[kQ5d], x[kW5d], tc[1]);
    const T xdot_com = five_link::com_velocity(robot_, q, qd)[0];
    State<T> f;
    for (int i = 0; i < 5; ++i) {
      f[i] = qd[i];
      f[5 + i] = cl.qdd[i];
    }
    f[kV] = (xdot_com - x[kV]) / T(cfg_.speed_filter_time);
    f[kQ5d] = x[kW5d];
    f[kW5d] = tc[1];
    f[kI] = tc[2];
    f[kS] = T(1.0);
    f[kX] = xdot_com;
    return f;
  }

  template <class T>
  std::array<T, kMaxGuards> guards(const T& t, const State<T>& x) const {
    const auto q = q_of(x), qd = qd_of(x);
    const auto cl = closed_loop(t, x);
    const auto F = five_link_swc::ground_reaction(robot_, q, qd, cl.qdd);
    const T qb(cfg_.shape.qbar);
    return {q[0] - qb,
            -q[0] - qb,
            -five_link::hip_height(robot_, q),
            -five_link::torso_com_height(robot_, q),
            cfg_.ground_guards ? -F.normal : T(-1.0),
            cfg_.ground_guards ? -F.friction_margin : T(-1.0)};
  }

  /// The exchange of guard i (0 forward, 1 backward) at (t, x-): push, impact, projection.
  template <class T>
  FiveLinkExchange<T> exchange(int i, const T& t, const State<T>& x) const;

  template <class T>
  State<T> reset(int i, const T& t, const State<T>& x) const {
    return exchange(i, t, x).x_plus;
  }

  /// The reduced energy H_z of x (control/five_link_swc.h) with x's q5d [kg^2 m^4/s^2].
  template <class T>
  T reduced_energy(const State<T>& x) const {
    return five_link_swc::reduced_energy(robot_, cfg_.shape, q_of(x), qd_of(x), x[kQ5d]);
  }

  template <class T>
  static five_link::Vec5<T> q_of(const State<T>& x) {
    return {x[0], x[1], x[2], x[3], x[4]};
  }
  template <class T>
  static five_link::Vec5<T> qd_of(const State<T>& x) {
    return {x[5], x[6], x[7], x[8], x[9]};
  }

 private:
  FiveLinkSwcConfig cfg_;
  FiveLinkModel robot_;
};

template <class T>
FiveLinkExchange<T> FiveLinkSwcSystem::exchange(int i, const T& t, const State<T>& x) const {
  using std::sqrt;
  const auto q = q_of(x);
  auto qd = qd_of(x);
  FiveLinkExchange<T> e;
  const T z(0.0);
  e.swing_foot_height = five_link::swing_foot_height(robot_, q);
  e.momentum_minus = five_link_swc::stance_momentum(robot_, q, qd);
  e.rho_hat = z;
  const five_link::Vec5<T> qp{q[1], q[0], q[3], q[2], q[4]};  // relabelled positions
  if (cfg_.push != PushLaw::None) {
    const auto d = five_link_swc::push_direction(robot_, q);
    if (cfg_.push == PushLaw::Proportional) {
      const T dir(i == kExchangeForward ? 1.0 : -1.0);
      const T err = dir * (speed_command(t) - x[kV]);
      e.rho_hat = T(cfg_.gamma_push) * select(err > z, err, z);
    } else {
      // p+ is linear in the pre-impact rates: p+(rho) = p_A + rho p_B (impact on qd and on d).
      const auto Mp = five_link::mass_matrix(robot_, qp);
      const auto impact_momentum = [&](const five_link::Vec5<T>& rates) {
        const five_link::State10<T> s{q[0],     q[1],     q[2],     q[3],     q[4],
                                      rates[0], rates[1], rates[2], rates[3], rates[4]};
        const auto xp = five_link::impact(robot_, s).x_plus;
        const five_link::Vec5<T> r{xp[5], xp[6], xp[7], xp[8], xp[9]};
        return five_link_swc::sigma_dot(multibody::matvec(Mp, r));
      };
      const T pA = impact_momentum(qd), pB = impact_momentum(d);
      // H_z+ = H_z-:  p+^2 = p-^2 + 2 (W(q1-) - W(q1+)), q1+ = q2-; p+ keeps the sign of p-.
      const T dW = five_link_swc::zero_dynamics_potential_difference(robot_, cfg_.shape, q[1], q[0],
                                                                     x[kQ5d]);
      const T pm = e.momentum_minus;
      const T rad = pm * pm + T(2.0) * dW;
      const T mag = sqrt(select(rad > z, rad, z));
      const T target = select(pm < z, -mag, mag);
      e.rho_hat = (target - pA) / pB;
    }
    five_link::Vec5<T> dqd;
    for (int k = 0; k < 5; ++k) dqd[k] = e.rho_hat * d[k];
    e.push_impulse = five_link_swc::push_ground_impulse(robot_, q, dqd);
    for (int k = 0; k < 5; ++k) qd[k] = qd[k] + dqd[k];
  } else {
    e.push_impulse = {z, z, z};
  }
  const five_link::State10<T> s{q[0], q[1], q[2], q[3], q[4], qd[0], qd[1], qd[2], qd[3], qd[4]};
  e.impact = five_link::impact(robot_, s);
  five_link::Vec5<T> rp{e.impact.x_plus[5], e.impact.x_plus[6], e.impact.x_plus[7],
                        e.impact.x_plus[8], e.impact.x_plus[9]};
  e.projection_impulse = {z, z, z, z};
  if (cfg_.law == FiveLinkControlLaw::SwcExact) {
    const auto pr = five_link_swc::project_rates(robot_, cfg_.shape, qp, rp, x[kW5d]);
    rp = pr.qd;
    e.projection_impulse = pr.impulse;
  }
  e.momentum_plus = five_link_swc::stance_momentum(robot_, qp, rp);
  for (int k = 0; k < 5; ++k) {
    e.x_plus[k] = qp[k];
    e.x_plus[5 + k] = rp[k];
  }
  e.x_plus[kV] = x[kV];
  e.x_plus[kQ5d] = x[kQ5d];
  e.x_plus[kW5d] = x[kW5d];
  e.x_plus[kI] = x[kI];
  e.x_plus[kS] = z;
  e.x_plus[kX] = z;
  return e;
}

static_assert(HybridSystem<FiveLinkSwcSystem>);
static_assert(DifferentiableSystem<FiveLinkSwcSystem>);
static_assert(ParametrisedSystem<FiveLinkSwcSystem>);

}  // namespace swc
