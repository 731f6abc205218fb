#include "asekit/image/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "asekit/core/file.h"

namespace asekit::image {

void flip_rows(Image& img) {
  const std::size_t pitch = static_cast<std::size_t>(img.width) * 4;
  std::vector<std::uint8_t> tmp(pitch);
  for (int y = 0; y < img.height / 2; ++y) {
    std::uint8_t* a = img.pixel(0, y);
    std::uint8_t* b = img.pixel(0, img.height - 1 - y);
    std::memcpy(tmp.data(), a, pitch);
    std::memcpy(a, b, pitch);
    std::memcpy(b, tmp.data(), pitch);
  }
}

Image make_image(int width, int height, std::uint32_t rgba) {
  Image img;
  img.width = std::max(0, width);
  img.height = std::max(0, height);
  img.rgba.resize(static_cast<std::size_t>(img.width) * img.height * 4);
  const std::uint8_t c[4] = {static_cast<std::uint8_t>(rgba >> 24), static_cast<std::uint8_t>(rgba >> 16),
                             static_cast<std::uint8_t>(rgba >> 8), static_cast<std::uint8_t>(rgba)};
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) std::memcpy(&img.rgba[i], c, 4);
  return img;
}

Image decode_image(std::string_view bytes, std::string* error) {
  if (is_dds(bytes)) return decode_dds(bytes, error);
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) {
    if (error) *error = "image file too large";
    return {};
  }
  int w = 0, h = 0, n = 0;
  stbi_uc* data = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                                        static_cast<int>(bytes.size()), &w, &h, &n, 4);
  if (!data) {
    if (error) *error = std::string("cannot decode image: ") + stbi_failure_reason();
    return {};
  }
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(data, data + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(data);
  return img;
}

Image load_image_file(const std::string& path, std::string* error) {
  FileBytes f;
  if (!f.open(path, error)) return {};
  return decode_image(f.view(), error);
}

std::string encode_png(const Image& img, bool keep_alpha) {
  std::string out;
  if (img.empty()) return out;
  const int comp = keep_alpha ? 4 : 3;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* src = img.rgba.data();
  if (!keep_alpha) {
    rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
    for (std::size_t i = 0, n = static_cast<std::size_t>(img.width) * img.height; i < n; ++i) {
      std::memcpy(&rgb[i * 3], &img.rgba[i * 4], 3);
    }
    src = rgb.data();
  }
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
      },
      &out, img.width, img.height, comp, src, img.width * comp);
  return out;
}

bool write_png_file(const std::string& path, const Image& img, std::string* error) {
  const std::string png = encode_png(img);
  if (png.empty()) {
    if (error) *error = "cannot encode an empty image";
    return false;
  }
  return write_file_atomic(path, png, error);
}

ImageDiff compare_images(const Image& actual, const Image& expected, int channel_tolerance) {
  ImageDiff d;
  if (actual.width != expected.width || actual.height != expected.height || actual.empty()) return d;
  d.visual = make_image(expected.width, expected.height);
  d.max_channel_diff = 0;
  const std::size_t n = static_cast<std::size_t>(actual.width) * actual.height;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* a = &actual.rgba[i * 4];
    const std::uint8_t* e = &expected.rgba[i * 4];
    int m = 0;
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(int(a[k]) - int(e[k])));
    d.max_channel_diff = std::max(d.max_channel_diff, m);
    std::uint8_t* v = &d.visual.rgba[i * 4];
    if (m > channel_tolerance) {
      ++d.differing;
      v[0] = 255;
      v[1] = v[2] = 0;
    } else {
      const auto g = static_cast<std::uint8_t>((e[0] * 3 + e[1] * 6 + e[2]) / 40);  // dim grey
      v[0] = v[1] = v[2] = g;
    }
  }
  d.fraction = static_cast<double>(d.differing) / static_cast<double>(n);
  return d;
}

Image make_contact_sheet(const std::vector<Image>& frames, int columns, int gap, std::uint32_t background) {
  if (frames.empty() || frames[0].empty()) return {};
  columns = std::max(1, std::min(columns, static_cast<int>(frames.size())));
  const int rows = (static_cast<int>(frames.size()) + columns - 1) / columns;
  const int cw = frames[0].width, ch = frames[0].height;
  Image sheet = make_image(columns * cw + (columns + 1) * gap, rows * ch + (rows + 1) * gap, background);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Image& f = frames[i];
    const int ox = gap + static_cast<int>(i % static_cast<std::size_t>(columns)) * (cw + gap);
    const int oy = gap + static_cast<int>(i / static_cast<std::size_t>(columns)) * (ch + gap);
    for (int y = 0; y < std::min(ch, f.height); ++y) {
      std::memcpy(sheet.pixel(ox, oy + y), f.pixel(0, y), static_cast<std::size_t>(std::min(cw, f.width)) * 4);
    }
  }
  return sheet;
}

}  // namespace asekit::image
