// The orbit tools on CompassSystem, compiled once (swc/orbits/instances.h).
#include "swc/orbits/instances.h"

SWC_ORBIT_TOOL_INSTANCES(, ::swc::CompassSystem)
