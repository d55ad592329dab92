// swc/core/simd.h — SIMD batches as a scalar type of the physics: one trajectory per lane.
//
// swc::Batch<W> is an xsimd batch of W doubles on an architecture with fused multiply-add
// (W = 4: fma3<avx2>, W = 8: avx512f). The physics templates (models/, control/, hybrid/) run on
// Batch<W> unchanged: sin and cos go through swc::math (core/math.h), whose kernel rounds every
// lane exactly as the double path does, and constants are broadcast by T(c). With the library's
// -ffp-contract=off, a trajectory's result does not depend on which width or lane computed it.
//
// Which widths a translation unit can run is a property of ITS compiler flags (-march), and which
// ones the machine runs is a property of the CPU:
//   kMaxBatchWidth     the widest batch compiled into this translation unit (8, 4 or 0);
//   cpu_batch_width()  the widest batch the running CPU executes (the library asks the CPU).
// Flag-dependent entities live in the inline namespace SWC_ISA_NAMESPACE (isa_avx512, isa_avx2 or
// isa_baseline), so that a program whose translation units were compiled with different -march
// flags (the library native, a consumer for the baseline) gets distinct symbols for each, never
// one body silently standing in for the other (an ODR violation). The library's ISA flags are
// private to its build; a consumer's batch widths are those its own flags compile.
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

#if XSIMD_WITH_AVX512F
#define SWC_ISA_NAMESPACE isa_avx512
#elif XSIMD_WITH_FMA3_AVX2
#define SWC_ISA_NAMESPACE isa_avx2
#else
#define SWC_ISA_NAMESPACE isa_baseline
#endif

inline namespace SWC_ISA_NAMESPACE {
/// The widest batch compiled into this translation unit (0 when neither AVX2+FMA nor AVX-512 is
/// enabled by its flags; 2-wide SSE batches are not offered because xsimd disables FMA for them
/// once AVX is on).
#if XSIMD_WITH_AVX512F
inline constexpr int kMaxBatchWidth = 8;
#elif XSIMD_WITH_FMA3_AVX2
inline constexpr int kMaxBatchWidth = 4;
#else
inline constexpr int kMaxBatchWidth = 0;
#endif
}  // namespace SWC_ISA_NAMESPACE

/// The widest batch the running CPU (and its operating system) executes: 8 with AVX-512F, 4 with
/// AVX2 and FMA, else 0. Asked once (xsimd's CPUID query) and cached.
int cpu_batch_width();

/// Elementwise c ? a : b.
template <class A>
xsimd::batch<double, A> select(const xsimd::batch_bool<double, A>& c,
                               const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) {
  return xsimd::select(c, a, b);
}

}  // namespace swc
