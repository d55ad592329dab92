#include "system_floquet.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace swc::cli {

std::vector<orbits::FloquetMethod> SystemFloquetRun::route_methods() const {
  std::vector<orbits::FloquetMethod> m;
  for (const auto& name : methods) m.push_back(method_of(name));
  return m;
}

std::vector<std::string> floquet_csv_columns(const std::vector<std::string>& names) {
  std::vector<std::string> header = {"index",       "re",          "im",     "modulus",
                                     "exponent_re", "exponent_im", "method", "classification",
                                     "certificate", "period",      "status"};
  for (const auto& n : names) {
    header.push_back("v_" + n + "_re");
    header.push_back("v_" + n + "_im");
  }
  return header;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The --out CSV: one row per section multiplier and route, one failed row per failed route (or
/// for the orbit that was not found).
void write_floquet_csv(const SystemFloquetRun& r, const FoundOrbitX& o, const FloquetRoutes& routes,
                       const std::string& out, const io::ModelSpec& spec, const Context& ctx) {
  const int N = static_cast<int>(o.x_post.size());
  std::string names, xs;
  for (int i = 0; i < N; ++i) {
    names += fmt::format("{}{}", i ? ", " : "", r.names[i]);
    xs += fmt::format("{}{}", i ? ", " : "", o.x_post[i]);
  }
  const std::vector<std::string> notes = {
      fmt::format("{}: Floquet multipliers of the return map on the {}, k = {}, orbit through "
                  "({}) = ({}) just after the {}{}",
                  r.description, r.event, r.period, names, xs, r.event,
                  r.from.empty() ? " (solved)" : " (from " + r.from + ")"),
      "the section's trivial 0 left out; exponent log(lambda)/T; v_*: the unit right "
      "eigenvector in the state before the " +
          r.event};
  io::CsvWriter w(out, {ctx.command_line, io::to_json(spec), notes});
  w.header(floquet_csv_columns(r.names));
  const auto failed_row = [&](const std::string& method, double period, const std::string& status) {
    std::vector<io::CsvCell> row = {0,      kNaN,   kNaN, kNaN,   kNaN,  kNaN,
                                    method, "none", kNaN, period, status};
    for (int i = 0; i < 2 * N; ++i) row.push_back(kNaN);
    w.row(row);
  };
  if (!o.ok) failed_row(r.methods.front(), kNaN, o.status);
  for (std::size_t k = 0; k < routes.routes.size(); ++k) {
    const auto& f = routes.routes[k].result;
    const std::string f_status = f.status_text();  // a CsvCell does not copy its text
    if (!f.ok) {
      failed_row(r.methods[k], f.period, f_status);
      continue;
    }
    int idx = 0;
    for (int i : orbits::section_multiplier_indices(f)) {
      const auto& l = f.multipliers[i];
      const auto& e = f.exponents[i];
      const auto v = f.eigenvectors.col(i);
      std::vector<io::CsvCell> row = {++idx,
                                      l.real(),
                                      l.imag(),
                                      std::abs(l),
                                      e.real(),
                                      e.imag(),
                                      r.methods[k],
                                      orbits::to_string(f.classification),
                                      f.section_trivial,
                                      f.period,
                                      f_status};
      for (int c = 0; c < N; ++c) {
        row.push_back(v[c].real());
        row.push_back(v[c].imag());
      }
      w.row(row);
    }
  }
  w.commit();
}

}  // namespace

int report_floquet(const SystemFloquetRun& r, const FoundOrbitX& o, const FloquetRoutes& routes,
                   const std::string& out, const io::ModelSpec& spec, const Context& ctx) {
  if (!out.empty()) write_floquet_csv(r, o, routes, out, spec, ctx);
  if (!o.ok) {
    fmt::print(stderr, "swc floquet: no orbit ({}): {}\n", o.status, o.message);
    return kExitNumerical;
  }
  const int N = static_cast<int>(o.x_post.size());
  const auto& res = routes.routes;
  std::string xs;
  for (int i = 0; i < N; ++i) xs += fmt::format("{}{:.12g}", i ? ", " : "", o.x_post[i]);
  fmt::print(
      "orbit: x* = ({}) just after the {}, k = {}, T = {:.12g} s, closure |P(x) - x| = "
      "{:.2e}\n",
      xs, r.event, r.period, res.empty() ? kNaN : res[0].result.period,
      res.empty() ? kNaN : res[0].result.closure);
  int code = kExitOk;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const auto& f = res[k].result;
    if (!f.ok) {
      fmt::print("{:>10}: failed ({}): {}\n", r.methods[k], f.status_text(), f.message);
      code = kExitNumerical;
      continue;
    }
    fmt::print("{:>10}: {}, max |lambda| = {:.12f}, certificate {:.2e} (trivial |lambda_0|)",
               r.methods[k], orbits::to_string(f.classification), res[k].max_modulus,
               f.section_trivial);
    if (k > 0 && r.compare)
      fmt::print(", max |lambda - lambda_{}| = {:.2e}", r.methods[0], res[k].difference);
    fmt::print("\n");
    print_nontrivial_multipliers(f);
  }
  return code;
}

FoundOrbitX find_floquet_orbit(const registry::OrbitOps& ops, const SystemFloquetRun& r) {
  FoundOrbitX o;
  o.x_post = r.guess;
  o.x_pre.assign(r.guess.size(), std::numeric_limits<double>::quiet_NaN());
  if (!r.from.empty()) {
    const registry::PreStateX p = ops.pre_of_post(o.x_post, r.solve.map);
    o.ok = p.ok;
    if (p.ok) {
      o.x_pre = p.x;
    } else {
      o.status = p.status;
      o.message = p.message;
    }
    return o;
  }
  const registry::PostResetOrbitX s = ops.solve_from_post(o.x_post, r.solve);
  o.x_post = s.x_post;
  o.ok = s.converged;
  if (s.converged) {
    o.x_pre = s.x_pre;
  } else {
    o.status = s.status;
    o.message = fmt::format("|P(x) - x| = {:.3e} after {} iterations {}", s.solve.residual,
                            s.solve.iterations, s.solve.message);
  }
  return o;
}

int run_ops_floquet(const registry::OrbitOps& ops, const SystemFloquetRun& r,
                    const std::string& out, const io::ModelSpec& spec, const Context& ctx) {
  const FoundOrbitX o = find_floquet_orbit(ops, r);
  FloquetRoutes routes;
  if (o.ok)
    routes = orbits::compare_floquet_routes(ops, o.x_pre, r.period, r.floquet, r.route_methods());
  return report_floquet(r, o, routes, out, spec, ctx);
}

}  // namespace swc::cli
