// Scene import over the shared corpus and fixtures: invariants true by construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "asekit/ase/parser.h"
#include "asekit/core/file.h"
#include "asekit/import/import_ase.h"
#include "doc_builder.h"
#include "test_paths.h"

namespace asekit {
namespace {

// Mean cosine between a mesh's normals and its faces' geometric normals that
// counts as "agreeing" (files round normals to 4 decimals; smoothing averages).
constexpr double kNormalAgreement = 0.9;

std::vector<std::string> corpus_files() {
  std::vector<std::string> out;
  const std::filesystem::path root(test::corpus(""));
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    std::string ext = it->path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".ase" || it->path().string().find("/ASE/TestFormatDetection") != std::string::npos) out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool is_invalid(const std::string& path) { return path.find("/invalid/") != std::string::npos; }

std::size_t scene_errors(const Diagnostics& d) {
  std::size_t n = 0;
  for (const Diagnostic& e : d.entries()) n += e.severity == Severity::kError && e.code.rfind("scene.", 0) == 0;
  return n;
}

bool load(const std::string& path, Scene& s, Diagnostics& d, Axes axes = Axes::kMax) {
  ImportOptions opt;
  opt.axes = axes;
  return load_ase_file(path, opt, s, d);
}

// Fraction of triangles whose corner normals, taken to world space with the
// normal matrix, point to the side their winding says is the front. (A mean
// cosine would punish coarse smoothed meshes, e.g. an 8-face bone box whose
// smoothed normals sit at 55° to every face.)
double normal_winding_agreement(const Mesh& m, const Mat4& world) {
  std::size_t agree = 0, n = 0;
  for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
    const Vec3 g = test::world_face_normal(m, world, t);
    if (!(glm::length(g) > 1e-12f) || !std::isfinite(g.x)) continue;
    Vec3 sum(0.f);
    for (std::size_t k = 0; k < 3; ++k) sum += test::world_normal(world, m.normals[m.indices[t * 3 + k]]);
    agree += glm::dot(sum, g) > 0.f;
    ++n;
  }
  return n ? static_cast<double>(agree) / static_cast<double>(n) : 1.0;
}

TEST(SceneCorpus, EveryFileImportsWithInvariants) {
  const std::vector<std::string> files = corpus_files();
  ASSERT_GE(files.size(), 20u);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    Diagnostics d(path);
    Scene s;
    const bool ok = load(path, s, d);
    if (!is_invalid(path)) {
      EXPECT_TRUE(ok);
      EXPECT_EQ(scene_errors(d), 0u);
    }
    if (!ok) continue;
    ASSERT_EQ(s.order.size(), s.nodes.size());
    for (const Node& n : s.nodes) {
      if (n.mesh == kNone) continue;
      const Mesh& m = s.meshes[static_cast<std::size_t>(n.mesh)];
      ASSERT_EQ(m.source_vertex.size(), m.positions.size());
      ASSERT_EQ(m.normals.size(), m.positions.size());
      for (const auto& uv : m.uvs) ASSERT_EQ(uv.size(), m.positions.size());
      for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
      std::uint32_t sub_total = 0;
      for (const Submesh& sm : m.submeshes) sub_total += sm.index_count;
      EXPECT_EQ(sub_total, m.indices.size());
      for (const Vec3& nn : m.normals) {
        ASSERT_TRUE(std::isfinite(nn.x) && std::isfinite(nn.y) && std::isfinite(nn.z));
      }
      const double agreement = normal_winding_agreement(m, n.world);
      EXPECT_GT(agreement, kNormalAgreement) << n.name;
    }
  }
}

// World · local position = the file's MESH_VERTEX, per render vertex.
TEST(SceneCorpus, WorldPositionsAreFileVertices) {
  std::size_t checked = 0;
  for (const std::string& path : corpus_files()) {
    if (is_invalid(path)) continue;
    SCOPED_TRACE(path);
    Diagnostics d(path);
    Scene s;
    if (!load(path, s, d)) continue;
    ++checked;
    // The document is not exposed by load_ase_file; rebuild it via the parser.
    Diagnostics pd(path);
    std::string error;
    FileBytes bytes;
    ASSERT_TRUE(bytes.open(path, &error));
    const ase::Document doc = ase::parse(bytes.view(), pd);
    std::size_t oi = 0;
    for (std::size_t ni = 0; ni < s.nodes.size(); ++ni) {
      const Node& n = s.nodes[ni];
      if (n.kind == NodeKind::kTarget) continue;
      const ase::Object& obj = doc.objects[oi++];
      ASSERT_EQ(obj.name, n.name);
      if (n.mesh == kNone) continue;
      const Mesh& m = s.meshes[static_cast<std::size_t>(n.mesh)];
      const float scale = std::max(1.f, glm::length(Vec3(n.world[3])));
      for (std::size_t r = 0; r < m.positions.size(); ++r) {
        const Vec3 file = obj.mesh->vertices[m.source_vertex[r]];
        if (!std::isfinite(file.x) || !std::isfinite(file.y) || !std::isfinite(file.z)) continue;
        const Vec3 w = transform_point(n.world, m.positions[r]);
        const double tol = test::kRelPosition * std::max(scale, glm::length(file));
        ASSERT_LE(glm::length(w - file), tol) << n.name << " vertex " << r;
      }
    }
  }
  EXPECT_GE(checked, 20u) << "an empty corpus checks nothing";
}

TEST(SceneCorpus, LecturePyramid) {
  const std::string path = test::shared_fixture("lecture_pyramid.ase");
  Diagnostics d(path);
  Scene s;
  ASSERT_TRUE(load(path, s, d));
  ASSERT_EQ(s.nodes.size(), 1u);
  EXPECT_EQ(s.nodes[0].world, Mat4(1.f));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].indices.size(), 12u);
  EXPECT_EQ(s.nodes[0].source_faces, 6u);
  EXPECT_EQ(s.nodes[0].source_vertices, 5u);
  std::vector<std::uint32_t> lines;
  for (const Diagnostic& e : d.entries()) {
    if (e.code != "scene.face-index") continue;
    EXPECT_EQ(e.severity, Severity::kError);
    EXPECT_EQ(e.column, 7u);
    lines.push_back(e.line);
  }
  EXPECT_EQ(lines, (std::vector<std::uint32_t>{19, 20}));
  EXPECT_EQ(s.time.first_frame, 0);
  EXPECT_EQ(s.time.last_frame, 0);
  EXPECT_EQ(s.time.frames_per_second, 30.0);
  EXPECT_EQ(s.time.ticks_per_frame, 160);
}

// The lecture's D3D rules applied by hand to the max output give the d3d output.
void expect_d3d_is_lecture(const std::string& path) {
  SCOPED_TRACE(path);
  Diagnostics d1, d2;
  Scene max, d3d;
  ASSERT_TRUE(load(path, max, d1, Axes::kMax));
  ASSERT_TRUE(load(path, d3d, d2, Axes::kD3D));
  ASSERT_EQ(max.meshes.size(), d3d.meshes.size());
  for (std::size_t i = 0; i < max.nodes.size(); ++i) {
    Mat4 lect = max.nodes[i].world;
    std::swap(lect[1], lect[2]);
    for (int r = 0; r < 4; ++r) std::swap(lect[r][1], lect[r][2]);
    EXPECT_TRUE(test::near(d3d.nodes[i].world, lect, test::kExact));
  }
  for (std::size_t mi = 0; mi < max.meshes.size(); ++mi) {
    const Mesh& a = max.meshes[mi];
    const Mesh& b = d3d.meshes[mi];
    ASSERT_EQ(a.indices.size(), b.indices.size());
    for (std::size_t t = 0; t < a.indices.size(); t += 3) {
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t kd = k == 0 ? 0 : 3 - k;  // (a, b, c) → (a, c, b)
        const Vec3 pa = a.positions[a.indices[t + k]];
        const Vec3 pb = b.positions[b.indices[t + kd]];
        ASSERT_EQ(pb, Vec3(pa.x, pa.z, pa.y));
        for (std::size_t ch = 0; ch < a.uvs.size(); ++ch) {
          const Vec2 ua = a.uvs[ch][a.indices[t + k]];
          const Vec2 ub = b.uvs[ch][b.indices[t + kd]];
          ASSERT_EQ(ub.x, ua.x);
          ASSERT_NEAR(ub.y, 1.f - ua.y, test::kExact);
        }
      }
    }
  }
}

TEST(SceneCorpus, D3DMatchesLectureRules) {
  expect_d3d_is_lecture(test::shared_fixture("lecture_pyramid.ase"));
  expect_d3d_is_lecture(test::corpus("assimp/models/ASE/RotatingCube.ASE"));
  expect_d3d_is_lecture(test::corpus("assimp/models/ASE/MotionCaptureROM.ase"));
}

TEST(SceneCorpus, GlKeepsWindingAndHierarchy) {
  const std::string path = test::corpus("assimp/models/ASE/MotionCaptureROM.ase");
  Diagnostics d;
  Scene gl;
  ASSERT_TRUE(load(path, gl, d, Axes::kGL));
  for (const Node& n : gl.nodes) {
    if (n.parent == kNone) continue;
    EXPECT_TRUE(test::near(gl.nodes[static_cast<std::size_t>(n.parent)].world * n.local, n.world, 1e-3f)) << n.name;
  }
  for (const Node& n : gl.nodes)
    if (n.mesh != kNone) { EXPECT_GT(normal_winding_agreement(gl.meshes[static_cast<std::size_t>(n.mesh)], n.world), kNormalAgreement); }
}

// The facts page: MESH_NORMALS are object space (world after NODE_TM's
// rotation). Checked here: in node-local space (world vertex · inverse(NODE_TM))
// the file's face normals agree with the local geometric face normals as they
// are, so import uses them unchanged.
TEST(SceneCorpus, MotionCaptureNormalsAgreeInLocalSpace) {
  const std::string path = test::corpus("assimp/models/ASE/MotionCaptureROM.ase");
  Diagnostics d;
  Scene s;
  ASSERT_TRUE(load(path, s, d));
  FileBytes bytes;
  std::string error;
  ASSERT_TRUE(bytes.open(path, &error));
  Diagnostics pd;
  const ase::Document doc = ase::parse(bytes.view(), pd);
  std::size_t meshes = 0, world_disagrees = 0;
  for (const ase::Object& obj : doc.objects) {
    if (!obj.mesh || !obj.mesh->has_normals) continue;
    const std::int32_t ni = s.find_node(obj.name);
    ASSERT_NE(ni, kNone);
    const Mat4 inv = glm::inverse(s.nodes[static_cast<std::size_t>(ni)].world);
    double sum_local = 0.0, sum_world = 0.0;
    std::size_t n = 0;
    for (const ase::FaceNormals& fn : obj.mesh->normals) {
      const auto& v = obj.mesh->faces[fn.face].v;
      const Vec3* p = obj.mesh->vertices.data();
      const Vec3 gw = glm::cross(p[v[1]] - p[v[0]], p[v[2]] - p[v[0]]);
      const Vec3 gl = glm::cross(transform_point(inv, p[v[1]]) - transform_point(inv, p[v[0]]),
                                 transform_point(inv, p[v[2]]) - transform_point(inv, p[v[0]]));
      if (!(glm::length(gl) > 1e-12f)) continue;
      sum_local += glm::dot(glm::normalize(gl), glm::normalize(fn.normal));
      sum_world += glm::dot(glm::normalize(gw), glm::normalize(fn.normal));
      ++n;
    }
    ASSERT_GT(n, 0u);
    ++meshes;
    EXPECT_GT(sum_local / static_cast<double>(n), 0.95) << obj.name;
    // As-is in world space they disagree on most meshes (the facts page): the
    // local reading is the one that holds, not one that holds anyway.
    if (sum_world / static_cast<double>(n) < 0.95) ++world_disagrees;
  }
  EXPECT_GE(meshes, 20u);
  EXPECT_GT(world_disagrees * 2, meshes) << world_disagrees << " of " << meshes;
}

// janctf1support1.ase "Cylinder39" has a negative-determinant NODE_TM.
TEST(SceneCorpus, MirroredNodeWindingHoldsInWorld) {
  Diagnostics d;
  Scene s;
  ASSERT_TRUE(load(test::corpus("tremulous/models/mapobjects/transit/janctf1support1.ase"), s, d));
  const std::int32_t ni = s.find_node("Cylinder39");
  ASSERT_NE(ni, kNone);
  const Node& n = s.nodes[static_cast<std::size_t>(ni)];
  EXPECT_TRUE(n.mirrored);
  ASSERT_NE(n.mesh, kNone);
  const Mesh& m = s.meshes[static_cast<std::size_t>(n.mesh)];
  EXPECT_GT(normal_winding_agreement(m, n.world), kNormalAgreement);
  // Outward in world: triangles face away from the mesh's world centre, like
  // its unmirrored twin Cylinder38.
  Vec3 centre(0.f);
  for (const Vec3& p : m.positions) centre += transform_point(n.world, p);
  centre /= static_cast<float>(m.positions.size());
  double out = 0.0;
  for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
    const Vec3 g = test::world_face_normal(m, n.world, t);
    if (!(glm::length(g) > 1e-12f)) continue;
    const Vec3 a = transform_point(n.world, m.positions[m.indices[t * 3]]);
    out += glm::dot(glm::normalize(g), glm::normalize(a - centre));
  }
  EXPECT_GT(out, 0.0);
}

TEST(SceneCorpus, RifleTexturesResolve) {
  for (const char* rel : {"assimp/models-nonbsd/ASE/Rifle.ase", "assimp/models-nonbsd/ASE/Rifle2.ase"}) {
    Diagnostics d;
    Scene s;
    ASSERT_TRUE(load(test::corpus(rel), s, d));
    EXPECT_EQ(test::count_code(d, "scene.texture-not-found"), 0u);
    std::size_t resolved = 0;
    for (const Material& m : s.materials)
      for (const TextureMap& t : m.maps)
        if (!t.resolved.empty()) {
          ++resolved;
          EXPECT_TRUE(std::filesystem::is_regular_file(t.resolved));
          EXPECT_NE(t.resolved.find(t.path), std::string::npos);
        }
    EXPECT_GE(resolved, 1u) << rel;
  }
}

TEST(SceneCorpus, InvalidUvIndexKeepsFaces) {
  Diagnostics d;
  Scene s;
  ASSERT_TRUE(load(test::corpus("assimp/models/ASE/invalid/InvalidUVIndex.ase"), s, d));
  EXPECT_GE(test::count_code(d, "scene.tface-index"), 1u);
  ASSERT_FALSE(s.meshes.empty());
  EXPECT_EQ(s.meshes[0].indices.size(), 3u * s.nodes[0].source_faces);
}

TEST(SceneCorpus, NotAseAndMissingFile) {
  Diagnostics d;
  Scene s;
  EXPECT_FALSE(load(test::corpus("does/not/exist.ase"), s, d));
  EXPECT_TRUE(d.has_errors());
  Diagnostics d2;
  EXPECT_FALSE(load(test::source("CMakeLists.txt"), s, d2));
  EXPECT_TRUE(d2.has_errors());
}

TEST(SceneCorpus, FixtureMirroredMultiSub) {
  Diagnostics d;
  Scene s;
  ASSERT_TRUE(load(test::fixture("scene/mirrored_multisub.ase"), s, d));
  EXPECT_EQ(test::count_code(d, "scene.cycle"), 1u);
  EXPECT_EQ(test::count_code(d, "scene.unknown-parent"), 1u);
  EXPECT_EQ(test::count_code(d, "scene.empty-submaterial"), 1u);
  const std::int32_t ni = s.find_node("Mirror");
  ASSERT_NE(ni, kNone);
  const Node& n = s.nodes[static_cast<std::size_t>(ni)];
  EXPECT_TRUE(n.mirrored);
  const Mesh& m = s.meshes[static_cast<std::size_t>(n.mesh)];
  EXPECT_GT(normal_winding_agreement(m, n.world), kNormalAgreement);
  // Faces with MTLID 0, 1, 2, 3 → slots 0, 1 (empty), 2, 0.
  std::vector<std::int32_t> mats;
  for (const Submesh& sm : m.submeshes) mats.push_back(sm.material);
  const std::int32_t multi = 0;
  const auto& subs = s.materials[multi].submaterials;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(mats, (std::vector<std::int32_t>{kNone, subs[0], subs[1]}));
}

}  // namespace
}  // namespace asekit
