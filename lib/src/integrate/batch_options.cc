#include <string>

#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/simd.h"
#include "swc/core/validate.h"
#include "swc/integrate/batch.h"

namespace swc {

void BatchOptions::validate() const {
  require_threads(threads);
  require(chunk >= 1, "chunk", static_cast<double>(chunk), "chunk >= 1");
  require(width == 0 || width == 1 || width == 4 || width == 8, "width", width,
          "0 (widest available), 1, 4 or 8");
  integrator.validate();
}

}  // namespace swc
