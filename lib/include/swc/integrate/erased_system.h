// swc/integrate/erased_system.h — a type-erased view of a hybrid system, for backends that are
// not templates (CVODES lives in a .cc file and sees the system only through this view).
//
// The view has a runtime dimension n = dim and m = num_guards() guards, and forwards to the typed
// system of hybrid/compass_system.h (the concept is described there):
//   rhs(t, x, f)              f = dx/dt(t, x)                       x, f: n doubles
//   jacobian(t, x, J)         J = df/dx, column-major, J[i + n j] = df_i/dx_j   J: n*n doubles
//                             (exact, by a ceres::Jet<double, n> pass through rhs)
//   guards(t, x, g)           g_i(t, x) for i < m                   g: m doubles
//   admissible(i, t, x)       whether a crossing of guard i at (t, x) counts (event_rules.h rule 1)
//   reset(i, t, x, y)         y = the reset of guard i applied to x  x, y: n doubles
//   segment_start(t, x, j)    event_rules.h rule 2 (events::fires_at_segment_start) on the typed
//                             system, j the guard just reset (-1 at t0): the guard that fires at
//                             once at a segment start, or -1
//   guard_rates(t, x, r)      r_i = dg_i/dt = grad g_i . f + dg_i/dt|x, exact (one-direction Jet,
//                             events::guard_rates)                  r: m doubles
//   guard_gradient(i, t, x, gx, gt)
//                             gx = dg_i/dx (n doubles), *gt = partial dg_i/dt (exact, Jets)
//   reset_jacobian(i, t, x, rx, rt)
//                             rx = dR_i/dx column-major (n*n), rt = partial dR_i/dt (n), exact
// The derivative members (jacobian, guard_rates, guard_gradient, reset_jacobian) need rhs, guards
// and reset on ceres::Jet<double, n> and ceres::Jet<double, 1>; they are used by the CVODES
// backend (Newton iteration) and its forward sensitivities (the saltation at events).
// All pointers are to caller-owned arrays of the stated size; nothing is retained.
//
//   CompassSystem sys(config);
//   ErasedSystem view = erase(sys);   // a view: sys must outlive view
//   view.rhs(0.0, x.data(), f.data());
#pragma once

#include <ceres/jet.h>

#include <array>
#include <functional>
#include <vector>

#include "swc/hybrid/guard.h"
#include "swc/integrate/event_rules.h"

namespace swc {

struct ErasedSystem {
  int dim = 0;                   ///< n, the state dimension
  std::vector<GuardSpec> specs;  ///< the m guards: name, direction, action, termination, constraint

  std::function<void(double t, const double* x, double* f)> rhs;
  std::function<void(double t, const double* x, double* jac)> jacobian;
  std::function<void(double t, const double* x, double* g)> guards;
  std::function<bool(int i, double t, const double* x)> admissible;
  std::function<void(int i, double t, const double* x, double* y)> reset;
  std::function<int(double t, const double* x, int just_fired)> segment_start;
  std::function<void(double t, const double* x, double* r)> guard_rates;
  std::function<void(int i, double t, const double* x, double* gx, double* gt)> guard_gradient;
  std::function<void(int i, double t, const double* x, double* rx, double* rt)> reset_jacobian;

  int num_guards() const { return static_cast<int>(specs.size()); }
};

/// The erased view of sys (captured by reference: sys must outlive the returned object).
template <class Sys>
ErasedSystem erase(const Sys& sys) {
  constexpr int n = Sys::kDim;
  using State = std::array<double, n>;
  const auto load = [](const double* x) {
    State s;
    for (int k = 0; k < n; ++k) s[k] = x[k];
    return s;
  };
  ErasedSystem e;
  e.dim = n;
  for (int i = 0; i < sys.num_guards(); ++i) e.specs.push_back(sys.guard(i));
  e.rhs = [&sys, load](double t, const double* x, double* f) {
    const State d = sys.rhs(t, load(x));
    for (int k = 0; k < n; ++k) f[k] = d[k];
  };
  e.jacobian = [&sys](double t, const double* x, double* jac) {
    using J = ceres::Jet<double, n>;
    std::array<J, n> xj;
    for (int k = 0; k < n; ++k) xj[k] = J(x[k], k);
    const std::array<J, n> fj = sys.rhs(J(t), xj);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) jac[i + n * j] = fj[i].v[j];
  };
  e.guards = [&sys, load](double t, const double* x, double* g) {
    const auto v = sys.guards(t, load(x));
    for (int i = 0; i < sys.num_guards(); ++i) g[i] = v[i];
  };
  e.admissible = [&sys, load](int i, double t, const double* x) {
    return sys.admissible(i, t, load(x));
  };
  e.reset = [&sys, load](int i, double t, const double* x, double* y) {
    const State r = sys.reset(i, t, load(x));
    for (int k = 0; k < n; ++k) y[k] = r[k];
  };
  e.segment_start = [&sys, load](double t, const double* x, int just_fired) {
    const auto i = events::fires_at_segment_start(
        sys, t, load(x), just_fired >= 0 ? std::optional<int>(just_fired) : std::nullopt);
    return i ? *i : -1;
  };
  e.guard_rates = [&sys, load](double t, const double* x, double* r) {
    const auto v = events::guard_rates(sys, t, load(x));
    for (int i = 0; i < sys.num_guards(); ++i) r[i] = v[i];
  };
  // Partial derivatives in x by one Jet<n> pass (t held), in t by one Jet<1> pass (x held).
  using Jn = ceres::Jet<double, n>;
  using J1 = ceres::Jet<double, 1>;
  const auto jets_x = [](const double* x) {
    std::array<Jn, n> xj;
    for (int k = 0; k < n; ++k) xj[k] = Jn(x[k], k);
    return xj;
  };
  const auto jets_t = [](const double* x) {
    std::array<J1, n> xj;
    for (int k = 0; k < n; ++k) xj[k] = J1(x[k]);
    return xj;
  };
  e.guard_gradient = [&sys, jets_x, jets_t](int i, double t, const double* x, double* gx,
                                            double* gt) {
    const auto gj = sys.guards(Jn(t), jets_x(x));
    for (int k = 0; k < n; ++k) gx[k] = gj[i].v[k];
    *gt = sys.guards(J1(t, 0), jets_t(x))[i].v[0];
  };
  e.reset_jacobian = [&sys, jets_x, jets_t](int i, double t, const double* x, double* rx,
                                            double* rt) {
    const std::array<Jn, n> yj = sys.reset(i, Jn(t), jets_x(x));
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) rx[r + n * c] = yj[r].v[c];
    const std::array<J1, n> yt = sys.reset(i, J1(t, 0), jets_t(x));
    for (int r = 0; r < n; ++r) rt[r] = yt[r].v[0];
  };
  return e;
}

}  // namespace swc
