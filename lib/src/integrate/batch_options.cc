#include <string>

#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/simd.h"
#include "swc/core/validate.h"
#include "swc/integrate/batch.h"

namespace swc {

namespace {
std::string supported_widths() {
  std::string s = "1";
#if XSIMD_WITH_FMA3_AVX2
  s += ", 4";
#endif
#if XSIMD_WITH_AVX512F
  s += ", 8";
#endif
  return s;
}
}  // namespace

int BatchOptions::resolved_width() const {
  if (width == 0) return kMaxBatchWidth >= 4 ? kMaxBatchWidth : 1;
  const bool ok =
      width == 1 || (width == 4 && XSIMD_WITH_FMA3_AVX2) || (width == 8 && XSIMD_WITH_AVX512F);
  require(ok, "width", width,
          "0 (widest available) or one of the widths this build supports: " + supported_widths());
  return width;
}

void BatchOptions::validate() const {
  require_threads(threads);
  require(chunk >= 1, "chunk", static_cast<double>(chunk), "chunk >= 1");
  (void)resolved_width();
  integrator.validate();
}

}  // namespace swc
