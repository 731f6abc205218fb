// Render tests, headless (EGL; llvmpipe without a GPU). Golden images under
// tests/golden compared with the metric of docs/rendering.md; on failure the
// actual and difference images are written to the build tree and printed.
// ASEKIT_UPDATE_GOLDENS=1 writes missing/failed goldens instead: review every
// written image by looking at it before committing it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/core/file.h"
#include "asekit/render/offline.h"
#include "golden.h"
#include "render_test_util.h"
#include "test_paths.h"

using namespace asekit;
using namespace asekit::render;
using namespace asekit::image;
using asekit::test::compare_golden;
using asekit::test::expect_golden;
using asekit::test::load_scene;
using asekit::test::make_renderer;

namespace {

constexpr int kW = 256, kH = 192;

RenderOptions small() {
  RenderOptions o;
  o.width = kW;
  o.height = kH;
  return o;
}

double frame_s(const Scene& s, double frame) { return frame / s.time.frames_per_second; }


bool near(const std::uint8_t* p, int r, int g, int b, int tol = 1) {
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}

// Pixels not equal to the background colour on the image's outermost ring.
int border_hits(const Image& img, int r, int g, int b) {
  int hits = 0;
  for (int x = 0; x < img.width; ++x) {
    hits += !near(img.pixel(x, 0), r, g, b) + !near(img.pixel(x, img.height - 1), r, g, b);
  }
  for (int y = 0; y < img.height; ++y) {
    hits += !near(img.pixel(0, y), r, g, b) + !near(img.pixel(img.width - 1, y), r, g, b);
  }
  return hits;
}

int count_not_background(const Image& img, int r, int g, int b) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += !near(img.pixel(x, y), r, g, b, 2);
  return n;
}

// Magenta of the missing-texture checker.
int checker_pixels(const Image& img) {
  int n = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    const auto* p = &img.rgba[i];
    n += p[0] > 150 && p[2] > 150 && p[1] < 60;
  }
  return n;
}

}  // namespace

TEST(RenderContext, HeadlessContextCreates) {
  std::string err;
  auto ctx = create_headless_context({64, 32, 4}, &err);
  ASSERT_TRUE(ctx) << err;
  EXPECT_EQ(ctx->width(), 64);
  EXPECT_EQ(ctx->height(), 32);
  std::printf("GL_RENDERER: %s\n", gl_renderer_name().c_str());
  const Image img = ctx->read_pixels();
  EXPECT_EQ(img.width, 64);
  EXPECT_TRUE(resize_headless_context(*ctx, 16, 8));
  EXPECT_EQ(ctx->read_pixels().height, 8);
}

// ---- Golden images ----

struct GoldenCase {
  const char* name;
  const char* file;      // corpus path, or "sample:" + project path
  double frame;
  bool wireframe, skeleton, grid;
};

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesCommittedImage) {
  const GoldenCase& c = GetParam();
  const std::string f = c.file;
  const std::string path = f.rfind("sample:", 0) == 0 ? test::source(f.substr(7)) : test::corpus(f);
  auto scene = load_scene(path);
  ASSERT_TRUE(scene) << path;
  RenderOptions o = small();
  o.overlays.wireframe = c.wireframe;
  o.overlays.skeleton = c.skeleton;
  o.overlays.grid = c.grid;
  auto r = make_renderer(scene, o);
  ASSERT_TRUE(r);
  expect_golden(c.name, r->render(frame_s(*scene, c.frame)));
}

INSTANTIATE_TEST_SUITE_P(
    Render, Golden,
    ::testing::Values(
        GoldenCase{"desk_lamp_f0", "sample:samples/desk_lamp.ase", 0, false, false, true},
        GoldenCase{"desk_lamp_f30_skeleton", "sample:samples/desk_lamp.ase", 30, false, true, true},
        GoldenCase{"rifle_textured", "assimp/models-nonbsd/ASE/Rifle.ase", 0, false, false, true},
        GoldenCase{"mocap_f60_skeleton", "assimp/models/ASE/MotionCaptureROM.ase", 60, false, true, true},
        GoldenCase{"anim_f20_wireframe", "assimp/models/ASE/anim.ASE", 20, true, false, true},
        GoldenCase{"janctf1support1_static", "tremulous/models/mapobjects/transit/janctf1support1.ase", 0, false,
                   false, false},
        GoldenCase{"three_cubes_static", "assimp/models/ASE/ThreeCubesGreen.ASE", 0, false, false, true}),
    [](const ::testing::TestParamInfo<GoldenCase>& i) { return std::string(i.param.name); });

// ---- Checks without goldens ----

// OrbitCamera::frame_points (contact sheets): every point inside the margin, the
// extremes at it (tight), the extents centred; for tall, wide and off-origin sets.
TEST(Camera, FramePointsIsTightAndCentred) {
  constexpr float kMargin = 0.08f, kAspect = 4.f / 3.f;
  const std::vector<std::vector<Vec3>> sets = {
      {{0, 0, 0}, {0.2f, 3, 0.1f}, {-0.3f, 1.5f, 0.2f}, {0.1f, 2.9f, -0.4f}},              // tall
      {{10, 1, -5}, {14, 1.5f, -5}, {12, 1.2f, -4}, {11, 0.8f, -6}, {13.5f, 1, -4.5f}},    // wide, off the origin
  };
  for (const std::vector<Vec3>& pts : sets) {
    OrbitCamera cam;
    cam.frame_points(pts, kAspect, kMargin);
    Bounds box;
    for (const Vec3& p : pts) box.add(p);
    const ViewCamera vc = cam.view_camera(box);
    const Mat4 vp = vc.projection(kAspect) * vc.view;
    float x0 = 2, x1 = -2, y0 = 2, y1 = -2;
    for (const Vec3& p : pts) {
      const Vec4 c = vp * Vec4(p, 1.f);
      ASSERT_GT(c.w, 0.f);
      x0 = std::min(x0, c.x / c.w), x1 = std::max(x1, c.x / c.w);
      y0 = std::min(y0, c.y / c.w), y1 = std::max(y1, c.y / c.w);
    }
    const float limit = 1.f - kMargin + 1e-3f;
    EXPECT_TRUE(x0 >= -limit && x1 <= limit && y0 >= -limit && y1 <= limit) << x0 << " " << x1 << " " << y0 << " " << y1;
    EXPECT_GT(std::max({-x0, x1, -y0, y1}), 0.97f * (1.f - kMargin));  // tight in one direction
    EXPECT_LT(std::abs(x0 + x1) * 0.5f, 0.05f);                           // centred (to within perspective)
    EXPECT_LT(std::abs(y0 + y1) * 0.5f, 0.05f);
  }
}

TEST(Render, SameFrameRendersIdenticallyTwice) {
  auto scene = load_scene(test::source("samples/desk_lamp.ase"));
  ASSERT_TRUE(scene);
  auto r = make_renderer(scene, small());
  const Image a = r->render(0.5);
  r->render(1.2);  // another frame in between must not leave state behind
  const Image b = r->render(0.5);
  EXPECT_EQ(compare_images(a, b, 0).differing, 0u);
  auto r2 = make_renderer(scene, small());
  EXPECT_EQ(compare_images(a, r2->render(0.5), 0).differing, 0u);
}

TEST(Render, DifferentFramesOfAnimatedFileDiffer) {
  for (const std::string& path : {test::source("samples/desk_lamp.ase"), test::corpus("assimp/models/ASE/MotionCaptureROM.ase")}) {
    auto scene = load_scene(path);
    ASSERT_TRUE(scene) << path;
    auto r = make_renderer(scene, small());
    const Image a = r->render(r->start_s());
    const Image b = r->render((r->start_s() + r->end_s()) * 0.5);
    EXPECT_GT(compare_golden(a, b).differing, 50u) << path;
  }
}

TEST(Render, AutoCameraKeepsAnimatedModelInsideEveryFrame) {
  for (const std::string& path : {test::source("samples/desk_lamp.ase"), test::corpus("assimp/models/ASE/MotionCaptureROM.ase"),
                                  test::corpus("assimp/models/ASE/anim.ASE"), test::corpus("assimp/models/ASE/RotatingCube.ASE")}) {
    auto scene = load_scene(path);
    ASSERT_TRUE(scene) << path;
    RenderOptions o = small();
    o.overlays.grid = false;
    o.overlays.gizmos = false;
    o.background = Vec3(0.f, 1.f, 0.f);  // pure green, a colour no model here uses
    auto r = make_renderer(scene, o);
    const int frames = static_cast<int>(std::lround((r->end_s() - r->start_s()) * scene->time.frames_per_second));
    const int step = std::max(1, frames / 24);
    for (int f = 0; f <= frames; f += step) {
      const Image img = r->render(r->start_s() + f / scene->time.frames_per_second);
      ASSERT_EQ(border_hits(img, 0, 255, 0), 0) << path << " frame " << f << " touches the border";
      ASSERT_GT(count_not_background(img, 0, 255, 0), 200) << path << " frame " << f << ": model not visible";
    }
  }
}

TEST(Render, WireframeDiffersFromShaded) {
  auto scene = load_scene(test::source("samples/desk_lamp.ase"));
  ASSERT_TRUE(scene);
  RenderOptions o = small();
  const Image shaded = make_renderer(scene, o)->render(0.0);
  o.overlays.wireframe = true;
  const Image wire = make_renderer(scene, o)->render(0.0);
  o.shaded = false;
  const Image edges = make_renderer(scene, o)->render(0.0);
  EXPECT_GT(compare_golden(shaded, wire).differing, 100u);
  EXPECT_GT(compare_golden(shaded, edges).differing, 100u);
}

TEST(Render, BackgroundFillsCorners) {
  auto scene = load_scene(test::source("samples/desk_lamp.ase"));
  ASSERT_TRUE(scene);
  RenderOptions o = small();
  o.background = parse_hex_color("123456");
  ASSERT_TRUE(o.background);
  o.overlays.grid = false;
  const Image img = make_renderer(scene, o)->render(0.0);
  for (auto [x, y] : {std::pair{0, 0}, {kW - 1, 0}, {0, kH - 1}, {kW - 1, kH - 1}}) {
    const auto* p = img.pixel(x, y);
    EXPECT_TRUE(near(p, 0x12, 0x34, 0x56)) << x << "," << y << ": " << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
  }
}

TEST(Render, TexturedModelShowsTextureNotChecker) {
  auto scene = load_scene(test::source("samples/desk_lamp.ase"));
  ASSERT_TRUE(scene);
  Diagnostics d;
  auto r = make_renderer(scene, small(), &d);
  EXPECT_TRUE(r->gpu().missing_textures().empty());
  EXPECT_EQ(d.warning_count(), 0u);
  EXPECT_EQ(checker_pixels(r->render(0.0)), 0);
}

// D3D materials' emissive colour (X emissiveColor) adds light of its own, as
// fixed-function Direct3D draws it (and as glTF's emissiveFactor, which the
// exporter writes, does in other viewers).
TEST(Render, EmissiveMaterialAddsItsColour) {
  auto plain = load_scene(test::corpus("assimp/models/ASE/ThreeCubesGreen.ASE"));
  ASSERT_TRUE(plain);
  auto glowing = std::make_shared<Scene>(*plain);
  for (Material& m : glowing->materials) m.emissive = Vec3(1.f, 0.f, 0.f);
  RenderOptions o = small();
  o.overlays.grid = false;
  const Image a = make_renderer(plain, o)->render(0.0), b = make_renderer(glowing, o)->render(0.0);
  long red_gain = 0, green_change = 0;
  for (std::size_t p = 0; p < a.rgba.size(); p += 4) {
    red_gain += b.rgba[p] - a.rgba[p];
    green_change += std::abs(b.rgba[p + 1] - a.rgba[p + 1]);
  }
  EXPECT_GT(red_gain, 20L * 255);  // the cubes turned red ...
  EXPECT_LE(green_change, red_gain / 20);  // ... and nothing else changed much
}

TEST(Render, MissingTextureShowsCheckerAndWarnsOnce) {
  // A quad facing the camera (+Z) with two materials mapping the same missing file.
  auto s = std::make_shared<Scene>();
  s->axes = Axes::kGL;
  Mesh m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.normals.assign(4, Vec3(0, 0, 1));
  m.uvs = {{{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.submeshes = {{0, 0, 3}, {1, 3, 3}};
  for (const Vec3& p : m.positions) m.bounds.add(p);
  s->meshes.push_back(m);
  for (int i = 0; i < 2; ++i) {
    Material mat;
    mat.name = "m" + std::to_string(i);
    mat.diffuse = Vec3(0.8f);
    TextureMap map;
    map.kind = asekit::MapKind::kDiffuse;
    map.path = "/nonexistent/asekit/missing_texture.png";
    mat.maps.push_back(map);
    s->materials.push_back(mat);
  }
  s->top_level_materials = 2;
  Node n;
  n.name = "Quad";
  n.kind = NodeKind::kMesh;
  n.mesh = 0;
  s->nodes.push_back(n);
  s->order = {0};
  s->roots = {0};
  Diagnostics d;
  RenderOptions o = small();
  o.yaw = 0.f;
  o.pitch = 0.f;
  auto r = make_renderer(s, o, &d);
  ASSERT_TRUE(r);
  ASSERT_EQ(d.warning_count(), 1u);
  EXPECT_NE(d.entries()[0].message.find("missing_texture.png"), std::string::npos);
  EXPECT_EQ(r->gpu().missing_textures().size(), 1u);
  EXPECT_GT(checker_pixels(r->render(0.0)), 1000);
}

TEST(Render, FileCameraIsUsableAndUnknownNameFails) {
  auto scene = load_scene(test::corpus("assimp/models/ASE/TargetCameraAnim.ase"));
  ASSERT_TRUE(scene);
  std::string cam;
  for (const Node& n : scene->nodes) {
    if (n.camera != kNone) cam = n.name;
  }
  ASSERT_FALSE(cam.empty());
  RenderOptions o = small();
  o.camera = cam;
  auto r = make_renderer(scene, o);
  ASSERT_TRUE(r);
  const Image a = r->render(r->start_s());
  const Image b = r->render(r->end_s());
  EXPECT_GT(compare_golden(a, b).differing, 50u);  // the camera moves
  o.camera = "no such camera";
  Diagnostics d;
  std::string err;
  EXPECT_FALSE(HeadlessRenderer::create(scene, o, d, &err));
  EXPECT_NE(err.find("no camera named"), std::string::npos);
}

TEST(Render, OverlaysDraw) {
  auto scene = load_scene(test::source("samples/desk_lamp.ase"));
  ASSERT_TRUE(scene);
  RenderOptions o = small();
  const Image plain = make_renderer(scene, o)->render(0.0);
  o.overlays.axes = o.overlays.bounds = o.overlays.normals = true;
  o.overlays.selected = scene->find_node("Arm");
  EXPECT_GT(compare_golden(plain, make_renderer(scene, o)->render(0.0)).differing, 100u);
}

TEST(Render, ManyInstancesShareOneSceneGpu) {
  auto scene = load_scene(test::source("samples/desk_lamp.ase"));
  ASSERT_TRUE(scene);
  std::string err;
  auto ctx = create_headless_context({kW, kH, 0}, &err);
  ASSERT_TRUE(ctx) << err;
  auto renderer = Renderer::create(&err);
  ASSERT_TRUE(renderer) << err;
  Diagnostics d;
  auto gpu = SceneGpu::create(*scene, d);
  const Clip* clip = scene->animation.clips.empty() ? nullptr : &scene->animation.clips[0];
  const auto bindings = anim::PoseBindings::build(*scene, clip);
  const std::size_t n = scene->nodes.size();
  std::vector<std::vector<Mat4>> locals(3, std::vector<Mat4>(n)), worlds(3, std::vector<Mat4>(n));
  std::vector<DrawInstance> inst(3);
  Bounds box;
  for (int i = 0; i < 3; ++i) {
    anim::PoseJob job{scene.get(), clip, &bindings, 0.4 * i, {}, locals[i], worlds[i]};
    ASSERT_TRUE(job.Run());
    inst[i].model = gpu.get();
    inst[i].worlds = worlds[i];
    inst[i].placement = glm::translate(Mat4(1.f), Vec3(static_cast<float>(i - 1) * 40.f, 0.f, 0.f));
  }
  FrameSettings fs;
  OrbitCamera cam;
  box.add(Vec3(-70, 0, -20));
  box.add(Vec3(70, 60, 20));
  cam.frame(box, static_cast<float>(kW) / kH);
  fs.camera = cam.view_camera(box);
  fs.scene_box = box;
  renderer->render(*ctx, fs, inst);
  EXPECT_GE(renderer->stats().draw_calls, 3u * 5u);
  EXPECT_GT(renderer->stats().triangles, 0u);
  const Image img = ctx->read_pixels();
  EXPECT_GT(count_not_background(img, 51, 56, 64), 500);
  renderer.reset();
  gpu.reset();
}
