#include "swc/core/simd.h"

namespace swc {

int cpu_batch_width() {
  // GCC's CPU query (libgcc's cpuinfo) reads CPUID and, for the AVX families, whether the
  // operating system saves the wide registers (XGETBV), so a width reported here is one the
  // process can execute.
  static const int width = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return 8;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return 4;
    return 0;
  }();
  return width;
}

}  // namespace swc
