#include "continue.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/csv_reader.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/orbits/continuation.h"
#include "swc/orbits/parametrised_map.h"

namespace swc::cli {
namespace {

using orbits::BranchPoint;
using orbits::ContinuationOptions;
using orbits::ContinuationProblem;
using orbits::ContinuationResult;
using orbits::SpecialPoint;

struct ContinueArgs {
  ModelArgs model;
  std::string param;
  std::optional<double> from, to, fixed;
  std::string x0, start;
  std::string reset = "impact";
  int period = 1;
  int relax = 0;
  bool after_reset = false;
  std::optional<double> lo, hi;
  ContinuationOptions opt;
  bool do_switch = false;
  std::string out, bif_out;
};

/// The first converged row of a fixed-point CSV, as a canonical state.
State4<double> read_start(const std::string& path, const CompassParams& P) {
  const io::CsvTable t = io::read_csv(path, "--start '" + path + "'");
  const int iq1 =
      t.require_column("q1", "a fixed-point CSV with columns q1,q2 and p1,p2 or qd1,qd2");
  const int iq2 =
      t.require_column("q2", "a fixed-point CSV with columns q1,q2 and p1,p2 or qd1,qd2");
  const int ip1 = t.column("p1"), ip2 = t.column("p2");
  const int iv1 = t.column("qd1"), iv2 = t.column("qd2");
  const bool canonical = ip1 >= 0 && ip2 >= 0;
  if (!canonical && !(iv1 >= 0 && iv2 >= 0))
    throw InvalidArgument("--start '" + path + "' line " + std::to_string(t.header_line) +
                          ": no columns p1,p2 or qd1,qd2: expected them beside q1,q2");
  const int st = t.column("status");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (st >= 0 && t.rows[r].cells[st] != "converged" && t.rows[r].cells[st] != "ok") continue;
    if (canonical) return {t.number(r, iq1), t.number(r, iq2), t.number(r, ip1), t.number(r, ip2)};
    return compass::to_canonical(
        P, State4<double>{t.number(r, iq1), t.number(r, iq2), t.number(r, iv1), t.number(r, iv2)});
  }
  throw InvalidArgument("--start '" + path + "' has no converged data row: expected a row with " +
                        "status converged or ok");
}

int n_mult_columns(const ContinuationProblem&) {
  return 3;
}

void branch_row(io::CsvWriter& w, int branch, int index, const ContinuationProblem& p,
                const BranchPoint& q) {
  std::vector<io::CsvCell> cells;
  const std::vector<double> s =
      q.state.size() == 4 ? std::vector<double>{q.state[0], q.state[1], q.state[2], q.state[3]}
                          : std::vector<double>{NAN, NAN, NAN, NAN};
  cells.push_back(branch);
  cells.push_back(index);
  cells.push_back(q.mu);
  for (double v : s) cells.push_back(v);
  cells.push_back(p.period);
  cells.push_back(q.period);
  cells.push_back(q.residual);
  cells.push_back(q.map_residual);
  cells.push_back(q.iterations);
  cells.push_back(q.stability.empty() ? std::string("n/a") : q.stability);
  cells.push_back(q.type);
  cells.push_back(q.status);
  for (int i = 0; i < n_mult_columns(p); ++i) {
    if (i < static_cast<int>(q.multipliers.size())) {
      cells.push_back(q.multipliers[i].real());
      cells.push_back(q.multipliers[i].imag());
    } else {
      cells.push_back(NAN);
      cells.push_back(NAN);
    }
  }
  w.row(cells);
}

void bif_row(io::CsvWriter& w, int branch, const ContinuationProblem& p, const SpecialPoint& s,
             const std::string& before, const std::string& after) {
  const auto& q = s.point;
  std::vector<io::CsvCell> cells;
  cells.push_back(q.mu);
  cells.push_back(s.type);
  cells.push_back(branch);
  for (int i = 0; i < 4; ++i) cells.push_back(q.state.size() == 4 ? q.state[i] : NAN);
  cells.push_back(p.period);
  cells.push_back(q.period);
  for (int i = 0; i < 2; ++i) {
    if (i < static_cast<int>(s.crossing.size())) {
      cells.push_back(s.crossing[i].real());
      cells.push_back(s.crossing[i].imag());
    } else {
      cells.push_back(NAN);
      cells.push_back(NAN);
    }
  }
  cells.push_back(s.symmetry);
  cells.push_back(s.symmetry == "antisymmetric" ? "yes" : (s.symmetry == "n/a" ? "n/a" : "no"));
  cells.push_back(s.accuracy);
  cells.push_back(s.located ? "yes" : "no");
  cells.push_back(q.residual);
  cells.push_back(q.map_residual);
  cells.push_back(before);
  cells.push_back(after);
  w.row(cells);
}

struct Branch {
  int id = 0;
  ContinuationProblem problem;
  ContinuationResult result;
  std::string origin;  ///< "start" or "switch at <type> mu = ..."
};

int run(const ContinueArgs& a, const Context& ctx) {
  CompassParams P = load_model(a.model);
  if (!a.from || !a.to) throw InvalidArgument("--from and --to are required");
  require_finite("from", *a.from);
  require_finite("to", *a.to);
  require(*a.to != *a.from, "to", *a.to, "to != from = " + format_double(*a.from));
  require(a.period >= 1 && a.period <= 16, "period", a.period, "1 <= period <= 16");
  require(a.relax >= 0, "relax", a.relax, "relax >= 0 strides");
  if (a.reset != "impact" && a.reset != "mirror")
    throw InvalidArgument("reset = " + a.reset + " is invalid: expected impact or mirror");
  if (a.x0.empty() == a.start.empty())
    throw InvalidArgument(a.x0.empty() ? "missing start: give --x0 q1,q2,qd1,qd2 or --start FILE"
                                       : "--x0 and --start given: expected exactly one");
  if (a.fixed) require_finite("fixed", *a.fixed);
  ContinuationOptions o = a.opt;
  o.direction = *a.to > *a.from ? 1 : -1;
  o.mu_min = a.lo ? *a.lo : std::min(*a.from, *a.to);
  o.mu_max = a.hi ? *a.hi : std::max(*a.from, *a.to);
  require(o.mu_min <= *a.from && *a.from <= o.mu_max, "from", *a.from,
          "lo <= from <= hi = [" + format_double(o.mu_min) + ", " + format_double(o.mu_max) + "]");
  o.validate();

  const bool family = a.param == "q1" || a.param == "H0";
  const auto mp = orbits::parse_compass_param(a.param);
  if (!family && !mp)
    throw InvalidArgument("param = " + a.param +
                          " is invalid: expected one of m1, m2, L, b, g, slope, q1, H0");
  if (family && a.reset != "mirror")
    throw InvalidArgument("param = " + a.param +
                          " is invalid with --reset impact: the symmetric families (q1, H0) are "
                          "fixed points of F∘R (--reset mirror)");
  if (family && a.period != 1)
    throw InvalidArgument("period = " + std::to_string(a.period) + " is invalid with --param " +
                          a.param + ": expected 1");
  if (family && P.slope != 0.0)
    throw InvalidArgument("slope = " + format_double(P.slope) + " is invalid with --param " +
                          a.param + ": expected 0 (level ground)");
  if (mp) set_param(P, *mp, *a.from);
  P.validate();
  require_outputs({{"--out", a.out}, {"--bifurcations-out", a.bif_out}},
                  {{"--model", a.model.file}, {"--start", a.start}});

  // The start state, canonical.
  State4<double> z0;
  if (!a.x0.empty()) {
    const auto x = parse_state4(a.x0, "--x0", {"q1", "q2", "qd1", "qd2"});
    z0 = compass::to_canonical(P, x);
  } else {
    z0 = read_start(a.start, P);
  }
  // A touchdown state lies on the touchdown guard by construction: only the terminal guard
  // (the hip below the ground) is checked unless the state is the one just after the reset.
  require_passive_state(P, compass::to_velocity(P, z0), a.x0.empty() ? "--start state" : "--x0",
                        a.after_reset ? GuardsChecked::All : GuardsChecked::TerminalOnly);
  orbits::CompassMapOptions mo;
  mo.reset = a.reset == "impact" ? orbits::StrideReset::Impact : orbits::StrideReset::Mirror;
  mo.strides = a.period;
  mo.validate();
  if (a.after_reset) {
    // The given state is just after the reset: flow it to its touchdown first.
    const auto r = orbits::stride_map(P, z0, orbits::StrideReset::None, mo.stride, 1);
    if (r.ok()) z0 = r.z;
  }
  int relaxed = 0;
  for (; relaxed < a.relax; ++relaxed) {
    const auto r = orbits::stride_map(P, z0, mo.reset, mo.stride, a.period);
    if (!r.ok()) break;
    z0 = r.z;
  }

  std::vector<Branch> branches;
  Branch main;
  Eigen::VectorXd x0;
  double mu0 = *a.from;
  std::string fixed_note;
  if (family) {
    const auto fam =
        a.param == "q1" ? orbits::SymmetricFamily::AlongQ1 : orbits::SymmetricFamily::AlongEnergy;
    const double fixed = a.fixed ? *a.fixed : (a.param == "q1" ? orbits::energy_of(P, z0) : z0[0]);
    fixed_note = fmt::format("{} = {:.17g} fixed", a.param == "q1" ? "H0" : "q1", fixed);
    main.problem = orbits::symmetric_family_problem(P, fam, fixed, mo.stride);
    x0 = Eigen::Vector2d(z0[2], z0[3]);
  } else {
    main.problem = orbits::compass_fixed_point_problem(P, *mp, mo);
    x0 = orbits::section_of(z0);
  }
  main.result = orbits::continue_branch(main.problem, x0, mu0, o);
  main.origin = "start";
  branches.push_back(main);

  if (a.do_switch) {
    const std::size_t n_main = branches[0].result.special.size();
    for (std::size_t i = 0; i < n_main && branches.size() < 9; ++i) {
      const SpecialPoint sp = branches[0].result.special[i];
      Branch b;
      b.id = static_cast<int>(branches.size());
      orbits::SwitchResult sw;
      if (sp.type == "period_doubling" && branches[0].problem.fixed_point_form && a.period <= 8) {
        orbits::CompassMapOptions m2 = mo;
        m2.strides = 2 * a.period;
        b.problem = orbits::compass_fixed_point_problem(P, *mp, m2);
        sw = orbits::switch_at_period_doubling(b.problem, sp, o);
      } else if (sp.type == "branch_point") {
        b.problem = branches[0].problem;
        sw = orbits::switch_at_branch_point(b.problem, sp, o);
      } else {
        continue;
      }
      b.origin =
          fmt::format("switch at {} {} = {:.17g}: {}", sp.type, a.param, sp.point.mu, sw.status);
      if (sw.ok) {
        // Not a doubled period-k orbit: |S^k(x) - x| must be well above the tolerance.
        if (sp.type == "period_doubling") {
          const auto e1 = branches[0].problem.eval(sw.start.x, sw.start.mu);
          b.origin += fmt::format(", |S^k(z) - z| = {:.3e} at the start", e1.G.norm());
          if (!(e1.ok() && e1.G.norm() > 100.0 * o.residual_tol)) {
            b.origin += " (collapsed onto the period-k branch: not continued)";
            sw.ok = false;
          }
        }
      }
      if (sw.ok) {
        b.result = orbits::continue_from_point(b.problem, sw.start, sw.tangent, o);
      } else {
        b.result.status = "switch_failure";
        b.result.message = b.origin;
      }
      branches.push_back(b);
    }
  }

  // Output.
  std::vector<std::string> notes = {
      fmt::format("continuation in {} from {:.17g} to {:.17g}, reset {}, period {} {}", a.param,
                  *a.from, *a.to, a.reset, a.period, fixed_note),
      "multipliers: eigenvalues of the section Jacobian of (F∘pre)^k in (q1, p1, p2), sorted by "
      "modulus"};
  if (family)
    notes.push_back(
        "symmetric family: trivial multipliers {1, 1, -1} ((F∘R)^2 = id) excluded "
        "from stability and PD/NS tests; residual = |G|, map_residual = |S(z) - z|");
  if (relaxed > 0) notes.push_back(fmt::format("start relaxed by {} strides", relaxed));
  for (const auto& b : branches)
    notes.push_back(fmt::format("branch {} ({}): {} points, {} special, status {} {} ({:.2f} s)",
                                b.id, b.origin, b.result.points.size(), b.result.special.size(),
                                b.result.status, b.result.message, b.result.seconds));
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(P), notes});
  std::vector<std::string> head = {"branch",       "index",      "param",     "q1",   "q2",
                                   "p1",           "p2",         "period",    "T",    "residual",
                                   "map_residual", "iterations", "stability", "type", "status"};
  for (int i = 1; i <= 3; ++i) {
    head.push_back(fmt::format("lambda{}_re", i));
    head.push_back(fmt::format("lambda{}_im", i));
  }
  w.header(head);
  for (const auto& b : branches)
    for (std::size_t i = 0; i < b.result.points.size(); ++i)
      branch_row(w, b.id, static_cast<int>(i), b.problem, b.result.points[i]);
  std::unique_ptr<io::CsvWriter> wb;
  if (!a.bif_out.empty()) {
    wb = std::make_unique<io::CsvWriter>(a.bif_out,
                                         io::Provenance{ctx.command_line, io::to_json(P), notes});
    wb->header({"param",
                "type",
                "branch",
                "q1",
                "q2",
                "p1",
                "p2",
                "period",
                "T",
                "mult1_re",
                "mult1_im",
                "mult2_re",
                "mult2_im",
                "symmetry",
                "symmetry_breaking",
                "accuracy",
                "located",
                "residual",
                "map_residual",
                "stability_before",
                "stability_after"});
    for (const auto& b : branches)
      for (const auto& s : b.result.special) {
        const auto& pts = b.result.points;
        const std::string before =
            s.index >= 0 && s.index < static_cast<int>(pts.size()) ? pts[s.index].stability : "n/a";
        std::string after = "n/a";
        for (std::size_t k = s.index + 1; k < pts.size(); ++k)
          if (pts[k].type == "regular" || pts[k].type == "end") {
            after = pts[k].stability;
            break;
          }
        bif_row(*wb, b.id, b.problem, s, before, after);
      }
  }
  w.commit();
  if (wb) wb->commit();

  bool any = false;
  for (const auto& b : branches) {
    any |= b.result.any_converged();
    std::string sp;
    for (const auto& s : b.result.special)
      sp += fmt::format(" {} at {} = {:.12g} (+-{:.1e});", s.type, a.param, s.point.mu, s.accuracy);
    fmt::print(stderr, "swc continue: branch {} ({}): {} points, status {}.{}\n", b.id, b.origin,
               b.result.points.size(), b.result.status, sp);
  }
  fmt::print(stderr, "swc continue: wrote {}{}\n", a.out,
             a.bif_out.empty() ? std::string() : " and " + a.bif_out);
  if (!branches[0].result.any_converged()) {
    fmt::print(stderr, "swc continue: {}\n", branches[0].result.message);
    return kExitNumerical;
  }
  return any ? kExitOk : kExitNumerical;
}

}  // namespace

void add_continue_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<ContinueArgs>();
  CLI::App* cmd = app.add_subcommand(
      "continue",
      "Continue periodic gaits of the passive compass in one parameter (pseudo-arclength), "
      "locate folds, branch points, period doublings and Neimark-Sacker points, and switch "
      "branches.");
  cmd->footer(
      "Examples (the first period doubling of the passive compass gait, from the 3 deg gait):\n"
      "  swc continue --model data/models/compass_slope.json --x0=-0.2,0.3,1.1,0.3 "
      "--after-reset --relax 40 --param slope --from 0.05235987755982988 --to 0.09 --ds 0.02 "
      "--ds-max 0.2 --switch --out branch.csv --bifurcations-out bif.csv\n"
      "  swc continue --model data/models/fig3.json --reset mirror --param H0 --x0=Q1,Q2,QD1,QD2 "
      "--from H --to H2 --out fam.csv   (a symmetric orbit from swc orbit as the start)\n"
      "Parameters m1, m2, L, b, g, slope [model units, slope in rad]: fixed points of "
      "(F∘pre)^k on the touchdown section; q1 [rad], H0 [J]: symmetric families of F∘R (level "
      "ground, --reset mirror), the other family parameter fixed by --fixed.\n"
      "Exit codes: 0 points converged; 1 no point converged (the CSV holds the failed start); 2 "
      "bad input; 3 internal error.");
  add_model_options(*cmd, a->model);
  cmd->add_option("--param", a->param, "Continuation parameter: m1, m2, L, b, g, slope, q1, H0")
      ->required();
  cmd->add_option("--from", a->from, "Start value of the parameter")->required();
  cmd->add_option("--to", a->to, "The branch ends when the parameter leaves [from, to]")
      ->required();
  cmd->add_option("--x0", a->x0, "Start guess q1,q2,qd1,qd2 at touchdown [rad, rad/s]");
  cmd->add_option("--start", a->start, "Fixed-point CSV (first converged row) as the start")
      ->type_name("FILE");
  cmd->add_option("--reset", a->reset, "Reset before each stride: impact (R1) or mirror (R)")
      ->capture_default_str();
  cmd->add_option("--period", a->period, "k of (F∘pre)^k, 1..16")->capture_default_str();
  cmd->add_option("--fixed", a->fixed,
                  "Families: the fixed H0 (--param q1) or q1* (--param H0); default from the "
                  "start");
  cmd->add_option("--relax", a->relax, "Apply the map this many times to the start first")
      ->capture_default_str();
  cmd->add_flag("--after-reset", a->after_reset,
                "The start state is just after the reset (flow it to touchdown first)");
  cmd->add_option("--lo", a->lo, "Lower end of the parameter range (default min(from, to))");
  cmd->add_option("--hi", a->hi, "Upper end of the parameter range (default max(from, to))");
  auto& o = a->opt;
  cmd->add_option("--ds", o.ds_initial, "First arclength step")->capture_default_str();
  cmd->add_option("--ds-min", o.ds_min, "Smallest step")->capture_default_str();
  cmd->add_option("--ds-max", o.ds_max, "Largest step")->capture_default_str();
  cmd->add_option("--max-points", o.max_points, "Points per branch")->capture_default_str();
  cmd->add_option("--tol", o.residual_tol, "Corrector: |G| <= tol")->capture_default_str();
  cmd->add_option("--location-tol", o.location_tol, "Special points: parameter bracket")
      ->capture_default_str();
  cmd->add_option("--switch-amplitude", o.switch_amplitude, "Branch switching offset")
      ->capture_default_str();
  cmd->add_flag("--switch", a->do_switch,
                "Switch at period doublings (onto the period-2k branch) and branch points");
  cmd->add_option("--out", a->out, "Branch CSV")->required()->type_name("FILE");
  cmd->add_option("--bifurcations-out", a->bif_out, "Special points CSV")->type_name("FILE");
  cmd->callback([a, &ctx, exit_code] { *exit_code = run(*a, ctx); });
}

}  // namespace swc::cli
