// No allocation per Animator update: global operator new is counted in this
// executable (its own, so the other tests keep the ordinary allocator).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "anim_scenes.h"
#include "asekit/anim/animator.h"
#include "asekit/import/load.h"
#include "test_paths.h"

namespace {
std::atomic<std::size_t> g_allocations{0};

// Every replaceable form below goes through these two (out of line, so GCC sees
// no mismatched new / free pairs).
[[gnu::noinline]] void* counted_alloc(std::size_t n, std::size_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (n == 0) n = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align)
                                              : std::malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
[[gnu::noinline]] void counted_free(void* p) noexcept { std::free(p); }
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n, 0); }
void* operator new[](std::size_t n) { return counted_alloc(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a)); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): else
// their blocks would come from the default allocator and be freed here.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n, static_cast<std::size_t>(a));
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n, static_cast<std::size_t>(a));
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }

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
  const std::size_t before = g_allocations.load();
  exercise(a, set->clips().size(), mask);
  EXPECT_EQ(g_allocations.load() - before, 0u);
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
  const std::size_t before = g_allocations.load();
  exercise(a, set->clips().size(), mask);
  EXPECT_EQ(g_allocations.load() - before, 0u);
  EXPECT_GT(before, 0u) << "the counter counts";
}

}  // namespace
}  // namespace asekit::anim
