#include "ops_orbit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "swc/core/error.h"
#include "swc/io/csv_writer.h"
#include "swc/registry/registry.h"

namespace swc::cli {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::string joined_names(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::vector<int> resolve_hold(const std::string& hold, const std::vector<std::string>& names,
                              const std::string& expected_values) {
  const auto index = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end())
      throw InvalidArgument("--hold = " + hold + ": '" + n + "' is not a state name: expected " +
                            expected_values + " or names from " + joined_names(names));
    return static_cast<int>(it - names.begin());
  };
  if (hold == "none") return {};
  std::vector<int> idx;
  std::stringstream ss(hold);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const int i = index(item);
    if (std::find(idx.begin(), idx.end(), i) != idx.end())
      throw InvalidArgument("--hold = " + hold + ": '" + item + "' is listed twice");
    idx.push_back(i);
  }
  if (idx.empty() || idx.size() + 1 > names.size())
    throw InvalidArgument("--hold = " + hold + ": expected " + expected_values + " or 1.." +
                          std::to_string(names.size() - 1) + " names from " + joined_names(names));
  std::sort(idx.begin(), idx.end());
  return idx;
}

OpsOrbitSetup ops_orbit_setup(const registry::OrbitOps& ops, const OrbitSolveArgs& a,
                              std::vector<int> hold, std::string description, std::string kind,
                              bool require_x0) {
  OpsOrbitSetup s;
  s.description = std::move(description);
  s.kind = std::move(kind);
  s.hold = std::move(hold);
  validate_solver_options(a);
  if (a.method != "saltation" && a.method != "jet" && a.method != "fd" && a.method != "cvodes")
    throw InvalidArgument("--method = " + a.method + ": expected saltation, jet, fd or cvodes");
  if (!a.x0.empty())
    s.guess = parse_state(a.x0, "--x0", ops.state_names);
  else if (require_x0)
    throw InvalidArgument("--x0 is required for kind " + s.kind + ": expected the guess " +
                          joined_names(ops.state_names) + " just after the " + s.event);
  s.period = a.period;
  s.solve = solve_options(a, ops.dim(), s.hold);
  s.floquet = floquet_options(a, s.solve.map);
  return s;
}

std::map<std::string, std::string> orbit_variants(const registry::Kind& kind,
                                                  const std::string& legs) {
  std::map<std::string, std::string> v;
  if (!kind.orbits) return v;
  for (const registry::OrbitVariantOption& o : kind.orbits->variants) {
    if (o.name != "legs")
      throw InternalError("kind " + kind.name + " has an orbit variant --" + o.name +
                          " that the orbit commands do not offer");
    v[o.name] = legs;
  }
  return v;
}

std::vector<int> resolve_orbit_hold(const std::string& hold, const registry::Kind& kind,
                                    const io::ModelSpec& spec,
                                    const std::map<std::string, std::string>& variants,
                                    const std::vector<std::string>& names) {
  if (hold != "auto") return resolve_hold(hold, names, "auto, none");
  std::vector<int> held;
  for (const std::string& n : kind.orbits->auto_hold(spec, variants)) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end())
      throw InternalError("kind " + kind.name + " holds " + n + ", which is not a state name");
    held.push_back(static_cast<int>(it - names.begin()));
  }
  return held;
}

KindOrbit kind_orbit(const OrbitSolveArgs& a, const io::ModelSpec& spec, const registry::Kind& kind,
                     bool require_x0) {
  std::map<std::string, std::string> variants;
  KindOrbit k;
  k.ops = registry::make_orbit_ops(kind, spec, orbit_variants(kind, a.legs), &variants);
  std::vector<int> hold = resolve_orbit_hold(a.hold, kind, spec, variants, k.ops.state_names);
  k.orbit = ops_orbit_setup(k.ops, a, std::move(hold), kind.orbits->description(variants),
                            kind.name, require_x0);
  return k;
}

std::vector<std::string> ops_fixed_point_columns(const std::vector<std::string>& names) {
  const int N = static_cast<int>(names.size());
  std::vector<std::string> header = names;
  for (const char* c : {"T", "residual", "status"}) header.emplace_back(c);
  for (int i = 1; i < N; ++i) {
    header.push_back(fmt::format("lambda{}_re", i));
    header.push_back(fmt::format("lambda{}_im", i));
  }
  for (int i = 1; i < N; ++i) header.push_back(fmt::format("modulus{}", i));
  for (const char* c :
       {"classification", "certificate", "floquet_status", "iterations", "rank", "method"})
    header.emplace_back(c);
  return header;
}

int run_ops_fixed_point(const registry::OrbitOps& ops, const OpsOrbitSetup& s,
                        const std::string& method, const std::string& out,
                        const io::ModelSpec& spec, const Context& ctx) {
  const int N = ops.dim();
  const std::vector<std::string>& names = ops.state_names;
  const registry::PostResetOrbitX o = ops.solve_from_post(s.guess, s.solve);
  registry::FloquetX f;
  if (o.converged) f = ops.floquet(o.x_pre, s.period, s.floquet);
  std::vector<std::complex<double>> lam;
  if (f.ok)
    for (int i = 0; i < static_cast<int>(f.multipliers.size()); ++i)
      if (i != f.trivial_index) lam.push_back(f.multipliers[i]);
  lam.resize(static_cast<std::size_t>(N - 1), std::complex<double>(kNaN, kNaN));
  const char* cls = f.ok ? orbits::to_string(f.classification) : "none";
  const std::string f_status = f.status_text();
  std::vector<std::string> held;
  for (int i : s.hold) held.push_back(names[static_cast<std::size_t>(i)]);

  const std::vector<std::string> notes = {
      fmt::format("{}: fixed point of the return map on the {}, k = {}; state just after the "
                  "reset; Ceres LM on the components before it, held at the guess: {}",
                  s.description, s.event, s.period, held.empty() ? "none" : joined_names(held)),
      fmt::format("multipliers of the return map by {} (the section's trivial 0 left out), "
                  "decreasing modulus; certificate: |trivial 0| (orbits/floquet.h); rank of "
                  "d(P(x) - x)/dx over the free components",
                  method)};
  io::CsvWriter w(out, {ctx.command_line, io::to_json(spec), notes});
  w.header(ops_fixed_point_columns(names));
  std::vector<io::CsvCell> row;
  for (int i = 0; i < N; ++i) row.push_back(o.x_post[static_cast<std::size_t>(i)]);
  row.push_back(o.solve.period);
  row.push_back(o.solve.residual);
  row.push_back(o.status);
  for (const auto& l : lam) {
    row.push_back(l.real());
    row.push_back(l.imag());
  }
  for (const auto& l : lam) row.push_back(std::abs(l));
  row.push_back(cls);
  row.push_back(f.ok ? f.section_trivial : kNaN);
  row.push_back(f_status);
  row.push_back(o.solve.iterations);
  row.push_back(o.solve.jacobian_rank);
  row.push_back(method);
  w.row(row);
  w.commit();

  if (!o.converged)
    return report_not_converged(o.status, o.solve.residual, o.solve.iterations, o.solve.message,
                                out);
  std::string xs;
  for (int i = 0; i < N; ++i)
    xs += fmt::format("{}{:.10f}", i ? ", " : "", o.x_post[static_cast<std::size_t>(i)]);
  fmt::print(stderr,
             "swc fixed-point: converged, x* = ({}) just after the {}, T = {:.10f} s, "
             "|P(x) - x| = {:.2e}, rank {} of {}, {} iterations\n",
             xs, s.event, o.solve.period, o.solve.residual, o.solve.jacobian_rank,
             N - static_cast<int>(s.hold.size()), o.solve.iterations);
  if (!f.ok) return report_multipliers_failed(f_status, f.message, out);
  std::string ls;
  for (const auto& l : lam) ls += fmt::format(" {:.9f}{:+.9f}i", l.real(), l.imag());
  fmt::print(stderr, "swc fixed-point: multipliers ({}):{}; {}, certificate {:.2e}; wrote {}\n",
             method, ls, cls, f.section_trivial, out);
  return kExitOk;
}

}  // namespace swc::cli
