// lexer.h — private: one token stream over text or binary X bodies.
//
// Text and binary X files carry the same grammar; this lexer hides the
// difference so the object reader (parser.cpp) is written once. Binary integer
// and float lists are handed out one number per token, so a list may span
// several template members (a binary Mesh writes nVertices and the vertices in
// two lists, or one) without the reader caring. Lexical errors are reported to
// the Diagnostics and produce a kError token; the stream then continues (text)
// or ends (binary, where a bad token id leaves no way to resynchronise).
// The lexer never allocates per token except for strings with escapes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "asekit/core/diagnostics.h"
#include "asekit/x/document.h"

namespace asekit::x::detail {

enum class Tok : std::uint8_t {
  kEof, kName, kString, kNumber, kGuid, kOBrace, kCBrace, kSep, kTemplate, kOther, kError
};

struct Token {
  Tok kind = Tok::kEof;
  bool is_int = false;     // kNumber: written without '.' / exponent (text) or from an integer list (binary)
  double num = 0.0;        // kNumber
  std::string_view text;   // kName, kString (escapes undone), kGuid (no brackets), kOther (one char)
  Location loc;
};

class Lexer {
 public:
  // `data` is the body (text: the whole file, scanning from `start`, so that
  // columns on line 1 count the header; binary: the bytes after the header, with
  // `base` added to offsets for locations).
  Lexer(std::string_view data, std::size_t start, bool binary, int float_bits, std::int64_t base,
        Diagnostics& diags)
      : data_(data), pos_(start), binary_(binary), float_bytes_(float_bits == 64 ? 8 : 4),
        base_(base), diags_(diags) {}

  Token next() { return binary_ ? next_binary() : next_text(); }
  // Bytes not yet consumed: an upper bound for what counts can still be honoured.
  std::size_t bytes_left() const {
    return pos_ < data_.size() ? data_.size() - pos_ : 0;
  }
  bool binary() const { return binary_; }
  Location here() const { return binary_ ? Location{{}, base_ + static_cast<std::int64_t>(pos_)} : text_loc(pos_); }

 private:
  Location text_loc(std::size_t at) const {
    Location l;
    l.loc.line = line_;
    l.loc.column = static_cast<std::uint32_t>(at - line_start_ + 1);
    return l;
  }
  void lex_error(const Location& at, std::string msg) {
    if (binary_) diags_.report_at_byte(Severity::kError, "x.syntax", at.byte, std::move(msg));
    else diags_.error("x.syntax", at.loc, std::move(msg));
  }

  Token next_text();
  Token next_binary();

  std::string_view data_;
  std::size_t pos_ = 0;
  bool binary_ = false;
  std::size_t float_bytes_ = 4;
  std::int64_t base_ = 0;
  Diagnostics& diags_;
  // text
  std::uint32_t line_ = 1;
  std::size_t line_start_ = 0;
  std::string scratch_;
  // binary lists in progress
  std::uint32_t list_left_ = 0;
  bool list_float_ = false;
  bool dead_ = false;
};

}  // namespace asekit::x::detail
