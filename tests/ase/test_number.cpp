// The fixed-point fast path must agree with std::from_chars bit for bit.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "number.h"

using asekit::ase::parse_fixed_point_fast;

namespace {
std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
void expect_same(const std::string& s) {
  float fast = 0.f, ref = 0.f;
  if (!parse_fixed_point_fast(s, fast)) return;  // outside the fast path: from_chars decides
  const char* b = s.data() + (s[0] == '+' ? 1 : 0);
  auto [p, ec] = std::from_chars(b, s.data() + s.size(), ref);
  ASSERT_EQ(ec, std::errc()) << s;
  ASSERT_EQ(p, s.data() + s.size()) << s;
  ASSERT_EQ(bits(fast), bits(ref)) << s;
}
}  // namespace

TEST(FixedPoint, AgreesWithFromCharsOnExporterNumbers) {
  std::mt19937 rng(12345);
  char buf[64];
  for (int i = 0; i < 400000; ++i) {
    const int decimals = static_cast<int>(rng() % 8);
    const long long m = static_cast<long long>(rng() % 20000000) - 10000000;
    const double x = static_cast<double>(m) / std::pow(10.0, decimals);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    expect_same(buf);
  }
}

TEST(FixedPoint, EdgesAndRefusals) {
  for (const char* s : {"0", "-0", "0.0000", "-0.0000", "1.0000", "16777216", "1677721.6", "0.0000000001",
                        "-24.7863", "+3.5", "9999999.9", "0.1", "0.3", "0.7"}) {
    expect_same(s);
  }
  float v = 0.f;
  EXPECT_TRUE(parse_fixed_point_fast("-24.7863", v));
  EXPECT_FALSE(parse_fixed_point_fast("16777217", v));   // beyond 2^24: from_chars
  EXPECT_FALSE(parse_fixed_point_fast("1e-08", v));
  EXPECT_FALSE(parse_fixed_point_fast("nan", v));
  EXPECT_FALSE(parse_fixed_point_fast("1.2.3", v));
  EXPECT_FALSE(parse_fixed_point_fast("-", v));
  EXPECT_FALSE(parse_fixed_point_fast(".", v));
  EXPECT_FALSE(parse_fixed_point_fast("", v));
  EXPECT_FALSE(parse_fixed_point_fast("0.00000000001", v));  // 11 decimals
  EXPECT_TRUE(parse_fixed_point_fast("5.", v));
  EXPECT_EQ(v, 5.f);
}
