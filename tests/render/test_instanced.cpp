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
#include "asekit/scene/load.h"
#include "golden.h"
#include "test_paths.h"

using namespace asekit;
using namespace asekit::render;
using namespace asekit::image;
using asekit::test::compare_golden;
using asekit::test::kGoldenMaxFraction;

namespace {

std::shared_ptr<const Scene> load(const std::string& path) {
  auto scene = std::make_shared<Scene>();
  Diagnostics diags(path);
  ImportOptions o;
  o.axes = Axes::kGL;
  o.model_path = path;
  if (!load_model_file(path, o, *scene, diags)) return nullptr;
  return scene;
}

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

void expect_same_crowd(const std::string& path, const std::string& name, std::uint32_t palette_size,
                       std::size_t count) {
  if (!std::filesystem::exists(path)) ASEKIT_SKIP_UNLESS_CI("missing " + path);
  const auto scene = load(path);
  ASSERT_TRUE(scene) << path;
  RenderOptions o;
  o.width = 320;
  o.height = 180;
  o.palette_size = palette_size;
  Diagnostics diags;
  std::string err;
  auto r = HeadlessRenderer::create(scene, o, diags, &err);
  ASSERT_TRUE(r) << err;
  const Crowd c = make_crowd(*r, count);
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
  EXPECT_LT(si.draw_calls, ss.draw_calls) << name;
}

}  // namespace

TEST(Instanced, SkinnedCrowdEqualsSeparateDraws) {
  expect_same_crowd(test::corpus("directx-sdk/Media/Tiny/tiny.x"), "instanced_tiny", kPaletteCapacity, 25);
}

TEST(Instanced, SplitSkinCrowdEqualsSeparateDraws) {
  // The smallest palette splits tiny's skin into batches: each instanced batch
  // reads its own joints' records.
  expect_same_crowd(test::corpus("directx-sdk/Media/Tiny/tiny.x"), "instanced_tiny_split", kMinPaletteSize, 9);
}

TEST(Instanced, RigidHierarchyCrowdEqualsSeparateDraws) {
  expect_same_crowd(test::source("samples/desk_lamp.ase"), "instanced_desk_lamp", kPaletteCapacity, 16);
}

TEST(Instanced, OneInstanceEqualsSingleRender) {
  for (const std::string& path :
       {test::corpus("directx-sdk/Media/Tiny/tiny.x"), test::source("samples/desk_lamp.ase")}) {
    if (!std::filesystem::exists(path)) ASEKIT_SKIP_UNLESS_CI("missing " + path);
    const auto scene = load(path);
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
