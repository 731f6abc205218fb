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

  // ---- the fast path for long numeric arrays ----
  // What next() would hand out as separator tokens (',' ';'), blanks, newlines
  // and comments, followed by one plain decimal number, is read here in one
  // tight loop without building tokens. A "plain" number is
  // [+-]digits[.digits] with at least one digit before any '.', at most 19
  // digits in all forming an integer m <= 2^53, at most 22 decimals, and a
  // byte after it that cannot continue a number or a name (so no exponent, no
  // "1_Bone"). Then m and 10^decimals are exact doubles and the one division
  // m / 10^decimals is the correctly rounded value: bit-identical to the
  // std::from_chars that next() uses (Clinger's fast path).
  //
  // Each value is all or nothing: at anything else (a GUID, a string, a
  // brace, a name, an exponent, a long or malformed number, the end) the
  // reader stops BEFORE the separators that precede it, so the token path
  // resumes in exactly the state it would have reached by itself and reports
  // exactly what it always did, at the same line:column.
  //
  // Binary input: values of integer and float lists are copied out directly,
  // converted as the token path converts them (see binary_values).
  //
  // Reads up to `n` values into `out`; returns how many were read.
  std::size_t fast_reals(float* out, std::size_t n);
  // The same for DWORDs: plain unsigned integers (no sign, no '.') up to
  // 4294967295; anything else (including "5.0", which the token path accepts)
  // is left to the token path.
  std::size_t fast_dwords(std::uint32_t* out, std::size_t n);

  // Where the token path is now, to find out later, and only if a diagnostic
  // needs it, where the next token starts (what next().loc would have said).
  struct Mark {
    std::size_t pos;
    std::uint32_t line;
    std::size_t line_start;
  };
  Mark mark() const { return {pos_, line_, line_start_}; }
  Location next_loc_from(const Mark& m) const;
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

  // next_text() and next_binary() hand each token kind to its own step
  // (lexer.cpp); the hot ones are inlined there.
  Token next_text();
  void skip_blanks_and_comments();
  bool number_starts_here() const;
  bool text_guid(Token& t);
  void text_string(Token& t);
  bool text_number(Token& t);
  void text_name(Token& t);
  Token next_binary();
  bool binary_need(Token& t, std::uint16_t id, std::size_t bytes);
  void binary_name_or_string(Token& t, std::uint16_t id);
  void binary_integer(Token& t, std::uint16_t id);
  void binary_guid(Token& t, std::uint16_t id);
  void binary_list_header(Token& t, std::uint16_t id);
  void binary_keyword(Token& t, std::uint16_t id);
  template <bool kDword, class T>
  std::size_t binary_values(T* out, std::size_t count);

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
