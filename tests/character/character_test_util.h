// Helpers shared by the character tests.
#pragma once

#include <cstddef>
#include <string_view>

#include "asekit/core/diagnostics.h"

namespace asekit::character::test_util {

// The 1-based line and column of `needle`'s first occurrence in `text`, counted
// from the text itself (independent of the parser's position index).
inline SourceLoc find_loc(std::string_view text, std::string_view needle) {
  const std::size_t at = text.find(needle);
  SourceLoc loc{1, 1};
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    if (text[i] == '\n') {
      loc.line++;
      loc.column = 1;
    } else {
      loc.column++;
    }
  }
  return loc;
}

}  // namespace asekit::character::test_util
