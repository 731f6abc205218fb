// Animator: events against the pure event function, transitions, layers, threads.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "anim_scenes.h"
#include "asekit/anim/animator.h"
#include "asekit/anim/crowd.h"

namespace asekit::anim {
namespace {

constexpr float kRounding = 2e-5f;

void expect_mat_near(const Mat4& a, const Mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) ASSERT_NEAR(a[c][r], b[c][r], tol) << "m[" << c << "][" << r << "]";
}

// Clip "a" loops at speed 1.5 with events at its first frame, inside, and its last
// frame; clip "b" is one-shot with an event inside.
std::shared_ptr<const ClipSet> event_set() {
  auto model = std::make_shared<const Scene>(test_scenes::blend_scene());
  std::vector<ClipView> views(2);
  views[0].name = "a", views[0].source = 0, views[0].source_clip = 0, views[0].end_s = 2;
  views[0].speed = 1.5, views[0].event_times_s = {0.0, 0.5, 1.25, 2.0};
  views[1].name = "b", views[1].source = 0, views[1].source_clip = 1, views[1].end_s = 2, views[1].loop = false;
  views[1].event_times_s = {0.75};
  return ClipSet::create(model, {ClipSet::Source{model, {}}}, views, -1);
}

std::vector<Mat4> sampled_worlds(const ClipSet& set, std::size_t clip, double t) {
  std::vector<Mat4> l(set.node_count()), w(set.node_count());
  EXPECT_TRUE(set.sample(clip, t, l, w));
  return w;
}

TEST(Animator, EventsOverRandomUpdatesEqualThePureFunction) {
  auto set = event_set();
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> step(-0.2, 2.5);
  for (int run = 0; run < 50; ++run) {
    Animator a(set);
    const std::size_t clip = run % 2;
    const ClipView& v = set->clips()[clip];
    ASSERT_TRUE(a.play(clip, run % 3 == 0 ? 0.0 : 0.5));
    double t = a.time_s();
    bool starting = true;
    for (int k = 0; k < 40; ++k) {
      const double dt = k % 5 == 0 ? 0.0 : step(rng);
      a.update(dt);
      std::vector<FiredEvent> expect(64);
      const std::size_t n = fire_events(v.event_times_s, v.duration_s(), v.loop, t, dt * v.speed, starting, expect);
      starting = false;
      ASSERT_EQ(a.events().size(), n) << "run " << run << " update " << k;
      for (std::size_t e = 0; e < n; ++e) {
        EXPECT_EQ(a.events()[e].id, expect[e].id);
        EXPECT_EQ(a.events()[e].clip, static_cast<std::int32_t>(clip));
        EXPECT_NEAR(a.events()[e].after_s, expect[e].after_s / v.speed, 1e-12);
      }
      t = v.loop ? std::fmod(std::fmod(t + dt * v.speed, v.duration_s()) + v.duration_s(), v.duration_s())
                 : std::clamp(t + dt * v.speed, 0.0, v.duration_s());
      EXPECT_NEAR(a.time_s(), t, 1e-9);
    }
  }
}

TEST(Animator, TransitionStartsAsSourceEndsAsTarget) {
  auto set = event_set();
  Animator a(set);
  a.play(0, 0.2);
  a.update(0.1);  // clip a at 0.2 + 0.15
  ASSERT_TRUE(a.transition_to(1, 0.5));
  a.evaluate();
  const auto source = sampled_worlds(*set, 0, 0.35);
  for (std::size_t i = 0; i < source.size(); ++i) expect_mat_near(a.worlds()[i], source[i], kRounding);
  a.update(0.2);  // 40 % through: smoothstep(0.4) = 0.352
  EXPECT_NEAR(a.transition_weight(), 0.352f, 1e-6f);
  EXPECT_NEAR(a.time_s(), 0.35 + 0.3, 1e-9) << "the source keeps playing";
  EXPECT_NEAR(a.target_time_s(), 0.2, 1e-9) << "the target started at its first frame";
  a.update(0.3);  // the end
  EXPECT_FALSE(a.in_transition());
  EXPECT_EQ(a.clip(), 1);
  for (double dt : {0.0, 0.25, 0.4}) {
    a.update(dt);
    const auto target = sampled_worlds(*set, 1, a.time_s());
    for (std::size_t i = 0; i < target.size(); ++i) expect_mat_near(a.worlds()[i], target[i], kRounding);
  }
}

TEST(Animator, LayerOutsideMaskEqualsBase) {
  auto set = event_set();
  const Scene& m = set->model();
  const std::int32_t include[] = {m.find_node("Arm")};
  const std::vector<float> mask = mask_weights(m, include);
  Animator with(set), without(set);
  ASSERT_TRUE(with.set_layer(0, 1, mask, 1.f));
  EXPECT_FALSE(with.set_layer(9, 1, mask, 1.f));
  EXPECT_FALSE(with.set_layer(0, 1, std::vector<float>(2), 1.f));
  bool fired = false;
  for (double dt : {0.0, 0.3, 0.7}) {
    with.update(dt);
    without.update(dt);
    for (const AnimatorEvent& e : with.events()) fired = fired || (e.clip == 1 && e.id == 0);
    for (std::size_t i = 0; i < mask.size(); ++i)
      if (mask[i] == 0.f) {
        EXPECT_EQ(with.locals()[i], without.locals()[i]) << i;
      }
    // The Arm's local is the layer clip's.
    std::vector<Mat4> l(set->node_count()), w(set->node_count());
    ASSERT_TRUE(set->sample(1, with.layer_time_s(0), l, w));
    expect_mat_near(with.locals()[include[0]], l[include[0]], kRounding);
  }
  EXPECT_TRUE(fired) << "the layer's clip fires its events too";
}

// Animators of one ClipSet updated on several threads give what one thread gives.
TEST(Animator, ThreadsBesideEachOther) {
  auto set = event_set();
  constexpr int kAnimators = 8, kSteps = 200;
  std::vector<std::unique_ptr<Animator>> parallel, serial;
  for (int i = 0; i < kAnimators; ++i) {
    parallel.push_back(std::make_unique<Animator>(set));
    serial.push_back(std::make_unique<Animator>(set));
    for (auto* a : {parallel.back().get(), serial.back().get()}) {
      a->play(0, 0.1 * i);
      a->set_layer(0, 1, {}, 0.5f);
    }
  }
  const auto run = [&](Animator& a, int i) {
    for (int k = 0; k < kSteps; ++k) {
      a.update(0.01 * (1 + (i + k) % 3));
      if (k == 50) a.transition_to(1, 0.3);
    }
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < kAnimators; ++i) threads.emplace_back(run, std::ref(*parallel[i]), i);
  for (auto& t : threads) t.join();
  for (int i = 0; i < kAnimators; ++i) {
    run(*serial[i], i);
    for (std::size_t n = 0; n < set->node_count(); ++n) EXPECT_EQ(parallel[i]->worlds()[n], serial[i]->worlds()[n]);
  }
}

// CrowdUpdater's update equals updating one after another, frame after frame
// on the same pool; stagger spreads the clocks.
TEST(Crowd, ParallelUpdateEqualsSerial) {
  auto set = event_set();
  std::vector<Animator> parallel, serial;
  for (int i = 0; i < 100; ++i) parallel.emplace_back(set), serial.emplace_back(set);
  stagger(parallel, 0);
  stagger(serial, 0);
  EXPECT_NEAR(parallel[50].time_s(), 1.0, 1e-12);
  CrowdUpdater updater(2);
  for (int k = 0; k < 20; ++k) {
    updater.update(parallel, 0.02);
    for (Animator& a : serial) a.update(0.02);
  }
  for (std::size_t i = 0; i < parallel.size(); ++i) {
    EXPECT_EQ(parallel[i].time_s(), serial[i].time_s());
    for (std::size_t n = 0; n < set->node_count(); ++n) EXPECT_EQ(parallel[i].worlds()[n], serial[i].worlds()[n]);
  }
}

}  // namespace
}  // namespace asekit::anim
