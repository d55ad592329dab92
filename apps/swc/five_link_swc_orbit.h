// apps/swc/five_link_swc_orbit.h — the orbit subcommands (`swc fixed-point`, `swc floquet`,
// `swc continue`) on the five-link robot under symmetric walking control with speed control
// (kind five_link with --controller swc-exact | swc-pd; hybrid/five_link_swc_system.h,
// docs/speed-limit-cycles.md): the limit cycle at a constant commanded speed, controller states
// included, by the generic orbit tools (orbits/periodic_orbit.h, orbits/floquet.h,
// orbits/return_map_problem.h) in the post-reset convention of system_orbit.h.
//
// The section: exchange+ (guard 0, q1 = qbar) for a command xdot_d >= 0, exchange- (guard 1,
// -q1 = qbar) for xdot_d < 0. The state (16): q1..q5, qd1..qd5, v, q5d, w5d, I, s, X just after
// the exchange's reset; s = X = 0 there. The solve works on the state just before the exchange,
// where s = T (the step time) and X = the step length, so the orbit gives the mean step speed
// X/s; P does not depend on s and X (the reset zeroes them): two multipliers are exactly 0, and
// with --controller swc-exact the projection onto ydot = 0 adds four more (the output rates are
// reset to 0 whatever they were). Besides the section's trivial 0 the CSVs list the other 15
// multipliers (the "non-trivial" ones, decreasing modulus), zeros included.
//
// The guess (--x0): all 16 states, or the 10 mechanical ones (then v = the CoM's horizontal
// velocity, q5d = q5 with torso control (else q5d_fixed), w5d = 0, I = the value that makes the
// torso reference equal q5 at v, sat^-1(q5) + Gamma1 (v - xdot_d) (else 0), s = X = 0). Without
// --x0: the post-exchange state of the last exchange on the section of a --settle seconds run
// from the zero-manifold state at q1 = 0, qd1 = xdot_d / r0, v = xdot_d.
//
// --ground check (default): lift_off and slip are terminal guards, so a gait that needs the
// ground to pull or to hold more than mu fn has no return map (the solve fails). --ground ignore:
// the foot stays pinned whatever it needs (FiveLinkSwcConfig::ground_guards = false), so
// continuation passes the ground-reaction limit and reports it.
//
// The step's ground reaction (FiveLinkSwcStepStats): the step from x+ is integrated once more by
// swc::integrate (DOP853, rtol 1e-12, atol 1e-12) with dense output at `samples` equally spaced
// times per step (default 400) plus the states just before the exchange, and fn, ft
// (control/five_link_swc.h ground_reaction with the controller's accelerations) evaluated at each.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "five_link_swc_orbit_args.h"
#include "fixed_point.h"
#include "swc/hybrid/five_link_swc_system.h"
#include "swc/io/model_file.h"
#include "swc/orbits/continuation.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/return_map_problem.h"
#include "system_orbit.h"

namespace swc::cli {

/// q1..q5, qd1..qd5, v, q5d, w5d, I, s, X.
const std::vector<std::string>& five_link_swc_state_names();

/// The validated closed loop of the flags (throws swc::InvalidArgument naming the flag):
/// --controller swc-exact | swc-pd, --qbar, --kp/--kd (swc-exact only), the SWC flags; refuses
/// --reset, --legs, --hold, --lean0 and a --speed-profile with more than one breakpoint.
FiveLinkSwcConfig five_link_swc_orbit_config(const std::string& controller, double qbar, double kp,
                                             double kd, const FiveLinkSwcOrbitArgs& a,
                                             const FiveLinkParams& P, const CLI::App& cmd);

/// The section guard of the constant command: 0 (exchange+) for xdot_d >= 0, else 1.
int five_link_swc_section(const FiveLinkSwcSystem& sys);

/// The post-reset guess of --x0 (16 or 10 values, see the top); throws naming --x0.
std::array<double, 16> five_link_swc_guess(const FiveLinkSwcSystem& sys, const std::string& x0);

/// The default guess: the last exchange on `guard` of a t_settle run (see the top).
struct SettledGuess {
  bool ok = false;
  std::string status;  ///< "ok" or "guess_settle_<termination>" / "guess_settle_no_exchange"
  std::string message;
  std::array<double, 16> x{};
  int exchanges = 0;  ///< on `guard`
};
SettledGuess five_link_swc_settled_guess(const FiveLinkSwcSystem& sys, int guard, double t_settle);

/// The ground reaction and the means of one step of an orbit through x_pre (before the reset of
/// `guard`, so x_pre[kS] = T and x_pre[kX] = the step length).
struct FiveLinkSwcStepStats {
  bool ok = false;
  std::string message;
  double min_fn = 0.0;          ///< least normal force over the step [N]
  double max_ft_over_fn = 0.0;  ///< worst |ft|/fn over the samples with fn > 0 (inf if none)
  double q5_mean = 0.0;         ///< time mean of q5 (trapezoid over the samples) [rad]
  double step_length = 0.0;     ///< X before the exchange [m]
  double mean_speed = 0.0;      ///< X / s [m/s]
  double froude = 0.0;          ///< mean_speed^2 / (g r0) (L_G = r0, docs/speed-limit-cycles.md)
  int samples = 0;              ///< states evaluated
};
FiveLinkSwcStepStats five_link_swc_step_stats(const FiveLinkSwcSystem& sys,
                                              const std::array<double, 16>& x_pre, int guard,
                                              int samples);

/// The orbit tools on the loop (instantiated once in the library: swc/orbits/instances.h):
/// solve_from_post, pre_of_post and k-fold section maps.
PostResetOrbit<16> five_link_swc_solve(const FiveLinkSwcSystem& sys,
                                       const std::array<double, 16>& x_post, int guard,
                                       const orbits::FixedPointOptions& opt);
PreState<16> five_link_swc_pre_of_post(const FiveLinkSwcSystem& sys,
                                       const std::array<double, 16>& x_post, int guard,
                                       const orbits::MapOptions& map);
/// x_pre through `times` k-fold return maps (false, x unchanged after a failing one).
bool five_link_swc_relax(const FiveLinkSwcSystem& sys, std::array<double, 16>& x_pre, int guard,
                         int k, int times, const orbits::MapOptions& map);
/// return_map_floquet.
orbits::FloquetResult five_link_swc_floquet(const FiveLinkSwcSystem& sys,
                                            const std::array<double, 16>& x_pre, int guard, int k,
                                            const orbits::FloquetOptions& opt);
/// return_map_problem (G_mu by central differences).
orbits::ContinuationProblem five_link_swc_problem(const FiveLinkSwcSystem& sys,
                                                  const std::string& param, int guard,
                                                  const std::array<double, 16>& x_pre,
                                                  const orbits::ReturnMapProblemOptions& opt);

/// The header of `swc fixed-point`'s CSV on the closed loop: the 16 states just after the
/// exchange, T, residual, status, the command and the step's statistics (xdot_d, step_length,
/// mean_speed, froude, q5_mean, min_fn, max_ft_over_fn), lambda{1..15}_re/_im, modulus{1..15},
/// max_abs_multiplier, classification, certificate, floquet_status, iterations, rank, method,
/// section. run_five_link_swc_fixed_point and --columns take it from here.
std::vector<std::string> five_link_swc_fixed_point_columns();

/// `swc fixed-point` on the closed loop (the columns of five_link_swc_fixed_point_columns); with
/// a.columns it validates the flags and prints them instead (no solve, nothing written).
int run_five_link_swc_fixed_point(const OrbitSolveArgs& a, const std::string& out,
                                  const io::ModelSpec& spec, const CLI::App& cmd,
                                  const Context& ctx);

/// `swc floquet` on the closed loop: the orbit from --orbit (read_from(names) gives the state
/// columns of its row) or solved from --x0 / the settled guess; every route with compare. With
/// a.columns it validates the flags and prints the columns of --out instead.
int run_five_link_swc_floquet(
    const OrbitSolveArgs& a, const std::string& from,
    const std::function<std::vector<double>(const std::vector<std::string>&)>& read_from,
    bool compare, const std::string& out, const io::ModelSpec& spec, const CLI::App& cmd,
    const Context& ctx);

}  // namespace swc::cli
