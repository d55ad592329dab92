// tests/hybrid/hybrid_system_test.cc — the hybrid-system concepts (hybrid/hybrid_system.h): every
// system swc ships satisfies them on the scalar types its tools use (and the compass's charts,
// orbits/chart.h, are charts of it), a system with a missing or mistyped member does not, and
// systems far larger than the compass (24 states and more, with controller states appended) are
// admitted and run through the event driver.
#include "swc/hybrid/hybrid_system.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "common/canonical_systems.h"
#include "swc/core/simd.h"
#include "swc/hybrid/compass_charts.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/reduced_system.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/models/rimless_wheel.h"
#include "swc/orbits/chart.h"
#include "swc/orbits/section_map.h"

namespace swc {
namespace {

static_assert(DifferentiableSystem<CompassSystem>);
static_assert(DifferentiableSystem<ReducedSystem>);
static_assert(DifferentiableSystem<RimlessWheel>);
static_assert(DifferentiableSystem<BasicCompassSystem<ceres::Jet<double, 5>>>);  // Jet parameters
static_assert(ConservativeSystem<CompassSystem>);
static_assert(!ConservativeSystem<RimlessWheel>);
static_assert(orbits::SquareChartOf<CompassCanonicalChart, CompassSystem>);
static_assert(orbits::ChartOf<CompassTouchdownChart, CompassSystem>);
static_assert(!orbits::SquareChartOf<CompassTouchdownChart, CompassSystem>);
static_assert(DifferentiableSystem<testing::BouncingBall>);
static_assert(DifferentiableSystem<testing::WallOscillator>);
static_assert(DifferentiableSystem<testing::VibratingTableBall>);
#if XSIMD_WITH_FMA3_AVX2
static_assert(BatchableSystem<CompassSystem, Batch<4>>);
static_assert(BatchableSystem<RimlessWheel, Batch<4>>);
#endif

/// A system with every member but the reset.
struct NoReset {
  static constexpr int kDim = 1;
  static constexpr int kMaxGuards = 1;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const {
    static const GuardSpec s{"g"};
    return s;
  }
  template <class T>
  std::array<T, 1> rhs(const T&, const std::array<T, 1>& x) const {
    return x;
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 1>& x) const {
    return x;
  }
  bool admissible(int, double, const std::array<double, 1>&) const { return true; }
};
static_assert(!HybridSystem<NoReset>);

/// A guard array of the wrong length (kMaxGuards says 2, guards returns 1).
struct WrongGuardCount : NoReset {
  static constexpr int kMaxGuards = 2;
  template <class T>
  std::array<T, 1> reset(int, const T&, const std::array<T, 1>& x) const {
    return x;
  }
};
static_assert(!HybridSystem<WrongGuardCount>);

/// Flow on double only: a hybrid system, but not a differentiable one.
struct DoubleOnly : NoReset {
  std::array<double, 1> rhs(double, const std::array<double, 1>& x) const { return x; }
  template <class T>
  std::array<T, 1> reset(int, const T&, const std::array<T, 1>& x) const {
    return x;
  }
};
static_assert(HybridSystem<DoubleOnly>);
static_assert(!DifferentiableSystem<DoubleOnly>);

/// K decoupled oscillators x_k'' = -w_k^2 x_k (2K states) plus an integrator state c' = x_0
/// appended after them (a controller state), with a guard on oscillator 0: x_0 crosses zero
/// downwards, reset v_0 -> -v_0 (a wall at x_0 = 0). Closed form from x_k = 1, v_k = 0: the wall
/// is hit at t = pi / (2 w_0) with v_0 = -w_0; the other oscillators are at cos(w_k t).
template <int K>
struct OscillatorBank {
  static constexpr int kDim = 2 * K + 1;
  static constexpr int kMaxGuards = 1;
  int num_guards() const { return 1; }
  const GuardSpec& guard(int) const {
    static const GuardSpec s{"wall", Direction::Falling, GuardAction::Reset, Termination::Fell};
    return s;
  }
  static double omega(int k) { return 1.0 + 0.25 * k; }
  template <class T>
  std::array<T, kDim> rhs(const T&, const std::array<T, kDim>& x) const {
    std::array<T, kDim> f;
    for (int k = 0; k < K; ++k) {
      f[2 * k] = x[2 * k + 1];
      f[2 * k + 1] = T(-omega(k) * omega(k)) * x[2 * k];
    }
    f[2 * K] = x[0];
    return f;
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, kDim>& x) const {
    return {x[0]};
  }
  bool admissible(int, double, const std::array<double, kDim>&) const { return true; }
  template <class T>
  std::array<T, kDim> reset(int, const T&, const std::array<T, kDim>& x) const {
    std::array<T, kDim> y = x;
    y[1] = -x[1];
    return y;
  }
};
static_assert(DifferentiableSystem<OscillatorBank<12>>);  // 25 states

TEST(HybridSystem, A25StateSystemWithAControllerStateRunsThroughTheEventDriver) {
  constexpr int K = 12;
  using Sys = OscillatorBank<K>;
  std::array<double, Sys::kDim> x0{};
  for (int k = 0; k < K; ++k) x0[2 * k] = 1.0;
  IntegratorOptions o;
  o.t_end = 2.0;  // one wall hit, at pi/2 (the next is at 3 pi/2)
  o.rtol = 1e-12;
  o.atol = 1e-14;
  const auto r = integrate_dop853(Sys{}, 0.0, x0, o);
  ASSERT_EQ(r.events.size(), 1u) << r.message;
  const double te = std::acos(-1.0) / 2.0;
  EXPECT_NEAR(r.events[0].t, te, 1e-11);
  for (int k = 1; k < K; ++k)
    EXPECT_NEAR(r.events[0].x_minus[2 * k], std::cos(Sys::omega(k) * te), 1e-10) << k;
  EXPECT_NEAR(r.events[0].x_minus[2 * K], 1.0, 1e-10);  // integral of cos t over [0, pi/2]
  // The Jet first-event map on the same system: d(t_e)/d(x_0) = -(dg/dx . dx/dx0) / gdot with
  // g = x_0: dx_0(t_e)/dx_0(0) = cos(t_e) = 0 and dx_0/dv_0(0) = sin(t_e) = 1, gdot = -1, so
  // dt_e/dv_0(0) = 1 and dt_e/dx_0(0) = 0; the appended state c = integral of x_0 has
  // dc/dx_0(0) = sin(t_e) + x_0'(t_e) dt_e/dx_0 = 1.
  using J = ceres::Jet<double, Sys::kDim>;
  std::array<J, Sys::kDim> xj;
  for (int n = 0; n < Sys::kDim; ++n) xj[n] = J(x0[n], n);
  orbits::MapOptions so;
  so.rtol = 1e-12;
  so.atol = 1e-14;
  so.t_max = 2.0;
  const auto ev = orbits::flow_to_event(Sys{}, 0.0, xj, std::nullopt, so);
  ASSERT_EQ(ev.status, orbits::SectionStatus::Ok) << ev.message;
  EXPECT_NEAR(ev.t.a, te, 1e-12);
  EXPECT_NEAR(ev.t.v[0], 0.0, 1e-9);
  EXPECT_NEAR(ev.t.v[1], 1.0, 1e-9);
  EXPECT_NEAR(ev.x[2 * K].v[0], 1.0, 1e-9);
}

}  // namespace
}  // namespace swc
