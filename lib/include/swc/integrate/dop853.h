// swc/integrate/dop853.h — the DOP853 stepper core: one explicit Runge–Kutta step of the
// Dormand–Prince 8(5,3) pair, its 7th-order dense output, the error norm, the step-size
// controller and the initial step, after Hairer, Norsett & Wanner, "Solving Ordinary Differential
// Equations I", 2nd ed., Springer 1993, Sec. II.4 (step size), II.6 (dense output), II.10 and the
// authors' code dop853.f. The coefficients are in dop853_tableau.h.
//
// Problem: y' = f(t, y), y in R^N, one step from (t, y0) to t + h (h may be negative).
//
// Scalar types. The stage arithmetic is templated on the state scalar T and on the time/step type
// H, with straight-line code only (no branch depends on a value of T):
//   T = double,                H = double   the scalar integrator (dop853_hybrid.h);
//   T = ceres::Jet<double, K>, H = double   derivatives of the flow through a step sequence that
//                                           was chosen on the value part (dop853_flow.h);
//   T = ceres::Jet<double, K>, H = T        a step whose length depends on parameters (an event
//                                           time that is a Jet);
//   T = swc::Batch<W>,         H = T        one trajectory per lane with per-lane t and h.
// The decisions (accept/reject, next h) are made on "real" values R = double or R = Batch<W>
// (lane-wise), never on a Jet: error_norm, accept_factor, reject_factor and initial_step take R.
// For a Jet state pass value_of of each component (dop853_flow.h does this).
//
// The call sequence of one step:
//   Workspace<T, N> w;  w.k[0] = f(t, y0);                       // FSAL from the previous step
//   trial_step(f, t, h, y0, w);                                   // 11 evaluations of f
//   R err = error_norm(y0, w.y1, w.err5, w.err3, rtol, atol);     // on values
//   if (err <= 1) {                                               // accept
//     w.k[12] = f(t + h, w.y1);                                   // 1 evaluation
//     build_dense(f, t, h, y0, w, dense);                         // optional: 3 evaluations
//     h_next = h * accept_factor(err, err_old, params);  err_old = max(err, 1e-4);
//     w.k[0] = w.k[12];  y0 = w.y1;
//   } else {
//     h_next = h * reject_factor(err, params);                    // and no growth on the next
//     accept
//   }
// The functor f is called as f(T t, const std::array<T, N>& y) -> std::array<T, N>.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "swc/core/scalar.h"
#include "swc/integrate/dop853_tableau.h"

namespace swc::dop853 {

template <class T, std::size_t N>
using Vec = std::array<T, N>;

/// Mutable workspace of one step (no constant data lives here).
template <class T, std::size_t N>
struct Workspace {
  /// k[0] = f(t, y0) (set by the caller), k[1..11] the stages, k[12] = f(t + h, y1) (set by the
  /// caller after acceptance), k[13..15] the dense-output stages (set by build_dense).
  std::array<Vec<T, N>, tableau::kStagesDense> k;
  Vec<T, N> y1;    ///< the 8th-order solution at t + h
  Vec<T, N> err5;  ///< h sum e5_j k_j: the 5th-order error estimate (units of y)
  Vec<T, N> err3;  ///< h sum (b_j - bhh_j) k_j: the 3rd-order error estimate (units of y)
};

namespace detail {

/// sum_j row.a_j k_j, component n.
template <class T, std::size_t N, int M>
T row_sum(const tableau::Row<M>& row, const std::array<Vec<T, N>, tableau::kStagesDense>& k,
          std::size_t n) {
  T s = k[row.t[0].j][n] * row.t[0].a;
  for (int m = 1; m < M; ++m) s += k[row.t[m].j][n] * row.t[m].a;
  return s;
}

/// y0 + h sum_j row.a_j k_j.
template <class T, class H, std::size_t N, int M>
Vec<T, N> stage_point(const Vec<T, N>& y0, const H& h, const tableau::Row<M>& row,
                      const std::array<Vec<T, N>, tableau::kStagesDense>& k) {
  Vec<T, N> y;
  for (std::size_t n = 0; n < N; ++n) y[n] = y0[n] + row_sum<T, N>(row, k, n) * h;
  return y;
}

/// k[i] = f(t + c_i h, y0 + h sum_j a_ij k_j).
template <int I, class T, class H, std::size_t N, int M, class F>
void stage(F& f, const H& t, const H& h, const Vec<T, N>& y0, const tableau::Row<M>& row,
           std::array<Vec<T, N>, tableau::kStagesDense>& k) {
  k[I] = f(T(t + h * tableau::kC[I]), stage_point(y0, h, row, k));
}

}  // namespace detail

/// The 11 stages k[1..11] of a step of length h from (t, y0), the solution y1 and the two error
/// estimates. On entry w.k[0] must hold f(t, y0). Evaluates f 11 times. Every output is finite
/// whenever f stayed finite; the caller checks.
template <class T, class H, std::size_t N, class F>
void trial_step(F& f, const H& t, const H& h, const Vec<T, N>& y0, Workspace<T, N>& w) {
  namespace tb = tableau;
  detail::stage<1>(f, t, h, y0, tb::kA1, w.k);
  detail::stage<2>(f, t, h, y0, tb::kA2, w.k);
  detail::stage<3>(f, t, h, y0, tb::kA3, w.k);
  detail::stage<4>(f, t, h, y0, tb::kA4, w.k);
  detail::stage<5>(f, t, h, y0, tb::kA5, w.k);
  detail::stage<6>(f, t, h, y0, tb::kA6, w.k);
  detail::stage<7>(f, t, h, y0, tb::kA7, w.k);
  detail::stage<8>(f, t, h, y0, tb::kA8, w.k);
  detail::stage<9>(f, t, h, y0, tb::kA9, w.k);
  detail::stage<10>(f, t, h, y0, tb::kA10, w.k);
  detail::stage<11>(f, t, h, y0, tb::kA11, w.k);
  for (std::size_t n = 0; n < N; ++n) {
    w.y1[n] = y0[n] + detail::row_sum<T, N>(tb::kB, w.k, n) * h;
    w.err5[n] = detail::row_sum<T, N>(tb::kE5, w.k, n) * h;
    w.err3[n] = detail::row_sum<T, N>(tb::kE3, w.k, n) * h;
  }
}

/// The 7th-order continuous extension of an accepted step on [t0, t0 + h] (Hairer's contd8):
///   y(t0 + s h) = r0 + s (r1 + s' (r2 + s (r3 + s' (r4 + s (r5 + s' (r6 + s r7)))))),  s' = 1 - s,
/// with r0 = y0, r1 = y1 - y0, r2 = h k0 - r1, r3 = r1 - h k12 - r2, r4..r7 = h sum d_j k_j.
/// It interpolates y0, y1, f(t0, y0) and f(t0 + h, y1) exactly (to rounding), so consecutive steps
/// join C^1. Valid for 0 <= s <= 1; its error is O(h^8) (one order below y1's local error).
/// at_theta accepts any scalar S for s (double, or a Jet when the evaluation time carries
/// derivatives) and returns the product type of T and S.
template <class T, std::size_t N, class H = double>
struct DenseOutput {
  H t0{};  ///< start of the step
  H h{};   ///< its (signed) length
  std::array<Vec<T, N>, 8> r;

  template <class S>
  auto at_theta(const S& s) const {
    using R = std::remove_cvref_t<decltype(std::declval<T>() * std::declval<S>())>;
    const S s1 = S(1.0) - s;
    std::array<R, N> y;
    for (std::size_t n = 0; n < N; ++n) {
      const R par = r[4][n] + s * (r[5][n] + s1 * (r[6][n] + s * r[7][n]));
      y[n] = r[0][n] + s * (r[1][n] + s1 * (r[2][n] + s * (r[3][n] + s1 * par)));
    }
    return y;
  }
  /// The interpolant at time t (t0 <= t <= t0 + h for h > 0).
  template <class S>
  auto at_time(const S& t) const {
    return at_theta((t - t0) / h);
  }
};

/// The dense output of an accepted step. On entry w holds k[0..11] and y1 of trial_step and
/// k[12] = f(t + h, y1). Computes k[13..15] (3 evaluations of f) and d.
template <class T, class H, std::size_t N, class F>
void build_dense(F& f, const H& t, const H& h, const Vec<T, N>& y0, Workspace<T, N>& w,
                 DenseOutput<T, N, H>& d) {
  namespace tb = tableau;
  detail::stage<13>(f, t, h, y0, tb::kA13, w.k);
  detail::stage<14>(f, t, h, y0, tb::kA14, w.k);
  detail::stage<15>(f, t, h, y0, tb::kA15, w.k);
  d.t0 = t;
  d.h = h;
  for (std::size_t n = 0; n < N; ++n) {
    const T dy = w.y1[n] - y0[n];
    const T bspl = w.k[0][n] * h - dy;
    d.r[0][n] = y0[n];
    d.r[1][n] = dy;
    d.r[2][n] = bspl;
    d.r[3][n] = dy - w.k[12][n] * h - bspl;
    d.r[4][n] = detail::row_sum<T, N>(tb::kD4, w.k, n) * h;
    d.r[5][n] = detail::row_sum<T, N>(tb::kD5, w.k, n) * h;
    d.r[6][n] = detail::row_sum<T, N>(tb::kD6, w.k, n) * h;
    d.r[7][n] = detail::row_sum<T, N>(tb::kD7, w.k, n) * h;
  }
}

/// Hairer's error measure of DOP853 (dop853.f), from the h-scaled estimates of trial_step:
///   sk_n  = atol + rtol max(|y0_n|, |y1_n|)
///   E5 = sum_n (err5_n / sk_n)^2,   E3 = sum_n (err3_n / sk_n)^2
///   err = E5 / sqrt(N (E5 + 0.01 E3))       (err = 0 when both vanish)
/// The step is acceptable when err <= 1. err behaves like O(h^8) for small h (the 3rd-order
/// estimate only damps the 5th-order one). R = double or a SIMD batch (lane-wise). A non-finite
/// input gives a non-finite err.
template <class R, std::size_t N>
R error_norm(const Vec<R, N>& y0, const Vec<R, N>& y1, const Vec<R, N>& err5, const Vec<R, N>& err3,
             double rtol, double atol) {
  using std::abs;
  using std::max;
  using std::sqrt;
  R e5(0.0), e3(0.0);
  for (std::size_t n = 0; n < N; ++n) {
    const R sk = R(atol) + R(rtol) * max(abs(y0[n]), abs(y1[n]));
    const R q5 = err5[n] / sk, q3 = err3[n] / sk;
    e5 += q5 * q5;
    e3 += q3 * q3;
  }
  R deno = e5 + R(0.01) * e3;
  deno = select(deno <= R(0.0), R(1.0), deno);
  return e5 / sqrt(R(static_cast<double>(N)) * deno);
}

/// Hairer's step-size controller with optional PI stabilisation (Sec. IV.2 of Hairer & Wanner II;
/// dop853.f's SAFE, FAC1, FAC2, BETA).
struct ControllerParams {
  double safety = 0.9;    ///< the factor multiplying the optimal step, 0 < safety < 1
  double facmin = 0.333;  ///< the smallest h_new / h, 0 < facmin <= 1
  double facmax = 6.0;    ///< the largest h_new / h, >= 1
  double beta = 0.0;      ///< PI stabilisation, 0 <= beta <= 0.2 (0: off; 0.04 a common choice)
};

/// h_new / h after an accepted step with error err <= 1; err_old is max(err, 1e-4) of the
/// previous accepted step (1e-4 at a start):
///   fac = err^(1/8 - beta/5) / err_old^beta / safety,  h_new / h = 1 / clamp(fac, 1/facmax,
///   1/facmin).
/// After a rejected step the caller must not let the next accepted step grow h (min with 1).
/// err^(1/8 - beta/5). For beta = 0 (the default) as three square roots: correctly rounded, so
/// the step sequence is the same bit for bit on every SIMD width (xsimd's pow is not).
template <class R>
R controller_power(const R& err, const ControllerParams& p) {
  using std::pow;
  using std::sqrt;
  if (p.beta == 0.0) return sqrt(sqrt(sqrt(err)));
  return pow(err, R(0.125 - 0.2 * p.beta));
}

template <class R>
R accept_factor(const R& err, const R& err_old, const ControllerParams& p) {
  using std::max;
  using std::min;
  using std::pow;
  const R fac11 = controller_power(err, p);
  const R fac = (p.beta == 0.0 ? fac11 : fac11 / pow(err_old, R(p.beta))) / R(p.safety);
  return R(1.0) / max(R(1.0 / p.facmax), min(R(1.0 / p.facmin), fac));
}

/// h_new / h after a rejected step (err > 1):  1 / min(1/facmin, err^(1/8 - beta/5) / safety).
template <class R>
R reject_factor(const R& err, const ControllerParams& p) {
  using std::min;
  const R fac11 = controller_power(err, p);
  return R(1.0) / min(R(1.0 / p.facmin), fac11 / R(p.safety));
}

/// Hairer's initial step (dop853.f, HINIT), as a positive length:
///   sk = atol + rtol |y0|,  d0 = |y0/sk|,  d1 = |f0/sk|       (Euclidean norms)
///   h0 = 0.01 d0/d1  (1e-6 if d0 or d1^2 <= 1e-10),  h0 = min(h0, hmax)
///   f1 = f(t0 + dir h0, y0 + dir h0 f0),  d2 = |(f1 - f0)/sk| / h0
///   h1 = (0.01 / max(d1, d2))^(1/8)  (max(1e-6, 1e-3 h0) if max(d1, d2) <= 1e-15)
///   h  = min(100 h0, h1, hmax).
/// dir = +1 or -1 is the direction of integration. Evaluates f once (the caller counts it).
template <class R, std::size_t N, class F>
R initial_step(F& f, const R& t0, const Vec<R, N>& y0, const Vec<R, N>& f0, const R& hmax,
               double rtol, double atol, double dir) {
  using std::abs;
  using std::max;
  using std::min;
  using std::pow;
  using std::sqrt;
  R dnf(0.0), dny(0.0);
  for (std::size_t n = 0; n < N; ++n) {
    const R sk = R(atol) + R(rtol) * abs(y0[n]);
    dnf += (f0[n] / sk) * (f0[n] / sk);
    dny += (y0[n] / sk) * (y0[n] / sk);
  }
  R h = select((dnf <= R(1e-10)) | (dny <= R(1e-10)), R(1e-6), R(0.01) * sqrt(dny / dnf));
  h = min(h, hmax);
  Vec<R, N> y1;
  for (std::size_t n = 0; n < N; ++n) y1[n] = y0[n] + R(dir) * h * f0[n];
  const Vec<R, N> f1 = f(t0 + R(dir) * h, y1);
  R der2(0.0);
  for (std::size_t n = 0; n < N; ++n) {
    const R sk = R(atol) + R(rtol) * abs(y0[n]);
    der2 += ((f1[n] - f0[n]) / sk) * ((f1[n] - f0[n]) / sk);
  }
  der2 = sqrt(der2) / h;
  const R der12 = max(abs(der2), sqrt(dnf));
  const R h1 = select(der12 <= R(1e-15), max(R(1e-6), h * R(1e-3)),
                      pow(R(0.01) / der12, R(1.0 / tableau::kOrder)));
  return min(min(R(100.0) * h, h1), hmax);
}

}  // namespace swc::dop853
