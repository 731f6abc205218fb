// Clock, pose job, model / instance, target look-at and vertex blending on
// hand-built scenes.
#include <gtest/gtest.h>

#include <memory>
#include <span>
#include <string>

#include "asekit/anim/model.h"
#include "asekit/anim/pose.h"
#include "asekit/anim/sampling.h"
#include "asekit/anim/time.h"
#include "asekit/anim/vertex_anim.h"
#include "asekit/core/axes.h"

namespace asekit::anim {
namespace {

constexpr float kExact = 1e-5f;
constexpr double kTimeTol = 1e-9;

void expect_mat_near(const Mat4& a, const Mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], tol) << "m[" << c << "][" << r << "]";
}

TEST(Time, TicksFramesSeconds) {
  TimeInfo t;
  t.frames_per_second = 25;
  t.ticks_per_frame = 192;
  EXPECT_DOUBLE_EQ(ticks_to_seconds(t, 4800), 1.0);
  EXPECT_DOUBLE_EQ(seconds_to_ticks(t, 2.0), 9600);
  EXPECT_DOUBLE_EQ(frames_to_seconds(t, 12.5), 0.5);
  EXPECT_DOUBLE_EQ(seconds_to_frames(t, 0.5), 12.5);
  EXPECT_DOUBLE_EQ(frames_to_ticks(t, 2), 384);
  EXPECT_DOUBLE_EQ(ticks_to_frames(t, 384), 2);
}

TEST(Clock, LoopWrapsBothWays) {
  Clock c(1.0, 2.0, 30.0, PlayMode::kLoop);
  c.advance(0.25);
  EXPECT_NEAR(c.time_s(), 1.25, kTimeTol);
  c.advance(1.0);
  EXPECT_NEAR(c.time_s(), 1.25, kTimeTol);
  c.set_speed(-1.0);
  c.advance(0.5);  // 1.25 − 0.5 wraps to 1.75
  EXPECT_NEAR(c.time_s(), 1.75, kTimeTol);
}

TEST(Clock, PingPongAndNegativeSpeed) {
  Clock c(0.0, 1.0, 10.0, PlayMode::kPingPong);
  c.advance(1.5);
  EXPECT_NEAR(c.time_s(), 0.5, kTimeTol);
  EXPECT_EQ(c.direction(), -1);
  c.advance(0.6);  // back to 0 at +0.5, then forwards 0.1
  EXPECT_NEAR(c.time_s(), 0.1, kTimeTol);
  EXPECT_EQ(c.direction(), 1);
  c.set_speed(-2.0);  // the same path backwards, twice as fast
  c.advance(0.3);     // 0.1 → 0 → (on the way "back" seen backwards) 0.5
  EXPECT_NEAR(c.time_s(), 0.5, kTimeTol);
  EXPECT_EQ(c.direction(), -1);
}

TEST(Clock, OnceStopsAtTheEndItRunsInto) {
  Clock c(0.0, 1.0, 30.0, PlayMode::kOnce);
  c.advance(2.0);
  EXPECT_NEAR(c.time_s(), 1.0, kTimeTol);
  EXPECT_FALSE(c.playing());
  c.advance(1.0);
  EXPECT_NEAR(c.time_s(), 1.0, kTimeTol);
  c.set_speed(-1.0);
  c.play();
  c.advance(3.0);
  EXPECT_NEAR(c.time_s(), 0.0, kTimeTol);
  EXPECT_FALSE(c.playing());
}

TEST(Clock, PauseStepAndSeek) {
  Clock c(0.0, 1.0, 10.0);
  c.pause();
  c.advance(0.5);
  EXPECT_NEAR(c.time_s(), 0.0, kTimeTol);
  c.step_frames(3);
  EXPECT_NEAR(c.time_s(), 0.3, kTimeTol);
  c.step_frames(-1);
  EXPECT_NEAR(c.time_s(), 0.2, kTimeTol);
  c.seek(5.0);
  EXPECT_NEAR(c.time_s(), 1.0, kTimeTol);
}

// Root "A" rotating about Z (0 → 90° over 1 s) at (10,0,0); child "B" at local (5,0,0)
// with a position track; "C" a static child of B.
Scene two_level_scene() {
  Scene s;
  s.time.frames_per_second = 30;
  Node a, b, c;
  a.name = "A";
  a.local = a.world = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {10, 0, 0});
  b.name = "B";
  b.parent = 0;
  b.local = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 0, 0});
  b.world = a.world * b.local;
  c.name = "C";
  c.parent = 1;
  c.local = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 2});
  c.world = b.world * c.local;
  s.nodes = {a, b, c};
  s.order = {0, 1, 2};
  s.roots = {0};
  Clip clip;
  clip.start_s = 0;
  clip.end_s = 1;
  NodeTracks ta;
  ta.node = 0;
  ta.rest_position = {10, 0, 0};
  ta.rotation.interp = Interp::kLinear;
  ta.rotation.times_s = {0, 1};
  ta.rotation.values = {Quat(1, 0, 0, 0), quat_from_axis_angle({0, 0, 1}, 3.14159265f / 2)};
  NodeTracks tb;
  tb.node = 1;
  tb.position.interp = Interp::kLinear;
  tb.position.times_s = {0, 1};
  tb.position.values = {{5, 0, 0}, {5, 0, 4}};
  clip.tracks = {ta, tb};
  s.animation.clips.push_back(clip);
  return s;
}

TEST(PoseJob, ComposesParentsBeforeChildren) {
  const Scene s = two_level_scene();
  const PoseBindings b = PoseBindings::build(s, &s.animation.clips[0]);
  std::vector<Mat4> locals(3), worlds(3);
  std::vector<std::uint32_t> cache(b.cache_size(), 0);
  PoseJob job{&s, &s.animation.clips[0], &b, 1.0, cache, locals, worlds};
  ASSERT_TRUE(job.Run());
  // At t = 1 A's rows are those of +90° about Z in Max's sense: X → (0,−1,0).
  expect_mat_near(worlds[0], mat_from_rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {10, 0, 0}), kExact);
  // B's local translation (5,0,4) seen through A: (5,0,4)·R_A + (10,0,0) = (10,−5,4).
  EXPECT_NEAR(glm::distance(Vec3(worlds[1][3]), Vec3(10, -5, 4)), 0.f, kExact);
  // C keeps its rest local and follows.
  expect_mat_near(locals[2], s.nodes[2].local, 0.f);
  expect_mat_near(worlds[2], worlds[1] * s.nodes[2].local, kExact);
  // t = 0 reproduces the rest worlds.
  job.time_s = 0.0;
  ASSERT_TRUE(job.Run());
  for (int i = 0; i < 3; ++i) expect_mat_near(worlds[i], s.nodes[i].world, kExact);
}

TEST(PoseJob, ConvertsToSceneAxesOnce) {
  Scene max_scene = two_level_scene();
  Scene d3d = max_scene;
  d3d.axes = Axes::kD3D;
  for (Node& n : d3d.nodes) n.local = convert_matrix(Axes::kD3D, n.local), n.world = convert_matrix(Axes::kD3D, n.world);
  const PoseBindings bm = PoseBindings::build(max_scene, &max_scene.animation.clips[0]);
  const PoseBindings bd = PoseBindings::build(d3d, &d3d.animation.clips[0]);
  std::vector<Mat4> lm(3), wm(3), ld(3), wd(3);
  PoseJob jm{&max_scene, &max_scene.animation.clips[0], &bm, 0.4, {}, lm, wm};
  PoseJob jd{&d3d, &d3d.animation.clips[0], &bd, 0.4, {}, ld, wd};
  ASSERT_TRUE(jm.Run());
  ASSERT_TRUE(jd.Run());
  for (int i = 0; i < 3; ++i) {
    expect_mat_near(ld[i], convert_matrix(Axes::kD3D, lm[i]), kExact);
    expect_mat_near(wd[i], convert_matrix(Axes::kD3D, wm[i]), kExact);
  }
}

TEST(PoseJob, ValidateRejectsBadInputs) {
  const Scene s = two_level_scene();
  const Clip* clip = &s.animation.clips[0];
  const PoseBindings b = PoseBindings::build(s, clip);
  std::vector<Mat4> l(3), w(3), small(2);
  std::vector<std::uint32_t> short_cache(1);
  EXPECT_TRUE((PoseJob{&s, clip, &b, 0.0, {}, l, w}.Validate()));
  EXPECT_FALSE((PoseJob{nullptr, clip, &b, 0.0, {}, l, w}.Validate()));
  EXPECT_FALSE((PoseJob{&s, clip, nullptr, 0.0, {}, l, w}.Validate()));
  EXPECT_FALSE((PoseJob{&s, nullptr, &b, 0.0, {}, l, w}.Validate()));  // bindings reference tracks
  EXPECT_FALSE((PoseJob{&s, clip, &b, 0.0, {}, small, w}.Validate()));
  EXPECT_FALSE((PoseJob{&s, clip, &b, 0.0, {}, l, small}.Validate()));
  EXPECT_FALSE((PoseJob{&s, clip, &b, 0.0, short_cache, l, w}.Validate()));
  EXPECT_FALSE((PoseJob{&s, clip, &b, std::nan(""), {}, l, w}.Validate()));
  EXPECT_FALSE((PoseJob{&s, clip, &b, 0.0, {}, small, w}.Run()));
  // Rest pose without a clip.
  const PoseBindings rest = PoseBindings::build(s, nullptr);
  ASSERT_TRUE((PoseJob{&s, nullptr, &rest, 0.0, {}, l, w}.Run()));
  for (int i = 0; i < 3; ++i) expect_mat_near(w[i], s.nodes[i].world, kExact);
}

TEST(PoseJob, BadOrderFallsBackToFileOrder) {
  Scene s = two_level_scene();
  s.order = {2, 1, 0};  // children first: unusable
  const PoseBindings b = PoseBindings::build(s, &s.animation.clips[0]);
  EXPECT_EQ(b.order(), (std::vector<std::int32_t>{0, 1, 2}));
}

// PoseJob's plan (fixed components folded, inline sampled / linear path,
// axes mapped on the parts, affine products, precomputed static worlds) against
// the plain definition: sample_local per track, convert_matrix, parent * local.
Scene mixed_scene(Axes axes) {
  Scene s;
  s.axes = axes;
  s.time.frames_per_second = 30;
  const Mat4 projective = Mat4(Vec4(1, 0, 0, 0.1f), Vec4(0, 1, 0, 0), Vec4(0, 0, 1, 0), Vec4(1, 2, 3, 1));
  const Mat4 rests[5] = {mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {4, 0, 0}),   // static root
                         mat_from_rows({0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 2, 0}),  // animated
                         mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 3}),   // static under animated
                         projective,                                                 // non-affine, under animated
                         mat_from_rows({2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 1})};  // animated, scale axis
  const std::int32_t parents[5] = {-1, 0, 1, 1, 0};
  for (int i = 0; i < 5; ++i) {
    Node n;
    n.name = std::string(1, static_cast<char>('A' + i));
    n.parent = parents[i];
    n.local = convert_matrix(axes, rests[i]);
    s.nodes.push_back(n);
    s.order.push_back(i);
  }
  s.roots = {0};
  Clip clip;
  clip.end_s = 2;
  NodeTracks b;
  b.node = 1;
  b.rest_position = {0, 2, 0};
  b.position.interp = Interp::kSampled;
  b.position.step_s = 0.25f;
  b.position.times_s = {0, 0.25f, 1.5f, 1.75f};  // a held gap
  b.position.values = {{0, 2, 0}, {1, 2, 0}, {1, 3, 0}, {2, 3, 1}};
  b.rotation.interp = Interp::kSampled;
  b.rotation.step_s = 0.25f;
  for (int k = 0; k <= 8; ++k) {
    b.rotation.times_s.push_back(0.25f * static_cast<float>(k));
    b.rotation.values.push_back(quat_from_axis_angle({0.2f, -0.4f, 1.f}, 0.3f * static_cast<float>(k * k) / 8.f));
  }
  b.scale.interp = Interp::kLinear;  // all keys equal: folded
  b.scale.times_s = {0, 1, 2};
  b.scale.values = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
  NodeTracks e;
  e.node = 4;
  e.rest_position = {1, 1, 1};
  e.rotation.interp = Interp::kTcb;  // the general path
  e.rotation.times_s = {0, 1, 2};
  e.rotation.values = {Quat(1, 0, 0, 0), quat_from_axis_angle({1, 0, 0}, 1.f), quat_from_axis_angle({0, 1, 1}, 2.f)};
  e.rotation.tcb = {TcbParams{}, TcbParams{0.2f, 0.1f, -0.3f, 0.f, 0.f}, TcbParams{}};
  e.scale.interp = Interp::kStep;
  e.scale.times_s = {0, 1};
  e.scale.values = {{2, 2, 2}, {1, 3, 2}};
  e.scale_axis.interp = Interp::kLinear;
  e.scale_axis.times_s = {0.5f};  // one key: folded
  e.scale_axis.values = {quat_from_axis_angle({0, 0, 1}, 0.5f)};
  clip.tracks = {b, e};
  s.animation.clips.push_back(clip);
  return s;
}

TEST(PoseJob, PlanMatchesPlainEvaluation) {
  for (const Axes axes : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
    const Scene s = mixed_scene(axes);
    const Clip& clip = s.animation.clips[0];
    const PoseBindings b = PoseBindings::build(s, &clip);
    std::vector<Mat4> locals(5), worlds(5);
    std::vector<std::uint32_t> cache(b.cache_size(), 0);
    for (int k = -2; k <= 45; ++k) {
      const double t = 0.05 * k;
      for (const bool cached : {true, false}) {
        PoseJob job{&s, &clip, &b, t, cached ? std::span<std::uint32_t>(cache) : std::span<std::uint32_t>(), locals,
                    worlds};
        ASSERT_TRUE(job.Run());
        for (std::size_t i = 0; i < 5; ++i) {
          const std::int32_t track = b.track_of_node(i);
          const Mat4 local = track >= 0
                                 ? convert_matrix(axes, sample_local(clip.tracks[track], static_cast<float>(t)))
                                 : s.nodes[i].local;
          const std::int32_t p = s.nodes[i].parent;
          const Mat4 world = p >= 0 ? worlds[p] * local : local;
          SCOPED_TRACE(testing::Message() << to_string(axes) << " t " << t << " node " << i);
          expect_mat_near(locals[i], local, kExact);
          expect_mat_near(worlds[i], world, kExact);
        }
      }
    }
  }
}

// A node stretched along turned axes: its scale and scale axis fixed (the plan
// makes the stretch once) or keyed (made per frame). Either way PoseJob's local is
// compose_local of the sampled parts and its world the parent's times it, bit for bit.
TEST(PoseJob, StretchedLocalsAreComposeLocalExactly) {
  for (const bool keyed_scale : {false, true}) {
    Scene s;
    s.nodes.resize(2);
    s.nodes[0].local = mat_from_rows({0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, {1, 2, 3});
    s.nodes[1].parent = 0;
    s.order = {0, 1};
    Clip clip;
    clip.start_s = 0, clip.end_s = 1;
    NodeTracks root;
    root.node = 0;
    root.rotation.interp = Interp::kLinear;
    root.rotation.times_s = {0, 1};
    root.rotation.values = {Quat(1, 0, 0, 0), quat_from_axis_angle({1, 0, 0}, 0.7f)};
    NodeTracks nt;
    nt.node = 1;
    nt.rest_position = {0.5f, -1, 2};
    nt.rest_scale = {1.f, 1.5f, 0.7f};
    nt.rest_scale_axis = quat_from_axis_angle({1, 2, 3}, 0.6f);
    nt.rotation.interp = Interp::kLinear;
    nt.rotation.times_s = {0, 1};
    nt.rotation.values = {quat_from_axis_angle({0, 0, 1}, 0.3f), quat_from_axis_angle({0, 1, 0}, -1.2f)};
    if (keyed_scale) {
      nt.scale.interp = Interp::kLinear;
      nt.scale.times_s = {0, 1};
      nt.scale.values = {Vec3(1.f, 1.5f, 0.7f), Vec3(2.f, 0.5f, 1.f)};
    }
    clip.tracks = {root, nt};
    s.nodes[1].local = compose_local(nt.rest_position, nt.rotation.values[0], nt.rest_scale, nt.rest_scale_axis);
    const PoseBindings b = PoseBindings::build(s, &clip);
    std::vector<Mat4> locals(2), worlds(2);
    for (double t : {0.0, 0.25, 0.6, 1.0}) {
      ASSERT_TRUE((PoseJob{&s, &clip, &b, t, {}, locals, worlds}.Run()));
      const auto ts = static_cast<float>(t);
      const Vec3 scale = keyed_scale ? sample(nt.scale, ts) : nt.rest_scale;
      const Mat4 local = compose_local(nt.rest_position, sample(nt.rotation, ts), scale, nt.rest_scale_axis);
      SCOPED_TRACE(testing::Message() << "keyed scale " << keyed_scale << " t " << t);
      EXPECT_EQ(locals[1], local);
      EXPECT_EQ(worlds[1], worlds[0] * local);
    }
  }
}

TEST(ModelInstance, InstancesShareOneModel) {
  auto scene = std::make_shared<const Scene>(two_level_scene());
  auto model = Model::create(scene);
  ASSERT_TRUE(model);
  std::vector<Instance> instances;
  for (int i = 0; i < 100; ++i) instances.emplace_back(model);
  EXPECT_EQ(model.use_count(), 101);
  instances[1].clock().seek(0.5);
  instances[1].update_pose();
  instances[2].frame_move(0.5);
  expect_mat_near(instances[1].worlds()[2], instances[2].worlds()[2], kExact);
  expect_mat_near(instances[0].worlds()[0], scene->nodes[0].world, kExact);  // untouched at start
  EXPECT_FALSE(Model::create(scene, std::string_view("no such clip")));
  EXPECT_TRUE(Model::create(scene, std::string_view("")));
}

TEST(TargetLookAt, FacesTargetInEveryAxes) {
  // A camera at (0,−10,0) whose view axis (local −Z) points along −Z; target at the origin.
  const Mat4 cam_max = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -10, 3});
  const Mat4 tgt_max = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {4, 0, 0});
  for (Axes a : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
    const Mat4 cam = convert_matrix(a, cam_max), tgt = convert_matrix(a, tgt_max);
    const Mat4 r = look_at_target(cam, tgt, a);
    const Vec3 want = glm::normalize(Vec3(tgt[3]) - Vec3(cam[3]));
    EXPECT_NEAR(glm::dot(view_direction(r, a), want), 1.f, kExact) << to_string(a);
    EXPECT_NEAR(glm::distance(Vec3(r[3]), Vec3(cam[3])), 0.f, kExact);
    EXPECT_NEAR(det3(r), det3(cam), kExact);
    // Already facing: unchanged.
    expect_mat_near(look_at_target(r, tgt, a), r, 1e-4f);
  }
}

TEST(VertexAnimation, BlendsSnapshots) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}};
  m.snapshots.push_back({0.0, {{0, 0, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 0, 1}}});
  m.snapshots.push_back({1.0, {{0, 0, 2}, {1, 0, 2}}, {{1, 0, 0}, {0, 0, 1}}});
  std::vector<Vec3> p(2), n(2);
  ASSERT_TRUE(blend_snapshots(m, 0.25, p, n));
  EXPECT_NEAR(p[0].z, 0.5f, kExact);
  EXPECT_NEAR(glm::length(n[0]), 1.f, kExact);
  ASSERT_TRUE(blend_snapshots(m, 7.0, p, {}));
  EXPECT_NEAR(p[1].z, 2.f, kExact);
  std::vector<Vec3> tiny(1);
  EXPECT_FALSE(blend_snapshots(m, 0.5, tiny, {}));
  m.snapshots[1].positions.pop_back();
  EXPECT_FALSE(blend_snapshots(m, 0.5, p, {}));
}

}  // namespace
}  // namespace asekit::anim
