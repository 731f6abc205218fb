// fuzz_ase — libFuzzer target: ASE bytes → parse → import → free.
// Any crash, sanitizer report, leak or timeout is a bug; each one found becomes a
// named regression fixture under tests/fixtures/ase/ with a test in tests/ase/.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "asekit/ase/parser.h"
#include "asekit/core/diagnostics.h"
#include "asekit/import/import_ase.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  asekit::Diagnostics diags("fuzz.ase");
  (void)asekit::ase::looks_like_ase(bytes);
  const asekit::ase::Document doc = asekit::ase::parse(bytes, diags);
  asekit::ImportOptions options;
  options.resolve_textures = false;  // no file-system access while fuzzing
  const asekit::Scene scene = asekit::import_ase(doc, options, diags);
  (void)scene;
  return 0;
}
