// Texture images for glTF core: PNG and JPEG as they are; everything else
// asekit_image decodes (BMP, TGA, PSD, GIF, HDR, DDS ...) re-encoded as PNG.
#include "asekit/gltf/export.h"
#include "asekit/image/image.h"

#include <cstring>

namespace asekit::gltf {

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
  const image::Image img = image::decode_image(bytes, nullptr);
  if (img.empty()) return false;
  bool alpha = false;
  for (std::size_t i = 3; i < img.rgba.size() && !alpha; i += 4) alpha = img.rgba[i] != 255;
  out = image::encode_png(img, alpha);
  if (out.empty()) return false;
  mime = "image/png";
  return true;
}

}  // namespace asekit::gltf
