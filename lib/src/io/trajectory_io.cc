#include "swc/io/trajectory_io.h"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/model_file.h"
#include "swc/models/compass_impact.h"

namespace swc::io {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool is_impact(const CompassSystem& sys, int guard) {
  return sys.config().reset == ResetKind::Impact && sys.guard(guard).action == GuardAction::Reset;
}

const GuardSpec& checked_guard(const CompassSystem& sys, int guard) {
  SWC_CHECK(guard >= 0 && guard < sys.num_guards(),
            "event with guard index " + std::to_string(guard) + " out of range");
  return sys.guard(guard);
}

/// Shortest text that reads back as v (for comment lines; data rows use 17 digits).
std::string shortest(double v) {
  if (!std::isfinite(v)) return format_double(v);
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  SWC_CHECK(r.ec == std::errc(), "to_chars failed");
  return std::string(buf, r.ptr);
}

}  // namespace

ImpactColumns impact_columns(const CompassSystem& sys, const EventRecord<4>& ev) {
  checked_guard(sys, ev.guard);
  if (!is_impact(sys, ev.guard)) return {kNan, kNan, kNan, kNan};
  const auto rep = compass::impact_report(sys.model(), ev.x_minus);
  const bool liftoff = rep.trailing_foot_vn > 0.0 && rep.impulse_normal > 0.0;
  return {rep.impulse_normal, rep.impulse_tangent, rep.trailing_foot_vn, liftoff ? 1.0 : 0.0};
}

EventCounts count_events(const CompassSystem& sys, const HybridRunResult<4>& r) {
  EventCounts c;
  for (const auto& ev : r.events) {
    const GuardSpec& g = checked_guard(sys, ev.guard);
    ++c.events;
    ++c.by_kind[g.name];
    if (g.action != GuardAction::Reset) continue;
    ++c.resets;
    if (!is_impact(sys, ev.guard)) continue;
    ++c.impacts;
    if (impact_columns(sys, ev).liftoff != 1.0) ++c.impacts_without_liftoff;
  }
  return c;
}

Provenance run_provenance(const CompassSystem& sys, const IntegratorOptions& opt,
                          const std::string& command_line) {
  const auto& c = sys.config();
  Provenance p;
  p.command_line = command_line;
  p.model_json = to_json(c.model);
  p.extra = {
      std::string("controller: ") + to_string(c.controller),
      std::string("reset: ") + to_string(c.reset),
      "qbar: " + shortest(c.qbar) + " rad",
      "kp: " + shortest(c.gains.kp) + " N m/rad, kd: " + shortest(c.gains.kd) + " N m s/rad",
      std::string("integrator: ") + to_string(opt.backend) + ", rtol " + shortest(opt.rtol) +
          ", atol " + shortest(opt.atol) + ", t_end " + shortest(opt.t_end) + " s, output_dt " +
          shortest(opt.output_dt) + " s",
  };
  return p;
}

void write_trajectory_csv(const std::string& path, const CompassSystem& sys,
                          const HybridRunResult<4>& r, const Provenance& provenance) {
  SWC_CHECK(r.t.size() == r.x.size(), "trajectory has " + std::to_string(r.t.size()) +
                                          " times but " + std::to_string(r.x.size()) + " states");
  const CompassParams& P = sys.model();
  CsvWriter w(path, provenance);
  w.header({"t", "q1", "q2", "p1", "p2", "qd1", "qd2", "H0", "Hc", "y", "tau"});
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const State4<double>& x = r.x[k];
    const State4<double> z = compass::to_canonical(P, x);
    w.row({r.t[k], x[0], x[1], z[2], z[3], x[2], x[3], compass::energy(P, x),
           compass::controlled_energy(P, x), compass::output_y(x), sys.torque(x)});
  }
  w.commit();
}

void write_events_csv(const std::string& path, const CompassSystem& sys,
                      const HybridRunResult<4>& r, const Provenance& provenance) {
  const CompassParams& P = sys.model();
  CsvWriter w(path, provenance);
  w.header({"t", "guard", "q1_minus", "q2_minus", "p1_minus", "p2_minus", "q1_plus", "q2_plus",
            "p1_plus", "p2_plus", "Hc_minus", "Hc_plus", "impulse_n", "impulse_t",
            "trailing_foot_vn", "liftoff"});
  for (const auto& ev : r.events) {
    const GuardSpec& g = checked_guard(sys, ev.guard);
    const State4<double> zm = compass::to_canonical(P, ev.x_minus);
    const State4<double> zp = compass::to_canonical(P, ev.x_plus);
    const ImpactColumns ic = impact_columns(sys, ev);
    w.row({ev.t, g.name, zm[0], zm[1], zm[2], zm[3], zp[0], zp[1], zp[2], zp[3],
           compass::controlled_energy(P, ev.x_minus), compass::controlled_energy(P, ev.x_plus),
           ic.impulse_n, ic.impulse_t, ic.trailing_foot_vn, ic.liftoff});
  }
  w.commit();
}

}  // namespace swc::io
