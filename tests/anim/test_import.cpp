// import_ase_animation on hand-built documents: known answers computed by hand.
#include <gtest/gtest.h>

#include "asekit/anim/pose.h"
#include "asekit/anim/sampling.h"
#include "asekit/ase/document.h"
#include "asekit/import/import_ase.h"

namespace asekit {
void import_ase_animation(const ase::Document& doc, Scene& scene, Diagnostics& diags);
}

namespace asekit::anim {
namespace {

constexpr float kExact = 1e-5f;
constexpr float kPi = 3.14159265358979f;

void expect_mat_near(const Mat4& a, const Mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], tol) << "m[" << c << "][" << r << "]";
}

ase::Track track(ase::Channel ch, ase::Controller ctl, std::uint8_t stride, std::vector<std::int32_t> ticks,
                 std::vector<float> values) {
  ase::Track t;
  t.channel = ch;
  t.controller = ctl;
  t.stride = stride;
  t.block = "TEST";
  t.ticks = std::move(ticks);
  t.values = std::move(values);
  for (std::size_t i = 0; i < t.ticks.size(); ++i) t.key_locs.push_back({std::uint32_t(10 + i), 3});
  t.loc = {9, 2};
  return t;
}

// One object "N" with world = `world` and the given tracks; a scene node to match.
struct Fixture {
  ase::Document doc;
  Scene scene;
  Diagnostics diags;
};

Fixture single_node(const Mat4& world, std::vector<ase::Track> tracks) {
  Fixture f;
  f.doc.has_scene = true;
  f.doc.scene.first_frame = 0;
  f.doc.scene.last_frame = 10;
  ase::Object o;
  o.name = "N";
  ase::NodeTm tm;
  tm.node_name = "N";
  for (int i = 0; i < 4; ++i) tm.row[i] = Vec3(world[i]);
  o.tms.push_back(tm);
  ase::TmAnimation a;
  a.node_name = "N";
  a.tracks = std::move(tracks);
  o.tm_animations.push_back(a);
  f.doc.objects.push_back(o);
  Node n;
  n.name = "N";
  n.world = n.local = world;
  f.scene.nodes.push_back(n);
  f.scene.order = {0};
  f.scene.roots = {0};
  import_ase_animation(f.doc, f.scene, f.diags);
  return f;
}

TEST(ImportAnimation, RotationSamplesAccumulateByHand) {
  // tick 0:   axis (0,0,1), 90°: absolute. Max rows R0 = (0,−1,0), (1,0,0), (0,0,1).
  // tick 160: axis (1,0,0), 90°: delta D1 with rows (1,0,0), (0,0,−1), (0,1,0).
  // R1 = R0·D1, row by row:  (0,−1,0)·D1 = −(0,0,−1) = (0,0,1);
  //                          (1,0,0)·D1  = (1,0,0);   (0,0,1)·D1 = (0,1,0).
  const Mat4 world = mat_from_rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 0});
  Fixture f = single_node(world, {track(ase::Channel::kRotation, ase::Controller::kSampled, 4, {0, 160},
                                        {0, 0, 1, kPi / 2, 1, 0, 0, kPi / 2})});
  ASSERT_EQ(f.scene.animation.clips.size(), 1u);
  const Clip& clip = f.scene.animation.clips[0];
  EXPECT_DOUBLE_EQ(clip.start_s, 0.0);
  EXPECT_NEAR(clip.end_s, 10.0 / 30.0, 1e-12);
  ASSERT_EQ(clip.tracks.size(), 1u);
  const NodeTracks& nt = clip.tracks[0];
  EXPECT_NEAR(nt.rotation.step_s, 1.f / 30.f, kExact);
  expect_mat_near(sample_local(nt, 0.f), world, kExact);
  expect_mat_near(sample_local(nt, 1.f / 30.f), mat_from_rows({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}), kExact);
  EXPECT_EQ(f.diags.warning_count(), 0u);
}

TEST(ImportAnimation, LateFirstSampleKeepsStaticValueThenHolds) {
  const Mat4 world = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 2, 3});
  // Position written first at frame 5 (tick 800), then frame 6.
  Fixture f = single_node(world, {track(ase::Channel::kPosition, ase::Controller::kSampled, 3, {800, 960},
                                        {1, 2, 5, 1, 2, 6})});
  const NodeTracks& nt = f.scene.animation.clips[0].tracks[0];
  EXPECT_NEAR(sample(nt.position, 0.f).z, 3.f, kExact);
  EXPECT_NEAR(sample(nt.position, 3.5f / 30.f).z, 3.f, kExact);  // held until one step before
  EXPECT_NEAR(sample(nt.position, 4.5f / 30.f).z, 4.f, 1e-4f);   // last step interpolates 3 → 5
  EXPECT_NEAR(sample(nt.position, 5.5f / 30.f).z, 5.5f, 1e-4f);
}

TEST(ImportAnimation, MirroredNodeSampledScaleGetsItsSign) {
  // Mirrored world (det < 0), uniform scale 2: sampled scale is written positive.
  const Mat4 world = mat_from_rows({-2, 0, 0}, {0, -2, 0}, {0, 0, -2}, {0, 0, 0});
  Fixture f = single_node(world, {track(ase::Channel::kScale, ase::Controller::kSampled, 7, {0, 160},
                                        {2, 2, 2, 0, 0, 0, 0, 3, 3, 3, 0, 0, 0, 0})});
  const NodeTracks& nt = f.scene.animation.clips[0].tracks[0];
  expect_mat_near(sample_local(nt, 0.f), world, kExact);
  EXPECT_LT(det3(sample_local(nt, 1.f / 30.f)), 0.f);
}

TEST(ImportAnimation, KeyedControllersConvert) {
  const Mat4 world(1.f);
  Fixture f = single_node(
      world, {track(ase::Channel::kPosition, ase::Controller::kBezier, 10, {0, 4800},
                    {0, 0, 0, 0, 0, 0, 0.001f, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 15}),
              track(ase::Channel::kRotation, ase::Controller::kTcb, 9, {0, 4800},
                    {0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0.5f, 0.2f, 0.1f, 0.f, 0.3f, 0.f})});
  const NodeTracks& nt = f.scene.animation.clips[0].tracks[0];
  EXPECT_EQ(nt.position.interp, Interp::kBezier);
  EXPECT_NEAR(nt.position.out_tangents[0].x, 0.001f * 4800.f, 1e-3f);  // per tick → per second
  EXPECT_EQ(nt.rotation.interp, Interp::kTcb);
  ASSERT_EQ(nt.rotation.tcb.size(), 2u);
  EXPECT_NEAR(nt.rotation.tcb[1].tension, 0.2f, kExact);
  EXPECT_NEAR(nt.rotation.tcb[1].ease_in, 0.3f, kExact);
  EXPECT_NEAR(glm::dot(nt.rotation.values[1], quat_from_axis_angle({0, 0, 1}, 0.5f)), 1.f, kExact);
}

TEST(ImportAnimation, MalformedTracksWarnAtTheirPosition) {
  Fixture f = single_node(Mat4(1.f), {track(ase::Channel::kPosition, ase::Controller::kTcb, 3, {0}, {1, 2, 3}),
                                      track(ase::Channel::kRotation, ase::Controller::kSampled, 4, {0, 160, 160},
                                            {0, 0, 1, 0.1f, 0, 0, 1, 0.2f, 0, 0, 1, 0.3f}),
                                      track(ase::Channel::kScale, ase::Controller::kSampled, 7, {0},
                                            {1, 1, std::nanf(""), 0, 0, 0, 0})});
  bool layout = false, order = false, nonfinite = false;
  for (const Diagnostic& d : f.diags.entries()) {
    if (d.code == "anim.track-layout") layout = d.line == 9 && d.column == 2;
    if (d.code == "anim.key-order") order = d.line == 12;
    if (d.code == "anim.non-finite-key") nonfinite = d.line == 10;
  }
  EXPECT_TRUE(layout);
  EXPECT_TRUE(order);
  EXPECT_TRUE(nonfinite);
  // The duplicate tick's delta is folded in, not lost: 0.1 + 0.2 + 0.3 about Z at tick 160.
  const NodeTracks& nt = f.scene.animation.clips[0].tracks[0];
  EXPECT_NEAR(std::abs(glm::dot(nt.rotation.values.back(), quat_from_axis_angle({0, 0, 1}, 0.6f))), 1.f, kExact);
}

TEST(ImportAnimation, UnknownNodeWarns) {
  Fixture f = single_node(Mat4(1.f), {});
  ase::Document doc = f.doc;
  doc.objects[0].tm_animations[0].node_name = "Nobody";
  doc.objects[0].tm_animations[0].tracks.push_back(
      track(ase::Channel::kPosition, ase::Controller::kSampled, 3, {0}, {0, 0, 0}));
  Diagnostics d;
  import_ase_animation(doc, f.scene, d);
  ASSERT_EQ(d.warning_count(), 1u);
  EXPECT_EQ(d.entries()[0].code, "anim.unknown-node");
}

TEST(LectureFormulas, LocalFromWorld) {
  // Parent world: X → (0,1,0), Y → (−1,0,0), at (10,0,0); child world: same rows at (10,5,0).
  // Local = World · Parent⁻¹: its translation t solves t·R_P + (10,0,0) = (10,5,0),
  // i.e. (−t.y, t.x, 0) = (0,5,0): t = (5,0,0), rotation identity.
  ase::Document doc;
  doc.has_scene = true;
  auto object = [](const char* name, const char* parent, Vec3 r0, Vec3 r1, Vec3 r2, Vec3 r3) {
    ase::Object o;
    o.kind = ase::ObjectKind::kHelper;
    o.name = name;
    if (parent) o.parent = parent, o.has_parent = true;
    ase::NodeTm tm;
    tm.node_name = name;
    tm.row[0] = r0, tm.row[1] = r1, tm.row[2] = r2, tm.row[3] = r3;
    for (bool& h : tm.has_row) h = true;
    o.tms.push_back(tm);
    return o;
  };
  doc.objects.push_back(object("P", nullptr, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, {10, 0, 0}));
  doc.objects.push_back(object("C", "P", {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, {10, 5, 0}));
  Diagnostics diags;
  const Scene s = import_ase(doc, ImportOptions{}, diags);
  ASSERT_EQ(s.nodes.size(), 2u);
  expect_mat_near(s.nodes[1].local, mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 0, 0}), kExact);
  // And back: World = Local · ParentWorld through the pose job.
  const PoseBindings b = PoseBindings::build(s, s.animation.clips.empty() ? nullptr : &s.animation.clips[0]);
  std::vector<Mat4> l(2), w(2);
  ASSERT_TRUE((PoseJob{&s, s.animation.clips.empty() ? nullptr : &s.animation.clips[0], &b, 0.0, {}, l, w}.Run()));
  expect_mat_near(w[1], s.nodes[1].world, kExact);
}

// SCENE_FIRSTFRAME 2000000000 · 160 ticks per frame passes 2^31: the start tick
// must not wrap (UBSan) into a negative time that would put a held key before
// the keys written (at ticks 0 and 160, both before the start).
TEST(ImportAnimation, HugeFirstFrameDoesNotWrapTheStartTick) {
  Fixture f;
  f.doc.has_scene = true;
  f.doc.scene.first_frame = 2000000000;
  f.doc.scene.last_frame = 2000000010;
  ase::Object o;
  o.name = "N";
  ase::NodeTm tm;
  tm.node_name = "N";
  for (int i = 0; i < 4; ++i) tm.row[i] = Vec3(Mat4(1.f)[i]);
  o.tms.push_back(tm);
  ase::TmAnimation a;
  a.node_name = "N";
  a.tracks = {track(ase::Channel::kPosition, ase::Controller::kSampled, 3, {0, 160}, {1, 2, 3, 4, 5, 6})};
  o.tm_animations.push_back(a);
  f.doc.objects.push_back(o);
  Node n;
  n.name = "N";
  f.scene.nodes.push_back(n);
  f.scene.order = {0};
  f.scene.roots = {0};
  import_ase_animation(f.doc, f.scene, f.diags);
  ASSERT_EQ(f.scene.animation.clips.size(), 1u);
  const Clip& clip = f.scene.animation.clips[0];
  EXPECT_DOUBLE_EQ(clip.start_s, 2000000000.0 / 30.0);
  ASSERT_EQ(clip.tracks.size(), 1u);
  ASSERT_EQ(clip.tracks[0].position.times_s.size(), 2u);
  EXPECT_GE(clip.tracks[0].position.times_s.front(), 0.f);
}

}  // namespace
}  // namespace asekit::anim
