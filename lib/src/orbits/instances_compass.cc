// The orbit tools on CompassSystem, in its own coordinates and in its charts, compiled once
// (swc/orbits/instances.h).
#include "swc/orbits/instances.h"

SWC_ORBIT_TOOL_INSTANCES(, ::swc::CompassSystem)
SWC_ORBIT_TOOL_CHART_INSTANCES(, ::swc::CompassSystem, ::swc::CompassCanonicalChart,
                               ::swc::CompassTouchdownChart)
