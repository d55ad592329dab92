#include "floquet.h"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "csv_columns.h"
#include "dispatch.h"
#include "five_link_swc_orbit.h"
#include "fixed_point.h"
#include "ops_orbit.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/csv_reader.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "system_floquet.h"
#include "system_orbit.h"

namespace swc::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct FloquetArgs {
  OrbitSolveArgs orbit;
  std::string from;
  int row = 0;
  bool compare = false;
  std::string out;
};

/// The post-reset state (columns `names`, e.g. q1, q2, qd1, qd2) of data row `row` (0-based) of
/// a fixed-point CSV, through the one CSV reader (io/csv_reader.h).
std::vector<double> read_state(const std::string& path, int row,
                               const std::vector<std::string>& names) {
  const io::CsvTable t = io::read_csv(path, "--orbit '" + path + "'");
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
  std::vector<int> col(names.size());
  for (std::size_t k = 0; k < names.size(); ++k)
    col[k] = t.require_column(names[k], "a swc fixed-point CSV of this model (" + list + ",...)");
  if (!(row >= 0 && static_cast<std::size_t>(row) < t.rows.size()))
    throw InvalidArgument("--row = " + std::to_string(row) + " is invalid: expected 0 <= row < " +
                          std::to_string(t.rows.size()) + " (the data rows of " + path + ")");
  const std::size_t r = static_cast<std::size_t>(row);
  const int st = t.column("status");
  if (st >= 0 && t.rows[r].cells[st] != orbits::to_string(orbits::FixedPointStatus::Converged))
    throw InvalidArgument("--orbit '" + path + "' line " + std::to_string(t.rows[r].line) +
                          " (row " + std::to_string(row) + ") has status " + t.rows[r].cells[st] +
                          ": expected a converged point");
  std::vector<double> x(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) x[k] = t.number(r, col[k]);
  return x;
}

/// The rimless wheel: the orbit from --orbit (phi, omega), --x0 or the closed-form guess.
int run_rimless_wheel(const FloquetArgs& a, const io::ModelSpec& spec, const Context& ctx) {
  if (!a.from.empty() && !a.orbit.x0.empty())
    throw InvalidArgument("--orbit / --x0: expected at most one of them for kind rimless_wheel");
  if (!a.from.empty() && a.row < 0)
    throw InvalidArgument("--row = " + std::to_string(a.row) + ": expected >= 0");
  WheelOrbitSetup s = wheel_orbit_setup(a.orbit, spec);
  if (!a.from.empty()) {
    const auto v = read_state(a.from, a.row, {"phi", "omega"});
    s.guess = {v[0], v[1]};
  }
  require_outputs({{"--out", a.out}}, {{"--model", a.orbit.model.file}, {"--orbit", a.from}});
  SystemFloquetRun r;
  r.description = "rimless wheel";
  r.event = "impact";
  r.names = {"phi", "omega"};
  r.guess = {s.guess[0], s.guess[1]};
  r.from = a.from;
  r.period = s.period;
  r.solve = s.solve;
  r.floquet = s.floquet;
  r.methods = a.compare ? std::vector<std::string>{"saltation", "jet", "fd"}
                        : std::vector<std::string>{a.orbit.method};
  r.method_of = floquet_method;
  r.compare = a.compare;
  if (a.orbit.columns) return print_csv_columns({{"multipliers", floquet_csv_columns(r.names)}});
  return run_system_floquet(s.wheel, r, a.out, spec, ctx);
}

/// A kind with its own orbit tools (the five-link robot with --legs springy | locked, a tree):
/// the orbit from --orbit (a fixed-point CSV of this model: its state columns just after the
/// heel strike) or solved from --x0.
int run_ops(const FloquetArgs& a, const KindOrbit& k, const io::ModelSpec& spec,
            const Context& ctx) {
  if (!a.from.empty() && a.row < 0)
    throw InvalidArgument("--row = " + std::to_string(a.row) + ": expected >= 0");
  std::vector<double> guess = k.orbit.guess;
  if (!a.from.empty()) guess = read_state(a.from, a.row, k.ops.state_names);
  require_outputs({{"--out", a.out}}, {{"--model", a.orbit.model.file}, {"--orbit", a.from}});

  SystemFloquetRun r;
  r.description = k.orbit.description;
  r.event = k.orbit.event;
  r.names = k.ops.state_names;
  r.guess = guess;
  r.from = a.from;
  r.guard = k.ops.guard;
  r.period = k.orbit.period;
  r.solve = k.orbit.solve;
  r.floquet = k.orbit.floquet;
  r.methods = a.compare ? std::vector<std::string>{"saltation", "jet", "fd", "cvodes"}
                        : std::vector<std::string>{a.orbit.method};
  r.method_of = floquet_method;
  r.compare = a.compare;
  if (a.orbit.columns) return print_csv_columns({{"multipliers", floquet_csv_columns(r.names)}});
  return run_ops_floquet(k.ops, r, a.out, spec, ctx);
}

/// The compass orbit floquet works on: its touchdown state z (before the reset) and its state
/// just after the reset; on failure ok = false with the CSV status and a message.
struct CompassOrbit {
  bool ok = true;
  std::string status = "ok", message;  // status: the CSV cell
  State4<double> z{kNaN, kNaN, kNaN, kNaN};
  State4<double> x_post{};
};

/// The orbit through the --orbit row's post-reset state (flowed to its touchdown), or solved from
/// the --x0 guess.
CompassOrbit compass_orbit(const FloquetArgs& a, const OrbitSetup& s,
                           const State4<double>& x_given) {
  CompassOrbit c;
  c.x_post = x_given;
  if (!a.from.empty()) {
    if (s.reset == ResetKind::None) {
      c.z = compass::to_canonical(s.P, x_given);
    } else {
      const Touchdown f = touchdown_of(s, x_given);
      if (f.ok)
        c.z = f.z;
      else {
        c.ok = false;
        c.status = f.status;
        c.message = f.message;
      }
    }
    return c;
  }
  const SolvedOrbit o = solve_orbit(s, x_given);
  c.x_post = o.x_post;
  if (o.converged)
    c.z = o.z_pre;
  else {
    c.ok = false;
    c.status = o.status;
    c.message = fmt::format("|S(z) - z| = {:.3e} after {} iterations {}", o.shooting.residual,
                            o.shooting.iterations, o.shooting.message);
  }
  return c;
}

using CompassRoutes = orbits::FloquetRouteComparison<orbits::FloquetResult>;

/// The compass's --out header: a multiplier of a route, then its unit eigenvector in canonical
/// coordinates (q1, q2, p1, p2).
std::vector<std::string> compass_floquet_columns() {
  return {"index",       "re",          "im",      "modulus",
          "exponent_re", "exponent_im", "method",  "classification",
          "certificate", "period",      "status",  "v_q1_re",
          "v_q1_im",     "v_q2_re",     "v_q2_im", "v_p1_re",
          "v_p1_im",     "v_p2_re",     "v_p2_im"};
}

/// The compass's --out CSV: one row per section multiplier and route (eigenvectors in canonical
/// coordinates), one failed row per failed route or for the orbit that was not found.
void write_compass_csv(const FloquetArgs& a, const Context& ctx, const OrbitSetup& s,
                       const CompassOrbit& c, const std::vector<std::string>& methods,
                       const CompassRoutes& routes) {
  const State4<double>& x_post = c.x_post;
  std::vector<std::string> notes = {
      fmt::format("Floquet multipliers of x -> {}(F(x)), k = {}, orbit through x = ({}, {}, {}, "
                  "{}) just after the reset{}",
                  a.orbit.reset, s.period, x_post[0], x_post[1], x_post[2], x_post[3],
                  a.from.empty() ? " (solved from --x0)" : " (from " + a.from + ")"),
      "section multipliers (the trivial 0 left out), decreasing modulus; exponents "
      "log(lambda)/T; v_*: the unit right eigenvector in canonical coordinates (q1, q2, p1, p2)"};
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(s.P), notes});
  w.header(compass_floquet_columns());
  const auto no_vector = [](std::vector<io::CsvCell> cells) {
    for (int k = 0; k < 8; ++k) cells.emplace_back(kNaN);
    return cells;
  };
  if (!c.ok)
    w.row(
        no_vector({0, kNaN, kNaN, kNaN, kNaN, kNaN, a.orbit.method, "none", kNaN, kNaN, c.status}));
  for (std::size_t r = 0; r < routes.routes.size(); ++r) {
    const auto& f = routes.routes[r].result;
    const std::string f_status = f.status_text();  // a CsvCell does not copy its text
    if (!f.ok) {
      w.row(no_vector(
          {0, kNaN, kNaN, kNaN, kNaN, kNaN, methods[r], "none", kNaN, f.period, f_status}));
      continue;
    }
    int idx = 0;
    for (int i : orbits::section_multiplier_indices(f)) {
      const auto& l = f.multipliers[i];
      const auto& e = f.exponents[i];
      std::vector<io::CsvCell> cells{
          ++idx,         l.real(), l.imag(),   std::abs(l),
          e.real(),      e.imag(), methods[r], orbits::to_string(f.classification),
          f.certificate, f.period, f_status};
      for (int k = 0; k < 4; ++k) {
        const bool have = f.eigenvectors.rows() == 4 && f.eigenvectors.cols() > i;
        cells.emplace_back(have ? f.eigenvectors(k, i).real() : kNaN);
        cells.emplace_back(have ? f.eigenvectors(k, i).imag() : kNaN);
      }
      w.row(cells);
    }
  }
  w.commit();
}

/// Prints the orbit and each route (with --compare its difference from the saltation route); the
/// exit code.
int print_compass_routes(const FloquetArgs& a, const OrbitSetup& s, const CompassOrbit& c,
                         const std::vector<std::string>& methods, const CompassRoutes& routes) {
  const auto& res = routes.routes;
  const State4<double>& x_post = c.x_post;
  fmt::print(
      "orbit: x* = ({:.12g}, {:.12g}, {:.12g}, {:.12g}) just after the reset ({}), k = {}, "
      "T = {:.12g} s, closure |S(z) - z| = {:.2e}\n",
      x_post[0], x_post[1], x_post[2], x_post[3], a.orbit.reset, s.period,
      res.empty() ? kNaN : res[0].result.period, res.empty() ? kNaN : res[0].result.closure);
  int code = kExitOk;
  for (std::size_t r = 0; r < res.size(); ++r) {
    const auto& f = res[r].result;
    if (!f.ok) {
      fmt::print("{:>10}: failed ({}): {}\n", methods[r], f.status_text(), f.message);
      code = kExitNumerical;
      continue;
    }
    fmt::print("{:>10}: {}, certificate {:.2e} (trivial |lambda_0| {:.2e}", methods[r],
               orbits::to_string(f.classification), f.certificate, f.section_trivial);
    if (f.conservative)
      fmt::print(", |lambda_E - 1| {:.2e}, |lambda_a lambda_b + 1| {:.2e}", f.energy_trivial,
                 f.pair_defect);
    fmt::print(")");
    if (a.compare && r > 0)
      fmt::print(", max |lambda - lambda_saltation| = {:.2e}", res[r].difference);
    fmt::print("\n");
    print_nontrivial_multipliers(f);
  }
  return code;
}

/// The passive compass or its SWC closed loop: the orbit from --orbit or --x0, its multipliers by
/// --method or (--compare) by every route.
int run_compass(const FloquetArgs& a, const Context& ctx) {
  const OrbitSetup s = orbit_setup(a.orbit);
  if (a.from.empty() == a.orbit.x0.empty())
    throw InvalidArgument(
        "--orbit / --x0: expected exactly one of them (an orbit from a file, or "
        "a guess to solve from)");
  if (!a.from.empty() && a.row < 0)
    throw InvalidArgument("--row = " + std::to_string(a.row) + ": expected >= 0");
  State4<double> x_given{};
  if (!a.from.empty()) {
    const auto v = read_state(a.from, a.row, {"q1", "q2", "qd1", "qd2"});
    x_given = {v[0], v[1], v[2], v[3]};
  } else
    x_given = parse_state4(a.orbit.x0, "--x0", {"q1", "q2", "qd1", "qd2"});
  require_passive_state(s.P, x_given, a.from.empty() ? "--x0" : "--orbit row state");
  require_outputs({{"--out", a.out}}, {{"--model", a.orbit.model.file}, {"--orbit", a.from}});
  if (a.orbit.columns) return print_csv_columns({{"multipliers", compass_floquet_columns()}});

  const CompassOrbit c = compass_orbit(a, s, x_given);
  const std::vector<std::string> methods =
      a.compare ? std::vector<std::string>{"saltation", "jet", "fd", "cvodes"}
                : std::vector<std::string>{a.orbit.method};
  std::vector<orbits::FloquetMethod> route_methods;
  for (const auto& m : methods) route_methods.push_back(floquet_method(m));
  CompassRoutes routes;
  if (c.ok)
    routes = orbits::compare_floquet_routes(
        [&](const orbits::FloquetOptions& fo) { return floquet_by(s, c.z, fo.method); }, s.floquet,
        route_methods);
  if (!a.out.empty()) write_compass_csv(a, ctx, s, c, methods, routes);
  if (!c.ok) {
    fmt::print(stderr, "swc floquet: no orbit ({}): {}\n", c.status, c.message);
    return kExitNumerical;
  }
  return print_compass_routes(a, s, c, methods, routes);
}

int run(const FloquetArgs& a, const CLI::App& cmd, const Context& ctx) {
  const io::ModelSpec spec = load_model_spec(a.orbit.model);
  const Dispatch d = dispatch(spec, registry::Command::Floquet, cmd, a.orbit.controller);
  if (d.route == registry::Route::FiveLinkSwc) {
    if (!a.from.empty() && a.row < 0)
      throw InvalidArgument("--row = " + std::to_string(a.row) + ": expected >= 0");
    return run_five_link_swc_floquet(
        a.orbit, a.from,
        [&](const std::vector<std::string>& names) { return read_state(a.from, a.row, names); },
        a.compare, a.out, spec, cmd, ctx);
  }
  refuse_flags(cmd, five_link_swc_orbit_flags(), d.kind->name,
               "it is the five-link SWC closed loop's (kind five_link with --controller "
               "swc-exact|swc-pd)");
  switch (d.route) {
    case registry::Route::RimlessWheel: return run_rimless_wheel(a, spec, ctx);
    case registry::Route::Generic:
      if (a.from.empty() == a.orbit.x0.empty())
        throw InvalidArgument("--orbit / --x0: expected exactly one of them for kind " +
                              d.kind->name + " (an orbit from a file, or a guess to solve from)");
      return run_ops(a, kind_orbit(a.orbit, spec, *d.kind, false), spec, ctx);
    case registry::Route::Compass: return run_compass(a, ctx);
    default:
      throw InternalError(std::string("swc floquet has no route ") + registry::to_string(d.route));
  }
}

}  // namespace

void add_floquet_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<FloquetArgs>();
  CLI::App* cmd = app.add_subcommand(
      "floquet",
      "Floquet multipliers, exponents, certificate and class of one periodic orbit (passive "
      "compass, rimless wheel or five-link robot), from a swc fixed-point CSV row or solved from a "
      "guess; "
      "--compare runs every route.");
  cmd->footer(
      "Examples:\n"
      "  swc floquet --model data/models/compass_slope.json --orbit gait.csv --compare\n"
      "  swc floquet --model data/models/compass_slope.json --x0=-0.2,0.3,1.1,0.3 --method cvodes\n"
      "  swc floquet --model rw.json --compare   (rimless wheel: from the closed-form guess; "
      "--x0 phi,omega or --orbit fp.csv also work; routes saltation, jet, fd)\n"
      "  swc floquet --model springy.json --orbit fp.csv --compare   (five_link: --legs springy "
      "or locked; routes saltation, jet, fd, cvodes)\n"
      "  swc floquet --model data/models/skipper.json --controller swc-exact --speed-control "
      "torso --speed 0.5 --qbar 0.25 --orbit gait.csv --compare   (the five-link SWC closed loop, "
      "docs/speed-limit-cycles.md: 16 states; without --orbit/--x0 solved from a --settle run)\n"
      "The model, --reset and --period must be those the file was made with.\n"
      "CSV (--out): one row per non-trivial multiplier and route: index, re, im, modulus, "
      "exponent_re, exponent_im (log(lambda)/T [1/s]), method, classification, certificate, "
      "period [s], status, then the unit right eigenvector, v_<name>_re and v_<name>_im for each "
      "of the kind's state names (the compass: its canonical coordinates q1,q2,p1,p2); a route "
      "that failed, or an orbit not found, is one row with nan numbers and its status. "
      "--columns prints the exact list for a model and options, e.g. swc floquet --model "
      "data/models/compass_slope_tree.json --x0=-0.2,0.5,1.0,-0.7 --columns.\n"
      "Exit codes: 0 success; 1 no orbit (not converged / not closed) or a route failed (the "
      "CSV is still written); 2 bad input (nothing written); 3 internal error.");
  add_orbit_solve_options(*cmd, a->orbit);
  cmd->add_option(
         "--orbit,--from", a->from,
         "The orbit: a swc fixed-point CSV (post-reset state q1,q2,qd1,qd2; rimless wheel: "
         "phi,omega; five_link: its state names); also spelled --from")
      ->type_name("FILE");
  cmd->add_option("--row", a->row, "Data row of --orbit (0-based)")->capture_default_str();
  cmd->add_flag("--compare", a->compare,
                "Run all routes (saltation, jet, fd, cvodes) and print their differences");
  auto* out = cmd->add_option("--out", a->out, "Output CSV (optional)")->type_name("FILE");
  cmd->add_flag("--columns", a->orbit.columns,
                "Check the arguments as a run would, write nothing, and print the columns of "
                "the --out CSV of this run (model kind, controller, --legs) on stdout; no solve")
      ->excludes(out);
  cmd->callback([a, cmd, &ctx, exit_code] { *exit_code = run(*a, *cmd, ctx); });
}

}  // namespace swc::cli
