#include "fixed_point.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "csv_columns.h"
#include "dispatch.h"
#include "five_link_swc_orbit.h"
#include "ops_orbit.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_charts.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/orbits/floquet_routes.h"
#include "swc/orbits/post_reset.h"
#include "system_orbit.h"

namespace swc::cli {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void add_orbit_solve_options(CLI::App& cmd, OrbitSolveArgs& a) {
  add_model_options(cmd, a.model);
  cmd.add_option("--x0", a.x0,
                 "Guess: the state just after the reset, q1,q2,qd1,qd2 [rad, rad/s] (compass, "
                 "required); phi,omega [rad, rad/s] (rimless wheel, default: the closed form of "
                 "the energy balance); q1,q2,q3,q4,q5,qd1,..,qd5 (five_link, required; with "
                 "--legs locked q1,q2,q5,qd1,qd2,qd5); the joints, then <joint>_dot (tree, "
                 "required)")
      ->type_name("X0");
  cmd.add_option("--reset", a.reset,
                 "Reset before each flow: impact (heel strike R1, eq. 16), mirror (R, eq. 9; also "
                 "spelled ideal, as in simulate) or none (compass only; the rimless wheel has its "
                 "own heel strike)")
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"ideal", "mirror"}}))
      ->capture_default_str();
  cmd.add_option("--period", a.period, "Strides k of the period-k orbit, 1..16")
      ->capture_default_str();
  cmd.add_option("--max-iterations", a.max_iterations, "Ceres iterations, >= 1")
      ->capture_default_str();
  cmd.add_option("--tol", a.tol, "Converged when |S(z) - z|_2 <= tol")->capture_default_str();
  cmd.add_option("--rtol", a.rtol, "DOP853 tolerance of the stride map (rtol = atol)")
      ->capture_default_str();
  cmd.add_option("--controller", a.controller,
                 "Orbits of: none (the passive stride map) or the SWC closed loop, swc-exact or "
                 "swc-pd (the return map on the exchange q1 = qbar, with the reset of --reset: "
                 "impact R1 or mirror R); compass only")
      ->capture_default_str();
  cmd.add_option("--kp", a.gains.kp, "SWC PD proportional gain [N m/rad]")->capture_default_str();
  cmd.add_option("--kd", a.gains.kd, "SWC PD derivative gain [N m s/rad]")->capture_default_str();
  cmd.add_option("--qbar", a.qbar, "SWC switching angle, 0 < qbar < pi/2 [rad]")
      ->capture_default_str();
  cmd.add_option("--legs", a.legs,
                 "five_link: springy (the prismatic legs with their springs, 10 states) or locked "
                 "(legs held at r0, 6 states)")
      ->capture_default_str();
  cmd.add_option("--hold", a.hold,
                 "five_link: components held at the guess: auto (q5,qd5 when the torso is a free "
                 "rotor, m_t c = 0; else none), none, or a list of state names; tree: none (auto) "
                 "or a list of state names")
      ->capture_default_str();
  cmd.add_option("--method", a.method,
                 "Multipliers by: saltation (variational equations + saltation, periodic QR), "
                 "jet (Ceres Jets of the stride map), fd (central differences) or cvodes (CVODES "
                 "forward sensitivities)")
      ->capture_default_str();
  add_five_link_swc_orbit_options(cmd, a.swc_orbit);
}

ResetKind parse_reset(const std::string& name) {
  if (name == "impact") return ResetKind::Impact;
  if (name == "mirror") return ResetKind::Ideal;
  if (name == "none") return ResetKind::None;
  throw InvalidArgument("--reset = " + name + ": expected impact, mirror (or ideal) or none");
}

void validate_solver_options(const OrbitSolveArgs& a) {
  if (!(a.period >= 1 && a.period <= 16))
    throw InvalidArgument("--period = " + std::to_string(a.period) + ": expected 1 <= k <= 16");
  if (!(a.max_iterations >= 1))
    throw InvalidArgument("--max-iterations = " + std::to_string(a.max_iterations) +
                          ": expected >= 1");
  if (!(std::isfinite(a.tol) && a.tol > 0.0 && a.tol < 1.0))
    throw InvalidArgument("--tol = " + format_double(a.tol) + ": expected 0 < tol < 1");
  if (!(std::isfinite(a.rtol) && a.rtol >= 1e-15 && a.rtol <= 1e-6))
    throw InvalidArgument("--rtol = " + format_double(a.rtol) + ": expected 1e-15 <= rtol <= 1e-6");
}

OrbitSetup orbit_setup(const OrbitSolveArgs& a) {
  OrbitSetup s;
  s.P = load_model(a.model);
  s.reset = parse_reset(a.reset);
  validate_solver_options(a);
  if (a.method != "saltation" && a.method != "jet" && a.method != "fd" && a.method != "cvodes")
    throw InvalidArgument("--method = " + a.method + ": expected saltation, jet, fd or cvodes");
  if (a.controller != "none" && a.controller != "swc-exact" && a.controller != "swc-pd")
    throw InvalidArgument("--controller = " + a.controller +
                          ": expected none, swc-exact or swc-pd");
  {
    CompassSystemConfig c;
    c.model = s.P;
    c.reset = s.reset;
    s.passive.emplace(c);
  }
  if (a.controller != "none") {
    if (s.reset == ResetKind::None)
      throw InvalidArgument("--reset = none is invalid with --controller " + a.controller +
                            ": expected impact or mirror (the reset at the exchange)");
    CompassSystemConfig c;
    c.model = s.P;
    c.controller = a.controller == "swc-exact" ? ControllerKind::SwcExact : ControllerKind::SwcPd;
    c.reset = s.reset;
    require(a.qbar > 0.0 && a.qbar < std::numbers::pi / 2, "qbar", a.qbar, "0 < qbar < pi/2 [rad]");
    require_finite("kp", a.gains.kp);
    require_finite("kd", a.gains.kd);
    c.qbar = a.qbar;
    c.gains = a.gains;
    c.validate();
    s.loop.emplace(c);
  }
  s.period = a.period;
  s.solve = solve_options(a, 4);
  s.floquet = floquet_options(a, s.solve.map);
  return s;
}

orbits::FixedPointOptions solve_options(const OrbitSolveArgs& a, int dim, std::vector<int> fixed) {
  orbits::FixedPointOptions o;
  o.k = a.period;
  o.fixed = std::move(fixed);
  o.max_iterations = a.max_iterations;
  o.residual_tol = a.tol;
  o.map.rtol = a.rtol;
  o.map.atol = a.rtol;
  o.validate(dim);
  return o;
}

orbits::FloquetOptions floquet_options(const OrbitSolveArgs& a, const orbits::MapOptions& map) {
  orbits::FloquetOptions f;
  f.method = floquet_method(a.method);
  f.map = map;
  f.closure_tol = std::max(1e-7, 10.0 * a.tol);
  f.validate();
  return f;
}

Touchdown touchdown_of(const OrbitSetup& s, const State4<double>& x_post) {
  Touchdown t;
  if (s.loop) {
    // The closed loop: the state just before the next exchange, in canonical form.
    const orbits::PreState<4> p = orbits::pre_of_post(*s.loop, x_post, 0, s.solve.map);
    t.z = compass::to_canonical(s.P, p.x);
    t.ok = p.ok;
    if (!p.ok) {
      t.status = p.status;
      t.message = p.message;
    }
    return t;
  }
  // The passive flow from x_post to the touchdown (no reset first: the map F of the robot with
  // ResetKind::None), in canonical coordinates.
  CompassSystemConfig c;
  c.model = s.P;
  c.reset = ResetKind::None;
  const CompassSystem flow(c);
  const auto r = orbits::chart_map(flow, CompassCanonicalChart{},
                                   compass::to_canonical(s.P, x_post), 0, 1, s.solve.map, &t.z);
  t.ok = r.ok();
  if (!t.ok) {
    t.z = compass::to_canonical(s.P, r.x);
    t.status = std::string("guess_flow_") + orbits::to_string(r.status);
    t.message = r.message;
  }
  return t;
}

SolvedOrbit solve_orbit(const OrbitSetup& s, const State4<double>& x0_post) {
  SolvedOrbit o;
  o.x_post = {kNaN, kNaN, kNaN, kNaN};
  o.z_post = o.x_post;
  if (s.loop) {
    const orbits::PostResetOrbit<4> r = orbits::solve_from_post(*s.loop, x0_post, 0, s.solve);
    o.converged = r.converged;
    o.status = r.status;
    o.shooting = r.solve;
    o.z_pre = compass::to_canonical(s.P, r.x_pre);
    o.x_post = r.x_post;
    o.z_post = compass::to_canonical(s.P, r.x_post);
    return o;
  }
  State4<double> z0 = compass::to_canonical(s.P, x0_post);
  if (s.reset != ResetKind::None) {
    const Touchdown f = touchdown_of(s, x0_post);
    if (!f.ok) {
      o.status = f.status;
      o.shooting.message = f.message;
      o.shooting.residual = std::numeric_limits<double>::infinity();
      o.x_post = x0_post;
      o.z_post = z0;
      return o;
    }
    z0 = f.z;
  }
  o.shooting = orbits::return_map_fixed_point(*s.passive, z0, 0, s.solve, CompassCanonicalChart{});
  o.z_pre = o.shooting.x;
  o.converged = o.shooting.converged();
  o.status = orbits::to_string(o.shooting.status);
  o.x_post = s.passive->reset(0, 0.0, compass::to_velocity(s.P, o.z_pre));
  o.z_post = compass::to_canonical(s.P, o.x_post);
  return o;
}

orbits::FloquetResult floquet_by(const OrbitSetup& s, const State4<double>& z_pre,
                                 orbits::FloquetMethod method) {
  orbits::FloquetOptions fo = s.floquet;
  fo.method = method;
  if (s.loop)  // in velocity coordinates
    return orbits::return_map_floquet(*s.loop, compass::to_velocity(s.P, z_pre), 0, s.period, fo);
  return orbits::return_map_floquet(*s.passive, z_pre, 0, s.period, fo, CompassCanonicalChart{});
}

int report_not_converged(const std::string& status, double residual, int iterations,
                         const std::string& message, const std::string& out) {
  fmt::print(stderr,
             "swc fixed-point: not converged ({}): |P(x) - x| = {:.3e} after {} iterations{}{}; "
             "wrote {}\n",
             status, residual, iterations, message.empty() ? "" : ": ", message, out);
  return kExitNumerical;
}

int report_multipliers_failed(const std::string& status, const std::string& message,
                              const std::string& out) {
  fmt::print(stderr, "swc fixed-point: multipliers failed ({}): {}; wrote {}\n", status, message,
             out);
  return kExitNumerical;
}

orbits::FloquetMethod floquet_method(const std::string& name) {
  return name == "jet"      ? orbits::FloquetMethod::Jet
         : name == "fd"     ? orbits::FloquetMethod::CentralDifference
         : name == "cvodes" ? orbits::FloquetMethod::Cvodes
                            : orbits::FloquetMethod::Saltation;
}

WheelOrbitSetup wheel_orbit_setup(const OrbitSolveArgs& a, const io::ModelSpec& spec) {
  WheelOrbitSetup s;
  s.model = spec.rimless_wheel(a.model.command);
  validate_solver_options(a);
  if (a.method == "cvodes")
    throw InvalidArgument(
        "--method cvodes is not supported for kind rimless_wheel: expected "
        "saltation, jet or fd (the CVODES sensitivity route is the compass "
        "stride map's)");
  if (a.method != "saltation" && a.method != "jet" && a.method != "fd")
    throw InvalidArgument("--method = " + a.method + ": expected saltation, jet or fd");
  s.wheel = RimlessWheel(s.model.params());
  s.period = a.period;
  s.solve = solve_options(a, 2);
  s.floquet = floquet_options(a, s.solve.map);
  if (!a.x0.empty()) {
    const auto v = parse_state(a.x0, "--x0", {"phi", "omega"});
    s.guess = {v[0], v[1]};
    s.guess_given = true;
  } else {
    // The energy balance of one step (models/rimless_wheel.h): just after the impact the gait
    // is at (gamma - alpha, cos(2 alpha) omega*).
    const auto& p = s.wheel.params();
    s.guess = {p.gamma - p.alpha, std::cos(2.0 * p.alpha) * s.wheel.fixed_point_omega()};
  }
  return s;
}

namespace {

struct FixedPointArgs {
  OrbitSolveArgs orbit;
  std::string out;
};

/// The rimless wheel's --out header: the state just after and just before the impact, the solve
/// and its one section multiplier.
std::vector<std::string> wheel_fixed_point_columns() {
  return {"phi",
          "omega",
          "phi_minus",
          "omega_minus",
          "T",
          "residual",
          "status",
          "lambda1_re",
          "lambda1_im",
          "modulus1",
          "classification",
          "certificate",
          "floquet_status",
          "iterations",
          "rank",
          "method"};
}

/// The compass's --out header: the orbit after the reset, its touchdown momenta, the solve and
/// the three section multipliers.
std::vector<std::string> compass_fixed_point_columns() {
  return {"q1",
          "q2",
          "qd1",
          "qd2",
          "p1",
          "p2",
          "T",
          "residual",
          "status",
          "lambda1_re",
          "lambda1_im",
          "lambda2_re",
          "lambda2_im",
          "lambda3_re",
          "lambda3_im",
          "modulus1",
          "modulus2",
          "modulus3",
          "classification",
          "certificate",
          "section_trivial",
          "floquet_status",
          "iterations",
          "rank",
          "method"};
}

int run_rimless_wheel(const FixedPointArgs& a, const io::ModelSpec& spec, const Context& ctx) {
  const WheelOrbitSetup s = wheel_orbit_setup(a.orbit, spec);
  require_outputs({{"--out", a.out}}, {{"--model", a.orbit.model.file}});
  if (a.orbit.columns) return print_csv_columns({{"orbit", wheel_fixed_point_columns()}});
  const PostResetOrbit<2> o = solve_from_post(s.wheel, s.guess, 0, s.solve);
  orbits::FloquetResult f;
  if (o.converged) f = orbits::return_map_floquet(s.wheel, o.x_pre, 0, s.period, s.floquet);
  std::complex<double> lam(kNaN, kNaN);
  if (f.ok)
    for (int i = 0; i < static_cast<int>(f.multipliers.size()); ++i)
      if (i != f.trivial_index) lam = f.multipliers[i];
  const char* cls = f.ok ? orbits::to_string(f.classification) : "none";
  const std::string f_status = f.status_text();

  const std::vector<std::string> notes = {
      fmt::format("rimless wheel: fixed point of the return map on the heel strike, k = {}; "
                  "guess {} ({}, {}) just after the impact; Ceres LM on (phi-, omega-)",
                  s.period, s.guess_given ? "--x0" : "from the energy balance", s.guess[0],
                  s.guess[1]),
      fmt::format("phi,omega just after the impact; phi_minus,omega_minus just before it; "
                  "lambda1: the multiplier of the section map by {} (its trivial 0 left out)",
                  a.orbit.method)};
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(spec), notes});
  w.header(wheel_fixed_point_columns());
  w.row({o.x_post[0], o.x_post[1], o.x_pre[0], o.x_pre[1], o.solve.period, o.solve.residual,
         o.status, lam.real(), lam.imag(), std::abs(lam), cls, f.ok ? f.section_trivial : kNaN,
         f_status, o.solve.iterations, o.solve.jacobian_rank, a.orbit.method});
  w.commit();

  if (!o.converged)
    return report_not_converged(o.status, o.solve.residual, o.solve.iterations, o.solve.message,
                                a.out);
  fmt::print(stderr,
             "swc fixed-point: converged, x* = ({:.10f}, {:.10f}) just after the impact, x- = "
             "({:.10f}, {:.10f}), T = {:.10f} s, |P(x) - x| = {:.2e}, rank {} of 2, {} "
             "iterations\n",
             o.x_post[0], o.x_post[1], o.x_pre[0], o.x_pre[1], o.solve.period, o.solve.residual,
             o.solve.jacobian_rank, o.solve.iterations);
  if (!f.ok) return report_multipliers_failed(f_status, f.message, a.out);
  fmt::print(stderr,
             "swc fixed-point: multiplier ({}): {:.10f}{:+.10f}i (|.| {:.10f}); {}, certificate "
             "{:.2e}; wrote {}\n",
             a.orbit.method, lam.real(), lam.imag(), std::abs(lam), cls, f.section_trivial, a.out);
  return kExitOk;
}

/// The compass's --out row: the orbit after the reset, its touchdown momenta, the solve and the
/// three section multipliers (NaN where there are none).
void write_compass_row(const FixedPointArgs& a, const Context& ctx, const OrbitSetup& s,
                       const SolvedOrbit& o, const orbits::FloquetResult& f,
                       const std::vector<std::complex<double>>& lam) {
  std::vector<std::string> notes = {
      s.loop ? fmt::format("fixed point of the closed loop's return map on exchange+ (q1 = qbar "
                           "= {}), controller {}, kp {}, kd {}, reset {}, k = {}; state just "
                           "after the reset; Ceres LM on all 4 components before it",
                           a.orbit.qbar, a.orbit.controller, a.orbit.gains.kp, a.orbit.gains.kd,
                           a.orbit.reset, s.period)
             : fmt::format("fixed point of the stride map x -> {}(F(x)), k = {}; state just "
                           "after the reset; Ceres LM on all 4 components of the touchdown "
                           "state",
                           a.orbit.reset, s.period),
      fmt::format("multipliers of the section map by {} (the trivial 0 of the 4x4 Jacobian left "
                  "out), decreasing modulus; certificate: see orbits/floquet.h",
                  a.orbit.method)};
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(s.P), notes});
  w.header(compass_fixed_point_columns());
  std::array<std::complex<double>, 3> l3;
  for (int i = 0; i < 3; ++i)
    l3[i] = i < static_cast<int>(lam.size()) ? lam[i] : std::complex<double>(kNaN, kNaN);
  const char* cls = f.ok ? orbits::to_string(f.classification) : "none";
  const std::string f_status = f.status_text();  // a CsvCell does not copy its text
  w.row({o.x_post[0],
         o.x_post[1],
         o.x_post[2],
         o.x_post[3],
         o.z_post[2],
         o.z_post[3],
         o.shooting.period,
         o.shooting.residual,
         o.status,
         l3[0].real(),
         l3[0].imag(),
         l3[1].real(),
         l3[1].imag(),
         l3[2].real(),
         l3[2].imag(),
         std::abs(l3[0]),
         std::abs(l3[1]),
         std::abs(l3[2]),
         cls,
         f.ok ? f.certificate : kNaN,
         f.ok ? f.section_trivial : kNaN,
         f_status,
         o.shooting.iterations,
         o.shooting.jacobian_rank,
         a.orbit.method});
  w.commit();
}

/// The passive compass or its SWC closed loop (OrbitSetup): the fixed point from --x0 and its
/// multipliers by --method.
int run_compass(const FixedPointArgs& a, const Context& ctx) {
  if (a.orbit.x0.empty())
    throw InvalidArgument(
        "--x0 is required for kind compass: expected the guess q1,q2,qd1,qd2 "
        "just after the reset");
  const OrbitSetup s = orbit_setup(a.orbit);
  const State4<double> x0 = parse_state4(a.orbit.x0, "--x0", {"q1", "q2", "qd1", "qd2"});
  require_passive_state(s.P, x0, "--x0");
  require_outputs({{"--out", a.out}}, {{"--model", a.orbit.model.file}});
  if (a.orbit.columns) return print_csv_columns({{"orbit", compass_fixed_point_columns()}});

  const SolvedOrbit o = solve_orbit(s, x0);
  orbits::FloquetResult f;
  if (o.converged) f = floquet_by(s, o.z_pre, floquet_method(a.orbit.method));
  const auto lam = orbits::section_multipliers(f);
  const char* cls = f.ok ? orbits::to_string(f.classification) : "none";
  const std::string f_status = f.status_text();
  write_compass_row(a, ctx, s, o, f, lam);

  if (!o.converged) {
    fmt::print(stderr,
               "swc fixed-point: not converged ({}): |S(z) - z| = {:.3e} after {} "
               "iterations{}{}; wrote {}\n",
               o.status, o.shooting.residual, o.shooting.iterations,
               o.shooting.message.empty() ? "" : ": ", o.shooting.message, a.out);
    return kExitNumerical;
  }
  fmt::print(stderr,
             "swc fixed-point: converged, x* = ({:.10f}, {:.10f}, {:.10f}, {:.10f}), T = {:.10f} "
             "s, |S(z) - z| = {:.2e}, rank {} of 4, {} iterations\n",
             o.x_post[0], o.x_post[1], o.x_post[2], o.x_post[3], o.shooting.period,
             o.shooting.residual, o.shooting.jacobian_rank, o.shooting.iterations);
  if (!f.ok) return report_multipliers_failed(f_status, f.message, a.out);
  std::string ls;
  for (const auto& l : lam)
    ls += fmt::format(" {:.10f}{:+.10f}i (|.| {:.10f})", l.real(), l.imag(), std::abs(l));
  fmt::print(stderr, "swc fixed-point: multipliers ({}):{}; {}, certificate {:.2e}; wrote {}\n",
             a.orbit.method, ls, cls, f.certificate, a.out);
  return kExitOk;
}

int run(const FixedPointArgs& a, const CLI::App& cmd, const Context& ctx) {
  if (a.out.empty() && !a.orbit.columns) throw CLI::RequiredError("--out");
  const io::ModelSpec spec = load_model_spec(a.orbit.model);
  const Dispatch d = dispatch(spec, registry::Command::FixedPoint, cmd, a.orbit.controller);
  if (d.route == registry::Route::FiveLinkSwc)
    return run_five_link_swc_fixed_point(a.orbit, a.out, spec, cmd, ctx);
  refuse_flags(cmd, five_link_swc_orbit_flags(), d.kind->name,
               "it is the five-link SWC closed loop's (kind five_link with --controller "
               "swc-exact|swc-pd)");
  switch (d.route) {
    case registry::Route::RimlessWheel: return run_rimless_wheel(a, spec, ctx);
    case registry::Route::Generic: {
      const KindOrbit k = kind_orbit(a.orbit, spec, *d.kind, true);
      require_outputs({{"--out", a.out}}, {{"--model", a.orbit.model.file}});
      if (a.orbit.columns)
        return print_csv_columns({{"orbit", ops_fixed_point_columns(k.ops.state_names)}});
      return run_ops_fixed_point(k.ops, k.orbit, a.orbit.method, a.out, spec, ctx);
    }
    case registry::Route::Compass: return run_compass(a, ctx);
    default:
      throw InternalError(std::string("swc fixed-point has no route ") +
                          registry::to_string(d.route));
  }
}

}  // namespace

void add_fixed_point_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<FixedPointArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fixed-point",
      "Find a period-k periodic gait from a guess --x0 (the state just after the reset), with "
      "its Floquet multipliers: the passive compass's stride map, or the rimless wheel's, the "
      "five-link robot's or a tree's return map on the heel strike.");
  cmd->footer(
      "Example (passive compass gait on a 3 degree slope):\n"
      "  swc fixed-point --model data/models/compass_slope.json --reset impact "
      "--x0=-0.2,0.3,1.1,0.3 --out gait.csv\n"
      "Example (rimless wheel, docs/models.md; --x0 phi,omega optional):\n"
      "  swc fixed-point --model rw.json --out fp.csv\n"
      "Example (kind tree, a heel strike with impact.relabel; --x0 required; five_link alike, "
      "--legs springy|locked, --hold):\n"
      "  swc fixed-point --model data/models/compass_slope_tree.json --x0=-0.2,0.5,1.0,-0.7 "
      "--out gait.csv\n"
      "Example (the five-link SWC closed loop: kind five_link with --controller "
      "swc-exact|swc-pd, docs/speed-limit-cycles.md; --x0 its 16 states or the 10 mechanical "
      "ones, default: a --settle run):\n"
      "  swc fixed-point --model data/models/skipper.json --controller swc-exact --speed-control "
      "torso --speed 0.5 --qbar 0.25 --out gait.csv\n"
      "Columns (one row): the orbit's state just after the reset in the kind's state names "
      "[rad, m, rad/s, m/s] (the compass adds its momenta p1,p2 [kg m^2/s], the rimless wheel "
      "the state just before the impact, *_minus); T [s]; residual (|P(x) - x|; the compass: "
      "|S(z) - z| on the touchdown state), status; for the five-link SWC closed loop its step: "
      "xdot_d, step_length [m], mean_speed [m/s], froude, q5_mean [rad], min_fn [N], "
      "max_ft_over_fn; the multipliers of an n-state section map but its trivial 0, "
      "lambda{1..n-1}_re, lambda{1..n-1}_im, modulus{1..n-1} (decreasing modulus, nan when "
      "there are none); classification, certificate, floquet_status (the Floquet analysis); "
      "iterations, rank (of the residual's Jacobian over the free components: all of them = "
      "isolated), method. --columns prints the exact list for a model and options, e.g. swc "
      "fixed-point --model data/models/compass_slope.json --x0=-0.2,0.3,1.1,0.3 --columns.\n"
      "Exit codes: 0 converged; 1 not converged or multipliers failed (the row is written with "
      "its status); 2 bad input (nothing written); 3 internal error.");
  add_orbit_solve_options(*cmd, a->orbit);
  auto* out = cmd->add_option("--out", a->out,
                              "Output CSV: one row, the orbit and its multipliers (required but "
                              "with --columns)")
                  ->type_name("FILE");
  cmd->add_flag("--columns", a->orbit.columns,
                "Check the arguments as a run would, write nothing, and print the columns of "
                "the CSV this run would write (model kind, controller, --legs) on stdout; no "
                "solve")
      ->excludes(out);
  cmd->callback([a, cmd, &ctx, exit_code] { *exit_code = run(*a, *cmd, ctx); });
}

}  // namespace swc::cli
