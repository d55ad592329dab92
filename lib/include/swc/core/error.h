// swc/core/error.h — the three tiers of checks.
//
//   SWC_ASSERT(cond)           debug-only check of an internal invariant (compiled out in Release).
//   SWC_CHECK(cond, msg)       always-on check of what must never happen; throws
//   swc::InternalError. throw swc::InvalidArgument bad user input. The message names the parameter,
//   the value given
//                              and the value expected, e.g.
//                                "b = 0.5 is invalid: expected 0 < b <= L = 0.4".
// The command line maps InvalidArgument to exit code 2 and InternalError to exit code 3.
#pragma once

#include <cassert>
#include <stdexcept>
#include <string>

namespace swc {

/// Bad user input: a parameter outside its range, a malformed file, a non-finite number.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A broken internal invariant or a failed call into a dependency (e.g. a SUNDIALS return code).
class InternalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace swc

#define SWC_ASSERT(cond) assert(cond)

#define SWC_CHECK(cond, msg)                                                              \
  do {                                                                                    \
    if (!(cond))                                                                          \
      throw ::swc::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                 ": check failed: " #cond ": " + (msg));                  \
  } while (false)
