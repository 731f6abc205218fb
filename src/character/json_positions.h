// Where each value of a JSON text starts, by JSON pointer (internal to asekit_character).
//
// nlohmann-json parses without reporting positions, so after it has accepted
// the text this scanner walks the same bytes once, without recursion, and
// records the line and column (1-based; columns count UTF-8 characters) of
// every value. It never reads past the text, also on input nlohmann would
// refuse.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/character/character.h"

namespace asekit::character::detail {

// Byte offset → line / column.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  SourceLoc at(std::size_t offset) const;

 private:
  std::string_view text_;
  std::vector<std::size_t> starts_;
};

// "~" → "~0", "/" → "~1" (RFC 6901).
std::string pointer_token(std::string_view key);

// Records every value's position into `out`. Returns false, stopping there,
// as soon as the nesting gets deeper than `max_depth`.
bool index_positions(std::string_view text, const LineIndex& lines, std::size_t max_depth, Positions& out);

}  // namespace asekit::character::detail
