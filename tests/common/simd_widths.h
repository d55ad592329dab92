// tests/common/simd_widths.h — which batch widths this build can run. (SWC_SKIP_UNLESS_CPU_WIDTH:
// which ones a batched run of a library system can use — the CPU's.) A test of a width exists in
// every build; where the build cannot run it (no AVX-512, or -DSWC_NATIVE=OFF: no AVX2 either),
// it reports SKIPPED to CTest with the reason instead of being compiled out:
//
//   TEST(Math, LanesWidth8) {
//     SWC_SKIP_UNLESS_WIDTH(8);
//   #if XSIMD_WITH_AVX512F
//     CheckLanes<8>();  // Batch<8> exists only in such builds
//   #endif
//   }
#pragma once

#include <gtest/gtest.h>

#include "swc/core/simd.h"

namespace swc::testing {

/// "" when batch width w runs in this build, else why not.
inline const char* width_unavailable(int w) {
  if (w == 1) return "";
  if (w == 4)
    return XSIMD_WITH_FMA3_AVX2 ? ""
                                : "width 4 needs AVX2 and FMA; this build does not target them "
                                  "(-DSWC_NATIVE=OFF, or a CPU without AVX2)";
  if (w == 8)
    return XSIMD_WITH_AVX512F ? ""
                              : "width 8 needs AVX-512F; this build does not target it "
                                "(-DSWC_NATIVE=OFF, or a CPU without AVX-512)";
  return "not a batch width (1, 4 or 8)";
}

/// "" when the CPU runs batch width w, else why not: what a batched run of a library system
/// (compass, five-link robots) needs, whose kernels the library compiles for every instruction set
/// whatever this build's flags (integrate/batch.h).
inline const char* cpu_width_unavailable(int w) {
  if (w == 1 || cpu_batch_width() >= w) return "";
  return w == 4 ? "width 4 needs a CPU with AVX2 and FMA" : "width 8 needs a CPU with AVX-512F";
}

}  // namespace swc::testing

#define SWC_SKIP_UNLESS_WIDTH(w)                                                \
  do {                                                                          \
    if (const char* why_ = ::swc::testing::width_unavailable(w); *why_ != '\0') \
      GTEST_SKIP() << why_;                                                     \
  } while (false)

#define SWC_SKIP_UNLESS_CPU_WIDTH(w)                                                \
  do {                                                                              \
    if (const char* why_ = ::swc::testing::cpu_width_unavailable(w); *why_ != '\0') \
      GTEST_SKIP() << why_;                                                         \
  } while (false)
