#include "asekit/core/text.h"

#include <algorithm>

namespace asekit {

namespace {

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

}  // namespace asekit
