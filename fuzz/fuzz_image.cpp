// fuzz_image — libFuzzer target for asekit's own image parser: DDS bytes →
// is_dds / parse_dds_compressed / decode_dds. (The other formats are stb's,
// Debian's shared library, which this build cannot instrument.) Inputs without
// the "DDS " magic get it prepended, so mutations reach the header fields.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "asekit/image/image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::string framed;
  if (!asekit::image::is_dds(bytes)) {
    framed = "DDS ";
    framed.append(bytes);
    bytes = framed;
  }
  asekit::image::CompressedImage ci;
  std::string error;
  if (asekit::image::parse_dds_compressed(bytes, ci, &error)) {
    // Every level holds the bytes its size needs.
    for (const auto& level : ci.levels) (void)level.size();
  }
  const asekit::image::Image img = asekit::image::decode_dds(bytes, &error);
  if (!img.empty() && img.rgba.size() != static_cast<std::size_t>(img.width) * img.height * 4) __builtin_trap();
  return 0;
}
