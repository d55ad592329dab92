#include "continue.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "csv_columns.h"
#include "dispatch.h"
#include "five_link_swc_orbit.h"
#include "ops_orbit.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_charts.h"
#include "swc/io/csv_reader.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/orbits/branch_switching.h"
#include "swc/orbits/continuation.h"
#include "swc/orbits/return_map_problem.h"
#include "swc/orbits/symmetric_family.h"
#include "system_orbit.h"

namespace swc::cli {
namespace {

using orbits::BranchPoint;
using orbits::ContinuationEval;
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
  bool after_reset = false;   ///< accepted for compatibility: --x0 is after the reset anyway
  bool before_reset = false;  ///< --x0 is the touchdown state (before the reset)
  std::optional<double> lo, hi;
  ContinuationOptions opt;
  bool do_switch = false;
  std::string out, bif_out;
  std::string controller = "none";  ///< none: the passive stride map; swc-*: the closed loop
  SwcGains gains;
  double qbar = 0.3;
  std::string legs = "springy";    ///< five_link: springy or locked
  std::string hold = "auto";       ///< five_link: auto, none or state names
  FiveLinkSwcOrbitArgs swc_orbit;  ///< five_link with --controller swc-*: the SWC closed loop
  bool columns = false;  ///< --columns: print the outputs' columns, no continuation, no file
};

/// The first converged row of a fixed-point CSV (the state just after the reset: *post_reset =
/// true) or of a continue branch CSV (column "branch": the touchdown state), as a canonical state,
/// through the one CSV reader (io/csv_reader.h).
State4<double> read_start(const std::string& path, const CompassParams& P, bool* post_reset) {
  const io::CsvTable t = io::read_csv(path, "--orbit '" + path + "'");
  const int iq1 =
      t.require_column("q1", "a fixed-point CSV with columns q1,q2 and p1,p2 or qd1,qd2");
  const int iq2 =
      t.require_column("q2", "a fixed-point CSV with columns q1,q2 and p1,p2 or qd1,qd2");
  const int ip1 = t.column("p1"), ip2 = t.column("p2");
  const int iv1 = t.column("qd1"), iv2 = t.column("qd2");
  const bool canonical = ip1 >= 0 && ip2 >= 0;
  if (!canonical && !(iv1 >= 0 && iv2 >= 0))
    throw InvalidArgument("--orbit '" + path + "' line " + std::to_string(t.header_line) +
                          ": no columns p1,p2 or qd1,qd2: expected them beside q1,q2");
  *post_reset = t.column("branch") < 0;
  const int st = t.column("status");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (st >= 0 && t.rows[r].cells[st] != "converged" && t.rows[r].cells[st] != "ok") continue;
    if (canonical) return {t.number(r, iq1), t.number(r, iq2), t.number(r, ip1), t.number(r, ip2)};
    return compass::to_canonical(
        P, State4<double>{t.number(r, iq1), t.number(r, iq2), t.number(r, iv1), t.number(r, iv2)});
  }
  throw InvalidArgument("--orbit '" + path + "' has no converged data row: expected a row with " +
                        "status converged or ok");
}

/// The columns of one model's output: its state names and how many multipliers are printed.
struct Layout {
  std::vector<std::string> state;  ///< e.g. q1,q2,p1,p2 (touchdown, before the reset)
  int multipliers = 3;
  std::vector<std::string> extra = {};  ///< more columns after the multipliers (may be empty)
  /// Their cells for point `index` of branch `branch` (extra.size() numbers).
  std::function<std::vector<double>(int branch, int index)> extra_cells = {};
};

/// q.state as layout.state.size() cells (NaN when the point has no state).
std::vector<double> state_cells(const Layout& layout, const BranchPoint& q) {
  const std::size_t n = layout.state.size();
  std::vector<double> s(n, NAN);
  if (static_cast<std::size_t>(q.state.size()) == n)
    for (std::size_t i = 0; i < n; ++i) s[i] = q.state[static_cast<int>(i)];
  return s;
}

void branch_row(io::CsvWriter& w, const Layout& layout, int branch, int index,
                const ContinuationProblem& p, const BranchPoint& q) {
  const std::string status = q.status_text();  // a CsvCell does not copy its text
  std::vector<io::CsvCell> cells;
  cells.push_back(branch);
  cells.push_back(index);
  cells.push_back(q.mu);
  for (double v : state_cells(layout, q)) cells.push_back(v);
  cells.push_back(p.period);
  cells.push_back(q.period);
  cells.push_back(q.residual);
  cells.push_back(q.map_residual);
  cells.push_back(q.iterations);
  cells.push_back(orbits::to_string(q.stability));
  cells.push_back(orbits::to_string(q.type));
  cells.push_back(status);
  for (int i = 0; i < layout.multipliers; ++i) {
    if (i < static_cast<int>(q.multipliers.size())) {
      cells.push_back(q.multipliers[i].real());
      cells.push_back(q.multipliers[i].imag());
    } else {
      cells.push_back(NAN);
      cells.push_back(NAN);
    }
  }
  if (layout.extra_cells)
    for (double v : layout.extra_cells(branch, index)) cells.push_back(v);
  w.row(cells);
}

void bif_row(io::CsvWriter& w, const Layout& layout, int branch, const ContinuationProblem& p,
             const SpecialPoint& s, const std::string& before, const std::string& after) {
  const auto& q = s.point;
  std::vector<io::CsvCell> cells;
  cells.push_back(q.mu);
  cells.push_back(orbits::to_string(s.type));
  cells.push_back(branch);
  for (double v : state_cells(layout, q)) cells.push_back(v);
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
  cells.push_back(orbits::to_string(s.symmetry));
  cells.push_back(s.symmetry == orbits::Symmetry::Antisymmetric
                      ? "yes"
                      : (s.symmetry == orbits::Symmetry::NotAvailable ? "n/a" : "no"));
  cells.push_back(s.accuracy);
  cells.push_back(s.located ? "yes" : "no");
  cells.push_back(q.residual);
  cells.push_back(q.map_residual);
  cells.push_back(before);
  cells.push_back(after);
  w.row(cells);
}

/// The continuation options of the flags (the parameter range from --from, --to, --lo, --hi).
ContinuationOptions continuation_options(const ContinueArgs& a) {
  if (!a.from || !a.to) throw InvalidArgument("--from and --to are required");
  require_finite("from", *a.from);
  require_finite("to", *a.to);
  require(*a.to != *a.from, "to", *a.to, "to != from = " + format_double(*a.from));
  require(a.period >= 1 && a.period <= 16, "period", a.period, "1 <= period <= 16");
  require(a.relax >= 0, "relax", a.relax, "relax >= 0 strides");
  if (a.after_reset && a.before_reset)
    throw InvalidArgument("--after-reset and --before-reset given: expected at most one");
  if (a.before_reset && a.x0.empty())
    throw InvalidArgument("--before-reset is about --x0: expected --x0 with it");
  if (!a.x0.empty() && !a.start.empty())
    throw InvalidArgument("--x0 and --orbit given: expected exactly one");
  if (a.fixed) require_finite("fixed", *a.fixed);
  ContinuationOptions o = a.opt;
  o.direction = *a.to > *a.from ? 1 : -1;
  o.mu_min = a.lo ? *a.lo : std::min(*a.from, *a.to);
  o.mu_max = a.hi ? *a.hi : std::max(*a.from, *a.to);
  require(o.mu_min <= *a.from && *a.from <= o.mu_max, "from", *a.from,
          "lo <= from <= hi = [" + format_double(o.mu_min) + ", " + format_double(o.mu_max) + "]");
  o.validate();
  return o;
}

/// The library's options for the flags: the continuation of every branch (continuation_options)
/// and, with --switch, the switching at the main branch's period doublings and branch points
/// (the library's defaults otherwise: at most 9 branches, doubled periods up to 16).
orbits::BranchSwitchingOptions switching_options(const ContinueArgs& a,
                                                 const ContinuationOptions& o) {
  orbits::BranchSwitchingOptions so;
  so.continuation = o;
  so.switch_branches = a.do_switch;
  return so;
}

/// The branches of a start whose guess never reached its touchdown: the main branch is its failed
/// start alone.
orbits::BranchSwitchingResult failed_start(const ContinuationProblem& problem,
                                           const Eigen::VectorXd& x0, double mu0,
                                           const std::string& start_failure) {
  BranchPoint bp;
  bp.x = x0;
  bp.mu = mu0;
  bp.type = orbits::PointType::Start;
  bp.status = orbits::CorrectorStatus::StartFailure;
  bp.failure = start_failure;
  bp.residual = NAN;
  bp.map_residual = NAN;
  orbits::ContinuedBranch main;
  main.problem = problem;
  main.result.points.push_back(bp);
  main.result.status = orbits::BranchStatus::StartFailure;
  main.result.message =
      "the flow from --x0 (just after the reset) did not reach the reset "
      "guard: " +
      start_failure + " (--before-reset if --x0 is the state before it)";
  orbits::BranchSwitchingResult r;
  r.branches.push_back(main);
  return r;
}

/// The main branch from (x0, mu0), then with --switch the branches switched onto at its period
/// doublings (with_period(2k): the problem of the doubled period) and branch points
/// (orbits/branch_switching.h). A start_failure (non-empty) replaces the main branch by its
/// failed start.
orbits::BranchSwitchingResult follow(const ContinueArgs& a, const ContinuationOptions& o,
                                     const ContinuationProblem& problem, const Eigen::VectorXd& x0,
                                     double mu0, const std::string& start_failure,
                                     const orbits::ProblemOfPeriod& with_period) {
  if (!start_failure.empty()) return failed_start(problem, x0, mu0, start_failure);
  return orbits::continue_with_switching(problem, x0, mu0, switching_options(a, o), with_period);
}

/// How branch b was reached, for the report: "start", or "switch at <type> <param> = <mu>:
/// <switch status>" with, after a period doubling, the start's |S^k(z) - z|.
std::string origin_text(const orbits::BranchSwitchingResult& r, const orbits::ContinuedBranch& b,
                        const std::string& param) {
  if (b.origin == orbits::BranchOrigin::Start) return "start";
  const SpecialPoint& sp = r.origin_point(b);
  std::string s = fmt::format("switch at {} {} = {:.17g}: {}", orbits::to_string(sp.type), param,
                              sp.point.mu, b.switch_result.status_text());
  if (b.switch_result.ok && b.origin == orbits::BranchOrigin::PeriodDoubling) {
    s += fmt::format(", |S^k(z) - z| = {:.3e} at the start", b.period_k_residual);
    if (b.outcome == orbits::SwitchOutcome::Collapsed)
      s += " (collapsed onto the period-k branch: not continued)";
  }
  return s;
}

/// The message of branch b for the report: its result's, or for a switch that was not continued,
/// how it was reached (origin_text).
std::string branch_message(const orbits::ContinuedBranch& b, const std::string& origin) {
  const bool continued = b.outcome == orbits::SwitchOutcome::NotSwitched ||
                         b.outcome == orbits::SwitchOutcome::Continued;
  return continued ? b.result.message : origin;
}

/// The header of --out: branch, index, param, the state, the point's numbers, the multipliers and
/// the layout's extra columns.
std::vector<std::string> branch_header(const Layout& layout) {
  std::vector<std::string> head = {"branch", "index", "param"};
  head.insert(head.end(), layout.state.begin(), layout.state.end());
  for (const char* c :
       {"period", "T", "residual", "map_residual", "iterations", "stability", "type", "status"})
    head.emplace_back(c);
  for (int i = 1; i <= layout.multipliers; ++i) {
    head.push_back(fmt::format("lambda{}_re", i));
    head.push_back(fmt::format("lambda{}_im", i));
  }
  head.insert(head.end(), layout.extra.begin(), layout.extra.end());
  return head;
}

/// The header of --bifurcations-out: param, type, branch, the state, the point's numbers, the
/// crossing multipliers, the symmetry, the location and the stability on both sides.
std::vector<std::string> bifurcations_header(const Layout& layout) {
  std::vector<std::string> bh = {"param", "type", "branch"};
  bh.insert(bh.end(), layout.state.begin(), layout.state.end());
  for (const char* c : {"period", "T", "mult1_re", "mult1_im", "mult2_re", "mult2_im", "symmetry",
                        "symmetry_breaking", "accuracy", "located", "residual", "map_residual",
                        "stability_before", "stability_after"})
    bh.emplace_back(c);
  return bh;
}

/// --columns: the headers of --out and --bifurcations-out for the layout; kExitOk.
int print_columns(const Layout& layout) {
  return print_csv_columns(
      {{"branch", branch_header(layout)}, {"bifurcations", bifurcations_header(layout)}});
}

/// The --bifurcations-out rows: every special point of every branch, with the stability before
/// and after it.
void write_bifurcations(io::CsvWriter& w, const Layout& layout,
                        const orbits::BranchSwitchingResult& r) {
  w.header(bifurcations_header(layout));
  for (const auto& b : r.branches)
    for (const auto& s : b.result.special) {
      const auto& pts = b.result.points;
      const std::string before = s.index >= 0 && s.index < static_cast<int>(pts.size())
                                     ? orbits::to_string(pts[s.index].stability)
                                     : "n/a";
      std::string after = "n/a";
      for (std::size_t k = s.index + 1; k < pts.size(); ++k)
        if (pts[k].type == orbits::PointType::Regular || pts[k].type == orbits::PointType::End) {
          // A failed end point has no stability: an empty cell (as before the enums).
          after = pts[k].converged() ? orbits::to_string(pts[k].stability) : "";
          break;
        }
      bif_row(w, layout, b.id, b.problem, s, before, after);
    }
}

/// Writes --out and --bifurcations-out, prints the summary; the exit code.
int write_and_report(const ContinueArgs& a, const Context& ctx, const std::string& model_json,
                     std::vector<std::string> notes, const Layout& layout,
                     const orbits::BranchSwitchingResult& r) {
  std::vector<std::string> origin;
  for (const auto& b : r.branches) origin.push_back(origin_text(r, b, a.param));
  for (const auto& b : r.branches)
    notes.push_back(fmt::format("branch {} ({}): {} points, {} special, status {} {} ({:.2f} s)",
                                b.id, origin[b.id], b.result.points.size(), b.result.special.size(),
                                orbits::to_string(b.result.status), branch_message(b, origin[b.id]),
                                b.result.seconds));
  io::CsvWriter w(a.out, {ctx.command_line, model_json, notes});
  w.header(branch_header(layout));
  for (const auto& b : r.branches)
    for (std::size_t i = 0; i < b.result.points.size(); ++i)
      branch_row(w, layout, b.id, static_cast<int>(i), b.problem, b.result.points[i]);
  std::unique_ptr<io::CsvWriter> wb;
  if (!a.bif_out.empty()) {
    wb = std::make_unique<io::CsvWriter>(a.bif_out,
                                         io::Provenance{ctx.command_line, model_json, notes});
    write_bifurcations(*wb, layout, r);
  }
  w.commit();
  if (wb) wb->commit();

  for (const auto& b : r.branches) {
    std::string sp;
    for (const auto& s : b.result.special)
      sp += fmt::format(" {} at {} = {:.12g} (+-{:.1e});", orbits::to_string(s.type), a.param,
                        s.point.mu, s.accuracy);
    fmt::print(stderr, "swc continue: branch {} ({}): {} points, status {}.{}\n", b.id,
               origin[b.id], b.result.points.size(), orbits::to_string(b.result.status), sp);
  }
  fmt::print(stderr, "swc continue: wrote {}{}\n", a.out,
             a.bif_out.empty() ? std::string() : " and " + a.bif_out);
  const orbits::ContinuedBranch& main = r.branches[0];
  if (!main.result.any_converged()) {
    fmt::print(stderr, "swc continue: {}\n", main.result.message);
    return kExitNumerical;
  }
  return r.any_converged() ? kExitOk : kExitNumerical;
}

/// The rimless wheel: its gait on the heel-strike guard, continued in slope, l or g.
int run_rimless_wheel(const ContinueArgs& a, const io::ModelSpec& spec,
                      const ContinuationOptions& o, const Context& ctx) {
  io::RimlessWheelModel m = spec.rimless_wheel("swc continue");
  // The model file's names for the wheel's parameters (models/rimless_wheel.h).
  std::string sys_param;
  double* field = nullptr;
  if (a.param == "slope") {
    sys_param = "gamma";
    field = &m.slope;
  } else if (a.param == "l") {
    sys_param = "l";
    field = &m.l;
  } else if (a.param == "g") {
    sys_param = "g";
    field = &m.g;
  } else if (a.param == "m") {
    throw InvalidArgument(
        "param = m is invalid for kind rimless_wheel: the hub mass does not "
        "enter the dynamics (expected slope, l or g)");
  } else if (a.param == "spokes") {
    throw InvalidArgument(
        "param = spokes is invalid for kind rimless_wheel: spokes is an "
        "integer (expected slope, l or g)");
  } else {
    throw InvalidArgument("param = " + a.param +
                          " is invalid for kind rimless_wheel: expected slope, l or g");
  }
  *field = *a.from;
  m.validate();
  require_outputs({{"--out", a.out}, {"--bifurcations-out", a.bif_out}},
                  {{"--model", a.model.file}, {"--orbit", a.start}});
  const RimlessWheel wheel(m.params());

  const Layout layout{{"phi_minus", "omega_minus"}, 2};

  orbits::MapOptions map;
  std::array<double, 2> x_pre{};
  std::string start_failure;
  if (!a.x0.empty()) {
    const auto v = parse_state(a.x0, "--x0", {"phi", "omega"});
    x_pre = {v[0], v[1]};
  } else {
    x_pre = wheel.fixed_point();  // the closed form (gamma + alpha, omega*) before the impact
  }
  if (a.columns) return print_columns(layout);
  if (!a.x0.empty() && !a.before_reset) {
    const PreState<2> p = pre_of_post(wheel, x_pre, 0, map);
    x_pre = p.x;
    if (!p.ok) start_failure = p.status;
  }
  int relaxed = 0;
  for (; start_failure.empty() && relaxed < a.relax; ++relaxed) {
    const auto r = orbits::section_map(wheel, x_pre, 0, a.period, map);
    if (!r.ok()) break;
    x_pre = r.x;
  }
  orbits::ReturnMapProblemOptions po;
  po.k = a.period;
  po.map = map;
  const ContinuationProblem problem = orbits::return_map_problem(wheel, sys_param, 0, x_pre, po);
  const auto with_period = [&](int k) {
    orbits::ReturnMapProblemOptions p2 = po;
    p2.k = k;
    return orbits::return_map_problem(wheel, sys_param, 0, x_pre, p2);
  };
  const orbits::BranchSwitchingResult r = follow(a, o, problem, Eigen::Vector2d(x_pre[0], x_pre[1]),
                                                 *a.from, start_failure, with_period);

  std::vector<std::string> notes = {
      fmt::format("rimless wheel: continuation in {} from {:.17g} to {:.17g}, period {}, return "
                  "map on the heel strike",
                  a.param, *a.from, *a.to, a.period),
      "phi_minus,omega_minus: the state just before the impact; multipliers: both eigenvalues of "
      "the 2x2 return-map Jacobian, decreasing modulus (lambda2 is the section's trivial 0)"};
  if (relaxed > 0) notes.push_back(fmt::format("start relaxed by {} steps", relaxed));
  return write_and_report(a, ctx, io::to_json(spec), notes, layout, r);
}

/// A kind with its own orbit tools (registry/orbit_ops.h) at the start's parameter value.
struct OpsAt {
  registry::OrbitOps ops;
  std::vector<int> hold;
  std::string description, kind, model_json;
};

/// The orbit tools of spec's kind (Route::Generic) with --param set to --from: the five-link
/// robot (--legs springy | locked; exact G_mu for the springy robot, a JetParametrisedSystem,
/// central differences for the locked one) or a tree (g, slope, mu and the file's named
/// parameters; central differences).
OpsAt ops_at(const ContinueArgs& a, const io::ModelSpec& spec, const registry::Kind& kind) {
  const registry::OrbitTools& tools = *kind.orbits;
  const std::vector<std::string> pn = tools.parameter_names(spec);
  if (std::find(pn.begin(), pn.end(), a.param) == pn.end()) {
    std::string list;
    for (const auto& n : pn) list += (list.empty() ? "" : ", ") + n;
    throw InvalidArgument("param = " + a.param + " is invalid for kind " + kind.name +
                          ": expected one of " + list);
  }
  const io::ModelSpec at = tools.with_parameter(spec, a.param, *a.from);
  OpsAt r;
  r.kind = kind.name;
  std::map<std::string, std::string> variants;
  r.ops = registry::make_orbit_ops(kind, at, orbit_variants(kind, a.legs), &variants);
  r.hold = resolve_orbit_hold(a.hold, kind, at, variants, r.ops.state_names);
  r.description = tools.description(variants);
  r.model_json = io::to_json(at);
  return r;
}

/// The columns of a kind with its own orbit tools: every state component just before the
/// strike (*_minus; a held one at its start value), all the multipliers.
Layout ops_layout(const std::vector<std::string>& names) {
  Layout layout;
  layout.multipliers = static_cast<int>(names.size());
  for (const auto& n : names) layout.state.push_back(n + "_minus");
  return layout;
}

/// The gait of a kind with its own orbit tools on its return guard, continued in the parameter.
int run_ops(const ContinueArgs& a, const OpsAt& k, const ContinuationOptions& o,
            const Context& ctx) {
  const registry::OrbitOps& ops = k.ops;
  const std::vector<std::string>& names = ops.state_names;
  const int N = ops.dim();
  if (a.x0.empty())
    throw InvalidArgument("missing start: give --x0 " + joined_names(names) +
                          " (just after the heel strike) for kind " + k.kind);
  const std::vector<double> x_given = parse_state(a.x0, "--x0", names);
  require_outputs({{"--out", a.out}, {"--bifurcations-out", a.bif_out}},
                  {{"--model", a.model.file}, {"--orbit", a.start}});
  const Layout layout = ops_layout(names);
  if (a.columns) return print_columns(layout);

  orbits::MapOptions map;
  std::vector<double> x_pre = x_given;
  std::string start_failure;
  if (!a.before_reset) {
    const registry::PreStateX p = ops.pre_of_post(x_pre, map);
    x_pre = p.x;
    if (!p.ok) start_failure = p.status;
  }
  int relaxed = 0;
  for (; start_failure.empty() && relaxed < a.relax; ++relaxed) {
    const auto r = ops.section_map(x_pre, a.period, map);
    if (!r.ok) break;
    x_pre = r.x;
  }
  orbits::ReturnMapProblemOptions po;
  po.k = a.period;
  po.map = map;
  po.fixed = k.hold;
  const ContinuationProblem problem = ops.problem(a.param, *a.from, x_pre, po);
  const auto with_period = [&](int k) {
    orbits::ReturnMapProblemOptions p2 = po;
    p2.k = k;
    return ops.problem(a.param, *a.from, x_pre, p2);
  };
  std::vector<double> free;
  std::string held;
  for (int i = 0; i < N; ++i) {
    if (std::find(k.hold.begin(), k.hold.end(), i) != k.hold.end()) {
      held += (held.empty() ? "" : ",") + names[static_cast<std::size_t>(i)];
      continue;
    }
    free.push_back(x_pre[static_cast<std::size_t>(i)]);
  }
  const Eigen::VectorXd x0v =
      Eigen::Map<const Eigen::VectorXd>(free.data(), static_cast<Eigen::Index>(free.size()));
  const orbits::BranchSwitchingResult r =
      follow(a, o, problem, x0v, *a.from, start_failure, with_period);
  std::vector<std::string> notes = {
      fmt::format("{}: continuation in {} from {:.17g} to {:.17g}, period {}, return map on the "
                  "heel strike; held at the start: {}",
                  k.description, a.param, *a.from, *a.to, a.period, held.empty() ? "none" : held),
      fmt::format("*_minus: the state just before the strike (held components at the start's "
                  "values); "
                  "multipliers: the {} eigenvalues of the return map's Jacobian, decreasing "
                  "modulus (one is the section's 0)",
                  N)};
  if (relaxed > 0) notes.push_back(fmt::format("start relaxed by {} steps", relaxed));
  return write_and_report(a, ctx, k.model_json, notes, layout, r);
}

/// The step of every converged gait of every branch (ground reaction, means, Froude number), the
/// loop set to the gait's parameter value; a default (not ok) entry for the other points.
std::vector<std::vector<FiveLinkSwcStepStats>> step_stats_of(
    const ContinueArgs& a, const FiveLinkSwcSystem& base, int guard,
    const orbits::BranchSwitchingResult& r) {
  std::vector<std::vector<FiveLinkSwcStepStats>> stats(r.branches.size());
  for (std::size_t b = 0; b < r.branches.size(); ++b)
    for (const auto& q : r.branches[b].result.points) {
      FiveLinkSwcStepStats st;
      if (q.converged() && q.state.size() == 16) {
        try {
          const FiveLinkSwcSystem at = base.with_parameter(a.param, q.mu);
          std::array<double, 16> z;
          for (int i = 0; i < 16; ++i) z[i] = q.state[i];
          st = five_link_swc_step_stats(at, z, guard, a.swc_orbit.samples);
        } catch (const InvalidArgument& e) {
          st.message = e.what();
        }
      }
      stats[b].push_back(st);
    }
  return stats;
}

/// The columns of the five-link SWC branches: the 16 states before the exchange, 16 multipliers,
/// then the command, the step's statistics and the largest multiplier (no cells).
Layout five_link_swc_columns() {
  Layout layout;
  layout.multipliers = 16;
  for (const auto& n : five_link_swc_state_names()) layout.state.push_back(n + "_minus");
  layout.extra = {"xdot_d", "step_length",        "mean_speed", "froude",        "q5_mean",
                  "q5d",    "max_abs_multiplier", "min_fn",     "max_ft_over_fn"};
  return layout;
}

/// five_link_swc_columns with the cells of the extra columns (extra_cells reads r and stats,
/// which must outlive the layout).
Layout five_link_swc_layout(const ContinueArgs& a, const FiveLinkSwcConfig& c,
                            const orbits::BranchSwitchingResult& r,
                            const std::vector<std::vector<FiveLinkSwcStepStats>>& stats) {
  Layout layout = five_link_swc_columns();
  const double xdot_d = c.speed_profile.front().speed;
  const bool speed = a.param == "speed";
  layout.extra_cells = [&r, &stats, xdot_d, speed](int b, int i) {
    const auto& q =
        r.branches[static_cast<std::size_t>(b)].result.points[static_cast<std::size_t>(i)];
    const auto& st = stats[static_cast<std::size_t>(b)][static_cast<std::size_t>(i)];
    const double xd = speed ? q.mu : xdot_d;
    double lam = NAN;
    if (q.converged() && !q.multipliers.empty()) {
      lam = 0.0;
      for (const auto& l : q.multipliers) lam = std::max(lam, std::abs(l));
    }
    const double q5d = q.state.size() == 16 ? q.state[FiveLinkSwcSystem::kQ5d] : NAN;
    if (!st.ok) return std::vector<double>{xd, NAN, NAN, NAN, NAN, q5d, lam, NAN, NAN};
    return std::vector<double>{xd,  st.step_length, st.mean_speed,    st.froude, st.q5_mean, q5d,
                               lam, st.min_fn,      st.max_ft_over_fn};
  };
  return layout;
}

/// Prints the ground-reaction limit along the main branch (in the order of the branch): the first
/// gait that needs the ground to pull or to hold more than mu_friction fn, and the last one
/// before it that does not.
void report_ground_reaction_limit(const ContinueArgs& a, const orbits::ContinuedBranch& main,
                                  const std::vector<FiveLinkSwcStepStats>& stats,
                                  double mu_friction) {
  const auto& pts = main.result.points;
  int last_ok = -1, first_bad = -1;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& st = stats[i];
    if (!pts[i].converged() || !st.ok) continue;
    if (st.min_fn <= 0.0 || st.max_ft_over_fn > mu_friction) {
      first_bad = static_cast<int>(i);
      break;
    }
    last_ok = static_cast<int>(i);
  }
  if (first_bad >= 0) {
    const auto& st = stats[static_cast<std::size_t>(first_bad)];
    std::string prev;
    if (last_ok >= 0) {
      const auto& sp = stats[static_cast<std::size_t>(last_ok)];
      prev = fmt::format(
          "; the last admissible gait: {} = {:.6g}, mean speed {:.6g} m/s (Froude "
          "{:.4g}), min fn {:.6g} N, max |ft|/fn {:.4g}",
          a.param, pts[static_cast<std::size_t>(last_ok)].mu, sp.mean_speed, sp.froude, sp.min_fn,
          sp.max_ft_over_fn);
    }
    fmt::print(stderr,
               "swc continue: ground-reaction limit: the first gait that needs the ground to {} "
               "is at {} = {:.6g}, mean speed {:.6g} m/s (Froude {:.4g}; min fn {:.6g} N, max "
               "|ft|/fn {:.4g}, mu = {:g}){}\n",
               st.min_fn <= 0.0 ? "pull (fn <= 0)" : "hold more than mu fn", a.param,
               pts[static_cast<std::size_t>(first_bad)].mu, st.mean_speed, st.froude, st.min_fn,
               st.max_ft_over_fn, mu_friction, prev);
  } else if (last_ok >= 0) {
    fmt::print(stderr,
               "swc continue: ground-reaction limit: none on the branch (every gait has fn > 0 "
               "and |ft|/fn <= mu = {:g}; the last: {} = {:.6g}, mean speed {:.6g} m/s)\n",
               mu_friction, a.param, pts[static_cast<std::size_t>(last_ok)].mu,
               stats[static_cast<std::size_t>(last_ok)].mean_speed);
  }
}

/// The five-link robot under SWC with speed control (--controller swc-exact | swc-pd,
/// five_link_swc_orbit.h): its limit cycle on the exchange, continued in any of the loop's
/// parameters (speed, qbar, gamma1, ...; G_mu by central differences), with the ground reaction
/// of every gait's step and the first gait that needs the ground to pull or to hold more than mu.
int run_five_link_swc(const ContinueArgs& a, const io::ModelSpec& spec,
                      const ContinuationOptions& o, const CLI::App& cmd, const Context& ctx) {
  const FiveLinkParams P = spec.five_link("swc continue");
  const FiveLinkSwcConfig c =
      five_link_swc_orbit_config(a.controller, a.qbar, a.gains.kp, a.gains.kd, a.swc_orbit, P, cmd);
  const FiveLinkSwcSystem base(c);
  const auto pnames = base.parameter_names();
  if (std::find(pnames.begin(), pnames.end(), a.param) == pnames.end()) {
    std::string list;
    for (const auto& n : pnames) list += (list.empty() ? "" : ", ") + n;
    throw InvalidArgument("param = " + a.param +
                          " is invalid for the five-link SWC closed loop: expected one of " + list);
  }
  const FiveLinkSwcSystem sys = base.with_parameter(a.param, *a.from);  // names a bad value
  const int guard = five_link_swc_section(sys);
  std::array<double, 16> given{};
  if (!a.x0.empty()) given = five_link_swc_guess(sys, a.x0);
  require_outputs({{"--out", a.out}, {"--bifurcations-out", a.bif_out}},
                  {{"--model", a.model.file}});
  if (a.columns) return print_columns(five_link_swc_columns());

  orbits::MapOptions map;
  std::string start_failure;
  std::array<double, 16> x_pre = given;
  if (a.x0.empty()) {
    const SettledGuess g = five_link_swc_settled_guess(sys, guard, a.swc_orbit.settle);
    x_pre = g.x;
    if (!g.ok) start_failure = g.status;
  }
  if (start_failure.empty() && !a.before_reset) {
    const PreState<16> p = five_link_swc_pre_of_post(sys, x_pre, guard, map);
    x_pre = p.x;
    if (!p.ok) start_failure = p.status;
  }
  int relaxed = 0;
  if (start_failure.empty() && a.relax > 0 &&
      five_link_swc_relax(sys, x_pre, guard, a.period, a.relax, map))
    relaxed = a.relax;
  orbits::ReturnMapProblemOptions po;
  po.k = a.period;
  po.map = map;
  const ContinuationProblem problem = five_link_swc_problem(sys, a.param, guard, x_pre, po);
  const auto with_period = [&](int k) {
    orbits::ReturnMapProblemOptions p2 = po;
    p2.k = k;
    return five_link_swc_problem(sys, a.param, guard, x_pre, p2);
  };
  const Eigen::VectorXd x0v = Eigen::Map<const Eigen::VectorXd>(x_pre.data(), 16);
  const orbits::BranchSwitchingResult r =
      follow(a, o, problem, x0v, *a.from, start_failure, with_period);

  const double mu_friction = P.mu;
  const auto stats = step_stats_of(a, base, guard, r);
  const Layout layout = five_link_swc_layout(a, c, r, stats);
  std::vector<std::string> notes = {
      fmt::format("five-link SWC closed loop ({}, speed control {}, xdot_d = {} m/s, qbar = {}, "
                  "ground {}): continuation in {} from {:.17g} to {:.17g}, period {}, return map "
                  "on {}",
                  a.controller, a.swc_orbit.swc.speed_control, c.speed_profile.front().speed,
                  a.qbar, a.swc_orbit.ground, a.param, *a.from, *a.to, a.period,
                  sys.guard(guard).name),
      fmt::format("*_minus: the state just before the exchange (s = T, X = the step length); "
                  "multipliers: the 16 eigenvalues of the return map's Jacobian, decreasing "
                  "modulus (one is the section's 0; s, X give two more zeros); mean_speed = X/s; "
                  "froude = mean_speed^2/(g r0); q5_mean, min_fn, max_ft_over_fn over {} dense "
                  "samples of the step; mu = {}",
                  a.swc_orbit.samples, mu_friction)};
  if (relaxed > 0) notes.push_back(fmt::format("start relaxed by {} steps", relaxed));
  const int code = write_and_report(a, ctx, io::to_json(spec), notes, layout, r);
  report_ground_reaction_limit(a, r.branches[0], stats[0], mu_friction);
  return code;
}

/// The SWC closed loop of the compass: its orbits on the exchange guard (q1 = qbar), continued in
/// any of the loop's parameters (m1, m2, L, b, g, slope, qbar, kp, kd).
int run_closed_loop(const ContinueArgs& a, const CompassParams& P, const ContinuationOptions& o,
                    const CLI::App& cmd, const Context& ctx) {
  for (const char* f : {"--orbit", "--fixed"})
    if (cmd.count(f) > 0)
      throw InvalidArgument(std::string(f) + " is not supported with --controller " + a.controller +
                            ": give --x0 q1,q2,qd1,qd2 (just after the reset)");
  if (a.x0.empty())
    throw InvalidArgument(
        "missing start: give --x0 q1,q2,qd1,qd2 (just after the reset) with "
        "--controller " +
        a.controller);
  CompassSystemConfig c;
  c.model = P;
  c.controller = a.controller == "swc-exact" ? ControllerKind::SwcExact : ControllerKind::SwcPd;
  c.reset = a.reset == "impact" ? ResetKind::Impact : ResetKind::Ideal;
  require(a.qbar > 0.0 && a.qbar < std::numbers::pi / 2, "qbar", a.qbar, "0 < qbar < pi/2 [rad]");
  require_finite("kp", a.gains.kp);
  require_finite("kd", a.gains.kd);
  c.qbar = a.qbar;
  c.gains = a.gains;
  c.validate();
  const CompassSystem base(c);
  const auto names = base.parameter_names();
  if (std::find(names.begin(), names.end(), a.param) == names.end())
    throw InvalidArgument("param = " + a.param + " is invalid with --controller " + a.controller +
                          ": expected one of m1, m2, L, b, g, slope, qbar, kp, kd");
  const CompassSystem loop = base.with_parameter(a.param, *a.from);
  require_outputs({{"--out", a.out}, {"--bifurcations-out", a.bif_out}},
                  {{"--model", a.model.file}, {"--orbit", a.start}});

  const Layout layout{{"q1", "q2", "qd1", "qd2"}, 4};
  orbits::MapOptions map;
  const State4<double> x = parse_state4(a.x0, "--x0", {"q1", "q2", "qd1", "qd2"});
  if (a.columns) return print_columns(layout);
  std::array<double, 4> x_pre = x;
  std::string start_failure;
  if (!a.before_reset) {
    const PreState<4> p = pre_of_post(loop, x, 0, map);
    x_pre = p.x;
    if (!p.ok) start_failure = p.status;
  }
  int relaxed = 0;
  for (; start_failure.empty() && relaxed < a.relax; ++relaxed) {
    const auto r = orbits::section_map(loop, x_pre, 0, a.period, map);
    if (!r.ok()) break;
    x_pre = r.x;
  }
  orbits::ReturnMapProblemOptions po;
  po.k = a.period;
  po.map = map;
  const ContinuationProblem problem = orbits::return_map_problem(loop, a.param, 0, x_pre, po);
  const auto with_period = [&](int k) {
    orbits::ReturnMapProblemOptions p2 = po;
    p2.k = k;
    return orbits::return_map_problem(loop, a.param, 0, x_pre, p2);
  };
  const Eigen::Vector4d x0v(x_pre[0], x_pre[1], x_pre[2], x_pre[3]);
  const orbits::BranchSwitchingResult r =
      follow(a, o, problem, x0v, *a.from, start_failure, with_period);
  std::vector<std::string> notes = {
      fmt::format("closed loop: controller {}, reset {}, qbar {}, kp {}, kd {}; continuation in {} "
                  "from {:.17g} to {:.17g}, period {}, return map on exchange+ (q1 = qbar)",
                  a.controller, a.reset, a.qbar, a.gains.kp, a.gains.kd, a.param, *a.from, *a.to,
                  a.period),
      "q1,q2,qd1,qd2: the state just before the exchange (velocity form); multipliers: the four "
      "eigenvalues of the return map's Jacobian, decreasing modulus (one is the section's 0)"};
  if (relaxed > 0) notes.push_back(fmt::format("start relaxed by {} steps", relaxed));
  return write_and_report(a, ctx, io::to_json(P), notes, layout, r);
}

/// The passive compass's start: canonical, on its touchdown (the state before the reset), relaxed
/// by --relax strides; `failure` non-empty when the flow from the post-reset state did not reach
/// the touchdown.
struct CompassStart {
  State4<double> z0{};
  bool post_reset = true;  ///< z0 is the state just after the reset (not yet at its touchdown)
  std::string failure;
  int relaxed = 0;
};

/// The start from --x0 or --orbit as given, canonical, checked against the guards (swc::
/// InvalidArgument naming it); not yet flowed (compass_to_touchdown).
CompassStart compass_given_start(const ContinueArgs& a, const CompassParams& P) {
  CompassStart s;
  s.post_reset = !a.before_reset;
  if (!a.x0.empty()) {
    const auto x = parse_state4(a.x0, "--x0", {"q1", "q2", "qd1", "qd2"});
    s.z0 = compass::to_canonical(P, x);
  } else {
    s.z0 = read_start(a.start, P, &s.post_reset);
  }
  // A touchdown state lies on the touchdown guard by construction: only the terminal guard
  // (the hip below the ground) is checked unless the state is the one just after the reset.
  require_passive_state(P, compass::to_velocity(P, s.z0), a.x0.empty() ? "--orbit state" : "--x0",
                        s.post_reset ? GuardsChecked::All : GuardsChecked::TerminalOnly);
  return s;
}

/// The given start flowed to its touchdown when it is the state just after the reset, then
/// relaxed by the stride map of the passive walker: the return map of its touchdown guard in
/// canonical coordinates (CompassCanonicalChart).
void compass_to_touchdown(CompassStart& s, const ContinueArgs& a, const CompassSystem& walker,
                          const orbits::MapOptions& map) {
  const CompassParams& P = walker.model();
  if (s.post_reset) {
    // --x0 (and a fixed-point CSV's row) is the state just after the reset: flow it to its
    // touchdown first.
    const PreState<4> p = pre_of_post(walker, compass::to_velocity(P, s.z0), 0, map);
    if (p.ok)
      s.z0 = compass::to_canonical(P, p.x);
    else
      s.failure = p.status;
  }
  for (; s.failure.empty() && s.relaxed < a.relax; ++s.relaxed) {
    State4<double> z;
    if (!orbits::chart_map(walker, CompassCanonicalChart{}, s.z0, 0, a.period, map, &z).ok()) break;
    s.z0 = z;
  }
}

/// A passive compass problem in the touchdown chart y = (q1, p1, p2) (CompassTouchdownChart) with
/// its points reported as the canonical touchdown state (q1, q2, p1, p2), q2 = 2 slope - q1, for
/// the columns q1,q2,p1,p2 (a failed evaluation reports none); slope_is_param: the slope is the
/// continuation parameter mu, else `slope`.
ContinuationProblem with_canonical_states(ContinuationProblem p, bool slope_is_param,
                                          double slope) {
  p.state_names = {"q1", "q2", "p1", "p2"};
  p.eval = [eval = std::move(p.eval), slope_is_param, slope](const Eigen::VectorXd& x, double mu) {
    ContinuationEval e = eval(x, mu);
    if (!e.ok() || e.state.size() != 3) {
      e.state.resize(0);
      return e;
    }
    const std::array<double, 4> z = CompassTouchdownChart::canonical(
        slope_is_param ? mu : slope, std::array<double, 3>{e.state[0], e.state[1], e.state[2]});
    e.state = Eigen::Map<const Eigen::Vector4d>(z.data());
    return e;
  };
  return p;
}

/// The passive compass (fixed points of (F∘pre)^k in a model parameter, or the symmetric families
/// of F∘R in q1 or H0) and, with --controller, its SWC closed loop (run_closed_loop). Both are
/// problems of the passive CompassSystem's touchdown guard in CompassTouchdownChart: a model
/// parameter by return_map_problem (orbits/return_map_problem.h), a family by
/// symmetric_family_problem (orbits/symmetric_family.h).
int run_compass(const ContinueArgs& a, const io::ModelSpec& spec, const ContinuationOptions& o,
                const CLI::App& cmd, const Context& ctx) {
  CompassParams P = spec.compass("swc continue");
  if (a.reset != "impact" && a.reset != "mirror")
    throw InvalidArgument("reset = " + a.reset + " is invalid: expected impact or mirror");
  if (a.controller != "none" && a.controller != "swc-exact" && a.controller != "swc-pd")
    throw InvalidArgument("--controller = " + a.controller +
                          ": expected none, swc-exact or swc-pd");
  if (a.controller != "none") return run_closed_loop(a, P, o, cmd, ctx);
  if (a.x0.empty() && a.start.empty())
    throw InvalidArgument("missing start: give --x0 q1,q2,qd1,qd2 or --orbit FILE");
  const bool family = a.param == "q1" || a.param == "H0";
  const std::vector<std::string> model_params = {"m1", "m2", "L", "b", "g", "slope"};
  const bool model_param =
      std::find(model_params.begin(), model_params.end(), a.param) != model_params.end();
  if (!family && !model_param)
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
  // The passive walker (controller none) with the reset before each stride: R1 (impact) or R
  // (mirror, ResetKind::Ideal), at the model parameter's start value.
  CompassSystemConfig c;
  c.model = P;
  c.controller = ControllerKind::None;
  c.reset = a.reset == "impact" ? ResetKind::Impact : ResetKind::Ideal;
  CompassSystem walker(c);
  if (model_param) walker = walker.with_parameter(a.param, *a.from);  // validated
  P = walker.model();
  require_outputs({{"--out", a.out}, {"--bifurcations-out", a.bif_out}},
                  {{"--model", a.model.file}, {"--orbit", a.start}});

  const Layout layout{{"q1", "q2", "p1", "p2"}, 3};
  const orbits::MapOptions map;
  CompassStart start = compass_given_start(a, P);
  if (a.columns) return print_columns(layout);
  compass_to_touchdown(start, a, walker, map);
  const State4<double>& z0 = start.z0;
  const std::array<double, 3> y0{z0[0], z0[2], z0[3]};  // CompassTouchdownChart

  ContinuationProblem problem;
  Eigen::VectorXd x0;
  double mu0 = *a.from;
  std::string fixed_note;
  orbits::ReturnMapProblemOptions po;
  po.k = a.period;
  po.map = map;
  if (family) {
    orbits::SymmetricFamilyOptions so;
    so.component = 0;  // q1*
    so.parameter =
        a.param == "q1" ? orbits::FamilyParameter::Component : orbits::FamilyParameter::Energy;
    so.fixed = a.fixed
                   ? *a.fixed
                   : (a.param == "q1" ? walker.energy(CompassCanonicalChart{}.to_state(walker, z0))
                                      : z0[0]);
    so.map = map;
    fixed_note = fmt::format("{} = {:.17g} fixed", a.param == "q1" ? "H0" : "q1", so.fixed);
    problem = orbits::symmetric_family_problem(walker, 0, so, CompassTouchdownChart{});
    problem.param_name = a.param;
    x0 = Eigen::Vector2d(z0[2], z0[3]);
  } else {
    problem = orbits::return_map_problem(walker, a.param, 0, y0, po, CompassTouchdownChart{});
    x0 = Eigen::Vector3d(y0[0], y0[1], y0[2]);
  }
  const bool slope_is_param = a.param == "slope";
  problem = with_canonical_states(std::move(problem), slope_is_param, P.slope);
  // The doubled-period problem (for the stride map's period doublings; a family has none).
  orbits::ProblemOfPeriod with_period;
  if (!family)
    with_period = [&](int k) {
      orbits::ReturnMapProblemOptions p2 = po;
      p2.k = k;
      return with_canonical_states(
          orbits::return_map_problem(walker, a.param, 0, y0, p2, CompassTouchdownChart{}),
          slope_is_param, P.slope);
    };
  const orbits::BranchSwitchingResult r =
      follow(a, o, problem, x0, mu0, start.failure, with_period);

  // Output.
  std::vector<std::string> notes = {
      fmt::format("continuation in {} from {:.17g} to {:.17g}, reset {}, period {} {}", a.param,
                  *a.from, *a.to, a.reset, a.period, fixed_note),
      "multipliers: eigenvalues of the section Jacobian of (F∘pre)^k in (q1, p1, p2), sorted by "
      "modulus"};
  if (family)
    notes.push_back(
        "symmetric family: trivial multipliers {1, 1, -1} ((F∘R)^2 = id) excluded "
        "from stability and PD/NS tests; residual = |G|, map_residual = |S(z) - z| in (q1, p1, "
        "p2)");
  if (start.relaxed > 0) notes.push_back(fmt::format("start relaxed by {} strides", start.relaxed));
  return write_and_report(a, ctx, io::to_json(P), notes, layout, r);
}

int run(const ContinueArgs& a, const CLI::App& cmd, const Context& ctx) {
  if (a.out.empty() && !a.columns) throw CLI::RequiredError("--out");
  const io::ModelSpec spec = load_model_spec(a.model);
  const ContinuationOptions o = continuation_options(a);
  const Dispatch d = dispatch(spec, registry::Command::Continue, cmd, a.controller);
  if (d.route == registry::Route::FiveLinkSwc) return run_five_link_swc(a, spec, o, cmd, ctx);
  refuse_flags(cmd, five_link_swc_orbit_flags(), d.kind->name,
               "it is the five-link SWC closed loop's (kind five_link with --controller "
               "swc-exact|swc-pd)");
  switch (d.route) {
    case registry::Route::RimlessWheel: return run_rimless_wheel(a, spec, o, ctx);
    case registry::Route::Generic: return run_ops(a, ops_at(a, spec, *d.kind), o, ctx);
    case registry::Route::Compass: return run_compass(a, spec, o, cmd, ctx);
    default:
      throw InternalError(std::string("swc continue has no route ") + registry::to_string(d.route));
  }
}

/// The help's footer: examples, the start, the parameters, the columns of both CSVs, exit codes.
const char* continue_footer() {
  return "Examples (the first period doubling of the passive compass gait, from the 3 deg gait):\n"
         "  swc continue --model data/models/compass_slope.json --x0=-0.2,0.3,1.1,0.3 --relax 40 "
         "--param slope --from 0.05235987755982988 --to 0.09 --ds 0.02 --ds-max 0.2 --switch --out "
         "branch.csv --bifurcations-out bif.csv\n"
         "  swc continue --model data/models/fig3.json --reset mirror --param H0 "
         "--x0=Q1,Q2,QD1,QD2 --from H --to H2 --out fam.csv   (the start: q1,q2,qd1,qd2 of the "
         "first row, t = 0, of a swc orbit CSV, the state just after the reset)\n"
         "  swc continue --model rw.json --param slope --from 0.08 --to 0.15 --out wheel.csv   "
         "(rimless wheel; --x0 phi,omega optional)\n"
         "  swc continue --model springy.json --param slope --from 0.05 --to 0.06 --x0=Q1,..,QD5 "
         "--out fl.csv   (five_link: --legs springy|locked, --hold)\n"
         "  swc continue --model data/models/skipper.json --controller swc-exact --speed-control "
         "torso --speed 0.5 --qbar 0.25 --param speed --from 0.5 --to 2 --ground ignore --out "
         "fam.csv   (the five-link SWC closed loop, docs/speed-limit-cycles.md: --param speed, "
         "qbar, gamma1, ...)\n"
         "--x0 is the state just after the reset (--after-reset is accepted and changes nothing; "
         "--before-reset: --x0 is the touchdown state).\n"
         "Parameters m1, m2, L, b, g, slope [model units, slope in rad]: fixed points of (F∘pre)^k "
         "on the touchdown section; q1 [rad], H0 [J]: symmetric families of F∘R (level ground, "
         "--reset mirror), the other family parameter fixed by --fixed.\n"
         "Branch CSV (--out), one row per point: branch, index, param, the state on the section "
         "before the reset (the passive compass: q1,q2,p1,p2 at touchdown [rad, kg m^2/s]; its SWC "
         "closed loop: q1,q2,qd1,qd2; the other kinds: <state name>_minus for every component of "
         "the kind's state, held ones at their start values), period (strides k), T [s], residual, "
         "map_residual, iterations, stability, type, status, lambda{1..m}_re, lambda{1..m}_im: the "
         "eigenvalues of the section map's Jacobian (the passive compass: 3, in (q1, p1, p2); the "
         "others: all n of an n-state map), decreasing modulus, nan where missing; then the "
         "five-link SWC closed loop's command and step: xdot_d, step_length [m], mean_speed [m/s], "
         "froude, q5_mean, q5d [rad], max_abs_multiplier, min_fn [N], max_ft_over_fn. Special "
         "points CSV (--bifurcations-out), one row per special point: param, type, branch, the "
         "same state, period, T, the crossing multipliers mult{1,2}_re/_im, symmetry, "
         "symmetry_breaking, accuracy, located, residual, map_residual, stability_before, "
         "stability_after. --columns prints the exact lists for a model and options, e.g. swc "
         "continue --model rw.json --param slope --from 0.08 --to 0.15 --columns.\n"
         "Exit codes: 0 points converged; 1 no point converged (the CSV holds the failed start); 2 "
         "bad input; 3 internal error.";
}

}  // namespace

void add_continue_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<ContinueArgs>();
  CLI::App* cmd = app.add_subcommand(
      "continue",
      "Continue periodic gaits (the passive compass, its SWC closed loop, the rimless wheel, the "
      "passive five-link robot) in "
      "one parameter (pseudo-arclength), "
      "locate folds, branch points, period doublings and Neimark-Sacker points, and switch "
      "branches.");
  cmd->footer(continue_footer());
  add_model_options(*cmd, a->model);
  cmd->add_option(
         "--param", a->param,
         "Continuation parameter: m1, m2, L, b, g, slope, q1, H0 (compass); also qbar, kp, kd "
         "with --controller; slope, l, g (rimless wheel); any model key (five_link)")
      ->required();
  cmd->add_option("--from", a->from, "Start value of the parameter")->required();
  cmd->add_option("--to", a->to, "The branch ends when the parameter leaves [from, to]")
      ->required();
  cmd->add_option("--x0", a->x0,
                  "Start guess q1,q2,qd1,qd2 [rad, rad/s]: the state just after the reset, as in "
                  "fixed-point and floquet (flowed to its touchdown first); see --before-reset")
      ->type_name("Q1,Q2,QD1,QD2");
  cmd->add_option("--orbit,--start", a->start,
                  "The start: the first converged row of a fixed-point CSV (the state just after "
                  "the reset) or of a continue branch CSV (the touchdown state), as floquet "
                  "--orbit takes it; also spelled --start")
      ->type_name("FILE");
  cmd->add_option("--reset", a->reset,
                  "Reset before each stride: impact (R1) or mirror (R; also spelled ideal, as in "
                  "simulate)")
      ->transform(CLI::Transformer(std::map<std::string, std::string>{{"ideal", "mirror"}}))
      ->capture_default_str();
  cmd->add_option("--controller", a->controller,
                  "Orbits of: none (the passive stride map) or the SWC closed loop, swc-exact or "
                  "swc-pd, on its exchange q1 = qbar (--param also qbar, kp, kd)")
      ->capture_default_str();
  cmd->add_option("--kp", a->gains.kp, "SWC PD proportional gain [N m/rad]")->capture_default_str();
  cmd->add_option("--kd", a->gains.kd, "SWC PD derivative gain [N m s/rad]")->capture_default_str();
  cmd->add_option("--qbar", a->qbar, "SWC switching angle, 0 < qbar < pi/2 [rad]")
      ->capture_default_str();
  cmd->add_option("--legs", a->legs,
                  "five_link: springy (10 states) or locked (legs held at r0, 6 states)")
      ->capture_default_str();
  cmd->add_option("--hold", a->hold,
                  "five_link: components held at the start: auto (q5,qd5 when the torso is a free "
                  "rotor, m_t c = 0; else none), none, or a list of state names")
      ->capture_default_str();
  cmd->add_option("--period", a->period, "k of (F∘pre)^k, 1..16")->capture_default_str();
  cmd->add_option("--fixed", a->fixed,
                  "Families: the fixed H0 (--param q1) or q1* (--param H0); default from the "
                  "start");
  cmd->add_option("--relax", a->relax, "Apply the map this many times to the start first")
      ->capture_default_str();
  cmd->add_flag("--after-reset", a->after_reset,
                "Accepted for compatibility and ignored: --x0 is the state just after the reset "
                "by default");
  cmd->add_flag("--before-reset", a->before_reset,
                "--x0 is the touchdown state, just before the reset (no flow first)");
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
  add_five_link_swc_orbit_options(*cmd, a->swc_orbit);
  auto* out = cmd->add_option("--out", a->out, "Branch CSV (required but with --columns)")
                  ->type_name("FILE");
  auto* bif_out =
      cmd->add_option("--bifurcations-out", a->bif_out, "Special points CSV")->type_name("FILE");
  cmd->add_flag("--columns", a->columns,
                "Check the arguments as a run would, write nothing, and print the columns of "
                "the branch CSV and of the special points CSV of this run (model kind, "
                "controller, --param, --legs) on stdout; no continuation")
      ->excludes(out)
      ->excludes(bif_out);
  cmd->callback([a, cmd, &ctx, exit_code] { *exit_code = run(*a, *cmd, ctx); });
}

}  // namespace swc::cli
