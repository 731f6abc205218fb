// asekit/image/image.h — 8-bit images: decoding textures, writing PNGs, and
// the golden-image metric.
//
// An Image is RGBA8, rows top first, no padding (pitch = 4 · width). Decoders
// never abort on bad bytes: they return an empty Image and a reason.
// Thread safety: pure functions, reentrant.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace asekit::image {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width · height · 4 bytes
  bool empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* pixel(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
  }
};

Image make_image(int width, int height, std::uint32_t rgba = 0x000000ff);  // rgba as 0xRRGGBBAA

// Reverses the row order in place: glReadPixels returns rows bottom-up,
// Image is top row first.
void flip_rows(Image& img);

// Block-compressed texture data kept compressed for upload
// (GL_EXT_texture_compression_s3tc), top row of blocks first.
struct CompressedImage {
  enum class Format : std::uint8_t { kNone, kDxt1, kDxt3, kDxt5 };
  Format format = Format::kNone;
  int width = 0, height = 0;
  std::vector<std::vector<std::uint8_t>> levels;  // mip level 0 first
};

// Decodes BMP, TGA, PNG, JPG (stb_image) or DDS (DXT1/3/5, uncompressed 24/32
// bit) by content. DXT data is decoded to RGBA on the CPU here.
Image decode_image(std::string_view bytes, std::string* error);
// Reads and decodes a file.
Image load_image_file(const std::string& path, std::string* error);

// DDS only: true when `bytes` is a DDS file. parse_dds_compressed keeps DXT
// blocks as they are (for GPUs with S3TC); false for other DDS formats.
bool is_dds(std::string_view bytes);
bool parse_dds_compressed(std::string_view bytes, CompressedImage& out, std::string* error);
Image decode_dds(std::string_view bytes, std::string* error);

// PNG encoding of an image (RGBA, or RGB when `keep_alpha` is false).
std::string encode_png(const Image& img, bool keep_alpha = false);
// Encodes and writes atomically (never a half-written file). False with reason.
bool write_png_file(const std::string& path, const Image& img, std::string* error);

// Image difference (the golden-image metric, docs/rendering.md): a pixel
// differs when any of its R, G, B channels differs by more than
// `channel_tolerance` (0..255); the result is the fraction of differing pixels
// (1 when the sizes differ). The golden tests' tolerance and threshold are
// theirs (tests/render/golden.h), not part of this contract.
struct ImageDiff {
  double fraction = 1.0;        // differing pixels / all pixels
  std::size_t differing = 0;
  int max_channel_diff = 255;
  Image visual;                 // diff image: grey copy of `expected`, differing pixels red
};
ImageDiff compare_images(const Image& actual, const Image& expected, int channel_tolerance);

// Tiles images into a grid `columns` wide (cells the size of the first image),
// with `gap` pixels of `background` (0xRRGGBBAA) between cells.
Image make_contact_sheet(const std::vector<Image>& frames, int columns, int gap, std::uint32_t background);

// Text drawn into an image with the small built-in font of Debian's
// stb_easy_font: printable ASCII (any other byte is drawn as '?'), at most
// kMaxLabelChars characters, `scale` (1..kMaxTextScale) pixels per font unit;
// at scale 1 a line is 12 px tall and a character about 6 px wide. (x, y) is
// the top-left corner in pixels; what falls outside the image is clipped.
inline constexpr std::size_t kMaxLabelChars = 256;
inline constexpr int kMaxTextScale = 16;
struct TextSize {
  int width = 0, height = 0;  // pixels
};
TextSize text_size(std::string_view text, int scale);
void draw_text(Image& img, int x, int y, std::string_view text, int scale, std::uint32_t rgba);
// Fills a rectangle (clipped to the image) with `rgba` (0xRRGGBBAA).
void fill_rect(Image& img, int x, int y, int w, int h, std::uint32_t rgba);

}  // namespace asekit::image
