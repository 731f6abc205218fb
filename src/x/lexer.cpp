#include "lexer.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

namespace asekit::x::detail {
namespace {

enum : std::uint8_t { kCBlank = 1, kCNewline = 2, kCName = 4, kCDigit = 8, kCNumber = 16 };

constexpr std::array<std::uint8_t, 256> make_classes() {
  std::array<std::uint8_t, 256> c{};
  for (int ch : {int{' '}, int{'\t'}, int{'\r'}, int{'\v'}, int{'\f'}, 0}) c[static_cast<unsigned char>(ch)] = kCBlank;
  c[static_cast<unsigned char>('\n')] = kCNewline;
  for (int ch = 'a'; ch <= 'z'; ++ch) c[ch] = kCName;
  for (int ch = 'A'; ch <= 'Z'; ++ch) c[ch] = kCName;
  for (int ch = '0'; ch <= '9'; ++ch) c[ch] = kCName | kCDigit | kCNumber;
  for (int ch : {'_', '-', '.', '|', ':', '@', '!', '$', '%', '&', '*', '+', '=', '?', '~', '^', '\'', '\\'})
    c[static_cast<unsigned char>(ch)] |= kCName;
  for (int ch : {'.', '-', '+', 'e', 'E'}) c[static_cast<unsigned char>(ch)] |= kCNumber;
  for (int ch = 0x80; ch < 0x100; ++ch) c[ch] = kCName;
  return c;
}
constexpr std::array<std::uint8_t, 256> kClass = make_classes();

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c + 32) : c; }

bool ieq(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

std::uint32_t rd32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;  // X binary is little-endian, as every host asekit targets
}
std::uint16_t rd16(const char* p) {
  std::uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

}  // namespace

Token Lexer::next_text() {
  const char* d = data_.data();
  const std::size_t n = data_.size();
  // Blanks and comments ("//" and "#" to the end of the line).
  for (;;) {
    while (pos_ < n) {
      const std::uint8_t c = kClass[static_cast<unsigned char>(d[pos_])];
      if (c == kCBlank) {
        ++pos_;
      } else if (c == kCNewline) {
        ++pos_;
        ++line_;
        line_start_ = pos_;
      } else {
        break;
      }
    }
    if (pos_ < n && (d[pos_] == '#' || (d[pos_] == '/' && pos_ + 1 < n && d[pos_ + 1] == '/'))) {
      while (pos_ < n && d[pos_] != '\n') ++pos_;
      continue;
    }
    break;
  }
  Token t;
  t.loc = text_loc(pos_);
  if (pos_ >= n) return t;
  const char ch = d[pos_];
  switch (ch) {
    case '{': ++pos_; t.kind = Tok::kOBrace; return t;
    case '}': ++pos_; t.kind = Tok::kCBrace; return t;
    case ',': case ';': ++pos_; t.kind = Tok::kSep; return t;
    case '<': {
      const std::size_t close = data_.find('>', pos_);
      if (close != std::string_view::npos && close - pos_ <= 64) {
        t.kind = Tok::kGuid;
        t.text = data_.substr(pos_ + 1, close - pos_ - 1);
        pos_ = close + 1;
        return t;
      }
      break;  // a lone '<': kOther below
    }
    case '"': {
      // Strings may escape '\\' and '"'; only then is a copy made.
      std::size_t p = pos_ + 1;
      bool escaped = false;
      while (p < n && d[p] != '"') {
        if (d[p] == '\\' && p + 1 < n && (d[p + 1] == '\\' || d[p + 1] == '"')) {
          escaped = true;
          ++p;
        } else if (d[p] == '\n') {
          ++line_;
          line_start_ = p + 1;
        }
        ++p;
      }
      t.kind = Tok::kString;
      if (p >= n) lex_error(t.loc, "unterminated string");
      const std::string_view raw = data_.substr(pos_ + 1, (p < n ? p : n) - pos_ - 1);
      pos_ = p < n ? p + 1 : n;
      if (!escaped) {
        t.text = raw;
      } else {
        scratch_.clear();
        for (std::size_t i = 0; i < raw.size(); ++i) {
          if (raw[i] == '\\' && i + 1 < raw.size() && (raw[i + 1] == '\\' || raw[i + 1] == '"')) ++i;
          scratch_.push_back(raw[i]);
        }
        t.text = scratch_;
      }
      return t;
    }
    default: break;
  }
  const std::uint8_t c0 = kClass[static_cast<unsigned char>(ch)];
  const bool number_start =
      (c0 & kCDigit) || ((ch == '-' || ch == '+' || ch == '.') && pos_ + 1 < n &&
                         ((kClass[static_cast<unsigned char>(d[pos_ + 1])] & kCDigit) ||
                          (d[pos_ + 1] == '.' && pos_ + 2 < n &&
                           (kClass[static_cast<unsigned char>(d[pos_ + 2])] & kCDigit))));
  if (number_start) {
    std::size_t e = pos_;
    bool is_int = true;
    while (e < n && (kClass[static_cast<unsigned char>(d[e])] & kCNumber)) {
      const char x = d[e];
      if (x == '.' || x == 'e' || x == 'E') is_int = false;
      ++e;
    }
    // A run of digits glued to letters ("01_Bone") is a name, not a number.
    if (e >= n || !(kClass[static_cast<unsigned char>(d[e])] & kCName)) {
      const char* b = d + pos_;
      if (*b == '+') ++b;
      double v = 0.0;
      const auto [p, ec] = std::from_chars(b, d + e, v);
      if (ec == std::errc() && p == d + e) {
        t.kind = Tok::kNumber;
        t.is_int = is_int;
        t.num = v;
        pos_ = e;
        return t;
      }
      if (ec == std::errc::result_out_of_range) {
        t.kind = Tok::kNumber;
        t.num = (*b == '-') ? -HUGE_VAL : HUGE_VAL;
        pos_ = e;
        return t;
      }
      t.kind = Tok::kError;
      lex_error(t.loc, fmt::format("malformed number '{}'", printable(data_.substr(pos_, e - pos_))));
      pos_ = e;
      return t;
    }
  }
  if (c0 & kCName) {
    std::size_t e = pos_;
    while (e < n && (kClass[static_cast<unsigned char>(d[e])] & kCName)) ++e;
    t.text = data_.substr(pos_, e - pos_);
    t.kind = ieq(t.text, "template") ? Tok::kTemplate : Tok::kName;
    pos_ = e;
    return t;
  }
  t.kind = Tok::kOther;
  t.text = data_.substr(pos_, 1);
  ++pos_;
  return t;
}

Token Lexer::next_binary() {
  Token t;
  t.loc.byte = base_ + static_cast<std::int64_t>(pos_);
  const char* d = data_.data();
  const std::size_t n = data_.size();
  if (list_left_ != 0) {
    --list_left_;
    t.kind = Tok::kNumber;
    if (list_float_) {
      if (float_bytes_ == 8) {
        double v;
        std::memcpy(&v, d + pos_, 8);
        t.num = v;
      } else {
        float v;
        std::memcpy(&v, d + pos_, 4);
        t.num = v;
      }
      pos_ += float_bytes_;
    } else {
      t.is_int = true;
      t.num = rd32(d + pos_);
      pos_ += 4;
    }
    return t;
  }
  if (dead_ || pos_ >= n) return t;
  if (n - pos_ < 2) {
    lex_error(t.loc, "truncated binary token");
    dead_ = true;
    t.kind = Tok::kError;
    return t;
  }
  const std::uint16_t id = rd16(d + pos_);
  pos_ += 2;
  auto need = [&](std::size_t bytes) {
    if (n - pos_ >= bytes) return true;
    lex_error(t.loc, fmt::format("truncated binary token {} ({} bytes needed, {} left)", id, bytes, n - pos_));
    dead_ = true;
    pos_ = n;
    t.kind = Tok::kError;
    return false;
  };
  switch (id) {
    case 1:    // TOKEN_NAME: DWORD count, chars
    case 2: {  // TOKEN_STRING: DWORD count, chars (the terminator follows as its own token)
      if (!need(4)) return t;
      const std::uint32_t len = rd32(d + pos_);
      pos_ += 4;
      if (!need(len)) return t;
      t.text = data_.substr(pos_, len);
      pos_ += len;
      t.kind = id == 1 ? Tok::kName : Tok::kString;
      if (t.kind == Tok::kName && ieq(t.text, "template")) t.kind = Tok::kTemplate;
      return t;
    }
    case 3:  // TOKEN_INTEGER: DWORD
      if (!need(4)) return t;
      t.kind = Tok::kNumber;
      t.is_int = true;
      t.num = rd32(d + pos_);
      pos_ += 4;
      return t;
    case 5: {  // TOKEN_GUID: DWORD, WORD, WORD, BYTE[8]
      if (!need(16)) return t;
      const auto* b = reinterpret_cast<const unsigned char*>(d + pos_);
      scratch_ = fmt::format("{:08x}-{:04x}-{:04x}-{:02x}{:02x}-{:02x}{:02x}{:02x}{:02x}{:02x}{:02x}", rd32(d + pos_),
                             rd16(d + pos_ + 4), rd16(d + pos_ + 6), b[8], b[9], b[10], b[11], b[12], b[13], b[14],
                             b[15]);
      pos_ += 16;
      t.kind = Tok::kGuid;
      t.text = scratch_;
      return t;
    }
    case 6:    // TOKEN_INTEGER_LIST: DWORD count, DWORD[count]
    case 7: {  // TOKEN_FLOAT_LIST: DWORD count, float or double [count]
      if (!need(4)) return t;
      const std::uint32_t count = rd32(d + pos_);
      pos_ += 4;
      const std::size_t elem = id == 6 ? 4 : float_bytes_;
      if (static_cast<std::uint64_t>(count) * elem > n - pos_) {
        lex_error(t.loc, fmt::format("binary list of {} values runs past the end ({} bytes left)", count, n - pos_));
        dead_ = true;
        pos_ = n;
        t.kind = Tok::kError;
        return t;
      }
      list_left_ = count;
      list_float_ = id == 7;
      t.kind = Tok::kSep;  // an empty list is just a separator; otherwise the next call yields its first value
      return t;
    }
    case 0x0a: t.kind = Tok::kOBrace; return t;
    case 0x0b: t.kind = Tok::kCBrace; return t;
    case 0x13: case 0x14: t.kind = Tok::kSep; return t;
    case 0x0c: t.kind = Tok::kOther; t.text = "("; return t;
    case 0x0d: t.kind = Tok::kOther; t.text = ")"; return t;
    case 0x0e: t.kind = Tok::kOther; t.text = "["; return t;
    case 0x0f: t.kind = Tok::kOther; t.text = "]"; return t;
    case 0x10: t.kind = Tok::kOther; t.text = "<"; return t;
    case 0x11: t.kind = Tok::kOther; t.text = ">"; return t;
    case 0x12: t.kind = Tok::kOther; t.text = "."; return t;
    case 0x1f: t.kind = Tok::kTemplate; return t;
    default:
      if (id >= 0x28 && id <= 0x34) {  // primitive type keywords (WORD, DWORD, FLOAT, ..., ARRAY)
        t.kind = Tok::kOther;
        t.text = "type";
        return t;
      }
      lex_error(t.loc, fmt::format("unknown binary token id {}", id));
      dead_ = true;
      t.kind = Tok::kError;
      return t;
  }
}

}  // namespace asekit::x::detail
