// CPU skinning jobs: validation, against a double-precision reference, and the
// fixture's bind pose.
#include <gtest/gtest.h>

#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/import/import_x.h"
#include "x_test_util.h"

namespace asekit::test {
namespace {

constexpr float kSkinTol = 1e-5f;

TEST(Skinning, JobsValidateTheirInputs) {
  Skin skin;
  skin.joints = {0};
  skin.offsets = {Mat4(1.f)};
  std::vector<Mat4> worlds(1, Mat4(1.f)), palette(1);
  anim::SkinPaletteJob pj{&skin, worlds, palette, {}};
  EXPECT_TRUE(pj.Validate());
  anim::SkinPaletteJob no_skin{nullptr, worlds, palette, {}};
  EXPECT_FALSE(no_skin.Run());
  anim::SkinPaletteJob short_worlds{&skin, {}, palette, {}};
  EXPECT_FALSE(short_worlds.Validate());
  std::vector<Vec3> pos(3, Vec3(1.f)), out(3);
  std::vector<std::array<std::uint16_t, 4>> ji(3, {0, 0, 0, 0});
  std::vector<Vec4> jw(3, Vec4(1, 0, 0, 0));
  anim::SkinningJob ok{palette, {}, ji, jw, pos, {}, out, {}};
  EXPECT_TRUE(ok.Validate());
  anim::SkinningJob short_out{palette, {}, ji, jw, pos, {}, std::span<Vec3>(out).first(2), {}};
  EXPECT_FALSE(short_out.Run());
  anim::SkinningJob normals_without_output{palette, {}, ji, jw, pos, pos, out, {}};
  EXPECT_FALSE(normals_without_output.Validate());
  anim::SkinningJob empty_palette{{}, {}, ji, jw, pos, {}, out, {}};
  EXPECT_FALSE(empty_palette.Validate());
}

TEST(Skinning, MatchesAReferenceBlend) {
  // Three joints with rotation, scale and translation; 4-way weights.
  std::vector<Mat4> palette = {glm::rotate(Mat4(1.f), 0.7f, Vec3(0, 0, 1)),
                               glm::translate(Mat4(1.f), Vec3(1, 2, 3)) * glm::scale(Mat4(1.f), Vec3(2.f)),
                               glm::rotate(glm::translate(Mat4(1.f), Vec3(-1, 0, 0)), 1.1f, Vec3(1, 0, 0))};
  std::vector<Vec3> pos = {{1, 2, 3}, {-1, 0.5f, 2}, {0, 0, 0}};
  std::vector<Vec3> nrm = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  std::vector<std::array<std::uint16_t, 4>> ji = {{0, 1, 2, 0}, {2, 2, 1, 0}, {1, 0, 0, 7}};
  std::vector<Vec4> jw = {{0.5f, 0.25f, 0.25f, 0.f}, {0.4f, 0.3f, 0.2f, 0.1f}, {1.f, 0.f, 0.f, 0.f}};
  std::vector<Vec3> out(3), out_n(3);
  anim::SkinningJob job{palette, {}, ji, jw, pos, nrm, out, out_n};
  ASSERT_TRUE(job.Run());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    glm::dvec3 ref(0.0);
    for (int k = 0; k < 4; ++k) {
      const std::uint16_t j = ji[i][k] < palette.size() ? ji[i][k] : 0;  // the documented clamp
      ref += double(jw[i][k]) * glm::dvec3(glm::dmat4(palette[j]) * glm::dvec4(glm::dvec3(pos[i]), 1.0));
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[i][c], ref[c], kSkinTol * 10);
    EXPECT_NEAR(glm::length(out_n[i]), 1.f, kSkinTol);
  }
}

TEST(Skinning, FixtureBindPoseReturnsTheMeshAndAnimationMovesIt) {
  Scene s;
  Diagnostics d("fixture");
  ASSERT_TRUE(load_x_file(fixture("x/skinned_quad.x"), {}, s, d));
  ASSERT_EQ(s.skins.size(), 1u);
  const Skin& skin = s.skins[0];
  const Mesh& mesh = s.meshes[skin.mesh];
  EXPECT_EQ(skin.joints.size(), 2u);  // "bone2" matched "Bone2" case-insensitively
  EXPECT_EQ(s.nodes[skin.joints[1]].name, "Bone2");
  EXPECT_EQ(s.nodes[skin.joints[1]].kind, NodeKind::kBone);
  for (std::size_t r = 0; r < mesh.positions.size(); ++r) {
    const Vec4 w = skin.joint_weights[r];
    EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.f, kSkinTol);
  }
  auto b = anim::PoseBindings::build(s, nullptr);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size()), palette(skin.joints.size());
  anim::PoseJob pose{&s, nullptr, &b, 0.0, {}, locals, worlds};
  ASSERT_TRUE(pose.Run());
  EXPECT_LT(anim::bind_pose_residual(skin, worlds), 1e-6f);
  anim::SkinPaletteJob pj{&skin, worlds, palette, {}};
  ASSERT_TRUE(pj.Run());
  std::vector<Vec3> out(mesh.positions.size());
  anim::SkinningJob sj{palette, {}, skin.joint_indices, skin.joint_weights, mesh.positions, {}, out, {}};
  ASSERT_TRUE(sj.Run());
  for (std::size_t r = 0; r < out.size(); ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[r][c], mesh.positions[r][c], kSkinTol);
  // At t = 1 s (tick 100) Bone1 is turned and raised: the vertices it holds move.
  ASSERT_EQ(s.animation.clips.size(), 2u);
  EXPECT_EQ(s.animation.clips[0].name, "Wave");
  EXPECT_EQ(s.animation.clips[1].name, "clip1");
  auto b1 = anim::PoseBindings::build(s, &s.animation.clips[0]);
  anim::PoseJob p1{&s, &s.animation.clips[0], &b1, 1.0, {}, locals, worlds};
  ASSERT_TRUE(p1.Run());
  ASSERT_TRUE(pj.Run());
  ASSERT_TRUE(sj.Run());
  float moved = 0.f;
  for (std::size_t r = 0; r < out.size(); ++r) moved = std::max(moved, glm::length(out[r] - mesh.positions[r]));
  EXPECT_GT(moved, 0.5f);
}

}  // namespace
}  // namespace asekit::test

namespace asekit::test {
namespace {

TEST(Skinning, SkinMeshConvenienceMatchesTheJobs) {
  Scene s;
  Diagnostics d("fixture");
  ASSERT_TRUE(load_x_file(fixture("x/skinned_quad.x"), {}, s, d));
  const Skin& skin = s.skins[0];
  const Mesh& mesh = s.meshes[skin.mesh];
  auto b = anim::PoseBindings::build(s, &s.animation.clips[0]);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  anim::PoseJob pose{&s, &s.animation.clips[0], &b, 0.7, {}, locals, worlds};
  ASSERT_TRUE(pose.Run());
  std::vector<Vec3> a(mesh.positions.size()), an(mesh.positions.size()), ref(mesh.positions.size());
  ASSERT_TRUE(anim::skin_mesh(s, skin, worlds, a, an));
  std::vector<Mat4> palette(skin.joints.size());
  ASSERT_TRUE((anim::SkinPaletteJob{&skin, worlds, palette, {}}.Run()));
  ASSERT_TRUE((anim::SkinningJob{palette, {}, skin.joint_indices, skin.joint_weights, mesh.positions, {}, ref, {}}.Run()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(glm::length(a[i] - ref[i]), 0.f, kSkinTol);
    EXPECT_NEAR(glm::length(an[i]), 1.f, kSkinTol);
  }
  std::vector<Vec3> too_short(1);
  EXPECT_FALSE(anim::skin_mesh(s, skin, worlds, too_short));
}

}  // namespace
}  // namespace asekit::test
