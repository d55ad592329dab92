#include "system_floquet.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace swc::cli {

double max_multiplier_difference(const std::vector<std::complex<double>>& a,
                                 const std::vector<std::complex<double>>& b) {
  if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<bool> used(b.size(), false);
  double worst = 0.0;
  for (const auto& x : a) {
    int best = -1;
    for (std::size_t j = 0; j < b.size(); ++j)
      if (!used[j] && (best < 0 || std::abs(b[j] - x) < std::abs(b[best] - x)))
        best = static_cast<int>(j);
    used[best] = true;
    worst = std::max(worst, std::abs(b[best] - x));
  }
  return worst;
}

int report_floquet(const SystemFloquetRun& r, const FoundOrbitX& o, const FloquetRoute& route,
                   const std::string& out, const io::ModelSpec& spec, const Context& ctx) {
  const int N = static_cast<int>(o.x_post.size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const bool orbit_ok = o.ok;
  const std::string& orbit_status = o.status;
  const std::string& orbit_message = o.message;
  const std::vector<double>& x_post = o.x_post;
  std::vector<registry::FloquetX> res;
  if (orbit_ok)
    for (const auto& m : r.methods) {
      orbits::FloquetOptions fo = r.floquet;
      fo.method = r.method_of(m);
      res.push_back(route(fo));
    }

  if (!out.empty()) {
    std::string names, xs;
    for (int i = 0; i < N; ++i) {
      names += fmt::format("{}{}", i ? ", " : "", r.names[i]);
      xs += fmt::format("{}{}", i ? ", " : "", x_post[i]);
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
    std::vector<std::string> header = {"index",       "re",          "im",     "modulus",
                                       "exponent_re", "exponent_im", "method", "classification",
                                       "certificate", "period",      "status"};
    for (const auto& n : r.names) {
      header.push_back("v_" + n + "_re");
      header.push_back("v_" + n + "_im");
    }
    w.header(header);
    const auto failed_row = [&](const std::string& method, double period,
                                const std::string& status) {
      std::vector<io::CsvCell> row = {0,      kNaN,   kNaN, kNaN,   kNaN,  kNaN,
                                      method, "none", kNaN, period, status};
      for (int i = 0; i < 2 * N; ++i) row.push_back(kNaN);
      w.row(row);
    };
    if (!orbit_ok) failed_row(r.methods.front(), kNaN, orbit_status);
    for (std::size_t k = 0; k < res.size(); ++k) {
      const auto& f = res[k];
      const std::string f_status = f.status_text();  // a CsvCell does not copy its text
      if (!f.ok) {
        failed_row(r.methods[k], f.period, f_status);
        continue;
      }
      int idx = 0;
      for (int i : nontrivial_multipliers(f)) {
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

  if (!orbit_ok) {
    fmt::print(stderr, "swc floquet: no orbit ({}): {}\n", orbit_status, orbit_message);
    return kExitNumerical;
  }
  std::string xs;
  for (int i = 0; i < N; ++i) xs += fmt::format("{}{:.12g}", i ? ", " : "", x_post[i]);
  fmt::print(
      "orbit: x* = ({}) just after the {}, k = {}, T = {:.12g} s, closure |P(x) - x| = "
      "{:.2e}\n",
      xs, r.event, r.period, res.empty() ? kNaN : res[0].period,
      res.empty() ? kNaN : res[0].closure);
  int code = kExitOk;
  std::vector<std::complex<double>> ref;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const auto& f = res[k];
    if (!f.ok) {
      fmt::print("{:>10}: failed ({}): {}\n", r.methods[k], f.status_text(), f.message);
      code = kExitNumerical;
      continue;
    }
    std::vector<std::complex<double>> lam;
    double max_abs = 0.0;
    for (int i : nontrivial_multipliers(f)) {
      lam.push_back(f.multipliers[i]);
      max_abs = std::max(max_abs, std::abs(f.multipliers[i]));
    }
    fmt::print("{:>10}: {}, max |lambda| = {:.12f}, certificate {:.2e} (trivial |lambda_0|)",
               r.methods[k], orbits::to_string(f.classification), max_abs, f.section_trivial);
    if (ref.empty())
      ref = lam;
    else if (r.compare)
      fmt::print(", max |lambda - lambda_{}| = {:.2e}", r.methods[0],
                 max_multiplier_difference(lam, ref));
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
  return report_floquet(
      r, o, [&](const orbits::FloquetOptions& fo) { return ops.floquet(o.x_pre, r.period, fo); },
      out, spec, ctx);
}

}  // namespace swc::cli
