#include "swc/analysis/region.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "swc/core/bytes.h"
#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/batch.h"
#include "swc/io/number.h"
#include "swc/models/compass_impact.h"
#include "swc/models/contact_forces.h"
#include "swc/run/session.h"

namespace swc::analysis {

const char* to_string(RegionClass c) {
  switch (c) {
    case RegionClass::StoppedAfterSteps: return "stopped_after_steps";
    case RegionClass::StoppedAfterRocking: return "stopped_after_rocking";
    case RegionClass::WalksBackward: return "walks_backward";
    case RegionClass::Falls: return "falls";
    case RegionClass::ContactLost: return "contact_lost";
    case RegionClass::Slips: return "slips";
    case RegionClass::DidNotFinish: return "did_not_finish";
    case RegionClass::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

bool is_safe(RegionClass c) {
  return c == RegionClass::StoppedAfterSteps || c == RegionClass::StoppedAfterRocking ||
         c == RegionClass::WalksBackward;
}

std::string RegionOptions::invalid_reason() const {
  const auto bad = [](const char* name, double v, const char* want) {
    return std::string(name) + " = " + format_double(v) + " is invalid: expected " + want;
  };
  if (!(std::isfinite(mu) && mu > 0.0)) return bad("mu", mu, "mu > 0 (friction coefficient)");
  if (!(std::isfinite(tmax) && tmax > 0.0)) return bad("tmax", tmax, "tmax > 0 [s]");
  if (!(std::isfinite(sample_dt) && sample_dt > 0.0 && sample_dt <= tmax))
    return bad("sample_dt", sample_dt, "0 < sample_dt <= tmax [s]");
  if (!(tmax / sample_dt <= kMaxSamples))
    return bad("sample_dt", sample_dt,
               ("sample_dt >= tmax / 1e7 = " + format_double(tmax / kMaxSamples) +
                " [s] (at most 1e7 samples per run)")
                   .c_str());
  if (!(std::isfinite(stop_amplitude) && stop_amplitude > 0.0))
    return bad("stop_amplitude", stop_amplitude, "stop_amplitude > 0 [rad]");
  if (!(std::isfinite(rtol) && rtol > 0.0 && rtol < 1.0)) return bad("rtol", rtol, "0 < rtol < 1");
  if (!(std::isfinite(atol) && atol > 0.0)) return bad("atol", atol, "atol > 0");
  if (max_events < 1) return bad("max_events", max_events, "max_events >= 1");
  if (const std::string r = threads_invalid_reason(threads); !r.empty()) return r;
  if (block < 1) return bad("block", static_cast<double>(block), "block >= 1");
  return {};
}

void RegionOptions::validate() const {
  if (const std::string r = invalid_reason(); !r.empty()) throw InvalidArgument(r);
}

IntegratorOptions region_integrator_options(const RegionOptions& o) {
  IntegratorOptions io;
  io.t_end = o.tmax;
  io.rtol = o.rtol;
  io.atol = o.atol;
  io.max_events = o.max_events;
  io.output_dt = o.sample_dt;
  io.record_trajectory = true;
  io.record_events = true;
  return io;
}

namespace {

constexpr int kExchangePlus = 0, kExchangeMinus = 1;

struct Violation {
  double t = std::numeric_limits<double>::infinity();
  RegionClass cls = RegionClass::NumericalFailure;
  std::string what;
  // Earlier wins; at equal times contact_lost before slips before falls (enum order differs,
  // so the rank is explicit).
  static int rank(RegionClass c) {
    return c == RegionClass::ContactLost ? 0 : c == RegionClass::Slips ? 1 : 2;
  }
  void offer(double t_new, RegionClass c, std::string w) {
    if (t_new < t || (t_new == t && rank(c) < rank(cls))) {
      t = t_new;
      cls = c;
      what = std::move(w);
    }
  }
  bool any() const { return std::isfinite(t); }
};

}  // namespace

RegionOutcome classify_run(const CompassSystem& sys, const State4<double>& x0,
                           const HybridRunResult<4>& run, const RegionOptions& o) {
  const CompassParams& P = sys.model();
  const double qbar = sys.config().qbar;
  RegionOutcome r;
  r.x0 = x0;
  r.termination = run.termination;
  r.t_final = run.t_final;
  r.Hc_final = compass::controlled_energy(P, run.x_final);
  r.time = run.t_final;

  Violation v;
  const auto check_state = [&](double t, const State4<double>& x) {
    const double tau = sys.torque(x);
    r.max_abs_tau = std::max(r.max_abs_tau, std::abs(tau));
    const auto f = compass::contact_force(P, x, tau);
    r.min_normal_force = std::min(r.min_normal_force, f.normal);
    if (f.normal > 0.0)
      r.max_friction_ratio = std::max(r.max_friction_ratio, std::abs(f.tangent) / f.normal);
    if (f.normal < 0.0)
      v.offer(t, RegionClass::ContactLost,
              "normal force " + format_double(f.normal) + " N < 0 at t = " + format_double(t));
    else if (std::abs(f.tangent) > o.mu * f.normal)
      v.offer(t, RegionClass::Slips,
              "|F_t| = " + format_double(std::abs(f.tangent)) + " N > mu F_n = " +
                  format_double(o.mu * f.normal) + " N at t = " + format_double(t));
    if (compass::hip_height(P, x) < 0.0)
      v.offer(t, RegionClass::Falls, "hip below the ground at t = " + format_double(t));
  };
  for (std::size_t k = 0; k < run.t.size(); ++k) check_state(run.t[k], run.x[k]);

  // Segments, steps and the impact checks.
  double pc_start = compass::reduced_momentum(P, x0);
  std::vector<bool> rocking;
  std::vector<double> amplitude, t_exchange;
  const double G = P.Gc();
  for (const EventRecord<4>& e : run.events) {
    if (e.guard != kExchangePlus && e.guard != kExchangeMinus) continue;  // the fall guard
    check_state(e.t, e.x_minus);
    check_state(e.t, e.x_plus);
    const bool plus = e.guard == kExchangePlus;
    const double sep = e.x_minus[0] - e.x_minus[1];  // q1 - q2: > 0 swing foot ahead
    const bool crossed = plus ? !(sep > 0.0) : !(sep < 0.0);
    if (crossed)  // the impact's assumptions are then meaningless: its checks are skipped
      v.offer(e.t, RegionClass::Falls,
              std::string("legs crossed: at ") + (plus ? "exchange+" : "exchange-") +
                  " q1 - q2 = " + format_double(sep) + " at t = " + format_double(e.t));
    if (!crossed && sys.config().reset == ResetKind::Impact) {
      // The ground impulse is the jump of the total linear momentum (velocities are absolute
      // before and after; the feet are at rest). For exact zeroing this includes the impulsive
      // hip torque of the projection, which R1's own report does not.
      const auto ir0 = compass::impact_report(P, e.x_minus);
      const auto lm = compass::linear_momentum(P, e.x_minus);
      const auto lp = compass::linear_momentum(P, e.x_plus);
      const double Ix = lp[0] - lm[0], Iy = lp[1] - lm[1];
      const double sn = std::sin(P.slope), cs = std::cos(P.slope);
      struct {
        double impulse_normal, impulse_tangent, trailing_foot_vn;
      } ir{Ix * sn + Iy * cs, Ix * cs - Iy * sn, ir0.trailing_foot_vn};
      if (!(ir.impulse_normal > 0.0))
        v.offer(e.t, RegionClass::ContactLost,
                "normal impulse " + format_double(ir.impulse_normal) +
                    " N s <= 0 at the exchange at t = " + format_double(e.t));
      else if (!(ir.trailing_foot_vn > 0.0))
        v.offer(e.t, RegionClass::ContactLost,
                "trailing foot does not lift off (v_n = " + format_double(ir.trailing_foot_vn) +
                    " m/s) at t = " + format_double(e.t));
      else if (std::abs(ir.impulse_tangent) > o.mu * ir.impulse_normal)
        v.offer(e.t, RegionClass::Slips,
                "impact impulse outside the friction cone (|I_t| / I_n = " +
                    format_double(std::abs(ir.impulse_tangent) / ir.impulse_normal) +
                    ") at t = " + format_double(e.t));
    }
    const bool forward = plus && pc_start >= 0.0;
    const bool backward = !plus && pc_start <= 0.0;
    if (forward)
      ++r.forward_steps;
    else if (backward)
      ++r.backward_steps;
    else
      ++r.rocking_exchanges;
    rocking.push_back(!forward && !backward);
    const double Hc = compass::controlled_energy(P, e.x_plus);
    amplitude.push_back((Hc - G * std::cos(qbar)) / (G * std::sin(qbar)));
    t_exchange.push_back(e.t);
    pc_start = compass::reduced_momentum(P, e.x_plus);
  }
  if (!amplitude.empty()) r.amplitude = amplitude.back();
  if (run.termination == Termination::Fell)
    v.offer(run.t_final, RegionClass::Falls,
            "the hip reached the ground at t = " + format_double(run.t_final));

  if (!run.physical()) {
    r.cls = RegionClass::NumericalFailure;
    r.detail = std::string(to_string(run.termination)) + ": " + run.message;
    if (v.any()) r.t_first_violation = v.t;
    return r;
  }
  if (v.any()) {
    r.cls = v.cls;
    r.t_first_violation = v.t;
    r.time = v.t;
    r.detail = v.what;
    return r;
  }
  if (r.backward_steps > 0) {
    r.cls = RegionClass::WalksBackward;
    r.detail = run.message;
    return r;
  }
  // Stopped near L+: trailing rocking exchanges with amplitude <= stop_amplitude.
  std::size_t first = rocking.size();
  while (first > 0 && rocking[first - 1] && amplitude[first - 1] <= o.stop_amplitude) --first;
  const std::size_t trailing = rocking.size() - first;
  const bool ended_ok = run.termination == Termination::Zeno ||
                        run.termination == Termination::StoppedAtLimitSet ||
                        run.termination == Termination::ReachedTEnd;
  if (ended_ok && trailing >= 2) {
    r.cls = r.forward_steps > 0 ? RegionClass::StoppedAfterSteps : RegionClass::StoppedAfterRocking;
    r.time = t_exchange[first];
    r.detail = "stopped near L+ (rocking amplitude " + format_double(r.amplitude) +
               " rad) from t = " + format_double(r.time) + "; " + run.message;
    return r;
  }
  r.cls = RegionClass::DidNotFinish;
  r.detail = run.message;
  return r;
}

std::vector<RegionOutcome> classify_states(const CompassSystemConfig& cfg,
                                           std::span<const State4<double>> x0s,
                                           const RegionOptions& o) {
  o.validate();
  cfg.validate();
  if (cfg.controller == ControllerKind::None)
    throw InvalidArgument(
        "controller = none is invalid: expected an SWC controller (swc-pd or swc-exact)");
  const CompassSystem sys(cfg);
  for (std::size_t i = 0; i < x0s.size(); ++i)
    require_initial_state(sys, 0.0, x0s[i], "initial state " + std::to_string(i));
  BatchOptions bo;
  bo.integrator = region_integrator_options(o);
  bo.threads = o.threads;
  bo.keep_messages = true;
  return run::map_items<RegionOutcome>(
      "states", x0s.size(), o.block,
      [&](std::size_t b, std::size_t e) {
        const auto part = x0s.subspan(b, e - b);
        auto res =
            integrate_batch(sys, 0.0, part, bo, [&](std::size_t i, const HybridRunResult<4>& run) {
              return classify_run(sys, part[i], run, o);
            });
        return std::move(res.classes);
      },
      [](ByteWriter& w, const RegionOutcome& r) { encode(w, r); }, decode_region_outcome,
      o.results_everywhere ? run::Results::Everywhere : run::Results::RootOnly);
}

namespace {
/// Every field of an outcome, in one order, for encode and decode alike.
template <class Outcome, class F>
void outcome_fields(Outcome& r, F&& f) {
  f(r.x0);
  f(r.cls);
  f(r.termination);
  f(r.forward_steps);
  f(r.backward_steps);
  f(r.rocking_exchanges);
  f(r.time);
  f(r.t_final);
  f(r.Hc_final);
  f(r.amplitude);
  f(r.t_first_violation);
  f(r.min_normal_force);
  f(r.max_friction_ratio);
  f(r.max_abs_tau);
  f(r.detail);
}
}  // namespace

void encode(ByteWriter& w, const RegionOutcome& r) {
  outcome_fields(r, [&](const auto& x) { w.put(x); });
}

RegionOutcome decode_region_outcome(ByteReader& rd) {
  RegionOutcome r;
  outcome_fields(r, [&](auto& x) { rd.get(x); });
  return r;
}

void GridAxis::validate(const std::string& name) const {
  require(std::isfinite(min), name + " min", min, "a finite number");
  require(std::isfinite(max) && max >= min, name + " max", max,
          "a finite number >= min = " + format_double(min));
  require(n >= 1 && n <= 100000, name + " n", n, "1 <= n <= 100000");
  if (n == 1) require(max == min, name + " max", max, "max = min when n = 1");
}

GridAxis parse_axis(const std::string& text, const std::string& option) {
  const auto fail = [&](const std::string& why) {
    throw InvalidArgument(option + " = '" + text + "' is invalid: expected A:B:N with " + why);
  };
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? std::string::npos : text.find(':', c1 + 1);
  if (c2 == std::string::npos || text.find(':', c2 + 1) != std::string::npos)
    fail("three fields separated by ':'");
  const auto num = [&](const std::string& s, const char* what) {
    const auto v = io::to_double(s);
    if (!v) fail(std::string(what) + " a finite number (got '" + s + "')");
    return *v;
  };
  GridAxis a;
  a.min = num(text.substr(0, c1), "A");
  a.max = num(text.substr(c1 + 1, c2 - c1 - 1), "B");
  const double n = num(text.substr(c2 + 1), "N");
  if (!(n >= 1 && n <= 100000 && n == std::floor(n))) fail("N an integer, 1 <= N <= 100000");
  a.n = static_cast<int>(n);
  if (!(a.max >= a.min)) fail("A <= B");
  if (a.n == 1 && a.max != a.min) fail("A = B when N = 1");
  return a;
}

State4<double> state_from(const CompassParams& P, double q, double pc, double y, double ydot) {
  const double q2 = y - q;
  const Mass2<double> M = compass::mass_matrix(P, q, q2);
  const double qd1 = (pc - (M.m12 + M.m22) * ydot) / (M.m11 - M.m22);
  return {q, q2, qd1, ydot - qd1};
}

std::vector<State4<double>> manifold_grid(const CompassParams& P, const GridAxis& q,
                                          const GridAxis& pc) {
  std::vector<State4<double>> v;
  v.reserve(static_cast<std::size_t>(q.n) * pc.n);
  for (int i = 0; i < q.n; ++i)
    for (int j = 0; j < pc.n; ++j) v.push_back(state_from(P, q.at(i), pc.at(j)));
  return v;
}

std::vector<State4<double>> offset_grid(const CompassParams& P, double q, double pc,
                                        const GridAxis& y, const GridAxis& ydot) {
  std::vector<State4<double>> v;
  v.reserve(static_cast<std::size_t>(y.n) * ydot.n);
  for (int i = 0; i < y.n; ++i)
    for (int j = 0; j < ydot.n; ++j) v.push_back(state_from(P, q, pc, y.at(i), ydot.at(j)));
  return v;
}

double ClassCounts::safe_fraction() const {
  if (total == 0) return 0.0;
  int s = 0;
  for (int c = 0; c < kNumRegionClasses; ++c)
    if (is_safe(static_cast<RegionClass>(c))) s += n[c];
  return double(s) / total;
}

ClassCounts count_classes(std::span<const RegionOutcome> r) {
  ClassCounts c;
  for (const auto& o : r) {
    ++c.n[static_cast<int>(o.cls)];
    ++c.total;
  }
  return c;
}

}  // namespace swc::analysis
