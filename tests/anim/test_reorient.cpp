// asekit/scene/reorient.h: rotating a Scene's content. Checked through the
// animation pipeline, which the rotation does not touch: at every sampled time
// the rotated scene's pose must be R · the original pose (worlds and skinned
// vertices), and tiny_4anim.x (stored Z-up) must stand with --up z: its head
// above its feet along +Y.
#include <gtest/gtest.h>

#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/import/load.h"
#include "asekit/scene/reorient.h"
#include "test_paths.h"

using namespace asekit;

namespace {

constexpr float kTol = 1e-3f;  // relative to the model's size

bool load(const std::string& path, Axes axes, Scene& s) {
  Diagnostics d(path);
  ImportOptions o;
  o.axes = axes;
  o.model_path = path;
  return load_model_file(path, o, s, d);
}

std::vector<Mat4> pose(const Scene& s, double t) {
  const Clip* clip = s.animation.clips.empty() ? nullptr : &s.animation.clips.front();
  const anim::PoseBindings b = anim::PoseBindings::build(s, clip);
  std::vector<std::uint32_t> cache(b.cache_size());
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  anim::PoseJob job{&s, clip, &b, t, cache, locals, worlds};
  EXPECT_TRUE(job.Run());
  return worlds;
}

float max_diff(const Mat4& a, const Mat4& b) {
  float d = 0.f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

TEST(Reorient, RotationBetween) {
  const Mat4 r = rotation_between(Vec3(0, 0, -2), Vec3(0, 3, 0));
  EXPECT_LT(glm::length(Vec3(r * Vec4(0, 0, -1, 0)) - Vec3(0, 1, 0)), 1e-6f);
  EXPECT_NEAR(glm::determinant(glm::mat3(r)), 1.f, 1e-6f);
  const Mat4 h = rotation_between(Vec3(0, 1, 0), Vec3(0, -1, 0));
  EXPECT_LT(glm::length(Vec3(h * Vec4(0, 1, 0, 0)) - Vec3(0, -1, 0)), 1e-6f);
  EXPECT_EQ(rotation_between(Vec3(1, 0, 0), Vec3(2, 0, 0)), Mat4(1.f));
  EXPECT_EQ(rotation_between(Vec3(0), Vec3(1, 0, 0)), Mat4(1.f));
  EXPECT_EQ(parse_up_axis("Z"), UpAxis::kZ);
  EXPECT_FALSE(parse_up_axis("x").has_value());
}

TEST(Reorient, RefusesAnImproperMatrix) {
  Scene s;
  s.nodes.resize(1);
  s.roots = {0};
  s.order = {0};
  const Mat4 mirror = glm::scale(Mat4(1.f), Vec3(-1.f, 1.f, 1.f));
  EXPECT_FALSE(rotate_scene(s, mirror));
  EXPECT_EQ(s.nodes[0].world, Mat4(1.f));
}

void expect_pose_rotated(const std::string& path, Axes axes, Axes file_axes, UpAxis up) {
  Scene a, b;
  ASSERT_TRUE(load(path, axes, a)) << path;
  ASSERT_TRUE(load(path, axes, b));
  const Mat4 r = reorient_up(b, file_axes, up);
  ASSERT_NE(r, Mat4(1.f));
  const Bounds box = a.world_bounds();
  const float size = box.empty() ? 1.f : glm::length(box.max - box.min);
  const Clip* clip = a.animation.clips.empty() ? nullptr : &a.animation.clips.front();
  for (int k = 0; k <= 4; ++k) {
    const double t = clip ? clip->start_s + (clip->end_s - clip->start_s) * k / 4.0 : 0.0;
    const auto wa = pose(a, t), wb = pose(b, t);
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      EXPECT_LT(max_diff(r * wa[i], wb[i]), kTol * std::max(1.f, size)) << a.nodes[i].name << " at " << t;
    }
    for (std::size_t s = 0; s < a.skins.size(); ++s) {
      const Mesh& m = a.meshes[static_cast<std::size_t>(a.skins[s].mesh)];
      std::vector<Vec3> pa(m.positions.size()), pb(m.positions.size());
      ASSERT_TRUE(anim::skin_mesh(a, a.skins[s], wa, pa));
      ASSERT_TRUE(anim::skin_mesh(b, b.skins[s], wb, pb));
      float worst = 0.f;
      for (std::size_t v = 0; v < pa.size(); ++v) worst = std::max(worst, glm::length(Vec3(r * Vec4(pa[v], 1.f)) - pb[v]));
      EXPECT_LT(worst, kTol * size) << "skin " << s << " at " << t;
    }
  }
}

TEST(Reorient, Tiny4AnimStandsUpWithUpZ) {
  const std::string path = test::corpus("directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x");
  Scene before, after;
  if (!std::filesystem::exists(path)) ASEKIT_SKIP_UNLESS_CI("corpus file missing: " + path);
  ASSERT_TRUE(load(path, Axes::kGL, before)) << path;
  ASSERT_TRUE(load(path, Axes::kGL, after));
  reorient_up(after, Axes::kD3D, UpAxis::kZ);
  const std::int32_t head = after.find_node("Bip01_Head"), foot = after.find_node("Bip01_L_Foot");
  ASSERT_NE(head, kNone);
  ASSERT_NE(foot, kNone);
  const auto wb = pose(before, 0.0), wa = pose(after, 0.0);
  const Vec3 hb(wb[static_cast<std::size_t>(head)][3]), fb(wb[static_cast<std::size_t>(foot)][3]);
  const Vec3 ha(wa[static_cast<std::size_t>(head)][3]), fa(wa[static_cast<std::size_t>(foot)][3]);
  const float height = glm::length(ha - fa);
  // Before: lying down (head and feet at about the same height); after: the
  // head is above the feet by most of the body's length.
  EXPECT_LT(std::abs(hb.y - fb.y), 0.3f * height);
  EXPECT_GT(ha.y - fa.y, 0.8f * height);
}

TEST(Reorient, PoseIsTheRotatedPose) {
  const std::string tiny = test::corpus("directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x");
  if (!std::filesystem::exists(tiny)) ASEKIT_SKIP_UNLESS_CI("corpus file missing: " + tiny);
  expect_pose_rotated(tiny, Axes::kGL, Axes::kD3D, UpAxis::kZ);
  expect_pose_rotated(tiny, Axes::kD3D, Axes::kD3D, UpAxis::kZ);
  expect_pose_rotated(tiny, Axes::kMax, Axes::kD3D, UpAxis::kZ);
  // An ASE file (Max, Z up) read as if stored Y-up: animated root tracks.
  expect_pose_rotated(test::source("samples/desk_lamp.ase"), Axes::kGL, Axes::kMax, UpAxis::kY);
  expect_pose_rotated(test::source("samples/desk_lamp.ase"), Axes::kMax, Axes::kMax, UpAxis::kY);
}

}  // namespace
