// lexer.h — private: the ASE tokenizer (string_view tokens over decoded text).
//
// Tokens: `*KEYWORD` (text without the '*'), `{`, `}`, a quoted string (text
// without the quotes; no escapes; a string missing its closing quote ends at the
// end of its line and is flagged `unterminated`), and a word: any other run of
// non-blank bytes (numbers, `0:`, `A:`, `Target`, `1,2,5`). Blanks are space,
// tab, CR, VT, FF and NUL; LF (and a CR not followed by LF) ends a line. Every
// token carries its offset, its 1-based line and the offset of its line start,
// so a caller can turn it into an original-file column (loc()).
// The lexer never allocates and never fails: at the end of the text it returns
// kEnd forever.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "asekit/core/diagnostics.h"
#include "asekit/core/math.h"
#include "asekit/core/text.h"
#include "keywords.h"
#include "number.h"

namespace asekit::ase::detail {

enum class TokenKind : std::uint8_t { kEnd, kKeyword, kOpen, kClose, kString, kWord };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  bool newline_before = false;  // a line break lies between the previous token and this one
  bool unterminated = false;    // kString only: no closing quote on its line
  Kw keyword = Kw::kUnknown;    // kKeyword only: find_keyword(text)
  std::string_view text;
  std::size_t offset = 0;       // of the token's first byte ('*', '"', ...)
  std::size_t line_start = 0;   // offset of the first byte of the token's line
  std::uint32_t line = 1;
};

// Byte classes for the scanner.
enum : std::uint8_t { kOther = 0, kBlank = 1, kNewline = 2, kCr = 3, kStop = 4 };

constexpr std::array<std::uint8_t, 256> make_lex_classes() {
  std::array<std::uint8_t, 256> c{};
  c[static_cast<unsigned char>(' ')] = kBlank;
  c[static_cast<unsigned char>('\t')] = kBlank;
  c[static_cast<unsigned char>('\v')] = kBlank;
  c[static_cast<unsigned char>('\f')] = kBlank;
  c[0] = kBlank;
  c[static_cast<unsigned char>('\n')] = kNewline;
  c[static_cast<unsigned char>('\r')] = kCr;
  c[static_cast<unsigned char>('{')] = kStop;
  c[static_cast<unsigned char>('}')] = kStop;
  c[static_cast<unsigned char>('"')] = kStop;
  return c;
}
inline constexpr std::array<std::uint8_t, 256> kLexClasses = make_lex_classes();

class LineCursor;

class Lexer {
 public:
  // `text` must outlive the lexer; `decoded` (may be null) maps columns back to
  // the original file for UTF-16 input.
  explicit Lexer(std::string_view text, const DecodedText* decoded = nullptr)
      : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()), decoded_(decoded) {}

  Token next() {
    if (has_peek_) {
      has_peek_ = false;
      return peek_;
    }
    return scan();
  }

  const Token& peek() {
    if (!has_peek_) {
      peek_ = scan();
      has_peek_ = true;
    }
    return peek_;
  }

  // Forgets a peeked token, so that the next read scans it again (and a
  // LineCursor can start where it starts).
  void unpeek() {
    if (!has_peek_) return;
    has_peek_ = false;
    p_ = begin_ + peek_.offset;
    line_ = peek_.line;
    line_start_ = peek_.line_start;
    newline_ = peek_.newline_before;
  }
  bool peeked() const { return has_peek_; }

  // Moves to where a LineCursor (made from this lexer, with nothing read since)
  // stopped: after the last argument it read, as if those were tokens.
  inline void commit(const LineCursor& c);

  // Bytes consumed so far (monotonic; includes a peeked token).
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  std::size_t size() const { return static_cast<std::size_t>(end_ - begin_); }

  SourceLoc loc(const Token& t) const { return loc_at(t.line, t.line_start, t.offset); }
  SourceLoc loc_at(std::uint32_t line, std::size_t line_start, std::size_t offset) const {
    SourceLoc l;
    l.line = line;
    if (decoded_ != nullptr && !decoded_->wide_chars.empty()) {
      l.column = original_column(*decoded_, line_start, offset);
    } else {
      l.column = static_cast<std::uint32_t>(offset - line_start + 1);
    }
    return l;
  }

 private:
  friend class LineCursor;

  static std::uint8_t cls(char ch) { return kLexClasses[static_cast<unsigned char>(ch)]; }

  void new_line() {
    ++line_;
    line_start_ = offset();
  }

  Token scan() {
    Token t;
    for (;;) {
      if (p_ == end_) {
        t.newline_before = newline_;
        fill(t, p_);
        newline_ = false;
        return t;
      }
      const std::uint8_t c = cls(*p_);
      if (c == kBlank) {
        ++p_;
      } else if (c == kNewline) {
        ++p_;
        new_line();
        newline_ = true;
      } else if (c == kCr) {
        ++p_;
        if (p_ == end_ || *p_ != '\n') {
          new_line();
          newline_ = true;
        }
      } else {
        break;
      }
    }
    t.newline_before = newline_;
    newline_ = false;
    const char* start = p_;
    fill(t, start);
    switch (*p_) {
      case '{':
        t.kind = TokenKind::kOpen;
        t.text = std::string_view(p_, 1);
        ++p_;
        return t;
      case '}':
        t.kind = TokenKind::kClose;
        t.text = std::string_view(p_, 1);
        ++p_;
        return t;
      case '"': {
        ++p_;
        const char* s = p_;
        while (p_ != end_ && *p_ != '"' && *p_ != '\n') ++p_;
        t.kind = TokenKind::kString;
        if (p_ != end_ && *p_ == '"') {
          t.text = std::string_view(s, static_cast<std::size_t>(p_ - s));
          ++p_;
        } else {
          const char* e = p_;
          if (e != s && e[-1] == '\r') --e;
          t.text = std::string_view(s, static_cast<std::size_t>(e - s));
          t.unterminated = true;
        }
        return t;
      }
      case '*':
        t.kind = TokenKind::kKeyword;
        ++p_;
        break;
      default:
        t.kind = TokenKind::kWord;
        break;
    }
    const char* s = p_;
    p_ = skip_plain(p_, end_);
    while (p_ != end_ && cls(*p_) == kOther) ++p_;
    t.text = std::string_view(s, static_cast<std::size_t>(p_ - s));
    if (t.kind == TokenKind::kKeyword) t.keyword = find_keyword(t.text);
    return t;
  }

  // Keywords and numbers are made of bytes in '#'..'z', none of which ends a
  // word: skips such bytes eight at a time and returns the first byte outside
  // that range (or near the end), where the exact byte loop takes over.
  static const char* skip_plain(const char* p, const char* e) {
    if constexpr (std::endian::native == std::endian::little) {
      constexpr std::uint64_t kOnes = ~std::uint64_t{0} / 255;
      constexpr std::uint64_t kHigh = kOnes * 0x80;
      while (e - p >= 8) {
        std::uint64_t x;
        std::memcpy(&x, p, 8);
        // The high bit of each byte below '#' or above 'z' (exact for the first such byte).
        const std::uint64_t below = (x - kOnes * '#') & ~x;
        const std::uint64_t above = (x + kOnes * (127 - 'z')) | x;
        const std::uint64_t stop = (below | above) & kHigh;
        if (stop != 0) return p + std::countr_zero(stop) / 8;
        p += 8;
      }
    }
    return p;
  }

  void fill(Token& t, const char* at) const {
    t.offset = static_cast<std::size_t>(at - begin_);
    t.line = line_;
    t.line_start = line_start_;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  const DecodedText* decoded_;
  std::uint32_t line_ = 1;
  std::size_t line_start_ = 0;
  bool newline_ = false;
  bool has_peek_ = false;
  Token peek_;

};

}  // namespace asekit::ase::detail

namespace asekit::ase::detail {

// Reads fixed-shape lines (*MESH_VERTEX i x y z, ...) straight from the bytes,
// for the parser's hot list entries. It accepts only the exporter's own shape:
// arguments separated by spaces or tabs, unsigned indices ("12" or "12:"),
// integers of up to nine digits and fixed-point numbers, each ending at a blank
// or a line break. Anything else (another blank, an exponent, a quote, a brace,
// a line break before the last argument) makes a read fail, and the caller then
// reads the line again through the token path, which owns every diagnostic.
// Nothing is consumed until the caller commits with Lexer::commit(); reads fail
// while the lexer holds a peeked token.
class LineCursor {
 public:
  explicit LineCursor(const Lexer& lex)
      : begin_(lex.begin_),
        p_(lex.has_peek_ ? nullptr : lex.p_),
        e_(lex.has_peek_ ? nullptr : lex.end_),
        line_(lex.line_),
        line_start_(lex.line_start_) {}

  // Skips blanks and line breaks (counting lines as the lexer does) to
  // "*name" ending a word; the entry's arguments follow. On false the cursor
  // may have moved past the blanks, so another name can be tried there; the
  // lexer itself is only moved by commit().
  bool keyword(std::string_view name) {
    const char* q = p_;
    for (;; ++q) {
      if (q == e_) return false;
      if (*q == ' ' || *q == '\t') continue;
      if (*q == '\n' || (*q == '\r' && (q + 1 == e_ || q[1] != '\n'))) {
        ++line_;
        line_start_ = static_cast<std::size_t>(q + 1 - begin_);
        continue;
      }
      if (*q == '\r') continue;  // CR LF: the LF ends the line
      break;
    }
    p_ = q;
    if (!at_keyword(q, name)) return false;
    keyword_offset_ = static_cast<std::size_t>(q - begin_);
    p_ = q + 1 + name.size();
    return true;
  }
  // "*name" later on the same line (MESH_FACE ... *MESH_SMOOTHING g *MESH_MTLID m).
  bool inline_keyword(std::string_view name) {
    const char* q = skip_blanks();
    if (!at_keyword(q, name)) return false;
    p_ = q + 1 + name.size();
    return true;
  }

  // Where the last keyword() found its keyword, for Lexer::loc_at().
  std::uint32_t line() const { return line_; }
  std::size_t line_start() const { return line_start_; }
  std::size_t keyword_offset() const { return keyword_offset_; }

  // An index as written on list entries: digits{1,9}, then an optional ':'.
  bool index(std::uint32_t& v) { return read_index(v, true); }
  // An index with no ':' (MESH_FACE's corner values).
  bool plain_index(std::uint32_t& v) { return read_index(v, false); }

  bool integer(std::int64_t& v) {
    const char* q = skip_blanks();
    std::int64_t x = 0;
    if (!read_int(q, x) || !ends_word(q)) return false;
    v = x;
    p_ = q;
    return true;
  }

  bool number(float& v) {
    const char* q = skip_blanks();
    float x = 0;
    if (!(e_ - q >= 9 && scan_short_fixed_point(q, x)) && !scan_fixed_point(q, e_, x)) return false;
    if (!ends_word(q)) return false;
    v = x;
    p_ = q;
    return true;
  }

  bool vec3(Vec3& v) {
    Vec3 r;
    if (!number(r.x) || !number(r.y) || !number(r.z)) return false;
    v = r;
    return true;
  }

  // MESH_FACE's labels "A:" .. "CA:", followed by a blank: 0..2 for the corners
  // A, B, C, 3..5 for the edges AB, BC, CA, or -1 (nothing consumed).
  int face_label() {
    const char* q = skip_blanks();
    int slot = -1;
    if (e_ - q >= 3 && q[1] == ':') {
      slot = q[0] == 'A' ? 0 : q[0] == 'B' ? 1 : q[0] == 'C' ? 2 : -1;
      q += 2;
    } else if (e_ - q >= 4 && q[2] == ':') {
      const std::string_view l(q, 2);
      slot = l == "AB" ? 3 : l == "BC" ? 4 : l == "CA" ? 5 : -1;
      q += 3;
    }
    if (slot < 0 || (*q != ' ' && *q != '\t')) return -1;
    p_ = q;
    return slot;
  }

  // MESH_SMOOTHING's arguments: words of comma-separated groups 0..32 (empty
  // pieces allowed, as in "1,2," or ","), up to the end of the arguments, as a
  // bit set (group g is bit g - 1).
  bool smoothing_groups(std::uint32_t& bits) {
    if (e_ == nullptr) return false;
    std::uint32_t r = 0;
    for (const char* q = p_;;) {
      q = skip_blanks(q);
      if (ends_args(q)) {
        bits = r;
        p_ = q;
        return true;
      }
      while (!ends_word(q)) {
        if (*q == ',') {
          ++q;
          continue;
        }
        std::int64_t g = 0;
        if (*q == '-' || !scan_int(q, e_, g) || g > 32 || (!ends_word(q) && *q != ',')) return false;
        if (g > 0) r |= 1u << (g - 1);
      }
    }
  }

  // The line has no further argument: it ends, or a keyword comes next.
  bool args_end() const { return e_ != nullptr && ends_args(skip_blanks()); }
  // Nothing but blanks before the line ends.
  bool line_end() const {
    if (e_ == nullptr) return false;
    const char* q = skip_blanks();
    return q == e_ || *q == '\n' || *q == '\r';
  }

 private:
  const char* skip_blanks() const { return skip_blanks(p_); }
  const char* skip_blanks(const char* q) const {
    while (q != e_ && is_blank(*q)) ++q;
    return q;
  }
  static bool is_blank(char c) { return c == ' ' || c == '\t'; }
  // Where the lexer would end a word (the rarer blanks and stops are not taken).
  bool ends_word(const char* q) const { return q == e_ || *q == ' ' || *q == '\t' || *q == '\n' || *q == '\r'; }
  bool ends_args(const char* q) const { return q == e_ || *q == '\n' || *q == '\r' || *q == '*'; }

  bool read_index(std::uint32_t& v, bool colon) {
    const char* q = skip_blanks();
    std::int64_t x = 0;
    if (q == e_ || *q == '-' || !read_int(q, x)) return false;
    if (colon && q != e_ && *q == ':') ++q;
    if (!ends_word(q)) return false;
    v = static_cast<std::uint32_t>(x);
    p_ = q;
    return true;
  }

  bool read_int(const char*& q, std::int64_t& x) const {
    return (e_ - q >= 9 && scan_short_int(q, x)) || scan_int(q, e_, x);
  }
  bool at_keyword(const char* q, std::string_view name) const {
    const std::size_t n = name.size();
    return q != e_ && *q == '*' && static_cast<std::size_t>(e_ - q) > n &&
           same_text(std::string_view(q + 1, n), name) && ends_word(q + 1 + n);
  }

  friend class Lexer;
  const char* begin_;
  const char* p_;
  const char* e_;
  std::uint32_t line_;
  std::size_t line_start_;
  std::size_t keyword_offset_ = 0;
};

inline void Lexer::commit(const LineCursor& c) {
  if (c.p_ == nullptr) return;
  p_ = c.p_;
  line_ = c.line_;
  line_start_ = c.line_start_;
  newline_ = false;
}

}  // namespace asekit::ase::detail
