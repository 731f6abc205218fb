// The golden-image check shared by the render tests (metric and threshold:
// docs/rendering.md). A mismatch writes the actual image and a difference
// image into ASEKIT_RENDER_OUT_DIR and fails with their paths;
// ASEKIT_UPDATE_GOLDENS=1 writes missing or failing goldens instead (review
// every one by looking at it before committing).
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "asekit/image/image.h"

namespace asekit::test {

using namespace asekit::image;  // Image, compare_images

// The golden metric's tolerance and threshold (docs/rendering.md): a pixel
// differs when a channel is off by more than 8 of 255; an image fails when
// 0.5 % or more of its pixels differ.
inline constexpr int kGoldenChannelTolerance = 8;
inline constexpr double kGoldenMaxFraction = 0.005;

inline ImageDiff compare_golden(const Image& actual, const Image& expected) {
  return compare_images(actual, expected, kGoldenChannelTolerance);
}

inline void expect_golden(const std::string& name, const Image& actual) {
  const std::string golden = std::string(ASEKIT_GOLDEN_DIR) + "/" + name + ".png";
  const bool update = std::getenv("ASEKIT_UPDATE_GOLDENS") != nullptr;
  std::string err;
  const Image expected = std::filesystem::exists(golden) ? load_image_file(golden, &err) : Image{};
  const ImageDiff d = compare_golden(actual, expected);
  if (d.fraction < kGoldenMaxFraction) return;
  if (update) {
    ASSERT_TRUE(write_png_file(golden, actual, &err)) << err;
    std::printf("updated golden %s (review it)\n", golden.c_str());
    return;
  }
  const std::string dir = ASEKIT_RENDER_OUT_DIR;
  std::filesystem::create_directories(dir);
  const std::string a = dir + "/" + name + ".actual.png", df = dir + "/" + name + ".diff.png";
  write_png_file(a, actual, &err);
  if (!d.visual.empty()) write_png_file(df, d.visual, &err);
  if (expected.empty()) {
    ADD_FAILURE() << name << ": no golden image " << golden << " (" << err << "); actual written to " << a
                  << "; see docs/rendering.md to add one";
    return;
  }
  ADD_FAILURE() << name << ": " << d.differing << " pixels (" << d.fraction * 100 << "%) differ by more than "
                << kGoldenChannelTolerance << " (max " << d.max_channel_diff << "); limit "
                << kGoldenMaxFraction * 100 << "%\n  golden: " << golden << "\n  actual: " << a
                << "\n  diff:   " << df;
}

}  // namespace asekit::test
