// swc/orbits/monodromy.h — the monodromy of a hybrid periodic orbit by variational equations and
// saltation matrices, kept as per-segment factors, for any hybrid system.
//
// Hybrid-system concept: hybrid/compass_system.h (autonomous: rhs, guards and resets must not
// depend on t). The orbit starts at x0 on guard `guard` BEFORE its reset (event 0), applies the
// reset, flows to the next firing of the same guard (event 1), ..., k times (orbits/section_map.h
// for the event rules). N = Sys::kDim.
//
// Smooth segments. Along segment j (from x_plus of event j-1 to x_minus of event j) the state and
// the fundamental matrix are integrated together by DOP853 (integrate/dop853.h),
//   dx/dt = f(x),   dPhi/dt = Df(x) Phi,   Phi(start) = I,
// an augmented system of dimension N + N^2 whose error is controlled on every component (so Phi
// is as accurate as x). Df(x) comes from one ceres::Jet<double, N> evaluation of the templated
// rhs. The event is located on the dense output of x; Phi_j is the augmented dense output there.
//
// Events are the state flow's. The augmented lane takes other steps than the flow of x alone (its
// error control includes Phi), so where an event decision turns on rounding (a crossing at the
// boundary of admissibility, such as the compass's swing foot passing the stance foot with both
// legs vertical) the two can take different events. Each segment is therefore also flowed on x
// alone from the same start (flow_to_event on double, the section map's own lane). When the two
// differ (status, guard, or event time by more than detail::lane_time_window), the augmented
// lane is run again with only the state flow's event admissible (that guard, within the window),
// and the segment counts in MonodromyResult::retried_segments; if it still cannot take that event
// the status is LaneMismatch. A state flow that fails is reported as SectionFailure with its
// status (the section map's). Where the two lanes agree (every orbit but such ones) the result is
// the augmented lane's alone, as before.
//
// Saltation at an event with pre-event state x-, guard g (grad n = dg/dx), reset R (Jacobian DR),
// f- = f(x-), f+ = f(R(x-)), gdot = n . f- (the crossing must be transversal, gdot != 0):
//   a perturbation dx- of the pre-event state reaches the guard after dt = -(n . dx-) / gdot, is
//   reset there and flows on; to first order the post-event perturbation at the nominal event time
//   is  dx+ = DR (dx- + f- dt) - f+ dt, i.e.
//     S = DR (I - f- n^T / gdot) + f+ n^T / gdot  =  DR + (f+ - DR f-) n^T / gdot.
//   The first-return (Poincaré) map onto the guard surface has, at the end of a segment, the
//   projection along the flow onto the guard's tangent plane
//     Pi = I - f- n^T / gdot       (n^T Pi = 0, Pi f- = 0).
//
// Products (factors in order of application):
//   full state, based at x0-:  M = Phi_k S_{k-1} Phi_{k-1} ... S_1 Phi_1 S_0        (2k factors)
//   section map (the Jacobian of x0 -> x_minus of event k, the stride map's):
//                              J = Pi_k Phi_k DR_{k-1} Pi_{k-1} ... Pi_1 Phi_1 DR_0  (3k factors)
// For a periodic orbit (x_minus of event k = x0) M f(x0-) = f(x0-) (trivial multiplier 1) and
// n^T J = 0 (trivial multiplier 0, left eigenvector n); the other N - 1 eigenvalues of M and J
// coincide (M - J = (f- n^T / gdot) at x0, and both act alike on the guard's tangent plane modulo
// f-). Eigenvalues of the products without forming them: orbits/periodic_schur.h.
//
//   auto m = hybrid_monodromy(sys, x0, 0, 1, MapOptions{});
//   if (m.ok) { auto J = m.section(); auto fac = m.full_factors(); m.closure; m.period; }
#pragma once

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "swc/integrate/event_rules.h"
#include "swc/orbits/map_options.h"
#include "swc/orbits/section_map.h"

namespace swc::orbits {

template <int N>
using MatN = Eigen::Matrix<double, N, N>;
template <int N>
using VecN = Eigen::Matrix<double, N, 1>;

/// One event of the orbit and its linearisation.
template <int N>
struct HybridEvent {
  double t = 0.0;
  std::array<double, N> x_minus{}, x_plus{};
  VecN<N> f_minus = VecN<N>::Zero(), f_plus = VecN<N>::Zero(), grad_g = VecN<N>::Zero();
  double gdot = 0.0;             ///< n . f-
  MatN<N> DR = MatN<N>::Zero();  ///< Jacobian of the reset at x-
  MatN<N> S = MatN<N>::Zero();   ///< saltation matrix
  MatN<N> Pi = MatN<N>::Zero();  ///< projection onto the guard's tangent plane along f-
};

/// How hybrid_monodromy ended.
enum class MonodromyStatus {
  Ok,
  NotOnGuard,      ///< x0 is not on the guard (|g| > 1e-8)
  Grazing,         ///< the orbit grazes the guard at an event (n . f- = 0)
  SectionFailure,  ///< a segment did not end at the guard: MonodromyResult::section_status says how
  LaneMismatch,    ///< the variational lane could not take the event of the state flow
};
/// "ok", "not_on_guard", "grazing", "section_failure", "lane_mismatch".
inline const char* to_string(MonodromyStatus s) {
  switch (s) {
    case MonodromyStatus::Ok: return "ok";
    case MonodromyStatus::NotOnGuard: return "not_on_guard";
    case MonodromyStatus::Grazing: return "grazing";
    case MonodromyStatus::SectionFailure: return "section_failure";
    case MonodromyStatus::LaneMismatch: return "lane_mismatch";
  }
  return "unknown";
}

template <int N>
struct MonodromyResult {
  bool ok = false;
  MonodromyStatus status = MonodromyStatus::Ok;      ///< Ok or why not
  SectionStatus section_status = SectionStatus::Ok;  ///< SectionFailure: how the segment ended
                                                     ///< (OtherGuard: another guard fired first)
  std::string message;
  /// "ok", "not_on_guard", "grazing", "lane_mismatch", or the section status name (e.g.
  /// "terminal", "no_event").
  std::string status_text() const {
    return status == MonodromyStatus::SectionFailure ? to_string(section_status)
                                                     : to_string(status);
  }
  std::vector<HybridEvent<N>> events;  ///< events[0] at x0, events[j] the j-th firing (j = 1..k)
  std::vector<MatN<N>> flows;          ///< flows[j-1] = Phi_j, segment j
  double period = 0.0;                 ///< t of event k [s]
  double closure = 0.0;                ///< |x_minus(event k) - x0|_2
  long steps = 0;
  int retried_segments = 0;  ///< segments whose variational lane was re-run on the state's event

  /// S_0, Phi_1, S_1, Phi_2, ..., S_{k-1}, Phi_k.
  std::vector<MatN<N>> full_factors() const {
    std::vector<MatN<N>> f;
    for (std::size_t j = 0; j < flows.size(); ++j) {
      f.push_back(events[j].S);
      f.push_back(flows[j]);
    }
    return f;
  }
  /// DR_0, Phi_1, Pi_1, DR_1, Phi_2, Pi_2, ..., DR_{k-1}, Phi_k, Pi_k.
  std::vector<MatN<N>> section_factors() const {
    std::vector<MatN<N>> f;
    for (std::size_t j = 0; j < flows.size(); ++j) {
      f.push_back(events[j].DR);
      f.push_back(flows[j]);
      f.push_back(events[j + 1].Pi);
    }
    return f;
  }
  static MatN<N> product(const std::vector<MatN<N>>& f) {
    MatN<N> P = MatN<N>::Identity();
    for (const auto& F : f) P = (F * P).eval();
    return P;
  }
  MatN<N> full() const { return product(full_factors()); }
  MatN<N> section() const { return product(section_factors()); }
};

namespace detail {

/// x' = f(x), Phi' = Df(x) Phi, Phi stored column-major after x; guards, admissibility and names
/// are those of the underlying system on the x part. Only rhs on double is used for the flow;
/// guards run on any scalar (event rates).
template <class Sys>
struct Variational {
  static constexpr int kN = Sys::kDim;
  static constexpr int kDim = kN + kN * kN;
  static constexpr int kMaxGuards = Sys::kMaxGuards;
  const Sys* sys;
  /// When only_guard >= 0 (hybrid_monodromy's re-run of a segment), a crossing is admissible only
  /// if it is of guard only_guard, within only_window of only_t, and admissible for sys.
  int only_guard = -1;
  double only_t = 0.0, only_window = 0.0;

  int num_guards() const { return sys->num_guards(); }
  const GuardSpec& guard(int i) const { return sys->guard(i); }
  template <class T>
  static std::array<T, kN> head(const std::array<T, kDim>& y) {
    std::array<T, kN> x;
    for (int n = 0; n < kN; ++n) x[n] = y[n];
    return x;
  }
  std::array<double, kDim> rhs(double t, const std::array<double, kDim>& y) const {
    using J = ceres::Jet<double, kN>;
    std::array<J, kN> xj;
    for (int n = 0; n < kN; ++n) xj[n] = J(y[n], n);
    const std::array<J, kN> fj = sys->rhs(J(t), xj);
    std::array<double, kDim> out;
    for (int i = 0; i < kN; ++i) out[i] = fj[i].a;
    for (int c = 0; c < kN; ++c)
      for (int i = 0; i < kN; ++i) {
        double s = 0.0;
        for (int l = 0; l < kN; ++l) s += fj[i].v[l] * y[kN + l + kN * c];
        out[kN + i + kN * c] = s;
      }
    return out;
  }
  template <class T>
  std::array<T, kMaxGuards> guards(const T& t, const std::array<T, kDim>& y) const {
    return sys->guards(t, head(y));
  }
  /// The guards read x only (events::GuardsReadHead).
  static constexpr int kGuardHead = kN;
  template <class T>
  std::array<T, kMaxGuards> head_guards(const T& t, const std::array<T, kN>& x) const {
    return sys->guards(t, x);
  }
  bool admissible(int i, double t, const std::array<double, kDim>& y) const {
    if (only_guard >= 0 && (i != only_guard || !(std::abs(t - only_t) <= only_window)))
      return false;
    return sys->admissible(i, t, head(y));
  }
  /// The reset of (x, Phi): (R(x), DR(x) Phi), the linearisation of the reset alone (without the
  /// event-time term of the saltation matrix, which hybrid_monodromy adds per event; the
  /// monodromy only flows this system to its first event and never applies it).
  std::array<double, kDim> reset(int i, double t, const std::array<double, kDim>& y) const {
    using J = ceres::Jet<double, kN>;
    std::array<J, kN> xj;
    for (int n = 0; n < kN; ++n) xj[n] = J(y[n], n);
    const std::array<J, kN> rj = sys->reset(i, J(t), xj);
    std::array<double, kDim> out;
    for (int r = 0; r < kN; ++r) out[r] = rj[r].a;
    for (int c = 0; c < kN; ++c)
      for (int r = 0; r < kN; ++r) {
        double v = 0.0;
        for (int l = 0; l < kN; ++l) v += rj[r].v[l] * y[kN + l + kN * c];
        out[kN + r + kN * c] = v;
      }
    return out;
  }
};

/// Fills the linearisation of event e at e.x_minus (guard i); false when not transversal.
template <class Sys>
bool linearise_event(const Sys& sys, int i, HybridEvent<Sys::kDim>& e) {
  constexpr int N = Sys::kDim;
  using J = ceres::Jet<double, N>;
  std::array<J, N> xj;
  for (int n = 0; n < N; ++n) xj[n] = J(e.x_minus[n], n);
  const auto rj = sys.reset(i, J(e.t), xj);
  const auto gj = sys.guards(J(e.t), xj)[i];
  for (int r = 0; r < N; ++r) {
    e.x_plus[r] = rj[r].a;
    for (int c = 0; c < N; ++c) e.DR(r, c) = rj[r].v[c];
    e.grad_g[r] = gj.v[r];
  }
  const auto fm = sys.rhs(e.t, e.x_minus);
  const auto fp = sys.rhs(e.t, e.x_plus);
  for (int r = 0; r < N; ++r) {
    e.f_minus[r] = fm[r];
    e.f_plus[r] = fp[r];
  }
  e.gdot = e.grad_g.dot(e.f_minus);
  // The one grazing test (event_rules.h, kGrazingTol); the guards here do not depend on t.
  if (!events::is_transversal(e.gdot, e.grad_g.norm() * e.f_minus.norm())) return false;
  const MatN<N> fn = e.f_minus * e.grad_g.transpose() / e.gdot;
  e.Pi = MatN<N>::Identity() - fn;
  e.S = e.DR + (e.f_plus - e.DR * e.f_minus) * e.grad_g.transpose() / e.gdot;
  return true;
}

/// Two lanes' times of one event agree within this [s]: 1e4 tol (at least 1e-9) times max(1, the
/// flow's duration), tol the larger of the integrators' rtol and atol. Far above their
/// integration errors (about 1e-12 s at the default 1e-13), far below the time between two
/// crossings of one guard.
inline double lane_time_window(double tol, double duration) {
  return std::max(1e-9, 1e4 * tol) * std::max(1.0, std::abs(duration));
}

}  // namespace detail

/// See the top of this header. Throws swc::InvalidArgument for bad options, k < 1, a guard that
/// is not a reset guard or a non-finite x0; a failing orbit is reported in the status.
template <class Sys>
MonodromyResult<Sys::kDim> hybrid_monodromy(const Sys& sys, const std::array<double, Sys::kDim>& x0,
                                            int guard, int k, const MapOptions& opt) {
  constexpr int N = Sys::kDim;
  opt.validate();
  require(k >= 1, "k", k, "k >= 1 events");
  require(guard >= 0 && guard < sys.num_guards(), "guard", guard, "a guard index of the system");
  require(sys.guard(guard).action == GuardAction::Reset, "guard", guard, "a reset guard");
  for (int n = 0; n < N; ++n) require_finite("x0[" + std::to_string(n) + "]", x0[n]);
  MonodromyResult<N> out;
  HybridEvent<N> e0;
  e0.x_minus = x0;
  const double g0 = sys.guards(0.0, x0)[guard];
  if (!(std::abs(g0) <= 1e-8)) {
    out.status = MonodromyStatus::NotOnGuard;
    out.message = "monodromy: x0 is not on guard " + sys.guard(guard).name +
                  " (g = " + format_double(g0) + ", expected |g| <= 1e-8)";
    return out;
  }
  if (!detail::linearise_event(sys, guard, e0)) {
    out.status = MonodromyStatus::Grazing;
    out.message = "monodromy: the orbit grazes guard " + sys.guard(guard).name + " at x0";
    return out;
  }
  out.events.push_back(e0);
  detail::Variational<Sys> var{&sys};
  constexpr int NA = detail::Variational<Sys>::kDim;
  for (int j = 1; j <= k; ++j) {
    const HybridEvent<N>& prev = out.events.back();
    std::array<double, NA> y{};
    for (int n = 0; n < N; ++n) {
      y[n] = prev.x_plus[n];
      y[N + n + N * n] = 1.0;
    }
    var.only_guard = -1;
    auto ev = flow_to_event(var, prev.t, y, std::optional<int>(guard), opt);
    out.steps += ev.steps;
    // The state flow's event from the same start (see "Events are the state flow's" above).
    const auto es = flow_to_event(sys, prev.t, prev.x_plus, std::optional<int>(guard), opt);
    const double window = detail::lane_time_window(std::max(opt.rtol, opt.atol), es.t - prev.t);
    const auto same = [&](const auto& e) {
      return e.status == es.status && e.guard == es.guard && std::abs(e.t - es.t) <= window;
    };
    if (!same(ev) && es.ok() && es.guard == guard) {
      var.only_guard = guard;
      var.only_t = es.t;
      var.only_window = window;
      ev = flow_to_event(var, prev.t, y, std::optional<int>(guard), opt);
      out.steps += ev.steps;
      ++out.retried_segments;
      if (!same(ev)) {
        out.status = MonodromyStatus::LaneMismatch;
        out.message = "monodromy: the variational lane cannot take the event of guard " +
                      sys.guard(guard).name + " at t = " + format_double(es.t) +
                      " of the state flow (segment " + std::to_string(j) + " of " +
                      std::to_string(k) + ")";
        return out;
      }
    }
    // A segment that does not end on `guard`: the failure as the section map reports it.
    const auto section_failure = [&](const auto& e) {
      out.status = MonodromyStatus::SectionFailure;
      out.section_status = e.ok() ? SectionStatus::OtherGuard : e.status;
      out.message = e.ok() ? "monodromy: guard " + sys.guard(e.guard).name + " fired instead of " +
                                 sys.guard(guard).name
                           : e.message;
      out.message += " (segment " + std::to_string(j) + " of " + std::to_string(k) + ")";
      return out;
    };
    if (!same(ev)) return section_failure(es);  // the state flow itself fails
    if (!ev.ok() || ev.guard != guard) return section_failure(ev);
    MatN<N> Phi;
    for (int c = 0; c < N; ++c)
      for (int r = 0; r < N; ++r) Phi(r, c) = ev.x[N + r + N * c];
    out.flows.push_back(Phi);
    HybridEvent<N> e;
    e.t = ev.t;
    for (int n = 0; n < N; ++n) e.x_minus[n] = ev.x[n];
    if (!detail::linearise_event(sys, guard, e)) {
      out.status = MonodromyStatus::Grazing;
      out.message = "monodromy: the orbit grazes guard " + sys.guard(guard).name + " at event " +
                    std::to_string(j);
      return out;
    }
    out.events.push_back(e);
  }
  out.period = out.events.back().t;
  double c2 = 0.0;
  for (int n = 0; n < N; ++n) c2 += square(out.events.back().x_minus[n] - x0[n]);
  out.closure = std::sqrt(c2);
  out.ok = true;
  out.status = MonodromyStatus::Ok;
  return out;
}

}  // namespace swc::orbits
