#include "swc/analysis/sweep.h"

#include <cmath>
#include <numbers>
#include <string>

#include "swc/core/bytes.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/integrate/integrate.h"
#include "swc/models/compass_impact.h"
#include "swc/run/session.h"

namespace swc::analysis {

std::string SweepOptions::invalid_reason() const {
  const auto bad = [](const std::string& name, double v, const std::string& want) {
    return name + " = " + format_double(v) + " is invalid: expected " + want;
  };
  try {
    qbar.validate("qbar");
    q_frac.validate("q_frac");
    pc.validate("pc");
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  if (!(qbar.min > 0.0)) return bad("qbar min", qbar.min, "qbar > 0 [rad]");
  if (!(qbar.max < std::numbers::pi / 4))
    return bad("qbar max", qbar.max, "qbar < pi/4 (R1 reverses p_c beyond)");
  if (!(std::isfinite(q0) && std::abs(q0) < qbar.min))
    return bad("q0", q0, "|q0| < the smallest qbar = " + format_double(qbar.min));
  if (!(std::isfinite(pc0) && pc0 > 0.0)) return bad("pc0", pc0, "pc0 > 0 [kg m^2/s]");
  if (!(q_frac.min > -1.0 && q_frac.max < 1.0))
    return bad("q_frac", q_frac.min <= -1.0 ? q_frac.min : q_frac.max, "-1 < f < 1");
  if (!(std::isfinite(dpc_max) && dpc_max > 0.0)) return bad("dpc_max", dpc_max, "dpc_max > 0");
  if (!(std::isfinite(dy_max) && dy_max > 0.0)) return bad("dy_max", dy_max, "dy_max > 0 [rad]");
  if (search_points < 3) return bad("search_points", search_points, "search_points >= 3");
  if (search_rounds < 1) return bad("search_rounds", search_rounds, "search_rounds >= 1");
  // Runs of the whole sweep: per qbar the reference, the class grid and 4 disturbance searches.
  const double runs =
      static_cast<double>(qbar.n) * (1.0 + static_cast<double>(q_frac.n) * pc.n +
                                     4.0 * static_cast<double>(search_points) * search_rounds);
  if (!(runs <= kMaxGridPoints))
    return bad("runs", runs,
               "qbar n x (1 + q_frac n x pc n + 4 x search_points x search_rounds) <= 1e7");
  if (controller == ControllerKind::None)
    return "controller = none is invalid: expected swc-pd or swc-exact";
  return region.invalid_reason();
}

void SweepOptions::validate() const {
  if (const std::string r = invalid_reason(); !r.empty()) throw InvalidArgument(r);
}

namespace {

/// The first exchange of a run (guard 0 or 1), or null.
const EventRecord<4>* first_exchange(const HybridRunResult<4>& r) {
  for (const auto& e : r.events)
    if (e.guard == 0 || e.guard == 1) return &e;
  return nullptr;
}

}  // namespace

std::vector<SweepPoint> sweep_qbar(const CompassParams& P, const SwcGains& gains,
                                   const SweepOptions& o) {
  P.validate();
  o.validate();
  const double Mc = P.Mc(), G = P.Gc();
  // One switching angle: its reference runs, class grid and disturbance searches (their
  // classify_states maps run inside the block, on this process).
  const auto point = [&](int iq) {
    SweepPoint sp;
    sp.qbar = o.qbar.at(iq);
    CompassSystemConfig cfg;
    cfg.model = P;
    cfg.controller = ControllerKind::SwcPd;
    cfg.reset = ResetKind::Impact;
    cfg.qbar = sp.qbar;
    cfg.gains = gains;
    cfg.validate();
    const double c = std::cos(2.0 * sp.qbar);
    sp.contraction_closed_form = c;
    const double pex2 = o.pc0 * o.pc0 + 2.0 * Mc * G * (std::cos(o.q0) - std::cos(sp.qbar));
    sp.dHc_closed_form = (1.0 - c * c) * pex2 / (2.0 * Mc);

    // Reference run, PD: contraction, energy, steps and time to stop.
    const State4<double> x_ref = state_from(P, o.q0, o.pc0);
    const CompassSystem pd(cfg);
    const IntegratorOptions io = region_integrator_options(o.region);
    const HybridRunResult<4> run = integrate(pd, 0.0, x_ref, io);
    sp.reference = classify_run(pd, x_ref, run, o.region);
    std::string status;
    if (const EventRecord<4>* e = first_exchange(run)) {
      sp.exchange_found = true;
      sp.contraction_pd =
          compass::reduced_momentum(P, e->x_plus) / compass::reduced_momentum(P, e->x_minus);
      sp.dHc_pd =
          compass::controlled_energy(P, e->x_minus) - compass::controlled_energy(P, e->x_plus);
      sp.impact_loss_pd = compass::impact_report(P, e->x_minus).energy_loss;
    } else {
      status =
          "no exchange from the reference state (" + std::string(to_string(run.termination)) + ")";
    }
    // The same with exact zeroing: the state stays on the manifold, so p_c+ / p_c- = cos 2 qbar.
    CompassSystemConfig cfg_exact = cfg;
    cfg_exact.controller = ControllerKind::SwcExact;
    const CompassSystem exact(cfg_exact);
    IntegratorOptions io_exact = io;
    io_exact.record_trajectory = false;
    io_exact.max_events = 1;  // up to the first exchange
    const HybridRunResult<4> run_exact = integrate(exact, 0.0, x_ref, io_exact);
    if (const EventRecord<4>* e = first_exchange(run_exact)) {
      // The event's x_plus includes the exact controller's projection, which keeps p_c.
      sp.contraction_exact =
          compass::reduced_momentum(P, e->x_plus) / compass::reduced_momentum(P, e->x_minus);
    } else {
      sp.contraction_exact = std::numeric_limits<double>::quiet_NaN();
      if (status.empty()) status = "no exchange with exact zeroing";
    }

    // Reference run, class grid and disturbances with the chosen controller.
    cfg.controller = o.controller;
    if (o.controller == ControllerKind::SwcExact) {
      const CompassSystem chosen(cfg);
      const HybridRunResult<4> run_c = integrate(chosen, 0.0, x_ref, io);
      sp.reference = classify_run(chosen, x_ref, run_c, o.region);
    }
    // Class fractions over the grid.
    std::vector<State4<double>> grid;
    for (int i = 0; i < o.q_frac.n; ++i)
      for (int j = 0; j < o.pc.n; ++j)
        grid.push_back(state_from(P, o.q_frac.at(i) * sp.qbar, o.pc.at(j)));
    const auto cls = classify_states(cfg, grid, o.region);
    sp.grid = count_classes(cls);

    // Largest safe disturbances of the reference state.
    const auto search = [&](auto make_state, double max) {
      return largest_safe(max, o.search_points, o.search_rounds, [&](const std::vector<double>& d) {
        std::vector<State4<double>> xs;
        for (double v : d) xs.push_back(make_state(v));
        const auto r = classify_states(cfg, xs, o.region);
        std::vector<bool> s;
        for (const auto& x : r) s.push_back(is_safe(x.cls));
        return s;
      });
    };
    const auto r1 = search([&](double d) { return state_from(P, o.q0, o.pc0 + d); }, o.dpc_max);
    const auto r2 = search([&](double d) { return state_from(P, o.q0, o.pc0 - d); }, o.dpc_max);
    const auto r3 = search([&](double d) { return state_from(P, o.q0, o.pc0, d); }, o.dy_max);
    const auto r4 = search([&](double d) { return state_from(P, o.q0, o.pc0, -d); }, o.dy_max);
    sp.dpc_plus = r1.first;
    sp.dpc_minus = r2.first;
    sp.dy_plus = r3.first;
    sp.dy_minus = r4.first;
    sp.capped = {r1.second, r2.second, r3.second, r4.second};
    if (sp.reference.cls == RegionClass::NumericalFailure)
      status = "reference run failed: " + sp.reference.detail;
    sp.status = status.empty() ? "ok" : status;
    return sp;
  };
  // Every field of a point, in one order, for encode and decode alike (the reference outcome
  // through its own codec).
  const auto fields = [](auto& p, auto&& f, auto&& outcome) {
    f(p.qbar);
    f(p.contraction_closed_form);
    f(p.contraction_exact);
    f(p.contraction_pd);
    f(p.dHc_closed_form);
    f(p.dHc_pd);
    f(p.impact_loss_pd);
    outcome(p.reference);
    f(p.exchange_found);
    f(p.grid.n);
    f(p.grid.total);
    f(p.dpc_plus);
    f(p.dpc_minus);
    f(p.dy_plus);
    f(p.dy_minus);
    f(p.capped);
    f(p.status);
  };
  const auto encode_point = [&](ByteWriter& w, const SweepPoint& p) {
    fields(
        p, [&](const auto& x) { w.put(x); }, [&](const RegionOutcome& r) { encode(w, r); });
  };
  const auto decode_point = [&](ByteReader& r) {
    SweepPoint p;
    fields(
        p, [&](auto& x) { r.get(x); }, [&](RegionOutcome& o) { o = decode_region_outcome(r); });
    return p;
  };
  return run::map_items<SweepPoint>(
      "switching angles", static_cast<std::size_t>(o.qbar.n), 1,
      [&](std::size_t b, std::size_t e) {
        std::vector<SweepPoint> v;
        for (std::size_t i = b; i < e; ++i) v.push_back(point(static_cast<int>(i)));
        return v;
      },
      encode_point, decode_point);
}

}  // namespace swc::analysis
