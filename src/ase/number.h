// number.h — private: the exporter's numbers, read exactly and without from_chars.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace asekit::ase {

// The exporter's numbers are fixed-point ("-24.7863"): when the digits form an
// integer m <= 2^24 and there are k <= 10 decimals, both m and 10^k are exact
// floats, so the single IEEE division m / 10^k is the correctly rounded result:
// bit-identical to std::from_chars (Clinger's fast path), at a fraction of its
// cost.
//
// Reads [+-]digits[.digits] (digits on at least one side of the '.') at `p` and
// leaves `p` after it; what may follow is the caller's business. Returns false,
// with `p` unchanged, when there are no digits or the value leaves the exact
// range (then std::from_chars must decide).
inline bool scan_fixed_point(const char*& p, const char* e, float& v) {
  static constexpr float kPow10[11] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f, 1e8f, 1e9f, 1e10f};
  constexpr std::uint32_t kExact = 1u << 24;
  constexpr std::uint32_t kNoMoreDigits = kExact / 10 + 1;  // one more digit could leave the exact range
  const char* q = p;
  if (q == e) return false;
  const bool negative = *q == '-';
  if (negative || *q == '+') ++q;
  std::uint32_t m = 0;
  const char* const int_begin = q;
  for (; q != e; ++q) {
    const std::uint32_t d = static_cast<std::uint32_t>(static_cast<unsigned char>(*q)) - '0';
    if (d > 9) break;
    if (m >= kNoMoreDigits) return false;
    m = m * 10 + d;
  }
  const auto int_digits = q - int_begin;
  std::ptrdiff_t decimals = 0;
  if (q != e && *q == '.') {
    const char* const frac_begin = ++q;
    for (; q != e; ++q) {
      const std::uint32_t d = static_cast<std::uint32_t>(static_cast<unsigned char>(*q)) - '0';
      if (d > 9) break;
      if (m >= kNoMoreDigits) return false;
      m = m * 10 + d;
    }
    decimals = q - frac_begin;
  }
  if (int_digits + decimals == 0 || m > kExact || decimals > 10) return false;
  const float f = decimals > 0 ? static_cast<float>(m) / kPow10[decimals] : static_cast<float>(m);
  v = negative ? -f : f;
  p = q;
  return true;
}

// Reads [-]digits{1,9} at `p`, the exporter's integers: nine digits always fit
// an int32, so no overflow check is needed. Leaves `p` after the digits;
// returns false (p unchanged) when the text is not of that form.
inline bool scan_int(const char*& p, const char* e, std::int64_t& v) {
  const char* q = p;
  const bool negative = q != e && *q == '-';
  if (negative) ++q;
  const char* const digits = q;
  std::int64_t x = 0;
  for (; q != e && q - digits < 10; ++q) {
    const unsigned d = static_cast<unsigned>(static_cast<unsigned char>(*q)) - '0';
    if (d > 9) break;
    x = x * 10 + static_cast<std::int64_t>(d);
  }
  const auto n = q - digits;
  if (n == 0 || n > 9) return false;
  v = negative ? -x : x;
  p = q;
  return true;
}

// ---- the same, eight bytes at a time ---------------------------------------
// Most of the exporter's numbers ("0.9256", "-24.7863", "1057") fit in eight
// bytes together with the byte that ends them, so one little-endian load finds
// the digits, the '.' and the end, and a few multiplies make the digits a
// value. Each function below requires nine readable bytes at `p`, and returns
// false (p unchanged) for anything longer or unusual: the byte loops above
// decide then. When it returns true, it read exactly what the byte loop would
// have read, to the same value.

namespace swar {

constexpr std::uint64_t kOnes = 0x0101010101010101u;
constexpr std::uint64_t kHigh = kOnes * 0x80;

inline std::uint64_t load8(const char* p) {
  std::uint64_t x;
  std::memcpy(&x, p, 8);
  return x;
}

// The bytes minus '0': digits become 0..9, every other byte 10 or more.
inline std::uint64_t digit_values(std::uint64_t x) { return x ^ (kOnes * '0'); }

// The high bit of each byte of `a` (from digit_values) that is not a digit.
// Exact up to the first such byte, and past it when that byte is a '.' (which
// carries nothing into the next byte).
inline std::uint64_t non_digits(std::uint64_t a) { return ((a + kOnes * (128 - 10)) | a) & kHigh; }

// The high bit of each non-zero byte of `x` (exact for every byte).
inline std::uint64_t non_zero(std::uint64_t x) { return (((x & ~kHigh) + ~kHigh) | x) & kHigh; }

// The value of the first n (1..8) digit values of `a`, first digit most significant.
inline std::uint32_t value(std::uint64_t a, unsigned n) {
  a <<= 8 * (8 - n);  // the other bytes out, leading zeros in
  a = (a * 10 + (a >> 8)) & 0x00FF00FF00FF00FFu;
  a = (a * 100 + (a >> 16)) & 0x0000FFFF0000FFFFu;
  a = (a * 10000 + (a >> 32)) & 0xFFFFFFFFu;
  return static_cast<std::uint32_t>(a);
}

}  // namespace swar

// scan_fixed_point for numbers of at most seven digits that end within eight
// bytes after the sign (the value is then below 10^7, always in the exact range).
inline bool scan_short_fixed_point(const char*& p, float& v) {
  if constexpr (std::endian::native != std::endian::little) return false;
  static constexpr float kPow10[8] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f};
  const char* q = p;
  const bool negative = *q == '-';
  if (negative || *q == '+') ++q;
  const std::uint64_t a = swar::digit_values(swar::load8(q));
  std::uint64_t stops = swar::non_digits(a);
  if (stops == 0) return false;
  const auto k = static_cast<unsigned>(std::countr_zero(stops)) / 8;  // the first non-digit
  unsigned digits = k, end = k;
  std::uint64_t d = a;
  if (((a >> (8 * k)) & 0xFF) == ('.' ^ '0')) {
    stops &= stops - 1;
    if (stops == 0) return false;
    end = static_cast<unsigned>(std::countr_zero(stops)) / 8;
    digits = end - 1;
    // Close the gap the '.' leaves: the decimals move down one byte.
    const std::uint64_t below = k == 0 ? 0 : ~std::uint64_t{0} >> (64 - 8 * k);
    d = (a & below) | ((a >> 8) & ~below);
  }
  if (digits == 0) return false;
  const float f = static_cast<float>(swar::value(d, digits));
  const unsigned decimals = digits - k;
  const float r = decimals > 0 ? f / kPow10[decimals] : f;
  v = negative ? -r : r;
  p = q + end;
  return true;
}

// scan_int for integers of at most seven digits that end within eight bytes after the sign.
inline bool scan_short_int(const char*& p, std::int64_t& v) {
  if constexpr (std::endian::native != std::endian::little) return false;
  const char* q = p;
  const bool negative = *q == '-';
  if (negative) ++q;
  const std::uint64_t a = swar::digit_values(swar::load8(q));
  const std::uint64_t stops = swar::non_digits(a);
  if (stops == 0) return false;
  const auto k = static_cast<unsigned>(std::countr_zero(stops)) / 8;
  if (k == 0) return false;
  const auto x = static_cast<std::int64_t>(swar::value(a, k));
  v = negative ? -x : x;
  p = q + k;
  return true;
}

// The fast path on a whole token: returns false when the text is outside it
// (then use std::from_chars). When it returns true, `v` is bit-identical to what
// std::from_chars gives for the same text.
inline bool parse_fixed_point_fast(std::string_view s, float& v) {
  const char* p = s.data();
  const char* e = p + s.size();
  float r = 0;
  if (!scan_fixed_point(p, e, r) || p != e) return false;
  v = r;
  return true;
}

}  // namespace asekit::ase
