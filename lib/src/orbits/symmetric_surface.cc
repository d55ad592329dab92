#include "swc/orbits/symmetric_surface.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>

#include "swc/core/bytes.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_charts.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/batch.h"
#include "swc/orbits/instances.h"
#include "swc/run/session.h"

namespace swc::orbits {

const char* to_string(SurfaceStatus s) {
  switch (s) {
    case SurfaceStatus::Converged: return "converged";
    case SurfaceStatus::ResidualAboveTol: return "residual_above_tol";
    case SurfaceStatus::ShootingFailure: return "shooting_failure";
    case SurfaceStatus::FixRStartRising: return "fixR_start_rising";
    case SurfaceStatus::FixRStrideFailure: return "fixR_stride_failure";
    case SurfaceStatus::FixRNotSymmetric: return "fixR_not_symmetric";
    case SurfaceStatus::FixRFell: return "fixR_fell";
    case SurfaceStatus::FixRNoTouchdown: return "fixR_no_touchdown";
    case SurfaceStatus::NoFixRSamples: return "no_fixR_samples";
    case SurfaceStatus::NoFixRSamplesNearQ1: return "no_fixR_samples_near_q1";
  }
  return "unknown";
}

std::string shooting_status_text(FixedPointStatus status, SectionStatus map_status) {
  switch (status) {
    case FixedPointStatus::MapFailureAtStart:
      return std::string("section_") + to_string(map_status);
    case FixedPointStatus::MapFailureAtSolution:
      return std::string("section_") + to_string(map_status) + "_at_solution";
    default: return to_string(status);
  }
}

std::string SurfacePoint::status_text() const {
  switch (status) {
    case SurfaceStatus::ShootingFailure: return shooting_status_text(shooting_status, map_status);
    case SurfaceStatus::FixRStrideFailure:
      return std::string("fixR_section_") + to_string(map_status);
    default: return to_string(status);
  }
}

namespace {
/// Every field of a point (a SurfacePoint or a const one), in one order, for encode and decode
/// alike. std::complex<double> is array-compatible with double[2] (C++ [complex.numbers]): the
/// multipliers' parts are copied as they are, without arithmetic.
template <class Point, class F>
void point_fields(Point& p, F&& f) {
  f(p.z);
  f(p.period);
  f(p.H0);
  f(p.family);
  f(p.residual);
  f(p.method);
  f(p.status);
  f(p.shooting_status);
  f(p.map_status);
  f(p.converged);
  f(p.iterations);
  f(p.jacobian_rank);
  f(p.column);
  f(p.route_difference);
  f(p.w_p);
  f(p.floquet_status);
  f(p.floquet_cause);
  using D = std::conditional_t<std::is_const_v<Point>, const double, double>;
  for (auto& l : p.lambda) {
    auto& parts = reinterpret_cast<D(&)[2]>(l);
    f(parts[0]);
    f(parts[1]);
  }
  f(p.classification);
  f(p.certificate);
}
}  // namespace

void encode(ByteWriter& w, const SurfacePoint& p) {
  point_fields(p, [&](const auto& x) { w.put(x); });
}

SurfacePoint decode_surface_point(ByteReader& r) {
  SurfacePoint p;
  point_fields(p, [&](auto& x) { r.get(x); });
  return p;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double norm2(const State4<double>& a, const State4<double>& b) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s);
}

double energy_of(const CompassParams& P, const State4<double>& z) {
  return compass::energy(P, compass::to_velocity(P, z));
}

/// The passive compass (controller None) with the reset `reset` at touchdown (guard 0): its
/// return map of guard 0 is F∘R for ResetKind::Ideal, F for ResetKind::None.
CompassSystem passive_compass(const CompassParams& P, ResetKind reset) {
  CompassSystemConfig cfg;
  cfg.model = P;
  cfg.controller = ControllerKind::None;
  cfg.reset = reset;
  return CompassSystem(cfg);
}

/// The return map of guard 0 of sys in the canonical chart, z -> to_canonical(P(to_velocity(z)))
/// (*z_out, written when ok), with the map's status and flow time.
SectionResult<double, 4> canonical_map(const CompassSystem& sys, const State4<double>& z,
                                       const MapOptions& map, State4<double>* z_out) {
  return chart_map(sys, CompassCanonicalChart{}, z, 0, 1, map, z_out);
}

/// Fills a fixR point from its touchdown state z (canonical) and half time: residual by the
/// return map F∘R (fr: the passive compass with the ideal reset R), status.
void finish_fixr(const CompassSystem& fr, const MapOptions& map, double residual_tol,
                 SurfacePoint& pt) {
  State4<double> z_end;
  const SectionResult<double, 4> r = canonical_map(fr, pt.z, map, &z_end);
  if (!r.ok()) {
    pt.status = SurfaceStatus::FixRStrideFailure;
    pt.map_status = r.status;
    pt.residual = std::numeric_limits<double>::infinity();
    return;
  }
  pt.residual = norm2(z_end, pt.z);
  pt.period = r.period;
  pt.H0 = energy_of(fr.model(), pt.z);
  pt.family = pt.z[3];
  pt.converged = pt.residual <= residual_tol;
  pt.status = pt.converged ? SurfaceStatus::Converged : SurfaceStatus::ResidualAboveTol;
}

SurfacePoint failed_point(const char* method, SurfaceStatus status,
                          SectionStatus map_status = SectionStatus::Ok) {
  SurfacePoint p;
  p.method = method;
  p.status = status;
  p.map_status = map_status;
  p.z = {kNaN, kNaN, kNaN, kNaN};
  p.residual = p.period = p.H0 = kNaN;
  return p;
}

/// Nearest Fix(R) points to (q1, p2) and a least-squares plane p1(q1, p2) through them.
struct GuessModel {
  std::vector<const SurfacePoint*> pts;
  double sq = 1.0, sp = 1.0;  // distance scales

  double plane(double q1, double p2) const {
    constexpr int K = 10;
    std::vector<std::pair<double, const SurfacePoint*>> d;
    d.reserve(pts.size());
    for (const SurfacePoint* p : pts) {
      const double a = (p->z[0] - q1) / sq, b = (p->z[3] - p2) / sp;
      d.emplace_back(a * a + b * b, p);
    }
    if (d.empty()) return kNaN;
    const std::size_t k = std::min<std::size_t>(K, d.size());
    std::partial_sort(d.begin(), d.begin() + static_cast<long>(k), d.end(),
                      [](const auto& x, const auto& y) { return x.first < y.first; });
    if (k < 3) return d[0].second->z[2];
    Eigen::MatrixXd A(static_cast<long>(k), 3);
    Eigen::VectorXd y(static_cast<long>(k));
    for (std::size_t i = 0; i < k; ++i) {
      const SurfacePoint* p = d[i].second;
      A(static_cast<long>(i), 0) = 1.0;
      A(static_cast<long>(i), 1) = (p->z[0] - q1) / sq;
      A(static_cast<long>(i), 2) = (p->z[3] - p2) / sp;
      y(static_cast<long>(i)) = p->z[2];
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const auto& s = svd.singularValues();
    if (!(s[2] > 1e-6 * s[0])) return d[0].second->z[2];
    const Eigen::VectorXd c = svd.solve(y);
    return std::isfinite(c[0]) ? c[0] : d[0].second->z[2];
  }
};

SurfacePoint shoot(const CompassParams& P, double q1, double p2, double guess,
                   const FixedPointOptions& o) {
  const FixedPointSummary<4> s = symmetric_fixed_point(P, q1, p2, guess, o);
  SurfacePoint pt;
  pt.method = "shooting";
  pt.z = s.x;
  pt.period = s.period;
  pt.H0 = std::isfinite(s.residual) ? energy_of(P, s.x) : kNaN;
  pt.family = p2;
  pt.residual = s.residual;
  if (s.status == FixedPointStatus::Converged || s.status == FixedPointStatus::ResidualAboveTol) {
    pt.status = s.status == FixedPointStatus::Converged ? SurfaceStatus::Converged
                                                        : SurfaceStatus::ResidualAboveTol;
  } else {
    pt.status = SurfaceStatus::ShootingFailure;
    pt.shooting_status = s.status;
    pt.map_status = s.map_status;
  }
  pt.converged = s.converged();
  pt.iterations = s.iterations;
  pt.jacobian_rank = s.jacobian_rank;
  return pt;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void encode_point(ByteWriter& w, const SurfacePoint& p) {
  encode(w, p);
}

void encode_column(ByteWriter& w, const std::vector<SurfacePoint>& col) {
  w.put(static_cast<std::uint64_t>(col.size()));
  for (const SurfacePoint& p : col) encode(w, p);
}

std::vector<SurfacePoint> decode_column(ByteReader& r) {
  const auto n = r.get<std::uint64_t>();
  if (n > r.remaining()) throw std::runtime_error("truncated bytes: column length beyond end");
  std::vector<SurfacePoint> col;
  col.reserve(static_cast<std::size_t>(n));
  for (std::uint64_t i = 0; i < n; ++i) col.push_back(decode_surface_point(r));
  return col;
}

}  // namespace

std::string SurfaceOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const std::string& expected) {
    return std::string(name) + " = " + format_double(v) + ": expected " + expected;
  };
  if (!(scan_qd1_min < scan_qd1_max) || !std::isfinite(scan_qd1_min) ||
      !std::isfinite(scan_qd1_max))
    return bad("scan_qd1_max", scan_qd1_max, "finite, > scan_qd1_min");
  if (!(scan_qd2_min < scan_qd2_max) || !std::isfinite(scan_qd2_min) ||
      !std::isfinite(scan_qd2_max))
    return bad("scan_qd2_max", scan_qd2_max, "finite, > scan_qd2_min");
  if (scan_n1 < 2) return bad("scan_n1", scan_n1, ">= 2");
  if (scan_n2 < 2) return bad("scan_n2", scan_n2, ">= 2");
  if (n_q1 < 1) return bad("n_q1", n_q1, ">= 1");
  if (n_family < 1) return bad("n_family", n_family, ">= 1");
  if (!std::isfinite(q1_min) || !std::isfinite(q1_max) || q1_min < 0.0 || q1_max < q1_min ||
      q1_max >= std::numbers::pi / 2)
    return bad("q1_max", q1_max, "0 <= q1_min <= q1_max < pi/2 (both 0: automatic)");
  if (!(edge_margin >= 0.0 && edge_margin < 0.5))
    return bad("edge_margin", edge_margin, "0 <= edge_margin < 0.5");
  if (n_cross_checks < 0) return bad("n_cross_checks", n_cross_checks, ">= 0");
  if (!(static_cast<double>(n_q1) * n_family <= kMaxGridPoints))
    return bad("n_family", n_family,
               "n_q1 x n_family <= 1e7 grid points (n_q1 = " + std::to_string(n_q1) + ")");
  if (!(static_cast<double>(scan_n1) * scan_n2 <= kMaxGridPoints))
    return bad("scan_n2", scan_n2,
               "scan_n1 x scan_n2 <= 1e7 scan points (scan_n1 = " + std::to_string(scan_n1) + ")");
  if (n_cross_checks > kMaxGridPoints) return bad("n_cross_checks", n_cross_checks, "<= 1e7");
  for (const auto& [name, v] : {std::pair{"scan_block", scan_block},
                                {"grid_block", grid_block},
                                {"floquet_block", floquet_block},
                                {"cross_block", cross_block}})
    if (v < 1) return bad(name, v, ">= 1");
  if (const std::string t = threads_invalid_reason(threads); !t.empty()) return t;
  const std::string s = shooting.invalid_reason(4);
  if (!s.empty()) return "shooting." + s;
  if (multipliers) {
    const std::string f = floquet.invalid_reason();
    if (!f.empty()) return "floquet." + f;
  }
  return {};
}

void SurfaceOptions::validate() const {
  const std::string why = invalid_reason();
  if (!why.empty()) throw InvalidArgument("SurfaceOptions: " + why);
}

FixedPointSummary<4> symmetric_fixed_point(const CompassParams& P, double q1, double p2,
                                           double p1_guess, const FixedPointOptions& opt) {
  require_finite("q1", q1);
  require_finite("p2", p2);
  require_finite("p1_guess", p1_guess);
  FixedPointOptions o = opt;
  o.k = 1;
  o.fixed = {0, 1, 3};
  const double s2 = 2.0 * P.slope;
  return return_map_fixed_point(passive_compass(P, ResetKind::Ideal), {q1, s2 - q1, p1_guess, p2},
                                0, o, CompassCanonicalChart{});
}

SurfacePoint fixr_point(const CompassParams& P, const std::array<double, 2>& p,
                        const MapOptions& map, double residual_tol) {
  const State4<double> w{0.0, 0.0, p[0], p[1]};
  const State4<double> xw = compass::to_velocity(P, w);
  if (!(xw[2] + xw[3] < 0.0)) return failed_point("fixR", SurfaceStatus::FixRStartRising);
  SurfacePoint pt;
  const SectionResult<double, 4> a =
      canonical_map(passive_compass(P, ResetKind::None), w, map, &pt.z);
  if (!a.ok()) return failed_point("fixR", SurfaceStatus::FixRStrideFailure, a.status);
  pt.method = "fixR";
  pt.w_p = p;
  finish_fixr(passive_compass(P, ResetKind::Ideal), map, residual_tol, pt);
  if (std::isfinite(pt.period) && std::abs(pt.period - 2.0 * a.period) > 1e-8) {
    pt.converged = false;
    pt.status = SurfaceStatus::FixRNotSymmetric;
  }
  return pt;
}

std::vector<SurfacePoint> fixr_points(const CompassParams& P,
                                      const std::vector<std::array<double, 2>>& p,
                                      const MapOptions& map, double residual_tol, int threads,
                                      int block) {
  require(block >= 1, "block", block, ">= 1");
  const CompassSystem sys = passive_compass(P, ResetKind::Ideal);
  BatchOptions bo;
  bo.threads = threads;
  bo.keep_messages = false;
  IntegratorOptions& io = bo.integrator;
  io.t_end = std::min(3.0 * map.t_max, 8.0);
  io.rtol = map.rtol;
  io.atol = map.atol;
  io.max_events = 1;  // the touchdown, R, and one more stride: ends at the second touchdown
  io.record_trajectory = false;
  io.record_events = true;
  io.event_time_tol = 1e-13;

  struct Landing {
    bool ok = false;
    SurfaceStatus why = SurfaceStatus::Converged;
    State4<double> x{};
    double t = 0.0;
  };
  const auto classify = [](std::size_t, const HybridRunResult<4>& r) {
    Landing l;
    if (r.events.size() != 1 || r.events[0].guard != 0) {
      l.why = r.termination == Termination::Fell ? SurfaceStatus::FixRFell
                                                 : SurfaceStatus::FixRNoTouchdown;
      return l;
    }
    if (r.termination != Termination::MaxEvents) {
      l.why = SurfaceStatus::FixRNotSymmetric;  // no second touchdown after R
      return l;
    }
    const auto& e = r.events[0];
    double d = std::abs(r.t_final - 3.0 * e.t);
    for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(r.x_final[k] - e.x_minus[k]));
    if (!(d <= 1e-7)) {
      l.why = SurfaceStatus::FixRNotSymmetric;  // the stride after R ends elsewhere
      return l;
    }
    l.ok = true;
    l.x = e.x_minus;
    l.t = e.t;
    return l;
  };
  // Starts [b, e): the batched flows, then the return map F∘R from each landing (all threads).
  const auto compute = [&](std::size_t b, std::size_t e) {
    const std::span<const std::array<double, 2>> ps(p.data() + b, e - b);
    std::vector<SurfacePoint> out(ps.size());
    std::vector<std::array<double, 4>> x0;
    std::vector<std::size_t> idx;  // the flowed starts, indices into ps
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const State4<double> xw =
          compass::to_velocity(P, State4<double>{0.0, 0.0, ps[i][0], ps[i][1]});
      if (!(xw[2] + xw[3] < 0.0)) {
        out[i] = failed_point("fixR", SurfaceStatus::FixRStartRising);
        out[i].w_p = ps[i];
        continue;
      }
      x0.push_back(xw);
      idx.push_back(i);
    }
    const auto res =
        integrate_batch(sys, 0.0, std::span<const std::array<double, 4>>(x0), bo, classify);
    parallel_for(idx.size(), threads, [&](std::size_t j, int) {
      const std::size_t i = idx[j];
      const Landing& l = res.classes[j];
      if (!l.ok) {
        out[i] = failed_point("fixR", l.why);
        out[i].w_p = ps[i];
        return;
      }
      SurfacePoint pt;
      pt.method = "fixR";
      pt.w_p = ps[i];
      pt.z = compass::to_canonical(P, l.x);
      finish_fixr(sys, map, residual_tol, pt);
      if (pt.converged && std::abs(pt.period - 2.0 * l.t) > 1e-8) {
        pt.converged = false;
        pt.status = SurfaceStatus::FixRNotSymmetric;
      }
      out[i] = pt;
    });
    return out;
  };
  return run::map_items<SurfacePoint>("Fix(R) starts", p.size(), static_cast<std::size_t>(block),
                                      compute, encode_point, decode_surface_point);
}

SurfaceResult symmetric_surface(const CompassParams& P, const SurfaceOptions& opt) {
  P.validate();
  opt.validate();
  if (P.slope != 0.0)
    throw InvalidArgument("slope = " + format_double(P.slope) +
                          ": expected 0 (R is a reversing symmetry only on level ground)");
  SurfaceResult out;
  out.threads = resolve_threads(opt.threads);
  const double tol = opt.shooting.residual_tol;
  const MapOptions& map = opt.shooting.map;

  // 1. The Fix(R) scan.
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::array<double, 2>> starts;
  for (int i = 0; i < opt.scan_n1; ++i)
    for (int j = 0; j < opt.scan_n2; ++j) {
      const double qd1 =
          opt.scan_qd1_min + (opt.scan_qd1_max - opt.scan_qd1_min) * i / (opt.scan_n1 - 1);
      const double qd2 =
          opt.scan_qd2_min + (opt.scan_qd2_max - opt.scan_qd2_min) * j / (opt.scan_n2 - 1);
      if (!(qd1 + qd2 < 0.0)) continue;
      const State4<double> z = compass::to_canonical(P, State4<double>{0.0, 0.0, qd1, qd2});
      starts.push_back({z[2], z[3]});
    }
  const std::vector<SurfacePoint> scan =
      fixr_points(P, starts, map, tol, opt.threads, opt.scan_block);
  out.scan_points = static_cast<int>(scan.size());
  GuessModel gm;
  double q_lo = std::numeric_limits<double>::infinity(), q_hi = -q_lo;
  double p_lo = q_lo, p_hi = -q_lo;
  for (const SurfacePoint& s : scan) {
    if (!s.converged) continue;
    gm.pts.push_back(&s);
    q_lo = std::min(q_lo, s.z[0]);
    q_hi = std::max(q_hi, s.z[0]);
    p_lo = std::min(p_lo, s.z[3]);
    p_hi = std::max(p_hi, s.z[3]);
  }
  out.scan_valid = static_cast<int>(gm.pts.size());
  out.seconds_scan = seconds_since(t0);
  if (gm.pts.empty()) {
    out.scan_q1_min = out.scan_q1_max = kNaN;
    for (int c = 0; c < opt.n_q1; ++c)
      for (int i = 0; i < opt.n_family; ++i) {
        out.grid.push_back(failed_point("shooting", SurfaceStatus::NoFixRSamples));
        out.grid.back().column = c;
      }
    return out;
  }
  out.scan_q1_min = q_lo;
  out.scan_q1_max = q_hi;
  gm.sq = std::max(q_hi - q_lo, 1e-3);
  gm.sp = std::max(p_hi - p_lo, 1e-3);

  // 2. The grid: one item per column (its solves continue from each other).
  t0 = std::chrono::steady_clock::now();
  const bool automatic = opt.q1_min == 0.0 && opt.q1_max == 0.0;
  const double g_lo = automatic ? q_lo : opt.q1_min, g_hi = automatic ? q_hi : opt.q1_max;
  const double dq = (g_hi - g_lo) / opt.n_q1;
  const auto column = [&](std::size_t c) {
    const double q1 = automatic
                          ? g_lo + (static_cast<double>(c) + 0.5) * dq
                          : (opt.n_q1 == 1 ? g_lo : g_lo + (g_hi - g_lo) * c / (opt.n_q1 - 1));
    std::vector<SurfacePoint> col(static_cast<std::size_t>(opt.n_family));
    // The column's family range from the scan points near q1.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double width : {0.5, 1.0, 2.0}) {
      const double half = std::max(width * std::abs(dq), 1e-3);
      int n = 0;
      for (const SurfacePoint* s : gm.pts)
        if (std::abs(s->z[0] - q1) <= half) {
          lo = std::min(lo, s->z[3]);
          hi = std::max(hi, s->z[3]);
          ++n;
        }
      if (n >= 3) break;
    }
    if (!(hi >= lo)) {
      for (int i = 0; i < opt.n_family; ++i) {
        col[i] = failed_point("shooting", SurfaceStatus::NoFixRSamplesNearQ1);
        col[i].z[0] = q1;
        col[i].z[1] = -q1;
        col[i].column = static_cast<int>(c);
      }
      return col;
    }
    const double a = lo + opt.edge_margin * (hi - lo), b = hi - opt.edge_margin * (hi - lo);
    for (int i = 0; i < opt.n_family; ++i) {
      const double p2 = opt.n_family == 1 ? 0.5 * (a + b) : a + (b - a) * i / (opt.n_family - 1);
      const double plane = gm.plane(q1, p2);
      double guess = plane;
      if (i >= 2 && col[i - 1].converged && col[i - 2].converged) {
        guess = 2.0 * col[i - 1].z[2] - col[i - 2].z[2];
      } else if (i >= 1 && col[i - 1].converged) {
        guess = col[i - 1].z[2] + (plane - gm.plane(q1, col[i - 1].family));
      }
      SurfacePoint pt = shoot(P, q1, p2, guess, opt.shooting);
      if (!pt.converged && guess != plane) {
        SurfacePoint retry = shoot(P, q1, p2, plane, opt.shooting);
        if (retry.converged || !(retry.residual >= pt.residual)) pt = retry;
      }
      pt.column = static_cast<int>(c);
      col[i] = pt;
    }
    return col;
  };
  const std::vector<std::vector<SurfacePoint>> columns = run::map_items<std::vector<SurfacePoint>>(
      "grid columns", static_cast<std::size_t>(opt.n_q1), static_cast<std::size_t>(opt.grid_block),
      [&](std::size_t b, std::size_t e) {
        std::vector<std::vector<SurfacePoint>> v(e - b);
        parallel_for(e - b, opt.threads, [&](std::size_t k, int) { v[k] = column(b + k); });
        return v;
      },
      encode_column, decode_column);
  out.grid.reserve(static_cast<std::size_t>(opt.n_q1) * opt.n_family);
  for (const std::vector<SurfacePoint>& col : columns) {
    if (col.size() != static_cast<std::size_t>(opt.n_family))
      throw std::logic_error("symmetric_surface: a grid column of the wrong length");
    out.grid.insert(out.grid.end(), col.begin(), col.end());
  }
  out.seconds_grid = seconds_since(t0);
  out.grid_q1_min = std::numeric_limits<double>::infinity();
  out.grid_q1_max = -out.grid_q1_min;
  for (const SurfacePoint& s : out.grid) {
    if (!s.converged) continue;
    ++out.grid_converged;
    if (s.jacobian_rank == 1) ++out.grid_rank_one;
    out.max_residual = std::max(out.max_residual, s.residual);
    out.grid_q1_min = std::min(out.grid_q1_min, s.z[0]);
    out.grid_q1_max = std::max(out.grid_q1_max, s.z[0]);
  }
  if (out.grid_converged == 0) out.grid_q1_min = out.grid_q1_max = kNaN;

  // 2b. Multipliers of the converged grid points.
  if (opt.multipliers) {
    const auto t1 = std::chrono::steady_clock::now();
    const CompassSystem fr = passive_compass(P, ResetKind::Ideal);
    FloquetOptions fo = opt.floquet;
    fo.map = map;
    fo.closure_tol = std::max(fo.closure_tol, 10.0 * opt.shooting.residual_tol);
    std::vector<std::size_t> todo;  // the converged grid points
    for (std::size_t j = 0; j < out.grid.size(); ++j)
      if (out.grid[j].converged) todo.push_back(j);
    const std::vector<SurfacePoint> analysed = run::map_items<SurfacePoint>(
        "multipliers", todo.size(), static_cast<std::size_t>(opt.floquet_block),
        [&](std::size_t b, std::size_t e) {
          std::vector<SurfacePoint> v(e - b);
          parallel_for(e - b, opt.threads, [&](std::size_t k, int) {
            SurfacePoint s = out.grid[todo[b + k]];
            const FloquetResult f = return_map_floquet(fr, s.z, 0, 1, fo, CompassCanonicalChart{});
            s.floquet_status = f.status;
            s.floquet_cause = f.cause;
            if (f.ok) {
              int n = 0;
              for (int i = 0; i < static_cast<int>(f.multipliers.size()) && n < 3; ++i)
                if (i != f.trivial_index) s.lambda[n++] = f.multipliers[i];
              s.classification = f.classification;
              s.certificate = f.certificate;
            }
            v[k] = std::move(s);
          });
          return v;
        },
        encode_point, decode_surface_point);
    for (std::size_t k = 0; k < todo.size(); ++k) out.grid[todo[k]] = analysed[k];
    for (const SurfacePoint& s : out.grid) {
      if (s.floquet_status != FloquetStatus::Ok) continue;
      ++out.floquet_ok;
      if (s.classification == FloquetClass::Elliptic)
        ++out.n_elliptic;
      else if (s.classification == FloquetClass::Parabolic)
        ++out.n_parabolic;
      else if (s.classification == FloquetClass::Hyperbolic)
        ++out.n_hyperbolic;
      else
        ++out.n_other_class;
      bool inside = false;
      for (const auto& l : s.lambda) {
        out.max_unit_defect = std::max(out.max_unit_defect, std::abs(std::abs(l) - 1.0));
        if (std::abs(l) < 1.0 - fo.unit_tol) inside = true;
      }
      if (inside) ++out.n_inside;
      out.max_certificate = std::max(out.max_certificate, s.certificate);
    }
    out.seconds_floquet = seconds_since(t1);
  }

  // 3. Cross-checks: Fix(R) points solved again by shooting.
  const std::size_t n_cc =
      std::min<std::size_t>(static_cast<std::size_t>(opt.n_cross_checks), gm.pts.size());
  const auto fixr_of = [&](std::size_t k) -> const SurfacePoint& {
    return *gm.pts[n_cc == 1 ? 0 : k * (gm.pts.size() - 1) / (n_cc - 1)];
  };
  out.cross_shoot = run::map_items<SurfacePoint>(
      "cross-checks", n_cc, static_cast<std::size_t>(opt.cross_block),
      [&](std::size_t b, std::size_t e) {
        std::vector<SurfacePoint> v(e - b);
        parallel_for(e - b, opt.threads, [&](std::size_t i, int) {
          const SurfacePoint& f = fixr_of(b + i);
          SurfacePoint s = shoot(P, f.z[0], f.z[3], f.z[2] + 1e-3, opt.shooting);
          s.route_difference = s.converged ? norm2(s.z, f.z) : -1.0;
          v[i] = std::move(s);
        });
        return v;
      },
      encode_point, decode_surface_point);
  out.fixr.reserve(n_cc);
  for (std::size_t k = 0; k < n_cc; ++k) {
    out.fixr.push_back(fixr_of(k));
    out.fixr.back().route_difference = out.cross_shoot[k].route_difference;
  }
  for (const SurfacePoint& s : out.cross_shoot)
    if (s.converged) {
      ++out.cross_converged;
      out.max_route_difference = std::max(out.max_route_difference, s.route_difference);
    }
  return out;
}

}  // namespace swc::orbits
