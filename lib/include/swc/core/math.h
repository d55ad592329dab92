// swc/core/math.h — the one overload set for sin and cos that the physics calls.
//
//   math::sin(x), math::cos(x)   for x of type double, ceres::Jet<double, N> or swc::Batch<W>;
//   math::sincos(x, s, c)        both at the cost of one: s and c equal sin(x) and cos(x) bit
//                                for bit (one kernel call computes both; call it when a formula
//                                needs both of one angle).
//   math::sincos_n(x, s, c)      the same for an array of angles, the kernels interleaved (faster
//                                than one call after another); the same bits.
//
// Jets take their value from the double kernel and their derivative from the chain rule; other
// scalar types use their own sin/cos. double and SIMD batches share one kernel, written
// once below with every multiply-add fused explicitly, so that it rounds identically in every
// lane of every width and in the scalar path: a trajectory's bits do not depend on how it was
// batched. (xsimd's own sin/cos do not have this property: their AVX2 and AVX-512 variants
// differ in the last bit unless the compiler happens to contract the same expressions.)
//
// Kernel. k = nearest integer to x 2/pi; r = x - k pi/2 by a two-term Cody–Waite reduction with
// fused multiply-adds (pi/2 = P1 + P2, P1 the double nearest pi/2); sin r and cos r on
// |r| <= pi/4 by the minimax polynomials of fdlibm's __kernel_sin and __kernel_cos (Sun
// Microsystems, 1993; coefficients are the published ones); the quadrant k mod 4 selects and
// signs them. Accuracy: within 2 ulp of the correctly rounded result for |x| <= 1e5 (tested
// against libm in tests/core/math_test.cc); beyond that the reduction loses accuracy (not used:
// swc's angles are a few radians).
#pragma once

#include <ceres/jet.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "swc/core/simd.h"

namespace swc::math {

namespace detail {

/// a b + c rounded once. (xsimd 8.1 has no AVX-512 fma kernel and falls back to a * b + c, two
/// roundings; the intrinsic is called directly there.)
inline double fma(double a, double b, double c) {
  return std::fma(a, b, c);
}
template <class A>
xsimd::batch<double, A> fma(const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b,
                            const xsimd::batch<double, A>& c) {
#if XSIMD_WITH_AVX512F
  if constexpr (std::is_same_v<A, xsimd::avx512f>) {
    return xsimd::batch<double, A>(_mm512_fmadd_pd(a, b, c));
  }
#endif
  return xsimd::fma(a, b, c);
}
inline double nearest(double x) {
  return std::nearbyint(x);
}
template <class A>
xsimd::batch<double, A> nearest(const xsimd::batch<double, A>& x) {
  return xsimd::nearbyint(x);
}
inline double floor(double x) {
  return std::floor(x);
}
template <class A>
xsimd::batch<double, A> floor(const xsimd::batch<double, A>& x) {
  return xsimd::floor(x);
}

/// sin and cos of x[0..K) for T = double or a batch, the K kernels interleaved step by step:
/// each kernel alone is a chain of dependent multiply-adds, so that one after another they are
/// latency-bound; interleaved, their independent steps fill the pipeline. Every value takes
/// exactly the operations of the one-angle kernel, so s[j], c[j] do not depend on K or on the
/// other angles. Always inlined: a caller that needs only sin or only cos drops the final
/// selection of the other.
template <class T, int K>
[[gnu::always_inline]] inline void sincos_kernel_n(const T* x, T* s, T* c) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kP1 = 1.57079632679489655800e+00;  // the double nearest pi/2
  constexpr double kP2 = 6.12323399573676603587e-17;  // pi/2 - kP1
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  T k[K], r[K], z[K], ps[K], pc[K];
  for (int j = 0; j < K; ++j) k[j] = nearest(x[j] * T(kTwoOverPi));
  for (int j = 0; j < K; ++j) r[j] = fma(-k[j], T(kP1), x[j]);
  for (int j = 0; j < K; ++j) r[j] = fma(-k[j], T(kP2), r[j]);
  for (int j = 0; j < K; ++j) z[j] = r[j] * r[j];
  for (int j = 0; j < K; ++j) {
    ps[j] = fma(T(S6), z[j], T(S5));
    pc[j] = fma(T(C6), z[j], T(C5));
  }
  for (int j = 0; j < K; ++j) {
    ps[j] = fma(ps[j], z[j], T(S4));
    pc[j] = fma(pc[j], z[j], T(C4));
  }
  for (int j = 0; j < K; ++j) {
    ps[j] = fma(ps[j], z[j], T(S3));
    pc[j] = fma(pc[j], z[j], T(C3));
  }
  for (int j = 0; j < K; ++j) {
    ps[j] = fma(ps[j], z[j], T(S2));
    pc[j] = fma(pc[j], z[j], T(C2));
  }
  for (int j = 0; j < K; ++j) {
    ps[j] = fma(ps[j], z[j], T(S1));
    pc[j] = fma(pc[j], z[j], T(C1));
  }
  for (int j = 0; j < K; ++j) {
    const T sr = fma(r[j] * z[j], ps[j], r[j]);
    const T hz = T(0.5) * z[j];
    const T w = T(1.0) - hz;
    const T cr = w + (((T(1.0) - w) - hz) + (z[j] * z[j]) * pc[j]);
    // Quadrant n = k mod 4 in {0, 1, 2, 3}, exactly, in floating point.
    const T n = k[j] - T(4.0) * floor(k[j] * T(0.25));
    const auto odd = (n == T(1.0)) | (n == T(3.0));
    const auto sin_negative = n >= T(2.0);
    const auto cos_negative = (n == T(1.0)) | (n == T(2.0));
    const T s0 = swc::select(odd, cr, sr);
    const T c0 = swc::select(odd, sr, cr);
    s[j] = swc::select(sin_negative, -s0, s0);
    c[j] = swc::select(cos_negative, -c0, c0);
  }
}

/// sin and cos of one x: the kernel above with K = 1.
template <class T>
[[gnu::always_inline]] inline void sincos_kernel(const T& x, T& s, T& c) {
  sincos_kernel_n<T, 1>(&x, &s, &c);
}

}  // namespace detail

[[gnu::always_inline]] inline double sin(double x) {
  double s, c;
  detail::sincos_kernel(x, s, c);
  return s;
}
[[gnu::always_inline]] inline double cos(double x) {
  double s, c;
  detail::sincos_kernel(x, s, c);
  return c;
}
template <class A>
[[gnu::always_inline]] inline xsimd::batch<double, A> sin(const xsimd::batch<double, A>& x) {
  xsimd::batch<double, A> s, c;
  detail::sincos_kernel(x, s, c);
  return s;
}
template <class A>
[[gnu::always_inline]] inline xsimd::batch<double, A> cos(const xsimd::batch<double, A>& x) {
  xsimd::batch<double, A> s, c;
  detail::sincos_kernel(x, s, c);
  return c;
}
/// Jets: the value from the same kernel as double (so a Jet's value part equals the double
/// path's bit for bit), the derivative by the chain rule. Nested Jets go through ceres.
template <int N>
ceres::Jet<double, N> sin(const ceres::Jet<double, N>& x) {
  double s, c;
  detail::sincos_kernel(x.a, s, c);
  return ceres::Jet<double, N>(s, c * x.v);
}
template <int N>
ceres::Jet<double, N> cos(const ceres::Jet<double, N>& x) {
  double s, c;
  detail::sincos_kernel(x.a, s, c);
  return ceres::Jet<double, N>(c, -s * x.v);
}
template <class S, int N>
ceres::Jet<S, N> sin(const ceres::Jet<S, N>& x) {
  return ceres::sin(x);
}
template <class S, int N>
ceres::Jet<S, N> cos(const ceres::Jet<S, N>& x) {
  return ceres::cos(x);
}

/// sin x and cos x from one kernel call (double and batches), equal bit for bit to sin(x), cos(x).
[[gnu::always_inline]] inline void sincos(double x, double& s, double& c) {
  detail::sincos_kernel(x, s, c);
}
template <class A>
[[gnu::always_inline]] inline void sincos(const xsimd::batch<double, A>& x,
                                          xsimd::batch<double, A>& s, xsimd::batch<double, A>& c) {
  detail::sincos_kernel(x, s, c);
}
template <int N>
void sincos(const ceres::Jet<double, N>& x, ceres::Jet<double, N>& s, ceres::Jet<double, N>& c) {
  double sv, cv;
  detail::sincos_kernel(x.a, sv, cv);
  s = ceres::Jet<double, N>(sv, cv * x.v);
  c = ceres::Jet<double, N>(cv, -sv * x.v);
}

/// sin and cos of K angles at once: s[j], c[j] equal sin(x[j]), cos(x[j]) bit for bit (every
/// scalar type). For double and batches the K kernels run interleaved (detail::sincos_kernel_n),
/// which is faster than K calls one after another; for Jets the values come from the
/// interleaved kernel and the derivatives from the chain rule; any other type calls sincos K
/// times.
template <class T, std::size_t K>
[[gnu::always_inline]] inline void sincos_n(const std::array<T, K>& x, std::array<T, K>& s,
                                            std::array<T, K>& c);

/// Any other scalar type (e.g. an operation counter): its own sin/cos, found by lookup; sincos
/// is its own sincos(x, s, c) when it has one (found by argument-dependent lookup), else sin and
/// cos.
template <class T>
T sin(const T& x) {
  using std::sin;
  return sin(x);
}
template <class T>
T cos(const T& x) {
  using std::cos;
  return cos(x);
}
template <class T>
void sincos(const T& x, T& s, T& c) {
  if constexpr (requires { sincos_of(x, s, c); }) {
    sincos_of(x, s, c);
  } else {
    s = math::sin(x);
    c = math::cos(x);
  }
}

namespace detail {
template <class T>
inline constexpr bool kKernelScalar = std::is_same_v<T, double>;
template <class A>
inline constexpr bool kKernelScalar<xsimd::batch<double, A>> = true;
template <class T>
inline constexpr bool kDoubleJet = false;
template <int N>
inline constexpr bool kDoubleJet<ceres::Jet<double, N>> = true;
}  // namespace detail

template <class T, std::size_t K>
[[gnu::always_inline]] inline void sincos_n(const std::array<T, K>& x, std::array<T, K>& s,
                                            std::array<T, K>& c) {
  constexpr int k = static_cast<int>(K);
  if constexpr (detail::kKernelScalar<T>) {
    detail::sincos_kernel_n<T, k>(x.data(), s.data(), c.data());
  } else if constexpr (detail::kDoubleJet<T>) {
    double a[K], sv[K], cv[K];
    for (std::size_t j = 0; j < K; ++j) a[j] = x[j].a;
    detail::sincos_kernel_n<double, k>(a, sv, cv);
    for (std::size_t j = 0; j < K; ++j) {
      s[j] = T(sv[j], cv[j] * x[j].v);
      c[j] = T(cv[j], -sv[j] * x[j].v);
    }
  } else {
    for (std::size_t j = 0; j < K; ++j) math::sincos(x[j], s[j], c[j]);
  }
}

}  // namespace swc::math
