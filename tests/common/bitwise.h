// tests/common/bitwise.h — "bitwise identical" as a test: the bits of doubles are compared
// (memcmp / std::bit_cast), not their values. A tolerance would pass results that differ in the
// last bits, and == equates -0 with +0 and never matches NaN with itself.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "swc/integrate/hybrid_run.h"

namespace swc::testing {

inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

template <std::size_t N>
bool same_bits(const std::array<double, N>& a, const std::array<double, N>& b) {
  return std::memcmp(a.data(), b.data(), N * sizeof(double)) == 0;
}

/// v with all 17 digits and its bit pattern, for failure messages.
inline std::string bits_text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v << " (0x" << std::hex << std::bit_cast<std::uint64_t>(v) << ")";
  return os.str();
}

template <std::size_t N>
std::string bits_text(const std::array<double, N>& a) {
  std::string s = "(";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + bits_text(a[i]);
  return s + ")";
}

/// Success when the two runs agree to the last bit in every number they report: termination,
/// accepted steps, t_final, x_final, every event (guard, time, states before and after), every
/// recorded sample and the accumulation estimates. The message names the first difference.
template <int N>
::testing::AssertionResult BitwiseEqual(const HybridRunResult<N>& a, const HybridRunResult<N>& b) {
  auto fail = [] { return ::testing::AssertionFailure(); };
  if (a.termination != b.termination)
    return fail() << "termination " << to_string(a.termination) << " vs "
                  << to_string(b.termination);
  if (a.steps != b.steps) return fail() << "steps " << a.steps << " vs " << b.steps;
  if (!same_bits(a.t_final, b.t_final))
    return fail() << "t_final " << bits_text(a.t_final) << " vs " << bits_text(b.t_final);
  if (!same_bits(a.x_final, b.x_final))
    return fail() << "x_final " << bits_text(a.x_final) << " vs " << bits_text(b.x_final);
  if (a.events.size() != b.events.size())
    return fail() << "events " << a.events.size() << " vs " << b.events.size();
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    const auto &ea = a.events[k], &eb = b.events[k];
    if (ea.guard != eb.guard || !same_bits(ea.t, eb.t) || !same_bits(ea.x_minus, eb.x_minus) ||
        !same_bits(ea.x_plus, eb.x_plus))
      return fail() << "event " << k << ": guard " << ea.guard << " vs " << eb.guard << ", t "
                    << bits_text(ea.t) << " vs " << bits_text(eb.t) << ", x_minus "
                    << bits_text(ea.x_minus) << " vs " << bits_text(eb.x_minus);
  }
  if (a.t.size() != b.t.size() || a.x.size() != b.x.size())
    return fail() << "samples " << a.t.size() << " vs " << b.t.size();
  for (std::size_t k = 0; k < a.t.size(); ++k)
    if (!same_bits(a.t[k], b.t[k]) || !same_bits(a.x[k], b.x[k]))
      return fail() << "sample " << k << ": t " << bits_text(a.t[k]) << " vs " << bits_text(b.t[k]);
  if (!same_bits(a.accumulation_time, b.accumulation_time) ||
      !same_bits(a.accumulation_ratio, b.accumulation_ratio) ||
      !same_bits(a.accumulation_state, b.accumulation_state))
    return fail() << "accumulation estimate: t_inf " << bits_text(a.accumulation_time) << " vs "
                  << bits_text(b.accumulation_time);
  return ::testing::AssertionSuccess();
}

}  // namespace swc::testing
