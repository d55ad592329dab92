#include "swc/io/five_link_run_io.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/model_file.h"
#include "swc/io/system_run_io.h"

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

double energy(const FiveLinkSystem& sys, const std::array<double, 10>& x) {
  return five_link::energy(sys.robot(), x);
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

void write_five_link_trajectory_csv(const std::string& path, const FiveLinkSystem& sys,
                                    const HybridRunResult<10>& r, const Provenance& provenance) {
  SWC_CHECK(r.t.size() == r.x.size(), "trajectory has " + std::to_string(r.t.size()) +
                                          " times but " + std::to_string(r.x.size()) + " states");
  CsvWriter w(path, provenance);
  std::vector<std::string> head{"t"};
  const auto& names = five_link_state_names();
  head.insert(head.end(), names.begin(), names.end());
  for (const char* c : {"E", "fn", "ft"}) head.emplace_back(c);
  w.header(head);
  const five_link::Input4<double> u{0.0, 0.0, 0.0, 0.0};
  std::vector<CsvCell> cells;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const auto& x = r.x[k];
    const auto f =
        five_link::ground_reaction(sys.robot(), five_link::positions(x), five_link::rates(x), u);
    cells.clear();
    cells.emplace_back(r.t[k]);
    for (double v : x) cells.emplace_back(v);
    cells.emplace_back(energy(sys, x));
    cells.emplace_back(f.normal);
    cells.emplace_back(f.tangent);
    w.row(cells);
  }
  w.commit();
}

void write_five_link_events_csv(const std::string& path, const FiveLinkSystem& sys,
                                const HybridRunResult<10>& r, const Provenance& provenance) {
  CsvWriter w(path, provenance);
  std::vector<std::string> head{"t", "guard"};
  for (const auto& s : five_link_state_names()) head.push_back(s + "_minus");
  for (const auto& s : five_link_state_names()) head.push_back(s + "_plus");
  for (const char* c :
       {"E_minus", "E_plus", "impulse_n", "impulse_t", "lock_impulse_q3", "lock_impulse_q4",
        "in_friction_cone", "trailing_foot_vn", "liftoff", "kinetic_energy_loss"})
    head.emplace_back(c);
  w.header(head);
  std::vector<CsvCell> cells;
  for (const auto& ev : r.events) {
    const GuardSpec& g = checked_guard(sys, ev.guard);
    const FiveLinkImpactColumns k = five_link_impact_columns(sys, ev);
    cells.clear();
    cells.emplace_back(ev.t);
    cells.emplace_back(g.name);
    for (double v : ev.x_minus) cells.emplace_back(v);
    for (double v : ev.x_plus) cells.emplace_back(v);
    for (double v : {energy(sys, ev.x_minus), energy(sys, ev.x_plus), k.impulse_n, k.impulse_t,
                     k.lock_impulse_q3, k.lock_impulse_q4, k.in_friction_cone, k.trailing_foot_vn,
                     k.liftoff, k.kinetic_energy_loss})
      cells.emplace_back(v);
    w.row(cells);
  }
  w.commit();
}

std::string five_link_run_summary_json(
    const FiveLinkSystem& sys, const IntegratorOptions& opt, const HybridRunResult<10>& r,
    double t0, const std::array<double, 10>& x0, const std::string& command_line,
    const std::vector<std::pair<std::string, std::string>>& outputs) {
  using Json = nlohmann::ordered_json;
  const SystemRunInfo info =
      system_run_info(sys, five_link_state_names(), to_json(sys.params()), "five_link");
  const Json base =
      Json::parse(system_run_summary_json(info, run_view(r, t0, x0, opt), command_line, outputs));
  const FiveLinkEventCounts n = count_five_link_events(sys, r);
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json j = Json::object();
  for (const auto& [key, value] : base.items()) {
    j[key] = value;
    if (key == "x_final") {
      j["E0"] = number(energy(sys, x0));
      j["E_final"] = number(energy(sys, r.x_final));
    }
    if (key == "counts") {
      j[key]["heel_strikes"] = n.heel_strikes;
      j[key]["impacts_outside_friction_cone"] = n.outside_friction_cone;
      j[key]["impacts_without_liftoff"] = n.without_liftoff;
    }
  }
  return j.dump(2) + "\n";
}

}  // namespace swc::io
