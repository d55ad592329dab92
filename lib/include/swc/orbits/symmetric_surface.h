// swc/orbits/symmetric_surface.h — the surface Fix(F∘R) of symmetric orbits of the passive
// compass (Sec. III-A, Fig. 3(a)) by two independent routes.
//
// Structure (Sec. II, eq. 2 and 4). R (eq. 9) is a reversing symmetry of the passive flow on level
// ground, so F∘R is an involution's composition with R∘F = F^-1∘R. Fix(R) = {q = 0} (legs
// vertical and together, any p) is 2-D, and flowing a point w of Fix(R) forward to touchdown
// lands in Fix(F∘R): if z = phi_t(w) then R(z) = phi_-t(w), so F(R(z)) = phi_2t(R(z)) = z provided
// the first admissible touchdown after R(z) is z itself. Fix(F∘R) is therefore a 2-D surface,
// 1-D for each q1*, with q2* = -q1*.
//
// The maps. Everything is computed with the generic orbit tools on the passive CompassSystem
// (hybrid/compass_system.h, controller None, guard 0 "touchdown") in the canonical chart
// z = (q1, q2, p1, p2), p = M(q) qd (CompassCanonicalChart, hybrid/compass_charts.h): F∘R is the
// return map of guard 0 with the ideal reset R (ResetKind::Ideal),
//   (F∘R)(z) = to_canonical(section_map(sys, to_velocity(z), 0, 1))   (orbits/section_map.h),
// and F alone is the same map with the identity reset (ResetKind::None).
//
// Route 1 (Fix(R)): w = (0, 0, p) with dg/dt = qd1 + qd2 < 0 at w (so that the crossing at w is
// the excluded falling one), flowed to touchdown by the batched hybrid integrator
// (integrate/batch.h: CompassSystem, controller None, ideal reset R, guard 0 "touchdown"). The run
// continues through R for one more stride; the point is kept only when that stride ends at the
// same touchdown state after 2 t (so no admissible touchdown lies on the backward half). Its
// residual |F(R(z)) - z| is then recomputed with the return map F∘R above.
//
// Route 2 (shooting, symmetric_fixed_point below): for fixed q1* and family parameter p2* solve
// F(R(z)) = z for p1* by return_map_fixed_point (orbits/periodic_orbit.h) in the canonical chart
// with z = (q1*, 2 slope - q1*, p1, p2*), components 0, 1 and 3 held fixed. The family parameter is
// p2*, the swing leg's momentum at touchdown: along every family of fixed q1* it changes
// monotonically (measured over the Fix(R) scan), whereas H0 and p1* have a minimum inside the
// family (a fold: two solutions or none for given H0), which would make the one-unknown problem
// ill posed there.
//
// The grid. The Fix(R) route over a box of velocities qd(0) at q = 0 gives the q1* range where the
// surface exists (the scan's extent) and, for each q1* column, the range of p2* (the scan's points
// with q1* within half a column of it). Each column holds n_family points evenly spaced inside
// that range (edge_margin of the range left out at each end). Guesses: a least-squares plane
// p1 = a + b (q1 - q1*) + c (p2 - p2*) through the nearest Fix(R) points, then along each column
// the linear extrapolation of the two previous converged points; on failure the plane guess is
// retried. Every grid point keeps its row; a failed one carries its status.
//
// Cross-checks: n_cross_checks Fix(R) points spread over the scan are solved again by shooting
// (from a perturbed p1 guess) at their own (q1*, p2*); route_difference is |z_shoot - z_fixR|_2.
//
// Multipliers (SurfaceOptions::multipliers): for every converged grid point, the Floquet analysis
// of F∘R at z* (return_map_floquet of orbits/floquet.h in the canonical chart, route
// SurfaceOptions::floquet.method, Jet by default: one Jet run of the return map per point; the
// energy and pair certificates from the CompassSystem's conservation hooks): the three section
// multipliers (the trivial 0 left out), decreasing modulus, the certificate and the class. Since
// R∘F = F^-1∘R, F∘R is an involution near a symmetric fixed point ((F∘R)^2 = id), so its
// multipliers can only be +1 or -1: the energy and family directions give +1, +1 and the
// anti-area-preserving pair gives (+1, -1); the class is Parabolic. SurfaceResult counts the
// classes and the points with a multiplier strictly inside the unit circle
// (|lambda| < 1 - unit_tol), which claim (1) of the paper excludes.
//
// Distribution (run/session.h). Each phase is a map of the current run::Session: the Fix(R)
// starts (blocks of scan_block), the grid columns (grid_block columns; a column is one item, its
// solves depend on each other), the converged grid points' multipliers (floquet_block) and the
// cross-checks (cross_block). A block is computed with all threads; the points travel between
// processes and into journals encoded by encode / decode_surface_point, so the result is the
// same bits whatever the blocks, their order and the processes. The seconds_* fields are the
// calling process's wall time of each phase.
//
//   FixedPointSummary<4> s = symmetric_fixed_point(P, 0.5, -0.047015, 1.70,
//                                                  SurfaceOptions::default_shooting());
//   if (s.converged()) use(s.x, s.period);          // s.x = z* = (q1*, -q1*, p1*, p2*)
#pragma once

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "swc/models/compass.h"
#include "swc/orbits/fixed_point_status.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/map_options.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/section_map.h"

namespace swc {
class ByteWriter;
class ByteReader;
}  // namespace swc

namespace swc::orbits {

struct SurfaceOptions {
  // Fix(R) scan: velocities at q = 0 on an n1 x n2 grid [rad/s] (only qd1 + qd2 < 0 is flowed).
  double scan_qd1_min = -4.0, scan_qd1_max = 8.0;
  double scan_qd2_min = -24.0, scan_qd2_max = 0.0;
  int scan_n1 = 121, scan_n2 = 241;
  // The grid: n_q1 columns of q1* over [q1_min, q1_max] (both 0: the scan's q1* range, cell
  // centres), n_family points of p2* in each column.
  int n_q1 = 50, n_family = 45;
  double q1_min = 0.0, q1_max = 0.0;
  double edge_margin = 0.02;  ///< fraction of each column's p2* range left out at each end
  int n_cross_checks = 200;   ///< Fix(R) points re-solved by shooting
  int threads = 0;            ///< 0: all cores
  /// The shooting solves (k and fixed are set by symmetric_fixed_point: 1 and {0, 1, 3}); its
  /// map options are also used by the Fix(R) route and the multipliers.
  FixedPointOptions shooting = default_shooting();
  bool multipliers = true;                 ///< Floquet analysis of every converged grid point
  FloquetOptions floquet = jet_floquet();  ///< its route and tolerances (map: shooting's)
  // Items per block of the session maps (see Distribution above; results do not depend on them),
  // each >= 1: Fix(R) starts, grid columns, converged grid points, cross-checks. A process runs
  // one block at a time, so at most grid_block threads work on the grid (16: a 16-core process,
  // or the default 50 columns in 4 blocks for up to 4 ranks); a journaled block costs one
  // fdatasync (run/journal.h), so blocks are kept well above a few milliseconds of work.
  int scan_block = 256, grid_block = 16, floquet_block = 32, cross_block = 8;
  /// max_iterations 30, residual_tol 1e-10, rank_tol 1e-8, fixed {0, 1, 3}, DOP853 at 1e-13.
  static FixedPointOptions default_shooting() {
    FixedPointOptions o;
    o.fixed = {0, 1, 3};
    o.max_iterations = 30;
    return o;
  }
  static FloquetOptions jet_floquet() {
    FloquetOptions f;
    f.method = FloquetMethod::Jet;
    return f;
  }
  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument
};

/// How a point of Fix(F∘R) ended.
enum class SurfaceStatus {
  Converged,            ///< |F(R(z*)) - z*|_2 <= the residual tolerance
  ResidualAboveTol,     ///< a point, but not closed to the tolerance
  ShootingFailure,      ///< shooting failed otherwise: SurfacePoint::shooting_status (and map)
  FixRStartRising,      ///< fixR: the start point on Fix(R) is not moving towards touchdown
  FixRStrideFailure,    ///< fixR: the map F∘R failed, SurfacePoint::map_status says how
  FixRNotSymmetric,     ///< fixR: the period is not twice the half time to Fix(F)
  FixRFell,             ///< fixR, batched scan: the flow from Fix(R) fell before touchdown
  FixRNoTouchdown,      ///< fixR, batched scan: no touchdown from Fix(R)
  NoFixRSamples,        ///< shooting grid: the Fix(R) scan gave no guesses at all
  NoFixRSamplesNearQ1,  ///< shooting grid: no Fix(R) guesses near this q1*
};
/// "converged", "residual_above_tol", "shooting_failure", "fixR_start_rising",
/// "fixR_stride_failure", "fixR_not_symmetric", "fixR_fell", "fixR_no_touchdown",
/// "no_fixR_samples", "no_fixR_samples_near_q1".
const char* to_string(SurfaceStatus s);

/// The status cell of a shooting solve: "section_<map status>" for MapFailureAtStart (e.g.
/// "section_terminal": the guess falls), "section_<map status>_at_solution" for
/// MapFailureAtSolution, else to_string(status) ("converged", "no_convergence", ...).
std::string shooting_status_text(FixedPointStatus status, SectionStatus map_status);

/// One point of Fix(F∘R) (or a failed attempt at one).
struct SurfacePoint {
  State4<double> z{};     ///< z* canonical (q1, q2, p1, p2); the last iterate when not converged
  double period = 0.0;    ///< from R(z*) back to z* [s]
  double H0 = 0.0;        ///< energy (eq. 6) [J]
  double family = 0.0;    ///< the family parameter p2* [kg m^2/s] (the target for shooting)
  double residual = 0.0;  ///< |F(R(z*)) - z*|_2
  std::string method;     ///< "shooting" or "fixR"
  SurfaceStatus status = SurfaceStatus::Converged;                 ///< Converged or why not
  FixedPointStatus shooting_status = FixedPointStatus::Converged;  ///< ShootingFailure: why
  SectionStatus map_status = SectionStatus::Ok;  ///< FixRStrideFailure, shooting MapFailure*
  /// The status cell: "fixR_section_<map status>" for FixRStrideFailure,
  /// shooting_status_text(shooting_status, map_status) for ShootingFailure ("no_convergence",
  /// "section_terminal", ...), else to_string(status).
  std::string status_text() const;
  bool converged = false;
  int iterations = 0;              ///< Ceres iterations (shooting)
  int jacobian_rank = -1;          ///< shooting: rank of d(F(R(z)) - z)/dp1 at z (1: well posed)
  int column = -1;                 ///< grid column (shooting grid points), -1 otherwise
  double route_difference = -1.0;  ///< cross-checks: |z_shoot - z_fixR|_2, else -1
  std::array<double, 2> w_p{};     ///< fixR: the momenta p at the Fix(R) start point
  // Floquet analysis (converged grid points with SurfaceOptions::multipliers; else NaN / empty).
  FloquetStatus floquet_status = FloquetStatus::NotComputed;  ///< Ok, why not, or NotComputed
  std::string floquet_cause;  ///< FloquetResult::cause of a failed analysis
  std::array<std::complex<double>, 3> lambda{
      {{NAN, NAN}, {NAN, NAN}, {NAN, NAN}}};  ///< section multipliers, decreasing modulus
  FloquetClass classification = FloquetClass::Undetermined;  ///< meaningful when floquet_status
                                                             ///< is Ok
  double certificate = NAN;                                  ///< floquet.h's certificate
};

/// Exact encoding of a point (core/bytes.h: every field, doubles bit for bit, NaN payloads and
/// signed zeros included), with which points travel between processes and into journals.
void encode(ByteWriter& w, const SurfacePoint& p);
SurfacePoint decode_surface_point(ByteReader& r);

struct SurfaceResult {
  std::vector<SurfacePoint> grid;               ///< n_q1 * n_family rows, column by column
  std::vector<SurfacePoint> fixr;               ///< the cross-checked Fix(R) points
  std::vector<SurfacePoint> cross_shoot;        ///< their shooting counterparts
  int scan_points = 0;                          ///< Fix(R) starts flowed
  int scan_valid = 0;                           ///< of which landed in Fix(F∘R)
  double scan_q1_min = 0.0, scan_q1_max = 0.0;  ///< q1* range reached by the scan
  int grid_converged = 0;
  int grid_rank_one = 0;                        ///< converged grid points whose Jacobian has rank 1
  double grid_q1_min = 0.0, grid_q1_max = 0.0;  ///< q1* range of converged grid points
  double max_residual = 0.0;                    ///< over converged grid points
  double max_route_difference = 0.0;            ///< over converged cross-checks
  int cross_converged = 0;
  double seconds_scan = 0.0, seconds_grid = 0.0;
  int threads = 1;
  // Multipliers of the converged grid points (when computed).
  int floquet_ok = 0;                                     ///< analyses that succeeded
  int n_elliptic = 0, n_parabolic = 0, n_hyperbolic = 0;  ///< by class (others: n_other_class)
  int n_other_class = 0;
  int n_inside = 0;              ///< points with a multiplier |lambda| < 1 - unit_tol
  double max_certificate = 0.0;  ///< over the successful analyses
  double max_unit_defect = 0.0;  ///< max | |lambda| - 1 | over their section multipliers
  double seconds_floquet = 0.0;
};

/// Route 2 at one (q1*, p2*): the symmetric fixed point z* = (q1, 2 slope - q1, p1*, p2) of F∘R
/// from the guess p1_guess, by return_map_fixed_point on the passive CompassSystem with the
/// ideal reset R, guard 0, in the canonical chart (see the top of this header), with opt's
/// iterations, tolerances and map options (opt.k and opt.fixed are overridden: 1, {0, 1, 3}).
/// The summary is in canonical coordinates: x = z*, residual |F(R(z*)) - z*|_2, jacobian
/// d(F∘R)/dz at z*, jacobian_rank the rank of d(F(R(z)) - z)/dp1 (1: well posed).
/// @throws swc::InvalidArgument for invalid options, model or a non-finite q1, p2 or p1_guess.
FixedPointSummary<4> symmetric_fixed_point(const CompassParams& P, double q1, double p2,
                                           double p1_guess, const FixedPointOptions& opt);

/// Route 1 for given start momenta p (at q = 0). Scalar, one point; status "converged" when the
/// point passes the checks above and its residual is <= residual_tol. `map`: the integrator of
/// the flows (the Fix(R) route uses its rtol, atol and t_max).
SurfacePoint fixr_point(const CompassParams& P, const std::array<double, 2>& p,
                        const MapOptions& map, double residual_tol);

/// Route 1 batched over many start momenta (all cores): one SurfacePoint per start, in order.
/// A map of the current run::Session in blocks of `block` starts (>= 1).
std::vector<SurfacePoint> fixr_points(const CompassParams& P,
                                      const std::vector<std::array<double, 2>>& p,
                                      const MapOptions& map, double residual_tol, int threads,
                                      int block = 256);

/// The whole surface (see the top of this header). Throws swc::InvalidArgument for bad options
/// or a sloped model (R is a reversing symmetry only on level ground).
SurfaceResult symmetric_surface(const CompassParams& P, const SurfaceOptions& opt);

}  // namespace swc::orbits
