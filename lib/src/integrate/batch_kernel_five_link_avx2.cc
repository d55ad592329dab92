// The 4-lane batched step kernel of FiveLinkSystem (integrate/batch_kernel.h), compiled with -mavx2
// -mfma whatever the build's -march (lib/CMakeLists.txt) and called only when the CPU runs it.
#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/batch_kernel.h"

namespace swc {
SWC_DEFINE_BATCH_KERNEL(FiveLinkSystem, IsaAvx2, 4)
}  // namespace swc
