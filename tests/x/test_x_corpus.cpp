// Corpus invariants for every .x / .X file in ../shared/corpus: counts, a
// second independent count for the text files, clips that play, bind pose,
// and keyed matrices against FrameTransformMatrix.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/sampling.h"
#include "asekit/anim/skinning.h"
#include "asekit/import/import_x.h"
#include "x_test_util.h"

namespace asekit::test {
namespace {

// Bind pose and keyed-matrix checks, relative to the model's size where needed.
constexpr float kBindPoseResidual = 1e-3f;
constexpr float kBindPositionRel = 1e-4f;
constexpr float kKeyedMatrixTol = 2e-3f;

struct Expected {
  const char* path;
  std::size_t frames, meshes, vertices, faces, bones, clips, keys;
  bool errors;  // the file itself is broken (reported, not crashed)
};

// Counts from this parser, each confirmed independently: text files by
// line_scan() below (a different, line-based reader of the same file); the
// binary / compressed cube by equality with its text twin (test_x_parser);
// island.x, vinestart.x, sphere0.x, fromtruespace_bin32.x, mariorun.x, Dwarf.x,
// wall_with_pillars.x, cube_on_plane.x by their declared counts, which the parser
// checks against the values present (a short read is an error, none here).
const Expected kCorpus[] = {
    {"assimp/models-nonbsd/X/dwarf.x", 46, 1, 1479, 1896, 40, 1, 2100, false},
    {"assimp/models/X/test_cube_text.x", 2, 1, 24, 12, 1, 0, 0, false},
    {"assimp/models/X/test.x", 1, 1, 24, 12, 0, 0, 0, false},
    {"assimp/models/X/TestFormatDetection", 1, 1, 24, 12, 0, 0, 0, false},
    {"assimp/models/X/malformed_skinweights_oob.x", 2, 1, 24, 12, 1, 0, 0, true},
    {"assimp/models/X/test_cube_compressed.x", 2, 1, 24, 12, 1, 0, 0, false},
    {"assimp/models/X/test_cube_binary.x", 2, 1, 24, 12, 1, 0, 0, false},
    {"assimp/models/X/OV_GetNextToken", 1, 0, 0, 0, 0, 0, 0, true},
    {"assimp/models/X/kwxport_test_cubewithvcolors.x", 1, 1, 24, 12, 0, 0, 0, false},
    {"assimp/models/X/Testwuson.X", 39, 1, 3205, 3732, 37, 3, 4565, false},
    {"assimp/models/X/anim_test.x", 4, 1, 1720, 840, 4, 1, 288, false},  // names bones joint3/4 that do not exist: warnings
    {"assimp/models/X/BCN_Epileptic.X", 57, 3, 3014, 5126, 54, 1, 1834, false},
    {"assimp/models/X/fromtruespace_bin32.x", 1, 1, 4132, 6656, 0, 0, 0, false},
    {"directx-sdk/Direct3D/StateManager/Media/scene.x", 214, 0, 0, 0, 0, 0, 0, false},
    {"directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x", 48, 2, 4893, 6849, 35, 4, 28614, false},
    {"directx-sdk/Media/Airplane/airplane 2.x", 9, 8, 1282, 596, 0, 0, 0, false},
    {"directx-sdk/Media/Dwarf/Dwarf.x", 13, 6, 15806, 5270, 0, 0, 0, false},
    {"directx-sdk/Media/IslandScene/island.x", 0, 2, 55530, 18510, 0, 0, 0, false},
    {"directx-sdk/Media/Tiger/tiger.x", 0, 1, 303, 599, 0, 0, 0, false},
    {"directx-sdk/Media/Crypt/vinestart.x", 0, 1, 4176, 1392, 0, 0, 0, false},
    {"directx-sdk/Media/misc/sphere0.x", 0, 1, 56, 108, 0, 0, 0, false},
    {"directx-sdk/Media/misc/shapes1.x", 8, 1, 2814, 4136, 0, 1, 0, false},
    {"directx-sdk/Media/Tiny/tiny.x", 48, 1, 4432, 6841, 35, 1, 2794, false},
    {"directx-sdk/Media/PRT Demo/wall_with_pillars.x", 18, 12, 52352, 26078, 0, 1, 528, false},
    {"directx-sdk/Media/PRT Demo/cube_on_plane.x", 1, 1, 598, 1073, 0, 0, 0, false},
    {"blitz3d/zenith/scare/models/pistol/pistol.x", 5, 3, 200, 287, 3, 1, 7, false},
    {"blitz3d/mak/anim/makbot/mak_running.x", 58, 38, 1883, 1554, 0, 1, 717, false},
    {"blitz3d/mak/castle/markio/mariorun.x", 25, 14, 1092, 528, 0, 1, 99, false},
};

struct Counts {
  std::size_t frames = 0, meshes = 0, vertices = 0, faces = 0, bones = 0, clips = 0, keys = 0;
};

// An independent count for text files: lines whose first word is a template
// name, and the numbers right after "Mesh ... {" / "AnimationKey {" read with
// strtoul. Knows nothing of the parser.
Counts line_scan(const std::string& text) {
  Counts c;
  auto first_word = [](const std::string& s, std::size_t b, std::size_t e) {
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    std::size_t w = b;
    while (w < e && (std::isalnum(static_cast<unsigned char>(s[w])) || s[w] == '_')) ++w;
    return std::string(s, b, w - b);
  };
  auto numbers_after = [&](std::size_t at, int n, unsigned long* out) {
    const char* p = text.c_str() + at;
    for (int i = 0; i < n; ++i) {
      while (*p && !std::isdigit(static_cast<unsigned char>(*p))) ++p;
      char* end = nullptr;
      out[i] = std::strtoul(p, &end, 10);
      p = end;
    }
  };
  std::size_t pos = 0;
  bool in_template = false;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string w = first_word(text, pos, eol);
    if (w == "template") in_template = true;
    if (in_template) {
      if (text.find('}', pos) < eol) in_template = false;
    } else if (w == "Frame") {
      ++c.frames;
    } else if (w == "Mesh") {
      ++c.meshes;
      unsigned long v[1];
      numbers_after(text.find('{', pos) + 1, 1, v);
      c.vertices += v[0];
      // The face count follows the vertices: 3 numbers each.
      const char* p = text.c_str() + text.find('{', pos) + 1;
      for (unsigned long i = 0; i < 1 + 3 * v[0]; ++i) {
        while (*p && !(std::isdigit(static_cast<unsigned char>(*p)) || *p == '-' || *p == '.')) ++p;
        char* end = nullptr;
        std::strtod(p, &end);
        p = end;
      }
      while (*p && !std::isdigit(static_cast<unsigned char>(*p))) ++p;
      c.faces += std::strtoul(p, nullptr, 10);
    } else if (w == "SkinWeights") {
      ++c.bones;
    } else if (w == "AnimationSet") {
      ++c.clips;
    } else if (w == "AnimationKey") {
      unsigned long v[2];
      numbers_after(text.find('{', pos) + 1, 2, v);
      c.keys += v[1];
    }
    pos = eol + 1;
  }
  return c;
}

Counts document_counts(const x::Document& d) {
  Counts c;
  c.frames = d.frames.size();
  c.meshes = d.meshes.size();
  for (const auto& m : d.meshes) {
    c.vertices += m.vertices.size();
    c.faces += m.faces.face_count();
    c.bones += m.skin_weights.size();
  }
  c.clips = d.animation_sets.size();
  for (const auto& s : d.animation_sets)
    for (const auto& a : s.animations)
      for (const auto& k : a.keys) c.keys += k.ticks.size();
  return c;
}

TEST(XCorpus, TableCoversEveryXFile) {
  std::size_t found = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(corpus(""))) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".x" && ext != ".X") continue;
    if (std::filesystem::file_size(e.path()) == 0) continue;  // invalid/empty.x: see EmptyFile
    ++found;
    const std::string rel = std::filesystem::relative(e.path(), corpus("")).string();
    bool listed = false;
    for (const auto& x : kCorpus) listed |= rel == x.path;
    EXPECT_TRUE(listed) << rel << " has no expected counts";
  }
  EXPECT_GE(found, 25u);
}

TEST(XCorpus, EmptyFileIsAnError) {
  Scene s;
  Diagnostics d("empty");
  EXPECT_FALSE(load_x_file(corpus("assimp/models/invalid/empty.x"), {}, s, d));
  EXPECT_TRUE(d.has_errors());
}

TEST(XCorpus, EveryFileLoadsWithTheExpectedCounts) {
  for (const Expected& e : kCorpus) {
    SCOPED_TRACE(e.path);
    const std::string bytes = read_all(corpus(e.path));
    ASSERT_FALSE(bytes.empty());
    auto p = parse_x(bytes, e.path);
    const Counts c = document_counts(p.doc);
    EXPECT_EQ(c.frames, e.frames);
    EXPECT_EQ(c.meshes, e.meshes);
    EXPECT_EQ(c.vertices, e.vertices);
    EXPECT_EQ(c.faces, e.faces);
    EXPECT_EQ(c.bones, e.bones);
    EXPECT_EQ(c.clips, e.clips);
    EXPECT_EQ(c.keys, e.keys);
    if (bytes.compare(8, 4, "txt ") == 0 && !e.errors) {
      const Counts l = line_scan(bytes);
      EXPECT_EQ(l.frames, c.frames);
      EXPECT_EQ(l.meshes, c.meshes);
      EXPECT_EQ(l.vertices, c.vertices);
      EXPECT_EQ(l.faces, c.faces);
      EXPECT_EQ(l.bones, c.bones);
      EXPECT_EQ(l.clips, c.clips);
      EXPECT_EQ(l.keys, c.keys);
    }
    Scene s;
    Diagnostics d(e.path);
    ImportOptions opt;
    ASSERT_TRUE(load_x_file(corpus(e.path), opt, s, d));
    EXPECT_EQ(d.has_errors(), e.errors) << diag_text(d);
    EXPECT_EQ(s.format, SourceFormat::kX);
    EXPECT_EQ(s.animation.clips.size(), e.clips);
    EXPECT_EQ(s.meshes.size(), e.meshes);
    std::size_t skinned = 0;
    for (const auto& m : p.doc.meshes) skinned += m.skin_weights.empty() ? 0 : 1;
    EXPECT_EQ(s.skins.size(), skinned);
    for (const Mesh& m : s.meshes) {
      for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
      for (const auto& uv : m.uvs) EXPECT_EQ(uv.size(), m.positions.size());
    }
    for (const Skin& sk : s.skins) {
      ASSERT_EQ(sk.joint_indices.size(), s.meshes[sk.mesh].positions.size());
      EXPECT_LE(sk.max_influences, 4u);
      for (std::size_t r = 0; r < sk.joint_weights.size(); ++r) {
        const Vec4 w = sk.joint_weights[r];
        EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.f, 1e-5f);
        for (auto j : sk.joint_indices[r]) ASSERT_LT(j, sk.joints.size());
      }
    }
  }
}

// The rest pose: every node at its FrameTransformMatrix.
std::vector<Mat4> rest_worlds(const Scene& s) {
  auto b = anim::PoseBindings::build(s, nullptr);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  anim::PoseJob job{&s, nullptr, &b, 0.0, {}, locals, worlds};
  EXPECT_TRUE(job.Run());
  return worlds;
}

std::vector<Vec3> skin_positions(const Scene& s, const Skin& skin, std::span<const Mat4> worlds) {
  std::vector<Mat4> palette(skin.joints.size());
  anim::SkinPaletteJob pj{&skin, worlds, palette, {}};
  EXPECT_TRUE(pj.Run());
  const Mesh& m = s.meshes[skin.mesh];
  std::vector<Vec3> out(m.positions.size());
  anim::SkinningJob sj{palette, {}, skin.joint_indices, skin.joint_weights, m.positions, {}, out, {}};
  EXPECT_TRUE(sj.Run());
  return out;
}

float extent(const Mesh& m) { return glm::length(m.bounds.max - m.bounds.min); }

// The worlds of the skeleton's pose at bind, evaluated by PoseJob: each joint's
// local becomes inverse(parent's bind world) · its bind world (the inverse of
// its offset); other nodes keep their rest locals and follow their parents.
std::vector<Mat4> bind_pose_worlds(const Scene& s, const Skin& skin) {
  std::vector<Mat4> bind(s.nodes.size());
  std::vector<std::int32_t> joint_of(s.nodes.size(), -1);
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    if (skin.joints[j] != kNone) joint_of[static_cast<std::size_t>(skin.joints[j])] = static_cast<std::int32_t>(j);
  Scene posed = s;
  posed.animation.clips.clear();
  for (const std::int32_t n : s.order) {
    const auto i = static_cast<std::size_t>(n);
    const std::int32_t parent = s.nodes[i].parent;
    const Mat4 parent_world = parent == kNone ? Mat4(1.f) : bind[static_cast<std::size_t>(parent)];
    if (joint_of[i] >= 0) {
      bind[i] = glm::inverse(skin.offsets[static_cast<std::size_t>(joint_of[i])]);
      posed.nodes[i].local = glm::inverse(parent_world) * bind[i];
    } else {
      bind[i] = parent_world * s.nodes[i].local;
    }
  }
  return rest_worlds(posed);
}

TEST(XCorpus, BindPoseSkinningReturnsTheMesh) {
  struct Case {
    const char* path;
    bool frames_hold_bind_pose;
  };
  for (const Case c : {Case{"assimp/models/X/test_cube_text.x", true}, Case{"assimp/models/X/test_cube_binary.x", true},
                       Case{"blitz3d/zenith/scare/models/pistol/pistol.x", true},
                       Case{"assimp/models/X/Testwuson.X", true}, Case{"assimp/models/X/BCN_Epileptic.X", true},
                       Case{"directx-sdk/Media/Tiny/tiny.x", false}}) {
    SCOPED_TRACE(c.path);
    Scene s;
    Diagnostics d(c.path);
    ASSERT_TRUE(load_x_file(corpus(c.path), {}, s, d));
    ASSERT_FALSE(s.skins.empty());
    const std::vector<Mat4> rest = rest_worlds(s);
    for (const Skin& skin : s.skins) {
      const Mesh& m = s.meshes[skin.mesh];
      const float tol = kBindPositionRel * std::max(extent(m), 1.f);
      const bool holds = anim::bind_pose_residual(skin, rest) < kBindPoseResidual * std::max(extent(m), 1.f);
      EXPECT_EQ(holds, c.frames_hold_bind_pose);
      // The skeleton posed at bind through the pose pipeline (not a palette
      // set to identity): the real palette must then give back the mesh.
      const std::vector<Mat4> worlds = holds ? rest : bind_pose_worlds(s, skin);
      EXPECT_LT(anim::bind_pose_residual(skin, worlds), kBindPoseResidual * std::max(extent(m), 1.f));
      const std::vector<Vec3> out = skin_positions(s, skin, worlds);
      float worst = 0.f;
      for (std::size_t r = 0; r < out.size(); ++r) worst = std::max(worst, glm::length(out[r] - m.positions[r]));
      EXPECT_LT(worst, tol);
    }
  }
}

// Keyed local matrices at the tick the frames were saved at equal the frames.
void expect_keys_match_frames(const char* path, const char* clip_name, double time_s) {
  SCOPED_TRACE(path);
  Scene s;
  Diagnostics d(path);
  ASSERT_TRUE(load_x_file(corpus(path), {}, s, d));
  const Clip* clip = nullptr;
  for (const Clip& c : s.animation.clips)
    if (!clip_name || c.name == clip_name) clip = clip ? clip : &c;
  ASSERT_NE(clip, nullptr);
  std::size_t checked = 0;
  for (const NodeTracks& t : clip->tracks) {
    // Only bones: tiny.x's Bip01_Footsteps helper was saved elsewhere on its path.
    if (s.nodes[t.node].kind != NodeKind::kBone) continue;
    const Mat4 keyed = anim::sample_local(t, static_cast<float>(time_s));
    const Mat4& frame = s.nodes[t.node].local;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        ASSERT_NEAR(keyed[c][r], frame[c][r], kKeyedMatrixTol * (c == 3 ? std::max(1.f, glm::length(Vec3(frame[3]))) : 1.f))
            << s.nodes[t.node].name << " [" << c << "][" << r << "]";
    ++checked;
  }
  EXPECT_GT(checked, 0u);
}

TEST(XCorpus, KeyedMatricesMatchTheFrames) {
  // tiny.x's frames hold its walk at tick 4800 (x-format.md): 1 s at 4800 ticks/s.
  expect_keys_match_frames("directx-sdk/Media/Tiny/tiny.x", nullptr, 1.0);
}

// Quaternion keys (w, x, y, z) used as asekit quaternions unchanged (their
// conjugate sits in rotation_matrix, x-format.md): every rotation channel of
// these files has a key equal to its frame's rotation; with the conjugate
// stored instead, only a few would (3 of 57, 1 of 15, 2 of 4).
TEST(XCorpus, QuaternionKeysReproduceFrameRotations) {
  struct Case {
    const char* path;
    std::size_t channels, matching;
  };
  for (const Case c : {Case{"assimp/models/X/BCN_Epileptic.X", 57, 57}, Case{"blitz3d/mak/castle/markio/mariorun.x", 15, 15},
                       Case{"assimp/models/X/anim_test.x", 4, 4}, Case{"assimp/models/X/Testwuson.X", 117, 88}}) {
    SCOPED_TRACE(c.path);
    Scene s;
    Diagnostics d(c.path);
    ASSERT_TRUE(load_x_file(corpus(c.path), {}, s, d));
    std::size_t channels = 0, matching = 0;
    for (const Clip& clip : s.animation.clips)
      for (const NodeTracks& t : clip.tracks) {
        if (t.rotation.empty()) continue;
        ++channels;
        const Quat frame = decompose(s.nodes[t.node].local).rotation;
        bool any = false;
        for (const Quat& q : t.rotation.values) any |= std::abs(glm::dot(q, frame)) > 1.f - 1e-5f;
        matching += any ? 1 : 0;
      }
    EXPECT_EQ(channels, c.channels);
    EXPECT_EQ(matching, c.matching);
  }
}

TEST(XCorpus, TinyClipsPlay) {
  for (const char* path : {"directx-sdk/Media/Tiny/tiny.x", "directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x"}) {
    SCOPED_TRACE(path);
    Scene s;
    Diagnostics d(path);
    ASSERT_TRUE(load_x_file(corpus(path), {}, s, d));
    EXPECT_FALSE(d.has_errors()) << diag_text(d);
    EXPECT_DOUBLE_EQ(s.time.ticks_per_second(), 4800.0);  // no AnimTicksPerSecond: D3DX's 4800
    ASSERT_FALSE(s.skins.empty());
    const Skin& skin = s.skins[0];
    const Mesh& m = s.meshes[skin.mesh];
    for (const Clip& clip : s.animation.clips) {
      SCOPED_TRACE(clip.name);
      EXPECT_GT(clip.end_s, clip.start_s);
      auto b = anim::PoseBindings::build(s, &clip);
      std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
      std::vector<std::uint32_t> cache(b.cache_size());
      Bounds first;
      for (int k = 0; k <= 8; ++k) {
        const double t = clip.start_s + (clip.end_s - clip.start_s) * k / 8.0;
        anim::PoseJob job{&s, &clip, &b, t, cache, locals, worlds};
        ASSERT_TRUE(job.Run());
        const std::vector<Vec3> out = skin_positions(s, skin, worlds);
        Bounds bb;
        for (const Vec3& p : out) {
          ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
          bb.add(p);
        }
        // A walking figure keeps roughly its size.
        EXPECT_GT(glm::length(bb.max - bb.min), 0.5f * extent(m));
        EXPECT_LT(glm::length(bb.max - bb.min), 2.0f * extent(m));
      }
    }
  }
  Scene s4;
  Diagnostics d4("tiny_4anim");
  ASSERT_TRUE(load_x_file(corpus("directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x"), {}, s4, d4));
  std::vector<std::string> names;
  for (const Clip& c : s4.animation.clips) names.push_back(c.name);
  EXPECT_EQ(names.size(), 4u);
}

TEST(XCorpus, TinyTextureResolvesWithOtherCase) {
  Scene s;
  Diagnostics d("tiny");
  ASSERT_TRUE(load_x_file(corpus("directx-sdk/Media/Tiny/tiny.x"), {}, s, d));
  bool resolved = false;
  for (const Material& m : s.materials)
    for (const TextureMap& t : m.maps) resolved |= !t.resolved.empty();
  EXPECT_TRUE(resolved);
}

TEST(XCorpus, D3DAxesKeepTheFilesNumbers) {
  ImportOptions opt;
  opt.axes = Axes::kD3D;
  Scene s;
  Diagnostics d("cube");
  ASSERT_TRUE(load_x_file(corpus("assimp/models/X/test_cube_text.x"), opt, s, d));
  auto p = parse_x(read_all(corpus("assimp/models/X/test_cube_text.x")));
  const Mesh& m = s.meshes[0];
  for (std::size_t r = 0; r < m.positions.size(); ++r) EXPECT_EQ(m.positions[r], p.doc.meshes[0].vertices[m.source_vertex[r]]);
  for (std::size_t i = 0; i < p.doc.frames.size(); ++i) EXPECT_EQ(s.nodes[i].local, p.doc.frames[i].transform);
}

}  // namespace
}  // namespace asekit::test
