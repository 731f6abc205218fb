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
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "asekit/core/diagnostics.h"
#include "asekit/core/text.h"

namespace asekit::ase::detail {

enum class TokenKind : std::uint8_t { kEnd, kKeyword, kOpen, kClose, kString, kWord };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  bool newline_before = false;  // a line break lies between the previous token and this one
  bool unterminated = false;    // kString only: no closing quote on its line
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

  // Bytes consumed so far (monotonic; includes a peeked token).
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  std::size_t size() const { return static_cast<std::size_t>(end_ - begin_); }

  SourceLoc loc(const Token& t) const {
    SourceLoc l;
    l.line = t.line;
    if (decoded_ != nullptr && !decoded_->wide_chars.empty()) {
      l.column = original_column(*decoded_, t.line_start, t.offset);
    } else {
      l.column = static_cast<std::uint32_t>(t.offset - t.line_start + 1);
    }
    return l;
  }

 private:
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
    while (p_ != end_ && cls(*p_) == kOther) ++p_;
    t.text = std::string_view(s, static_cast<std::size_t>(p_ - s));
    return t;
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
