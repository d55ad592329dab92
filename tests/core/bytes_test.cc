#include "swc/core/bytes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

namespace swc {
namespace {

enum class Colour : int { Red = 1, Green = 7 };

TEST(Bytes, RoundTripsEveryTypeBitForBit) {
  const double nan_payload = std::bit_cast<double>(0x7ff8000000dead01ull);
  ByteWriter w;
  w.put(-0.0);
  w.put(nan_payload);
  w.put(std::numeric_limits<double>::infinity());
  w.put(std::numeric_limits<double>::denorm_min());
  w.put(std::int64_t{-42});
  w.put(true);
  w.put(Colour::Green);
  w.put(std::array<double, 3>{1.0 / 3.0, 2e-308, -7.5});
  w.put(std::string("a,b\nc"));
  w.put(std::vector<std::string>{"", "xyz"});
  const std::string bytes = std::move(w).str();

  ByteReader r(bytes);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.get<double>()), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.get<double>()), 0x7ff8000000dead01ull);
  EXPECT_EQ(r.get<double>(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.get<double>(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(r.get<std::int64_t>(), -42);
  EXPECT_TRUE(r.get<bool>());
  EXPECT_EQ(r.get<Colour>(), Colour::Green);
  const auto a = r.get<std::array<double, 3>>();
  EXPECT_EQ(a[0], 1.0 / 3.0);
  EXPECT_EQ(a[1], 2e-308);
  EXPECT_EQ(a[2], -7.5);
  EXPECT_EQ(r.get<std::string>(), "a,b\nc");
  EXPECT_EQ(r.get<std::vector<std::string>>(), (std::vector<std::string>{"", "xyz"}));
  EXPECT_NO_THROW(r.expect_end());
}

TEST(Bytes, TruncatedInputThrows) {
  ByteWriter w;
  w.put(std::string("hello"));
  std::string b = std::move(w).str();
  b.pop_back();
  ByteReader r(b);
  EXPECT_THROW(r.get<std::string>(), std::runtime_error);
  ByteReader r2(std::string_view("abc"));
  EXPECT_THROW(r2.get<double>(), std::runtime_error);
  ByteReader r3(std::string_view("abcdefghij"));
  r3.get<double>();
  EXPECT_THROW(r3.expect_end(), std::runtime_error);
}

}  // namespace
}  // namespace swc
