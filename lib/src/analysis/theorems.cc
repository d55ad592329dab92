#include "swc/analysis/theorems.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "swc/core/bytes.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/validate.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/reduced_system.h"
#include "swc/integrate/batch.h"
#include "swc/run/session.h"

namespace swc::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double one_minus_cos(double q) {
  const double s = std::sin(0.5 * q);
  return 2.0 * s * s;
}

/// Gauss–Legendre nodes and weights on [-1, 1] (Newton on P_n).
struct GaussLegendre {
  static constexpr int kN = 16;
  std::array<double, kN> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < kN; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (kN + 0.5));
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= kN; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kN * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
  double on(const std::function<double(double)>& f, double a, double b) const {
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double s = 0.0;
    for (int i = 0; i < kN; ++i) s += w[i] * f(c + h * x[i]);
    return s * h;
  }
};

const GaussLegendre& gauss() {
  static const GaussLegendre g;
  return g;
}

/// Adaptive Gauss–Legendre: a panel is accepted when its two halves agree with it to rel_tol.
double integrate(const std::function<double(double)>& f, double a, double b, double whole,
                 double rel_tol, int depth) {
  const double m = 0.5 * (a + b);
  const double l = gauss().on(f, a, m), r = gauss().on(f, m, b);
  if (depth >= 40 || std::abs(l + r - whole) <= rel_tol * std::abs(l + r)) return l + r;
  return integrate(f, a, m, l, rel_tol, depth + 1) + integrate(f, m, b, r, rel_tol, depth + 1);
}

// ---- the return guard of Theorem 3.1 -------------------------------------------------------

/// Base with NB + 2 extra state components (zero rate): the exchange count n, the section's
/// normal w (NB components) and its offset c = w . x0. Extra guard "return": g = w . x - c,
/// Rising, terminal, admissible once n >= k. check_return takes w = sign(f_s(x0)) e_s with s the
/// component of the vector field f(x0) largest in magnitude: the section is transverse at x0, a
/// location error d in g moves every other component by at most d (|f_j / f_s| <= 1), and the
/// flow does not graze it near x0. (The section q1 = q1(0) grazes at a turning point: a sample of
/// M_i2 just above one crosses it twice within a few milliseconds, which a step's guard samples
/// can miss.)
template <class Base>
class WithReturn {
 public:
  static constexpr int NB = Base::kDim;
  static constexpr int kDim = 2 * NB + 2;
  static constexpr int kMaxGuards = Base::kMaxGuards + 1;

  WithReturn(const Base& base, int k) : base_(base), k_(k), ret_(base.num_guards()) {
    for (int i = 0; i < base.num_guards(); ++i) specs_.push_back(base.guard(i));
    specs_.push_back(
        {"return", Direction::Rising, GuardAction::Terminate, Termination::ReachedTEnd});
  }
  int num_guards() const { return ret_ + 1; }
  int return_guard() const { return ret_; }
  const GuardSpec& guard(int i) const { return specs_[i]; }

  /// The augmented start state of x0: n = 0 and the section through x0 described above.
  std::array<double, kDim> start(const std::array<double, NB>& x0) const {
    const auto f = base_.rhs(0.0, x0);
    int s = 0;
    for (int j = 1; j < NB; ++j)
      if (std::abs(f[j]) > std::abs(f[s])) s = j;
    std::array<double, kDim> z{};
    for (int j = 0; j < NB; ++j) z[j] = x0[j];
    z[NB] = 0.0;
    z[NB + 1 + s] = f[s] > 0.0 ? 1.0 : -1.0;
    z[2 * NB + 1] = z[NB + 1 + s] * x0[s];
    return z;
  }

  template <class T>
  std::array<T, kDim> rhs(const T& t, const std::array<T, kDim>& x) const {
    const auto f = base_.rhs(t, head(x));
    std::array<T, kDim> y;
    for (int i = 0; i < NB; ++i) y[i] = f[i];
    for (int i = NB; i < kDim; ++i) y[i] = T(0.0);
    return y;
  }
  template <class T>
  std::array<T, kMaxGuards> guards(const T& t, const std::array<T, kDim>& x) const {
    const auto g = base_.guards(t, head(x));
    std::array<T, kMaxGuards> y;
    for (int i = 0; i < kMaxGuards; ++i) y[i] = T(-1.0);
    for (int i = 0; i < ret_; ++i) y[i] = g[i];
    T section = -x[2 * NB + 1];
    for (int j = 0; j < NB; ++j) section += x[NB + 1 + j] * x[j];
    y[ret_] = section;
    return y;
  }
  bool admissible(int i, double t, const std::array<double, kDim>& x) const {
    if (i == ret_) return x[NB] >= k_ - 0.5;
    return base_.admissible(i, t, head(x));
  }
  template <class T>
  std::array<T, kDim> reset(int i, const T& t, const std::array<T, kDim>& x) const {
    const auto r = base_.reset(i, t, head(x));
    std::array<T, kDim> y = x;
    for (int j = 0; j < NB; ++j) y[j] = r[j];
    y[NB] = x[NB] + T(1.0);
    return y;
  }

 private:
  template <class T>
  static std::array<T, NB> head(const std::array<T, kDim>& x) {
    std::array<T, NB> h;
    for (int i = 0; i < NB; ++i) h[i] = x[i];
    return h;
  }
  Base base_;
  int k_, ret_;
  std::vector<GuardSpec> specs_;
};

// ---- models --------------------------------------------------------------------------------

/// What a check needs to know of a model: its state from (q, p_c), p_c and H_c of a state, L+.
struct ReducedModel {
  static constexpr int N = 2;
  reduced::ReducedParams R;
  std::array<double, 2> lift(double q, double p) const { return {q, p}; }
  double pc(const std::array<double, 2>& x) const { return x[1]; }
  double hc(const std::array<double, 2>& x) const { return reduced::hamiltonian(R, x[0], x[1]); }
  double distance_to_lplus(const std::array<double, 2>& x, double qbar) const {
    const double dq = std::min(std::abs(x[0] - qbar), std::abs(x[0] + qbar));
    return std::max(dq, std::abs(x[1]));
  }
};

struct FullModel {
  static constexpr int N = 4;
  CompassParams P;
  reduced::ReducedParams R;
  std::array<double, 4> lift(double q, double p) const { return reduced::lift(P, q, p); }
  double pc(const std::array<double, 4>& x) const { return compass::reduced_momentum(P, x); }
  double hc(const std::array<double, 4>& x) const { return compass::controlled_energy(P, x); }
  double distance_to_lplus(const std::array<double, 4>& x, double qbar) const {
    double best = std::numeric_limits<double>::infinity();
    for (const double s : {1.0, -1.0}) {
      const double d = std::max(
          {std::abs(x[0] - s * qbar), std::abs(x[1] + s * qbar), std::abs(x[2]), std::abs(x[3])});
      best = std::min(best, d);
    }
    return best;
  }
};

// ---- sampling --------------------------------------------------------------------------------

struct Sample {
  double q, p;
};

/// Random states of M_i1 (walk = true) or M_i2, away from the boundaries (TheoremOptions::margin):
/// q uniform in (-qbar, qbar), H_c uniform in the allowed band, sign of p uniform; states closer
/// to a turning point than the margin are drawn again.
std::vector<Sample> draw(const TheoremOptions& o, const reduced::ReducedParams& R, bool walk,
                         std::mt19937_64& rng) {
  const double G = R.G, dH = G * one_minus_cos(o.qbar);
  const double p_min = o.margin * std::sqrt(2.0 * R.Mc * dH);
  const double h_lo = walk ? G + o.margin * dH : G * std::cos(o.qbar) + o.margin * dH;
  const double h_hi = walk ? G + o.energy_max * dH : G - o.margin * dH;
  std::uniform_real_distribution<double> uq(-o.qbar, o.qbar), uh(h_lo, h_hi), u01(0.0, 1.0);
  std::vector<Sample> s;
  s.reserve(static_cast<std::size_t>(o.samples));
  while (static_cast<int>(s.size()) < o.samples) {
    const double q = uq(rng), h = uh(rng);
    const double k = h - G * std::cos(q);  // kinetic part
    if (!(k > 0.0)) continue;
    const double p = std::sqrt(2.0 * R.Mc * k);
    if (p < p_min) continue;
    if (std::abs(q) >= o.qbar) continue;
    s.push_back({q, u01(rng) < 0.5 ? p : -p});
  }
  return s;
}

BatchOptions batch_options(const TheoremOptions& o, bool record) {
  BatchOptions bo;
  bo.threads = o.threads;
  bo.width = o.width;
  bo.integrator.t_end = o.t_max;
  bo.integrator.rtol = o.rtol;
  bo.integrator.atol = o.atol;
  bo.integrator.record_trajectory = record;
  bo.integrator.record_events = true;
  return bo;
}

// What one sample's run is reduced to in its block, per check; fields(s, f) lists every member
// once, in one order, for put_figures and get_figures alike.
struct ReturnFigures {
  long events = 0;
  bool physical = false, returned = false;
  Termination termination = Termination::ReachedTEnd;
  double residual = kNaN;
  template <class S, class F>
  static void fields(S& s, F&& f) {
    f(s.events);
    f(s.physical);
    f(s.returned);
    f(s.termination);
    f(s.residual);
  }
};
struct DissipationFigures {
  long events = 0;
  bool physical = false;
  Termination termination = Termination::ReachedTEnd;
  double v_flat = 0.0, v_mono = 0.0, v_drop = 0.0, v_conv = kNaN;
  template <class S, class F>
  static void fields(S& s, F&& f) {
    f(s.events);
    f(s.physical);
    f(s.termination);
    f(s.v_flat);
    f(s.v_mono);
    f(s.v_drop);
    f(s.v_conv);
  }
};
struct AccumulationFigures {
  long events = 0;
  bool physical = false;
  Termination termination = Termination::ReachedTEnd;
  double err = kNaN;
  template <class S, class F>
  static void fields(S& s, F&& f) {
    f(s.events);
    f(s.physical);
    f(s.termination);
    f(s.err);
  }
};
template <class T>
void put_figures(ByteWriter& w, const T& t) {
  T::fields(t, [&](const auto& x) { w.put(x); });
}
template <class T>
T get_figures(ByteReader& r) {
  T t;
  T::fields(t, [&](auto& x) { r.get(x); });
  return t;
}

std::size_t block_of(const TheoremOptions& o) {
  return static_cast<std::size_t>(o.block);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Keeps the worst value of a check (NaN counts as worst).
void note(TheoremCheck& c, double v, std::size_t index, const std::string& where) {
  if (!c.worst.empty() && std::isnan(c.max_value)) return;  // a failed sample is already recorded
  if (c.worst.empty() || std::isnan(v) || v > c.max_value) {
    c.max_value = v;
    c.worst = fmt::format("sample={} {}", index, where);
  }
}

// ---- Theorem 3.1 -------------------------------------------------------------------------------

template <class Model, class Sys>
TheoremCheck check_return(const TheoremOptions& o, const Model& m, const Sys& sys, bool walk,
                          const std::vector<Sample>& samples, const char* model_name) {
  constexpr int N = Model::N;
  const int k = walk ? 1 : 2;
  const WithReturn<Sys> wr(sys, k);
  using Z = std::array<double, WithReturn<Sys>::kDim>;
  std::vector<Z> x0;
  for (const Sample& s : samples) x0.push_back(wr.start(m.lift(s.q, s.p)));
  TheoremCheck c;
  c.theorem = "3.1";
  c.model = model_name;
  c.claim = walk ? "M_i1_period_one_return" : "M_i2_period_two_return";
  c.tolerance = o.return_tol;
  c.samples = static_cast<int>(samples.size());
  // Per sample: the run reduced to what the claim needs (no trajectory leaves the block).
  using Figures = ReturnFigures;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Figures> fig = run::map_items<Figures>(
      fmt::format("{} {} samples", model_name, c.claim), x0.size(), block_of(o),
      [&](std::size_t b, std::size_t e) {
        const std::span<const Z> part(x0.data() + b, e - b);
        auto res = integrate_batch(
            wr, 0.0, part, batch_options(o, false),
            [&](std::size_t i, const HybridRunResult<WithReturn<Sys>::kDim>& r) {
              Figures f;
              f.events = static_cast<long>(r.events.size());
              f.physical = r.physical();
              f.termination = r.termination;
              f.returned = !r.events.empty() && r.events.back().guard == wr.return_guard();
              if (f.returned) {
                const auto& xr = r.events.back().x_minus;
                f.residual = 0.0;
                for (int j = 0; j < N; ++j)
                  f.residual = std::max(f.residual, std::abs(xr[j] - part[i][j]));
                if (std::lround(xr[N]) != k) f.residual = kNaN;  // more exchanges than claimed
              }
              return f;
            });
        return std::move(res.classes);
      },
      put_figures<Figures>, get_figures<Figures>);
  c.seconds = seconds_since(t0);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const Figures& f = fig[i];
    c.events += f.events;
    if (!f.physical) ++c.failed_runs;
    note(c, f.residual, i,
         fmt::format("q={:.17g} p_c={:.17g} events={} end={}", samples[i].q, samples[i].p, f.events,
                     f.returned ? "returned" : to_string(f.termination)));
    if (f.returned && f.residual <= o.return_tol) ++c.passed;
  }
  return c;
}

// ---- Theorem 3.2 -------------------------------------------------------------------------------

template <class Model, class Sys>
std::vector<TheoremCheck> check_dissipation(const TheoremOptions& o, const Model& m, const Sys& sys,
                                            const std::vector<Sample>& samples,
                                            const char* model_name) {
  constexpr int N = Model::N;
  std::vector<std::array<double, N>> x0;
  for (const Sample& s : samples) x0.push_back(m.lift(s.q, s.p));
  const double G = m.R.G, inv_mc = 1.0 / m.R.Mc;
  const double c2 = std::pow(std::cos(2.0 * o.qbar), 2);
  // Per sample: the recorded run reduced to the four claims' figures (no trajectory leaves the
  // block).
  using Figures = DissipationFigures;
  const auto reduce = [&](const std::array<double, N>& x, const HybridRunResult<N>& r) {
    Figures f;
    f.events = static_cast<long>(r.events.size());
    f.physical = r.physical();
    f.termination = r.termination;
    // (a) along the recorded steps; the event records come in pairs (x_minus, x_plus).
    double h_ref = m.hc(x), v_flat = 0.0;
    std::size_t e = 0;
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      if (e < r.events.size() && r.t[j] == r.events[e].t && r.x[j] == r.events[e].x_minus) {
        v_flat = std::max(v_flat, std::abs(m.hc(r.x[j]) - h_ref) / G);
        if (j + 1 < r.x.size() && r.x[j + 1] == r.events[e].x_plus) ++j;
        h_ref = m.hc(r.events[e].x_plus);
        ++e;
        continue;
      }
      v_flat = std::max(v_flat, std::abs(m.hc(r.x[j]) - h_ref) / G);
    }
    if (e != r.events.size()) v_flat = kNaN;  // the records did not contain every event
    f.v_flat = v_flat;
    // (b) at every exchange.
    double v_mono = -std::numeric_limits<double>::infinity(), v_drop = 0.0;
    for (const auto& ev : r.events) {
      const double hm = m.hc(ev.x_minus), hp = m.hc(ev.x_plus);
      v_mono = std::max(v_mono, (hp - hm) / G);
      const double km = std::pow(m.pc(ev.x_minus), 2), kp = std::pow(m.pc(ev.x_plus), 2);
      v_drop = std::max(v_drop, std::abs(kp - c2 * km) * 0.5 * inv_mc / G);
    }
    f.v_mono = v_mono;
    f.v_drop = v_drop;
    // (c) the limit set.
    if (r.termination == Termination::StoppedAtLimitSet) {
      f.v_conv = std::max(m.distance_to_lplus(r.accumulation_state, o.qbar),
                          std::abs(m.hc(r.accumulation_state) - G * std::cos(o.qbar)) / G);
    }
    return f;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Figures> fig = run::map_items<Figures>(
      fmt::format("{} Theorem 3.2 samples", model_name), x0.size(), block_of(o),
      [&](std::size_t b, std::size_t e) {
        const std::span<const std::array<double, N>> part(x0.data() + b, e - b);
        auto res = integrate_batch(
            sys, 0.0, part, batch_options(o, true),
            [&](std::size_t i, const HybridRunResult<N>& r) { return reduce(part[i], r); });
        return std::move(res.classes);
      },
      put_figures<Figures>, get_figures<Figures>);
  const double secs = seconds_since(t0);
  const auto make = [&](const char* claim, double tol) {
    TheoremCheck c;
    c.theorem = "3.2";
    c.model = model_name;
    c.claim = claim;
    c.tolerance = tol;
    c.samples = static_cast<int>(samples.size());
    c.seconds = secs;
    return c;
  };
  TheoremCheck flat = make("H_c_constant_between_exchanges", o.energy_tol);
  TheoremCheck mono = make("H_c_non_increasing_at_exchanges", o.energy_tol);
  TheoremCheck drop = make("H_c_drop_closed_form", o.energy_tol);
  TheoremCheck conv = make("converges_to_L+", o.limit_tol);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const Figures& f = fig[i];
    for (TheoremCheck* c : {&flat, &mono, &drop, &conv}) c->events += f.events;
    const bool ok_run = f.physical;
    if (!ok_run)
      for (TheoremCheck* c : {&flat, &mono, &drop, &conv}) ++c->failed_runs;
    const std::string where = fmt::format("q={:.17g} p_c={:.17g} events={} end={}", samples[i].q,
                                          samples[i].p, f.events, to_string(f.termination));
    note(flat, f.v_flat, i, where);
    if (ok_run && f.v_flat <= o.energy_tol) ++flat.passed;
    note(mono, f.v_mono, i, where);
    if (ok_run && f.v_mono <= o.energy_tol) ++mono.passed;
    note(drop, f.v_drop, i, where);
    if (ok_run && f.v_drop <= o.energy_tol) ++drop.passed;
    note(conv, f.v_conv, i, where);
    if (f.v_conv <= o.limit_tol) ++conv.passed;
  }
  return {flat, mono, drop, conv};
}

template <class Model, class Sys>
TheoremCheck check_accumulation_time(const TheoremOptions& o, const Model& m, const Sys& sys,
                                     const reduced::ReducedParams& R, std::mt19937_64& rng,
                                     const char* model_name) {
  constexpr int N = Model::N;
  const double ps = reduced::separatrix_momentum(R, o.qbar);
  std::uniform_real_distribution<double> u(o.margin * ps, (1.0 - o.margin) * ps);
  std::vector<double> P0;
  std::vector<std::array<double, N>> x0;
  for (int i = 0; i < (o.samples + 1) / 2; ++i) {
    P0.push_back(u(rng));
    x0.push_back(m.lift(-o.qbar, P0.back()));
  }
  TheoremCheck c;
  c.theorem = "3.2";
  c.model = model_name;
  c.claim = "accumulation_time_vs_closed_form";
  c.tolerance = o.accumulation_tol;
  c.samples = static_cast<int>(P0.size());
  // Per sample: the run and the closed form reduced to the error (no trajectory leaves the
  // block).
  using Figures = AccumulationFigures;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Figures> fig = run::map_items<Figures>(
      fmt::format("{} {} samples", model_name, c.claim), x0.size(), block_of(o),
      [&](std::size_t b, std::size_t e) {
        const std::span<const std::array<double, N>> part(x0.data() + b, e - b);
        auto res = integrate_batch(
            sys, 0.0, part, batch_options(o, false),
            [&](std::size_t i, const HybridRunResult<N>& r) {
              Figures f;
              f.events = static_cast<long>(r.events.size());
              f.physical = r.physical();
              f.termination = r.termination;
              if (r.termination == Termination::StoppedAtLimitSet)
                f.err = std::abs(r.accumulation_time -
                                 accumulation_time_closed_form(R, o.qbar, P0[b + i]));
              return f;
            });
        return std::move(res.classes);
      },
      put_figures<Figures>, get_figures<Figures>);
  c.seconds = seconds_since(t0);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const Figures& f = fig[i];
    c.events += f.events;
    if (!f.physical) ++c.failed_runs;
    note(c, f.err, i,
         fmt::format("q={:.17g} p_c={:.17g} events={} end={}", -o.qbar, P0[i], f.events,
                     to_string(f.termination)));
    if (f.err <= o.accumulation_tol) ++c.passed;
  }
  return c;
}

}  // namespace

ReducedRegion classify_reduced(const reduced::ReducedParams& R, double qbar, double q, double p) {
  require(std::isfinite(q) && std::abs(q) <= qbar, "q", q,
          "|q| <= qbar = " + format_double(qbar) + " (the state space M_i of Lemma 3.1)");
  require_finite("p", p);
  const double h = reduced::hamiltonian(R, q, p);
  if (h > R.G) return ReducedRegion::I1;
  if (h < R.G) return ReducedRegion::I2;
  return ReducedRegion::Boundary;
}

double excursion_time(const reduced::ReducedParams& R, double qbar, double P) {
  const double ps2 = 2.0 * R.Mc * R.G * one_minus_cos(qbar);
  require(std::isfinite(P) && P > 0.0 && P * P < ps2, "P", P,
          "0 < P < p_s(qbar) = " + format_double(std::sqrt(ps2)) + " [kg m^2/s]");
  const double two_mcg = 2.0 * R.Mc * R.G, cq = std::cos(qbar);
  const auto f = [&](double p) {
    const double one_minus_u = (ps2 - P * P + p * p) / two_mcg;
    const double u = cq + (P * P - p * p) / two_mcg;
    return 1.0 / (R.G * std::sqrt(one_minus_u * (1.0 + u)));
  };
  const double whole = gauss().on(f, 0.0, P);
  return 2.0 * integrate(f, 0.0, P, whole, 1e-15, 0);
}

double accumulation_time_closed_form(const reduced::ReducedParams& R, double qbar, double P0) {
  const double c = std::abs(std::cos(2.0 * qbar));
  require(c < 1.0, "qbar", qbar, "cos(2 qbar) < 1 (a dissipative exchange)");
  double sum = 0.0, P = P0;
  for (int k = 0; k < 100000; ++k) {
    const double t = excursion_time(R, qbar, P);
    sum += t;
    if (t < 1e-17 * sum) break;
    P *= c;
  }
  return sum;
}

std::string TheoremOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const std::string& expected) {
    return std::string(name) + " = " + format_double(v) + " is invalid: expected " + expected;
  };
  if (!(std::isfinite(qbar) && qbar > 0.0 && qbar < std::numbers::pi / 4))
    return bad("qbar", qbar, "0 < qbar < pi/4 [rad] (so that cos(2 qbar) > 0 in Theorem 3.2)");
  if (!(samples >= 1 && samples <= kMaxGridPoints))
    return bad("samples", samples, "1 <= samples <= 1e7");
  if (!reduced && !full) return "reduced and full are both off: expected at least one model";
  if (!(margin > 0.0 && margin < 0.5)) return bad("margin", margin, "0 < margin < 0.5");
  if (!(std::isfinite(energy_max) && energy_max > 1.0 + margin))
    return bad("energy_max", energy_max, "energy_max > 1 + margin");
  for (const auto& [name, v] : {std::pair{"return_tol", return_tol},
                                {"energy_tol", energy_tol},
                                {"limit_tol", limit_tol},
                                {"accumulation_tol", accumulation_tol},
                                {"t_max", t_max},
                                {"atol", atol}})
    if (!(std::isfinite(v) && v > 0.0)) return bad(name, v, "a finite number > 0");
  if (!(rtol > 0.0 && rtol < 1.0)) return bad("rtol", rtol, "0 < rtol < 1");
  if (const std::string r = threads_invalid_reason(threads); !r.empty()) return r;
  if (block < 1) return bad("block", block, ">= 1");
  return {};
}

void TheoremOptions::validate() const {
  const std::string r = invalid_reason();
  if (!r.empty()) throw InvalidArgument(r);
}

TheoremReport verify_theorems(const TheoremOptions& o) {
  o.model.validate();
  o.validate();
  const reduced::ReducedParams R = reduced::ReducedParams::from(o.model);
  std::mt19937_64 rng(o.seed);
  const std::vector<Sample> walk = draw(o, R, true, rng);
  const std::vector<Sample> rock = draw(o, R, false, rng);
  // Theorem 3.2: the first half of each region's samples (samples states in all), M_i1 first.
  const std::size_t half = (walk.size() + 1) / 2;
  std::vector<Sample> both(walk.begin(), walk.begin() + static_cast<std::ptrdiff_t>(half));
  both.insert(both.end(), rock.begin(), rock.begin() + static_cast<std::ptrdiff_t>(half));

  TheoremReport rep;
  const auto add = [&rep](std::vector<TheoremCheck> v) {
    for (auto& c : v) rep.checks.push_back(std::move(c));
  };
  const auto full_system = [&](ResetKind reset) {
    CompassSystemConfig c;
    c.model = o.model;
    c.controller = ControllerKind::SwcExact;
    c.reset = reset;
    c.qbar = o.qbar;
    return CompassSystem(c);
  };
  if (o.reduced) {
    const ReducedModel m{R};
    const ReducedSystem ideal({R, ResetKind::Ideal, o.qbar});
    const ReducedSystem impact({R, ResetKind::Impact, o.qbar});
    rep.checks.push_back(check_return(o, m, ideal, true, walk, "reduced"));
    rep.checks.push_back(check_return(o, m, ideal, false, rock, "reduced"));
    add(check_dissipation(o, m, impact, both, "reduced"));
    std::mt19937_64 r2(o.seed + 1);
    rep.checks.push_back(check_accumulation_time(o, m, impact, R, r2, "reduced"));
  }
  if (o.full) {
    const FullModel m{o.model, R};
    const CompassSystem ideal = full_system(ResetKind::Ideal);
    const CompassSystem impact = full_system(ResetKind::Impact);
    rep.checks.push_back(check_return(o, m, ideal, true, walk, "full"));
    rep.checks.push_back(check_return(o, m, ideal, false, rock, "full"));
    add(check_dissipation(o, m, impact, both, "full"));
    std::mt19937_64 r2(o.seed + 1);
    rep.checks.push_back(check_accumulation_time(o, m, impact, R, r2, "full"));
  }
  return rep;
}

}  // namespace swc::analysis
