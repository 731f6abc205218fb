// asekit/core/text.h — turning input bytes into text a tokenizer can scan.
//
// Text formats (ASE, text .X) are scanned as 8-bit bytes. Files that start with
// a UTF-16 BOM (FF FE little-endian, FE FF big-endian) are transcoded to UTF-8
// first; line breaks stay where they were, so line numbers are unchanged, and
// column_map() lets a caller turn a byte column in the transcoded text back into
// the character column of the original file. Other bytes (Latin-1, CP949, ...)
// are kept as they are: asekit/text/encoding.h turns a file's strings into
// UTF-8 at import.
//
// Also the text helpers every module shares: ASCII case-insensitive comparison
// (format keywords, template names, URI schemes), UTF-8 validation, case
// folding for file-name matching, and percent-encoding for URIs.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace asekit {

enum class TextEncoding : std::uint8_t { kBytes, kUtf8Bom, kUtf16LE, kUtf16BE };

struct DecodedText {
  TextEncoding encoding = TextEncoding::kBytes;
  // The text to scan: a view of the input (kBytes, BOM skipped for kUtf8Bom)
  // or of `storage` (UTF-16 input).
  std::string_view text;
  std::string storage;
  // For UTF-16 input: offsets in `text` where a character that took more than
  // one UTF-8 byte starts, with the number of extra bytes, in ascending order.
  // Empty for pure-ASCII text (then byte column == character column).
  std::vector<std::pair<std::uint32_t, std::uint8_t>> wide_chars;
  bool odd_trailing_byte = false;  // UTF-16 input with an odd byte count
  bool invalid_surrogates = false; // unpaired surrogates replaced by U+FFFD
};

// Detects the encoding by BOM and returns the text to scan. `bytes` must
// outlive the result when no transcoding was needed.
DecodedText decode_text(std::string_view bytes);

// Character column (1-based) in the original file for a byte at `offset` of
// `d.text`, given the offset where its line starts.
std::uint32_t original_column(const DecodedText& d, std::size_t line_start, std::size_t offset);

// Length of the well-formed UTF-8 sequence starting at s[i] (1..4), or 0 when
// the bytes there are not one (overlong forms, surrogates and code points past
// U+10FFFF are not well-formed).
std::size_t utf8_sequence_length(std::string_view s, std::size_t i);
bool is_valid_utf8(std::string_view s);
bool is_ascii(std::string_view s);

// Where the first 'quoted' token of `message` occurs in `text` (npos: no quotes,
// or not found). For parser messages that name a token but give no position,
// e.g. nlohmann's "number overflow parsing '1E999'".
std::size_t quoted_token_offset(std::string_view message, std::string_view text);

// Appends code point `c` as UTF-8.
void append_utf8(std::string& out, char32_t c);

// ASCII case: 'A'..'Z' become 'a'..'z', every other byte (UTF-8 included) is
// kept, whatever the C locale. For keywords and names a format defines as
// case-insensitive ASCII; names in UTF-8 compare with fold_case() below.
constexpr char to_lower_ascii(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
inline std::string to_lower_ascii(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = to_lower_ascii(c);
  return out;
}
constexpr bool iequals_ascii(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (to_lower_ascii(a[i]) != to_lower_ascii(b[i])) return false;
  return true;
}
constexpr bool istarts_with_ascii(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && iequals_ascii(s.substr(0, prefix.size()), prefix);
}

// Simple (one-to-one) lower-case folding of UTF-8 text with glibc's C.UTF-8
// tables (so "É" matches "é", "Д" matches "д"); ASCII-only folding when that
// locale is missing. Bytes that are not UTF-8 are kept as they are.
std::string fold_case(std::string_view s);

// A relative URI reference for a file name (RFC 3986, as glTF asks): unreserved
// ASCII and '/' kept, every other byte (UTF-8 included) written as %XX.
std::string percent_encode_uri(std::string_view name);

}  // namespace asekit
