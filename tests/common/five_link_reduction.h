// tests/common/five_link_reduction.h — the five-link parameters of the compass reduction
// (docs/five-link-model.md §7): massless thighs and torso, point shanks m2 at L - b above the
// feet, the hip mass m1, r0 = L; the torso a free rotor of inertia I_t = 0.1 about the hip.
#pragma once

#include "swc/models/compass.h"
#include "swc/models/five_link.h"

namespace swc::testing {

inline FiveLinkParams five_link_reduction(const CompassParams& C) {
  FiveLinkParams P;
  P.m_u = 0.0;
  P.I_u = 0.0;
  P.I_l = 0.0;
  P.c = 0.0;
  P.m_t = 0.0;
  P.I_t = 0.1;
  P.m_h = C.m1;
  P.m_l = C.m2;
  P.d_l = C.L - C.b;
  P.r0 = C.L;
  P.g = C.g;
  P.slope = C.slope;
  return P;
}

}  // namespace swc::testing
