// swc/hybrid/reduced_system.h — the reduced SWC model (Proposition 3.1) as a hybrid system.
//
// State (q, p) = (q1, p1 + p2) on the zero-dynamics manifold y = ydot = 0 (models/reduced_swc.h):
//   qdot = p / M_c,   pdot = G sin q,   H_c = p^2 / (2 M_c) + G cos q,
// with the leg exchange of eq. (12):
//   0 "exchange+":  g = q - qbar, Rising      1 "exchange-":  g = -q - qbar, Rising
// and the reset ResetKind::Ideal  (q, p) -> (-q, p)  (the mirror R restricted to the manifold) or
// ResetKind::Impact (q, p) -> (-q, cos(2 q) p)  (R1 on the manifold, docs/derivation.md §7).
// No fall guard: the state stays in M_i = {|q| <= qbar}. It satisfies the hybrid-system concept of
// hybrid/compass_system.h, so every integrator (scalar, batched, CVODES) runs it.
//
//   ReducedSystem sys({reduced::ReducedParams::from(P), ResetKind::Impact, 0.3});
//   auto r = swc::integrate(sys, 0.0, {-0.3, 1.5}, opt);
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "swc/core/validate.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/guard.h"
#include "swc/models/reduced_swc.h"

namespace swc {

struct ReducedSystemConfig {
  reduced::ReducedParams params{};
  ResetKind reset = ResetKind::Impact;
  double qbar = 0.3;  ///< [rad], 0 < qbar < pi/2

  /// Throws swc::InvalidArgument naming the parameter.
  void validate() const {
    require(std::isfinite(params.Mc) && params.Mc > 0.0, "Mc", params.Mc, "M_c > 0 [kg m^2]");
    require(std::isfinite(params.G) && params.G > 0.0, "G", params.G, "G > 0 [N m]");
    require(std::isfinite(qbar) && qbar > 0.0 && qbar < std::numbers::pi / 2, "qbar", qbar,
            "0 < qbar < pi/2 [rad]");
  }
};

class ReducedSystem {
 public:
  static constexpr int kDim = 2;
  static constexpr int kMaxGuards = 2;

  explicit ReducedSystem(const ReducedSystemConfig& c) : cfg_(c) { cfg_.validate(); }

  const ReducedSystemConfig& config() const { return cfg_; }
  int num_guards() const { return 2; }
  const GuardSpec& guard(int i) const { return specs_[i]; }

  template <class T>
  std::array<T, 2> rhs(const T& /*t*/, const std::array<T, 2>& x) const {
    return reduced::flow(cfg_.params, x);
  }
  template <class T>
  std::array<T, 2> guards(const T& /*t*/, const std::array<T, 2>& x) const {
    return {x[0] - T(cfg_.qbar), -x[0] - T(cfg_.qbar)};
  }
  bool admissible(int, double, const std::array<double, 2>&) const { return true; }
  template <class T>
  std::array<T, 2> reset(int /*i*/, const T& /*t*/, const std::array<T, 2>& x) const {
    return cfg_.reset == ResetKind::Ideal ? reduced::ideal_reset(x) : reduced::impact_reset(x);
  }

 private:
  ReducedSystemConfig cfg_;
  std::array<GuardSpec, 2> specs_{
      GuardSpec{"exchange+", Direction::Rising, GuardAction::Reset, Termination::Fell},
      GuardSpec{"exchange-", Direction::Rising, GuardAction::Reset, Termination::Fell}};
};

}  // namespace swc
