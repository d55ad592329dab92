// EXPECT_INVALID(expr, "part", ...): expr throws swc::InvalidArgument and its message contains
// every part (the parameter's name, the bad value, what was expected).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "swc/core/error.h"

namespace swc::testing {

/// The message of the swc::InvalidArgument that f throws, or "" if it throws none.
template <class F>
std::string invalid_message(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

}  // namespace swc::testing

#define EXPECT_INVALID(expr, ...)                                                         \
  do {                                                                                    \
    const std::string msg = ::swc::testing::invalid_message([&] { (void)(expr); });       \
    EXPECT_FALSE(msg.empty()) << #expr " did not throw InvalidArgument";                  \
    for (const char* part : {__VA_ARGS__})                                                \
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg; \
  } while (false)
