#include "swc/io/five_link_run_io.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/model_file.h"

namespace swc::io {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

const GuardSpec& checked_guard(const FiveLinkSystem& sys, int guard) {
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

const std::vector<std::string>& five_link_state_names() {
  static const std::vector<std::string> names = {"q1",  "q2",  "q3",  "q4",  "q5",
                                                 "qd1", "qd2", "qd3", "qd4", "qd5"};
  return names;
}

FiveLinkImpactColumns five_link_impact_columns(const FiveLinkSystem& sys,
                                               const EventRecord<10>& ev) {
  if (checked_guard(sys, ev.guard).action != GuardAction::Reset)
    return {kNan, kNan, kNan, kNan, kNan, kNan, kNan, kNan};
  const auto imp = five_link::impact(sys.robot(), ev.x_minus);
  return {imp.foot_impulse.normal,
          imp.foot_impulse.tangent,
          imp.lock_impulse[0],
          imp.lock_impulse[1],
          five_link::in_friction_cone(imp.foot_impulse) ? 1.0 : 0.0,
          imp.trailing_foot_vn,
          imp.trailing_foot_vn > 0.0 ? 1.0 : 0.0,
          imp.kinetic_energy_loss};
}

FiveLinkEventCounts count_five_link_events(const FiveLinkSystem& sys,
                                           const HybridRunResult<10>& r) {
  FiveLinkEventCounts c;
  for (const auto& ev : r.events) {
    ++c.events;
    if (checked_guard(sys, ev.guard).action != GuardAction::Reset) continue;
    ++c.heel_strikes;
    const FiveLinkImpactColumns k = five_link_impact_columns(sys, ev);
    if (k.in_friction_cone != 1.0) ++c.outside_friction_cone;
    if (k.liftoff != 1.0) ++c.without_liftoff;
  }
  return c;
}

Provenance five_link_provenance(const FiveLinkSystem& sys, const IntegratorOptions& opt,
                                const std::string& command_line) {
  Provenance p;
  p.command_line = command_line;
  p.model_json = to_json(sys.params());
  p.extra = {"controller: none (passive; leg springs k_l, r0, dampers c_l)",
             std::string("integrator: ") + to_string(opt.backend) + ", rtol " + shortest(opt.rtol) +
                 ", atol " + shortest(opt.atol) + ", t_end " + shortest(opt.t_end) +
                 " s, output_dt " + shortest(opt.output_dt) + " s"};
  return p;
}

}  // namespace swc::io
