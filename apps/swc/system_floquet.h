// apps/swc/system_floquet.h — `swc floquet` on any differentiable hybrid system (the rimless
// wheel, the five-link robot, the speed-controlled five-link robot), in the post-reset
// convention of system_orbit.h: the orbit from a fixed-point CSV row (--from: flowed from its
// post-reset state to the guard) or solved from a guess (--x0), then the return map's Floquet
// multipliers by each route asked for, written as one CSV row per non-trivial multiplier and
// route and printed with the routes' agreement.
//
// CSV columns: index,re,im,modulus,exponent_re,exponent_im,method,classification,certificate,
// period,status, then v_<name>_re, v_<name>_im for each state name (the unit right eigenvector in
// the state before the reset). A route that failed, or an orbit that was not found, is one row
// with index 0, nan numbers and its status: never dropped. Exit 0, or 1 when the orbit or a
// route failed.
//
//   SystemFloquetRun r;  r.description = "rimless wheel";  r.event = "impact";  ...
//   return run_system_floquet(sys, r, out, spec, ctx);
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "common.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/orbits/floquet.h"
#include "system_orbit.h"

namespace swc::cli {

/// The indices of f's multipliers other than the trivial one (the flow direction); F is any
/// Floquet result with multipliers, exponents and trivial_index (FloquetResult,
/// HybridFloquetResult<N>).
template <class F>
std::vector<int> nontrivial_multipliers(const F& f) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(f.multipliers.size()); ++i)
    if (i != f.trivial_index) idx.push_back(i);
  return idx;
}

/// One line per non-trivial multiplier: lambda, |lambda| and the exponent.
template <class F>
void print_nontrivial_multipliers(const F& f) {
  int idx = 0;
  for (int i : nontrivial_multipliers(f)) {
    const auto& l = f.multipliers[i];
    const auto& e = f.exponents[i];
    fmt::print(
        "            lambda{} = {:+.12f} {:+.12f}i  |lambda| = {:.12f}  exponent = "
        "{:+.6e} {:+.6e}i [1/s]\n",
        ++idx, l.real(), l.imag(), std::abs(l), e.real(), e.imag());
  }
}

/// Largest |a_i - b_(matched)|, nearest-neighbour matching (greedy); nan for different sizes.
double max_multiplier_difference(const std::vector<std::complex<double>>& a,
                                 const std::vector<std::complex<double>>& b);

/// Everything a generic floquet run needs besides the system.
struct SystemFloquetRun {
  std::string description;         ///< e.g. "rimless wheel", "five-link robot, legs springy"
  std::string event;               ///< the return guard's event, e.g. "impact", "heel strike"
  std::vector<std::string> names;  ///< the state's names (the CSV's v_* columns)
  std::vector<double> guess;       ///< the post-reset state: the --from row's or --x0
  std::string from;                ///< --from path; empty: solve from the guess
  int guard = 0;                   ///< the return guard
  int period = 1;
  orbits::FixedPointOptions solve;
  orbits::FloquetOptions floquet;
  std::vector<std::string> methods;  ///< the routes, the first the reference of the comparison
  orbits::FloquetMethod (*method_of)(const std::string&) = nullptr;
  bool compare = false;  ///< print each route's difference from the first
};

/// The orbit a floquet run works on: its state just before (x_pre) and after (x_post) the reset
/// of the return guard; on failure ok = false with the CSV status and a message.
template <int N>
struct FoundOrbit {
  bool ok = true;
  std::string status = "ok", message;
  std::array<double, N> x_pre{}, x_post{};
};

/// r's orbit: flowed from its post-reset state (--from) or solved from the guess (--x0).
template <DifferentiableSystem Sys>
FoundOrbit<Sys::kDim> find_floquet_orbit(const Sys& sys, const SystemFloquetRun& r) {
  constexpr int N = Sys::kDim;
  FoundOrbit<N> o;
  std::copy(r.guess.begin(), r.guess.end(), o.x_post.begin());
  o.x_pre.fill(std::numeric_limits<double>::quiet_NaN());
  if (!r.from.empty()) {
    const PreState<N> p = pre_of_post(sys, o.x_post, r.guard, r.solve.map);
    o.ok = p.ok;
    if (p.ok)
      o.x_pre = p.x;
    else {
      o.status = p.status;
      o.message = p.message;
    }
  } else {
    const PostResetOrbit<N> s = solve_from_post(sys, o.x_post, r.guard, r.solve);
    o.x_post = s.x_post;
    o.ok = s.converged;
    if (s.converged)
      o.x_pre = s.x_pre;
    else {
      o.status = s.status;
      o.message = fmt::format("|P(x) - x| = {:.3e} after {} iterations {}", s.solve.residual,
                              s.solve.iterations, s.solve.message);
    }
  }
  return o;
}

/// The routes of r on the orbit o (route(FloquetOptions) computes one: the system's
/// return_map_floquet on o.x_pre), written to `out` and printed; the exit code.
template <int N, class Route>
int report_floquet(const SystemFloquetRun& r, const FoundOrbit<N>& o, Route&& route,
                   const std::string& out, const io::ModelSpec& spec, const Context& ctx) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const bool orbit_ok = o.ok;
  const std::string& orbit_status = o.status;
  const std::string& orbit_message = o.message;
  const std::array<double, N>& x_post = o.x_post;
  std::vector<orbits::HybridFloquetResult<N>> res;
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

/// find_floquet_orbit, then report_floquet with the system's return_map_floquet.
template <DifferentiableSystem Sys>
int run_system_floquet(const Sys& sys, const SystemFloquetRun& r, const std::string& out,
                       const io::ModelSpec& spec, const Context& ctx) {
  const FoundOrbit<Sys::kDim> o = find_floquet_orbit(sys, r);
  return report_floquet<Sys::kDim>(
      r, o,
      [&](const orbits::FloquetOptions& fo) {
        return orbits::return_map_floquet(sys, o.x_pre, r.guard, r.period, fo);
      },
      out, spec, ctx);
}

}  // namespace swc::cli
