// GPU skinning (renderer.h) against CPU skinning (asekit/anim/skinning.h): the
// mesh program's own vertex shader is run with transform feedback
// (RendererTesting::skin_on_gpu, asekit/render/testing.h) and its positions compared with skin_mesh's at
// several times of every clip. Tolerance: 1e-4 of the skinned mesh's bounding
// box diagonal per vertex (float rounding of two summation orders), normals
// within 1e-3 (|gpu − cpu| of unit vectors). The split path (a skin with more
// joints than the palette, batches with copied vertices) is forced with the
// smallest palette (kMinPaletteSize) and must agree the same way, copies of
// one vertex included. Golden images of skinned X files and the bone weight
// view are checked too.
#include <algorithm>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/render/offline.h"
#include "asekit/render/testing.h"
#include "golden.h"
#include "render_test_util.h"
#include "test_paths.h"

using namespace asekit;
using namespace asekit::render;
using namespace asekit::image;
using asekit::test::compare_golden;
using asekit::test::expect_golden;
using asekit::test::make_renderer;

namespace {

const char* const kTiny = "directx-sdk/Media/Tiny/tiny.x";
const char* const kTiny4 = "directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x";
const char* const kCube = "assimp/models/X/test_cube_text.x";
const char* const kPistol = "blitz3d/zenith/scare/models/pistol/pistol.x";

// tiny_4anim.x names "tiny\\Tiny_skin.dds", which the SDK keeps under Media.
std::shared_ptr<const Scene> load_x(const std::string& rel) {
  return test::load_scene(test::corpus(rel), {test::corpus("directx-sdk/Media")});
}

RenderOptions small(std::size_t clip = 0) {
  RenderOptions o;
  o.width = 256;
  o.height = 192;
  o.clip_index = clip;
  return o;
}

std::vector<Mat4> pose(const Scene& s, const Clip* clip, double t) {
  const anim::PoseBindings b = anim::PoseBindings::build(s, clip);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  const anim::PoseJob job{&s, clip, &b, t, {}, locals, worlds};
  EXPECT_TRUE(job.Run());
  return worlds;
}

// Compares GPU and CPU skinning of every skin at `worlds`; returns the vertices compared.
std::size_t compare_at(HeadlessRenderer& r, const std::vector<Mat4>& worlds, const std::string& what) {
  const Scene& s = r.scene();
  std::size_t compared = 0;
  Context& ctx = r.context();
  for (const Skin& skin : s.skins) {
    const auto mi = static_cast<std::size_t>(skin.mesh);
    const Mesh& mesh = s.meshes[mi];
    const std::size_t n = mesh.positions.size();
    const bool normals = mesh.normals.size() == n;
    std::vector<Vec3> cp(n), cn(normals ? n : 0), gp(n), gn(normals ? n : 0);
    EXPECT_TRUE(anim::skin_mesh(s, skin, worlds, cp, cn));
    float copies = -1.f;
    EXPECT_TRUE(RendererTesting::skin_on_gpu(r.renderer(), ctx, r.gpu(), mi, worlds, gp, gn, &copies)) << what;
    Bounds box;
    for (const Vec3& p : cp) box.add(p);
    const float tol = 1e-4f * std::max(1e-6f, glm::length(box.max - box.min));
    std::vector<char> used(n, 0);
    for (std::uint32_t i : mesh.indices) {
      if (i < n) used[i] = 1;
    }
    float worst = 0.f, worst_n = 0.f;
    for (std::size_t v = 0; v < n; ++v) {
      if (!used[v]) continue;
      worst = std::max(worst, glm::length(gp[v] - cp[v]));
      if (normals && glm::length(cn[v]) > 0.5f) worst_n = std::max(worst_n, glm::length(gn[v] - cn[v]));
      ++compared;
    }
    EXPECT_LE(worst, tol) << what << " mesh " << mi << ": positions differ by " << worst << " (tol " << tol << ")";
    EXPECT_LE(worst_n, 1e-3f) << what << " mesh " << mi << ": normals differ by " << worst_n;
    EXPECT_LE(copies, tol) << what << " mesh " << mi << ": copies of one vertex disagree";
  }
  return compared;
}

void check_file(const char* rel, std::uint32_t palette, bool expect_split) {
  auto scene = load_x(rel);
  ASSERT_TRUE(scene) << rel;
  ASSERT_FALSE(scene->skins.empty()) << rel;
  const std::size_t clips = std::max<std::size_t>(1, scene->animation.clips.size());
  for (std::size_t c = 0; c < clips; ++c) {
    RenderOptions o = small(c);
    o.palette_size = palette;
    auto r = make_renderer(scene, o);
    ASSERT_TRUE(r);
    if (expect_split) {
      bool split = false;
      for (const Skin& skin : scene->skins) {
        const auto mi = static_cast<std::size_t>(skin.mesh);
        split |= r->gpu().skin_batch_count(mi) > scene->meshes[mi].submeshes.size();
        if (skin.joints.size() > palette) {
          EXPECT_GT(r->gpu().uploaded_vertex_count(mi), scene->meshes[mi].positions.size()) << rel;
        }
      }
      EXPECT_TRUE(split) << rel << ": palette " << palette << " did not split";
    }
    const Clip* clip = r->clip();
    for (double t : spread_times(r->start_s(), r->end_s(), 5)) {
      const std::string what = std::string(rel) + " clip " + std::to_string(c) + " t=" + std::to_string(t) +
                               " palette " + std::to_string(palette);
      EXPECT_GT(compare_at(*r, pose(*scene, clip, t), what), 0u) << what;
    }
    // The rest pose (frames' own matrices) too.
    std::vector<Mat4> rest;
    for (const Node& n : scene->nodes) rest.push_back(n.world);
    compare_at(*r, rest, std::string(rel) + " rest");
  }
}


int count_where(const Image& img, bool (*pred)(const std::uint8_t*)) {
  int n = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) n += pred(&img.rgba[i]);
  return n;
}

}  // namespace

TEST(SkinningGpu, TinyMatchesCpu) { check_file(kTiny, kPaletteCapacity, false); }
TEST(SkinningGpu, Tiny4AnimMatchesCpu) { check_file(kTiny4, kPaletteCapacity, false); }
TEST(SkinningGpu, CubeMatchesCpu) { check_file(kCube, kPaletteCapacity, false); }
TEST(SkinningGpu, PistolMatchesCpu) { check_file(kPistol, kPaletteCapacity, false); }

TEST(SkinningGpu, SplitPaletteMatchesCpu) {
  check_file(kTiny, kMinPaletteSize, true);
  check_file(kPistol, kMinPaletteSize, false);
}

TEST(SkinningGpu, SplitDrawsTheSameImage) {
  auto scene = load_x(kTiny);
  ASSERT_TRUE(scene);
  auto whole = make_renderer(scene, small());
  RenderOptions o = small();
  o.palette_size = kMinPaletteSize;
  auto split = make_renderer(scene, o);
  ASSERT_TRUE(whole && split);
  const double t = (whole->start_s() + whole->end_s()) * 0.5;
  const Image a = whole->render(t), b = split->render(t);
  EXPECT_GT(split->stats().draw_calls, whole->stats().draw_calls);
  const ImageDiff d = compare_golden(a, b);
  EXPECT_LT(d.fraction, 0.001) << d.differing << " pixels differ";
}

TEST(SkinningGpu, GoldenTinyMidWalk) {
  auto scene = load_x(kTiny);
  ASSERT_TRUE(scene);
  auto r = make_renderer(scene, small());
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->gpu().missing_textures().empty()) << "Tiny_skin.dds not loaded";
  expect_golden("x_tiny_midwalk", r->render((r->start_s() + r->end_s()) * 0.5));
}

// tiny_4anim.x stores Max's Z-up numbers as they are (Bip01 sits at z = 251 in
// the file's own axes; the SDK's MultiAnimation sample turns the model upright
// at draw time), so asekit shows it as the file says: ~500 units long along the
// file's Z axis, lying on the ground in a Y-up view. The test pins that down
// before the golden, so a real posing bug (a collapsed skeleton) cannot hide in it.
TEST(SkinningGpu, GoldenTiny4AnimEveryClip) {
  auto scene = load_x(kTiny4);
  ASSERT_TRUE(scene);
  ASSERT_EQ(scene->animation.clips.size(), 4u);  // Loiter, Walk, Jog, Wave
  for (std::size_t c = 0; c < scene->animation.clips.size(); ++c) {
    auto r = make_renderer(scene, small(c));
    ASSERT_TRUE(r);
    const Vec3 extent = r->bounds().max - r->bounds().min;  // animated bounds over the clip
    const float longest = std::max({extent.x, extent.y, extent.z});
    EXPECT_GT(longest, 450.f) << scene->animation.clips[c].name;  // keeps its ~500-unit height
    EXPECT_LT(longest, 650.f) << scene->animation.clips[c].name;
    for (const double at : {0.25, 0.75}) {
      const std::string name = "x_tiny_4anim_" + scene->animation.clips[c].name + "_" +
                               std::to_string(static_cast<int>(at * 100));
      expect_golden(name, r->render(r->start_s() + (r->end_s() - r->start_s()) * at));
    }
  }
}

TEST(SkinningGpu, GoldenPistol) {
  auto scene = load_x(kPistol);
  ASSERT_TRUE(scene);
  auto r = make_renderer(scene, small());
  ASSERT_TRUE(r);
  expect_golden("x_pistol", r->render((r->start_s() + r->end_s()) * 0.5));
}

TEST(SkinningGpu, BoneWeightColours) {
  auto scene = load_x(kTiny);
  ASSERT_TRUE(scene);
  // The joint with the most fully bound vertices.
  const Skin& skin = scene->skins[0];
  std::vector<int> full(skin.joints.size(), 0);
  for (std::size_t v = 0; v < skin.joint_weights.size(); ++v) {
    if (skin.joint_weights[v][0] > 0.99f) ++full[skin.joint_indices[v][0]];
  }
  const auto best = static_cast<std::size_t>(std::max_element(full.begin(), full.end()) - full.begin());
  ASSERT_NE(skin.joints[best], kNone);
  auto red = [](const std::uint8_t* p) { return p[0] > 120 && p[1] < 70 && p[2] < 70; };
  auto blue = [](const std::uint8_t* p) { return p[2] > 120 && p[0] < 70 && p[1] < 90; };
  for (std::uint32_t palette : {kPaletteCapacity, kMinPaletteSize}) {
    RenderOptions o = small();
    o.palette_size = palette;
    auto plain = make_renderer(scene, o);
    o.weight_joint = skin.joints[best];
    auto weights = make_renderer(scene, o);
    ASSERT_TRUE(plain && weights);
    const double t = (plain->start_s() + plain->end_s()) * 0.5;
    const Image a = plain->render(t), b = weights->render(t);
    EXPECT_GT(count_where(b, red), 100) << "palette " << palette;
    EXPECT_GT(count_where(b, blue), 500) << "palette " << palette;
    EXPECT_LT(count_where(a, red), count_where(b, red) / 4);
    if (palette == kPaletteCapacity && std::getenv("ASEKIT_SKIN_DUMP")) {
      std::string err;
      write_png_file(std::string(ASEKIT_RENDER_OUT_DIR) + "/weights.png", b, &err);
    }
  }
}
