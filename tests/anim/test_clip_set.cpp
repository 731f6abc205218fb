// ClipSet (views, node maps, root motion) and fire_events against an
// independent reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <ostream>
#include <random>
#include <tuple>
#include <vector>

#include "anim_scenes.h"
#include "asekit/anim/blend.h"
#include "asekit/anim/clip_set.h"
#include "asekit/anim/pose.h"
#include "asekit/core/axes.h"
#include "asekit/import/load.h"
#include "test_paths.h"

namespace asekit::anim {
namespace {

constexpr float kExact = 1e-5f;

void expect_mat_near(const Mat4& a, const Mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], tol) << "m[" << c << "][" << r << "]";
}

Node make_node(const char* name, std::int32_t parent, const Vec3& t) {
  Node n;
  n.name = name;
  n.parent = parent;
  n.local = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, t);
  return n;
}

void finish(Scene& s) {
  s.order.clear();
  s.roots.clear();
  // Parents first: these scenes list parents before children.
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    s.order.push_back(static_cast<std::int32_t>(i));
    Node& n = s.nodes[i];
    n.world = n.parent >= 0 ? s.nodes[n.parent].world * n.local : n.local;
    if (n.parent < 0) s.roots.push_back(static_cast<std::int32_t>(i));
  }
}

NodeTracks rest_tracks(const Scene& s, std::int32_t node) {
  NodeTracks t;
  t.node = node;
  const TransformParts p = decompose(s.nodes[node].local);
  t.rest_position = p.position, t.rest_rotation = p.rotation, t.rest_scale = p.scale;
  return t;
}

// Model: Root → Spine → Arm. Root moves in X, Y and Z; Spine turns.
Scene model_scene() {
  Scene s;
  s.nodes = {make_node("Root", -1, {1, 2, 3}), make_node("Spine", 0, {0, 0, 5}), make_node("Arm", 1, {2, 0, 0})};
  finish(s);
  Clip c;
  c.name = "move";
  c.start_s = 0, c.end_s = 2;
  NodeTracks root = rest_tracks(s, 0);
  root.position.interp = Interp::kLinear;
  root.position.times_s = {0, 1, 2};
  root.position.values = {{1, 2, 3}, {4, -2, 5}, {9, 1, 2}};
  NodeTracks spine = rest_tracks(s, 1);
  spine.rotation.interp = Interp::kLinear;
  spine.rotation.times_s = {0, 2};
  spine.rotation.values = {Quat(1, 0, 0, 0), quat_from_axis_angle({0, 1, 0}, 1.2f)};
  c.tracks = {root, spine};
  s.animation.clips.push_back(c);
  return s;
}

TEST(ClipSet, FromSceneEqualsPoseJobAndMapsViewTime) {
  auto model = std::make_shared<const Scene>(model_scene());
  auto set = ClipSet::from_scene(model);
  ASSERT_TRUE(set);
  ASSERT_EQ(set->clips().size(), 1u);
  EXPECT_EQ(set->find_clip("move"), 0);
  EXPECT_EQ(set->find_clip("nope"), -1);
  EXPECT_EQ(set->root_node(), 0);  // topmost animated node with an animated child
  EXPECT_DOUBLE_EQ(set->clips()[0].duration_s(), 2.0);
  const PoseBindings b = PoseBindings::build(*model, &model->animation.clips[0]);
  std::vector<Mat4> l1(3), w1(3), l2(3), w2(3);
  std::vector<std::uint32_t> cache(set->cache_size(0), 0);
  for (double t : {0.0, 0.3, 1.0, 1.7, 2.0}) {
    ASSERT_TRUE(set->sample(0, t, l1, w1, cache));
    ASSERT_TRUE((PoseJob{model.get(), &model->animation.clips[0], &b, t, {}, l2, w2}.Run()));
    for (int i = 0; i < 3; ++i) expect_mat_near(w1[i], w2[i], 0.f), expect_mat_near(l1[i], l2[i], 0.f);
  }
  // A sub-range view: clip time 0.25 of [0.5, 1.5] is source time 0.75; outside clamps.
  std::vector<ClipView> views(1);
  views[0].name = "part";
  views[0].source = 0, views[0].source_clip = 0, views[0].start_s = 0.5, views[0].end_s = 1.5;
  auto part = ClipSet::create(model, {ClipSet::Source{model, {}}}, views, -1);
  for (auto [clip_t, source_t] : {std::pair{0.25, 0.75}, {-1.0, 0.5}, {9.0, 1.5}}) {
    ASSERT_TRUE(part->sample(0, clip_t, l1, w1));
    ASSERT_TRUE((PoseJob{model.get(), &model->animation.clips[0], &b, source_t, {}, l2, w2}.Run()));
    for (int i = 0; i < 3; ++i) expect_mat_near(w1[i], w2[i], 0.f);
  }
}

TEST(ClipSet, SampleRejectsBadInput) {
  auto set = ClipSet::from_scene(std::make_shared<const Scene>(model_scene()));
  std::vector<Mat4> l(3), w(3), short_span(2);
  std::vector<std::uint32_t> short_cache(1);
  EXPECT_FALSE(set->sample(1, 0.0, l, w));
  EXPECT_FALSE(set->sample(0, std::nan(""), l, w));
  EXPECT_FALSE(set->sample(0, 0.0, short_span, w));
  EXPECT_FALSE(set->sample(0, 0.0, l, w, short_cache));
  EXPECT_EQ(set->cache_size(5), 0u);
  EXPECT_FALSE(ClipSet::from_scene(nullptr));
  // A view pointing nowhere plays the rest pose.
  auto model = set->model_ptr();
  std::vector<ClipView> views(1);
  views[0].source = 3, views[0].source_clip = 7;
  auto rest = ClipSet::create(model, {}, views, -1);
  ASSERT_TRUE(rest->sample(0, 0.5, l, w));
  for (int i = 0; i < 3; ++i) expect_mat_near(w[i], model->nodes[i].world, kExact);
}

// A source scene with the nodes in another order, an extra node, and other rest
// offsets: its tracks drive the model's nodes by name, components it lacks take the
// MODEL's rest values.
TEST(ClipSet, SourceTracksBindByNameWithModelRest) {
  auto model = std::make_shared<const Scene>(model_scene());
  Scene src;
  src.nodes = {make_node("Extra", -1, {0, 0, 0}), make_node("Arm", 2, {7, 7, 7}), make_node("Spine", -1, {3, 3, 3})};
  src.order = {0, 2, 1};
  Clip c;
  c.name = "wave";
  c.start_s = 0, c.end_s = 1;
  NodeTracks arm;  // rotation only: position must stay the model's (2, 0, 0), not (7, 7, 7)
  arm.node = 1;
  arm.rest_position = {7, 7, 7};
  arm.rotation.interp = Interp::kLinear;
  arm.rotation.times_s = {0, 1};
  arm.rotation.values = {Quat(1, 0, 0, 0), quat_from_axis_angle({1, 0, 0}, 0.8f)};
  NodeTracks spine;  // position only
  spine.node = 2;
  spine.rest_rotation = quat_from_axis_angle({0, 0, 1}, 2.f);
  spine.position.interp = Interp::kLinear;
  spine.position.times_s = {0, 1};
  spine.position.values = {{0, 0, 5}, {0, 1, 6}};
  NodeTracks extra;
  extra.node = 0;
  extra.position.times_s = {0};
  extra.position.values = {{1, 1, 1}};
  c.tracks = {arm, spine, extra};
  src.animation.clips.push_back(c);
  auto source = std::make_shared<const Scene>(src);

  const std::vector<std::int32_t> map = ClipSet::map_nodes_by_name(*model, *source);
  EXPECT_EQ(map, (std::vector<std::int32_t>{-1, 2, 1}));
  std::vector<ClipView> views(1);
  views[0].name = "wave", views[0].source = 1, views[0].source_clip = 0, views[0].end_s = 1;
  auto set = ClipSet::create(model, {ClipSet::Source{model, {}}, ClipSet::Source{source, map}}, views, 0);
  EXPECT_EQ(set->unbound_tracks(1), 1u);
  EXPECT_EQ(set->unbound_tracks(0), 0u);

  // The reference: the same clip rewritten onto the model by hand.
  Scene expect = *model;
  Clip mc = c;
  mc.tracks.pop_back();
  mc.tracks[0].node = 2, mc.tracks[0].rest_position = {2, 0, 0};
  mc.tracks[1].node = 1, mc.tracks[1].rest_rotation = Quat(1, 0, 0, 0);
  expect.animation.clips = {mc};
  const PoseBindings b = PoseBindings::build(expect, &expect.animation.clips[0]);
  std::vector<Mat4> l1(3), w1(3), l2(3), w2(3);
  for (double t : {0.0, 0.4, 1.0}) {
    ASSERT_TRUE(set->sample(0, t, l1, w1));
    ASSERT_TRUE((PoseJob{&expect, &expect.animation.clips[0], &b, t, {}, l2, w2}.Run()));
    for (int i = 0; i < 3; ++i) expect_mat_near(w1[i], w2[i], kExact);
  }
}

TEST(ClipSet, InPlaceHoldsGroundPlaneKeepsHeight) {
  for (Axes axes : {Axes::kMax, Axes::kGL, Axes::kD3D}) {
    Scene s = model_scene();
    s.axes = axes;
    for (Node& n : s.nodes) n.local = convert_matrix(axes, n.local), n.world = convert_matrix(axes, n.world);
    auto model = std::make_shared<const Scene>(s);
    std::vector<ClipView> views(2);
    for (ClipView& v : views) v.source = 0, v.source_clip = 0, v.end_s = 2;
    views[1].root_motion = RootMotion::kInPlace;
    auto set = ClipSet::create(model, {ClipSet::Source{model, {}}}, views, -1);
    const Vec3 up = convert_point(axes, {0, 0, 1});
    std::vector<Mat4> lk(3), wk(3), li(3), wi(3);
    ASSERT_TRUE(set->sample(1, 0.0, li, wi));
    const Vec3 start = Vec3(wi[0][3]);
    for (double t : {0.5, 1.0, 1.5, 2.0}) {
      ASSERT_TRUE(set->sample(0, t, lk, wk));
      ASSERT_TRUE(set->sample(1, t, li, wi));
      const Vec3 kept = Vec3(wk[0][3]), held = Vec3(wi[0][3]);
      EXPECT_NEAR(glm::dot(held, up), glm::dot(kept, up), kExact) << "height as in the clip";
      const Vec3 ground = (held - start) - glm::dot(held - start, up) * up;
      EXPECT_NEAR(glm::length(ground), 0.f, kExact) << "ground-plane translation held";
      EXPECT_GT(glm::length(kept - start - glm::dot(kept - start, up) * up), 0.5f);  // the clip does move
      // The subtree follows the root: the same offsets from it.
      for (int i = 1; i < 3; ++i)
        EXPECT_NEAR(glm::distance(Vec3(wi[i][3]) - held, Vec3(wk[i][3]) - kept), 0.f, kExact);
    }
  }
}

// blend_scene with a track on Shear too: rotation only, so its scale and scale
// axis (a stretch along turned axes) are fixed for the whole clip.
Scene stretch_scene(Axes axes) {
  Scene s = test_scenes::blend_scene();
  const std::int32_t shear = s.find_node("Shear");
  const TransformParts rest = decompose(s.nodes[shear].local);
  EXPECT_TRUE(rest.scale_axis != Quat(1, 0, 0, 0)) << "the fixture's shear needs a scale axis";
  for (Clip& c : s.animation.clips) {
    NodeTracks nt;
    nt.node = shear;
    nt.rest_position = rest.position, nt.rest_rotation = rest.rotation;
    nt.rest_scale = rest.scale, nt.rest_scale_axis = rest.scale_axis;
    nt.rotation.interp = Interp::kLinear;
    nt.rotation.times_s = {0, 2};
    nt.rotation.values = {rest.rotation, quat_from_axis_angle({0, 1, 1}, 0.9f) * rest.rotation};
    c.tracks.push_back(nt);
  }
  s.axes = axes;
  for (Node& n : s.nodes) n.local = convert_matrix(axes, n.local), n.world = convert_matrix(axes, n.world);
  return s;
}

void expect_same_pose(const ClipSet& set, std::size_t clip, double t) {
  const std::size_t n = set.node_count();
  std::vector<NodeTransform> p1(n), p2(n);
  std::vector<Mat4> l1(n), w1(n), l2(n), w2(n);
  ASSERT_TRUE(set.sample_pose(clip, t, p1, l1, w1));
  ASSERT_TRUE(set.sample_local(clip, t, p2));
  ASSERT_TRUE((ComposeJob{&set.model(), set.order(), p2, l2, w2}.Run()));
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE(testing::Message() << "clip " << clip << " t " << t << " node " << i);
    EXPECT_EQ(p1[i].translation, p2[i].translation);
    EXPECT_EQ(p1[i].rotation, p2[i].rotation);
    EXPECT_EQ(p1[i].scale, p2[i].scale);
    EXPECT_EQ(p1[i].scale_axis, p2[i].scale_axis);
    EXPECT_EQ(p1[i].animated, p2[i].animated);
    EXPECT_EQ(l1[i], l2[i]);
    EXPECT_EQ(w1[i], w2[i]);
  }
}

// sample_pose_over is sample_local, BlendJob over `under`, then ComposeJob, bit for
// bit; `under` may be the output itself (as the Animator passes it).
void expect_same_blend(const ClipSet& set, std::size_t under_clip, std::size_t clip, double t, float w) {
  const std::size_t n = set.node_count();
  std::vector<NodeTransform> under(n), p1(n), p2(n), blended(n);
  std::vector<Mat4> l1(n), w1(n), l2(n), w2(n);
  ASSERT_TRUE(set.sample_local(under_clip, 0.5 * t, under));
  ASSERT_TRUE(set.sample_local(clip, t, p2));
  const BlendInput in[] = {{under, 1.f - w, {}}, {p2, w, {}}};
  ASSERT_TRUE((BlendJob{in, blended}.Run()));
  ASSERT_TRUE((ComposeJob{&set.model(), set.order(), blended, l2, w2}.Run()));
  for (const bool aliased : {false, true}) {
    if (aliased) p1 = under;
    ASSERT_TRUE(set.sample_pose_over(aliased ? std::span<const NodeTransform>(p1) : std::span<const NodeTransform>(under),
                                     w, clip, t, p1, l1, w1));
    for (std::size_t i = 0; i < n; ++i) {
      SCOPED_TRACE(testing::Message() << "clip " << clip << " over " << under_clip << " t " << t << " w " << w
                                      << " aliased " << aliased << " node " << i);
      EXPECT_EQ(p1[i].translation, blended[i].translation);
      EXPECT_EQ(p1[i].rotation, blended[i].rotation);
      EXPECT_EQ(p1[i].scale, blended[i].scale);
      EXPECT_EQ(p1[i].scale_axis, blended[i].scale_axis);
      EXPECT_EQ(p1[i].animated, blended[i].animated);
      EXPECT_EQ(l1[i], l2[i]);
      EXPECT_EQ(w1[i], w2[i]);
    }
  }
}

// The one-pass sample_pose is sample_local then ComposeJob, bit for bit: every
// axes convention, root motion kept and in place, mirrored, stretched (animated and
// fixed) and sheared nodes, and a node that is its own parent (bad input).
TEST(ClipSet, SamplePoseEqualsSampleLocalThenCompose) {
  for (const Axes axes : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
    for (const bool self_parent : {false, true}) {
      Scene s = stretch_scene(axes);
      if (self_parent) s.nodes[s.find_node("Hand")].parent = s.find_node("Hand");
      auto model = std::make_shared<const Scene>(std::move(s));
      std::vector<ClipView> views(3);
      for (std::size_t c = 0; c < views.size(); ++c) views[c].source = 0, views[c].source_clip = c % 2, views[c].end_s = 2;
      views[2].root_motion = RootMotion::kInPlace;
      auto set = ClipSet::create(model, {ClipSet::Source{model, {}}}, views, -1);
      ASSERT_TRUE(set);
      for (std::size_t c = 0; c < views.size(); ++c)
        for (double t : {0.0, 0.3, 1.0, 1.7, 2.0}) {
          expect_same_pose(*set, c, t);
          for (float w : {-1.f, 0.f, 0.3f, 0.5f, 1.f, 2.f, std::nanf("")}) expect_same_blend(*set, (c + 1) % 3, c, t, w);
        }
    }
  }
}

TEST(ClipSet, SamplePoseRejectsBadInput) {
  auto model = std::make_shared<const Scene>(model_scene());
  auto set = ClipSet::from_scene(model);
  std::vector<NodeTransform> p(3);
  std::vector<Mat4> l(3), w(3);
  std::vector<std::uint32_t> short_cache(1);
  EXPECT_TRUE(set->sample_pose(0, 0.5, p, l, w));
  EXPECT_FALSE(set->sample_pose(1, 0.5, p, l, w));
  EXPECT_FALSE(set->sample_pose(0, std::nan(""), p, l, w));
  EXPECT_FALSE(set->sample_pose(0, 0.5, std::span<NodeTransform>(p).first(2), l, w));
  EXPECT_FALSE(set->sample_pose(0, 0.5, p, std::span<Mat4>(l).first(2), w));
  EXPECT_FALSE(set->sample_pose(0, 0.5, p, l, std::span<Mat4>(w).first(2)));
  EXPECT_FALSE(set->sample_pose(0, 0.5, p, l, w, short_cache));
  EXPECT_TRUE(set->sample_pose_over(p, 0.5f, 0, 0.5, p, l, w));
  EXPECT_FALSE(set->sample_pose_over(std::span<NodeTransform>(p).first(2), 0.5f, 0, 0.5, p, l, w));
}

// ---- fire_events ----

struct Fired {
  std::uint32_t id;
  double after;
  bool operator==(const Fired& o) const { return id == o.id && std::abs(after - o.after) < 1e-9; }
  friend void PrintTo(const Fired& f, std::ostream* os) { *os << "{" << f.id << " after " << f.after << "}"; }
};

// The unrolled timeline: pass k of event e sits at e + k·d; collect every pass in
// (t0, t0 + delta] (k = 0 only without loop, and clipped to the end), sort by
// position, then pass, then id.
std::vector<Fired> reference_events(const std::vector<double>& ev, double d, bool loop, double t0, double delta,
                                    bool starting) {
  std::vector<Fired> out;
  if (delta < 0) return out;
  std::vector<std::tuple<double, int, std::uint32_t>> occ;
  if (starting)
    for (std::uint32_t i = 0; i < ev.size(); ++i)
      if (ev[i] == t0) occ.emplace_back(t0, -1, i);
  const bool wraps = loop && d > 0;
  const double t1 = wraps ? t0 + delta : std::min(t0 + delta, d);
  const int passes = wraps ? static_cast<int>(std::ceil(t1 / d)) + 2 : 1;
  for (int k = 0; k < passes; ++k)
    for (std::uint32_t i = 0; i < ev.size(); ++i) {
      const double at = ev[i] + k * d;
      if (at > t0 && at <= t1) occ.emplace_back(at, k, i);
    }
  std::sort(occ.begin(), occ.end());
  for (auto& [at, k, id] : occ) out.push_back({id, at - t0});
  return out;
}

std::vector<Fired> run_events(const std::vector<double>& ev, double d, bool loop, double t0, double delta,
                              bool starting, std::size_t capacity = 4096) {
  std::vector<FiredEvent> buf(capacity);
  const std::size_t n = fire_events(ev, d, loop, t0, delta, starting, buf);
  std::vector<Fired> out;
  for (std::size_t i = 0; i < std::min(n, buf.size()); ++i) {
    EXPECT_EQ(buf[i].clip_time_s, ev[buf[i].id]);
    out.push_back({buf[i].id, buf[i].after_s});
  }
  EXPECT_LE(n, capacity) << "test buffer too small";
  return out;
}

TEST(FireEvents, HandCases) {
  const std::vector<double> ev = {0.0, 0.5, 2.0};  // first frame, middle, last frame of a 2 s clip
  // Plain crossing: (0.25, 0.5] fires the middle event.
  EXPECT_EQ(run_events(ev, 2, true, 0.25, 0.25, false), (std::vector<Fired>{{1, 0.25}}));
  // t0 itself does not fire, unless starting.
  EXPECT_TRUE(run_events(ev, 2, true, 0.5, 0.1, false).empty());
  EXPECT_EQ(run_events(ev, 2, true, 0.0, 0.1, true), (std::vector<Fired>{{0, 0.0}}));
  // Across a wrap: the last frame, then the first frame at the same moment, then on.
  EXPECT_EQ(run_events(ev, 2, true, 1.5, 1.0, false), (std::vector<Fired>{{2, 0.5}, {0, 0.5}, {1, 1.0}}));
  // Reaching the end exactly is a wrap.
  EXPECT_EQ(run_events(ev, 2, true, 1.5, 0.5, false), (std::vector<Fired>{{2, 0.5}, {0, 0.5}}));
  // Longer than a loop: every event once per pass.
  EXPECT_EQ(run_events(ev, 2, true, 0.25, 4.5, false).size(), 7u);
  // One-shot: stops at the end.
  EXPECT_EQ(run_events(ev, 2, false, 1.5, 9.0, false), (std::vector<Fired>{{2, 0.5}}));
  // Backwards or not finite: nothing.
  EXPECT_TRUE(run_events(ev, 2, true, 1.5, -0.5, true).empty());
  EXPECT_TRUE(run_events(ev, 2, true, 1.5, std::nan(""), false).empty());
  // A short buffer still reports the total, and keeps the first ones.
  std::vector<FiredEvent> two(2);
  EXPECT_EQ(fire_events(ev, 2, true, 0.25, 1e6, false, two), 1500000u);
  EXPECT_EQ(two[0].id, 1u);
  EXPECT_EQ(two[1].id, 2u);
  EXPECT_EQ(fire_events(ev, 2, true, 0.25, 1e6, false, {}), 1500000u);
}

// Random steps on a dyadic grid (exact arithmetic: edges are hit exactly) and
// random real steps, including steps longer than a loop and negative ones.
TEST(FireEvents, MatchesReferenceOverRandomSteps) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 4000; ++trial) {
    const bool dyadic = trial % 2 == 0;
    std::uniform_int_distribution<int> ticks(0, 32);
    const double d = dyadic ? (1 + ticks(rng) % 16) * 0.125 : std::uniform_real_distribution<double>(0.05, 3.0)(rng);
    std::vector<double> ev;
    const int count = ticks(rng) % 6;
    for (int i = 0; i < count; ++i) {
      const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      double e = dyadic ? std::round(u * d / 0.125) * 0.125 : u * d;
      if (i == 0 && trial % 3 == 0) e = 0.0;
      if (i == 1 && trial % 5 == 0) e = d;
      ev.push_back(std::min(e, d));
    }
    std::sort(ev.begin(), ev.end());
    const bool loop = trial % 4 != 3;
    double t0 = dyadic ? std::round(std::uniform_real_distribution<double>(0.0, 1.0)(rng) * d / 0.125) * 0.125
                       : std::uniform_real_distribution<double>(0.0, d)(rng);
    t0 = std::min(t0, d);
    if (trial % 7 == 0 && !ev.empty()) t0 = ev[0];
    double delta = dyadic ? (ticks(rng) - 4) * 0.125 * (1 + ticks(rng) % 4)
                          : std::uniform_real_distribution<double>(-0.5, 3.0 * d)(rng);
    const bool starting = trial % 3 == 1;
    SCOPED_TRACE(testing::Message() << "trial " << trial << " d=" << d << " t0=" << t0 << " delta=" << delta);
    EXPECT_EQ(run_events(ev, d, loop, t0, delta, starting), reference_events(ev, d, loop, t0, delta, starting));
  }
}

// Splitting a step in two (at a wrapped clock time) fires the same events.
TEST(FireEvents, SplitStepsFireTheSame) {
  const std::vector<double> ev = {0.0, 0.25, 0.75, 1.0};
  const double d = 1.0;
  for (double t0 : {0.0, 0.25, 0.5, 1.0})
    for (double a : {0.125, 0.25, 1.0, 1.75})
      for (double b : {0.0, 0.25, 0.5, 2.25}) {
        std::vector<Fired> whole = run_events(ev, d, true, t0, a + b, false);
        std::vector<Fired> parts = run_events(ev, d, true, t0, a, false);
        const double mid = std::fmod(t0 + a, d);
        for (Fired f : run_events(ev, d, true, mid, b, false)) parts.push_back({f.id, f.after + a});
        EXPECT_EQ(whole, parts) << t0 << " " << a << " " << b;
      }
}

}  // namespace
}  // namespace asekit::anim

namespace asekit::anim {
namespace {

std::shared_ptr<const Scene> load_corpus(const std::string& rel) {
  Scene s;
  Diagnostics d;
  ImportOptions o;
  EXPECT_TRUE(load_model_file(test::corpus(rel), o, s, d)) << rel;
  return std::make_shared<const Scene>(std::move(s));
}

// tiny_4anim.x's clips bound by name onto tiny.x: the skeletons are the same bones,
// so every bone the model shares poses as in the source file itself.
TEST(ClipSetCorpus, AnimationSourceOntoModelByName) {
  auto model = load_corpus("directx-sdk/Media/Tiny/tiny.x");
  auto source = load_corpus("directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x");
  ASSERT_FALSE(source->animation.clips.empty());
  auto own = ClipSet::from_scene(source);
  std::vector<ClipView> views(own->clips().begin(), own->clips().end());
  for (ClipView& v : views) v.source = 1;
  auto set = ClipSet::create(model, {ClipSet::Source{model, {}}, ClipSet::Source{source, ClipSet::map_nodes_by_name(*model, *source)}},
                             views, -1);
  ASSERT_EQ(set->clips().size(), own->clips().size());
  EXPECT_EQ(set->unbound_tracks(1), 0u);
  std::vector<Mat4> lm(model->nodes.size()), wm(model->nodes.size()), ls(source->nodes.size()),
      ws(source->nodes.size());
  std::size_t compared = 0;
  for (std::size_t c = 0; c < views.size(); ++c) {
    const double t = 0.37 * views[c].duration_s();
    ASSERT_TRUE(set->sample(c, t, lm, wm));
    ASSERT_TRUE(own->sample(c, t, ls, ws));
    for (std::size_t i = 0; i < source->nodes.size(); ++i) {
      const std::int32_t m = model->find_node(source->nodes[i].name);
      if (m < 0 || set->bindings(c).track_of_node(m) < 0) continue;
      expect_mat_near(lm[m], ls[i], 1e-4f);
      ++compared;
    }
  }
  EXPECT_GT(compared, 50u);
}

// A real biped (every bone has a fixed stretch from its NODE_TM): sample_pose as
// sample_local then ComposeJob, bit for bit, with cursors, played forwards.
TEST(ClipSetCorpus, SamplePoseEqualsSampleLocalThenCompose) {
  auto model = load_corpus("assimp/models/ASE/MotionCaptureROM.ase");
  ASSERT_FALSE(model->animation.clips.empty());
  auto set = ClipSet::from_scene(model);
  const std::size_t n = set->node_count();
  std::vector<NodeTransform> p1(n), p2(n);
  std::vector<Mat4> l1(n), w1(n), l2(n), w2(n);
  std::vector<std::uint32_t> c1(set->cache_size(0), 0), c2(set->cache_size(0), 0);
  std::size_t stretched = 0;
  for (std::size_t i = 0; i < n; ++i) stretched += set->model_rest()[i].scale_axis != Quat(1, 0, 0, 0);
  EXPECT_GT(stretched, 10u);
  for (double t = 0.0; t < set->clips()[0].duration_s(); t += 0.37) {
    ASSERT_TRUE(set->sample_pose(0, t, p1, l1, w1, c1));
    ASSERT_TRUE(set->sample_local(0, t, p2, c2));
    ASSERT_TRUE((ComposeJob{&set->model(), set->order(), p2, l2, w2}.Run()));
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(l1[i], l2[i]) << "t " << t << " node " << i;
      EXPECT_EQ(w1[i], w2[i]) << "t " << t << " node " << i;
      EXPECT_EQ(p1[i].rotation, p2[i].rotation) << "t " << t << " node " << i;
    }
  }
}

}  // namespace
}  // namespace asekit::anim
