// asekit/core/diagnostics.h — what every loader reports about its input.
//
// A Diagnostic is one message about a position in an input file. Loaders never
// throw or abort on bad bytes; they append diagnostics and keep what can be kept.
// Lines and columns are 1-based and point into the ORIGINAL file (also for
// UTF-16 input, where the column counts characters, not bytes). Binary inputs
// (.X binary) set byte_offset instead and leave line = 0.
//
// Printed form (docs/cli.md):  PATH:LINE:COLUMN: error: message
//                              PATH:@BYTE_OFFSET: warning: message
// Thread safety: a Diagnostics object is not synchronised; use one per load.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace asekit {

enum class Severity : std::uint8_t { kNote, kWarning, kError };

std::string_view to_string(Severity s);

// A position in a source file: 1-based line and column; 0 means "unknown".
struct SourceLoc {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

struct Diagnostic {
  Severity severity = Severity::kError;
  std::string code;     // stable, machine-readable id, e.g. "ase.face-index"
  std::string file;     // path as given by the caller
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::int64_t byte_offset = -1;  // binary inputs only; -1 when not used
  std::string message;  // human text; non-ASCII bytes already escaped
};

// "file:line:column: error: message" (or "file:@offset: ..." for binary input).
std::string format(const Diagnostic& d);

// An append-only list of diagnostics with a cap, so that a hostile file cannot
// make the list itself the memory problem: after kMaxKept entries further ones
// are counted, not stored, and summary() reports how many were suppressed.
class Diagnostics {
 public:
  static constexpr std::size_t kMaxKept = 1000;

  explicit Diagnostics(std::string file = {}) : file_(std::move(file)) {}

  void report(Severity s, std::string_view code, SourceLoc loc, std::string message);
  void error(std::string_view code, SourceLoc loc, std::string message) {
    report(Severity::kError, code, loc, std::move(message));
  }
  void warning(std::string_view code, SourceLoc loc, std::string message) {
    report(Severity::kWarning, code, loc, std::move(message));
  }
  void report_at_byte(Severity s, std::string_view code, std::int64_t offset, std::string message);

  const std::vector<Diagnostic>& entries() const { return entries_; }
  std::size_t error_count() const { return errors_; }
  std::size_t warning_count() const { return warnings_; }
  std::size_t suppressed() const { return suppressed_; }
  bool has_errors() const { return errors_ != 0; }
  const std::string& file() const { return file_; }
  void set_file(std::string file) { file_ = std::move(file); }

  // Appends another list (e.g. import diagnostics after parse diagnostics).
  void append(const Diagnostics& other);

 private:
  void push(Diagnostic d);

  std::string file_;
  std::vector<Diagnostic> entries_;
  std::size_t errors_ = 0;
  std::size_t warnings_ = 0;
  std::size_t suppressed_ = 0;
};

// Bytes as they may be printed on a terminal or in JSON: printable ASCII and
// well-formed UTF-8 sequences (other than C1 controls) kept, every other byte
// written as \xNN. Scene strings are UTF-8 already (docs/encodings.md); raw
// document bytes and file-system paths may not be: use this when presenting them.
std::string printable(std::string_view bytes);

}  // namespace asekit
