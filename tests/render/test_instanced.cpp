// Instanced drawing (InstanceDrawing::kInstanced, renderer.h) against the
// separate draws: a crowd of posed instances, each at its own time on a grid,
// drawn both ways must give the same image under the golden metric
// (docs/rendering.md: channels within kGoldenChannelTolerance, fewer than
// kGoldenMaxFraction of the pixels differing). The two paths share the draw
// list and the fragment shader but not how a vertex finds its model matrix and
// bones (uniforms and a uniform block vs. records fetched by gl_InstanceID), so
// each checks the other. One instanced instance must also equal the ordinary
// single-model render (HeadlessRenderer::render). Models: tiny.x (one skinned
// mesh; also with the smallest palette, so instances read split batches),
// desk_lamp.ase (rigid nodes in a hierarchy, per-instance node worlds, and a
// transparent submesh, which stays per instance and sorted, between instanced ones).
// Also with the bone weight view, edges and a selected node (the flat-colour
// passes), and with the records' limit lowered (RendererTesting), where the
// frame must fall back to separate draws.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/render/offline.h"
#include "asekit/render/testing.h"
#include "golden.h"
#include "render_test_util.h"
#include "test_paths.h"

using namespace asekit;
using namespace asekit::render;
using namespace asekit::image;
using asekit::test::compare_golden;
using asekit::test::kGoldenMaxFraction;
using asekit::test::load_scene;

namespace {

const char* const kTiny = "directx-sdk/Media/Tiny/tiny.x";

// `count` instances on a square grid, instance i posed at i/count of the clip
// (every instance differs), and the box covering them.
struct Crowd {
  std::vector<std::vector<Mat4>> worlds;
  std::vector<DrawInstance> draws;
  Bounds box;
};

Crowd make_crowd(HeadlessRenderer& r, std::size_t count) {
  const Scene& sc = r.scene();
  const anim::PoseBindings bindings = anim::PoseBindings::build(sc, r.clip());
  const Bounds& one = r.bounds();
  const Vec3 size = one.max - one.min;
  const float spacing = 1.25f * std::max({size.x, size.z, 1e-3f});
  const auto cols = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(count))));
  Crowd c;
  c.worlds.assign(count, std::vector<Mat4>(sc.nodes.size()));
  c.draws.resize(count);
  std::vector<Mat4> locals(sc.nodes.size());
  for (std::size_t i = 0; i < count; ++i) {
    const double t = r.start_s() + (r.end_s() - r.start_s()) * static_cast<double>(i) / static_cast<double>(count);
    const anim::PoseJob job{&sc, r.clip(), &bindings, t, {}, locals, c.worlds[i]};
    EXPECT_TRUE(job.Run());
    const Vec3 offset(spacing * static_cast<float>(i % cols), 0.f, spacing * static_cast<float>(i / cols));
    c.draws[i].model = &r.gpu();
    c.draws[i].worlds = c.worlds[i];
    c.draws[i].placement = glm::translate(Mat4(1.f), offset);
    c.draws[i].time_s = t;
    c.box.add(one.min + offset);
    c.box.add(one.max + offset);
  }
  return c;
}

void write_pair(const std::string& name, const Image& a, const Image& b) {
  const std::string dir = ASEKIT_RENDER_OUT_DIR;
  std::filesystem::create_directories(dir);
  std::string err;
  write_png_file(dir + "/" + name + ".instanced.png", a, &err);
  write_png_file(dir + "/" + name + ".separate.png", b, &err);
}

// Options of the crowd renders, and which draw-call relation to expect.
struct CrowdCase {
  std::uint32_t palette_size = kPaletteCapacity;
  std::size_t count = 9;
  std::string weight_bone;            // bone weight colours for this joint (RenderOptions::weight_joint)
  bool wireframe = false;
  std::string selected;               // node drawn highlighted
  std::size_t max_texels = 0;         // > 0: lower the records' limit (the separate fallback)
};

void expect_same_crowd(const std::string& path, const std::string& name, const CrowdCase& cc) {
  if (!std::filesystem::exists(path)) ASEKIT_SKIP_UNLESS_CI("missing " + path);
  const auto scene = load_scene(path);
  ASSERT_TRUE(scene) << path;
  RenderOptions o;
  o.width = 320;
  o.height = 180;
  o.palette_size = cc.palette_size;
  o.overlays.wireframe = cc.wireframe;
  if (!cc.weight_bone.empty()) {
    o.weight_joint = scene->find_node(cc.weight_bone);
    ASSERT_NE(o.weight_joint, kNone) << cc.weight_bone;
  }
  if (!cc.selected.empty()) {
    o.overlays.selected = scene->find_node(cc.selected);
    ASSERT_NE(o.overlays.selected, kNone) << cc.selected;
  }
  Diagnostics diags;
  std::string err;
  auto r = HeadlessRenderer::create(scene, o, diags, &err);
  ASSERT_TRUE(r) << err;
  if (cc.max_texels > 0) RendererTesting::set_max_instance_texels(r->renderer(), cc.max_texels);
  const Crowd c = make_crowd(*r, cc.count);
  const Image instanced = r->render_instances(c.draws, c.box, InstanceDrawing::kInstanced);
  const FrameStats si = r->stats();
  const Image separate = r->render_instances(c.draws, c.box, InstanceDrawing::kSeparate);
  const FrameStats ss = r->stats();
  const Image empty = r->render_instances({}, c.box, InstanceDrawing::kSeparate);
  // The crowd covers a good part of the image, so matching images mean something.
  EXPECT_GT(compare_golden(separate, empty).fraction, 0.05) << name;
  const ImageDiff d = compare_golden(instanced, separate);
  EXPECT_LT(d.fraction, kGoldenMaxFraction) << name << ": " << d.differing << " pixels differ (max "
                                            << d.max_channel_diff << ")";
  if (d.fraction >= kGoldenMaxFraction) write_pair(name, instanced, separate);
  EXPECT_EQ(si.triangles, ss.triangles) << name;
  if (cc.max_texels > 0) {
    EXPECT_EQ(si.draw_calls, ss.draw_calls) << name << ": records over the limit draw separately";
  } else {
    EXPECT_LT(si.draw_calls, ss.draw_calls) << name;
  }
}

}  // namespace

TEST(Instanced, SkinnedCrowdEqualsSeparateDraws) {
  CrowdCase cc;
  cc.count = 25;
  expect_same_crowd(test::corpus(kTiny), "instanced_tiny", cc);
}

TEST(Instanced, SplitSkinCrowdEqualsSeparateDraws) {
  // The smallest palette splits tiny's skin into batches: each instanced batch
  // reads its own joints' records.
  CrowdCase cc;
  cc.palette_size = kMinPaletteSize;
  expect_same_crowd(test::corpus(kTiny), "instanced_tiny_split", cc);
}

TEST(Instanced, RigidHierarchyCrowdEqualsSeparateDraws) {
  CrowdCase cc;
  cc.count = 16;
  expect_same_crowd(test::source("samples/desk_lamp.ase"), "instanced_desk_lamp", cc);
}

TEST(Instanced, WeightsEdgesAndSelectionEqualSeparateDraws) {
  // The flat-colour passes (edges, the selection over everything) and the bone
  // weight view go through the instanced draws too.
  CrowdCase cc;
  cc.weight_bone = "Bip01_L_Thigh";
  cc.wireframe = true;
  cc.selected = "frame2";  // the skinned mesh node
  expect_same_crowd(test::corpus(kTiny), "instanced_tiny_overlays", cc);
  CrowdCase lamp;
  lamp.wireframe = true;
  lamp.selected = "Forearm";
  expect_same_crowd(test::source("samples/desk_lamp.ase"), "instanced_desk_lamp_overlays", lamp);
}

TEST(Instanced, RecordsOverTheLimitDrawSeparately) {
  // 9 tiny records need far more than 64 texels: the frame falls back to the
  // separate path (same draw calls), with the same image.
  CrowdCase cc;
  cc.max_texels = 64;
  expect_same_crowd(test::corpus(kTiny), "instanced_tiny_fallback", cc);
}

TEST(Instanced, OneInstanceEqualsSingleRender) {
  for (const std::string& path :
       {test::corpus(kTiny), test::source("samples/desk_lamp.ase")}) {
    if (!std::filesystem::exists(path)) ASEKIT_SKIP_UNLESS_CI("missing " + path);
    const auto scene = load_scene(path);
    ASSERT_TRUE(scene) << path;
    RenderOptions o;
    o.width = 320;
    o.height = 240;
    Diagnostics diags;
    std::string err;
    auto r = HeadlessRenderer::create(scene, o, diags, &err);
    ASSERT_TRUE(r) << err;
    const double t = r->start_s() + 0.37 * (r->end_s() - r->start_s());
    const Image single = r->render(t);
    std::vector<Mat4> locals(scene->nodes.size()), worlds(scene->nodes.size());
    const anim::PoseBindings bindings = anim::PoseBindings::build(*scene, r->clip());
    ASSERT_TRUE((anim::PoseJob{scene.get(), r->clip(), &bindings, t, {}, locals, worlds}.Run()));
    DrawInstance di;
    di.model = &r->gpu();
    di.worlds = worlds;
    di.time_s = t;
    const Image one = r->render_instances(std::span<const DrawInstance>(&di, 1), r->bounds());
    EXPECT_GT(r->stats().triangles, 0u) << path;
    const ImageDiff d = compare_golden(one, single);
    EXPECT_LT(d.fraction, kGoldenMaxFraction) << path << ": " << d.differing << " pixels differ";
    if (d.fraction >= kGoldenMaxFraction) write_pair(std::filesystem::path(path).stem().string() + "_one", one, single);
  }
}
