// The 4-lane batched step kernel of CompassSystem (integrate/batch_kernel.h), compiled with -mavx2
// -mfma whatever the build's -march (lib/CMakeLists.txt) and called only when the CPU runs it.
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/batch_kernel.h"

namespace swc {
SWC_DEFINE_BATCH_KERNEL(CompassSystem, IsaAvx2, 4)
}  // namespace swc
