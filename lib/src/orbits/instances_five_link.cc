// The orbit tools on FiveLinkSystem, compiled once (swc/orbits/instances.h).
#include "swc/orbits/instances.h"

SWC_ORBIT_TOOL_INSTANCES(, ::swc::FiveLinkSystem)
