#include "five_link_orbit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/csv_writer.h"
#include "system_orbit.h"

namespace swc::cli {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}
}  // namespace

std::vector<std::string> five_link_state_names(bool locked) {
  if (locked) return {"q1", "q2", "q5", "qd1", "qd2", "qd5"};
  return {"q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3", "qd4", "qd5"};
}

std::vector<int> resolve_five_link_hold(const std::string& hold, const FiveLinkParams& P,
                                        bool locked) {
  const auto names = five_link_state_names(locked);
  const auto index = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end())
      throw InvalidArgument("--hold = " + hold + ": '" + n +
                            "' is not a state name: expected auto, none or names from " +
                            joined(names));
    return static_cast<int>(it - names.begin());
  };
  if (hold == "none") return {};
  if (hold == "auto") {
    if (P.m_t * P.c != 0.0) return {};
    return {index("q5"), index("qd5")};
  }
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
    throw InvalidArgument("--hold = " + hold + ": expected auto, none or 1.." +
                          std::to_string(names.size() - 1) + " names from " + joined(names));
  std::sort(idx.begin(), idx.end());
  return idx;
}

orbits::FloquetMethod five_link_floquet_method(const std::string& name) {
  if (name == "cvodes") return orbits::FloquetMethod::Cvodes;
  return floquet_method(name);
}

FiveLinkOrbitSetup five_link_orbit_setup(const OrbitSolveArgs& a, const io::ModelSpec& spec,
                                         const CLI::App& cmd, bool require_x0) {
  FiveLinkOrbitSetup s;
  s.P = spec.five_link(a.model.command);
  refuse_flags(cmd, {"--reset"}, spec.kind(),
               "the five-link robot has its own reset (the heel-strike impact)");
  refuse_flags(cmd, {"--controller", "--kp", "--kd", "--qbar"}, spec.kind(),
               "the five-link orbits here are the passive robot's");
  if (a.legs != "springy" && a.legs != "locked")
    throw InvalidArgument("--legs = " + a.legs + ": expected springy or locked");
  s.locked = a.legs == "locked";
  s.names = five_link_state_names(s.locked);
  s.hold = resolve_five_link_hold(a.hold, s.P, s.locked);
  validate_solver_options(a);
  if (a.method != "saltation" && a.method != "jet" && a.method != "fd" && a.method != "cvodes")
    throw InvalidArgument("--method = " + a.method + ": expected saltation, jet, fd or cvodes");
  if (!a.x0.empty())
    s.guess = parse_state(a.x0, "--x0", s.names);
  else if (require_x0)
    throw InvalidArgument("--x0 is required for kind five_link: expected the guess " +
                          joined(s.names) + " just after the heel strike");
  s.period = a.period;
  s.solve.k = a.period;
  s.solve.fixed = s.hold;
  s.solve.max_iterations = a.max_iterations;
  s.solve.residual_tol = a.tol;
  s.solve.map.rtol = a.rtol;
  s.solve.map.atol = a.rtol;
  s.solve.validate(static_cast<int>(s.names.size()));
  s.floquet.method = five_link_floquet_method(a.method);
  s.floquet.stride = s.solve.map;
  s.floquet.closure_tol = std::max(1e-7, 10.0 * a.tol);
  s.floquet.validate();
  return s;
}

int run_five_link_fixed_point(const OrbitSolveArgs& a, const std::string& out,
                              const io::ModelSpec& spec, const CLI::App& cmd, const Context& ctx) {
  const FiveLinkOrbitSetup s = five_link_orbit_setup(a, spec, cmd, true);
  require_outputs({{"--out", out}}, {{"--model", a.model.file}});
  return with_five_link_system(s.P, s.locked, [&](const auto& sys) -> int {
    using Sys = std::decay_t<decltype(sys)>;
    constexpr int N = Sys::kDim;
    std::array<double, N> guess;
    std::copy(s.guess.begin(), s.guess.end(), guess.begin());
    const PostResetOrbit<N> o = solve_from_post(sys, guess, 0, s.solve);
    orbits::HybridFloquetResult<N> f;
    if (o.converged) f = orbits::return_map_floquet(sys, o.x_pre, 0, s.period, s.floquet);
    std::vector<std::complex<double>> lam;
    if (f.ok)
      for (int i = 0; i < static_cast<int>(f.multipliers.size()); ++i)
        if (i != f.trivial_index) lam.push_back(f.multipliers[i]);
    lam.resize(N - 1, std::complex<double>(kNaN, kNaN));
    const char* cls = f.ok ? orbits::to_string(f.classification) : "none";
    const std::string f_status = f.status_text();
    std::vector<std::string> held;
    for (int i : s.hold) held.push_back(s.names[static_cast<std::size_t>(i)]);

    const std::vector<std::string> notes = {
        fmt::format("five-link robot, legs {}: fixed point of the return map on the heel strike, "
                    "k = {}; state just after the reset; Ceres LM on the components before it, "
                    "held at the guess: {}",
                    a.legs, s.period, held.empty() ? "none" : joined(held)),
        fmt::format("multipliers of the return map by {} (the section's trivial 0 left out), "
                    "decreasing modulus; certificate: |trivial 0| (orbits/floquet.h); rank of "
                    "d(P(x) - x)/dx over the free components",
                    a.method)};
    io::CsvWriter w(out, {ctx.command_line, io::to_json(spec), notes});
    std::vector<std::string> header = s.names;
    for (const char* c : {"T", "residual", "status"}) header.emplace_back(c);
    for (int i = 1; i < N; ++i) {
      header.push_back(fmt::format("lambda{}_re", i));
      header.push_back(fmt::format("lambda{}_im", i));
    }
    for (int i = 1; i < N; ++i) header.push_back(fmt::format("modulus{}", i));
    for (const char* c :
         {"classification", "certificate", "floquet_status", "iterations", "rank", "method"})
      header.emplace_back(c);
    w.header(header);
    std::vector<io::CsvCell> row;
    for (int i = 0; i < N; ++i) row.push_back(o.x_post[i]);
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
    row.push_back(a.method);
    w.row(row);
    w.commit();

    std::string xs;
    for (int i = 0; i < N; ++i) xs += fmt::format("{}{:.10f}", i ? ", " : "", o.x_post[i]);
    if (!o.converged) return report_not_converged(o, out);
    fmt::print(stderr,
               "swc fixed-point: converged, x* = ({}) just after the heel strike, T = {:.10f} s, "
               "|P(x) - x| = {:.2e}, rank {} of {}, {} iterations\n",
               xs, o.solve.period, o.solve.residual, o.solve.jacobian_rank,
               N - static_cast<int>(s.hold.size()), o.solve.iterations);
    if (!f.ok) {
      fmt::print(stderr, "swc fixed-point: multipliers failed ({}): {}; wrote {}\n", f_status,
                 f.message, out);
      return kExitNumerical;
    }
    std::string ls;
    for (const auto& l : lam) ls += fmt::format(" {:.9f}{:+.9f}i", l.real(), l.imag());
    fmt::print(stderr, "swc fixed-point: multipliers ({}):{}; {}, certificate {:.2e}; wrote {}\n",
               a.method, ls, cls, f.section_trivial, out);
    return kExitOk;
  });
}

}  // namespace swc::cli
