#include "five_link_swc_orbit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "csv_columns.h"
#include "ops_orbit.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/integrate/integrate.h"
#include "swc/io/csv_writer.h"
#include "swc/orbits/section_map.h"
#include "system_floquet.h"

namespace swc::cli {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
using Sys = FiveLinkSwcSystem;

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

/// What the solve and the Floquet analysis share.
struct SwcOrbitSetup {
  FiveLinkSwcConfig config;
  int period = 1;
  orbits::FixedPointOptions solve;
  orbits::FloquetOptions floquet;
};

SwcOrbitSetup swc_orbit_setup(const OrbitSolveArgs& a, const io::ModelSpec& spec,
                              const CLI::App& cmd) {
  SwcOrbitSetup s;
  s.config = five_link_swc_orbit_config(a.controller, a.qbar, a.gains.kp, a.gains.kd, a.swc_orbit,
                                        spec.five_link(a.model.command), cmd);
  validate_solver_options(a);
  if (a.method != "saltation" && a.method != "jet" && a.method != "fd" && a.method != "cvodes")
    throw InvalidArgument("--method = " + a.method + ": expected saltation, jet, fd or cvodes");
  s.period = a.period;
  s.solve = solve_options(a, Sys::kDim);
  s.floquet = floquet_options(a, s.solve.map);
  return s;
}

/// The guess of the flags: --x0, or the settled run's (ok = false with its status).
SettledGuess guess_of(const Sys& sys, const std::string& x0, int guard, double settle) {
  if (!x0.empty()) {
    SettledGuess g;
    g.ok = true;
    g.status = "ok";
    g.x = five_link_swc_guess(sys, x0);
    return g;
  }
  return five_link_swc_settled_guess(sys, guard, settle);
}

std::string section_name(const Sys& sys, int guard) {
  return sys.guard(guard).name;
}

}  // namespace

void add_five_link_swc_orbit_options(CLI::App& cmd, FiveLinkSwcOrbitArgs& a) {
  add_five_link_swc_options(cmd, a.swc);
  cmd.add_option("--ground", a.ground,
                 "Five-link SWC orbits: check (lift_off and slip end the step: no gait needs the "
                 "ground to pull or to hold more than mu fn) or ignore (the foot stays pinned: "
                 "gaits past the ground-reaction limit, reported by min_fn, max_ft_over_fn)")
      ->capture_default_str();
  cmd.add_option("--settle", a.settle,
                 "Five-link SWC orbits without --x0: the run [s] whose last exchange is the guess")
      ->capture_default_str();
  cmd.add_option("--reaction-samples,--samples", a.samples,
                 "Five-link SWC orbits: dense-output samples per step of the ground reaction "
                 "(also spelled --samples)")
      ->capture_default_str();
}

const std::vector<std::string>& five_link_swc_orbit_flags() {
  static const std::vector<std::string> f = [] {
    std::vector<std::string> v = five_link_swc_flags();
    for (const char* s : {"--ground", "--settle", "--reaction-samples"}) v.emplace_back(s);
    return v;
  }();
  return f;
}

const std::vector<std::string>& five_link_swc_state_names() {
  static const std::vector<std::string> n = {"q1",  "q2",  "q3", "q4",  "q5",  "qd1", "qd2", "qd3",
                                             "qd4", "qd5", "v",  "q5d", "w5d", "I",   "s",   "X"};
  return n;
}

FiveLinkSwcConfig five_link_swc_orbit_config(const std::string& controller, double qbar, double kp,
                                             double kd, const FiveLinkSwcOrbitArgs& a,
                                             const FiveLinkParams& P, const CLI::App& cmd) {
  if (controller != "swc-exact" && controller != "swc-pd")
    throw InvalidArgument("--controller = " + controller +
                          ": expected swc-exact or swc-pd for kind five_link (or none: the "
                          "passive robot)");
  FiveLinkSwcConfig c = five_link_swc_config(a.swc, controller, qbar, kp, kd, P, cmd);
  if (c.speed_profile.size() != 1)
    throw InvalidArgument("--speed-profile = \"" + a.swc.speed_profile + "\" has " +
                          std::to_string(c.speed_profile.size()) +
                          " breakpoints: a limit cycle needs a constant command (--speed V)");
  if (a.ground != "check" && a.ground != "ignore")
    throw InvalidArgument("--ground = " + a.ground + ": expected check or ignore");
  c.ground_guards = a.ground == "check";
  require(std::isfinite(a.settle) && a.settle > 0.0 && a.settle <= 1000.0, "--settle", a.settle,
          "0 < settle <= 1000 [s]");
  require(a.samples >= 10 && a.samples <= 100000, "--reaction-samples", a.samples,
          "10 <= samples <= 100000 per step");
  c.validate();
  return c;
}

int five_link_swc_section(const FiveLinkSwcSystem& sys) {
  return sys.config().speed_profile.front().speed >= 0.0 ? Sys::kExchangeForward
                                                         : Sys::kExchangeBackward;
}

std::array<double, 16> five_link_swc_guess(const FiveLinkSwcSystem& sys, const std::string& x0) {
  const auto& names = five_link_swc_state_names();
  const std::size_t n = static_cast<std::size_t>(std::count(x0.begin(), x0.end(), ',')) + 1;
  std::array<double, 16> x{};
  if (n == 16) {
    const auto v = parse_state(x0, "--x0", names);
    std::copy(v.begin(), v.end(), x.begin());
  } else if (n == 10) {
    const auto v = parse_state(x0, "--x0", {names.begin(), names.begin() + 10});
    std::copy(v.begin(), v.end(), x.begin());
  } else {
    throw InvalidArgument("--x0 '" + x0 + "' has " + std::to_string(n) + " values: expected 16 (" +
                          joined(names) + ") or the 10 mechanical " + "ones (" +
                          joined({names.begin(), names.begin() + 10}) + ")");
  }
  require(x[2] > 0.0, "--x0 q3", x[2], "q3 > 0 [m] (the stance-leg length)");
  require(x[3] > 0.0, "--x0 q4", x[3], "q4 > 0 [m] (the swing-leg length)");
  const auto& c = sys.config();
  // A state just after an exchange has |q1| = qbar up to the event location (1e-14 s).
  require(std::abs(x[0]) <= c.shape.qbar + 1e-9, "--x0 q1", x[0],
          "|q1| <= qbar = " + format_double(c.shape.qbar) + " [rad] (inside the exchanges)");
  if (n == 10) {
    const auto q = Sys::q_of(x), qd = Sys::qd_of(x);
    const double v = five_link::com_velocity(sys.robot(), q, qd)[0];
    x[Sys::kV] = v;
    if (c.torso_control) {
      const double q5 = x[4];
      require(std::abs(q5) < c.q5_max, "--x0 q5", q5,
              "|q5| < q5_max = " + format_double(c.q5_max) + " [rad] (the torso reference)");
      x[Sys::kQ5d] = q5;
      const double r = q5 / c.q5_max;
      x[Sys::kI] = q5 / std::sqrt(1.0 - r * r) + c.gamma1 * (v - c.speed_profile.front().speed);
    } else {
      x[Sys::kQ5d] = c.q5d_fixed;
    }
  }
  return x;
}

SettledGuess five_link_swc_settled_guess(const FiveLinkSwcSystem& sys, int guard, double t_settle) {
  SettledGuess g;
  const double xd = sys.config().speed_profile.front().speed;
  const auto x0 = sys.on_manifold(0.0, xd / sys.config().model.r0, xd);
  IntegratorOptions o;
  o.t_end = t_settle;
  o.record_trajectory = false;
  o.record_events = true;
  o.validate();
  const HybridRunResult<16> r = swc::integrate(sys, 0.0, x0, o);
  for (const auto& e : r.events)
    if (e.guard == guard) {
      g.x = e.x_plus;
      ++g.exchanges;
    }
  if (r.termination != Termination::ReachedTEnd) {
    g.status = std::string("guess_settle_") + to_string(r.termination);
    g.message =
        fmt::format("the settling run from the zero manifold ended at t = {:g} s ({}{}{})",
                    r.t_final, to_string(r.termination), r.events.empty() ? "" : ", last guard ",
                    r.events.empty() ? "" : sys.guard(r.events.back().guard).name);
    return g;
  }
  if (g.exchanges < 2) {
    g.status = "guess_settle_no_exchange";
    g.message = fmt::format("the settling run made {} exchanges on {} in {:g} s", g.exchanges,
                            sys.guard(guard).name, t_settle);
    return g;
  }
  g.ok = true;
  g.status = "ok";
  return g;
}

FiveLinkSwcStepStats five_link_swc_step_stats(const FiveLinkSwcSystem& sys,
                                              const std::array<double, 16>& x_pre, int guard,
                                              int samples) {
  FiveLinkSwcStepStats st;
  FiveLinkSwcConfig c = sys.config();
  c.ground_guards = false;  // sample the whole step whatever the ground must supply
  const Sys s(c);
  const double T = x_pre[Sys::kS];
  st.step_length = x_pre[Sys::kX];
  if (!(std::isfinite(T) && T > 0.0)) {
    st.message = "the step time s before the exchange is not positive";
    return st;
  }
  st.mean_speed = st.step_length / T;
  st.froude = st.mean_speed * st.mean_speed / (c.model.g * c.model.r0);
  const auto x_post = s.reset(guard, 0.0, x_pre);
  IntegratorOptions o;
  o.t_end = T;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  o.output_dt = T / samples;
  o.record_trajectory = true;
  o.record_events = true;
  o.validate();
  const HybridRunResult<16> r = swc::integrate(s, 0.0, x_post, o);
  if (!r.physical()) {
    st.message = "the step's flow failed: " + r.message;
    return st;
  }
  // The samples of the step: up to its first event (the exchange, or a fall), then x_pre at T.
  const double t_stop = r.events.empty() ? kInf : r.events.front().t;
  std::vector<double> ts;
  std::vector<std::array<double, 16>> xs;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] > t_stop ||
        (r.t[i] == t_stop && !r.events.empty() && r.x[i] != r.events.front().x_minus))
      break;
    ts.push_back(r.t[i]);
    xs.push_back(r.x[i]);
  }
  ts.push_back(T);
  xs.push_back(x_pre);
  st.min_fn = kInf;
  st.max_ft_over_fn = 0.0;
  bool any_positive = false;
  double q5_area = 0.0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const auto& x = xs[i];
    const auto q = Sys::q_of(x), qd = Sys::qd_of(x);
    const auto cl = s.closed_loop(ts[i], x);
    const auto F = five_link_swc::ground_reaction(s.robot(), q, qd, cl.qdd);
    st.min_fn = std::min(st.min_fn, F.normal);
    if (F.normal > 0.0) {
      any_positive = true;
      st.max_ft_over_fn = std::max(st.max_ft_over_fn, std::abs(F.tangent) / F.normal);
    }
    if (i > 0) q5_area += 0.5 * (ts[i] - ts[i - 1]) * (xs[i][4] + xs[i - 1][4]);
  }
  if (!any_positive) st.max_ft_over_fn = kInf;
  st.q5_mean = q5_area / T;
  st.samples = static_cast<int>(ts.size());
  st.ok = std::isfinite(st.min_fn);
  if (!st.ok) st.message = "the ground reaction is not finite";
  return st;
}

std::vector<std::string> five_link_swc_fixed_point_columns() {
  constexpr int N = Sys::kDim;
  std::vector<std::string> header = five_link_swc_state_names();
  for (const char* c : {"T", "residual", "status", "xdot_d", "step_length", "mean_speed", "froude",
                        "q5_mean", "min_fn", "max_ft_over_fn"})
    header.emplace_back(c);
  for (int i = 1; i < N; ++i) {
    header.push_back(fmt::format("lambda{}_re", i));
    header.push_back(fmt::format("lambda{}_im", i));
  }
  for (int i = 1; i < N; ++i) header.push_back(fmt::format("modulus{}", i));
  for (const char* c : {"max_abs_multiplier", "classification", "certificate", "floquet_status",
                        "iterations", "rank", "method", "section"})
    header.emplace_back(c);
  return header;
}

int run_five_link_swc_fixed_point(const OrbitSolveArgs& a, const std::string& out,
                                  const io::ModelSpec& spec, const CLI::App& cmd,
                                  const Context& ctx) {
  const SwcOrbitSetup s = swc_orbit_setup(a, spec, cmd);
  const Sys sys(s.config);
  const int guard = five_link_swc_section(sys);
  std::array<double, 16> given{};
  if (!a.x0.empty()) given = five_link_swc_guess(sys, a.x0);  // validates before any output
  require_outputs({{"--out", out}}, {{"--model", a.model.file}});
  if (a.columns) return print_csv_columns({{"orbit", five_link_swc_fixed_point_columns()}});
  constexpr int N = Sys::kDim;

  const SettledGuess g = guess_of(sys, a.x0, guard, a.swc_orbit.settle);
  PostResetOrbit<N> o;
  if (g.ok) {
    o = five_link_swc_solve(sys, a.x0.empty() ? g.x : given, guard, s.solve);
  } else {
    o.status = g.status;
    o.solve.message = g.message;
    o.x_post = g.x;
    o.x_pre.fill(kNaN);
  }
  orbits::FloquetResult f;
  if (o.converged) f = five_link_swc_floquet(sys, o.x_pre, guard, s.period, s.floquet);
  FiveLinkSwcStepStats st;
  if (o.converged) st = five_link_swc_step_stats(sys, o.x_pre, guard, a.swc_orbit.samples);
  std::vector<std::complex<double>> lam;
  if (f.ok) lam = orbits::section_multipliers(f);
  double max_abs = f.ok ? 0.0 : kNaN;
  for (const auto& l : lam) max_abs = std::max(max_abs, std::abs(l));
  lam.resize(N - 1, std::complex<double>(kNaN, kNaN));
  const char* cls = f.ok ? orbits::to_string(f.classification) : "none";
  const std::string f_status = f.status_text();
  const std::string section = section_name(sys, guard);
  const double xd = s.config.speed_profile.front().speed;

  const std::vector<std::string> notes = {
      fmt::format("five-link SWC closed loop ({}, speed control {}, xdot_d = {} m/s, qbar = {}, "
                  "ground {}): fixed point of the return map on {}, k = {}; state just after the "
                  "exchange's reset; Ceres LM on all 16 components before it; guess: {}",
                  a.controller, a.swc_orbit.swc.speed_control, xd, a.qbar, a.swc_orbit.ground,
                  section, s.period,
                  a.x0.empty() ? fmt::format("the settled run of {} s ({} exchanges)",
                                             a.swc_orbit.settle, g.exchanges)
                               : "--x0"),
      fmt::format("multipliers of the return map by {} (the section's trivial 0 left out; s and "
                  "X give two exact zeros, swc-exact's projection four more), decreasing "
                  "modulus; step_length, mean_speed = X/s before the exchange; froude = "
                  "mean_speed^2/(g r0); min_fn, max_ft_over_fn, q5_mean over {} dense samples "
                  "of the step",
                  a.method, a.swc_orbit.samples)};
  io::CsvWriter w(out, {ctx.command_line, io::to_json(spec), notes});
  w.header(five_link_swc_fixed_point_columns());
  std::vector<io::CsvCell> row;
  for (int i = 0; i < N; ++i) row.push_back(o.x_post[i]);
  row.push_back(o.converged ? o.solve.period : kNaN);
  row.push_back(o.converged || g.ok ? o.solve.residual : kNaN);
  row.push_back(o.status);
  row.push_back(xd);
  const bool sok = st.ok;
  row.push_back(o.converged ? st.step_length : kNaN);
  row.push_back(o.converged ? st.mean_speed : kNaN);
  row.push_back(o.converged ? st.froude : kNaN);
  row.push_back(sok ? st.q5_mean : kNaN);
  row.push_back(sok ? st.min_fn : kNaN);
  row.push_back(sok ? st.max_ft_over_fn : kNaN);
  for (const auto& l : lam) {
    row.push_back(l.real());
    row.push_back(l.imag());
  }
  for (const auto& l : lam) row.push_back(std::abs(l));
  row.push_back(max_abs);
  row.push_back(cls);
  row.push_back(f.ok ? f.section_trivial : kNaN);
  row.push_back(f_status);
  row.push_back(o.solve.iterations);
  row.push_back(o.solve.jacobian_rank);
  row.push_back(a.method);
  row.push_back(section);
  w.row(row);
  w.commit();

  std::string xs;
  for (int i = 0; i < N; ++i) xs += fmt::format("{}{:.10f}", i ? ", " : "", o.x_post[i]);
  if (!o.converged) return report_not_converged(o, out);
  fmt::print(stderr,
             "swc fixed-point: converged on {}, x* = ({}) just after the exchange, T = {:.10f} s, "
             "|P(x) - x| = {:.2e}, rank {} of {}, {} iterations; mean step speed {:.10f} m/s "
             "(Froude {:.4f}), mean q5 {:.6f} rad\n",
             section, xs, o.solve.period, o.solve.residual, o.solve.jacobian_rank, N,
             o.solve.iterations, st.mean_speed, st.froude, st.q5_mean);
  if (st.ok)
    fmt::print(stderr,
               "swc fixed-point: ground reaction over the step: min fn = {:.6g} N, max |ft|/fn = "
               "{:.6g} (mu = {:g}){}\n",
               st.min_fn, st.max_ft_over_fn, s.config.model.mu,
               st.min_fn <= 0.0 || st.max_ft_over_fn > s.config.model.mu
                   ? ": the gait needs the ground to pull or to hold more than mu fn"
                   : "");
  if (!f.ok) return report_multipliers_failed(f_status, f.message, out);
  std::string ls;
  for (const auto& l : lam) ls += fmt::format(" {:.9f}{:+.9f}i", l.real(), l.imag());
  fmt::print(stderr,
             "swc fixed-point: multipliers ({}):{}; max |lambda| = {:.9f}, {}, certificate "
             "{:.2e}; wrote {}\n",
             a.method, ls, max_abs, cls, f.section_trivial, out);
  return kExitOk;
}

int run_five_link_swc_floquet(
    const OrbitSolveArgs& a, const std::string& from,
    const std::function<std::vector<double>(const std::vector<std::string>&)>& read_from,
    bool compare, const std::string& out, const io::ModelSpec& spec, const CLI::App& cmd,
    const Context& ctx) {
  const SwcOrbitSetup s = swc_orbit_setup(a, spec, cmd);
  const Sys sys(s.config);
  const int guard = five_link_swc_section(sys);
  constexpr int N = Sys::kDim;
  const auto& names = five_link_swc_state_names();
  if (!from.empty() && !a.x0.empty())
    throw InvalidArgument("--orbit / --x0: expected at most one of them for the SWC closed loop");
  std::array<double, N> x_post{};
  if (!from.empty()) {
    const auto v = read_from(names);
    std::copy(v.begin(), v.end(), x_post.begin());
  } else if (!a.x0.empty()) {
    x_post = five_link_swc_guess(sys, a.x0);
  }
  require_outputs({{"--out", out}}, {{"--model", a.model.file}, {"--orbit", from}});
  if (a.columns) return print_csv_columns({{"multipliers", floquet_csv_columns(names)}});

  FoundOrbit<N> o;
  o.x_post = x_post;
  o.x_pre.fill(kNaN);
  if (!from.empty()) {
    const PreState<N> p = five_link_swc_pre_of_post(sys, x_post, guard, s.solve.map);
    o.ok = p.ok;
    if (p.ok) {
      o.x_pre = p.x;
    } else {
      o.status = p.status;
      o.message = p.message;
    }
  } else {
    const SettledGuess g = guess_of(sys, a.x0, guard, a.swc_orbit.settle);
    if (!g.ok) {
      o.ok = false;
      o.status = g.status;
      o.message = g.message;
    } else {
      const PostResetOrbit<N> so =
          five_link_swc_solve(sys, a.x0.empty() ? g.x : x_post, guard, s.solve);
      o.x_post = so.x_post;
      o.ok = so.converged;
      if (so.converged) {
        o.x_pre = so.x_pre;
      } else {
        o.status = so.status;
        o.message = fmt::format("|P(x) - x| = {:.3e} after {} iterations {}", so.solve.residual,
                                so.solve.iterations, so.solve.message);
      }
    }
  }
  SystemFloquetRun r;
  r.description =
      fmt::format("five-link SWC closed loop ({}, speed control {}, xdot_d = {} m/s)", a.controller,
                  a.swc_orbit.swc.speed_control, s.config.speed_profile.front().speed);
  r.event = section_name(sys, guard) + " exchange";
  r.names = names;
  r.from = from;
  r.guard = guard;
  r.period = s.period;
  r.floquet = s.floquet;
  r.methods = compare ? std::vector<std::string>{"saltation", "jet", "fd", "cvodes"}
                      : std::vector<std::string>{a.method};
  r.method_of = floquet_method;
  r.compare = compare;
  FloquetRoutes routes;
  if (o.ok)
    routes = orbits::compare_floquet_routes(
        [&](const orbits::FloquetOptions& fo) {
          return five_link_swc_floquet(sys, o.x_pre, guard, s.period, fo);
        },
        r.floquet, r.route_methods());
  return report_floquet(r, found_x(o), routes, out, spec, ctx);
}

// The orbit tools on the 16-state loop: their templates are compiled once, in the library
// (swc/orbits/instances.h).
PostResetOrbit<16> five_link_swc_solve(const FiveLinkSwcSystem& sys,
                                       const std::array<double, 16>& x_post, int guard,
                                       const orbits::FixedPointOptions& opt) {
  return solve_from_post(sys, x_post, guard, opt);
}

PreState<16> five_link_swc_pre_of_post(const FiveLinkSwcSystem& sys,
                                       const std::array<double, 16>& x_post, int guard,
                                       const orbits::MapOptions& map) {
  return pre_of_post(sys, x_post, guard, map);
}

bool five_link_swc_relax(const FiveLinkSwcSystem& sys, std::array<double, 16>& x_pre, int guard,
                         int k, int times, const orbits::MapOptions& map) {
  for (int i = 0; i < times; ++i) {
    const auto r = orbits::section_map(sys, x_pre, guard, k, map);
    if (!r.ok()) return false;
    x_pre = r.x;
  }
  return true;
}

orbits::FloquetResult five_link_swc_floquet(const FiveLinkSwcSystem& sys,
                                            const std::array<double, 16>& x_pre, int guard, int k,
                                            const orbits::FloquetOptions& opt) {
  return orbits::return_map_floquet(sys, x_pre, guard, k, opt);
}

orbits::ContinuationProblem five_link_swc_problem(const FiveLinkSwcSystem& sys,
                                                  const std::string& param, int guard,
                                                  const std::array<double, 16>& x_pre,
                                                  const orbits::ReturnMapProblemOptions& opt) {
  return orbits::return_map_problem(sys, param, guard, x_pre, opt);
}

}  // namespace swc::cli
