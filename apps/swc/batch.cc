#include "batch.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "csv_columns.h"
#include "dispatch.h"
#include "loop_request.h"
#include "run_control.h"
#include "swc/core/bytes.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/validate.h"
#include "swc/integrate/batch.h"
#include "swc/io/csv_reader.h"
#include "swc/io/csv_writer.h"
#include "swc/io/number.h"
#include "swc/registry/run_row.h"
#include "swc/run/session.h"

namespace swc::cli {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  for (;;) {
    const auto p = s.find(sep);
    parts.push_back(trim(s.substr(0, p)));
    if (p == std::string_view::npos) return parts;
    s.remove_prefix(p + 1);
  }
}

/// A finite double spelled by s (io::to_double), else false.
bool parse_double(std::string_view s, double& x) {
  const auto v = io::to_double(s);
  if (v) x = *v;
  return v.has_value();
}

/// names joined by ", ", the last two by " and ".
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return s;
}

struct BatchArgs {
  LoopArgs loop;
  IntegrationArgs run;
  std::string x0_csv, grid, x0;
  bool manifold = false;
  int threads = 0;
  int width = 0;
  std::string out;
  bool columns = false;  ///< --columns: print the table's columns, write nothing
};

/// The states of a CSV file with the columns `names` (by header name, any order).
std::vector<std::vector<double>> read_named_states(const std::string& path,
                                                   const std::vector<std::string>& names) {
  const io::CsvTable t = io::read_csv(path, "--x0-csv '" + path + "'");
  std::string expected = "columns ";
  for (std::size_t k = 0; k < names.size(); ++k) expected += (k ? "," : "") + names[k];
  expected += " (any order)";
  std::vector<int> col(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) col[k] = t.require_column(names[k], expected);
  t.require_rows();
  std::vector<std::vector<double>> states(t.rows.size(), std::vector<double>(names.size()));
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t k = 0; k < names.size(); ++k) states[r][k] = t.number(r, col[k]);
  return states;
}

/// The runs of all states as a map of the current session (run/session.h): blocks of
/// kBatchBlock trajectories, each integrated batched on all threads by `block`, spread over the
/// processes of a distributed run and journaled for --resume.
constexpr std::size_t kBatchBlock = 1024;
template <class Block>
std::vector<registry::RunRowX> map_rows(std::size_t n, const Block& block) {
  return run::map_items<registry::RunRowX>(
      "trajectories", n, kBatchBlock, block,
      [](ByteWriter& w, const registry::RunRowX& r) {
        registry::RunRowX::fields(r, [&](const auto& x) { w.put(x); });
      },
      [](ByteReader& rd) {
        registry::RunRowX r;
        registry::RunRowX::fields(r, [&](auto& x) { rd.get(x); });
        return r;
      },
      run::Results::RootOnly);  // rank 0 writes the table; the other ranks need no copy
}

/// The batch options of the runs: the integrator of the flags, events recorded (the events column
/// counts them), no trajectories; validated.
BatchOptions batch_options(const BatchArgs& a) {
  BatchOptions bo;
  bo.integrator = integration_options(a.run);
  bo.integrator.record_trajectory = false;
  bo.integrator.record_events = true;
  bo.threads = a.threads;
  bo.width = a.width;
  bo.keep_messages = false;
  bo.validate();
  return bo;
}

/// The table's header: index and termination, then the kind's columns (BatchTools::table) or
/// t_final, the state at t_final named by `names`, the events and heel strikes, the steps, the
/// energy at the start and the end. write_table and --columns take it from here.
std::vector<std::string> batch_table_columns(const std::vector<std::string>& names,
                                             const registry::BatchTable* table) {
  std::vector<std::string> head{"index", "termination"};
  if (table) {
    head.insert(head.end(), table->columns.begin(), table->columns.end());
  } else {
    head.emplace_back("t_final");
    head.insert(head.end(), names.begin(), names.end());
    for (const char* c : {"events", "heel_strikes", "steps", "E0", "E"}) head.emplace_back(c);
  }
  return head;
}

/// The table: one row per start in the columns of batch_table_columns; then the report line. The
/// exit code.
int write_table(const BatchArgs& a, const io::Provenance& provenance,
                const std::vector<std::string>& names, const registry::BatchTable* table,
                const std::vector<registry::RunRowX>& rows, int width, int threads,
                double seconds) {
  io::CsvWriter w(a.out, provenance);
  w.header(batch_table_columns(names, table));
  std::map<std::string, long> counts;
  bool all_physical = true;
  std::vector<io::CsvCell> cells;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const registry::RunRowX& run = rows[i];
    const std::string termination = to_string(run.termination);
    cells.clear();
    cells.emplace_back(static_cast<long>(i));
    cells.emplace_back(termination);
    if (table) {
      table->cells(run, cells);
    } else {
      cells.emplace_back(run.t_final);
      for (double v : run.x_final) cells.emplace_back(v);
      cells.emplace_back(run.events);
      cells.emplace_back(run.heel_strikes);
      cells.emplace_back(run.steps);
      cells.emplace_back(run.E0);
      cells.emplace_back(run.E);
    }
    w.row(cells);
    ++counts[termination];
    all_physical = all_physical && run.physical;
  }
  w.commit();

  std::vector<std::string> parts;
  for (const auto& [name, n] : counts) parts.push_back(fmt::format("{} {}", n, name));
  fmt::print(stderr, "swc batch: {} trajectories ({} lanes, {} threads, {:.3g} s): {}; wrote {}\n",
             rows.size(), width, threads, seconds, fmt::join(parts, ", "), a.out);
  return all_physical ? kExitOk : kExitNumerical;
}

/// The starts of --x0-csv (columns named by the kind's state names) or, for a kind with a grid
/// (BatchTools::grid), of --grid around --x0 (onto --manifold), in input order, each checked by
/// the kind for the loop.
std::vector<std::vector<double>> starts(const BatchArgs& a, const io::ModelSpec& spec,
                                        const registry::Kind& kind,
                                        const registry::LoopRequest& loop) {
  const registry::BatchTools& tools = *kind.batch;
  const std::vector<std::string> names = kind.state_names(spec);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
  if (!tools.grid) {
    if (!a.grid.empty() || !a.x0.empty() || a.manifold)
      throw InvalidArgument(std::string(!a.grid.empty() ? "--grid"
                                        : a.manifold    ? "--manifold"
                                                        : "--x0") +
                            " is not supported for kind " + kind.name +
                            ": give the initial states as --x0-csv FILE with columns " + list);
    if (a.x0_csv.empty())
      throw InvalidArgument("missing initial states: give --x0-csv FILE with columns " + list +
                            " (kind " + kind.name + ")");
  } else if (a.x0_csv.empty() == a.grid.empty()) {
    throw InvalidArgument(a.grid.empty()
                              ? "missing initial states: give --x0-csv FILE or --grid " +
                                    names.front() + "=A:B:N,..."
                              : "--x0-csv and --grid given: expected exactly one of them");
  }
  std::vector<std::vector<double>> x0;
  if (!a.x0_csv.empty()) {
    if (!a.x0.empty() || a.manifold)
      throw InvalidArgument(std::string(a.manifold ? "--manifold" : "--x0") +
                            " applies to --grid only, not to --x0-csv");
    x0 = read_named_states(a.x0_csv, names);
  } else {
    std::vector<double> base(names.size(), 0.0);
    if (!a.x0.empty()) base = parse_state(a.x0, "--x0", names);
    if (a.manifold && tools.grid->manifold_sets.empty())
      throw InvalidArgument("--manifold is not supported for kind " + kind.name);
    x0 = grid_states(a.grid, names, base, a.manifold ? &*tools.grid : nullptr);
  }
  const std::string what = a.x0_csv.empty() ? "--grid state " : "--x0-csv state ";
  for (std::size_t i = 0; i < x0.size(); ++i)
    tools.check_state(spec, loop, x0[i], what + std::to_string(i));
  return x0;
}

/// Any kind on the generic route (its registration's batch, registry/registry.h): the closed
/// loop of the flags from the starts of --x0-csv or --grid, on the batched integrator.
int run_generic(const BatchArgs& a, const io::ModelSpec& spec, const registry::Kind& kind,
                const std::string& controller, const Context& ctx) {
  const registry::BatchTools& tools = *kind.batch;
  const registry::LoopRequest loop = loop_request(a.loop, controller);
  if (kind.check_loop) kind.check_loop(spec, loop);
  const std::vector<std::vector<double>> x0 = starts(a, spec, kind, loop);
  const BatchOptions bo = batch_options(a);
  const int width = tools.width(spec, bo.width);
  require_outputs({{"--out", a.out}}, {{"--model", a.loop.model.file}, {"--x0-csv", a.x0_csv}});
  if (a.columns) {
    const std::optional<registry::BatchTable> table =
        tools.table ? std::optional(tools.table(spec)) : std::nullopt;
    return print_csv_columns(
        {{"table", batch_table_columns(kind.state_names(spec), table ? &*table : nullptr)}});
  }

  const auto t0 = std::chrono::steady_clock::now();
  const std::span<const std::vector<double>> all(x0);
  const auto rows = map_rows(x0.size(), [&](std::size_t b, std::size_t e) {
    return tools.run(spec, loop, all.subspan(b, e - b), bo);
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::optional<registry::BatchTable> table =
      tools.table ? std::optional(tools.table(spec)) : std::nullopt;
  return write_table(a, {ctx.command_line, io::to_json(spec), tools.provenance(spec, loop, bo)},
                     kind.state_names(spec), table ? &*table : nullptr, rows, width,
                     resolve_threads(bo.threads), seconds);
}

int run(const BatchArgs& a, const CLI::App& cmd, const Context& ctx) {
  if (a.out.empty() && !a.columns) throw CLI::RequiredError("--out");
  const io::ModelSpec spec = load_model_spec(a.loop.model);
  const Dispatch d = dispatch(spec, registry::Command::Batch, cmd, a.loop.controller);
  if (d.route != registry::Route::Generic || !d.kind->batch)
    throw InternalError(std::string("swc batch has no route ") + registry::to_string(d.route));
  return run_generic(a, spec, *d.kind, d.controller, ctx);
}

}  // namespace

std::vector<std::vector<double>> grid_states(const std::string& spec,
                                             const std::vector<std::string>& names,
                                             const std::vector<double>& base,
                                             const registry::BatchGrid* manifold) {
  struct Axis {
    std::size_t k;
    double a, b;
    long n;
  };
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
  std::vector<std::string> free;  // what --manifold leaves to the grid
  if (manifold)
    for (const auto& n : names)
      if (std::find(manifold->manifold_sets.begin(), manifold->manifold_sets.end(), n) ==
          manifold->manifold_sets.end())
        free.push_back(n);
  std::vector<Axis> axes;
  double total = 1.0;
  for (const auto item : split(spec, ',')) {
    const std::string it(item);
    const auto eq = item.find('=');
    const std::string name(eq == std::string_view::npos ? std::string_view{}
                                                        : trim(item.substr(0, eq)));
    const auto at = std::find(names.begin(), names.end(), name);
    if (eq == std::string_view::npos || at == names.end())
      throw InvalidArgument("--grid '" + it +
                            "' is invalid: expected NAME=A:B:N with NAME one of " + list);
    const auto k = static_cast<std::size_t>(at - names.begin());
    for (const auto& ax : axes)
      if (ax.k == k) throw InvalidArgument("--grid lists " + name + " twice");
    if (manifold && std::find(free.begin(), free.end(), name) == free.end())
      throw InvalidArgument("--grid lists " + name + " with --manifold, which sets " +
                            manifold->manifold_rule + ": list " + joined(free) + " only");
    const auto r = split(item.substr(eq + 1), ':');
    Axis ax{k, 0, 0, 0};
    double n = 0;
    if (r.size() != 3 || !parse_double(r[0], ax.a) || !parse_double(r[1], ax.b) ||
        !parse_double(r[2], n) || n < 1 || n != std::floor(n) || n > kMaxGridPoints)
      throw InvalidArgument("--grid '" + it + "' is invalid: expected " + name +
                            "=A:B:N with finite A, B and an integer 1 <= N <= 1e7");
    ax.n = static_cast<long>(n);
    total *= n;
    axes.push_back(ax);
  }
  require(total <= kMaxGridPoints, "grid size", total,
          "the product of the N of every axis <= 1e7 states");
  std::vector<std::vector<double>> states;
  states.reserve(static_cast<std::size_t>(total));
  std::vector<long> i(axes.size(), 0);
  for (;;) {
    std::vector<double> x = base;
    for (std::size_t d = 0; d < axes.size(); ++d) {
      const Axis& ax = axes[d];
      x[ax.k] = ax.n == 1 ? ax.a
                          : ax.a + (ax.b - ax.a) * static_cast<double>(i[d]) /
                                       static_cast<double>(ax.n - 1);
    }
    if (manifold) manifold->to_manifold(x);
    states.push_back(std::move(x));
    // Odometer: the last listed axis varies fastest.
    std::size_t d = axes.size();
    while (d > 0) {
      --d;
      if (++i[d] < axes[d].n) break;
      i[d] = 0;
      if (d == 0) return states;
    }
    if (axes.empty()) return states;
  }
}

void add_batch_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Integrate the compass biped (or the passive five-link robot) from many initial states at "
      "once (SIMD lanes, all cores) and write one row per trajectory: its termination and final "
      "state.");
  cmd->footer(
      "State: q1 stance-leg and q2 swing-leg angle [rad] from the upward vertical, positive "
      "forward; qd = dq/dt [rad/s].\n"
      "Five-link robot (kind five_link, docs/models.md): --x0-csv only, columns "
      "q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5; passive (--controller none or omitted).\n"
      "Table columns: index (the start's, in input order), termination, t_final [s], the final "
      "state in the kind's state names [rad, m; their rates per s], the counts (events, steps; "
      "heel_strikes but for the compass) and energies [J] (the compass: H0 and the controlled "
      "Hc of the final state; the other kinds: E0 at the start, E at the end). --columns prints "
      "the exact list for a model and options, e.g. swc batch --model data/models/skipper.json "
      "--x0-csv states.csv --columns.\n"
      "Example: swc batch --model data/models/fig5.json --controller swc-pd --qbar 0.2 --grid "
      "q1=-0.2:-0.1:11,qd1=0.8:1.6:41 --manifold --out final.csv\n"
      "Integrator: DOP853 (the batched integrator; every width, 1 = swc simulate's dop853 path, "
      "4 and 8, gives the same results bit for bit).\n"
      "Exit codes: 0 every run physical (reached_t_end, fell, zeno); 1 some run failed "
      "numerically (the table is still written, its rows carry the termination); 2 bad input "
      "(nothing written); 3 internal error.");
  // --help shows it; the default in effect is the kind's (dispatch.h): none for every kind.
  a->loop.controller = "none";
  add_loop_options(*cmd, a->loop);
  auto* csv = cmd->add_option("--x0-csv", a->x0_csv,
                              "Initial states: CSV with columns q1,q2,qd1,qd2 (by header name, "
                              "any order, other columns ignored; '#' lines skipped) [rad, rad/s]")
                  ->type_name("FILE");
  auto* grid = cmd->add_option("--grid", a->grid,
                               "Initial states on a grid, e.g. q1=-0.3:-0.1:5,qd1=0.5:2:31 (NAME "
                               "one of q1,q2,qd1,qd2; N values from A to B; the first listed "
                               "varies slowest)")
                   ->type_name("NAME=A:B:N,...");
  csv->excludes(grid);
  cmd->add_option("--x0", a->x0,
                  "Base state q1,q2,qd1,qd2 for the coordinates --grid does not list (default "
                  "0,0,0,0) [rad, rad, rad/s, rad/s]")
      ->type_name("Q1,Q2,QD1,QD2");
  cmd->add_flag("--manifold", a->manifold,
                "With --grid: put every state on y = ydot = 0 (q2 = -q1, qd2 = -qd1)");
  add_integration_options(*cmd, a->run, /*with_integrator=*/false);
  cmd->add_option("--threads", a->threads, "Worker threads; 0 = all cores")->capture_default_str();
  cmd->add_option("--width", a->width,
                  "SIMD lanes: 0 widest available, 1 scalar (= swc simulate), 4 AVX2, 8 AVX-512")
      ->check(CLI::IsMember({0, 1, 4, 8}))
      ->capture_default_str();
  auto* out = cmd->add_option("--out", a->out,
                              "Result CSV: one row per start, its termination and final state "
                              "(required but with --columns; the columns: see below)")
                  ->type_name("FILE");
  cmd->add_flag("--columns", a->columns,
                "Check the arguments as a run would, write nothing, and print the columns of "
                "the table this run would write (model kind, controller) on stdout")
      ->excludes(out);
  auto rc = std::make_shared<RunControl>();
  add_run_control_options(*cmd, *rc);
  cmd->callback([a, rc, cmd, &ctx, exit_code] {
    *exit_code = run_in_session(*cmd, *rc, a->out, [&] { return run(*a, *cmd, ctx); });
  });
}

}  // namespace swc::cli
