// The fixed-point fast path must agree with std::from_chars bit for bit.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <type_traits>

#include "number.h"

using asekit::ase::parse_fixed_point_fast;

namespace {
std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
// False when the fast path declined (from_chars decides those); callers
// assert that it accepted what it must, so a path that declines everything fails.
bool expect_same(const std::string& s) {
  float fast = 0.f, ref = 0.f;
  if (!parse_fixed_point_fast(s, fast)) return false;
  const char* b = s.data() + (s[0] == '+' ? 1 : 0);
  auto [p, ec] = std::from_chars(b, s.data() + s.size(), ref);
  EXPECT_EQ(ec, std::errc()) << s;
  EXPECT_EQ(p, s.data() + s.size()) << s;
  EXPECT_EQ(bits(fast), bits(ref)) << s;
  return true;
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
    // Below 2^24 with at most 7 decimals: always the fast path's to read.
    EXPECT_TRUE(expect_same(buf)) << buf;
  }
}

TEST(FixedPoint, EdgesAndRefusals) {
  for (const char* s : {"0", "-0", "0.0000", "-0.0000", "1.0000", "16777216", "1677721.6", "0.0000000001",
                        "-24.7863", "+3.5", "0.1", "0.3", "0.7"}) {
    EXPECT_TRUE(expect_same(s)) << s;
  }
  float v = 0.f;
  EXPECT_TRUE(parse_fixed_point_fast("-24.7863", v));
  EXPECT_FALSE(parse_fixed_point_fast("16777217", v));   // beyond 2^24: from_chars
  EXPECT_FALSE(parse_fixed_point_fast("9999999.9", v));  // 99999999 digits: beyond 2^24 too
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

// The eight-bytes-at-a-time readers must stop where the byte loops stop, with
// the same value, whenever they answer (they may decline anything).
namespace {
// True when the short reader answered (and agreed); false when it declined.
template <class Short, class Loop, class T>
bool expect_short_agrees(const std::string& s, Short short_read, Loop loop_read, T) {
  std::string buf = s + std::string(16, '\n');  // nine readable bytes at least
  const char* a = buf.data();
  const char* b = buf.data();
  T fast{}, ref{};
  if (!short_read(a, fast)) {
    EXPECT_EQ(a, buf.data()) << s;  // declined: nothing consumed
    return false;
  }
  EXPECT_TRUE(loop_read(b, buf.data() + buf.size(), ref)) << s;
  EXPECT_EQ(a, b) << s;
  if constexpr (std::is_same_v<T, float>) {
    EXPECT_EQ(bits(fast), bits(ref)) << s;
  } else {
    EXPECT_EQ(fast, ref) << s;
  }
  return true;
}
}  // namespace

TEST(FixedPoint, ShortReadersAgreeWithByteLoops) {
  using asekit::ase::scan_fixed_point;
  using asekit::ase::scan_int;
  using asekit::ase::scan_short_fixed_point;
  using asekit::ase::scan_short_int;
  const char alphabet[] = "0123456789.-+\t :,e*\"\x80";
  std::mt19937 rng(777);
  int random_fixed = 0, random_int = 0;
  for (int i = 0; i < 300000; ++i) {
    std::string s;
    const int n = static_cast<int>(rng() % 12);
    for (int k = 0; k < n; ++k) {
      // Mostly digits, so that real numbers come up often.
      const auto r = rng() % 32;
      s += r < 20 ? static_cast<char>('0' + r % 10) : alphabet[r % (sizeof alphabet - 1)];
    }
    random_fixed += expect_short_agrees(s, scan_short_fixed_point, scan_fixed_point, 0.f);
    random_int += expect_short_agrees(s, scan_short_int, scan_int, std::int64_t{0});
  }
  // Mostly digits: a good share of the random strings are numbers to answer.
  EXPECT_GT(random_fixed, 10000);
  EXPECT_GT(random_int, 10000);
  for (const char* s : {"123.4567", "0000000.1", "-", ".", "1.2.3"}) {
    expect_short_agrees(s, scan_short_fixed_point, scan_fixed_point, 0.f);
    expect_short_agrees(s, scan_short_int, scan_int, std::int64_t{0});
  }
  // What exporters write, then a separator: the short readers must answer.
  for (const char* s : {"0.9256\t", "-0.0014\t", "19.4919\n", "-24.7863 ", "5.\t", "-0.0000\n", "1234567\t"})
    EXPECT_TRUE(expect_short_agrees(s, scan_short_fixed_point, scan_fixed_point, 0.f)) << s;
  for (const char* s : {"1057\t", "1234567\t", "-12 "})
    EXPECT_TRUE(expect_short_agrees(s, scan_short_int, scan_int, std::int64_t{0})) << s;
}
