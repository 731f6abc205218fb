// anim::loop_mismatch against values computed by hand from the tracks of
// test_scenes::blend_scene (clip "a", linear keys at 0, 1, 2 s).
#include <gtest/gtest.h>

#include <cmath>

#include "anim_scenes.h"
#include "asekit/anim/loop_match.h"

using namespace asekit;

namespace {

constexpr float kTol = 1e-4f;

const anim::LoopMismatch* find(const std::vector<anim::LoopMismatch>& v, std::int32_t node) {
  for (const auto& m : v) {
    if (m.node == node) return &m;
  }
  return nullptr;
}

TEST(LoopMatch, HandComputedDifferences) {
  const Scene s = anim::test_scenes::blend_scene();
  const auto v = anim::loop_mismatch(s, &s.animation.clips[0]);
  ASSERT_EQ(v.size(), s.nodes.size());
  // Root: position (0,0,10) → (8,−2,10); rotation identity → 1.4 rad about Z.
  const auto* root = find(v, 0);
  ASSERT_NE(root, nullptr);
  EXPECT_NEAR(root->position_distance, std::sqrt(68.f), kTol);
  EXPECT_NEAR(root->rotation_angle, 1.4f, kTol);
  // Spine: 0.2 rad about X → 2.5 rad about (1,1,0)/√2; angle = 2·acos|q0·q2|.
  const float dot = std::cos(0.1f) * std::cos(1.25f) + std::sin(0.1f) * std::sin(1.25f) / std::sqrt(2.f);
  const auto* spine = find(v, 1);
  ASSERT_NE(spine, nullptr);
  EXPECT_NEAR(spine->rotation_angle, 2.f * std::acos(dot), kTol);
  EXPECT_NEAR(spine->position_distance, 0.f, kTol);
  // Arm: identity → −2 rad about Y; a scale track, which does not count.
  const auto* arm = find(v, 2);
  ASSERT_NE(arm, nullptr);
  EXPECT_NEAR(arm->rotation_angle, 2.f, kTol);
  // Mirror: only scale differs (rotation identity at both ends).
  EXPECT_NEAR(find(v, 4)->rotation_angle, 0.f, kTol);
  // Sorted worst first: Spine (2.36), Arm (2.0), Root (1.4).
  EXPECT_EQ(v[0].node, 1);
  EXPECT_EQ(v[1].node, 2);
  EXPECT_EQ(v[2].node, 0);
}

TEST(LoopMatch, NoClipIsEmpty) {
  const Scene s = anim::test_scenes::blend_scene();
  EXPECT_TRUE(anim::loop_mismatch(s, nullptr).empty());
}

}  // namespace
