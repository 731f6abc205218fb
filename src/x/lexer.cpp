#include "lexer.h"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "asekit/core/text.h"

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

constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr std::uint64_t kExactDigits = std::uint64_t{1} << 53;

bool is_digit(char c) { return static_cast<unsigned>(static_cast<unsigned char>(c)) - '0' <= 9; }

// Appends the run of digits at `p` (up to `e`) to `acc`, counting them in
// `count`; returns the end of the run, or nullptr once `count` passes 19 (what
// a uint64 always holds). With eight bytes readable, one little-endian load
// finds where the run ends and a few multiplies make its first eight digits a
// value; longer runs and the last bytes of the input go a byte at a time.
[[gnu::always_inline]] inline const char* append_digits(const char* p, const char* e, std::uint64_t& acc,
                                                        unsigned& count) {
  if constexpr (std::endian::native == std::endian::little) {
    if (e - p >= 8) {
      constexpr std::uint64_t kOnes = 0x0101010101010101u;
      std::uint64_t x;
      std::memcpy(&x, p, 8);
      const std::uint64_t a = x ^ (kOnes * '0');  // digits become 0..9, other bytes 10..255
      // The high bit of each byte >= 10, exact up to the first one (no carry reaches it).
      const std::uint64_t stops = ((a + kOnes * (128 - 10)) | a) & (kOnes * 0x80);
      const unsigned k = stops == 0 ? 8u : static_cast<unsigned>(std::countr_zero(stops)) / 8;
      if (k == 0) return p;
      if ((count += k) > 19) return nullptr;
      std::uint64_t v = a << (8 * (8 - k));  // first digit most significant, zeros above
      v = (v * 10 + (v >> 8)) & 0x00FF00FF00FF00FFu;
      v = (v * 100 + (v >> 16)) & 0x0000FFFF0000FFFFu;
      v = (v * 10000 + (v >> 32)) & 0xFFFFFFFFu;
      static constexpr std::uint64_t kScale[9] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
      acc = acc * kScale[k] + v;
      p += k;
      if (k < 8) return p;
    }
  }
  for (; p < e && is_digit(*p); ++p) {
    if (++count > 19) return nullptr;
    acc = acc * 10 + static_cast<std::uint64_t>(*p - '0');
  }
  return p;
}

// What a byte is between two numbers: kClass's blanks, the kSep characters,
// a newline, the start of a comment ('#', or '/' when another follows), or
// the end of the gap.
enum : std::uint8_t { kGapEnd, kGapSpace, kGapSkip, kGapNewline, kGapComment };
constexpr std::array<std::uint8_t, 256> make_gap() {
  std::array<std::uint8_t, 256> g{};
  for (int ch = 0; ch < 256; ++ch)
    if (kClass[static_cast<std::size_t>(ch)] == kCBlank) g[static_cast<std::size_t>(ch)] = kGapSkip;
  g[static_cast<unsigned char>(' ')] = kGapSpace;
  g[static_cast<unsigned char>(',')] = kGapSkip;
  g[static_cast<unsigned char>(';')] = kGapSkip;
  g[static_cast<unsigned char>('\n')] = kGapNewline;
  g[static_cast<unsigned char>('#')] = kGapComment;
  g[static_cast<unsigned char>('/')] = kGapComment;
  return g;
}
constexpr std::array<std::uint8_t, 256> kGap = make_gap();

// The end of the run of ' ' at `p` (< n): indentation is most of what lies
// between the numbers of a text file, so eight bytes are tested at a time.
std::size_t skip_spaces(const char* d, std::size_t p, std::size_t n) {
  if constexpr (std::endian::native == std::endian::little) {
    constexpr std::uint64_t kOnes = 0x0101010101010101u, kHigh = kOnes * 0x80;
    while (n - p >= 8) {
      std::uint64_t x;
      std::memcpy(&x, d + p, 8);
      x ^= kOnes * ' ';  // spaces become 0
      // The high bit of each non-zero byte, exact for every byte.
      const std::uint64_t other = (((x & ~kHigh) + ~kHigh) | x) & kHigh;
      if (other != 0) return p + static_cast<unsigned>(std::countr_zero(other)) / 8;
      p += 8;
    }
  }
  while (p < n && d[p] == ' ') ++p;
  return p;
}

// Reads up to `count` plain numbers (see Lexer::fast_reals) from `pos` into
// `out`, as floats or, with kDword, as DWORDs (unsigned, no '.'); stops before
// the separators that precede anything else. The skipping must consume exactly
// what next_text() consumes as blanks, comments and kSep tokens, and count
// lines the same way. Returns how many were read; `pos`, `line`, `line_start`
// are then after the last of them.
template <bool kDword, class T>
std::size_t scan_plain(std::string_view data, std::size_t& pos, std::uint32_t& line, std::size_t& line_start, T* out,
                       std::size_t count) {
  const char* const d = data.data();
  const std::size_t n = data.size();
  const char* const end = d + n;
  std::size_t done = 0;
  std::size_t p = pos, ls = line_start;
  std::uint32_t ln = line;
  for (; done < count; ++done) {
    for (;;) {
      if (p >= n) return done;
      const std::uint8_t g = kGap[static_cast<unsigned char>(d[p])];
      if (g == kGapEnd) break;
      if (g == kGapSkip) {  // most gaps are one ',' or ';'
        ++p;
      } else if (g == kGapSpace) {
        p = skip_spaces(d, p, n);
      } else if (g == kGapNewline) {
        ++p;
        ++ln;
        ls = p;
      } else if (d[p] == '#' || (p + 1 < n && d[p + 1] == '/')) {
        const void* nl = std::memchr(d + p, '\n', n - p);
        p = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - d) : n;
      } else {
        break;  // a lone '/'
      }
    }
    const char* q = d + p;
    const bool negative = *q == '-';
    if (negative || *q == '+') {
      if constexpr (kDword) {
        if (negative) return done;
      }
      ++q;
    }
    // Nineteen digits always fit a uint64; more go to from_chars.
    std::uint64_t digits = 0;
    unsigned total = 0, decimals = 0;
    const char* const int_begin = q;
    q = append_digits(q, end, digits, total);
    if (q == nullptr || q == int_begin) return done;
    if (q < end && *q == '.') {
      if constexpr (kDword) return done;
      const char* const frac = q + 1;
      q = append_digits(frac, end, digits, total);
      if (q == nullptr || q == frac) return done;
      decimals = static_cast<unsigned>(q - frac);
    }
    // An exponent, a second '.', a sign or a letter glued on: the token path decides.
    if (q < end && (kClass[static_cast<unsigned char>(*q)] & kCName)) return done;
    if constexpr (kDword) {
      if (digits > 0xFFFFFFFFu) return done;
      out[done] = static_cast<std::uint32_t>(digits);
    } else {
      if (digits > kExactDigits || decimals > 22) return done;
      const double mag = static_cast<double>(digits) / kPow10[decimals];
      // |value| <= 2^53, far inside float range: the token path's saturation never applies.
      out[done] = static_cast<float>(negative ? -mag : mag);
    }
    p = static_cast<std::size_t>(q - d);
    pos = p;
    line = ln;
    line_start = ls;
  }
  return done;
}

}  // namespace

std::size_t Lexer::fast_reals(float* out, std::size_t n) {
  return binary_ ? binary_values<false>(out, n) : scan_plain<false>(data_, pos_, line_, line_start_, out, n);
}

std::size_t Lexer::fast_dwords(std::uint32_t* out, std::size_t n) {
  return binary_ ? binary_values<true>(out, n) : scan_plain<true>(data_, pos_, line_, line_start_, out, n);
}

// Between values only separator tokens (0x13, 0x14) and list headers that fit
// the bytes left are read; everything else, and a float list where DWORDs are
// wanted (the token path checks those values), is left to next_binary(). As in
// text, what precedes a value is consumed only together with the value.
template <bool kDword, class T>
std::size_t Lexer::binary_values(T* out, std::size_t count) {
  const char* const d = data_.data();
  const std::size_t n = data_.size();
  std::size_t done = 0;
  while (done < count) {
    if (list_left_ == 0) {
      std::size_t p = pos_;
      std::uint32_t left = 0;
      bool is_float = false;
      while (left == 0) {
        if (dead_ || n - p < 2) return done;
        const std::uint16_t id = rd16(d + p);
        if (id == 0x13 || id == 0x14) {
          p += 2;
          continue;
        }
        if ((id != 6 && id != 7) || n - p < 6) return done;
        const std::uint32_t c = rd32(d + p + 2);
        is_float = id == 7;
        if (static_cast<std::uint64_t>(c) * (is_float ? float_bytes_ : 4) > n - p - 6) return done;
        p += 6;
        left = c;
      }
      if (kDword && is_float) return done;
      pos_ = p;
      list_left_ = left;
      list_float_ = is_float;
    }
    if (kDword && list_float_) return done;
    const std::size_t take = std::min<std::size_t>(count - done, list_left_);
    for (std::size_t i = 0; i < take; ++i) {
      const char* const at = d + pos_ + i * (list_float_ ? float_bytes_ : 4);
      if constexpr (kDword) {
        out[done + i] = rd32(at);
      } else if (!list_float_) {
        out[done + i] = static_cast<float>(static_cast<double>(rd32(at)));
      } else if (float_bytes_ == 4) {
        // The token path widens to double and narrows back, which quiets a
        // signalling NaN; a compiler may drop that round trip here, so it is
        // written out.
        std::uint32_t bits = rd32(at);
        if ((bits & 0x7F800000u) == 0x7F800000u && (bits & 0x007FFFFFu) != 0) bits |= 0x00400000u;
        out[done + i] = std::bit_cast<float>(bits);
      } else {
        double v;
        std::memcpy(&v, at, 8);
        out[done + i] = std::abs(v) > std::numeric_limits<float>::max() && std::isfinite(v)
                            ? (v < 0 ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity())
                            : static_cast<float>(v);
      }
    }
    pos_ += take * (list_float_ ? float_bytes_ : 4);
    list_left_ -= static_cast<std::uint32_t>(take);
    done += take;
  }
  return done;
}

Location Lexer::next_loc_from(const Mark& mk) const {
  if (binary_) return Location{{}, base_ + static_cast<std::int64_t>(mk.pos)};
  const char* d = data_.data();
  const std::size_t n = data_.size();
  std::size_t p = mk.pos;
  std::uint32_t line = mk.line;
  std::size_t line_start = mk.line_start;
  for (;;) {
    while (p < n) {
      const std::uint8_t c = kClass[static_cast<unsigned char>(d[p])];
      if (c == kCBlank) {
        ++p;
      } else if (c == kCNewline) {
        ++p;
        ++line;
        line_start = p;
      } else {
        break;
      }
    }
    if (p < n && (d[p] == '#' || (d[p] == '/' && p + 1 < n && d[p + 1] == '/'))) {
      while (p < n && d[p] != '\n') ++p;
      continue;
    }
    break;
  }
  Location l;
  l.loc.line = line;
  l.loc.column = static_cast<std::uint32_t>(p - line_start + 1);
  return l;
}

// Blanks, newlines (counted) and comments ("//" and "#" to the end of the line).
[[gnu::always_inline]] inline void Lexer::skip_blanks_and_comments() {
  const char* d = data_.data();
  const std::size_t n = data_.size();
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
}

// A number starts at pos_ (< size): a digit, or '-' '+' '.' before a digit
// or before '.' and a digit.
[[gnu::always_inline]] inline bool Lexer::number_starts_here() const {
  const char* d = data_.data();
  const std::size_t n = data_.size();
  const char ch = d[pos_];
  return (kClass[static_cast<unsigned char>(ch)] & kCDigit) ||
         ((ch == '-' || ch == '+' || ch == '.') && pos_ + 1 < n &&
          ((kClass[static_cast<unsigned char>(d[pos_ + 1])] & kCDigit) ||
           (d[pos_ + 1] == '.' && pos_ + 2 < n && (kClass[static_cast<unsigned char>(d[pos_ + 2])] & kCDigit))));
}

// GUID: '<' text '>' within 64 bytes, handed out without the brackets; false
// (nothing consumed) for a lone '<'.
bool Lexer::text_guid(Token& t) {
  const std::size_t close = data_.find('>', pos_);
  if (close == std::string_view::npos || close - pos_ > 64) return false;
  t.kind = Tok::kGuid;
  t.text = data_.substr(pos_ + 1, close - pos_ - 1);
  pos_ = close + 1;
  return true;
}

// STRING: '"' chars '"'. Strings may escape '\\' and '"'; only then is a copy made.
void Lexer::text_string(Token& t) {
  const char* d = data_.data();
  const std::size_t n = data_.size();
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
    return;
  }
  scratch_.clear();
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == '\\' && i + 1 < raw.size() && (raw[i + 1] == '\\' || raw[i + 1] == '"')) ++i;
    scratch_.push_back(raw[i]);
  }
  t.text = scratch_;
}

// NUMBER: the run of number characters, read with from_chars (out of range
// saturates to ±HUGE_VAL, malformed is a kError). False (nothing consumed)
// when the run is glued to letters ("01_Bone"): a name, not a number.
[[gnu::always_inline]] inline bool Lexer::text_number(Token& t) {
  const char* d = data_.data();
  const std::size_t n = data_.size();
  std::size_t e = pos_;
  bool is_int = true;
  while (e < n && (kClass[static_cast<unsigned char>(d[e])] & kCNumber)) {
    const char x = d[e];
    if (x == '.' || x == 'e' || x == 'E') is_int = false;
    ++e;
  }
  if (e < n && (kClass[static_cast<unsigned char>(d[e])] & kCName)) return false;
  const char* b = d + pos_;
  if (*b == '+') ++b;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(b, d + e, v);
  if (ec == std::errc() && p == d + e) {
    t.kind = Tok::kNumber;
    t.is_int = is_int;
    t.num = v;
  } else if (ec == std::errc::result_out_of_range) {
    t.kind = Tok::kNumber;
    t.num = (*b == '-') ? -HUGE_VAL : HUGE_VAL;
  } else {
    t.kind = Tok::kError;
    lex_error(t.loc, fmt::format("malformed number '{}'", printable(data_.substr(pos_, e - pos_))));
  }
  pos_ = e;
  return true;
}

// NAME: a run of name characters; "template" in any case is the keyword.
[[gnu::always_inline]] inline void Lexer::text_name(Token& t) {
  const char* d = data_.data();
  const std::size_t n = data_.size();
  std::size_t e = pos_;
  while (e < n && (kClass[static_cast<unsigned char>(d[e])] & kCName)) ++e;
  t.text = data_.substr(pos_, e - pos_);
  t.kind = iequals_ascii(t.text, "template") ? Tok::kTemplate : Tok::kName;
  pos_ = e;
}

Token Lexer::next_text() {
  skip_blanks_and_comments();
  Token t;
  t.loc = text_loc(pos_);
  if (pos_ >= data_.size()) return t;
  const char ch = data_[pos_];
  switch (ch) {
    case '{': ++pos_; t.kind = Tok::kOBrace; return t;
    case '}': ++pos_; t.kind = Tok::kCBrace; return t;
    case ',': case ';': ++pos_; t.kind = Tok::kSep; return t;
    case '<':
      if (text_guid(t)) return t;
      break;  // a lone '<': kOther below
    case '"': text_string(t); return t;
    default: break;
  }
  if (number_starts_here() && text_number(t)) return t;
  if (kClass[static_cast<unsigned char>(ch)] & kCName) {
    text_name(t);
    return t;
  }
  t.kind = Tok::kOther;
  t.text = data_.substr(pos_, 1);
  ++pos_;
  return t;
}

// Whether `bytes` of token `id` are left; if not, the stream ends with a kError.
[[gnu::always_inline]] inline bool Lexer::binary_need(Token& t, std::uint16_t id, std::size_t bytes) {
  const std::size_t n = data_.size();
  if (n - pos_ >= bytes) return true;
  lex_error(t.loc, fmt::format("truncated binary token {} ({} bytes needed, {} left)", id, bytes, n - pos_));
  dead_ = true;
  pos_ = n;
  t.kind = Tok::kError;
  return false;
}

// TOKEN_NAME (1), TOKEN_STRING (2): DWORD count, chars (a string's terminator
// follows as its own token).
void Lexer::binary_name_or_string(Token& t, std::uint16_t id) {
  if (!binary_need(t, id, 4)) return;
  const std::uint32_t len = rd32(data_.data() + pos_);
  pos_ += 4;
  if (!binary_need(t, id, len)) return;
  t.text = data_.substr(pos_, len);
  pos_ += len;
  t.kind = id == 1 ? Tok::kName : Tok::kString;
  if (t.kind == Tok::kName && iequals_ascii(t.text, "template")) t.kind = Tok::kTemplate;
}

// TOKEN_INTEGER (3): DWORD.
void Lexer::binary_integer(Token& t, std::uint16_t id) {
  if (!binary_need(t, id, 4)) return;
  t.kind = Tok::kNumber;
  t.is_int = true;
  t.num = rd32(data_.data() + pos_);
  pos_ += 4;
}

// TOKEN_GUID (5): DWORD, WORD, WORD, BYTE[8], handed out in text form.
void Lexer::binary_guid(Token& t, std::uint16_t id) {
  if (!binary_need(t, id, 16)) return;
  const char* d = data_.data();
  const auto* b = reinterpret_cast<const unsigned char*>(d + pos_);
  scratch_ = fmt::format("{:08x}-{:04x}-{:04x}-{:02x}{:02x}-{:02x}{:02x}{:02x}{:02x}{:02x}{:02x}", rd32(d + pos_),
                         rd16(d + pos_ + 4), rd16(d + pos_ + 6), b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]);
  pos_ += 16;
  t.kind = Tok::kGuid;
  t.text = scratch_;
}

// TOKEN_INTEGER_LIST (6): DWORD count, DWORD[count]; TOKEN_FLOAT_LIST (7):
// DWORD count, float or double [count]. Starts the list; its values follow
// one per call to next_binary().
void Lexer::binary_list_header(Token& t, std::uint16_t id) {
  if (!binary_need(t, id, 4)) return;
  const std::size_t n = data_.size();
  const std::uint32_t count = rd32(data_.data() + pos_);
  pos_ += 4;
  const std::size_t elem = id == 6 ? 4 : float_bytes_;
  if (static_cast<std::uint64_t>(count) * elem > n - pos_) {
    lex_error(t.loc, fmt::format("binary list of {} values runs past the end ({} bytes left)", count, n - pos_));
    dead_ = true;
    pos_ = n;
    t.kind = Tok::kError;
    return;
  }
  list_left_ = count;
  list_float_ = id == 7;
  t.kind = Tok::kSep;  // an empty list is just a separator; otherwise the next call yields its first value
}

// The primitive type keywords (WORD, DWORD, FLOAT, ..., ARRAY: 0x28..0x34);
// any other id ends the stream with a kError.
void Lexer::binary_keyword(Token& t, std::uint16_t id) {
  if (id >= 0x28 && id <= 0x34) {
    t.kind = Tok::kOther;
    t.text = "type";
    return;
  }
  lex_error(t.loc, fmt::format("unknown binary token id {}", id));
  dead_ = true;
  t.kind = Tok::kError;
}

Token Lexer::next_binary() {
  Token t;
  t.loc.byte = base_ + static_cast<std::int64_t>(pos_);
  if (list_left_ != 0) {  // the next value of the integer or float list in progress
    const char* d = data_.data();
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
  const std::size_t n = data_.size();
  if (dead_ || pos_ >= n) return t;
  if (n - pos_ < 2) {
    lex_error(t.loc, "truncated binary token");
    dead_ = true;
    t.kind = Tok::kError;
    return t;
  }
  const std::uint16_t id = rd16(data_.data() + pos_);
  pos_ += 2;
  switch (id) {
    case 1: case 2: binary_name_or_string(t, id); return t;
    case 3: binary_integer(t, id); return t;
    case 5: binary_guid(t, id); return t;
    case 6: case 7: binary_list_header(t, id); return t;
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
    default: binary_keyword(t, id); return t;
  }
}

}  // namespace asekit::x::detail
