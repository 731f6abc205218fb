// Truncated and corrupted X files give diagnostics, never crashes (run under
// ASan + UBSan by the test command). Every fixture encoding and the small
// corpus files are cut at many offsets and have bytes flipped; each variant is
// parsed AND imported.
#include <gtest/gtest.h>

#include <cstdint>

#include "asekit/import/import_x.h"
#include "x_test_util.h"

namespace asekit::test {
namespace {

void parse_and_import(std::string_view bytes, Diagnostics& d) {
  const x::Document doc = x::parse(bytes, d);
  ImportOptions opt;
  opt.resolve_textures = false;
  const Scene s = import_x(doc, opt, d);
  // Touch the result so that the import is not optimised away.
  EXPECT_LE(s.skins.size(), s.meshes.size());
}

std::vector<std::string> inputs() {
  std::vector<std::string> v;
  for (const char* f : {"x/skinned_quad.x", "x/skinned_quad_bin.x", "x/skinned_quad_bin64.x", "x/skinned_quad_tzip.x",
                        "x/skinned_quad_bzip.x"})
    v.push_back(fixture(f));
  for (const char* f : {"assimp/models/X/test_cube_text.x", "assimp/models/X/test_cube_binary.x",
                        "assimp/models/X/test_cube_compressed.x", "assimp/models/X/malformed_skinweights_oob.x",
                        "assimp/models/X/OV_GetNextToken", "directx-sdk/Media/misc/sphere0.x"})
    v.push_back(corpus(f));
  return v;
}

TEST(XRobustness, TruncatedFilesReportErrors) {
  for (const std::string& path : inputs()) {
    SCOPED_TRACE(path);
    const std::string bytes = read_all(path);
    ASSERT_FALSE(bytes.empty());
    const bool text = bytes.compare(8, 4, "txt ") == 0;
    const bool binary = bytes.compare(8, 4, "bin ") == 0;
    const std::size_t step = bytes.size() > 4000 ? bytes.size() / 2000 + 1 : 1;
    for (std::size_t cut = 0; cut < bytes.size(); cut += step) {
      const std::string_view prefix = std::string_view(bytes).substr(0, cut);
      Diagnostics d("cut");
      parse_and_import(prefix, d);
      if (d.has_errors() || path.find("OV_GetNextToken") != std::string::npos) continue;
      // Without an error the cut must lie where a complete file may end: an
      // empty body, or right after a top-level object's closing brace (text:
      // also before the first object, where only comments were cut).
      const std::size_t last = prefix.find_last_not_of(" \t\r\n");
      const bool boundary =
          cut == 16 ||
          (text && (prefix.find('{') == std::string_view::npos || (last != std::string_view::npos && prefix[last] == '}'))) ||
          (binary && cut >= 18 && prefix[cut - 2] == '\x0b' && prefix[cut - 1] == '\0');
      EXPECT_TRUE(boundary) << "cut at " << cut << " of " << bytes.size() << " gave no error";
    }
  }
}

TEST(XRobustness, FlippedBytesNeverCrash) {
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto rnd = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  for (const std::string& path : inputs()) {
    SCOPED_TRACE(path);
    const std::string bytes = read_all(path);
    for (int round = 0; round < 300; ++round) {
      std::string b = bytes;
      const int flips = 1 + static_cast<int>(rnd() % 4);
      for (int i = 0; i < flips; ++i) {
        // Past the header mostly, so the body's readers are exercised.
        const std::size_t at = b.size() > 16 ? 16 + rnd() % (b.size() - 16) : rnd() % b.size();
        b[at] = static_cast<char>(b[at] ^ static_cast<char>(1u << (rnd() % 8)));
      }
      Diagnostics d("flip");
      parse_and_import(b, d);
    }
  }
}

TEST(XRobustness, MalformedSkinWeightsIsAnError) {
  // Assimp crashes on this file: a SkinWeights vertex index past the vertices.
  Scene s;
  Diagnostics d("oob");
  ASSERT_TRUE(load_x_file(corpus("assimp/models/X/malformed_skinweights_oob.x"), {}, s, d));
  bool found = false;
  for (const auto& e : d.entries()) found |= e.code == "scene.skin-index" && e.severity == Severity::kError;
  EXPECT_TRUE(found) << diag_text(d);
  ASSERT_EQ(s.skins.size(), 1u);
  for (const auto& j : s.skins[0].joint_indices)
    for (auto k : j) EXPECT_LT(k, s.skins[0].joints.size());
}

}  // namespace
}  // namespace asekit::test

namespace asekit::test {
namespace {

TEST(XRobustness, ExtremeTicksStayInRange) {
  auto p = parse_x("xof 0303txt 0032\nFrame f { }\nAnimTicksPerSecond { 1; }\n"
                   "AnimationSet { Animation { {f} AnimationKey { 2; 2; 0; 3; 0,0,0;;, 4294967295; 3; 1,1,1;;; } } }\n");
  EXPECT_FALSE(p.diags.has_errors()) << diag_text(p.diags);
  Diagnostics d("ticks");
  const Scene s = import_x(p.doc, {}, d);
  ASSERT_EQ(s.animation.clips.size(), 1u);
  EXPECT_GT(s.animation.clips[0].end_s, 4e9);
  EXPECT_GE(s.time.last_frame, 0);
}

}  // namespace
}  // namespace asekit::test
