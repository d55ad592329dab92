// The 8-lane batched step kernel of FiveLinkSwcSystem (integrate/batch_kernel.h), compiled with
// -mavx512f whatever the build's -march (lib/CMakeLists.txt) and called only when the CPU runs it.
#include "swc/hybrid/five_link_swc_system.h"
#include "swc/integrate/batch_kernel.h"

namespace swc {
SWC_DEFINE_BATCH_KERNEL(FiveLinkSwcSystem, IsaAvx512, 8)
}  // namespace swc
