// swc/core/simd.h — SIMD batches as a scalar type of the physics: one trajectory per lane.
//
// swc::Batch<W> is an xsimd batch of W doubles on an architecture with fused multiply-add
// (W = 4: fma3<avx2>, W = 8: avx512f). The physics templates (models/, control/, hybrid/) run on
// Batch<W> unchanged: sin and cos go through swc::math (core/math.h), whose kernel rounds every
// lane exactly as the double path does, and constants are broadcast by T(c). With the library's
// -ffp-contract=off, a trajectory's result does not depend on which width or lane computed it.
//
// Which widths this build can run is a property of the compiler flags (-march): kMaxBatchWidth.
#pragma once

#include <xsimd/xsimd.hpp>

#include "swc/core/scalar.h"

namespace swc {

namespace detail {
template <int W>
struct BatchArch;
#if XSIMD_WITH_FMA3_AVX2
template <>
struct BatchArch<4> {
  using type = xsimd::fma3<xsimd::avx2>;
};
#endif
#if XSIMD_WITH_AVX512F
template <>
struct BatchArch<8> {
  using type = xsimd::avx512f;
};
#endif
}  // namespace detail

template <int W>
using Batch = xsimd::batch<double, typename detail::BatchArch<W>::type>;

/// The widest batch this build supports (0 when neither AVX2+FMA nor AVX-512 is enabled; 2-wide
/// SSE batches are not offered because xsimd disables FMA for them once AVX is on).
#if XSIMD_WITH_AVX512F
inline constexpr int kMaxBatchWidth = 8;
#elif XSIMD_WITH_FMA3_AVX2
inline constexpr int kMaxBatchWidth = 4;
#else
inline constexpr int kMaxBatchWidth = 0;
#endif

/// Elementwise c ? a : b.
template <class A>
xsimd::batch<double, A> select(const xsimd::batch_bool<double, A>& c,
                               const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) {
  return xsimd::select(c, a, b);
}

}  // namespace swc
