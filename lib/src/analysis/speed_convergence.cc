#include "swc/analysis/speed_convergence.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/hybrid/initial_state.h"
#include "swc/integrate/batch.h"

namespace swc::analysis {

using Sys = FiveLinkSwcSystem;

const char* to_string(StartKind k) {
  switch (k) {
    case StartKind::Standstill: return "standstill";
    case StartKind::Forward: return "forward";
    case StartKind::Backward: return "backward";
  }
  return "unknown";
}

const char* to_string(SpeedOutcome o) {
  switch (o) {
    case SpeedOutcome::Reached: return "reached";
    case SpeedOutcome::Fell: return "fell";
    case SpeedOutcome::LiftOff: return "lift_off";
    case SpeedOutcome::Slip: return "slip";
    case SpeedOutcome::Stopped: return "stopped";
    case SpeedOutcome::NotReached: return "not_reached";
    case SpeedOutcome::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

void StartDistribution::validate(double q5_max) const {
  const auto weight = [](const char* name, double w) {
    require(std::isfinite(w) && w >= 0.0, name, w, "a finite weight >= 0");
  };
  weight("standstill_weight", standstill_weight);
  weight("forward_weight", forward_weight);
  weight("backward_weight", backward_weight);
  const double sum = standstill_weight + forward_weight + backward_weight;
  require(sum > 0.0, "standstill_weight + forward_weight + backward_weight", sum, "> 0");
  require(std::isfinite(standstill_lean) && standstill_lean >= 0.0 && standstill_lean < q5_max,
          "standstill_lean", standstill_lean,
          "0 <= standstill_lean < q5_max = " + format_double(q5_max) + " [rad]");
  require(std::isfinite(q1_fraction) && q1_fraction >= 0.0 && q1_fraction < 1.0, "q1_fraction",
          q1_fraction, "0 <= q1_fraction < 1");
  require(std::isfinite(rate_min) && rate_min >= 0.0, "rate_min", rate_min,
          "a finite rate >= 0 [rad/s]");
  require(std::isfinite(rate_max) && rate_max >= rate_min && rate_max <= 20.0, "rate_max", rate_max,
          "rate_min = " + format_double(rate_min) + " <= rate_max <= 20 [rad/s]");
  require(std::isfinite(leg_disturbance) && leg_disturbance >= 0.0 && leg_disturbance <= 0.05,
          "leg_disturbance", leg_disturbance, "0 <= leg_disturbance <= 0.05 [m]");
  require(
      std::isfinite(torso_disturbance) && torso_disturbance >= 0.0 && torso_disturbance < q5_max,
      "torso_disturbance", torso_disturbance,
      "0 <= torso_disturbance < q5_max = " + format_double(q5_max) + " [rad]");
}

std::vector<ConvergenceStart> sample_starts(const StartDistribution& d, double qbar, double q5_max,
                                            std::size_t n, std::uint64_t seed) {
  require(std::isfinite(q5_max) && q5_max > 0.0, "q5_max", q5_max, "> 0 [rad]");
  d.validate(q5_max);
  require(std::isfinite(qbar) && qbar > 0.0, "qbar", qbar, "> 0 [rad]");
  std::mt19937_64 gen(seed);
  const auto unit = [&] { return std::ldexp(static_cast<double>(gen() >> 11), -53); };
  const double total = d.standstill_weight + d.forward_weight + d.backward_weight;
  std::vector<ConvergenceStart> out(n);
  for (auto& s : out) {
    double u[6];
    for (double& x : u) x = unit();
    const double pick = u[0] * total;
    s.kind = pick < d.standstill_weight                      ? StartKind::Standstill
             : pick < d.standstill_weight + d.forward_weight ? StartKind::Forward
                                                             : StartKind::Backward;
    if (s.kind == StartKind::Standstill) {
      s.q1 = -qbar + Sys::kStandstillInset;
      s.qd1 = 0.0;
      s.lean = (2.0 * u[1] - 1.0) * d.standstill_lean;
      s.d5 = 0.0;
    } else {
      s.q1 = (2.0 * u[2] - 1.0) * d.q1_fraction * qbar;
      const double rate = d.rate_min + (d.rate_max - d.rate_min) * u[3];
      s.qd1 = s.kind == StartKind::Forward ? rate : -rate;
      s.lean = 0.0;
      s.d5 = (2.0 * u[1] - 1.0) * d.torso_disturbance;
    }
    s.d3 = (2.0 * u[4] - 1.0) * d.leg_disturbance;
    s.d4 = std::max(0.0, -s.d3) + d.leg_disturbance * u[5];
  }
  return out;
}

Sys::State<double> start_state(const Sys& sys, const ConvergenceStart& s) {
  const auto& c = sys.config();
  const double r0 = c.model.r0;
  Sys::State<double> x =
      s.kind == StartKind::Standstill ? sys.standstill(0.0) : sys.on_manifold(s.q1, s.qd1, 0.0);
  x[2] = r0 + s.d3;
  x[3] = x[3] - s.d4;
  x[4] = s.lean + s.d5;
  x[Sys::kV] = five_link::com_velocity(sys.robot(), Sys::q_of(x), Sys::qd_of(x))[0];
  x[Sys::kQ5d] = c.torso_control ? s.lean : c.q5d_fixed;
  x[Sys::kW5d] = x[Sys::kI] = x[Sys::kS] = x[Sys::kX] = 0.0;
  return x;
}

void SettlingCriterion::validate() const {
  require(std::isfinite(rel_tol) && rel_tol > 0.0 && rel_tol < 1.0, "rel_tol", rel_tol,
          "0 < rel_tol < 1");
  require(steps >= 1 && steps <= 1000, "steps", steps, "1 <= steps <= 1000");
}

ConvergenceRecord classify_speed_run(const HybridRunResult<Sys::kDim>& run, double speed,
                                     const SettlingCriterion& c) {
  require(std::isfinite(speed) && speed != 0.0, "speed", speed,
          "a finite commanded speed != 0 [m/s] (the criterion is relative to it)");
  c.validate();
  ConvergenceRecord r;
  r.termination = run.termination;
  r.t_final = run.t_final;
  r.x_final = run.x_final;
  r.last_guard = run.events.empty() ? -1 : run.events.back().guard;
  const double tol = c.rel_tol * std::abs(speed);
  std::vector<double> last(static_cast<std::size_t>(c.steps), 0.0);  // ring of the last speeds
  std::size_t n_steps = 0;
  int streak = 0;
  double streak_start = 0.0;
  bool reached = false, after_exchange = false;
  for (const auto& e : run.events) {
    if (e.guard != Sys::kExchangeForward && e.guard != Sys::kExchangeBackward) continue;
    ++r.exchanges;
    if (e.guard == Sys::kExchangeForward)
      ++r.forward;
    else
      ++r.backward;
    if (after_exchange) {  // a complete step: it began at the previous exchange
      const double v = e.x_minus[Sys::kX] / e.x_minus[Sys::kS];
      const bool on = std::abs(v - speed) <= tol;  // false for NaN
      if (on) {
        if (streak == 0) streak_start = e.t;
        ++streak;
        if (streak == c.steps && !reached) {
          reached = true;
          r.settling_time = streak_start;
          r.confirmed_time = e.t;
        }
      } else {
        streak = 0;
      }
      last[n_steps % last.size()] = v;
      ++n_steps;
    }
    after_exchange = true;
  }
  if (n_steps > 0) {
    const std::size_t m = std::min(n_steps, last.size());
    double sum = 0.0;
    for (std::size_t k = 0; k < m; ++k) sum += last[k];
    r.last_speed = sum / static_cast<double>(m);
  }
  r.held = run.termination == Termination::ReachedTEnd && streak >= c.steps;
  if (!run.physical()) {
    r.outcome = SpeedOutcome::NumericalFailure;
  } else if (run.termination == Termination::Fell || run.termination == Termination::Slipped ||
             run.termination == Termination::LiftedOff) {
    r.outcome = r.last_guard == Sys::kLiftOff ? SpeedOutcome::LiftOff
                : r.last_guard == Sys::kSlip  ? SpeedOutcome::Slip
                                              : SpeedOutcome::Fell;
  } else if (reached) {
    r.outcome = SpeedOutcome::Reached;
  } else if (run.termination == Termination::Zeno ||
             run.termination == Termination::StoppedAtLimitSet) {
    r.outcome = SpeedOutcome::Stopped;
  } else {
    r.outcome = SpeedOutcome::NotReached;
  }
  return r;
}

void ConvergenceOptions::validate() const {
  require(std::isfinite(tmax) && tmax > 0.0 && tmax <= 1e5, "tmax", tmax, "0 < tmax <= 1e5 [s]");
  criterion.validate();
  require(block >= 1, "block", static_cast<double>(block), ">= 1");
  BatchOptions bo;
  bo.integrator = convergence_integrator_options(*this);
  bo.threads = threads;
  bo.width = width;
  bo.validate();
  bo.integrator.validate();
  resolve_batch_width(width);
}

IntegratorOptions convergence_integrator_options(const ConvergenceOptions& o) {
  IntegratorOptions io;
  io.t_end = o.tmax;
  io.rtol = o.rtol;
  io.atol = o.atol;
  io.max_events = o.max_events;
  io.record_trajectory = false;
  io.record_events = true;
  return io;
}

std::vector<ConvergenceRecord> run_convergence(const Sys& sys,
                                               std::span<const ConvergenceStart> starts,
                                               const ConvergenceOptions& o,
                                               ConvergenceRunInfo* info) {
  o.validate();
  const auto& profile = sys.config().speed_profile;
  if (profile.size() != 1)
    throw InvalidArgument("speed_profile has " + std::to_string(profile.size()) +
                          " entries: expected one constant command for the convergence runs");
  const double speed = profile.front().speed;
  require(std::isfinite(speed) && speed != 0.0, "speed", speed,
          "a finite commanded speed != 0 [m/s] (the criterion is relative to it)");

  std::vector<ConvergenceRecord> out(starts.size());
  std::vector<std::size_t> todo;  // indices to integrate
  std::vector<Sys::State<double>> x0s;
  todo.reserve(starts.size());
  x0s.reserve(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto x0 = start_state(sys, starts[i]);
    const int g = guard_beyond(sys, 0.0, x0, GuardsChecked::TerminalOnly);
    if (g >= 0) {
      HybridRunResult<Sys::kDim> r;
      r.termination = sys.guard(g).termination;
      r.t_final = 0.0;
      r.x_final = x0;
      r.events.push_back({0.0, g, x0, x0});
      out[i] = classify_speed_run(r, speed, o.criterion);
      out[i].integrated = false;
      continue;
    }
    require_initial_state(sys, 0.0, x0, "start " + std::to_string(i));
    todo.push_back(i);
    x0s.push_back(x0);
  }
  BatchOptions bo;
  bo.integrator = convergence_integrator_options(o);
  bo.threads = o.threads;
  bo.width = o.width;
  bo.keep_messages = false;
  ConvergenceRunInfo used{resolve_batch_width<Sys>(o.width), 1};
  const std::span<const Sys::State<double>> all(x0s);
  for (std::size_t b = 0; b < x0s.size(); b += o.block) {
    const std::size_t e = std::min(x0s.size(), b + o.block);
    const auto res = integrate_batch(sys, 0.0, all.subspan(b, e - b), bo,
                                     [&](std::size_t, const HybridRunResult<Sys::kDim>& run) {
                                       return classify_speed_run(run, speed, o.criterion);
                                     });
    used.threads = std::max(used.threads, res.threads);
    for (std::size_t k = 0; k < res.classes.size(); ++k) out[todo[b + k]] = res.classes[k];
  }
  if (info) *info = used;
  return out;
}

double nearest_rank_quantile(std::vector<double> values, double p) {
  require(std::isfinite(p) && p > 0.0 && p <= 1.0, "p", p, "0 < p <= 1");
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double m = static_cast<double>(values.size());
  std::size_t k = static_cast<std::size_t>(std::ceil(p * m));
  k = std::clamp<std::size_t>(k, 1, values.size());
  return values[k - 1];
}

ConvergenceSummary summarise(std::span<const ConvergenceRecord> records) {
  ConvergenceSummary s;
  s.n = records.size();
  std::vector<double> times;
  for (const auto& r : records) {
    ++s.counts[static_cast<int>(r.outcome)];
    if (r.held) ++s.held;
    if (r.outcome == SpeedOutcome::Reached) times.push_back(r.settling_time);
  }
  s.settling_median = nearest_rank_quantile(times, 0.5);
  s.settling_p90 = nearest_rank_quantile(times, 0.9);
  s.settling_max = nearest_rank_quantile(times, 1.0);
  return s;
}

ConvergenceSummary summarise(std::span<const ConvergenceRecord> records,
                             std::span<const ConvergenceStart> starts) {
  if (records.size() != starts.size())
    throw InvalidArgument("summarise: " + std::to_string(records.size()) + " records for " +
                          std::to_string(starts.size()) + " starts: expected one per start");
  ConvergenceSummary s = summarise(records);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    auto& k = s.by_start_kind[static_cast<std::size_t>(starts[i].kind)];
    ++k.n;
    ++k.counts[static_cast<int>(records[i].outcome)];
  }
  return s;
}

}  // namespace swc::analysis
