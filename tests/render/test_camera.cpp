// Camera math without a GL context: framing into a part of the window
// (OrbitCamera::frame_in), projection / picking rays, and the framing rule of
// issue 15 over the corpus: the auto camera keeps every posed vertex of the
// first clip inside the uncovered viewport. The vertices are posed here from
// the formulas of asekit/scene/scene.h (rigid: world · v; skinned:
// Σ w · world[joint] · offset · v), not with the bounds code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/render/camera.h"
#include "asekit/render/picking.h"
#include "asekit/import/load.h"
#include "test_paths.h"

using namespace asekit;
using namespace asekit::render;

namespace {

constexpr float kPixelTolerance = 1.0f;

Bounds box_of(Vec3 lo, Vec3 hi) {
  Bounds b;
  b.add(lo);
  b.add(hi);
  return b;
}

Vec3 corner(const Bounds& b, int i) {
  return Vec3((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
}

TEST(FrameIn, CornersInsideTheRectAndTouchingIt) {
  const float w = 1280.f, h = 720.f;
  const ScreenRect free{330.f, 60.f, 1280.f, 624.f};
  const float margin = 0.05f;
  const ScreenRect inner{free.x0 + 950.f * margin, free.y0 + 564.f * margin, free.x1 - 950.f * margin,
                         free.y1 - 564.f * margin};
  for (const Bounds& b : {box_of(Vec3(-1.f, 0.f, -0.5f), Vec3(1.f, 4.f, 0.5f)),
                          box_of(Vec3(10.f, -3.f, 2.f), Vec3(30.f, -1.f, 2.5f)),
                          // tiny.x's animated box
                          box_of(Vec3(-93.1f, -262.6f, -206.3f), Vec3(93.9f, 253.8f, 152.4f))}) {
    for (float yaw : {0.f, 0.6f, 2.5f}) {
      OrbitCamera cam;
      cam.yaw = yaw;
      cam.pitch = 0.35f;
      cam.frame_in(b, w, h, free, margin);
      const ViewCamera vc = cam.view_camera(b);
      float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
      for (int i = 0; i < 8; ++i) {
        const Vec3 p = project_to_image(vc, w, h, corner(b, i));
        ASSERT_GT(p.z, vc.near_clip);
        EXPECT_TRUE(inner.contains(p.x, p.y, 0.05f)) << p.x << "," << p.y;
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
      }
      // The least distance: one axis fills the inner rect, the other is centred.
      const bool fills_x = std::abs(x0 - inner.x0) < 0.5f && std::abs(x1 - inner.x1) < 0.5f;
      const bool fills_y = std::abs(y0 - inner.y0) < 0.5f && std::abs(y1 - inner.y1) < 0.5f;
      EXPECT_TRUE(fills_x || fills_y) << x0 << " " << y0 << " " << x1 << " " << y1;
      EXPECT_NEAR(x0 + x1, inner.x0 + inner.x1, fills_x ? 0.5f : 1.0f);
      EXPECT_NEAR(y0 + y1, inner.y0 + inner.y1, fills_y ? 0.5f : 1.0f);
    }
  }
}

TEST(FrameIn, EmptyBoxOrRectFallsBackToFrame) {
  OrbitCamera cam;
  cam.frame_in(Bounds{}, 640.f, 480.f, ScreenRect{0.f, 0.f, 640.f, 480.f});
  EXPECT_EQ(cam.distance, 5.f);
  cam.frame_in(box_of(Vec3(0.f), Vec3(1.f)), 640.f, 480.f, ScreenRect{100.f, 100.f, 100.f, 50.f});
  EXPECT_NEAR(cam.target.x, 0.5f, 1e-6f);
}

TEST(ImageRay, PassesThroughTheProjectedPoint) {
  OrbitCamera cam;
  cam.target = Vec3(1.f, 2.f, 3.f);
  cam.distance = 7.f;
  cam.yaw = 0.9f;
  cam.pitch = -0.3f;
  const ViewCamera vc = cam.view_camera(box_of(Vec3(0.f), Vec3(4.f)));
  for (const Vec3 p : {Vec3(0.5f, 1.f, 2.f), Vec3(3.f, 3.f, 4.f), Vec3(1.f, 2.f, 3.f)}) {
    const Vec3 s = project_to_image(vc, 800.f, 600.f, p);
    const Ray r = image_ray(vc, 800.f, 600.f, s.x, s.y);
    const Vec3 q = r.origin + r.dir * glm::dot(p - r.origin, r.dir);
    EXPECT_LT(glm::length(q - p), 1e-4f * glm::length(p - r.origin));
  }
  const Vec3 centre = project_to_image(vc, 800.f, 600.f, cam.target);
  EXPECT_NEAR(centre.x, 400.f, 1e-3f);
  EXPECT_NEAR(centre.y, 300.f, 1e-3f);
  EXPECT_NEAR(centre.z, 7.f, 1e-4f);
}

TEST(Picking, SegmentAndTriangleMath) {
  EXPECT_FLOAT_EQ(point_segment_distance(Vec2(5, 3), Vec2(0, 0), Vec2(10, 0)), 3.f);
  EXPECT_FLOAT_EQ(point_segment_distance(Vec2(-3, 4), Vec2(0, 0), Vec2(10, 0)), 5.f);  // past the end
  EXPECT_FLOAT_EQ(point_segment_distance(Vec2(1, 1), Vec2(1, 2), Vec2(1, 2)), 1.f);    // a point
  Ray r;
  r.origin = Vec3(0.25f, 0.25f, 5.f);
  r.dir = Vec3(0.f, 0.f, -1.f);
  float t = 0, u = 0, v = 0;
  ASSERT_TRUE(ray_triangle(r, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1), t, u, v));
  EXPECT_FLOAT_EQ(t, 4.f);
  EXPECT_FLOAT_EQ(u, 0.25f);
  EXPECT_FLOAT_EQ(v, 0.25f);
  r.origin = Vec3(0.75f, 0.75f, 5.f);  // outside (u + v > 1)
  EXPECT_FALSE(ray_triangle(r, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1), t, u, v));
  r.origin = Vec3(0.25f, 0.25f, 0.f);  // the triangle is behind
  EXPECT_FALSE(ray_triangle(r, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1), t, u, v));
}

// Two joints along +Y and a skinned quad: its lower half weighted to the
// first joint, its upper half to the second; plus a rigid triangle far right.
Scene pick_scene() {
  Scene s;
  s.axes = Axes::kGL;
  auto node = [&](const char* name, std::int32_t parent, Vec3 at) {
    Node n;
    n.name = name;
    n.parent = parent;
    n.world = glm::translate(Mat4(1.f), at);
    s.nodes.push_back(n);
  };
  node("Hips", kNone, Vec3(0, 0, 0));
  node("Chest", 0, Vec3(0, 2, 0));
  node("SkinMesh", kNone, Vec3(0));
  node("Box", kNone, Vec3(5, 0, 0));
  Mesh quad;
  quad.positions = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(1, 3, 0), Vec3(-1, 3, 0)};
  quad.indices = {0, 1, 2, 0, 2, 3, 3, 2, 4, 3, 4, 5};
  quad.skin = 0;
  Mesh tri;
  tri.positions = {Vec3(-0.5f, 0, 0), Vec3(0.5f, 0, 0), Vec3(0, 1, 0)};
  tri.indices = {0, 1, 2};
  s.meshes = {quad, tri};
  s.nodes[2].mesh = 0;
  s.nodes[3].mesh = 1;
  Skin sk;
  sk.mesh = 0;
  sk.joints = {0, 1};
  sk.offsets = {Mat4(1.f), glm::translate(Mat4(1.f), Vec3(0, -2, 0))};
  for (std::size_t v = 0; v < quad.positions.size(); ++v) {
    const bool upper = quad.positions[v].y > 1.5f;
    sk.joint_indices.push_back({static_cast<std::uint16_t>(upper ? 1 : 0), 0, 0, 0});
    sk.joint_weights.push_back(Vec4(1, 0, 0, 0));
  }
  s.skins = {sk};
  return s;
}

TEST(Picking, MeshSkeletonAndNodeBounds) {
  const Scene s = pick_scene();
  std::vector<Mat4> worlds;
  for (const Node& n : s.nodes) worlds.push_back(n.world);
  OrbitCamera cam;
  cam.yaw = 0.f, cam.pitch = 0.f;
  cam.target = Vec3(2.f, 1.5f, 0.f);
  cam.distance = 12.f;
  const float w = 800.f, h = 600.f;
  const ViewCamera vc = cam.view_camera(box_of(Vec3(-1, 0, 0), Vec3(6, 3, 0)));
  auto at = [&](Vec3 p) { return project_to_image(vc, w, h, p); };
  // The mesh: the upper part belongs to Chest, the lower to Hips, the triangle to Box.
  Vec3 p = at(Vec3(0.2f, 2.6f, 0.f));
  EXPECT_EQ(pick_node(s, worlds, vc, w, h, p.x, p.y, false).node, 1);
  p = at(Vec3(0.2f, 0.4f, 0.f));
  Pick k = pick_node(s, worlds, vc, w, h, p.x, p.y, false);
  EXPECT_EQ(k.node, 0);
  EXPECT_EQ(k.source, PickSource::kMesh);
  p = at(Vec3(5.f, 0.3f, 0.f));
  EXPECT_EQ(pick_node(s, worlds, vc, w, h, p.x, p.y, false).node, 3);
  p = at(Vec3(3.f, 2.5f, 0.f));
  EXPECT_EQ(pick_node(s, worlds, vc, w, h, p.x, p.y, false).node, kNone);
  // The skeleton (when drawn) first: the joint, then the bone Hips → Chest (Hips's).
  p = at(Vec3(0.f, 2.f, 0.f));
  k = pick_node(s, worlds, vc, w, h, p.x + 2.f, p.y, true);
  EXPECT_EQ(k.node, 1);
  EXPECT_EQ(k.source, PickSource::kJoint);
  p = at(Vec3(0.f, 1.1f, 0.f));
  k = pick_node(s, worlds, vc, w, h, p.x + 3.f, p.y, true);
  EXPECT_EQ(k.node, 0);
  EXPECT_EQ(k.source, PickSource::kBone);
  // Bad input: short spans pick nothing.
  EXPECT_EQ(pick_node(s, std::span<const Mat4>(worlds.data(), 1), vc, w, h, p.x, p.y, true).node, kNone);
  // Frame selected: Chest's box holds its joint and the vertices it moves.
  const Bounds b = node_bounds(s, worlds, 1);
  EXPECT_NEAR(b.min.y, 2.f, 1e-5f);
  EXPECT_NEAR(b.max.y, 3.f, 1e-5f);
  EXPECT_NEAR(b.min.x, -1.f, 1e-5f);
  EXPECT_TRUE(node_bounds(s, worlds, 99).empty());
}

bool is_model_name(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".ase" || e == ".x" || e == ".gltf" || e == ".glb";
}

// Every vertex as drawn at this pose, from scene.h's formulas.
void posed_vertices(const Scene& s, std::span<const Mat4> worlds, std::vector<Vec3>& out) {
  out.clear();
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    if (s.nodes[i].mesh == kNone) continue;
    const Mesh& m = s.meshes[static_cast<std::size_t>(s.nodes[i].mesh)];
    if (m.skin != kNone) {
      const Skin& sk = s.skins[static_cast<std::size_t>(m.skin)];
      for (std::size_t v = 0; v < m.positions.size(); ++v) {
        Vec3 sum(0.f);
        for (int k = 0; k < 4; ++k) {
          const float wgt = sk.joint_weights[v][k];
          if (wgt == 0.f) continue;
          const std::uint16_t j = sk.joint_indices[v][k];
          const Mat4 jm = sk.joints[j] == kNone ? Mat4(1.f) : worlds[static_cast<std::size_t>(sk.joints[j])];
          sum += wgt * Vec3(jm * sk.offsets[j] * Vec4(m.positions[v], 1.f));
        }
        out.push_back(sum);
      }
      continue;
    }
    for (const Vec3& p : m.positions) out.push_back(Vec3(worlds[i] * Vec4(p, 1.f)));
    for (const Mesh::Snapshot& snap : m.snapshots) {
      for (const Vec3& p : snap.positions) out.push_back(Vec3(worlds[i] * Vec4(p, 1.f)));
    }
  }
}

// The corpus (../shared/corpus) holds 50 model files (.ase, .x, .gltf, .glb):
// one holds no vertex to frame (StateManager/Media/scene.x) and two are
// empty (assimp/models/invalid/empty.ase, empty.x).
constexpr std::size_t kCorpusModelFiles = 50;
constexpr int kCorpusModelsWithNothingToFrame = 1;
constexpr int kCorpusEmptyModels = 2;

TEST(FramingRule, CorpusModelsStayInsideTheUncoveredViewport) {
  const std::filesystem::path root = test::corpus("");
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) ASEKIT_SKIP_UNLESS_CI("corpus not found at " + root.string());
  std::vector<std::filesystem::path> files;
  for (auto it = std::filesystem::recursive_directory_iterator(root, ec); !ec && it != decltype(it){};
       it.increment(ec)) {
    if (it->is_regular_file() && is_model_name(it->path())) files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  // The viewer's default window with its panels (Scene panel left, stats and
  // menu on top, timeline below), and a small window as the tests use.
  struct Window {
    float w, h;
    ScreenRect free;
  };
  const Window windows[] = {{1280.f, 720.f, {330.f, 58.f, 1280.f, 624.f}}, {640.f, 480.f, {330.f, 58.f, 640.f, 384.f}}};
  // Every model file is framed, holds nothing to frame (no mesh, or no
  // vertex), or is empty, which must be refused: a file that fails to load
  // fails the test instead of dropping out.
  int checked = 0, nothing_to_frame = 0, empty = 0;
  for (const auto& path : files) {
    Scene s;
    Diagnostics d(path.string());
    ImportOptions o;
    o.axes = Axes::kGL;
    o.model_path = path.string();
    const bool loaded = load_model_file(path.string(), o, s, d);
    if (std::filesystem::file_size(path, ec) == 0) {
      EXPECT_FALSE(loaded) << path << " is empty, yet loads";
      ++empty;
      continue;
    }
    if (!loaded) {
      ADD_FAILURE() << path << " does not load";
      continue;
    }
    const Clip* clip = s.animation.clips.empty() ? nullptr : &s.animation.clips.front();
    const Bounds bounds = s.meshes.empty() ? Bounds{} : animated_bounds(s, clip);
    if (bounds.empty()) {
      std::printf("nothing to frame in %s\n", path.string().c_str());
      ++nothing_to_frame;
      continue;
    }
    const anim::PoseBindings bind = anim::PoseBindings::build(s, clip);
    std::vector<std::uint32_t> cache(bind.cache_size());
    std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
    std::vector<Vec3> verts;
    const double fps = s.time.frames_per_second > 0 ? s.time.frames_per_second : 30.0;
    const int frames = clip ? std::max(1, static_cast<int>((clip->end_s - clip->start_s) * fps + 0.5)) : 0;
    const int step = std::max(1, frames / 60);  // every frame, at most ~60 of them
    for (const Window& win : windows) {
      OrbitCamera cam;
      cam.frame_in(bounds, win.w, win.h, win.free);
      const ViewCamera vc = cam.view_camera(bounds);
      int outside = 0;
      Vec3 worst(0.f);
      for (int f = 0; f <= frames; f += step) {
        const double t = clip ? std::min(clip->end_s, clip->start_s + f / fps) : 0.0;
        anim::PoseJob job{&s, clip, &bind, t, cache, locals, worlds};
        if (!job.Run()) {
          for (std::size_t k = 0; k < s.nodes.size(); ++k) worlds[k] = s.nodes[k].world;
        }
        posed_vertices(s, worlds, verts);
        for (const Vec3& v : verts) {
          if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) continue;
          const Vec3 p = project_to_image(vc, win.w, win.h, v);
          if (p.z <= 0.f || !win.free.contains(p.x, p.y, kPixelTolerance)) {
            if (++outside == 1) worst = p;
          }
        }
      }
      EXPECT_EQ(outside, 0) << path << " in " << win.w << "x" << win.h << ": e.g. a vertex at pixel " << worst.x
                            << "," << worst.y << " (depth " << worst.z << ")";
    }
    ++checked;
  }
  EXPECT_EQ(checked + nothing_to_frame + empty, static_cast<int>(files.size())) << "corpus model files under " << root;
  EXPECT_GE(files.size(), kCorpusModelFiles) << "corpus model files under " << root;
  EXPECT_LE(nothing_to_frame, kCorpusModelsWithNothingToFrame);
  EXPECT_LE(empty, kCorpusEmptyModels);
  std::printf("framed %d corpus models (%d with nothing to frame, %d empty)\n", checked, nothing_to_frame, empty);
}

}  // namespace
