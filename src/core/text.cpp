#include "asekit/core/text.h"

#include <algorithm>
#include <cwctype>
#include <locale.h>

namespace asekit {

void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (c >> 6)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (c >> 12)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (c >> 18)));
    out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

namespace {

void decode_utf16(std::string_view bytes, bool little_endian, DecodedText& d) {
  const std::size_t units = bytes.size() / 2;
  d.odd_trailing_byte = (bytes.size() % 2) != 0;
  d.storage.reserve(units);
  auto unit = [&](std::size_t i) -> char16_t {
    const auto b0 = static_cast<unsigned char>(bytes[2 * i]);
    const auto b1 = static_cast<unsigned char>(bytes[2 * i + 1]);
    return static_cast<char16_t>(little_endian ? (b0 | (b1 << 8)) : ((b0 << 8) | b1));
  };
  for (std::size_t i = 0; i < units; ++i) {
    char32_t c = unit(i);
    if (c >= 0xD800 && c < 0xDC00 && i + 1 < units) {
      const char32_t lo = unit(i + 1);
      if (lo >= 0xDC00 && lo < 0xE000) {
        c = 0x10000 + ((c - 0xD800) << 10) + (lo - 0xDC00);
        ++i;
      } else {
        c = 0xFFFD;
        d.invalid_surrogates = true;
      }
    } else if (c >= 0xD800 && c < 0xE000) {
      c = 0xFFFD;
      d.invalid_surrogates = true;
    }
    const std::size_t at = d.storage.size();
    append_utf8(d.storage, c);
    const std::size_t extra = d.storage.size() - at - 1;
    if (extra != 0) {
      d.wide_chars.emplace_back(static_cast<std::uint32_t>(at), static_cast<std::uint8_t>(extra));
    }
  }
  d.text = d.storage;
}

}  // namespace

DecodedText decode_text(std::string_view bytes) {
  DecodedText d;
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  if (bytes.size() >= 2 && b(0) == 0xFF && b(1) == 0xFE) {
    d.encoding = TextEncoding::kUtf16LE;
    decode_utf16(bytes.substr(2), true, d);
  } else if (bytes.size() >= 2 && b(0) == 0xFE && b(1) == 0xFF) {
    d.encoding = TextEncoding::kUtf16BE;
    decode_utf16(bytes.substr(2), false, d);
  } else if (bytes.size() >= 3 && b(0) == 0xEF && b(1) == 0xBB && b(2) == 0xBF) {
    d.encoding = TextEncoding::kUtf8Bom;
    d.text = bytes.substr(3);
  } else {
    d.text = bytes;
  }
  return d;
}

std::uint32_t original_column(const DecodedText& d, std::size_t line_start, std::size_t offset) {
  std::size_t col = offset - line_start;
  if (!d.wide_chars.empty()) {
    auto lo = std::lower_bound(d.wide_chars.begin(), d.wide_chars.end(), line_start,
                               [](const auto& w, std::size_t v) { return w.first < v; });
    for (auto it = lo; it != d.wide_chars.end() && it->first < offset; ++it) col -= it->second;
  }
  return static_cast<std::uint32_t>(col + 1);
}

std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // no overlong forms
    if (c == 0xED) hi = 0x9F;  // no surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;  // nothing past U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  }
  return n;
}

bool is_valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

bool is_ascii(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

namespace {

char32_t code_point(std::string_view s, std::size_t i, std::size_t n) {
  const auto b = [&](std::size_t k) { return static_cast<char32_t>(static_cast<unsigned char>(s[i + k])); };
  if (n == 1) return b(0);
  if (n == 2) return ((b(0) & 0x1F) << 6) | (b(1) & 0x3F);
  if (n == 3) return ((b(0) & 0x0F) << 12) | ((b(1) & 0x3F) << 6) | (b(2) & 0x3F);
  return ((b(0) & 0x07) << 18) | ((b(1) & 0x3F) << 12) | ((b(2) & 0x3F) << 6) | (b(3) & 0x3F);
}

// glibc's C.UTF-8 character tables, opened once and never freed (a locale_t
// is only read after creation, so sharing it between threads is safe).
locale_t utf8_locale() {
  static const locale_t loc = newlocale(LC_CTYPE_MASK, "C.UTF-8", static_cast<locale_t>(nullptr));
  return loc;
}

}  // namespace

std::string fold_case(std::string_view s) {
  const locale_t loc = utf8_locale();
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) {
      out.push_back(s[i++]);
      continue;
    }
    char32_t c = code_point(s, i, n);
    if (c < 0x80) {
      if (c >= 'A' && c <= 'Z') c += 'a' - 'A';
    } else if (loc != static_cast<locale_t>(nullptr)) {
      c = static_cast<char32_t>(towlower_l(static_cast<wint_t>(c), loc));
    }
    append_utf8(out, c);
    i += n;
  }
  return out;
}

std::string percent_encode_uri(std::string_view name) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                      c == '.' || c == '_' || c == '~' || c == '/';
    if (keep) {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back('%');
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
  }
  return out;
}

std::size_t quoted_token_offset(std::string_view message, std::string_view text) {
  const std::size_t q = message.find('\'');
  const std::size_t q2 = q == std::string_view::npos ? q : message.find('\'', q + 1);
  if (q2 == std::string_view::npos || q2 == q + 1) return std::string_view::npos;
  return text.find(message.substr(q + 1, q2 - q - 1));
}

}  // namespace asekit
