#include "fix_surface.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "run_control.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/csv_writer.h"
#include "swc/io/model_file.h"
#include "swc/orbits/symmetric_surface.h"

namespace swc::cli {
namespace {

struct FixSurfaceArgs {
  ModelArgs model;
  orbits::SurfaceOptions opt;
  std::string floquet_method = "jet";
  std::string out;
};

void write_point(io::CsvWriter& w, const CompassParams& P, const orbits::SurfacePoint& s) {
  const State4<double> x = std::isfinite(s.z[0]) && std::isfinite(s.z[2])
                               ? compass::to_velocity(P, s.z)
                               : State4<double>{s.z[0], s.z[1], NAN, NAN};
  const bool fl = s.floquet_status == orbits::FloquetStatus::Ok;
  const std::string status = s.status_text();  // a CsvCell does not copy its text
  const std::string fs = orbits::status_text(s.floquet_status, s.floquet_cause);
  w.row({s.z[0],
         s.z[1],
         s.z[2],
         s.z[3],
         x[2],
         x[3],
         s.period,
         s.H0,
         s.family,
         s.residual,
         s.method,
         status,
         s.lambda[0].real(),
         s.lambda[0].imag(),
         s.lambda[1].real(),
         s.lambda[1].imag(),
         s.lambda[2].real(),
         s.lambda[2].imag(),
         fl ? orbits::to_string(s.classification) : "none",
         fl ? s.certificate : NAN,
         fs});
}

int run(const FixSurfaceArgs& args, const Context& ctx) {
  FixSurfaceArgs a = args;
  if (a.floquet_method == "jet")
    a.opt.floquet.method = orbits::FloquetMethod::Jet;
  else if (a.floquet_method == "saltation")
    a.opt.floquet.method = orbits::FloquetMethod::Saltation;
  else if (a.floquet_method == "fd")
    a.opt.floquet.method = orbits::FloquetMethod::CentralDifference;
  else
    throw InvalidArgument("--method = " + a.floquet_method + ": expected jet, saltation or fd");
  const CompassParams P = load_model(a.model);
  a.opt.validate();
  require_outputs({{"--out", a.out}}, {{"--model", a.model.file}});
  const orbits::SurfaceResult r = orbits::symmetric_surface(P, a.opt);

  const std::size_t n = r.grid.size();
  const double frac = n > 0 ? 100.0 * r.grid_converged / static_cast<double>(n) : 0.0;
  const double secs = r.seconds_scan + r.seconds_grid;
  std::vector<std::string> notes = {
      "Fix(F∘R) of the passive compass, mirror R (eq. 9); family parameter p2* (column family)",
      fmt::format("grid: {} x {} points (q1* x p2*), {} converged ({:.1f} %), q1* in [{:.6g}, "
                  "{:.6g}], max residual {:.3e}; {} of them with a rank-1 Jacobian "
                  "d(F(R(z)) - z)/dp1",
                  a.opt.n_q1, a.opt.n_family, r.grid_converged, frac, r.grid_q1_min, r.grid_q1_max,
                  r.max_residual, r.grid_rank_one),
      fmt::format("Fix(R) scan: {} starts, {} in Fix(F∘R), q1* in [{:.6g}, {:.6g}]", r.scan_points,
                  r.scan_valid, r.scan_q1_min, r.scan_q1_max),
      fmt::format("cross-checks: {} Fix(R) points re-solved by shooting, {} converged, max "
                  "|z_shoot - z_fixR| = {:.3e}",
                  r.fixr.size(), r.cross_converged, r.max_route_difference),
      fmt::format("rows: {} grid rows, then {} pairs (fixR, shooting)", n, r.fixr.size()),
      a.opt.multipliers
          ? fmt::format("multipliers of F∘R on the section (trivial 0 left out, decreasing "
                        "modulus, route {}) at the converged grid points: {} analysed, {} "
                        "elliptic, {} parabolic, {} hyperbolic, {} other; {} with |lambda| < 1 - "
                        "{:g}; max ||lambda| - 1| = {:.3e}, max certificate {:.3e}; {:.2f} s",
                        orbits::to_string(a.opt.floquet.method), r.floquet_ok, r.n_elliptic,
                        r.n_parabolic, r.n_hyperbolic, r.n_other_class, r.n_inside,
                        a.opt.floquet.unit_tol, r.max_unit_defect, r.max_certificate,
                        r.seconds_floquet)
          : std::string("multipliers: not computed (--no-multipliers)"),
      fmt::format("time: scan {:.2f} s, grid {:.2f} s on {} threads", r.seconds_scan,
                  r.seconds_grid, r.threads)};
  io::CsvWriter w(a.out, {ctx.command_line, io::to_json(P), notes});
  w.header({"q1",
            "q2",
            "p1",
            "p2",
            "qd1",
            "qd2",
            "T",
            "H0",
            "family",
            "residual",
            "method",
            "status",
            "lambda1_re",
            "lambda1_im",
            "lambda2_re",
            "lambda2_im",
            "lambda3_re",
            "lambda3_im",
            "classification",
            "certificate",
            "floquet_status"});
  for (const auto& s : r.grid) write_point(w, P, s);
  for (std::size_t k = 0; k < r.fixr.size(); ++k) {
    write_point(w, P, r.fixr[k]);
    write_point(w, P, r.cross_shoot[k]);
  }
  w.commit();
  fmt::print(stderr,
             "swc fix-surface: {} of {} grid points converged ({:.1f} %), q1* in [{:.4g}, "
             "{:.4g}], max residual {:.2e}; routes agree to {:.2e} on {} shared points; "
             "{:.0f} points/s on {} threads; wrote {}\n",
             r.grid_converged, n, frac, r.grid_q1_min, r.grid_q1_max, r.max_residual,
             r.max_route_difference, r.cross_converged,
             secs > 0 ? static_cast<double>(n + r.fixr.size()) / secs : 0.0, r.threads, a.out);
  if (a.opt.multipliers)
    fmt::print(stderr,
               "swc fix-surface: multipliers at {} converged points: {} elliptic, {} parabolic, "
               "{} hyperbolic, {} other, {} with |lambda| < 1 - {:g}; max ||lambda| - 1| = "
               "{:.2e}, max certificate {:.2e} ({:.2f} s)\n",
               r.floquet_ok, r.n_elliptic, r.n_parabolic, r.n_hyperbolic, r.n_other_class,
               r.n_inside, a.opt.floquet.unit_tol, r.max_unit_defect, r.max_certificate,
               r.seconds_floquet);
  return kExitOk;
}

}  // namespace

void add_fix_surface_command(CLI::App& app, const Context& ctx, int* exit_code) {
  auto a = std::make_shared<FixSurfaceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fix-surface",
      "Compute the surface Fix(F∘R) of symmetric orbits of the passive compass (paper Fig. 3(a)) "
      "by shooting over a grid of q1* and the family parameter p2*, with Fix(R) cross-checks.");
  cmd->footer(
      "Example (paper Fig. 3): swc fix-surface --model data/models/fig3.json --out fix.csv\n"
      "Columns: q1,q2,p1,p2 [rad, kg m^2/s],qd1,qd2 [rad/s],T [s],H0 [J],family (= p2*),"
      "residual (|F(R(z*)) - z*|),method (shooting|fixR),status (converged or why not),"
      "lambda{1,2,3}_{re,im} (multipliers of F∘R on the section, decreasing modulus; NaN where "
      "not computed),classification,certificate,floquet_status (ok, why not, or not_computed: "
      "non-converged and cross-check rows).\n"
      "Exit codes: 0 the run completed (non-converged points are rows with a status); 2 bad "
      "input; 3 internal error.");
  add_model_options(*cmd, a->model);
  orbits::SurfaceOptions& o = a->opt;
  cmd->add_option("--n-q1", o.n_q1, "Grid columns of q1*")->capture_default_str();
  cmd->add_option("--n-family", o.n_family, "Grid points of p2* per column")->capture_default_str();
  cmd->add_option("--q1-min", o.q1_min, "Smallest q1* [rad] (0 with --q1-max 0: the range found)")
      ->capture_default_str();
  cmd->add_option("--q1-max", o.q1_max, "Largest q1* [rad], < pi/2")->capture_default_str();
  cmd->add_option("--scan-n1", o.scan_n1, "Fix(R) scan points in qd1(0)")->capture_default_str();
  cmd->add_option("--scan-n2", o.scan_n2, "Fix(R) scan points in qd2(0)")->capture_default_str();
  cmd->add_option("--cross-checks", o.n_cross_checks, "Fix(R) points re-solved by shooting")
      ->capture_default_str();
  cmd->add_option("--max-iterations", o.shooting.max_iterations, "Ceres iterations per point")
      ->capture_default_str();
  cmd->add_option("--tol", o.shooting.residual_tol, "Converged when |F(R(z)) - z| <= tol")
      ->capture_default_str();
  cmd->add_option("--threads", o.threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_flag("!--no-multipliers", o.multipliers,
                "Skip the Floquet multipliers of the converged grid points");
  cmd->add_option("--method,--floquet-method", a->floquet_method,
                  "Route of the multipliers: jet (default), saltation or fd (the name of the "
                  "orbit commands' --method; also spelled --floquet-method)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output CSV")->required()->type_name("FILE");
  auto rc = std::make_shared<RunControl>();
  add_run_control_options(*cmd, *rc);
  cmd->callback([a, rc, cmd, &ctx, exit_code] {
    *exit_code = run_in_session(*cmd, *rc, a->out, [&] { return run(*a, ctx); });
  });
}

}  // namespace swc::cli
