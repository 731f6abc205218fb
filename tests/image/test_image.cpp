// Image helpers: the golden metric, PNG round trip, DDS decoding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "asekit/image/image.h"
#include "test_paths.h"

using namespace asekit::image;

TEST(Image, MetricCountsPixelsOverTolerance) {
  constexpr int kGoldenChannelTolerance = 8;  // the golden tests' (tests/render/golden.h)
  Image a = make_image(10, 10, 0x808080ff);
  Image b = a;
  EXPECT_EQ(compare_images(a, b, kGoldenChannelTolerance).differing, 0u);
  b.pixel(3, 4)[1] = static_cast<std::uint8_t>(128 + kGoldenChannelTolerance);  // at the tolerance: same
  EXPECT_EQ(compare_images(a, b, kGoldenChannelTolerance).differing, 0u);
  b.pixel(5, 5)[2] = static_cast<std::uint8_t>(128 + kGoldenChannelTolerance + 1);
  const ImageDiff d = compare_images(a, b, kGoldenChannelTolerance);
  EXPECT_EQ(d.differing, 1u);
  EXPECT_DOUBLE_EQ(d.fraction, 0.01);
  EXPECT_EQ(d.visual.pixel(5, 5)[0], 255);
  EXPECT_EQ(compare_images(a, make_image(10, 9), kGoldenChannelTolerance).fraction, 1.0);
}

TEST(Image, PngRoundTrip) {
  Image a = make_image(7, 5, 0x102030ff);
  a.pixel(6, 4)[0] = 200;
  const std::string png = encode_png(a);
  std::string err;
  const Image b = decode_image(png, &err);
  ASSERT_FALSE(b.empty()) << err;
  EXPECT_EQ(compare_images(a, b, 0).differing, 0u);
}

TEST(Image, BadBytesAreReportedNotFatal) {
  std::string err;
  EXPECT_TRUE(decode_image("not an image", &err).empty());
  EXPECT_FALSE(err.empty());
  EXPECT_TRUE(decode_image("DDS \x7c", &err).empty());
}

TEST(Image, DecodesTinySkinDds) {
  std::string err;
  const Image img = load_image_file(asekit::test::corpus("directx-sdk/Media/Tiny/Tiny_skin.dds"), &err);
  ASSERT_FALSE(img.empty()) << err;
  EXPECT_GT(img.width, 16);
  EXPECT_GT(img.height, 16);
  // Not one flat colour: the decoder produced a picture.
  std::size_t distinct = 0;
  for (int y = 0; y < img.height; y += 7) {
    if (std::memcmp(img.pixel(0, y), img.pixel(img.width / 2, y), 3) != 0) ++distinct;
  }
  EXPECT_GT(distinct, 0u);
}

TEST(Image, DdsUncompressedAndDxt1) {
  // 4x4 DXT1 with colour 0 = pure red, all indices 0.
  std::string dds(128 + 8, '\0');
  auto put32 = [&](std::size_t off, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) dds[off + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
  };
  dds.replace(0, 4, "DDS ");
  put32(4, 124);
  put32(12, 4);   // height
  put32(16, 4);   // width
  put32(4 + 72 + 4, 0x4);          // DDPF_FOURCC
  dds.replace(4 + 72 + 8, 4, "DXT1");
  dds[128] = static_cast<char>(0x00);
  dds[129] = static_cast<char>(0xf8);  // c0 = 0xf800 (red)
  std::string err;
  const Image img = decode_image(dds, &err);
  ASSERT_FALSE(img.empty()) << err;
  EXPECT_EQ(img.pixel(2, 2)[0], 255);
  EXPECT_EQ(img.pixel(2, 2)[1], 0);
  CompressedImage ci;
  EXPECT_TRUE(parse_dds_compressed(dds, ci, &err));
  EXPECT_EQ(ci.format, CompressedImage::Format::kDxt1);
  dds.resize(130);  // truncated data
  EXPECT_TRUE(decode_image(dds, &err).empty());
}

TEST(Image, ContactSheetLayout) {
  std::vector<Image> frames(5, make_image(4, 3, 0xff0000ff));
  const Image s = make_contact_sheet(frames, 3, 1, 0x000000ff);
  EXPECT_EQ(s.width, 3 * 4 + 4);
  EXPECT_EQ(s.height, 2 * 3 + 3);
  EXPECT_EQ(s.pixel(1, 1)[0], 255);
  EXPECT_EQ(s.pixel(0, 0)[0], 0);
}

TEST(Image, FlipRowsReversesRowOrder) {
  for (int h : {1, 2, 3}) {
    Image img = make_image(2, h);
    for (int y = 0; y < h; ++y) img.pixel(1, y)[0] = static_cast<std::uint8_t>(10 + y);
    flip_rows(img);
    for (int y = 0; y < h; ++y) EXPECT_EQ(img.pixel(1, y)[0], 10 + (h - 1 - y)) << "height " << h << " row " << y;
  }
}

// Text drawn into images (contact sheet labels): inside its measured box, scaled,
// different for different text, '?' for what the font lacks, clipped at the edges.
namespace {
struct Ink {
  int count = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Ink ink(const Image& img) {
  Ink k;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.pixel(x, y)[0] != 0) {
        ++k.count;
        k.x0 = std::min(k.x0, x), k.y0 = std::min(k.y0, y), k.x1 = std::max(k.x1, x), k.y1 = std::max(k.y1, y);
      }
  return k;
}
}  // namespace

TEST(Text, DrawsInsideItsMeasuredBox) {
  for (int scale : {1, 3}) {
    Image img = make_image(400, 80, 0x000000ff);
    const TextSize size = text_size("frame 12  0.40 s", scale);
    EXPECT_GT(size.width, 0);
    EXPECT_GT(size.height, 0);
    draw_text(img, 5, 7, "frame 12  0.40 s", scale, 0xffffffff);
    const Ink k = ink(img);
    EXPECT_GT(k.count, 20 * scale * scale);
    EXPECT_GE(k.x0, 5);
    EXPECT_GE(k.y0, 7);
    EXPECT_LT(k.x1, 5 + size.width);
    EXPECT_LT(k.y1, 7 + size.height);
    // The ink spans most of the measured width (the box is not just a bound).
    EXPECT_GT(k.x1 - k.x0, size.width * 3 / 4);
  }
  EXPECT_EQ(text_size("abc", 2).width, 2 * text_size("abc", 1).width);
}

TEST(Text, DifferentTextDifferentPixelsAndUnknownBytesAsQuestionMarks) {
  Image a = make_image(40, 20, 0x000000ff), b = a, c = a, q = a;
  draw_text(a, 1, 1, "0", 1, 0xffffffff);
  draw_text(b, 1, 1, "1", 1, 0xffffffff);
  EXPECT_NE(a.rgba, b.rgba);
  draw_text(c, 1, 1, "\xc3\xa9", 1, 0xffffffff);  // é: two bytes the font lacks
  draw_text(q, 1, 1, "??", 1, 0xffffffff);
  EXPECT_EQ(c.rgba, q.rgba);
  EXPECT_GT(ink(q).count, 0);
}

TEST(Text, ClipsAtTheEdgesAndFillsRectangles) {
  Image img = make_image(16, 8, 0x000000ff);
  draw_text(img, -5, -3, "WWWWWWWW", 4, 0xffffffff);
  draw_text(img, 100, 100, "x", 1, 0xffffffff);
  fill_rect(img, -4, -4, 6, 6, 0x10203040);
  EXPECT_EQ(img.pixel(1, 1)[0], 0x10);
  EXPECT_EQ(img.pixel(1, 1)[3], 0x40);
  Image empty;
  draw_text(empty, 0, 0, "x", 1, 0xffffffff);  // no crash on an empty image
  EXPECT_TRUE(empty.empty());
}
