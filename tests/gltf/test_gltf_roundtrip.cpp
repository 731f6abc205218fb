// Scene → glTF (asekit_gltf) → Scene (import_gltf) over the corpus, the desk
// lamp sample and the MESH_ANIMATION fixture: the source nodes come back with
// their names and hierarchy (the exporter's helper nodes folded away), the
// triangles and materials per submesh, the clips, and the poses: PoseJob world
// matrices and skinned vertices of both scenes agree within docs/gltf.md's
// tolerance (2e-3, translations and positions relative to max(1, extent)).
// Per-file worst errors are printed so they can be quoted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/sampling.h"
#include "asekit/anim/skinning.h"
#include "asekit/anim/vertex_anim.h"
#include "asekit/core/file.h"
#include "asekit/gltf/export.h"
#include "asekit/import/import_gltf.h"
#include "asekit/import/load.h"
#include "models.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using asekit::Mat4;
using asekit::Scene;
using asekit::Vec3;

namespace {

constexpr float kMatrixTol = 2e-3f;  // docs/gltf.md "Animation"
constexpr float kSkinTol = 2e-3f;
constexpr float kShearResidual = 1e-4f;  // axis skew counted as shear (reported, not skipped)

struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("asekit_gltf_roundtrip_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct Worst {
  float matrix = 0.f, skin = 0.f, snapshot = 0.f;
  int poses = 0, sheared = 0, snapshots = 0, settings = 0;
  float setting = 0.f;  // camera FOV / light colour, intensity, cones: largest absolute difference
};

float clamp01(float v) { return std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : 0.f; }

std::vector<Mat4> worlds_at(const Scene& s, const asekit::Clip* clip, double t) {
  const auto b = asekit::anim::PoseBindings::build(s, clip);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  asekit::anim::PoseJob job{&s, clip, &b, t, {}, locals, worlds};
  EXPECT_TRUE(job.Run());
  return worlds;
}

void compare(const Scene& a, const Scene& b, Worst& w) {
  // Nodes: same count, names, parents.
  ASSERT_EQ(b.nodes.size(), a.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(b.nodes[i].name, a.nodes[i].name) << i;
    EXPECT_EQ(b.nodes[i].parent, a.nodes[i].parent) << i;
    EXPECT_EQ(b.nodes[i].kind, a.nodes[i].kind) << a.nodes[i].name;
  }
  // Triangles and materials per submesh.
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    const asekit::Node& na = a.nodes[i];
    if (na.mesh < 0) continue;
    const asekit::Mesh& ma = a.meshes[static_cast<std::size_t>(na.mesh)];
    std::vector<const asekit::Submesh*> subs;
    for (const asekit::Submesh& sm : ma.submeshes)
      if (sm.index_count >= 3 && std::size_t(sm.first_index) + sm.index_count <= ma.indices.size()) subs.push_back(&sm);
    if (subs.empty()) continue;
    const asekit::Node& nb = b.nodes[i];
    if (nb.mesh < 0) {
      // A skinned mesh shared by several nodes is shown once (on its first node).
      EXPECT_GE(ma.skin, 0) << na.name << " lost its mesh";
      continue;
    }
    const asekit::Mesh& mb = b.meshes[static_cast<std::size_t>(nb.mesh)];
    EXPECT_EQ(mb.positions.size(), ma.positions.size()) << na.name;
    EXPECT_EQ(mb.skin >= 0, ma.skin >= 0) << na.name;
    ASSERT_EQ(mb.submeshes.size(), subs.size()) << na.name;
    for (std::size_t k = 0; k < subs.size(); ++k) {
      EXPECT_EQ(mb.submeshes[k].index_count, subs[k]->index_count - subs[k]->index_count % 3) << na.name << " " << k;
      const std::int32_t ia = subs[k]->material, ib = mb.submeshes[k].material;
      EXPECT_EQ(ia < 0, ib < 0) << na.name << " " << k;
      if (ia < 0 || ib < 0) continue;
      const asekit::Material& pa = a.materials[static_cast<std::size_t>(ia)];
      const asekit::Material& pb = b.materials[static_cast<std::size_t>(ib)];
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(pb.diffuse[c], clamp01(pa.diffuse[c]), 1e-6f) << pa.name;
      EXPECT_NEAR(pb.opacity, clamp01(pa.opacity), 1e-6f) << pa.name;
      EXPECT_EQ(pb.two_sided, pa.two_sided) << pa.name;
    }
  }
  // Shapes (polylines; points are float copies).
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    if (a.nodes[i].shape < 0) continue;
    const asekit::Shape& sa = a.shapes[static_cast<std::size_t>(a.nodes[i].shape)];
    std::size_t drawn = 0;
    for (const auto& l : sa.lines) drawn += l.points.size() >= 2;
    if (drawn == 0) continue;
    ASSERT_GE(b.nodes[i].shape, 0) << a.nodes[i].name;
    const asekit::Shape& sb = b.shapes[static_cast<std::size_t>(b.nodes[i].shape)];
    ASSERT_EQ(sb.lines.size(), drawn) << a.nodes[i].name;
    for (std::size_t k = 0, kb = 0; k < sa.lines.size(); ++k) {
      if (sa.lines[k].points.size() < 2) continue;
      EXPECT_EQ(sb.lines[kb].closed, sa.lines[k].closed);
      EXPECT_EQ(sb.lines[kb].points, sa.lines[k].points);
      ++kb;
    }
    if (a.nodes[i].wireframe_color) {
      EXPECT_TRUE(b.nodes[i].wireframe_color.has_value());
    }
  }
  // Clips.
  ASSERT_EQ(b.animation.clips.size(), a.animation.clips.size());
  for (std::size_t c = 0; c < a.animation.clips.size(); ++c) {
    EXPECT_EQ(b.animation.clips[c].name, a.animation.clips[c].name);
    EXPECT_NEAR(b.animation.clips[c].start_s, a.animation.clips[c].start_s, 1e-9);
    EXPECT_NEAR(b.animation.clips[c].end_s, std::max(a.animation.clips[c].end_s, a.animation.clips[c].start_s), 1e-9);
  }
  EXPECT_EQ(b.time.frames_per_second, a.time.frames_per_second);
  EXPECT_EQ(b.time.last_frame, a.time.last_frame);
  // Poses.
  float extent = 1.f;
  if (!a.world_bounds().empty()) extent = std::max(extent, glm::length(a.world_bounds().max - a.world_bounds().min));
  // Sheared nodes are counted and compared as all others (those whose TRS
  // residual exceeds the exporter's rounding threshold are stretch chains).
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    const glm::mat3 l(a.nodes[i].local);
    glm::mat3 n(glm::normalize(l[0]), glm::normalize(l[1]), glm::normalize(l[2]));
    const float skew = std::max({std::abs(glm::dot(n[0], n[1])), std::abs(glm::dot(n[1], n[2])), std::abs(glm::dot(n[0], n[2]))});
    if (skew > kShearResidual) ++w.sheared;
  }
  std::vector<std::pair<const asekit::Clip*, const asekit::Clip*>> clips = {{nullptr, nullptr}};
  for (std::size_t c = 0; c < a.animation.clips.size(); ++c) clips.push_back({&a.animation.clips[c], &b.animation.clips[c]});
  for (const auto& [ca, cb] : clips) {
    for (const double f : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const double t = ca ? ca->start_s + f * (ca->end_s - ca->start_s) : 0.0;
      const auto wa = worlds_at(a, ca, t), wb = worlds_at(b, cb, t);
      ++w.poses;
      for (std::size_t i = 0; i < a.nodes.size(); ++i) {
        Mat4 x = wa[i], y = wb[i];
        x[3] /= extent, y[3] /= extent;
        for (int col = 0; col < 4; ++col)
          for (int r = 0; r < 4; ++r) {
            const float d = std::abs(x[col][r] - y[col][r]);
            w.matrix = std::max(w.matrix, std::isfinite(d) ? d : 1e30f);
          }
      }
      for (std::size_t s = 0; s < a.skins.size() && s < b.skins.size(); ++s) {
        const asekit::Skin& sa = a.skins[s];
        const asekit::Skin& sb = b.skins[s];
        const auto& ma = a.meshes[static_cast<std::size_t>(sa.mesh)];
        const auto& mb = b.meshes[static_cast<std::size_t>(sb.mesh)];
        if (ma.positions.size() != mb.positions.size()) {
          ADD_FAILURE() << "skin " << s << " vertex count differs";
          continue;
        }
        std::vector<Vec3> pa(ma.positions.size()), pb(mb.positions.size());
        ASSERT_TRUE(asekit::anim::skin_mesh(a, sa, wa, pa));
        ASSERT_TRUE(asekit::anim::skin_mesh(b, sb, wb, pb));
        for (std::size_t v = 0; v < pa.size(); ++v) w.skin = std::max(w.skin, glm::length(pa[v] - pb[v]) / extent);
      }
    }
  }
  // Camera / light settings over time.
  for (std::size_t c = 0; c < a.animation.clips.size(); ++c) {
    const asekit::Clip& ca = a.animation.clips[c];
    const asekit::Clip& cb = b.animation.clips[c];
    for (const asekit::SettingsTrack& ta : ca.settings) {
      if (ta.keys.empty()) continue;
      const auto tb = std::find_if(cb.settings.begin(), cb.settings.end(),
                                   [&](const asekit::SettingsTrack& t) { return t.node == ta.node; });
      ASSERT_NE(tb, cb.settings.end()) << "settings of node " << ta.node;
      const bool camera = a.nodes[static_cast<std::size_t>(ta.node)].camera >= 0;
      for (const double f : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        const auto t = static_cast<float>(ca.start_s + f * (ca.end_s - ca.start_s));
        const asekit::SettingsKey ka = asekit::anim::sample(ta, t), kb = asekit::anim::sample(*tb, t);
        float d = camera ? std::abs(ka.fov - kb.fov)
                         : std::max({glm::length(ka.color - kb.color), std::abs(ka.intensity - kb.intensity),
                                     std::abs(ka.hotspot - kb.hotspot), std::abs(ka.falloff - kb.falloff)});
        w.setting = std::max(w.setting, d);
        ++w.settings;
      }
    }
  }
  // Vertex animation: the same snapshots, each reproduced.
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    if (a.nodes[i].mesh < 0 || b.nodes[i].mesh < 0) continue;
    const asekit::Mesh& ma = a.meshes[static_cast<std::size_t>(a.nodes[i].mesh)];
    const asekit::Mesh& mb = b.meshes[static_cast<std::size_t>(b.nodes[i].mesh)];
    if (ma.snapshots.empty() || ma.skin >= 0) continue;
    ASSERT_EQ(mb.snapshots.size(), ma.snapshots.size()) << a.nodes[i].name;
    for (std::size_t k = 0; k < ma.snapshots.size(); ++k, ++w.snapshots) {
      EXPECT_NEAR(mb.snapshots[k].time_s, ma.snapshots[k].time_s, 1e-5);
      for (std::size_t v = 0; v < ma.snapshots[k].positions.size() && v < mb.snapshots[k].positions.size(); ++v)
        w.snapshot = std::max(w.snapshot, glm::length(ma.snapshots[k].positions[v] - mb.snapshots[k].positions[v]) / extent);
    }
  }
}

}  // namespace

TEST(GltfRoundTrip, CorpusThroughGlbAndGltf) {
  TempDir dir;
  std::size_t loaded = 0;
  Worst all;
  std::printf("%-48s %10s %10s %10s %6s %8s %6s\n", "file", "world", "skin", "snapshot", "poses", "sheared", "snaps");
  for (const std::string& path : asekit::test::gltf_test_models()) {
    SCOPED_TRACE(path);
    Scene src;
    asekit::ImportOptions opt;
    opt.axes = asekit::Axes::kGL;
    asekit::Diagnostics diags(path);
    if (!asekit::load_model_file(path, opt, src, diags)) {  // empty / unrecognised (tests/x, tests/scene cover them)
      std::printf("  skipped (not a model): %s\n", path.c_str());
      continue;
    }
    ++loaded;
    for (const bool binary : {true, false}) {
      asekit::gltf::ExportOptions eo;
      eo.binary = binary;
      eo.stem = asekit::test::model_stem(path);
      eo.read_file = asekit::test::read_whole;
      const auto r = asekit::gltf::export_gltf(src, eo);
      ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
      Scene back;
      asekit::Diagnostics d2(eo.stem);
      if (binary) {
        asekit::ImportOptions io;
        io.axes = asekit::Axes::kGL;
        back = asekit::import_gltf(r.files[0].bytes, io, d2);
      } else {
        // .gltf + .bin + images in their own folder, read from disk.
        const fs::path sub = dir.path / eo.stem;
        fs::create_directories(sub);
        for (const auto& f : r.files) {
          std::string err;
          ASSERT_TRUE(asekit::write_file_atomic((sub / f.name).string(), f.bytes, &err)) << err;
        }
        asekit::ModelFormat fmt{};
        ASSERT_TRUE(asekit::load_model_file((sub / r.files[0].name).string(), opt, back, d2,
                                            asekit::ModelFormat::kUnknown, &fmt));
        EXPECT_EQ(fmt, asekit::ModelFormat::kGltf);
      }
      EXPECT_FALSE(d2.has_errors()) << (d2.entries().empty() ? "" : asekit::format(d2.entries()[0]));
      for (const auto& e : d2.entries()) {
        if (e.severity == asekit::Severity::kWarning) std::printf("  %s: %s\n", eo.stem.c_str(), asekit::format(e).c_str());
      }
      // Embedded (glb) or external (gltf) images come back on the materials.
      std::size_t maps_a = 0, maps_b = 0;
      for (const auto& m : src.materials)
        for (const auto& t : m.maps) maps_a += t.kind == asekit::MapKind::kDiffuse && !t.resolved.empty();
      for (const auto& m : back.materials)
        for (const auto& t : m.maps) maps_b += t.kind == asekit::MapKind::kDiffuse && (binary ? !t.embedded.empty() : !t.resolved.empty());
      if (maps_a > 0) {
        EXPECT_GT(maps_b, 0u);
      }
      Worst w;
      compare(src, back, w);
      EXPECT_LE(w.matrix, kMatrixTol);
      EXPECT_LE(w.skin, kSkinTol);
      EXPECT_LE(w.snapshot, kSkinTol);
      EXPECT_LE(w.setting, 1e-4f);
      if (w.settings > 0) std::printf("%-48s settings: %d samples, worst %.2g\n", eo.stem.c_str(), w.settings, w.setting);
      if (binary)
        std::printf("%-48s %10.2g %10.2g %10.2g %6d %8d %6d\n", eo.stem.c_str(), w.matrix, w.skin, w.snapshot, w.poses,
                    w.sheared, w.snapshots);
      all.matrix = std::max(all.matrix, w.matrix);
      all.skin = std::max(all.skin, w.skin);
      all.snapshot = std::max(all.snapshot, w.snapshot);
    }
  }
  std::printf("worst over all files: world %.2g, skin %.2g, snapshot %.2g\n", all.matrix, all.skin, all.snapshot);
  EXPECT_GE(loaded, 30u);
}
