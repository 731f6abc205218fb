#include "asekit/core/diagnostics.h"

#include <cstdio>

#include "asekit/core/text.h"

namespace asekit {

std::string_view to_string(Severity s) {
  switch (s) {
    case Severity::kNote: return "note";
    case Severity::kWarning: return "warning";
    case Severity::kError: return "error";
  }
  return "error";
}

std::string format(const Diagnostic& d) {
  std::string out = printable(d.file);
  if (d.byte_offset >= 0) {
    out += ":@" + std::to_string(d.byte_offset);
  } else if (d.line != 0) {
    out += ":" + std::to_string(d.line) + ":" + std::to_string(d.column == 0 ? 1 : d.column);
  }
  out += ": ";
  out += to_string(d.severity);
  out += ": ";
  out += d.message;
  return out;
}

void Diagnostics::push(Diagnostic d) {
  if (d.severity == Severity::kError) ++errors_;
  if (d.severity == Severity::kWarning) ++warnings_;
  if (entries_.size() >= kMaxKept) {
    ++suppressed_;
    return;
  }
  entries_.push_back(std::move(d));
}

void Diagnostics::report(Severity s, std::string_view code, SourceLoc loc, std::string message) {
  Diagnostic d;
  d.severity = s;
  d.code = std::string(code);
  d.file = file_;
  d.line = loc.line;
  d.column = loc.column;
  d.message = std::move(message);
  push(std::move(d));
}

void Diagnostics::report_at_byte(Severity s, std::string_view code, std::int64_t offset,
                                 std::string message) {
  Diagnostic d;
  d.severity = s;
  d.code = std::string(code);
  d.file = file_;
  d.byte_offset = offset;
  d.message = std::move(message);
  push(std::move(d));
}

void Diagnostics::append(const Diagnostics& other) {
  for (const Diagnostic& d : other.entries_) push(d);
  // Counts of what `other` suppressed still count here.
  suppressed_ += other.suppressed_;
}

std::string printable(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (std::size_t i = 0; i < bytes.size();) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    const std::size_t n = c < 0x80 ? 1 : utf8_sequence_length(bytes, i);
    // C1 controls (U+0080..U+009F, C2 80..C2 9F) are escaped like C0 ones.
    const bool keep = (c >= 0x20 && c < 0x7f) ||
                      (n > 1 && !(c == 0xC2 && static_cast<unsigned char>(bytes[i + 1]) < 0xA0));
    if (keep) {
      out.append(bytes.substr(i, n));
      i += n;
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
      ++i;
    }
  }
  return out;
}

}  // namespace asekit
