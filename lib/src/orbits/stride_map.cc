#include "swc/orbits/stride_map.h"

#include "swc/core/error.h"

namespace swc::orbits {

const char* to_string(StrideStatus s) {
  switch (s) {
    case StrideStatus::Ok: return "ok";
    case StrideStatus::Fell: return "fell";
    case StrideStatus::NoTouchdown: return "no_touchdown";
    case StrideStatus::StepFailure: return "step_failure";
    case StrideStatus::EventTimeFailure: return "event_time_failure";
  }
  return "unknown";
}

}  // namespace swc::orbits
