// fuzz_gltf — libFuzzer target for the glTF document reader alone
// (asekit/gltf/reader.h): bytes (.gltf JSON or .glb) → container, JSON,
// buffers (BIN chunk, data: URIs, files of the input's sections,
// fuzz_gltf_files.h) → every bufferView, every accessor decoded as float and
// as unsigned integers, every image source → free. Any crash, sanitizer
// report, leak or timeout is a bug; each one found becomes a named case in
// tests/gltf/test_gltf_reader.cpp. fuzz_gltf_import fuzzes the whole import.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/gltf/reader.h"
#include "fuzz_gltf_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace gltf = asekit::gltf;
  const std::string_view bytes = asekit_fuzz::write_sections(std::string_view(reinterpret_cast<const char*>(data), size));
  asekit::Diagnostics diags("fuzz.gltf");
  gltf::Reader reader(diags);
  if (!reader.read_json(bytes)) return 0;
  reader.read_buffers({asekit_fuzz::model_dir().string()});
  const std::size_t views = reader.array("bufferViews").size();
  for (std::uint64_t v = 0; v < views; ++v) {
    std::string_view out;
    std::uint64_t stride = 0;
    (void)reader.view_bytes(v, "/bufferViews", out, stride);
  }
  const std::size_t accessors = reader.array("accessors").size();
  std::vector<float> f;
  std::vector<std::uint32_t> u;
  for (std::uint64_t a = 0; a < accessors; ++a) {
    const gltf::Json index(a);
    int comps = 0;
    std::size_t count = 0;
    (void)reader.read_accessor(&index, "/fuzz", f, comps, count);
    (void)reader.read_accessor(&index, "/fuzz", u, comps, count, true);
  }
  const std::size_t images = reader.array("images").size();
  for (std::uint64_t i = 0; i < images; ++i) (void)reader.image_source(i);
  return 0;
}
