// apps/swc/fixed_point.h — `swc fixed-point`: a period-k fixed point of the passive stride map
// from a guess, with its Floquet multipliers; and the orbit options `swc floquet` shares.
//
// The map. With the reset pre (--reset impact: R1 of eq. 16, the physical heel strike; mirror: R
// of eq. 9; none) and the passive flow F to touchdown (eq. 10), the user's state x is the one
// just AFTER the reset (velocity form (q1, q2, qd1, qd2)); the stride map on it is
// x -> pre(F(x)), k times. The solve works on the conjugate map S = (F∘pre)^k on the touchdown
// state z = F(x) (canonical, BEFORE the reset): the return map of CompassSystem's touchdown guard
// (controller None, reset pre) in the canonical chart (hybrid/compass_charts.h). The guess is
// z0 = F(x0) (one flow from --x0), the solution z* gives x* = pre(z*) in velocity form. Both maps
// have the same multipliers.
//
// The solve (orbits/periodic_orbit.h with the chart): Ceres Levenberg–Marquardt on r(z) = S(z) - z
// over all four components of z. Since S maps into the section q1 + q2 = 2 slope, r1 + r2 = 2 slope
// - (z1 + z2) enforces the section; the rank of dr/dz = J - I at z* is 4 minus the number of
// multipliers equal to 1: 4 for an isolated (dissipative) gait, 2 on the conservative Fix(F∘R)
// surface (the energy and the family directions), where LM's minimum-norm steps converge to a
// nearby point of the family. The rank is reported.
//
// Multipliers: return_map_floquet (orbits/floquet.h; saltation | jet | fd | cvodes) at z* in the
// canonical chart; the three of the section map (the trivial 0 of the 4x4 Jacobian is left out,
// its modulus is part of the certificate), decreasing modulus.
//
// --controller swc-exact|swc-pd: the SWC closed loop (hybrid/compass_system.h) instead, its
// return map on the exchange guard q1 = qbar with the reset of --reset (impact: R1, mirror: the
// ideal R), solved by orbits/post_reset.h from the same post-reset --x0 and analysed by
// return_map_floquet (orbits/floquet.h; eigenvectors then in velocity coordinates).
// Kind rimless_wheel: its return map on the heel strike (WheelOrbitSetup below), state (phi,
// omega) just after the impact; --x0 is optional (the closed form of the energy balance).
// Kind five_link: its return map on the heel strike, springy or locked legs (ops_orbit.h, the
// five-link registration lib/src/registry/kinds/five_link.cc); with --controller swc-exact|swc-pd
// the SWC closed loop with speed control, its return map on the exchange (five_link_swc_orbit.h).
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "five_link_swc_orbit_args.h"
#include "swc/hybrid/compass_system.h"
#include "swc/io/model_file.h"
#include "swc/models/rimless_wheel.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/periodic_orbit.h"

namespace swc::cli {

/// The flags of one passive orbit: model, reset, period, guess and solver options.
struct OrbitSolveArgs {
  ModelArgs model;
  std::string x0;  ///< "q1,q2,qd1,qd2" just after the reset
  std::string reset = "impact";
  int period = 1;
  int max_iterations = 50;
  double tol = 1e-10;
  double rtol = 1e-13;  ///< DOP853 tolerances of the stride map (rtol = atol)
  std::string method = "saltation";
  std::string controller = "none";  ///< none: the passive stride map; swc-*: the closed loop
  SwcGains gains;                   ///< --kp, --kd (SWC PD)
  double qbar = 0.3;                ///< --qbar (SWC)
  std::string legs = "springy";     ///< --legs (five_link): springy or locked
  std::string hold = "auto";        ///< --hold (five_link): auto, none or state names
  FiveLinkSwcOrbitArgs swc_orbit;   ///< five_link with --controller swc-*: the SWC closed loop
  bool columns = false;  ///< --columns: print the output's columns, no solve, nothing written
};

/// Adds --model, --set, --x0, --reset, --period, --max-iterations, --tol, --rtol, --method,
/// --controller, --kp, --kd, --qbar, --legs, --hold and the five-link SWC flags
/// (five_link_swc_orbit_args.h).
void add_orbit_solve_options(CLI::App& cmd, OrbitSolveArgs& a);

/// --reset impact | mirror (ideal) | none; throws swc::InvalidArgument.
ResetKind parse_reset(const std::string& name);

/// Checks --period (1..16), --max-iterations (>= 1), --tol (0, 1) and --rtol [1e-15, 1e-6], the
/// options every model kind's orbit solve shares; throws swc::InvalidArgument naming the flag.
void validate_solver_options(const OrbitSolveArgs& a);

/// The solve options every kind's orbit commands take from --period, --max-iterations, --tol and
/// --rtol (validated for a state of `dim` components with `fixed` held), and the Floquet options
/// on the same integrator (--method; closure tolerance max(1e-7, 10 tol)).
orbits::FixedPointOptions solve_options(const OrbitSolveArgs& a, int dim,
                                        std::vector<int> fixed = {});
orbits::FloquetOptions floquet_options(const OrbitSolveArgs& a, const orbits::MapOptions& map);

/// A validated set of options (throws swc::InvalidArgument naming the flag).
struct OrbitSetup {
  CompassParams P;
  ResetKind reset = ResetKind::Impact;
  int period = 1;
  orbits::FixedPointOptions solve;  ///< k = --period, all four components free
  orbits::FloquetOptions floquet;
  /// The passive robot with the reset of --reset: its touchdown guard's return map in the
  /// canonical chart is the stride map S.
  std::optional<CompassSystem> passive;
  /// --controller swc-exact | swc-pd: the closed loop, whose orbits are fixed points of the
  /// return map on its exchange guard (guard 0, q1 = qbar) with the reset of --reset (impact:
  /// R1, mirror: the ideal R). Empty for the passive stride map.
  std::optional<CompassSystem> loop;
};
OrbitSetup orbit_setup(const OrbitSolveArgs& a);

/// The outcome of a solve from a post-reset guess.
struct SolvedOrbit {
  bool converged = false;
  std::string status;                     ///< "converged" or why not
  orbits::FixedPointSummary<4> shooting;  ///< passive: in canonical coordinates
  State4<double> z_pre{};   ///< z* (canonical, before the reset), the last iterate if failed
  State4<double> x_post{};  ///< pre(z*) in velocity form (NaN when unknown)
  State4<double> z_post{};  ///< the same in canonical form
};
SolvedOrbit solve_orbit(const OrbitSetup& s, const State4<double>& x0_post);

/// The touchdown state z = F(x) (canonical) of a post-reset state x (the closed loop: the state
/// before its next exchange), for an orbit given by its post-reset state; ok = false with a
/// status ("guess_flow_<section status>") when the flow fails.
struct Touchdown {
  bool ok = false;
  std::string status, message;
  State4<double> z{};  ///< canonical (the last state reached on failure)
};
Touchdown touchdown_of(const OrbitSetup& s, const State4<double>& x_post);

/// The Floquet analysis by one route (saltation, Jets, central differences or CVODES), with the
/// options of s.
orbits::FloquetResult floquet_by(const OrbitSetup& s, const State4<double>& z_pre,
                                 orbits::FloquetMethod method);

/// The rimless wheel (kind rimless_wheel) under the same flags: its return map on the heel-strike
/// guard, state (phi, omega) just after the impact.
struct WheelOrbitSetup {
  io::RimlessWheelModel model;
  RimlessWheel wheel{RimlessWheelParams{}};
  int period = 1;
  orbits::FixedPointOptions solve;
  orbits::FloquetOptions floquet;
  std::array<double, 2> guess{};  ///< --x0, or the closed form (gamma - alpha, cos(2 alpha) w*)
  bool guess_given = false;
};
/// Validates the flags for the wheel (--method cvodes refused); the options it does not take
/// were refused by dispatch() (dispatch.h, the wheel's registration).
WheelOrbitSetup wheel_orbit_setup(const OrbitSolveArgs& a, const io::ModelSpec& spec);
/// `swc fixed-point`'s line for an orbit that did not converge, and for multipliers that failed
/// (the row was written to `out`); both return kExitNumerical.
int report_not_converged(const std::string& status, double residual, int iterations,
                         const std::string& message, const std::string& out);
int report_multipliers_failed(const std::string& status, const std::string& message,
                              const std::string& out);

/// FloquetMethod of a --method name: saltation, jet, fd or cvodes.
orbits::FloquetMethod floquet_method(const std::string& name);

void add_fixed_point_command(CLI::App& app, const Context& ctx, int* exit_code);

}  // namespace swc::cli
