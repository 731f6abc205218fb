// Texture images for glTF core: PNG and JPEG as they are, other formats stb can
// decode re-encoded as PNG. Uses Debian's libstb (the shared library), so no
// stb implementation is compiled into this module.
#include <stb_image.h>
#include <stb_image_write.h>

#include <cstring>
#include <limits>

#include "asekit/gltf/export.h"

namespace asekit::gltf {

namespace {
void append(void* ctx, void* data, int size) {
  static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}
}  // namespace

bool to_gltf_image(std::string_view bytes, std::string& out, std::string& mime) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() >= 8 && std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0) {
    out.assign(bytes);
    mime = "image/png";
    return true;
  }
  if (bytes.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) {
    out.assign(bytes);
    mime = "image/jpeg";
    return true;
  }
  if (bytes.size() >= 4 && std::memcmp(b, "DDS ", 4) == 0) return false;
  if (bytes.empty() || bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) return false;
  int w = 0, h = 0, comp = 0;
  unsigned char* pixels = stbi_load_from_memory(b, static_cast<int>(bytes.size()), &w, &h, &comp, 0);
  if (!pixels) return false;
  out.clear();
  const int ok = stbi_write_png_to_func(append, &out, w, h, comp, pixels, w * comp);
  stbi_image_free(pixels);
  if (!ok) return false;
  mime = "image/png";
  return true;
}

}  // namespace asekit::gltf
