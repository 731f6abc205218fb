// DDS (DirectDraw Surface) textures: DXT1/3/5 and uncompressed 24/32-bit.
// Layout: "DDS " + 124-byte DDS_HEADER (+ DX10 header, not supported), then
// mip level 0 first, rows top first.
#include <algorithm>
#include <cstring>

#include "asekit/image/image.h"

namespace asekit::image {

namespace {

constexpr std::uint32_t kDdpfFourCC = 0x4;
constexpr std::uint32_t kDdpfRgb = 0x40;
constexpr std::uint32_t kDdpfAlphaPixels = 0x1;

std::uint32_t rd32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint32_t fourcc(const char* s) {
  return rd32(reinterpret_cast<const unsigned char*>(s));
}

struct DdsHeader {
  std::uint32_t height = 0, width = 0, mip_count = 1;
  std::uint32_t pf_flags = 0, pf_fourcc = 0, pf_bits = 0;
  std::uint32_t rmask = 0, gmask = 0, bmask = 0, amask = 0;
};

bool read_header(std::string_view bytes, DdsHeader& h, std::string* error) {
  if (!is_dds(bytes) || bytes.size() < 128) {
    if (error) *error = "not a DDS file (or truncated header)";
    return false;
  }
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + 4;
  if (rd32(p) != 124) {
    if (error) *error = "DDS header size is not 124";
    return false;
  }
  h.height = rd32(p + 8);
  h.width = rd32(p + 12);
  h.mip_count = std::max<std::uint32_t>(1, rd32(p + 24));
  const unsigned char* pf = p + 72;  // DDS_PIXELFORMAT
  h.pf_flags = rd32(pf + 4);
  h.pf_fourcc = rd32(pf + 8);
  h.pf_bits = rd32(pf + 12);
  h.rmask = rd32(pf + 16);
  h.gmask = rd32(pf + 20);
  h.bmask = rd32(pf + 24);
  h.amask = rd32(pf + 28);
  if (h.width == 0 || h.height == 0 || h.width > 16384 || h.height > 16384) {
    if (error) *error = "DDS size out of range";
    return false;
  }
  return true;
}

CompressedImage::Format dxt_format(const DdsHeader& h) {
  if (!(h.pf_flags & kDdpfFourCC)) return CompressedImage::Format::kNone;
  if (h.pf_fourcc == fourcc("DXT1")) return CompressedImage::Format::kDxt1;
  if (h.pf_fourcc == fourcc("DXT3")) return CompressedImage::Format::kDxt3;
  if (h.pf_fourcc == fourcc("DXT5")) return CompressedImage::Format::kDxt5;
  return CompressedImage::Format::kNone;
}

std::size_t level_size(CompressedImage::Format f, std::uint32_t w, std::uint32_t h) {
  const std::size_t blocks = static_cast<std::size_t>((w + 3) / 4) * ((h + 3) / 4);
  return blocks * (f == CompressedImage::Format::kDxt1 ? 8u : 16u);
}

void rgb565(std::uint32_t c, std::uint8_t out[3]) {
  out[0] = static_cast<std::uint8_t>(((c >> 11) & 31) * 255 / 31);
  out[1] = static_cast<std::uint8_t>(((c >> 5) & 63) * 255 / 63);
  out[2] = static_cast<std::uint8_t>((c & 31) * 255 / 31);
}

// One 4x4 colour block (8 bytes); DXT1 has a punch-through alpha mode.
void decode_color_block(const unsigned char* b, bool dxt1, std::uint8_t px[16][4]) {
  const std::uint32_t c0 = b[0] | (b[1] << 8), c1 = b[2] | (b[3] << 8);
  std::uint8_t pal[4][4];
  rgb565(c0, pal[0]);
  rgb565(c1, pal[1]);
  pal[0][3] = pal[1][3] = pal[2][3] = 255;
  pal[3][3] = 255;
  for (int k = 0; k < 3; ++k) {
    if (!dxt1 || c0 > c1) {
      pal[2][k] = static_cast<std::uint8_t>((2 * pal[0][k] + pal[1][k]) / 3);
      pal[3][k] = static_cast<std::uint8_t>((pal[0][k] + 2 * pal[1][k]) / 3);
    } else {
      pal[2][k] = static_cast<std::uint8_t>((pal[0][k] + pal[1][k]) / 2);
      pal[3][k] = 0;
    }
  }
  if (dxt1 && c0 <= c1) pal[3][3] = 0;
  const std::uint32_t bits = rd32(b + 4);
  for (int i = 0; i < 16; ++i) std::memcpy(px[i], pal[(bits >> (2 * i)) & 3], 4);
}

Image decode_dxt(std::string_view bytes, const DdsHeader& h, CompressedImage::Format f, std::string* error) {
  const std::size_t need = level_size(f, h.width, h.height);
  if (bytes.size() < 128 + need) {
    if (error) *error = "DDS data truncated";
    return {};
  }
  Image img = make_image(static_cast<int>(h.width), static_cast<int>(h.height));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + 128;
  const std::uint32_t bw = (h.width + 3) / 4, bh = (h.height + 3) / 4;
  const std::size_t block_bytes = f == CompressedImage::Format::kDxt1 ? 8 : 16;
  for (std::uint32_t by = 0; by < bh; ++by) {
    for (std::uint32_t bx = 0; bx < bw; ++bx) {
      const unsigned char* b = data + (static_cast<std::size_t>(by) * bw + bx) * block_bytes;
      std::uint8_t px[16][4];
      if (f == CompressedImage::Format::kDxt1) {
        decode_color_block(b, true, px);
      } else {
        decode_color_block(b + 8, false, px);
        if (f == CompressedImage::Format::kDxt3) {
          for (int i = 0; i < 16; ++i) {
            const int a = (b[i / 2] >> (4 * (i & 1))) & 15;
            px[i][3] = static_cast<std::uint8_t>(a * 17);
          }
        } else {
          std::uint8_t a[8];
          a[0] = b[0];
          a[1] = b[1];
          if (a[0] > a[1]) {
            for (int k = 1; k < 7; ++k) a[k + 1] = static_cast<std::uint8_t>(((7 - k) * a[0] + k * a[1]) / 7);
          } else {
            for (int k = 1; k < 5; ++k) a[k + 1] = static_cast<std::uint8_t>(((5 - k) * a[0] + k * a[1]) / 5);
            a[6] = 0;
            a[7] = 255;
          }
          std::uint64_t bits = 0;
          for (int k = 0; k < 6; ++k) bits |= static_cast<std::uint64_t>(b[2 + k]) << (8 * k);
          for (int i = 0; i < 16; ++i) px[i][3] = a[(bits >> (3 * i)) & 7];
        }
      }
      for (int i = 0; i < 16; ++i) {
        const std::uint32_t x = bx * 4 + static_cast<std::uint32_t>(i % 4);
        const std::uint32_t y = by * 4 + static_cast<std::uint32_t>(i / 4);
        if (x < h.width && y < h.height) std::memcpy(img.pixel(static_cast<int>(x), static_cast<int>(y)), px[i], 4);
      }
    }
  }
  return img;
}

int mask_shift(std::uint32_t mask) {
  if (mask == 0) return 0;
  int s = 0;
  while (!(mask & 1u)) {
    mask >>= 1;
    ++s;
  }
  return s;
}

std::uint8_t extract(std::uint32_t v, std::uint32_t mask) {
  if (mask == 0) return 255;
  const int s = mask_shift(mask);
  const std::uint32_t m = mask >> s;
  return static_cast<std::uint8_t>(((v & mask) >> s) * 255u / m);
}

}  // namespace

bool is_dds(std::string_view bytes) { return bytes.size() >= 4 && bytes.substr(0, 4) == "DDS "; }

bool parse_dds_compressed(std::string_view bytes, CompressedImage& out, std::string* error) {
  DdsHeader h;
  if (!read_header(bytes, h, error)) return false;
  const auto f = dxt_format(h);
  if (f == CompressedImage::Format::kNone) {
    if (error) *error = "DDS is not DXT1/3/5";
    return false;
  }
  out = {};
  out.format = f;
  out.width = static_cast<int>(h.width);
  out.height = static_cast<int>(h.height);
  std::size_t offset = 128;
  std::uint32_t w = h.width, ht = h.height;
  for (std::uint32_t level = 0; level < std::min<std::uint32_t>(h.mip_count, 16); ++level) {
    const std::size_t n = level_size(f, w, ht);
    if (offset + n > bytes.size()) break;
    out.levels.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(offset),
                            bytes.begin() + static_cast<std::ptrdiff_t>(offset + n));
    offset += n;
    if (w == 1 && ht == 1) break;
    w = std::max<std::uint32_t>(1, w / 2);
    ht = std::max<std::uint32_t>(1, ht / 2);
  }
  if (out.levels.empty()) {
    if (error) *error = "DDS data truncated";
    return false;
  }
  return true;
}

Image decode_dds(std::string_view bytes, std::string* error) {
  DdsHeader h;
  if (!read_header(bytes, h, error)) return {};
  const auto f = dxt_format(h);
  if (f != CompressedImage::Format::kNone) return decode_dxt(bytes, h, f, error);
  if (!(h.pf_flags & kDdpfRgb) || (h.pf_bits != 24 && h.pf_bits != 32)) {
    if (error) *error = "unsupported DDS pixel format (only DXT1/3/5 and 24/32-bit RGB(A))";
    return {};
  }
  const std::size_t bpp = h.pf_bits / 8;
  const std::size_t need = static_cast<std::size_t>(h.width) * h.height * bpp;
  if (bytes.size() < 128 + need) {
    if (error) *error = "DDS data truncated";
    return {};
  }
  Image img = make_image(static_cast<int>(h.width), static_cast<int>(h.height));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + 128;
  const std::uint32_t amask = (h.pf_flags & kDdpfAlphaPixels) ? h.amask : 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(h.width) * h.height; ++i) {
    const unsigned char* s = data + i * bpp;
    const std::uint32_t v = bpp == 4 ? rd32(s) : (s[0] | (s[1] << 8) | (s[2] << 16));
    std::uint8_t* d = &img.rgba[i * 4];
    d[0] = extract(v, h.rmask);
    d[1] = extract(v, h.gmask);
    d[2] = extract(v, h.bmask);
    d[3] = extract(v, amask);
  }
  return img;
}

}  // namespace asekit::image
