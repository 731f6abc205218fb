// mszip.h — the MSZIP layer of tzip / bzip X files, inside asekit_x (not a
// public header: parse() is the module's contract; tests/x reach this through
// their private include path).
#pragma once

#include <string>
#include <string_view>

#include "asekit/core/diagnostics.h"

namespace asekit::x {

// MSZIP body → inflated bytes. `body` starts at the DWORD total size right
// after the 16-byte header. Returns false (with a diagnostic "x.inflate") when
// a chunk is corrupt, or ("x.inflate-size") when it would inflate past the
// limit of asekit/x/parser.h; `out` then holds what inflated before it.
bool inflate_mszip(std::string_view body, std::string& out, Diagnostics& diags);

}  // namespace asekit::x
