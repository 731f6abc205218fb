// Invariants over every animated ASE file of the shared corpus, and the
// project's hand-made fixtures (tests/fixtures/anim/).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "asekit/anim/pose.h"
#include "asekit/anim/vertex_anim.h"
#include "asekit/import/import_ase.h"
#include "test_paths.h"

namespace asekit::anim {
namespace {

// NODE_TM and the samples are printed with 4 decimals: each entry is off by up
// to 5e-5, a rotation by up to ~2e-4 rad (gen_ase.py's docstring measures the
// same). A world composed through a hierarchy accumulates that per level, each
// ancestor's rotation error scaled by its lever arm to the node. Allowed: 1e-3
// on the axis rows; on the translation 1e-3 plus, per ancestor a,
// 1e-4 + 2e-4·|p_node − p_a|.
constexpr float kRowTol = 1e-3f;
constexpr float kPosTolAbs = 1e-3f;
constexpr float kPosTolPerLevel = 1e-4f;
constexpr float kRotRounding = 2e-4f;

float position_tolerance(const Scene& s, std::size_t i) {
  const Vec3 p(s.nodes[i].world[3]);
  float tol = kPosTolAbs;
  for (std::int32_t a = s.nodes[i].parent; a != kNone; a = s.nodes[static_cast<std::size_t>(a)].parent)
    tol += kPosTolPerLevel + kRotRounding * glm::length(p - Vec3(s.nodes[static_cast<std::size_t>(a)].world[3]));
  return tol;
}

bool has_tm_animation(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return s.find("TM_ANIMATION") != std::string::npos;
}

std::vector<std::string> animated_corpus_files() {
  std::vector<std::string> out;
  const std::filesystem::path root(ASEKIT_CORPUS_DIR);
  if (!std::filesystem::exists(root)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".ase" && has_tm_animation(e.path())) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Scene load(const std::string& path, Axes axes = Axes::kMax) {
  Scene s;
  Diagnostics d(path);
  ImportOptions o;
  o.axes = axes;
  o.model_path = path;
  o.resolve_textures = false;
  EXPECT_TRUE(load_ase_file(path, o, s, d)) << path;
  return s;
}

struct Posed {
  std::vector<Mat4> locals, worlds;
};

class Poser {
 public:
  explicit Poser(const Scene& s)
      : s_(s), clip_(s.animation.clips.empty() ? nullptr : &s.animation.clips[0]),
        b_(PoseBindings::build(s, clip_)) {}
  Posed at(double t) const {
    Posed p{std::vector<Mat4>(s_.nodes.size()), std::vector<Mat4>(s_.nodes.size())};
    PoseJob job{&s_, clip_, &b_, t, {}, p.locals, p.worlds};
    EXPECT_TRUE(job.Run());
    return p;
  }
  const Clip* clip() const { return clip_; }

 private:
  const Scene& s_;
  const Clip* clip_;
  PoseBindings b_;
};

float max_row_diff(const Mat4& a, const Mat4& b) {
  float d = 0.f;
  for (int c = 0; c < 3; ++c) d = std::max(d, glm::length(Vec3(a[c]) - Vec3(b[c])));
  return d;
}

TEST(AnimCorpus, FirstFrameReproducesNodeTm) {
  const auto files = animated_corpus_files();
  ASSERT_GE(files.size(), 8u) << "expected the corpus' animated files under " << ASEKIT_CORPUS_DIR;
  for (const std::string& path : files) {
    const Scene s = load(path);
    ASSERT_FALSE(s.animation.clips.empty()) << path;
    const Poser poser(s);
    const Posed p = poser.at(poser.clip()->start_s);
    std::size_t animated = poser.clip()->tracks.size();
    EXPECT_GT(animated, 0u) << path;
    float worst_row = 0.f, worst_pos = 0.f;
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
      const Node& n = s.nodes[i];
      const float row = max_row_diff(p.worlds[i], n.world);
      const float pos = glm::length(Vec3(p.worlds[i][3]) - Vec3(n.world[3]));
      const float pos_tol = position_tolerance(s, i);
      worst_row = std::max(worst_row, row);
      worst_pos = std::max(worst_pos, pos / pos_tol);
      EXPECT_LE(row, kRowTol) << path << " node " << n.name;
      EXPECT_LE(pos, pos_tol) << path << " node " << n.name;
      EXPECT_EQ(det3(p.worlds[i]) < 0.f, det3(n.world) < 0.f) << path << " node " << n.name << " mirroring";
    }
    std::printf("%-70s nodes %3zu animated %3zu worst row %.2e worst pos/tol %.2f\n",
                std::filesystem::path(path).filename().c_str(), s.nodes.size(), animated, worst_row, worst_pos);
  }
}

TEST(AnimCorpus, InterpolationIsContinuous) {
  const auto files = animated_corpus_files();
  ASSERT_GE(files.size(), 8u) << "expected the corpus' animated files under " << ASEKIT_CORPUS_DIR;
  for (const std::string& path : files) {
    const Scene s = load(path);
    const Poser poser(s);
    const double fps = s.time.frames_per_second;
    Posed prev_frame = poser.at(s.time.first_frame / fps);
    for (int f = s.time.first_frame; f < s.time.last_frame; ++f) {
      const Posed next_frame = poser.at((f + 1) / fps);
      Posed prev = prev_frame;
      for (int k = 1; k <= 4; ++k) {
        const Posed cur = poser.at((f + k / 4.0) / fps);
        for (std::size_t i = 0; i < s.nodes.size(); ++i) {
          // A quarter step may not move further than the whole step did (slerp
          // chords of a sub-arc are shorter), plus rounding.
          const float whole = glm::length(Vec3(next_frame.worlds[i][3]) - Vec3(prev_frame.worlds[i][3])) +
                              max_row_diff(next_frame.worlds[i], prev_frame.worlds[i]) *
                                  std::max(1.f, glm::length(Vec3(prev_frame.worlds[i][3])));
          const float part = glm::length(Vec3(cur.worlds[i][3]) - Vec3(prev.worlds[i][3])) +
                             max_row_diff(cur.worlds[i], prev.worlds[i]) *
                                 std::max(1.f, glm::length(Vec3(prev.worlds[i][3])));
          ASSERT_LE(part, whole + 1e-3f) << path << " node " << s.nodes[i].name << " frame " << f << "+" << k << "/4";
        }
        prev = cur;
      }
      prev_frame = next_frame;
    }
  }
}

TEST(AnimCorpus, TargetCameraFacesItsTargetAtEveryFrame) {
  for (const char* name : {"assimp/models/ASE/TargetCameraAnim.ase", "assimp/models/ASE/CameraRollAnim.ase"}) {
    for (Axes axes : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
      const Scene s = load(test::corpus(name), axes);
      const std::int32_t cam = s.find_node("Camera01"), tgt = s.find_node("Camera01.Target");
      ASSERT_NE(cam, kNone);
      ASSERT_NE(tgt, kNone);
      const Poser poser(s);
      float worst = 0.f;
      for (int f = s.time.first_frame; f <= s.time.last_frame; ++f) {
        const Posed p = poser.at(f / s.time.frames_per_second);
        const Vec3 to = glm::normalize(Vec3(p.worlds[tgt][3]) - Vec3(p.worlds[cam][3]));
        // The exported rotation samples already aim the camera (4-decimal axes):
        worst = std::max(worst, 1.f - glm::dot(view_direction(p.worlds[cam], axes), to));
        // and the helper aims it exactly.
        const Mat4 aimed = look_at_target(p.worlds[cam], p.worlds[tgt], axes);
        EXPECT_NEAR(glm::dot(view_direction(aimed, axes), to), 1.f, 1e-5f) << name << " frame " << f;
      }
      EXPECT_LT(worst, 1e-4f) << name << " " << to_string(axes);  // about 0.8° at most
    }
  }
}

TEST(AnimCorpus, KeyedControllersFile) {
  // janctf1support1.ase: Bezier position / scale with a single key at tick 3200
  // (constant), TCB rotation whose first key matches NODE_TM; Cylinder39 is mirrored.
  const Scene s = load(test::corpus("tremulous/models/mapobjects/transit/janctf1support1.ase"));
  const Poser poser(s);
  const std::int32_t c39 = s.find_node("Cylinder39");
  ASSERT_NE(c39, kNone);
  const Posed p0 = poser.at(0.0);
  EXPECT_LT(det3(p0.worlds[c39]), 0.f);
  const Posed p1 = poser.at(3200.0 / 4800.0);
  // The second TCB key turns the node by 0.5061 rad about its parent's Y.
  EXPECT_GT(max_row_diff(p0.worlds[c39], p1.worlds[c39]), 0.1f);
  EXPECT_LT(det3(p1.worlds[c39]), 0.f);
}

TEST(AnimFixtures, RotationAccumulationAndHoldFromFile) {
  // rot_hold.ase: node "Spin", NODE_TM = identity at (1,2,3). Rotation samples:
  //   tick 160: axis (0,0,1) 1.5708 → R = 90° about Z (Max rows (0,−1,0),(1,0,0),(0,0,1));
  //   tick 320: axis (1,0,0) 1.5708 → R·D = rows (0,0,1),(1,0,0),(0,1,0) (see
  //   test_import.cpp for the row arithmetic);
  //   nothing until tick 1600: axis (0,0,1) 1.5708 → rows (0,0,1)·Dz = (0,0,1),
  //   (1,0,0)·Dz = (0,−1,0), (0,1,0)·Dz = (1,0,0).
  // Position: (1,2,3) at tick 0 (written), (1,2,13) at tick 1600: held until 1440.
  const Scene s = load(test::fixture("anim/rot_hold.ase"));
  const Poser poser(s);
  const std::int32_t n = s.find_node("Spin");
  ASSERT_NE(n, kNone);
  auto world_at_tick = [&](double tick) { return poser.at(tick / 4800.0).worlds[n]; };
  const Mat4 r0 = world_at_tick(0);
  EXPECT_LT(max_row_diff(r0, s.nodes[n].world), 1e-5f);
  EXPECT_LT(max_row_diff(world_at_tick(320), mat_from_rows({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 2, 3})), 1e-4f);
  EXPECT_LT(max_row_diff(world_at_tick(1000), mat_from_rows({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 2, 3})), 1e-4f);
  EXPECT_NEAR(world_at_tick(1000)[3].z, 3.f, 1e-5f);  // held
  EXPECT_NEAR(world_at_tick(1520)[3].z, 8.f, 1e-4f);  // half the last step
  EXPECT_LT(max_row_diff(world_at_tick(1600), mat_from_rows({0, 0, 1}, {0, -1, 0}, {1, 0, 0}, {1, 2, 13})), 1e-4f);
}

TEST(AnimFixtures, MeshAnimationBlends) {
  // mesh_anim.ase: one triangle whose vertex 2 rises from z = 0 (tick 0) to z = 2 (tick 4800).
  const Scene s = load(test::fixture("anim/mesh_anim.ase"));
  ASSERT_EQ(s.meshes.size(), 1u);
  const Mesh& m = s.meshes[0];
  ASSERT_EQ(m.snapshots.size(), 2u);
  std::vector<Vec3> pos(m.positions.size()), nrm(m.positions.size());
  ASSERT_TRUE(blend_snapshots(m, 0.25, pos, nrm));
  float top = -1.f;
  for (const Vec3& p : pos) top = std::max(top, p.z);
  EXPECT_NEAR(top, 0.5f, 1e-5f);
  for (const Vec3& v : nrm) EXPECT_NEAR(glm::length(v), 1.f, 1e-5f);
}

}  // namespace
}  // namespace asekit::anim
