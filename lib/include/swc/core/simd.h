// swc/core/simd.h — SIMD batches as a scalar type of the physics: one trajectory per lane.
//
// swc::Batch<W> is an xsimd batch of W doubles on an architecture that has fused multiply-add for
// every width (W = 4: fma3<avx2>, W = 8: avx512f), so that the transcendental
// kernels and the arithmetic round the same way lane by lane whatever the width: a trajectory's
// result does not depend on which batch width or which lane computed it. The physics templates
// (models/, control/, hybrid/) run on Batch<W> unchanged: sin and cos resolve to xsimd::sin/cos by
// argument-dependent lookup, constants are broadcast by T(c).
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
