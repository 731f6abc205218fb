// Render comparison (issue: glTF export): asekit's render of a source model
// and of its own .glb export, read back by asekit's glTF importer, match under
// the golden-image metric at several times of every clip. What differs between
// the two Scenes (the export's extra nodes, resampled curves, re-encoded
// textures, morph targets as snapshots) must not change what is drawn.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "asekit/core/file.h"
#include "asekit/gltf/export.h"
#include "asekit/render/offline.h"
#include "asekit/import/import_gltf.h"
#include "golden.h"
#include "render_test_util.h"
#include "test_paths.h"

using namespace asekit;
using namespace asekit::render;
using namespace asekit::image;
using asekit::test::compare_golden;
using asekit::test::kGoldenMaxFraction;

namespace {

struct Case {
  const char* name;
  const char* file;      // "sample:" = in the repository, "fixture:" = tests/fixtures, else the corpus
  const char* camera;    // "auto" or a camera node
  bool skeleton;
  const char* texture_dir = nullptr;  // in the corpus, for files whose maps live elsewhere
};

std::string path_of(const std::string& f) {
  if (f.rfind("sample:", 0) == 0) return test::source(f.substr(7));
  if (f.rfind("fixture:", 0) == 0) return test::fixture(f.substr(8));
  return test::corpus(f);
}

class GltfRender : public ::testing::TestWithParam<Case> {};

TEST_P(GltfRender, ExportRendersLikeTheSource) {
  const Case& c = GetParam();
  const std::string path = path_of(c.file);
  std::vector<std::string> texture_dirs;
  if (c.texture_dir) texture_dirs.push_back(test::corpus(c.texture_dir));
  const auto a = test::load_scene(path, texture_dirs);
  ASSERT_TRUE(a) << path;

  gltf::ExportOptions eo;
  eo.read_file = [](const std::string& p, std::string& b) { return read_file(p, b); };
  const gltf::ExportResult r = gltf::export_gltf(*a, eo);
  ASSERT_TRUE(r.ok) << (r.diagnostics.entries().empty() ? std::string() : r.diagnostics.entries()[0].message);
  Diagnostics gd("export.glb");
  ImportOptions gi;
  gi.axes = Axes::kGL;
  gi.model_path = "export.glb";
  Scene back = import_gltf(r.files[0].bytes, gi, gd);
  EXPECT_FALSE(gd.has_errors()) << (gd.entries().empty() ? "" : format(gd.entries().front()));

  const auto b = std::make_shared<const Scene>(std::move(back));
  const std::size_t clips = std::max<std::size_t>(1, a->animation.clips.size());
  ASSERT_EQ(b->animation.clips.size(), a->animation.clips.size());
  double worst = 0.0;
  for (std::size_t ci = 0; ci < clips; ++ci) {
    RenderOptions o;
    o.width = 256;
    o.height = 192;
    o.camera = c.camera;
    o.clip_index = ci;
    o.overlays.skeleton = c.skeleton;
    std::string err;
    Diagnostics rd;
    auto ra = HeadlessRenderer::create(a, o, rd, &err);
    ASSERT_TRUE(ra) << err;
    auto rb = HeadlessRenderer::create(b, o, rd, &err);
    ASSERT_TRUE(rb) << err;
    EXPECT_NEAR(rb->start_s(), ra->start_s(), 1e-6);
    EXPECT_NEAR(rb->end_s(), ra->end_s(), 1e-4);
    for (double u : {0.0, 0.37, 0.81}) {
      const double t = ra->start_s() + u * (ra->end_s() - ra->start_s());
      const Image ia = ra->render(t), ib = rb->render(t);
      // The comparison means something only if the model is in the picture.
      std::size_t off_background = 0;
      for (std::size_t p = 0; p < ia.rgba.size(); p += 4)
        off_background += std::memcmp(&ia.rgba[p], &ia.rgba[0], 3) != 0;
      EXPECT_GT(off_background, ia.rgba.size() / 4 / 50) << c.name << ": the source render is almost empty";
      const ImageDiff diff = compare_golden(ib, ia);
      worst = std::max(worst, diff.fraction);
      if (diff.fraction >= kGoldenMaxFraction) {
        std::filesystem::create_directories(ASEKIT_RENDER_OUT_DIR);
        const std::string base = std::string(ASEKIT_RENDER_OUT_DIR) + "/gltf_" + c.name + "_" + std::to_string(ci);
        write_png_file(base + "_source.png", ia, &err);
        write_png_file(base + "_gltf.png", ib, &err);
        if (!diff.visual.empty()) write_png_file(base + "_diff.png", diff.visual, &err);
      }
      EXPECT_LT(diff.fraction, kGoldenMaxFraction)
          << c.name << " clip " << ci << " t=" << t << ": " << diff.differing << " pixels differ (max channel "
          << diff.max_channel_diff << "), images in " << ASEKIT_RENDER_OUT_DIR;
    }
  }
  std::printf("%-24s worst differing fraction %.4f%% over %zu clip(s)\n", c.name, worst * 100.0, clips);
}

INSTANTIATE_TEST_SUITE_P(
    Render, GltfRender,
    ::testing::Values(Case{"desk_lamp", "sample:samples/desk_lamp.ase", "auto", true},
                      Case{"rifle_textured", "assimp/models-nonbsd/ASE/Rifle.ase", "auto", false},
                      Case{"mocap", "assimp/models/ASE/MotionCaptureROM.ase", "auto", true},
                      Case{"janctf1support1_mirrored", "tremulous/models/mapobjects/transit/janctf1support1.ase", "auto",
                           false},
                      Case{"mesh_anim", "fixture:anim/mesh_anim.ase", "auto", false},
                      Case{"settings_anim_camera", "fixture:anim/settings_anim.ase", "Camera01", false},
                      Case{"tiny_skinned_dds", "directx-sdk/Media/Tiny/tiny.x", "auto", false},
                      Case{"tiny_4anim_clips", "directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x", "auto",
                           true, "directx-sdk/Media/Tiny"},
                      Case{"scene_x_sheared", "directx-sdk/Direct3D/StateManager/Media/scene.x", "auto", false}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
