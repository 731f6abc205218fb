// asekit/ase/parser.h — ASE bytes → ase::Document.
//
// parse() scans the whole input once (no copies of the text; numbers through
// std::from_chars), detects UTF-16 by BOM (asekit/core/text.h) and returns the
// document plus diagnostics. It never throws on bad input, never recurses on the
// file's nesting (10,000 nested braces are fine), never allocates more than the
// bytes present can justify (a count of 2,000,000,000 in a 1 KB file reserves
// nothing big), and keeps everything it can:
//   - unknown keywords / blocks: warning "ase.unknown-keyword", skipped, recorded
//     in Document::unknown;
//   - a list whose entry count differs from its declared count (MESH_NUMFACES
//     vs MESH_FACE_LIST): error "ase.count-mismatch" at the list's closing brace;
//   - malformed numbers / short lines: error "ase.syntax", that entry dropped;
//   - NaN or infinite coordinates: warning "ase.non-finite", kept as read;
//   - unbalanced braces / truncated file: error "ase.unbalanced", what was read
//     so far is kept.
// Index validation across lists (face → vertex, tface → tvert) is import's job.
// Thread safety: parse() is reentrant.
#pragma once

#include <string_view>

#include "asekit/ase/document.h"
#include "asekit/core/diagnostics.h"

namespace asekit::ase {

struct ParseOptions {
  // Stop storing entries after this many per list (guards memory on hostile
  // input beyond what the byte check already does). 0 = no limit.
  std::size_t max_list_entries = 0;
};

// Parses `bytes` (the whole file). Diagnostics are appended to `diags`, whose
// file() is used in messages. Callers that want resident memory to stay low may
// pass `on_progress`, called with the byte offset parsed so far (monotonic).
Document parse(std::string_view bytes, Diagnostics& diags, const ParseOptions& options = {},
               void (*on_progress)(void* user, std::size_t offset) = nullptr,
               void* user = nullptr);

// True when the bytes look like an ASE file (after an optional BOM, the first
// keyword is *3DSMAX_ASCIIEXPORT, or the text starts with '*' and contains
// *GEOMOBJECT / *SCENE / *MATERIAL_LIST near the start).
bool looks_like_ase(std::string_view bytes);

}  // namespace asekit::ase
