// No allocation per Animator update: global operator new is counted in this
// executable (its own, so the other tests keep the ordinary allocator).
#include <gtest/gtest.h>

#include <memory>

#include "anim_scenes.h"
#include "asekit/anim/animator.h"
#include "asekit/import/load.h"
#include "support/counting_alloc.h"
#include "test_paths.h"

namespace asekit::anim {
namespace {

void exercise(Animator& a, std::size_t clips, std::span<const float> mask) {
  for (int k = 0; k < 300; ++k) {
    a.update(0.013 * (1 + k % 5));
    if (k % 60 == 10) a.transition_to((k / 60) % clips, 0.2);
    if (k % 90 == 30) a.set_layer(0, (k / 90) % clips, mask, 0.7f, k % 180 == 30);
    if (k == 200) a.play(0, 0.5);
  }
}

TEST(AnimatorAlloc, NoAllocationPerUpdate) {
  auto set = ClipSet::from_scene(std::make_shared<const Scene>(test_scenes::blend_scene()));
  const std::int32_t include[] = {1};
  const std::vector<float> mask = mask_weights(set->model(), include);
  Animator a(set, 2);
  a.update(0.0);
  const std::size_t before = allocation_count();
  exercise(a, set->clips().size(), mask);
  EXPECT_EQ(allocation_count() - before, 0u);
}

TEST(AnimatorAlloc, NoAllocationPerUpdateOnTiny4Anim) {
  Scene s;
  Diagnostics d;
  ASSERT_TRUE(load_model_file(test::corpus("directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x"), {}, s, d));
  auto set = ClipSet::from_scene(std::make_shared<const Scene>(std::move(s)));
  const std::int32_t include[] = {set->model().find_node("Bip01_Spine1")};
  ASSERT_GE(include[0], 0);
  const std::vector<float> mask = mask_weights(set->model(), include);
  Animator a(set, 2);
  a.update(0.0);
  const std::size_t before = allocation_count();
  exercise(a, set->clips().size(), mask);
  EXPECT_EQ(allocation_count() - before, 0u);
  EXPECT_GT(before, 0u) << "the counter counts";
}

}  // namespace
}  // namespace asekit::anim
