// The position index of a JSON text (json_positions.h).
#include "json_positions.h"

#include <algorithm>
#include <cstdint>

namespace asekit::character::detail {

LineIndex::LineIndex(std::string_view text) : text_(text) {
  starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') starts_.push_back(i + 1);
  }
}

SourceLoc LineIndex::at(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
  const std::size_t line = static_cast<std::size_t>(it - starts_.begin());  // >= 1
  const std::size_t start = starts_[line - 1];
  std::uint32_t column = 1;
  for (std::size_t i = start; i < offset; ++i) {
    // UTF-8 continuation bytes do not start a character.
    if ((static_cast<unsigned char>(text_[i]) & 0xC0u) != 0x80u) ++column;
  }
  return {static_cast<std::uint32_t>(line), column};
}

std::string pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out.push_back(c);
  }
  return out;
}

namespace {

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Four hex digits at text[i..i+4), or -1.
std::int32_t hex4(std::string_view text, std::size_t i) {
  if (i + 4 > text.size()) return -1;
  std::int32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const int h = hex_value(text[i + k]);
    if (h < 0) return -1;
    v = v * 16 + h;
  }
  return v;
}

// Reads the string starting at text[i] == '"'; returns the offset after its
// closing quote and the decoded bytes (as nlohmann decodes them).
std::size_t read_string(std::string_view text, std::size_t i, std::string* decoded) {
  ++i;
  while (i < text.size() && text[i] != '"') {
    if (text[i] != '\\') {
      if (decoded) decoded->push_back(text[i]);
      ++i;
      continue;
    }
    if (i + 1 >= text.size()) return text.size();
    const char e = text[i + 1];
    i += 2;
    if (e != 'u') {
      if (!decoded) continue;
      switch (e) {
        case 'b': decoded->push_back('\b'); break;
        case 'f': decoded->push_back('\f'); break;
        case 'n': decoded->push_back('\n'); break;
        case 'r': decoded->push_back('\r'); break;
        case 't': decoded->push_back('\t'); break;
        default: decoded->push_back(e); break;
      }
      continue;
    }
    std::int32_t cp = hex4(text, i);
    if (cp < 0) continue;
    i += 4;
    if (cp >= 0xD800 && cp < 0xDC00 && i + 1 < text.size() && text[i] == '\\' && text[i + 1] == 'u') {
      const std::int32_t lo = hex4(text, i + 2);
      if (lo >= 0xDC00 && lo < 0xE000) {
        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
        i += 6;
      }
    }
    if (decoded) append_utf8(*decoded, static_cast<std::uint32_t>(cp));
  }
  return std::min(i + 1, text.size());
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

struct Frame {
  bool object = false;
  std::size_t index = 0;
  std::string pointer;
};

}  // namespace

bool index_positions(std::string_view text, const LineIndex& lines, std::size_t max_depth, Positions& out) {
  std::vector<Frame> stack;
  std::string next_pointer;  // the pointer of the value that comes next
  bool expect_key = false;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (is_space(c)) {
      ++i;
      continue;
    }
    if (expect_key) {
      expect_key = false;
      if (c == '}') {
        stack.pop_back();
        ++i;
        continue;
      }
      if (c != '"') return true;
      std::string key;
      i = read_string(text, i, &key);
      next_pointer = stack.back().pointer + "/" + pointer_token(key);
      while (i < text.size() && (is_space(text[i]) || text[i] == ':')) ++i;
      continue;
    }
    if (c == ',') {
      ++i;
      if (stack.empty()) return true;
      Frame& f = stack.back();
      ++f.index;
      if (f.object) expect_key = true;
      else next_pointer = f.pointer + "/" + std::to_string(f.index);
      continue;
    }
    if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
      ++i;
      continue;
    }
    // A value starts here.
    out.set(next_pointer, lines.at(i));
    if (c == '{' || c == '[') {
      stack.push_back({c == '{', 0, next_pointer});
      if (stack.size() > max_depth) return false;
      if (c == '{') expect_key = true;
      else next_pointer = stack.back().pointer + "/0";
      ++i;
    } else if (c == '"') {
      i = read_string(text, i, nullptr);
    } else {
      while (i < text.size() && !is_space(text[i]) && text[i] != ',' && text[i] != '}' && text[i] != ']') ++i;
    }
  }
  return true;
}

}  // namespace asekit::character::detail
