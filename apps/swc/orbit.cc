#include "orbit.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/dop853_flow.h"
#include "swc/integrate/flow_map.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::cli {
namespace {

struct OrbitArgs {
  ModelArgs model;
  double q1 = 0.5;
  std::optional<double> family;
  double dt = 0.002;
  std::string out;
};

/// A guess for p1* at (q1, p2) from the nearest point of a coarse Fix(R) scan; when p2 is not
/// given, the middle of the family's p2* range at q1 (from the same scan).
struct Start {
  double p2 = 0.0, p1 = 0.0;
  bool found = false;
};

Start starting_point(const CompassParams& P, double q1, std::optional<double> p2,
                     const orbits::FixedPointOptions& so) {
  orbits::SurfaceOptions o;
  o.scan_n1 = 81;
  o.scan_n2 = 161;
  std::vector<std::array<double, 2>> starts;
  for (int i = 0; i < o.scan_n1; ++i)
    for (int j = 0; j < o.scan_n2; ++j) {
      const double qd1 = o.scan_qd1_min + (o.scan_qd1_max - o.scan_qd1_min) * i / (o.scan_n1 - 1);
      const double qd2 = o.scan_qd2_min + (o.scan_qd2_max - o.scan_qd2_min) * j / (o.scan_n2 - 1);
      if (!(qd1 + qd2 < 0.0)) continue;
      const State4<double> z = compass::to_canonical(P, State4<double>{0.0, 0.0, qd1, qd2});
      starts.push_back({z[2], z[3]});
    }
  const auto pts = orbits::fixr_points(P, starts, so.map, so.residual_tol, 0);
  Start s;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : pts)
    if (p.converged && std::abs(p.z[0] - q1) < 0.03) {
      lo = std::min(lo, p.z[3]);
      hi = std::max(hi, p.z[3]);
    }
  if (!p2 && !(hi >= lo)) return s;
  s.p2 = p2 ? *p2 : 0.5 * (lo + hi);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : pts) {
    if (!p.converged) continue;
    const double d = std::pow((p.z[0] - q1) / 0.05, 2) + std::pow((p.z[3] - s.p2) / 0.05, 2);
    if (d < best) {
      best = d;
      s.p1 = p.z[2] + (q1 - p.z[0]) * 3.3;  // dp1*/dq1* ~ 3.3 on the Fig. 3 surface
      s.found = true;
    }
  }
  return s;
}

int run(const OrbitArgs& a, const Context& ctx) {
  const CompassParams P = load_model(a.model);
  require(std::isfinite(a.q1) && a.q1 > 0.0 && a.q1 < std::numbers::pi / 2, "q1", a.q1,
          "0 < q1 < pi/2 [rad]");
  if (a.family) require_finite("family", *a.family);
  // Periods of the passive compass are of order 1 s: 1e-6 s allows 1e7 rows for T up to 10 s.
  require(std::isfinite(a.dt) && a.dt >= 1e-6, "dt", a.dt,
          "dt >= 1e-6 [s] (at most 1e7 samples for a period up to 10 s)");
  if (P.slope != 0.0)
    throw InvalidArgument("slope = " + format_double(P.slope) + ": expected 0 (level ground)");
  require_outputs({{"--out", a.out}}, {{"--model", a.model.file}});

  const orbits::FixedPointOptions so = orbits::SurfaceOptions::default_shooting();
  const Start st = starting_point(P, a.q1, a.family, so);
  orbits::FixedPointSummary<4> s;  // canonical: s.x = z*
  std::string status;              // the shooting's status cell, or why there was no shooting
  if (st.found) {
    s = orbits::symmetric_fixed_point(P, a.q1, st.p2, st.p1, so);
    status = orbits::shooting_status_text(s.status, s.map_status);
  } else {
    status = "no_fixR_samples_near_q1";
    s.message = "the Fix(R) scan found no symmetric orbit near this q1*";
  }
  std::vector<std::string> notes = {
      fmt::format("symmetric orbit: q1* = {:.17g}, family p2* = {:.17g}, status {}, residual "
                  "{:.3e}, period {:.17g} s, {} iterations",
                  a.q1, st.p2, status, s.residual, s.period, s.iterations),
      "from R(z*) at t = 0 to z* at t = T"};
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(P), notes});
  w.header({"t", "q1", "q2", "p1", "p2", "qd1", "qd2", "H0"});
  if (!s.converged()) {
    w.commit();
    fmt::print(stderr, "swc orbit: not converged at q1* = {:g}: {} ({}); wrote {}\n", a.q1, status,
               s.message, a.out);
    return kExitNumerical;
  }
  const auto row = [&](double t, const State4<double>& x) {
    const State4<double> z = compass::to_canonical(P, x);
    w.row({t, x[0], x[1], z[2], z[3], x[2], x[3], compass::energy(P, x)});
  };
  CompassSystemConfig cfg;
  cfg.model = P;
  cfg.controller = ControllerKind::None;
  const CompassSystem sys(cfg);
  IntegratorOptions io;
  io.rtol = so.map.rtol;
  io.atol = so.map.atol;
  State4<double> x = compass::mirror_reset(P, compass::to_velocity(P, s.x));
  double t = 0.0;
  row(t, x);
  require(s.period / a.dt <= kMaxSamples, "dt", a.dt,
          "dt >= T / 1e7 = " + format_double(s.period / kMaxSamples) +
              " [s] for the period T = " + format_double(s.period) + " s (at most 1e7 samples)");
  const long n = static_cast<long>(std::floor(s.period / a.dt));
  for (long k = 1; k <= n; ++k) {
    const double tk = static_cast<double>(k) * a.dt;
    if (tk >= s.period) break;
    x = flow_map_dop853(sys, t, x, tk, io);
    t = tk;
    row(t, x);
  }
  row(s.period, compass::to_velocity(P, s.x));
  w.commit();
  fmt::print(stderr,
             "swc orbit: q1* = {:g}, p* = ({:.6f}, {:.6f}), T = {:.6f} s, H0 = {:.6f} J, residual "
             "{:.2e}; wrote {} ({} rows)\n",
             a.q1, s.x[2], s.x[3], s.period, compass::energy(P, compass::to_velocity(P, s.x)),
             s.residual, a.out, w.rows());
  return kExitOk;
}

}  // namespace

void add_orbit_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<OrbitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "orbit",
      "Compute one symmetric orbit of the passive compass (paper Fig. 3(b)) and write its time "
      "series over one period.");
  cmd->footer(
      "Example (paper Fig. 3(b)): swc orbit --model data/models/fig3.json --q1 0.5 --out "
      "orbit.csv\n"
      "Columns: t [s],q1,q2 [rad],p1,p2 [kg m^2/s],qd1,qd2 [rad/s],H0 [J].\n"
      "Exit codes: 0 converged; 1 not converged (status in the file's comments); 2 bad input; 3 "
      "internal error.");
  add_model_options(*cmd, a->model);
  cmd->add_option("--q1", a->q1, "q1* of the fixed point [rad], 0 < q1 < pi/2")
      ->capture_default_str();
  cmd->add_option("--family", a->family,
                  "Family parameter p2* [kg m^2/s] (default: the middle of the family at q1*)");
  cmd->add_option("--dt", a->dt, "Sample interval [s]")->capture_default_str();
  cmd->add_option("--out", a->out, "Output CSV")->required()->type_name("FILE");
  cmd->callback([a, &ctx, exit_code] { *exit_code = run(*a, ctx); });
}

}  // namespace swc::cli
