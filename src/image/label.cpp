// Text in images (asekit/image/image.h draw_text): Debian's stb_easy_font
// (libstb-dev) turns a string into axis-aligned quads; they are filled here.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "asekit/image/image.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace asekit::image {

namespace {

// The font knows printable ASCII only; anything else (UTF-8 bytes, controls) is '?'.
std::string font_text(std::string_view text) {
  std::string s(text.substr(0, kMaxLabelChars));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return s;
}

}  // namespace

TextSize text_size(std::string_view text, int scale) {
  std::string s = font_text(text);
  scale = std::clamp(scale, 1, kMaxTextScale);
  return {stb_easy_font_width(s.data()) * scale, stb_easy_font_height(s.data()) * scale};
}

void draw_text(Image& img, int x, int y, std::string_view text, int scale, std::uint32_t rgba) {
  if (img.empty()) return;
  std::string s = font_text(text);
  scale = std::clamp(scale, 1, kMaxTextScale);
  struct Vertex {
    float x, y, z;
    unsigned char color[4];
  };
  // ~270 bytes per character (the header's estimate); twice that, to be safe.
  std::vector<Vertex> quads((s.size() + 1) * 600 / sizeof(Vertex) + 4);
  const int n = stb_easy_font_print(0.f, 0.f, s.data(), nullptr, quads.data(), static_cast<int>(quads.size() * sizeof(Vertex)));
  const std::uint8_t c[4] = {static_cast<std::uint8_t>(rgba >> 24), static_cast<std::uint8_t>(rgba >> 16),
                             static_cast<std::uint8_t>(rgba >> 8), static_cast<std::uint8_t>(rgba)};
  for (int q = 0; q < n; ++q) {
    float x0 = quads[static_cast<std::size_t>(q) * 4].x, y0 = quads[static_cast<std::size_t>(q) * 4].y;
    float x1 = x0, y1 = y0;
    for (int k = 1; k < 4; ++k) {
      const Vertex& v = quads[static_cast<std::size_t>(q) * 4 + static_cast<std::size_t>(k)];
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    }
    const int px0 = std::max(0, x + static_cast<int>(std::lround(x0)) * scale);
    const int py0 = std::max(0, y + static_cast<int>(std::lround(y0)) * scale);
    const int px1 = std::min(img.width, x + static_cast<int>(std::lround(x1)) * scale);
    const int py1 = std::min(img.height, y + static_cast<int>(std::lround(y1)) * scale);
    for (int py = py0; py < py1; ++py)
      for (int px = px0; px < px1; ++px) std::copy(c, c + 4, img.pixel(px, py));
  }
}

void fill_rect(Image& img, int x, int y, int w, int h, std::uint32_t rgba) {
  const std::uint8_t c[4] = {static_cast<std::uint8_t>(rgba >> 24), static_cast<std::uint8_t>(rgba >> 16),
                             static_cast<std::uint8_t>(rgba >> 8), static_cast<std::uint8_t>(rgba)};
  for (int py = std::max(0, y); py < std::min(img.height, y + h); ++py)
    for (int px = std::max(0, x); px < std::min(img.width, x + w); ++px) std::copy(c, c + 4, img.pixel(px, py));
}

}  // namespace asekit::image
