// swc/hybrid/five_link_swc_wall_system.h — the speed-controlled five-link SWC robot
// (hybrid/five_link_swc_system.h) in front of a vertical wall that can be removed at a given time
// (the paper's Figs. 9-10). The wall's contact model: models/five_link_wall.h; derivation:
// docs/speed-control.md section 10.
//
// State (kDim = 18): the 16 of FiveLinkSwcSystem (same order and meaning), then
//   16    x_f     the stance foot's world x [m] (the first stance foot at 0); each exchange
//                 advances it by the step (the old swing foot's x offset at x-)
//   17    w       the wall's presence, 1 before the removal, 0 after (dw/dt = 0)
// Flow: FiveLinkSwcSystem's, with the wall's generalized force Q_wall = w * (models/
// five_link_wall.h) in the equations of motion. The exact law measures Q_wall (a force sensor at
// the contacts; five_link_swc::closed_loop with Q_ext): y stays zeroed and the wall acts on the
// zero dynamics, dp/dt = m_tot g x_com + sigma^T Q_wall. Anti-windup: with hold_force F0 > 0 the
// integral action is slowed while the wall pushes, dI/dt = Gamma_I (xdot_d - v) F0 / (F0 + F),
// F = w (F_hip + F_torso) (continuous in the state; 1 without contact); F0 = 0 switches it off.
// Guards: 0-5 those of FiveLinkSwcSystem (same order, names and actions; lift_off and slip
// from the ground reaction with the wall force: F_ground = F_inverse_dynamics - (F_wall_x, 0)),
// then
//   6 "wall_contact"   w max(delta_hip, delta_torso) + (w - 1), Rising   a point meets the wall:
//                                                                       recorded, identity reset
//   7 "wall_removed"   t - t_remove, Rising                             reset w -> 0
// (with w = 0 guard 6 stays at -1, and the flow no longer has the wall: no discontinuity inside
// an integrator step, the removal is an event of its own).
// Reset of an exchange: FiveLinkSwcSystem's on the first 16 states, x_f += step, w kept.
//
// On double (and ceres::Jet where the base system is; the contact force is branch-free).
//
//   FiveLinkSwcWallConfig w;  w.wall.x = 4.65;  w.t_remove = 16.0;
//   const FiveLinkSwcWallSystem sys(base_config, w);
//   auto r = swc::integrate(sys, 0.0, sys.extend(x16), opt);
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "swc/hybrid/five_link_swc_system.h"
#include "swc/models/five_link_wall.h"

namespace swc {

struct FiveLinkSwcWallConfig {
  WallParams wall;                                            ///< x = +inf: no wall
  double t_remove = std::numeric_limits<double>::infinity();  ///< [s]; +inf: never removed
  double hold_force = 0.1;  ///< F0 of the anti-windup [N], >= 0 (0: off)
  /// Throws swc::InvalidArgument naming the bad parameter (wall_x, wall_stiffness,
  /// wall_damping, t_remove, hold_force).
  void validate() const;
};

class FiveLinkSwcWallSystem {
 public:
  using Base = FiveLinkSwcSystem;
  static constexpr int kDim = 18;
  static constexpr int kMaxGuards = 8;
  static constexpr int kWallContact = 6, kWallRemoved = 7;
  static constexpr int kXFoot = 16, kWall = 17;
  template <class T>
  using State = std::array<T, kDim>;

  FiveLinkSwcWallSystem(const FiveLinkSwcConfig& c, const FiveLinkSwcWallConfig& w)
      : base_(c), wcfg_((w.validate(), w)) {}

  const Base& base() const { return base_; }
  const FiveLinkSwcConfig& config() const { return base_.config(); }
  const FiveLinkSwcWallConfig& wall_config() const { return wcfg_; }
  const FiveLinkModel& robot() const { return base_.robot(); }

  int num_guards() const { return kMaxGuards; }
  const GuardSpec& guard(int i) const;
  bool admissible(int /*i*/, double /*t*/, const State<double>& /*x*/) const { return true; }

  /// The 18-state from FiveLinkSwcSystem's 16 (x_f = x_foot, the wall present).
  State<double> extend(const Base::State<double>& x, double x_foot = 0.0) const {
    State<double> e{};
    for (int i = 0; i < Base::kDim; ++i) e[i] = x[i];
    e[kXFoot] = x_foot;
    e[kWall] = 1.0;
    return e;
  }
  template <class T>
  static Base::State<T> base_state(const State<T>& x) {
    Base::State<T> b;
    for (int i = 0; i < Base::kDim; ++i) b[i] = x[i];
    return b;
  }

  template <class T>
  static five_link::Vec5<T> q_of(const State<T>& x) {
    return {x[0], x[1], x[2], x[3], x[4]};
  }
  template <class T>
  static five_link::Vec5<T> qd_of(const State<T>& x) {
    return {x[5], x[6], x[7], x[8], x[9]};
  }

  /// The wall's contact at x (forces scaled by the presence w).
  template <class T>
  five_link_wall::Contact<T> wall_contact(const State<T>& x) const {
    auto k = five_link_wall::contact(base_.robot(), wcfg_.wall, x[kXFoot], q_of(x), qd_of(x));
    const T w = x[kWall];
    for (auto& f : k.force) f = f * w;
    for (auto& qi : k.Q) qi = qi * w;
    k.force_x = k.force_x * w;
    k.moment = k.moment * w;
    k.power = k.power * w;
    return k;
  }

  /// The controller's inputs, accelerations and output at (t, x), with the wall force.
  template <class T>
  five_link_swc::ClosedLoop<T> closed_loop(const T& t, const State<T>& x) const {
    const auto tc = base_.torso_command(t, base_state(x));
    const auto k = wall_contact(x);
    return five_link_swc::closed_loop(base_.robot(), config().law, config().shape, config().gains,
                                      q_of(x), qd_of(x), x[Base::kQ5d], x[Base::kW5d], tc[1], k.Q);
  }

  /// The stance-foot ground reaction with the wall force at (t, x).
  template <class T>
  five_link::GroundForce<T> ground_reaction(const T& t, const State<T>& x) const {
    const auto cl = closed_loop(t, x);
    return ground_reaction(x, cl, wall_contact(x));
  }
  template <class T>
  five_link::GroundForce<T> ground_reaction(const State<T>& x,
                                            const five_link_swc::ClosedLoop<T>& cl,
                                            const five_link_wall::Contact<T>& k) const {
    const auto q = q_of(x), qd = qd_of(x);
    const auto& R = base_.robot();
    const T z(0.0);
    const auto th = R.map.to_joint(q), thd = R.map.to_joint(qd), thdd = R.map.to_joint(cl.qdd);
    const multibody::Vector<T, 7> e{z, z, th[0], th[1], th[2], th[3], th[4]};
    const multibody::Vector<T, 7> ed{z, z, thd[0], thd[1], thd[2], thd[3], thd[4]};
    const multibody::Vector<T, 7> edd{z, z, thdd[0], thdd[1], thdd[2], thdd[3], thdd[4]};
    const auto tau = multibody::inverse_dynamics(R.extended, e, ed, edd);
    // The root rows: the total external force the motion needs = ground + wall.
    return five_link::resolve_on_ground(R, std::array<T, 2>{tau[0] - k.force_x, tau[1]});
  }

  template <class T>
  State<T> rhs(const T& t, const State<T>& x) const {
    const auto xb = base_state(x);
    const auto tc = base_.torso_command(t, xb);
    const auto k = wall_contact(x);
    const auto q = q_of(x), qd = qd_of(x);
    const auto cl =
        five_link_swc::closed_loop(base_.robot(), config().law, config().shape, config().gains, q,
                                   qd, x[Base::kQ5d], x[Base::kW5d], tc[1], k.Q);
    const T xdot_com = five_link::com_velocity(base_.robot(), q, qd)[0];
    State<T> f;
    for (int i = 0; i < 5; ++i) {
      f[i] = qd[i];
      f[5 + i] = cl.qdd[i];
    }
    f[Base::kV] = (xdot_com - x[Base::kV]) / T(config().speed_filter_time);
    f[Base::kQ5d] = x[Base::kW5d];
    f[Base::kW5d] = tc[1];
    T dI = tc[2];
    if (wcfg_.hold_force > 0.0) {
      const T F0(wcfg_.hold_force);
      dI = dI * F0 / (F0 + k.force[0] + k.force[1]);
    }
    f[Base::kI] = dI;
    f[Base::kS] = T(1.0);
    f[Base::kX] = xdot_com;
    f[kXFoot] = T(0.0);
    f[kWall] = T(0.0);
    return f;
  }

  template <class T>
  std::array<T, kMaxGuards> guards(const T& t, const State<T>& x) const {
    const auto q = q_of(x);
    const auto k = wall_contact(x);
    const auto cl = closed_loop(t, x);
    const auto F = ground_reaction(x, cl, k);
    const T qb(config().shape.qbar);
    const T d0 = k.penetration[0], d1 = k.penetration[1];
    const T dmax = select(d0 > d1, d0, d1);
    const T w = x[kWall];
    return {
        q[0] - qb,
        -q[0] - qb,
        -five_link::hip_height(base_.robot(), q),
        -five_link::torso_com_height(base_.robot(), q),
        -F.normal,
        -F.friction_margin,
        w * dmax + (w - T(1.0)),
        wcfg_.t_remove < std::numeric_limits<double>::infinity() ? t - T(wcfg_.t_remove) : T(-1.0)};
  }

  template <class T>
  State<T> reset(int i, const T& t, const State<T>& x) const {
    State<T> out = x;
    if (i == kWallContact) return out;
    if (i == kWallRemoved) {
      out[kWall] = T(0.0);
      return out;
    }
    const auto e = base_.exchange(i, t, base_state(x));
    for (int k = 0; k < Base::kDim; ++k) out[k] = e.x_plus[k];
    out[kXFoot] = x[kXFoot] + five_link::swing_foot_position(base_.robot(), q_of(x))[0];
    return out;
  }

  /// The world x of the robot's front point (the larger of the hip's and the torso CoM's) [m].
  double front_x(const State<double>& x) const {
    const auto q = q_of(x);
    const double hx = q[2] * std::sin(q[0]);
    const double tx = hx + base_.robot().params.c * std::sin(q[4]);
    return x[kXFoot] + std::max(hx, tx);
  }

 private:
  Base base_;
  FiveLinkSwcWallConfig wcfg_;
};

static_assert(HybridSystem<FiveLinkSwcWallSystem>);

}  // namespace swc
