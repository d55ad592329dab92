// tests/common/standard_compass.h — the bench's standard workload system: the SWC-PD compass with
// the Fig. 3 parameters, qbar = 0.3, Kp = 400, Kd = 40, physical impact (swc bench,
// docs/performance.md).
#pragma once

#include "swc/hybrid/compass_system.h"

namespace swc::testing {

inline CompassSystem StandardCompass() {
  CompassSystemConfig c;
  c.model = {2.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = ControllerKind::SwcPd;
  c.reset = ResetKind::Impact;
  c.qbar = 0.3;
  c.gains = {400.0, 40.0};
  return CompassSystem(c);
}

}  // namespace swc::testing
