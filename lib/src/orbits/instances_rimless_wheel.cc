// The orbit tools on RimlessWheel, compiled once (swc/orbits/instances.h).
#include "swc/orbits/instances.h"

SWC_ORBIT_TOOL_INSTANCES(, ::swc::RimlessWheel)
