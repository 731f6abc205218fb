// X import decisions of docs/x-notes.md: faceColor alpha 0 is drawn opaque
// (Direct3D blends only when the application asks; the SDK draws Dwarf.x
// opaque) while other alphas stay transparent; files without
// AnimTicksPerSecond whose keys end below tick 240 are frame-keyed (30 per
// second), and ImportOptions::ticks_per_second overrides both.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "asekit/import/import_x.h"
#include "asekit/import/load.h"
#include "test_paths.h"
#include "x_test_util.h"

namespace asekit::test {
namespace {

bool has_code(const Diagnostics& d, const std::string& code) {
  for (const Diagnostic& e : d.entries())
    if (e.code == code) return true;
  return false;
}

bool corpus_file(const std::string& path) {
  if (std::filesystem::exists(path)) return true;
  if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true") ADD_FAILURE() << "missing " << path;
  return false;
}

Scene import_text(const std::string& text, Diagnostics& d, double tps = 0.0) {
  Parsed p = parse_x(text);
  EXPECT_FALSE(p.diags.has_errors()) << diag_text(p.diags);
  ImportOptions o;
  o.axes = Axes::kD3D;
  o.resolve_textures = false;
  o.ticks_per_second = tps;
  return import_x(p.doc, o, d);
}

const char* kMaterials = R"(xof 0303txt 0032
Material Invisible { 0.8; 0.2; 0.1; 0.0;; 10.0; 1.0; 1.0; 1.0;; 0.0; 0.0; 0.0;; }
Material Glass { 0.2; 0.4; 0.9; 0.35;; 10.0; 1.0; 1.0; 1.0;; 0.0; 0.0; 0.0;; }
Material Solid { 0.5; 0.5; 0.5; 1.0;; 10.0; 1.0; 1.0; 1.0;; 0.0; 0.0; 0.0;; }
)";

TEST(XMaterialAlpha, ZeroIsOpaqueOtherAlphasStay) {
  Diagnostics d("mem.x");
  const Scene s = import_text(kMaterials, d);
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[0].opacity, 1.f);
  EXPECT_FLOAT_EQ(s.materials[1].opacity, 0.35f);
  EXPECT_EQ(s.materials[2].opacity, 1.f);
  EXPECT_TRUE(has_code(d, "scene.x-alpha-zero")) << diag_text(d);
}

TEST(XMaterialAlpha, DwarfIsOpaque) {
  const std::string path = corpus("directx-sdk/Media/Dwarf/Dwarf.x");
  if (!corpus_file(path)) ASEKIT_SKIP_UNLESS_CI("corpus missing");
  Scene s;
  Diagnostics d(path);
  ImportOptions o;
  o.resolve_textures = false;
  ASSERT_TRUE(load_model_file(path, o, s, d));
  ASSERT_EQ(s.materials.size(), 9u);
  for (const Material& m : s.materials) EXPECT_EQ(m.opacity, 1.f) << m.name;
  EXPECT_TRUE(has_code(d, "scene.x-alpha-zero"));
}

// One frame, keys at 0..23 (frames), no AnimTicksPerSecond.
std::string frame_keyed(bool with_tps) {
  std::string s = "xof 0303txt 0032\n";
  if (with_tps) s += "AnimTicksPerSecond { 4800; }\n";
  s += "Frame Bone { FrameTransformMatrix { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1;; } }\n";
  s += "AnimationSet Run { Animation { {Bone} AnimationKey { 2; 24;\n";
  for (int k = 0; k < 24; ++k) s += std::to_string(k) + "; 3; " + std::to_string(k) + ", 0, 0;;" + (k < 23 ? ",\n" : ";\n");
  s += "} } }\n";
  return s;
}

TEST(XTicksPerSecond, FrameKeyedFileIsReadAsFrames) {
  Diagnostics d("mem.x");
  const Scene s = import_text(frame_keyed(false), d);
  ASSERT_EQ(s.animation.clips.size(), 1u);
  EXPECT_NEAR(s.animation.clips[0].end_s, 23.0 / 30.0, 1e-6);
  EXPECT_TRUE(has_code(d, "scene.x-frame-keys")) << diag_text(d);
  EXPECT_NEAR(s.time.ticks_per_second(), 30.0, 1e-9);
}

TEST(XTicksPerSecond, DeclaredRateAndOverrideWin) {
  Diagnostics d1("mem.x");
  const Scene declared = import_text(frame_keyed(true), d1);
  EXPECT_NEAR(declared.animation.clips.at(0).end_s, 23.0 / 4800.0, 1e-7);
  EXPECT_FALSE(has_code(d1, "scene.x-frame-keys"));
  Diagnostics d2("mem.x");
  const Scene forced = import_text(frame_keyed(false), d2, 12.0);
  EXPECT_NEAR(forced.animation.clips.at(0).end_s, 23.0 / 12.0, 1e-6);
  EXPECT_FALSE(has_code(d2, "scene.x-frame-keys"));
}

TEST(XTicksPerSecond, MakRunningPlaysForItsFrames) {
  const std::string path = corpus("blitz3d/mak/anim/makbot/mak_running.x");
  if (!corpus_file(path)) ASEKIT_SKIP_UNLESS_CI("corpus missing");
  Scene s;
  Diagnostics d(path);
  ImportOptions o;
  o.resolve_textures = false;
  ASSERT_TRUE(load_model_file(path, o, s, d));
  ASSERT_FALSE(s.animation.clips.empty());
  EXPECT_NEAR(s.animation.clips[0].end_s - s.animation.clips[0].start_s, 23.0 / 30.0, 1e-5);
}

}  // namespace
}  // namespace asekit::test
