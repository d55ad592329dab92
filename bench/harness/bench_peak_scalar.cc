// The scalar peak of bench_peak.h. This file is compiled without auto-vectorisation
// (bench/harness/CMakeLists.txt): otherwise GCC packs the independent scalar chains of
// bench_peak_loops.h into vectors, and the "scalar" peak would be a SIMD one.
#include "bench_peak_loops.h"

namespace swc::cli::bench_peak {

Peak measure_scalar_peak() {
  return loops::measure_peak<double>(1);
}

}  // namespace swc::cli::bench_peak
