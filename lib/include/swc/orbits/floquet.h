// swc/orbits/floquet.h — Floquet multipliers, exponents, eigenvectors, an accuracy certificate and
// a stability class for periodic orbits of any differentiable hybrid system, by four routes.
//
// What is computed. For a period-k orbit through x (on reset guard `guard`, BEFORE its reset: the
// x that section_map(sys, x, guard, k) takes, orbits/section_map.h), the multipliers are the
// eigenvalues of the Jacobian J of the k-fold return map P on its section, sorted by decreasing
// modulus (ties: larger real part, then larger imaginary part first). P maps into the guard
// surface, so J always has the trivial multiplier 0, whose left eigenvector is grad g; it is kept
// in the list (the last one, normally) and marked by FloquetResult::trivial_index. The others are
// the multipliers of the Poincaré map on the (N-1)-dimensional section. With a chart
// (orbits/chart.h) x is given in the chart's coordinates and J is that of the map in them; the
// compass's stride map S = (F∘pre)^k of canonical z = (q1, q2, p1, p2) (eqs. 9, 10, 16) is the
// return map of CompassSystem's touchdown guard in CompassCanonicalChart
// (hybrid/compass_charts.h), whose trivial 0 has the left eigenvector (1, 1, 0, 0).
//
// Four routes (FloquetOptions::method), for cross-checking:
//   Saltation          (default) variational equations + saltation matrices along the orbit
//                      (orbits/monodromy.h), in the state's coordinates, converted to the
//                      chart's with D = d(to_chart)/dx at x (D J D^-1); the eigenvalues of the
//                      product of the per-segment factors by periodic QR (orbits/periodic_schur.h),
//                      without forming the product. Also gives the full-state monodromy and its
//                      trivial multiplier 1 (flow direction).
//   Jet                J = dP/dx from section_map on ceres::Jet<double, N> (the derivative of the
//                      computed map through the integrator and the event time); eigenvalues by
//                      Eigen on the formed N x N matrix.
//   CentralDifference  J from fourth-order central differences of section_map<double>,
//                      (8 (P(x+h) - P(x-h)) - (P(x+2h) - P(x-2h))) / 12h, step
//                      h_j = fd_step max(1, |x_j|); eigenvalues by Eigen.
//   Cvodes             J from CVODES forward sensitivities of the same return map
//                      (orbits/section_sensitivity.h), converted as for Saltation.
//
// Exponents: log(lambda) / T with the principal complex log (T = the sum of the k flow times);
// -inf real part for lambda = 0.
//
// Certificate (FloquetResult):
//   section_trivial  |lambda_0|, the trivial multiplier of J (every route);
//   full_trivial     min_i |lambda_i(M) - 1| over the full-state monodromy's multipliers (its
//                    flow multiplier; Saltation only, else -1). On a family of periodic orbits
//                    whose period varies along the family (every conservative case) the
//                    eigenvalue 1 of the full-state monodromy is defective (a Jordan block: M v = v
//                    + c f), so it is computed only to about sqrt(eps |M|) ~ 1e-8; the section map
//                    has no such block.
//   energy_trivial   conservative orbits (a ConservativeSystem whose conserves_energy() holds,
//                    hybrid/hybrid_system.h): |lambda_E - 1|, lambda_E the multiplier carrying the
//                    largest part of dH in the left eigenbasis (|dH . v_i| |u_i|; H is conserved
//                    by the flow and the reset, so dH lies in the left eigenspace of 1), else -1;
//   pair_defect      conservative orbits: the nontrivial multipliers other than lambda_E have the
//                    product energy_pair_product() (for the compass's mirror R, anti-symplectic:
//                    R^T J R = -J, the return map restricted to an energy level and the section
//                    is anti-area-preserving, so lambda_a lambda_b = -1); pair_defect is
//                    |prod - energy_pair_product()|. -1 when not conservative.
//   certificate      max(section_trivial, energy_trivial, pair_defect) over those that apply.
//   det_full         det of the full-state monodromy (Saltation only; NaN otherwise).
//
// Classification (classify): with unit_tol,
//   conservative:  Elliptic    all nontrivial on the unit circle (| |lambda| - 1 | <= unit_tol)
//                              and none within unit_tol of +-1;
//                  Parabolic   all on the unit circle and at least one within unit_tol of +-1;
//                  Hyperbolic  one off the circle by more than unit_tol;
//                  Undetermined  never for conservative (every case falls into one of the three).
//   dissipative:   Stable      max |lambda| < 1 - unit_tol;
//                  Unstable    max |lambda| > 1 + unit_tol;
//                  Undetermined  otherwise (within the tolerance of the unit circle).
// Dissipative orbits classify the multipliers besides the section's trivial 0; conservative ones
// the pair left after removing the trivial 0 and lambda_E.
//
// Measured (tests/orbits/floquet_test.cc): every symmetric orbit of the passive compass tested
// (Fig. 3 parameters, mirror reset, level ground) has section multipliers {-1, 1, 1, 0}: lambda_E
// = 1, and the pair (1, -1), 1 along the 1-D curve of fixed points in each energy level
// (Fix(F∘R) is a 2-D surface) and -1 its anti-symplectic partner: Parabolic, on S^1 (claim (1)
// of the paper). The full-state monodromy has {1, 1, 1, -1} with det = -1 and a Jordan block at
// 1 (the period varies along the family), so full_trivial for these orbits is the distance of
// the nearest computed eigenvalue to 1.
//
// Failure: a return map that fails, an orbit that does not close (|P(x) - x|_2 > closure_tol),
// or a non-finite Jacobian gives ok = false with a status (see return_map_floquet below); the
// multipliers are then empty. Saltation and Cvodes integrate the orbit again with their own steps;
// where an event decision turns on rounding (a crossing at the boundary of admissibility) their
// lane can take other events than the return map's. The monodromy then takes the state flow's
// events (orbits/monodromy.h); a route whose flow time still differs from P's by more than
// detail::lane_time_window (1e4 max(rtol, atol) max(1, T), at least 1e-9 max(1, T)) is not of
// this orbit: status EventMismatch, never multipliers. Bad options throw swc::InvalidArgument.
//
//   FloquetOptions fo;                                   // saltation route
//   FloquetResult r = return_map_floquet(compass, z, 0, 1, fo, CompassCanonicalChart{});
//   if (r.ok) for (auto l : r.multipliers) ...;  r.certificate; to_string(r.classification);
#pragma once

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/orbits/chart.h"
#include "swc/orbits/map_options.h"
#include "swc/orbits/monodromy.h"
#include "swc/orbits/periodic_schur.h"
#include "swc/orbits/section_map.h"
#include "swc/orbits/section_sensitivity.h"

namespace swc::orbits {

enum class FloquetClass { Elliptic, Hyperbolic, Parabolic, Stable, Unstable, Undetermined };
/// "elliptic", "hyperbolic", "parabolic", "stable", "unstable", "undetermined".
const char* to_string(FloquetClass c);

enum class FloquetMethod {
  Saltation,
  Jet,
  CentralDifference,
  Cvodes,  ///< CVODES forward sensitivities of the return map (orbits/section_sensitivity.h)
};
/// "saltation", "jet", "central_difference", "cvodes".
const char* to_string(FloquetMethod m);

/// How a Floquet computation ended. A failing stage (return map, monodromy, CVODES) keeps its own
/// status name in FloquetResult::cause; the status cell is then "<stage>_<cause>", e.g.
/// "section_terminal", "section_no_event", "monodromy_grazing" (status_text).
enum class FloquetStatus {
  Ok,
  NotComputed,                 ///< no computation was run (set by callers; the default)
  SectionFailure,              ///< the return map failed at x: "section_<SectionStatus>"
  NotClosed,                   ///< |S(z) - z|_2 > closure_tol
  MonodromyFailure,            ///< hybrid_monodromy failed: "monodromy_<MonodromyStatus>"
  CvodesFailure,               ///< CVODES sensitivities failed: "cvodes_<SensitivityStatus>"
  SectionFailureInDerivative,  ///< a return map of the Jet/difference Jacobian failed
  NonFinite,                   ///< the Jacobian is not finite
  EventMismatch,  ///< Saltation, Cvodes: the route's own flow took other events than P (period)
};
/// "ok", "not_computed", "section_failure", "not_closed", "monodromy_failure", "cvodes_failure",
/// "section_failure_in_derivative", "non_finite", "event_mismatch".
const char* to_string(FloquetStatus s);
/// The status cell: "<stage>_<cause>" for a stage failure with a cause (section, monodromy,
/// cvodes), else to_string(s).
std::string status_text(FloquetStatus s, const std::string& cause);

struct FloquetOptions {
  FloquetMethod method = FloquetMethod::Saltation;
  double unit_tol = 1e-6;     ///< classification: distance from |lambda| = 1 (and from +-1), > 0
  double fd_step = 1e-4;      ///< CentralDifference: relative step, 0 < fd_step < 0.1
  double closure_tol = 1e-7;  ///< |S(z) - z|_2 above this: status NotClosed, > 0
  bool periodic_qr = true;    ///< Saltation: eigenvalues from the factors (false: formed product)
  MapOptions map;             ///< integrator (rtol, atol, t_max, max_steps, event_time_tol)
  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument
};

/// The multipliers of one periodic orbit and how far to trust them: one type for every system
/// and route (matrices of the map's dimension, in the coordinates of the chart it was computed
/// in).
struct FloquetResult {
  bool ok = false;
  FloquetStatus status = FloquetStatus::NotComputed;  ///< Ok or why not
  std::string cause;    ///< a failing stage's own status name (see FloquetStatus), else empty
  std::string message;  ///< detail on failure
  std::string status_text() const { return orbits::status_text(status, cause); }  ///< a CSV cell
  FloquetMethod method = FloquetMethod::Saltation;
  std::vector<std::complex<double>> multipliers;  ///< of the section map, decreasing modulus
  std::vector<std::complex<double>> exponents;    ///< log(lambda) / T, same order
  Eigen::MatrixXcd eigenvectors;                  ///< right eigenvectors (columns), same order
  int trivial_index = -1;                         ///< index of the section's trivial 0
  int energy_index = -1;                          ///< conservative: index of lambda_E (else -1)
  double period = 0.0;                            ///< T, sum over the k firings [s]
  double closure = 0.0;                           ///< |P(x) - x|_2 (in the chart's coordinates)
  double section_trivial = -1.0, full_trivial = -1.0, energy_trivial = -1.0, pair_defect = -1.0;
  double certificate = -1.0;                                   ///< see the top of this header
  double det_full = std::numeric_limits<double>::quiet_NaN();  ///< det M (Saltation only)
  FloquetClass classification = FloquetClass::Undetermined;
  bool conservative = false;
  Eigen::MatrixXd jacobian;        ///< J, the section map's (formed)
  Eigen::MatrixXd monodromy_full;  ///< full-state M (Saltation), in the state's coordinates
  std::vector<std::complex<double>> full_multipliers;  ///< eig(M) (Saltation), sorted
};

/// Eigenvalues of a square matrix by Eigen, sorted as above (decreasing modulus).
std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& A);

/// Sorts eigenvalues (and optionally the matching eigenvector columns) by decreasing modulus.
void sort_by_modulus(std::vector<std::complex<double>>& lambda, Eigen::MatrixXcd* vectors);

/// The class of a list of nontrivial multipliers (see the top of this header).
FloquetClass classify(const std::vector<std::complex<double>>& nontrivial, bool conservative,
                      double unit_tol);

// ---------------------------------------------------------------------------------------------
// Any differentiable hybrid system (hybrid/hybrid_system.h): return_map_floquet.
//
// For a periodic orbit of a DifferentiableSystem sys through x (N = Sys::kDim, on reset guard
// `guard` BEFORE its reset, k firings per period: the x that section_map(sys, x, guard, k) and
// hybrid_monodromy take), the multipliers are the eigenvalues of J = dP/dx, P the k-fold return
// map, by four routes: Saltation (hybrid_monodromy + periodic QR of its section factors, with the
// full-state monodromy), Jet (section_map on ceres::Jet<double, N>), CentralDifference (the
// fourth-order stencil on section_map<double>) and Cvodes (CVODES forward sensitivities of the
// same return map, section_jacobian_cvodes of orbits/section_sensitivity.h, with rtol = atol =
// max(map.rtol, 1e-12) and the map's t_max, max_steps, h_min and event_time_tol). The section's
// trivial 0 is the eigenvalue whose right eigenvector leans most on grad g (trivial_index).
//
// Chart (orbits/chart.h, square charts only): with a chart C the orbit is given by y = C(x) and
// J is the Jacobian of P_C = C∘P∘C^-1 at y (the same eigenvalues; eigenvectors and the formed J
// in y). Jet and CentralDifference differentiate P_C itself; Saltation and Cvodes compute dP/dx
// and return D J_x D^-1, D = dC/dx at x (from Jets): the Jacobian of P_C at a closed orbit, the
// same eigenvalues (the Saltation route's come from its factors in x). The compass's canonical
// coordinates: hybrid/compass_charts.h.
//
// Conservation: for a ConservativeSystem (hybrid/hybrid_system.h) whose conserves_energy() holds,
// the result is conservative, lambda_E, energy_trivial and pair_defect are filled with the
// system's energy and energy_pair_product() (the certificate above), and the class is Elliptic,
// Parabolic or Hyperbolic. Otherwise the class is Stable, Unstable or Undetermined from the
// multipliers other than the trivial 0 (a family of orbits shows a multiplier 1, hence
// Undetermined), and certificate = section_trivial. Statuses: "section_<status>", "not_closed",
// "monodromy_<status>", "cvodes_<sensitivity status>", "section_failure_in_derivative",
// "non_finite", "event_mismatch".
//
//   FloquetResult f = return_map_floquet(ball, x_star, 0, 1, FloquetOptions{});
//   if (f.ok) for (auto l : f.multipliers) ...;
//   FloquetResult g = return_map_floquet(compass, z_star, 0, 1, fo, CompassCanonicalChart{});

namespace detail {

/// The Jacobian of a map z -> S(z), given as one generic callable map(z, out, why) -> ok on
/// double (central differences) and ceres::Jet<double, N> (the Jet route).
template <int N, class Map>
bool floquet_jacobian(FloquetMethod method, const std::array<double, N>& z, double fd_step,
                      const Map& map, Eigen::Matrix<double, N, N>& J, std::string& why) {
  if (method != FloquetMethod::Jet && method != FloquetMethod::CentralDifference) {
    why = std::string("floquet_jacobian: method ") + to_string(method) +
          " is not a Jacobian of the map by Jets or differences";
    return false;
  }
  if (method == FloquetMethod::Jet) {
    using Jet = ceres::Jet<double, N>;
    std::array<Jet, N> zj;
    for (int k = 0; k < N; ++k) zj[k] = Jet(z[k], k);
    std::array<Jet, N> out{};
    if (!map(zj, out, why)) return false;
      // out is value-initialised (every Jet zero) and then written by map; GCC 12 at -O3 still
      // reports the vectorised copy of its derivative parts as maybe-uninitialised (a false
      // positive seen with -march=znver1), so that one warning is off for these lines.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) J(i, j) = out[i].v[j];
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
    return true;
  }
  // Fourth-order central stencil: (8 (S(z + h) - S(z - h)) - (S(z + 2h) - S(z - 2h))) / (12 h).
  for (int j = 0; j < N; ++j) {
    const double h = fd_step * std::max(1.0, std::abs(z[j]));
    std::array<std::array<double, N>, 4> s;
    const double off[4] = {h, -h, 2.0 * h, -2.0 * h};
    for (int q = 0; q < 4; ++q) {
      std::array<double, N> zq = z;
      zq[j] += off[q];
      if (!map(zq, s[q], why)) return false;
    }
    for (int i = 0; i < N; ++i)
      J(i, j) = (8.0 * (s[0][i] - s[1][i]) - (s[2][i] - s[3][i])) / (12.0 * h);
  }
  return true;
}

/// Eigenvalues of a product of factors (first applied first): periodic QR or the formed product.
template <int N>
std::vector<std::complex<double>> product_eigenvalues(const std::vector<MatN<N>>& f, bool pqr) {
  if (!pqr) return sorted_eigenvalues(MonodromyResult<N>::product(f));
  std::vector<Eigen::MatrixXd> fx(f.begin(), f.end());
  const PeriodicQrResult q = periodic_eigenvalues(fx);
  std::vector<std::complex<double>> l = q.eigenvalues;
  sort_by_modulus(l, nullptr);
  return l;
}

/// What every route gives before the analysis.
template <int N>
struct FloquetCore {
  bool ok = false;
  FloquetStatus status = FloquetStatus::NotComputed;
  std::string cause, message;
  double period = 0.0, closure = 0.0;
  MatN<N> J = MatN<N>::Zero();                 ///< dP_C/dy
  std::vector<std::complex<double>> accurate;  ///< Saltation: eig(J) from the factors
  MatN<N> full = MatN<N>::Zero();              ///< Saltation: full-state monodromy
  std::vector<std::complex<double>> full_multipliers;
  double det_full = std::numeric_limits<double>::quiet_NaN(), full_trivial = -1.0;
  VecN<N> grad_g = VecN<N>::Zero();  ///< grad of the guard at y (chart coordinates)
};

/// D = d to_chart / dx at x (from one Jet run of the chart).
template <class Sys, class Chart>
MatN<Sys::kDim> chart_jacobian(const Sys& sys, const Chart& chart,
                               const std::array<double, Sys::kDim>& x) {
  constexpr int N = Sys::kDim;
  using Jet = ceres::Jet<double, N>;
  std::array<Jet, N> xj;
  for (int i = 0; i < N; ++i) xj[i] = Jet(x[i], i);
  const std::array<Jet, N> yj = chart.to_chart(sys, xj);
  MatN<N> D;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) D(i, j) = yj[i].v[j];
  return D;
}

/// The return map at y, its closure, and J by opt.method (see return_map_floquet).
template <class Sys, class Chart>
FloquetCore<Sys::kDim> floquet_core(const Sys& sys, const std::array<double, Sys::kDim>& y,
                                    int guard, int k, const FloquetOptions& opt,
                                    const Chart& chart) {
  constexpr int N = Sys::kDim;
  constexpr bool kIdentity = std::is_same_v<Chart, IdentityChart<N>>;
  using Jet = ceres::Jet<double, N>;
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 events");
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  for (int i = 0; i < N; ++i) require_finite("x[" + std::to_string(i) + "]", y[i]);
  FloquetCore<N> c;
  const auto fail = [&](FloquetStatus status, const std::string& message,
                        const std::string& cause = std::string()) {
    c.ok = false;
    c.status = status;
    c.cause = cause;
    c.message = message;
    return c;
  };
  const std::array<double, N> x = chart.to_state(sys, y);
  const auto s = section_map(sys, x, guard, k, opt.map);
  if (!s.ok()) return fail(FloquetStatus::SectionFailure, s.message, to_string(s.status));
  c.period = s.period;
  const std::array<double, N> y_end = chart.to_chart(sys, s.x);
  double c2 = 0.0;
  for (int i = 0; i < N; ++i) c2 += (y_end[i] - y[i]) * (y_end[i] - y[i]);
  c.closure = std::sqrt(c2);
  if (!(c.closure <= opt.closure_tol)) {
    fail(FloquetStatus::NotClosed, "|P(x) - x| = " + format_double(c.closure) +
                                       " > closure_tol = " + format_double(opt.closure_tol));
    return c;
  }
  {
    std::array<Jet, N> yj;
    for (int i = 0; i < N; ++i) yj[i] = Jet(y[i], i);
    const Jet g = sys.guards(Jet(0.0), chart.to_state(sys, yj))[guard];
    for (int i = 0; i < N; ++i) c.grad_g[i] = g.v[i];
  }
  // Saltation and Cvodes flow the orbit again: their flow time must be P's (see Failure above).
  const auto same_orbit = [&](double period, double tol) {
    return std::abs(period - s.period) <= lane_time_window(tol, s.period);
  };
  const auto mismatch = [&](const char* route, double period) {
    return std::string(route) + " took other events than the return map: flow time " +
           format_double(period) + " s, the return map's " + format_double(s.period) + " s";
  };
  // dP/dx -> dP_C/dy for the routes that compute the former: D J_x D^-1 with D = dC/dx at x, the
  // Jacobian of P_C at a closed orbit (P(x) = x; off it by the closure).
  const auto to_chart_coordinates = [&](const MatN<N>& Jx) -> MatN<N> {
    if constexpr (kIdentity) {
      return Jx;
    } else {
      const MatN<N> D = chart_jacobian(sys, chart, x);
      return D * Jx * D.inverse();
    }
  };
  switch (opt.method) {
    case FloquetMethod::Saltation: {
      const MonodromyResult<N> m = hybrid_monodromy(sys, x, guard, k, opt.map);
      if (!m.ok) return fail(FloquetStatus::MonodromyFailure, m.message, m.status_text());
      if (!same_orbit(m.period, std::max(opt.map.rtol, opt.map.atol)))
        return fail(FloquetStatus::EventMismatch, mismatch("the monodromy", m.period));
      c.J = to_chart_coordinates(m.section());
      c.accurate = product_eigenvalues<N>(m.section_factors(), opt.periodic_qr);
      c.full = m.full();
      c.full_multipliers = product_eigenvalues<N>(m.full_factors(), opt.periodic_qr);
      double d = 1.0;
      for (const auto& F : m.full_factors()) d *= F.determinant();
      c.det_full = d;
      double ft = std::numeric_limits<double>::infinity();
      for (const auto& l : c.full_multipliers) ft = std::min(ft, std::abs(l - 1.0));
      c.full_trivial = ft;
      break;
    }
    case FloquetMethod::Cvodes: {
      SensitivityOptions so;
      so.rtol = so.atol = std::max(opt.map.rtol, 1e-12);
      so.t_max = opt.map.t_max;
      so.max_steps = opt.map.max_steps;
      so.h_min = opt.map.h_min;
      so.event_time_tol = opt.map.event_time_tol;
      const auto cj = section_jacobian_cvodes(sys, x, guard, k, so);
      if (!cj.ok()) return fail(FloquetStatus::CvodesFailure, cj.message, to_string(cj.status));
      if (!same_orbit(cj.period, std::max(so.rtol, so.atol)))
        return fail(FloquetStatus::EventMismatch, mismatch("CVODES", cj.period));
      c.J = to_chart_coordinates(cj.jacobian);
      break;
    }
    case FloquetMethod::Jet:
    case FloquetMethod::CentralDifference: {
      const auto map = [&](const auto& yy, auto& out, std::string& why) {
        const auto sx = chart_map(sys, chart, yy, guard, k, opt.map, &out);
        why = sx.message;
        if (!sx.ok()) out = yy;
        return sx.ok();
      };
      std::string why;
      if (!floquet_jacobian<N>(opt.method, y, opt.fd_step, map, c.J, why))
        return fail(FloquetStatus::SectionFailureInDerivative, why);
      break;
    }
  }
  if (!c.J.allFinite()) return fail(FloquetStatus::NonFinite, "the Jacobian is not finite");
  c.ok = true;
  c.status = FloquetStatus::Ok;
  return c;
}

/// The parts of analyse_jacobian around its two fixed-size steps, compiled once (floquet.cc).
/// analyse_vectors: lam and V Eigen's eigenvalues and right eigenvectors of J (r.jacobian), paired
/// with the accurate eigenvalues when given, sorted, normalised; r's multipliers, eigenvectors,
/// exponents and the trivial 0 (n the guard's normal, n_norm = |n|); returns the other indices.
std::vector<int> analyse_vectors(std::vector<std::complex<double>> lam, Eigen::MatrixXcd V,
                                 const std::vector<std::complex<double>>& accurate,
                                 const Eigen::VectorXcd& n, double n_norm, FloquetResult& r);
/// analyse_classes: lambda_E among `rest` by w_dot[i] = |dH . v_i| (empty: no conserved energy),
/// the certificates and the class.
void analyse_classes(const std::vector<int>& rest, const std::vector<double>& w_dot, double pair,
                     const FloquetOptions& opt, FloquetResult& r);

/// Fills r's multipliers, eigenvectors, exponents, certificates and class from the section
/// Jacobian J (in the coordinates of n and w), with the more accurate eigenvalues of the same
/// matrix when given (periodic QR); w = dH/dy of a conserved energy (nullptr: none), pair the
/// product of the pair left on an energy level. Reads r.period and r.conservative. The N x N
/// eigen-decomposition and the products with the N-vectors n and w are instantiated here (their
/// sums in the fixed-size order), the rest is analyse_vectors' and analyse_classes'.
template <int N>
void analyse_jacobian(const MatN<N>& J, const std::vector<std::complex<double>>& accurate,
                      const VecN<N>& n, const VecN<N>* w, double pair, const FloquetOptions& opt,
                      FloquetResult& r) {
  const Eigen::EigenSolver<MatN<N>> es(J, true);
  std::vector<std::complex<double>> lam(N);
  for (int i = 0; i < N; ++i) lam[i] = es.eigenvalues()[i];
  r.jacobian = J;
  const Eigen::VectorXcd nc = n.template cast<std::complex<double>>();
  const std::vector<int> rest =
      analyse_vectors(std::move(lam), es.eigenvectors(), accurate, nc, n.norm(), r);
  std::vector<double> w_dot;
  if (w != nullptr && rest.size() >= 2) {
    w_dot.resize(N);
    for (int i = 0; i < N; ++i)
      w_dot[i] = std::abs(w->template cast<std::complex<double>>().dot(r.eigenvectors.col(i)));
  }
  analyse_classes(rest, w_dot, pair, opt, r);
}

}  // namespace detail

/// See "Any differentiable hybrid system" above. y is the orbit's point in the chart's
/// coordinates (the state itself by default).
/// @throws swc::InvalidArgument  bad options, guard not a reset guard, k < 1 or non-finite y.
template <DifferentiableSystem Sys, class Chart = IdentityChart<Sys::kDim>>
requires SquareChartOf<Chart, Sys> FloquetResult
return_map_floquet(const Sys& sys, const std::array<double, Sys::kDim>& y, int guard, int k,
                   const FloquetOptions& opt, const Chart& chart = Chart{}) {
  constexpr int N = Sys::kDim;
  const detail::FloquetCore<N> c = detail::floquet_core(sys, y, guard, k, opt, chart);
  FloquetResult r;
  r.method = opt.method;
  r.status = c.status;
  r.cause = c.cause;
  r.message = c.message;
  r.period = c.period;
  r.closure = c.closure;
  if (!c.ok) return r;
  if (opt.method == FloquetMethod::Saltation) {
    r.monodromy_full = c.full;
    r.full_multipliers = c.full_multipliers;
    r.full_trivial = c.full_trivial;
  }
  r.det_full = c.det_full;
  double pair = 1.0;
  VecN<N> w = VecN<N>::Zero();
  if constexpr (ConservativeSystem<Sys>) {
    r.conservative = sys.conserves_energy();
    if (r.conservative) {
      using Jet = ceres::Jet<double, N>;
      std::array<Jet, N> yj;
      for (int i = 0; i < N; ++i) yj[i] = Jet(y[i], i);
      const Jet H = sys.energy(chart.to_state(sys, yj));
      for (int i = 0; i < N; ++i) w[i] = H.v[i];
      pair = sys.energy_pair_product();
    }
  }
  detail::analyse_jacobian<N>(c.J, c.accurate, c.grad_g, r.conservative ? &w : nullptr, pair, opt,
                              r);
  r.ok = true;
  return r;
}

}  // namespace swc::orbits
