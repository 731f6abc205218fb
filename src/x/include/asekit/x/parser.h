// asekit/x/parser.h — DirectX .X bytes → x::Document.
//
// parse() reads the 16-byte header ("xof 0303txt 0032"), inflates `tzip` /
// `bzip` bodies (MSZIP: chunks of raw deflate, each inflated with the previous
// chunk's output as preset dictionary; zlib), and tokenises text or binary
// (32- or 64-bit float lists) into one token stream that a single,
// non-recursive object reader consumes. It never throws on bad input, never
// recurses on the file's nesting, never reserves more than the bytes left can
// hold (a count of 2,000,000,000 in a 1 KB file reserves nothing big), and
// keeps everything it can:
//   - bad or unsupported header: error "x.header" (nothing else read);
//   - template declarations: recorded in Document::templates;
//   - data objects of templates it does not interpret: skipped to their
//     closing brace (the next sibling is read normally) and recorded in
//     Document::unknown; warning "x.unknown-template" when the template is
//     neither standard nor declared in the file;
//   - known templates in the wrong place (TextureFilename outside a Material):
//     warning "x.misplaced", skipped;
//   - fewer values than a count says: error "x.count-mismatch" (what was read is
//     kept); a value of the wrong kind: error "x.syntax";
//   - extra values after a known object's members: warning "x.extra-data";
//   - unbalanced braces / truncated file: error "x.unbalanced";
//   - corrupt compressed data: error "x.inflate"; what inflated is parsed;
//     fewer inflated bytes than the header declares: error "x.inflate-size";
//     a chunk that would take the output past the declared size (or past
//     64 MiB + 32 x the compressed bytes; real files inflate 3.6x to 13x):
//     error "x.inflate-size", inflating stops there (no decompression bomb).
// Separators are lenient: `,` and `;` are interchangeable and may repeat or be
// missing between values, as real exporters write them. Template names compare
// case-insensitively. Cross-object checks (indices, references) are import's job.
// Positions: text line:column (asekit/core/diagnostics.h report) or byte
// offsets for binary (report_at_byte; offsets in the inflated stream for bzip).
// Thread safety: parse() is reentrant.
#pragma once

#include <string_view>

#include "asekit/core/diagnostics.h"
#include "asekit/x/document.h"

namespace asekit::x {

Document parse(std::string_view bytes, Diagnostics& diags);

// True when the bytes start with an X header "xof " + a 4-digit version and a
// known format ("txt ", "bin ", "tzip", "bzip"). Cheap: looks at 16 bytes.
bool looks_like_x(std::string_view bytes);

}  // namespace asekit::x
