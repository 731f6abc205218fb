// A character bound to real models: clip mapping, clocks, attachments, hit
// volumes, model sharing, and bad input that needs the models.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "asekit/anim/pose.h"
#include "asekit/anim/time.h"
#include "asekit/character/loaded.h"
#include "asekit/core/file.h"
#include "asekit/import/load.h"
#include "character_test_util.h"
#include "test_paths.h"

namespace asekit::character {
namespace {

namespace fs = std::filesystem;

constexpr float kMatrixTol = 1e-4f;  // relative to the matrix's largest entry

const std::string kTinyDir = test::corpus("directx-sdk/Media/Tiny");
const std::string kAnimDir = test::corpus("directx-sdk/Direct3D/MultiAnimation");
const std::string kPistolDir = test::corpus("blitz3d/zenith/scare/models/pistol");
const std::string kMocapDir = test::corpus("assimp/models/ASE");

// A fresh folder for character files (dir_, write()), removed at the end of the test.
class CharacterFiles : public test_util::TempDirTest {
 protected:
  bool load(const std::string& path, LoadedCharacter& out, Diagnostics& d, ModelCache* cache = nullptr) {
    LoadOptions o;
    o.axes = Axes::kGL;
    o.search_dirs = {kTinyDir, kAnimDir, kPistolDir, kMocapDir};
    o.cache = cache;
    return load_character(path, o, out, d);
  }
};

std::string all(const Diagnostics& d) {
  std::string s;
  for (const Diagnostic& x : d.entries()) s += format(x) + "\n";
  return s;
}

float max_abs(const Mat4& m) {
  float v = 0.f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) v = std::max(v, std::abs(m[c][r]));
  return v;
}

::testing::AssertionResult near(const Mat4& a, const Mat4& b) {
  const float scale = std::max(1.f, std::max(max_abs(a), max_abs(b)));
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      if (!(std::abs(a[c][r] - b[c][r]) <= kMatrixTol * scale))
        return ::testing::AssertionFailure() << "entry [" << c << "][" << r << "]: " << a[c][r] << " vs " << b[c][r];
    }
  return ::testing::AssertionSuccess();
}

// The source's own pose at source time t, by the plain PoseJob (no ClipSet).
struct SourcePose {
  std::vector<Mat4> locals, worlds;
};
SourcePose source_pose(const Scene& s, const asekit::Clip& clip, double t) {
  SourcePose p{std::vector<Mat4>(s.nodes.size()), std::vector<Mat4>(s.nodes.size())};
  const anim::PoseBindings b = anim::PoseBindings::build(s, &clip);
  anim::PoseJob job{&s, &clip, &b, t, {}, p.locals, p.worlds};
  EXPECT_TRUE(job.Run());
  return p;
}

Scene load_scene(const std::string& path) {
  Scene s;
  Diagnostics d(path);
  ImportOptions o;
  o.axes = Axes::kGL;
  o.model_path = path;
  EXPECT_TRUE(load_model_file(path, o, s, d));
  return s;
}

const char* kMocap = R"({"asekit_character": 1, "model": "MotionCaptureROM.ase",
  "clips": [{"name": "early", "start_frame": 100, "end_frame": 400},
            {"name": "late", "start_frame": 900.5, "end_frame": 1300, "loop": false, "speed": 2}]})";

TEST_F(CharacterFiles, MocapClipTimeMapsOntoTheSourceRange) {
  LoadedCharacter c;
  Diagnostics d;
  ASSERT_TRUE(load(write("mocap.character.json", kMocap), c, d)) << all(d);
  EXPECT_FALSE(d.has_errors()) << all(d);
  const Scene src = load_scene(kMocapDir + "/MotionCaptureROM.ase");
  const double fps = src.time.frames_per_second;
  ASSERT_EQ(c.clips->clips().size(), 2u);
  const double starts[] = {100.0 / fps, 900.5 / fps};
  const double durations[] = {300.0 / fps, 399.5 / fps};
  std::vector<Mat4> locals(c.model->nodes.size()), worlds(c.model->nodes.size());
  for (std::size_t ci = 0; ci < 2; ++ci) {
    EXPECT_NEAR(c.clips->clips()[ci].duration_s(), durations[ci], 1e-9);
    for (double t : {0.0, 0.37, 2.5, durations[ci]}) {
      ASSERT_TRUE(c.clips->sample(ci, t, locals, worlds));
      const SourcePose want = source_pose(src, src.animation.clips[0], starts[ci] + t);
      for (std::size_t n = 0; n < worlds.size(); ++n) EXPECT_TRUE(near(worlds[n], want.worlds[n])) << ci << " t " << t << " node " << n;
    }
  }
}

TEST_F(CharacterFiles, ClockAtSpeedWrapsOrHolds) {
  LoadedCharacter c;
  Diagnostics d;
  ASSERT_TRUE(load(write("mocap.character.json", kMocap), c, d)) << all(d);
  for (std::size_t ci = 0; ci < 2; ++ci) {
    const anim::ClipView& v = c.clips->clips()[ci];
    anim::Clock clock(0.0, v.duration_s(), 30.0, v.loop ? anim::PlayMode::kLoop : anim::PlayMode::kOnce);
    clock.set_speed(v.speed);
    double tau = 0.0;
    for (double dt : {0.5, 1.25, 3.0, 7.0, 11.0}) {
      clock.advance(dt);
      tau += dt;
      const double s_tau = v.speed * tau;
      const double want = v.loop ? std::fmod(s_tau, v.duration_s()) : std::min(s_tau, v.duration_s());
      EXPECT_NEAR(clock.time_s(), want, 1e-9) << v.name << " after " << tau;
    }
  }
}

const char* kTiny = R"({"asekit_character": 1, "name": "Tiny", "model": "tiny.x",
  "animation_sources": [{"file": "tiny_4anim.x", "prefix": "4anim/"}],
  "root_bone": "Bip01",
  "clips": [
    {"name": "walk", "source": "4anim/Walk", "start_frame": 5, "end_frame": 25,
     "events": [{"frame": 7, "name": "footstep", "bone": "Bip01_L_Foot", "data": {"side": "left"}},
                {"frame": 5, "name": "start"}]},
    {"name": "jog", "source": "4anim/Jog", "start_frame": 10, "end_frame": 60, "loop": false},
    {"name": "own", "start_frame": 0, "end_frame": 20}],
  "masks": [{"name": "upper", "include": ["Bip01_Spine1"], "exclude": ["Bip01_L_Clavicle"]}],
  "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01_R_Hand",
                   "translation": [3, -2, 1], "rotation_deg": [90, 30, -45], "scale": 2.5}],
  "hit_volumes": [{"name": "head", "bone": "Bip01_Head", "shape": "sphere", "center": [1, 2, 3], "radius": 8}]})";

TEST_F(CharacterFiles, TinyClipsFromAnotherFileBindByName) {
  LoadedCharacter c;
  Diagnostics d;
  ASSERT_TRUE(load(write("tiny.character.json", kTiny), c, d)) << all(d);
  EXPECT_FALSE(d.has_errors()) << all(d);
  const Scene src = load_scene(kAnimDir + "/tiny_4anim.x");
  const double fps = src.time.frames_per_second;
  const struct { std::size_t view, source_clip; double start_frame; } cases[] = {{0, 1, 5}, {1, 2, 10}};
  ASSERT_EQ(src.animation.clips[1].name, "Walk");
  ASSERT_EQ(src.animation.clips[2].name, "Jog");
  std::vector<Mat4> locals(c.model->nodes.size()), worlds(c.model->nodes.size());
  std::size_t compared = 0;
  for (const auto& k : cases) {
    const asekit::Clip& clip = src.animation.clips[k.source_clip];
    for (double t : {0.0, 0.2, 0.61}) {
      ASSERT_TRUE(c.clips->sample(k.view, t, locals, worlds));
      const SourcePose want = source_pose(src, clip, k.start_frame / fps + t);
      // Fully tracked nodes: the local is the source's, whatever the two files' binds.
      for (const NodeTracks& tr : clip.tracks) {
        if (tr.position.empty() || tr.rotation.empty() || tr.scale.empty()) continue;
        const std::int32_t m = c.model->find_node(src.nodes[static_cast<std::size_t>(tr.node)].name);
        ASSERT_NE(m, kNone);
        if (m == c.clips->root_node()) continue;  // root motion: keep, but the root is compared below
        EXPECT_TRUE(near(locals[static_cast<std::size_t>(m)], want.locals[static_cast<std::size_t>(tr.node)]))
            << src.nodes[static_cast<std::size_t>(tr.node)].name << " t " << t;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100u);
  // Events: clip time = (frame − start) / fps, sorted, ids map back to the file's order.
  const anim::ClipView& walk = c.clips->clips()[0];
  ASSERT_EQ(walk.event_times_s.size(), 2u);
  EXPECT_NEAR(walk.event_times_s[0], 0.0, 1e-12);
  EXPECT_NEAR(walk.event_times_s[1], 2.0 / fps, 1e-12);
  EXPECT_EQ(c.event(0, 0).name, "start");
  EXPECT_EQ(c.event(0, 1).name, "footstep");
  EXPECT_EQ(c.model->nodes[static_cast<std::size_t>(c.clips->root_node())].name, "Bip01");
  EXPECT_TRUE(c.clips->clips()[0].loop);
  EXPECT_FALSE(c.clips->clips()[1].loop);
}

TEST_F(CharacterFiles, MaskIsIncludeSubtreesMinusExcludeSubtrees) {
  LoadedCharacter c;
  Diagnostics d;
  ASSERT_TRUE(load(write("tiny.character.json", kTiny), c, d)) << all(d);
  const Scene& s = *c.model;
  ASSERT_EQ(c.masks.size(), 1u);
  const auto under = [&](std::int32_t n, const char* root) {
    for (; n != kNone; n = s.nodes[static_cast<std::size_t>(n)].parent)
      if (s.nodes[static_cast<std::size_t>(n)].name == root) return true;
    return false;
  };
  std::vector<std::int32_t> want;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const auto n = static_cast<std::int32_t>(i);
    if (under(n, "Bip01_Spine1") && !under(n, "Bip01_L_Clavicle")) want.push_back(n);
  }
  EXPECT_EQ(c.masks[0], want);
  EXPECT_GT(want.size(), 10u);
}

// An offset built from explicit rotation matrices, independently of offset_matrix.
Mat4 reference_offset(Vec3 t, Vec3 deg, float scale) {
  const auto rad = [](float d) { return d * 3.14159265358979f / 180.f; };
  const float cx = std::cos(rad(deg.x)), sx = std::sin(rad(deg.x));
  const float cy = std::cos(rad(deg.y)), sy = std::sin(rad(deg.y));
  const float cz = std::cos(rad(deg.z)), sz = std::sin(rad(deg.z));
  // Columns (glm): X turns Y toward Z, Y turns Z toward X, Z turns X toward Y.
  const Mat4 rx(1, 0, 0, 0, 0, cx, sx, 0, 0, -sx, cx, 0, 0, 0, 0, 1);
  const Mat4 ry(cy, 0, -sy, 0, 0, 1, 0, 0, sy, 0, cy, 0, 0, 0, 0, 1);
  const Mat4 rz(cz, sz, 0, 0, -sz, cz, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
  Mat4 s(scale);
  s[3][3] = 1.f;
  Mat4 tr(1.f);
  tr[3] = Vec4(t, 1.f);
  return tr * rz * ry * rx * s;
}

TEST_F(CharacterFiles, PistolFollowsTheRightHand) {
  LoadedCharacter c;
  Diagnostics d;
  ASSERT_TRUE(load(write("tiny.character.json", kTiny), c, d)) << all(d);
  ASSERT_EQ(c.attachments.size(), 1u);
  const LoadedAttachment& a = c.attachments[0];
  EXPECT_EQ(c.model->nodes[static_cast<std::size_t>(a.bone)].name, "Bip01_R_Hand");
  EXPECT_FALSE(a.model->nodes.empty());
  // tiny.x is Direct3D (left-handed, Y up), loaded here as GL (right-handed, Y
  // up): the file's offset is conjugated by that change of basis, z → −z.
  const Mat4 flip_z(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);
  const Mat4 offset = flip_z * reference_offset({3, -2, 1}, {90, 30, -45}, 2.5f) * flip_z;
  EXPECT_TRUE(near(a.offset, offset));
  // The X rotation by +90° turns +Y into +Z.
  EXPECT_TRUE(near(offset_matrix(Vec3(0.f), {90, 0, 0}, 1.f) * Mat4(1.f), reference_offset({0, 0, 0}, {90, 0, 0}, 1.f)));
  EXPECT_NEAR((offset_matrix(Vec3(0.f), {90, 0, 0}, 1.f) * Vec4(0, 1, 0, 0)).z, 1.f, 1e-6f);
  std::vector<Mat4> locals(c.model->nodes.size()), worlds(c.model->nodes.size());
  Mat4 previous(0.f);
  for (std::size_t clip = 0; clip < 3; ++clip) {
    for (double t : {0.0, 0.3, 0.55}) {
      ASSERT_TRUE(c.clips->sample(clip, t, locals, worlds));
      const Mat4 hand = worlds[static_cast<std::size_t>(a.bone)];
      const Mat4 w = attachment_world(a, worlds);
      EXPECT_TRUE(near(w, hand * offset)) << clip << " " << t;
      // The hand moves: the check is not of a constant.
      EXPECT_FALSE(near(w, previous));
      previous = w;
      // Hit volume: the sphere's centre is the bone's world times the centre.
      const WorldShape ws = pose_hit_volume(c, c.hit_volumes[0], worlds);
      const Vec3 want = Vec3(worlds[static_cast<std::size_t>(c.hit_volumes[0].bone)] * Vec4(1, 2, -3, 1));
      EXPECT_NEAR(glm::length(ws.center - want), 0.f, 1e-3f);
    }
  }
}

// The change of basis from Max's axes to `a`, written out by hand from
// core/axes.h's table (columns: the images of Max's X, Y, Z).
Mat4 from_max(Axes a) {
  if (a == Axes::kD3D) return Mat4(1, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1);   // (x, z, y)
  if (a == Axes::kGL) return Mat4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);   // (x, z, −y)
  return Mat4(1.f);
}

// A world matrix of a scene loaded in `loaded` axes, expressed in `native` axes.
Mat4 to_native(const Mat4& m, Axes loaded, Axes native) {
  const Mat4 b = from_max(loaded) * glm::inverse(from_max(native));  // native → loaded
  return glm::inverse(b) * m * b;
}

struct AxesCase {
  const char* character;
  const char* bone;
  Axes native;
};

// The same character file poses its attachment the same, in the model file's own
// axes, whatever axes it is loaded in (the offset is in those axes, docs/character.md).
TEST_F(CharacterFiles, AttachmentOffsetMeansTheSameForEveryLoadAxes) {
  const AxesCase cases[] = {
      {R"({"asekit_character": 1, "model": "tiny.x",
          "animation_sources": [{"file": "tiny_4anim.x", "prefix": "4anim/"}],
          "clips": [{"name": "walk", "source": "4anim/Walk"}],
          "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01_R_Hand",
                           "translation": [3, -2, 1], "rotation_deg": [90, 30, -45], "scale": 2.5}],
          "hit_volumes": [{"name": "hand", "bone": "Bip01_R_Hand", "shape": "box", "center": [1, 2, 3],
                           "half_extents": [1, 2, 4], "rotation_deg": [20, 0, 70]}]})",
       "Bip01_R_Hand", Axes::kD3D},
      {R"({"asekit_character": 1, "model": "MotionCaptureROM.ase", "clips": [{"name": "all"}],
          "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01 R Hand",
                           "translation": [3, -2, 1], "rotation_deg": [90, 30, -45], "scale": 2.5}],
          "hit_volumes": [{"name": "hand", "bone": "Bip01 R Hand", "shape": "box", "center": [1, 2, 3],
                           "half_extents": [1, 2, 4], "rotation_deg": [20, 0, 70]}]})",
       "Bip01 R Hand", Axes::kMax},
  };
  for (const AxesCase& k : cases) {
    const std::string path = write("c.character.json", k.character);
    std::vector<Mat4> attached, hand;
    std::vector<Vec3> corners;
    for (Axes axes : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
      LoadOptions o;
      o.axes = axes;
      o.search_dirs = {kTinyDir, kAnimDir, kPistolDir, kMocapDir};
      LoadedCharacter c;
      Diagnostics d;
      ASSERT_TRUE(load_character(path, o, c, d)) << all(d);
      ASSERT_FALSE(d.has_errors()) << all(d);
      ASSERT_EQ(c.attachments.size(), 1u);
      ASSERT_EQ(c.attachments[0].model->axes, axes);
      std::vector<Mat4> locals(c.model->nodes.size()), worlds(c.model->nodes.size());
      for (double t : {0.0, 0.4}) {
        ASSERT_TRUE(c.clips->sample(0, t, locals, worlds));
        attached.push_back(to_native(attachment_world(c.attachments[0], worlds), axes, k.native));
        hand.push_back(to_native(worlds[static_cast<std::size_t>(c.model->find_node(k.bone))], axes, k.native));
        const WorldShape box = pose_hit_volume(c, c.hit_volumes[0], worlds);
        const Mat4 back = glm::inverse(from_max(axes) * glm::inverse(from_max(k.native)));
        corners.push_back(Vec3(back * Vec4(box.center + box.axes[0] - box.axes[1] + box.axes[2], 1.f)));
      }
    }
    ASSERT_EQ(attached.size(), 6u);
    for (std::size_t i = 2; i < attached.size(); ++i) {
      EXPECT_TRUE(near(hand[i], hand[i % 2])) << k.bone << " load " << i / 2;
      EXPECT_TRUE(near(attached[i], attached[i % 2])) << k.bone << " load " << i / 2;
      EXPECT_NEAR(glm::length(corners[i] - corners[i % 2]), 0.f, 1e-3f * std::max(1.f, glm::length(corners[i % 2])));
    }
    // By hand, in the native axes: the attachment is the hand's world times the
    // offset built from explicit rotations.
    EXPECT_TRUE(near(attached[1], hand[1] * reference_offset({3, -2, 1}, {90, 30, -45}, 2.5f)));
  }
}

// A 90° rotation_deg about X turns the attachment's +Y into the bone's +Z, in the
// model file's own axes, also when tiny.x (Direct3D, left-handed) is loaded as GL.
TEST_F(CharacterFiles, NinetyDegreesAboutXTurnsYIntoZInTheFilesAxes) {
  const std::string path = write("c.character.json", R"({"asekit_character": 1, "model": "tiny.x",
      "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01_R_Hand", "rotation_deg": [90, 0, 0]}]})");
  for (Axes axes : {Axes::kD3D, Axes::kGL, Axes::kMax}) {
    LoadOptions o;
    o.axes = axes;
    o.search_dirs = {kTinyDir, kPistolDir};
    LoadedCharacter c;
    Diagnostics d;
    ASSERT_TRUE(load_character(path, o, c, d)) << all(d);
    ASSERT_EQ(c.attachments.size(), 1u);
    std::vector<Mat4> locals(c.model->nodes.size()), worlds(c.model->nodes.size());
    const anim::PoseBindings rest = anim::PoseBindings::build(*c.model, nullptr);
    ASSERT_TRUE((anim::PoseJob{c.model.get(), nullptr, &rest, 0.0, {}, locals, worlds}.Run()));
    const Mat4 w = to_native(attachment_world(c.attachments[0], worlds), axes, Axes::kD3D);
    const Mat4 bone = to_native(worlds[static_cast<std::size_t>(c.attachments[0].bone)], axes, Axes::kD3D);
    const Vec3 y_turned = Vec3(w * Vec4(0, 1, 0, 0));
    const Vec3 bone_z = Vec3(bone * Vec4(0, 0, 1, 0));
    EXPECT_NEAR(glm::length(y_turned - bone_z), 0.f, 1e-4f * glm::length(bone_z)) << to_string(axes);
    // The origin stays at the bone's (no translation).
    EXPECT_NEAR(glm::length(Vec3(w[3]) - Vec3(bone[3])), 0.f, 1e-3f);
  }
}

// Without --axes the model keeps its own convention, and what it names (an X
// attachment on an ASE model) is loaded in the model's, not its own.
TEST_F(CharacterFiles, AttachmentsLoadInTheModelsAxes) {
  const std::string path = write("c.character.json", R"({"asekit_character": 1, "model": "MotionCaptureROM.ase",
      "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01 R Hand"}]})");
  LoadOptions o;
  o.axes_from_format = true;
  o.search_dirs = {kPistolDir, kMocapDir};
  LoadedCharacter c;
  Diagnostics d;
  ASSERT_TRUE(load_character(path, o, c, d)) << all(d);
  ASSERT_EQ(c.attachments.size(), 1u);
  EXPECT_EQ(c.model->axes, Axes::kMax);
  EXPECT_EQ(c.attachments[0].model->axes, Axes::kMax);
}

// LoadOptions::up (the CLI's --up) turns the model and its animation sources as
// one: every posed world, the attachment and the hit volume are R times their
// pose without it, and tiny_4anim.x (stored Z-up) stands: its head is above its
// foot along +Y by most of their distance. Attached models are not turned.
TEST_F(CharacterFiles, UpTurnsModelAndSourcesTogether) {
  const struct {
    const char* text;
    bool stands;  // tiny_4anim.x is stored Z-up; tiny.x is not, so it lies down instead
  } kCases[] = {
      // The model plays its own clip.
      {R"({"asekit_character": 1, "model": "tiny_4anim.x", "clips": [{"name": "walk", "source": "Walk"}],
          "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01_R_Hand", "translation": [3, -2, 1]}],
          "hit_volumes": [{"name": "head", "bone": "Bip01_Head", "shape": "sphere", "center": [1, 2, 3], "radius": 8}]})", true},
      // Clips from another file: the source is turned with the model.
      {R"({"asekit_character": 1, "model": "tiny.x",
          "animation_sources": [{"file": "tiny_4anim.x", "prefix": "4anim/"}],
          "clips": [{"name": "walk", "source": "4anim/Walk"}],
          "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01_R_Hand", "translation": [3, -2, 1]}],
          "hit_volumes": [{"name": "head", "bone": "Bip01_Head", "shape": "sphere", "center": [1, 2, 3], "radius": 8}]})", false},
  };
  for (const auto& k : kCases) {
    const std::string path = write("c.character.json", k.text);
    LoadedCharacter plain, up;
    Diagnostics d;
    LoadOptions o;
    o.axes = Axes::kGL;
    o.search_dirs = {kTinyDir, kAnimDir, kPistolDir};
    ASSERT_TRUE(load_character(path, o, plain, d)) << all(d);
    o.up = UpAxis::kZ;
    ASSERT_TRUE(load_character(path, o, up, d)) << all(d);
    ASSERT_FALSE(d.has_errors()) << all(d);
    ASSERT_EQ(up.attachments.size(), 1u);
    ASSERT_EQ(up.hit_volumes.size(), 1u);
    EXPECT_EQ(up.attachments[0].model->nodes[0].local, plain.attachments[0].model->nodes[0].local);
    // The rotation --up z means for a Direct3D file: its +Z becomes +Y (GL here).
    const Mat4 r = rotation_between(convert_point(Axes::kGL, to_max_point(Axes::kD3D, Vec3(0, 0, 1))),
                                    convert_point(Axes::kGL, to_max_point(Axes::kD3D, Vec3(0, 1, 0))));
    const std::size_t n = up.model->nodes.size();
    std::vector<Mat4> locals(n), w_plain(n), w_up(n);
    for (double t : {0.0, 0.37}) {
      ASSERT_TRUE(plain.clips->sample(0, t, locals, w_plain));
      ASSERT_TRUE(up.clips->sample(0, t, locals, w_up));
      for (std::size_t i = 0; i < n; ++i) EXPECT_TRUE(near(w_up[i], r * w_plain[i])) << up.model->nodes[i].name;
      EXPECT_TRUE(near(attachment_world(up.attachments[0], w_up), r * attachment_world(plain.attachments[0], w_plain)));
      const Vec3 c_up = pose_hit_volume(up, up.hit_volumes[0], w_up).center;
      const Vec3 c_plain = pose_hit_volume(plain, plain.hit_volumes[0], w_plain).center;
      EXPECT_LT(glm::length(c_up - Vec3(r * Vec4(c_plain, 1.f))), 1e-3f * std::max(1.f, glm::length(c_plain)));
    }
    if (k.stands) {
      const Vec3 head(w_up[static_cast<std::size_t>(up.model->find_node("Bip01_Head"))][3]);
      const Vec3 foot(w_up[static_cast<std::size_t>(up.model->find_node("Bip01_L_Foot"))][3]);
      EXPECT_GT(head.y - foot.y, 0.8f * glm::length(head - foot)) << "tiny_4anim stands with up z";
    }
  }
}

TEST_F(CharacterFiles, AttachmentModelsAreSharedThroughTheCache) {
  ModelCache cache;
  LoadedCharacter a, b;
  Diagnostics d;
  ASSERT_TRUE(load(write("a.character.json", kTiny), a, d, &cache));
  ASSERT_TRUE(load(write("b.character.json", kTiny), b, d, &cache));
  ASSERT_EQ(a.attachments.size(), 1u);
  EXPECT_EQ(a.attachments[0].model.get(), b.attachments[0].model.get());
  EXPECT_EQ(a.model.get(), b.model.get());
  EXPECT_EQ(cache.size(), 3u);  // tiny.x, tiny_4anim.x, pistol.x
}

TEST_F(CharacterFiles, UnboundTracksAreReportedOncePerSource) {
  // MotionCaptureROM's biped names ("Bip01 L Foot") are not tiny's ("Bip01_L_Foot").
  LoadedCharacter c;
  Diagnostics d;
  ASSERT_TRUE(load(write("t.character.json", R"({"asekit_character": 1, "model": "tiny.x",
      "animation_sources": [{"file": "MotionCaptureROM.ase", "prefix": "mocap/"}],
      "clips": [{"name": "a", "source": "mocap/"}, {"name": "b", "source": "mocap/", "start_frame": 10}]})"),
                   c, d)) << all(d);
  std::size_t unbound = 0;
  for (const Diagnostic& x : d.entries()) unbound += x.code == "character.unbound-tracks";
  EXPECT_EQ(unbound, 1u) << all(d);
  EXPECT_FALSE(d.has_errors()) << all(d);
}

struct BadLoad {
  const char* name;
  const char* text;
  const char* code;
  const char* at;
  bool loads;
};

const BadLoad kBadLoads[] = {
    {"unknown source clip", R"({"asekit_character": 1, "model": "tiny.x", "clips": [{"name": "w", "source": "Run"}]})",
     "character.unknown-source", "\"Run\"", true},
    {"unknown bone", R"({"asekit_character": 1, "model": "tiny.x", "root_bone": "Tail"})", "character.unknown-bone",
     "\"Tail\"", true},
    {"event bone", R"({"asekit_character": 1, "model": "tiny.x", "clips": [{"name": "w", "events": [{"frame": 1, "name": "e", "bone": "Wing"}]}]})",
     "character.unknown-bone", "\"Wing\"", true},
    {"frames outside", R"({"asekit_character": 1, "model": "tiny.x", "clips": [{"name": "w", "start_frame": 0, "end_frame": 9000}]})",
     "character.range", "9000", true},
    {"model outside", R"({"asekit_character": 1, "model": "../../etc/passwd"})", "character.path", "\"../../etc/passwd\"", false},
    {"absolute", R"({"asekit_character": 1, "model": "tiny.x", "attachments": [{"name": "p", "model": "/etc/passwd", "bone": "Bip01"}]})",
     "character.path", "\"/etc/passwd\"", true},
    {"missing file", R"({"asekit_character": 1, "model": "tiny.x", "animation_sources": [{"file": "nope.x"}]})",
     "character.path", "\"nope.x\"", true},
    {"source fails to load", R"({"asekit_character": 1, "model": "tiny.x", "animation_sources": [{"file": "not_a_model.txt"}]})",
     "character.source-load", "\"not_a_model.txt\"", true},
    {"mask root", R"({"asekit_character": 1, "model": "tiny.x", "masks": [{"name": "m", "include": ["Tail"]}]})",
     "character.unknown-bone", "\"Tail\"", true},
    {"attachment bone", R"({"asekit_character": 1, "model": "tiny.x", "attachments": [{"name": "p", "model": "pistol.x", "bone": "Claw"}]})",
     "character.unknown-bone", "\"Claw\"", true},
};

using test_util::find_loc;

TEST_F(CharacterFiles, BadInputNeedingTheModels) {
  write("not_a_model.txt", "hello\n");
  for (const BadLoad& b : kBadLoads) {
    SCOPED_TRACE(b.name);
    LoadedCharacter c;
    Diagnostics d;
    const std::string path = write("bad.character.json", b.text);
    EXPECT_EQ(load(path, c, d), b.loads) << all(d);
    const auto it = std::find_if(d.entries().begin(), d.entries().end(), [&](const Diagnostic& x) { return x.code == b.code; });
    ASSERT_NE(it, d.entries().end()) << all(d);
    EXPECT_EQ(it->file, path);
    const SourceLoc want = find_loc(b.text, b.at);
    EXPECT_EQ(it->line, want.line) << all(d);
    EXPECT_EQ(it->column, want.column) << all(d);
  }
}

TEST_F(CharacterFiles, SymlinksCannotLeaveTheFolders) {
  fs::create_symlink(kPistolDir + "/pistol.x", dir_ / "gun.x");
  const std::string path = write("s.character.json", R"({"asekit_character": 1, "model": "gun.x"})");
  LoadedCharacter c;
  Diagnostics d;
  LoadOptions none;  // no search folders: the link's target is outside
  EXPECT_FALSE(load_character(path, none, c, d));
  ASSERT_FALSE(d.entries().empty());
  EXPECT_EQ(d.entries()[0].code, "character.path");
  Diagnostics d2;
  LoadOptions allowed;
  allowed.search_dirs = {kPistolDir};
  EXPECT_TRUE(load_character(path, allowed, c, d2)) << all(d2);
}

}  // namespace
}  // namespace asekit::character
