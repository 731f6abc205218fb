// Scene import on hand-built documents: one behaviour of import_ase.h per test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "asekit/import/import_ase.h"
#include "doc_builder.h"

namespace asekit {
namespace {

using test::add_object;
using test::count_code;
using test::face;
using test::iface;
using test::kExact;
using test::near;

Scene run(const ase::Document& doc, Diagnostics& d, Axes axes = Axes::kMax) {
  ImportOptions opt;
  opt.axes = axes;
  opt.resolve_textures = false;
  return import_ase(doc, opt, d);
}

TEST(SceneImport, KindsTargetsAndOrder) {
  ase::Document doc;
  add_object(doc, ase::ObjectKind::kGeom, "Box");
  add_object(doc, ase::ObjectKind::kHelper, "Dummy", "Box");
  ase::Object& cam = add_object(doc, ase::ObjectKind::kCamera, "Cam");
  cam.tms.push_back(test::tm_translate("Cam.Target", {5, 0, 0}));
  ase::CameraSettings cs;
  cs.fov = 1.0f;
  cs.near_clip = 2.f;
  cs.far_clip = 300.f;
  cam.camera.push_back(cs);
  ase::Object& light = add_object(doc, ase::ObjectKind::kLight, "Spot");
  light.light_type = "Target";
  light.tms.push_back(test::tm_translate("Spot.Target", {0, 5, 0}));
  ase::LightSettings ls;
  ls.hotspot = 30.f;
  ls.falloff = 60.f;
  light.light.push_back(ls);
  add_object(doc, ase::ObjectKind::kShape, "Line");
  Diagnostics d;
  const Scene s = run(doc, d);
  ASSERT_EQ(s.nodes.size(), 7u);
  EXPECT_EQ(s.nodes[0].kind, NodeKind::kMesh);
  EXPECT_EQ(s.nodes[1].kind, NodeKind::kHelper);
  EXPECT_EQ(s.nodes[1].parent, 0);
  EXPECT_EQ(s.nodes[2].kind, NodeKind::kCamera);
  EXPECT_EQ(s.nodes[3].name, "Cam.Target");
  EXPECT_EQ(s.nodes[3].kind, NodeKind::kTarget);
  EXPECT_EQ(s.nodes[3].target_of, 2);
  EXPECT_EQ(s.nodes[3].parent, kNone);
  EXPECT_TRUE(near(Vec3(s.nodes[3].world[3]), Vec3(5, 0, 0), kExact));
  EXPECT_EQ(s.nodes[5].name, "Spot.Target");
  EXPECT_EQ(s.nodes[6].kind, NodeKind::kShape);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_TRUE(s.cameras[0].has_target);
  EXPECT_EQ(s.cameras[0].target_node, 3);
  EXPECT_FLOAT_EQ(s.cameras[0].fov_x, 1.0f);
  EXPECT_NEAR(std::tan(s.cameras[0].fov_y / 2) * kAseCameraAspect, std::tan(0.5f), kExact);
  EXPECT_FLOAT_EQ(s.cameras[0].near_clip, 2.f);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].type, LightType::kSpot);
  EXPECT_TRUE(s.lights[0].has_target);
  EXPECT_EQ(s.lights[0].target_node, 5);
  EXPECT_NEAR(s.lights[0].hotspot, glm::radians(30.f), kExact);
  EXPECT_NEAR(s.lights[0].falloff, glm::radians(60.f), kExact);
  EXPECT_STREQ(to_string(NodeKind::kTarget), "target");
  EXPECT_EQ(s.find_node("Spot.Target"), 5);
  EXPECT_EQ(s.find_node("nope"), kNone);
  // Order: every parent before its children; every node once.
  ASSERT_EQ(s.order.size(), s.nodes.size());
  std::vector<int> pos(s.nodes.size(), -1);
  for (std::size_t i = 0; i < s.order.size(); ++i) pos[static_cast<std::size_t>(s.order[i])] = static_cast<int>(i);
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    ASSERT_GE(pos[i], 0);
    if (s.nodes[i].parent != kNone) { EXPECT_LT(pos[static_cast<std::size_t>(s.nodes[i].parent)], pos[i]); }
  }
  EXPECT_EQ(s.roots.size(), 6u);
  // Scene time defaults when *SCENE is absent.
  EXPECT_EQ(s.time.first_frame, 0);
  EXPECT_EQ(s.time.last_frame, 0);
  EXPECT_EQ(s.time.frames_per_second, 30.0);
  EXPECT_EQ(s.time.ticks_per_frame, 160);
  EXPECT_EQ(d.error_count(), 0u);
}

TEST(SceneImport, ParentsUnknownCyclesAndSelf) {
  ase::Document doc;
  add_object(doc, ase::ObjectKind::kHelper, "A", "B");
  add_object(doc, ase::ObjectKind::kHelper, "B", "A");
  add_object(doc, ase::ObjectKind::kHelper, "Self", "Self");
  add_object(doc, ase::ObjectKind::kHelper, "Orphan", "Nobody");
  add_object(doc, ase::ObjectKind::kHelper, "C", "B");
  Diagnostics d;
  const Scene s = run(doc, d);
  EXPECT_EQ(count_code(d, "scene.cycle"), 2u);
  EXPECT_EQ(count_code(d, "scene.unknown-parent"), 1u);
  EXPECT_EQ(s.nodes[2].parent, kNone);
  EXPECT_EQ(s.nodes[3].parent, kNone);
  // Exactly one link of the A/B cycle is broken.
  EXPECT_TRUE((s.nodes[0].parent == kNone) != (s.nodes[1].parent == kNone));
  EXPECT_EQ(s.nodes[4].parent, 1);
  for (const Diagnostic& e : d.entries()) {
    if (e.code == "scene.unknown-parent") { EXPECT_EQ(e.line, 40u); }  // the object's loc
  }
  EXPECT_EQ(s.order.size(), s.nodes.size());
}

TEST(SceneImport, LocalIsWorldTimesInverseParent) {
  ase::Document doc;
  ase::Object& p = add_object(doc, ase::ObjectKind::kHelper, "P");
  // 90° about Z, scale 2, translated.
  p.tms[0] = test::tm_rows("P", {0, 2, 0}, {-2, 0, 0}, {0, 0, 2}, {10, 20, 30});
  ase::Object& c = add_object(doc, ase::ObjectKind::kHelper, "C", "P");
  c.tms[0] = test::tm_rows("C", {0, 2, 0}, {-2, 0, 0}, {0, 0, 2}, {12, 20, 30});
  Diagnostics d;
  for (Axes axes : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
    const Scene s = run(doc, d, axes);
    EXPECT_TRUE(near(s.nodes[0].world * s.nodes[1].local, s.nodes[1].world, 1e-4f)) << to_string(axes);
  }
  const Scene s = run(doc, d);
  // Max: local translation = (12-10, 0, 0) · inverse(parent rotation·scale) = (0, -1, 0).
  EXPECT_TRUE(near(Vec3(s.nodes[1].local[3]), Vec3(0, -1, 0), kExact));
}

TEST(SceneImport, MeshIsLocalAndFaceIndexErrors) {
  ase::Document doc;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Tri");
  o.tms[0] = test::tm_translate("Tri", {100, 0, 0});
  o.mesh = test::mesh({{100, 0, 0}, {101, 0, 0}, {100, 1, 0}},
                      {face(0, 0, 1, 2), face(1, 0, 2, 3), face(2, 0, 1, 2)});
  Diagnostics d;
  const Scene s = run(doc, d);
  ASSERT_EQ(s.meshes.size(), 1u);
  const Mesh& m = s.meshes[0];
  EXPECT_EQ(count_code(d, "scene.face-index"), 1u);
  for (const Diagnostic& e : d.entries()) {
    if (e.code != "scene.face-index") continue;
    EXPECT_EQ(e.line, 101u);
    EXPECT_EQ(e.column, 7u);
    EXPECT_NE(e.message.find("face 1 uses vertex 3, mesh has 3 vertices"), std::string::npos) << e.message;
  }
  EXPECT_EQ(count_code(d, "scene.faces-dropped"), 1u);
  EXPECT_EQ(m.indices.size(), 6u);
  EXPECT_EQ(m.source_faces, 3u);
  EXPECT_EQ(m.source_vertices, 3u);
  EXPECT_EQ(s.nodes[0].source_faces, 3u);
  for (std::size_t r = 0; r < m.positions.size(); ++r) {
    const Vec3 world = transform_point(s.nodes[0].world, m.positions[r]);
    EXPECT_TRUE(near(world, o.mesh->vertices[m.source_vertex[r]], kExact));
  }
  EXPECT_TRUE(near(m.bounds.min, Vec3(0, 0, 0), kExact));
  EXPECT_TRUE(near(m.bounds.max, Vec3(1, 1, 0), kExact));
  ASSERT_EQ(m.submeshes.size(), 1u);
  EXPECT_EQ(m.submeshes[0].material, kNone);
  EXPECT_EQ(m.submeshes[0].index_count, 6u);
  // Flat normal of a CCW triangle in the XY plane: +Z.
  for (const Vec3& n : m.normals) { EXPECT_TRUE(near(n, Vec3(0, 0, 1), kExact)); }
}

// The lecture builds one vertex per texture vertex; when a texture vertex is
// shared by corners with different positions that merges distinct vertices.
TEST(SceneImport, SharedTextureVertexWithDifferentPositions) {
  ase::Document doc;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Quad");
  o.mesh = test::mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {face(0, 0, 1, 2, 1), face(1, 0, 2, 3, 1)});
  ase::MapChannel ch;
  ch.tverts = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  ch.tfaces = {iface(0, 0, 1, 2), iface(1, 0, 1, 2)};  // tvert 1 on vertex 2 and 3's faces alike
  o.mesh->channels.push_back(ch);
  Diagnostics d;
  const Scene s = run(doc, d);
  const Mesh& m = s.meshes[0];
  EXPECT_EQ(m.positions.size(), 5u);  // (0,t0) (1,t1) (2,t2) (2,t1) (3,t2)
  std::set<std::pair<std::uint32_t, std::pair<float, float>>> seen;
  for (std::size_t r = 0; r < m.positions.size(); ++r)
    seen.insert({m.source_vertex[r], {m.uvs[0][r].x, m.uvs[0][r].y}});
  EXPECT_EQ(seen.size(), m.positions.size());
  // Smoothing group 1 shared: vertices 0 and 2 have one normal each.
  EXPECT_EQ(d.error_count(), 0u);
}

TEST(SceneImport, SmoothingGroups) {
  // Two faces folded 90° along the edge 0-1.
  ase::Document doc;
  for (std::uint32_t sg : {1u, 0u, 2u}) {
    ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Fold" + std::to_string(sg));
    o.mesh = test::mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                        {face(0, 0, 1, 2, 1), face(1, 1, 0, 3, sg)});
  }
  Diagnostics d;
  const Scene s = run(doc, d);
  // Shared group: the edge vertices get one averaged normal.
  const Mesh& smooth = s.meshes[0];
  EXPECT_EQ(smooth.positions.size(), 4u);
  for (std::size_t r = 0; r < smooth.positions.size(); ++r) {
    if (smooth.source_vertex[r] <= 1) { EXPECT_TRUE(near(smooth.normals[r], glm::normalize(Vec3(0, 1, 1)), kExact)); }
  }
  // Flat (0) and different groups: edge vertices split.
  EXPECT_EQ(s.meshes[1].positions.size(), 6u);
  EXPECT_EQ(s.meshes[2].positions.size(), 6u);
}

TEST(SceneImport, FileNormalsUsedAsIsInLocalSpace) {
  ase::Document doc;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Tri");
  // Rotated 90° about X: local +Z is world -Y... file normals are object space.
  o.tms[0] = test::tm_rows("Tri", {1, 0, 0}, {0, 0, 1}, {0, -1, 0}, {0, 0, 0});
  o.mesh = test::mesh({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {face(0, 0, 1, 2)});
  ase::FaceNormals fn;
  fn.face = 0;
  fn.normal = {0, 0, 1};
  fn.corner_count = 3;
  for (int k = 0; k < 3; ++k) {
    fn.corner_vertex[k] = static_cast<std::uint32_t>(k);
    fn.corner[k] = glm::normalize(Vec3(0.1f * static_cast<float>(k), 0, 1));
  }
  o.mesh->normals.push_back(fn);
  o.mesh->has_normals = true;
  Diagnostics d;
  const Scene s = run(doc, d);
  const Mesh& m = s.meshes[0];
  for (std::size_t r = 0; r < m.positions.size(); ++r)
    EXPECT_TRUE(near(m.normals[r], fn.corner[m.source_vertex[r]], kExact));
  // And a bad normal vertex index: computed instead, with an error.
  o.mesh->normals[0].corner_vertex[1] = 9;
  Diagnostics d2;
  const Scene s2 = run(doc, d2);
  EXPECT_EQ(count_code(d2, "scene.normal-index"), 1u);
  for (const Vec3& n : s2.meshes[0].normals) { EXPECT_TRUE(near(n, Vec3(0, 0, 1), kExact)); }
}

TEST(SceneImport, TFaceIndexOutOfRangeKeepsFaceWithZeroUv) {
  ase::Document doc;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Quad");
  o.mesh = test::mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {face(0, 0, 1, 2), face(1, 0, 2, 3)});
  ase::MapChannel ch;
  ch.tverts = {{0.5f, 0.5f, 0}, {1, 0.25f, 0}, {1, 1, 0}};
  ch.tfaces = {iface(0, 0, 1, 2), iface(1, 0, 2, 7)};
  o.mesh->channels.push_back(ch);
  ase::Document cdoc = doc;
  Diagnostics d;
  const Scene s = run(doc, d);
  EXPECT_EQ(count_code(d, "scene.tface-index"), 1u);
  for (const Diagnostic& e : d.entries())
    if (e.code == "scene.tface-index") { EXPECT_EQ(e.line, 201u); }
  const Mesh& m = s.meshes[0];
  EXPECT_EQ(m.indices.size(), 6u);
  for (std::size_t i = 3; i < 6; ++i) { EXPECT_EQ(m.uvs[0][m.indices[i]], Vec2(0.f)); }
  EXPECT_EQ(m.uvs[0][m.indices[1]], Vec2(1, 0.25f));
}

TEST(SceneImport, MultiSubObjectMtlidMapping) {
  ase::Document doc;
  ase::Material std0;
  std0.name = "Plain";
  std0.transparency = 0.25f;
  ase::Material multi;
  multi.name = "Multi";
  multi.material_class = "Multi/Sub-Object";
  for (int i = 0; i < 3; ++i) {
    ase::Material sub;
    sub.index = i;
    sub.name = "Sub" + std::to_string(i);
    multi.submaterials.push_back(sub);
  }
  multi.declared_submaterials = 3;
  multi.has_numsubmtls = true;
  ase::Material gaps = multi;
  gaps.name = "Gaps";
  gaps.submaterials.erase(gaps.submaterials.begin() + 1);  // slots 0 and 2 written
  doc.materials = {std0, multi, gaps};
  auto add = [&](const std::string& name, int mat) {
    ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, name);
    o.material_ref = mat;
    std::vector<ase::Face> faces;
    std::vector<Vec3> verts;
    for (std::int32_t id : {0, 1, 2, 3, 4, 5, -1}) {
      const auto b = static_cast<std::uint32_t>(verts.size());
      verts.insert(verts.end(), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
      faces.push_back(face(static_cast<std::uint32_t>(faces.size()), b, b + 1, b + 2, 0, id));
    }
    o.mesh = test::mesh(verts, faces);
  };
  add("UsesMulti", 1);
  add("UsesGaps", 2);
  add("UsesPlain", 0);
  add("NoMaterial", -1);
  add("BadRef", 9);
  Diagnostics d;
  const Scene s = run(doc, d);
  ASSERT_EQ(s.top_level_materials, 3u);
  ASSERT_EQ(s.materials.size(), 3u + 3u + 2u);
  EXPECT_EQ(s.materials[3].name, "Sub0");
  EXPECT_EQ(s.materials[3].parent, 1);
  EXPECT_EQ(s.materials[1].submaterials, (std::vector<std::int32_t>{3, 4, 5}));
  EXPECT_EQ(s.materials[2].submaterials, (std::vector<std::int32_t>{6, 7}));
  EXPECT_EQ(s.materials[2].submaterial_slots, (std::vector<int>{0, 2}));
  EXPECT_FLOAT_EQ(s.materials[0].opacity, 0.75f);
  auto tri_material = [&](const Mesh& m) {
    // material of the triangle made from vertices 3k..3k+2 (face k)
    std::vector<std::int32_t> out(7, -2);
    for (const Submesh& sm : m.submeshes)
      for (std::uint32_t i = sm.first_index; i < sm.first_index + sm.index_count; i += 3)
        out[m.source_vertex[m.indices[i]] / 3] = sm.material;
    return out;
  };
  // Contiguous: m mod 3 in file order (-1 → 2).
  EXPECT_EQ(tri_material(s.meshes[0]), (std::vector<std::int32_t>{3, 4, 5, 3, 4, 5, 5}));
  // Gaps: slot m mod 3; slot 1 is empty → kNone.
  EXPECT_EQ(tri_material(s.meshes[1]), (std::vector<std::int32_t>{6, kNone, 7, 6, kNone, 7, 7}));
  EXPECT_EQ(count_code(d, "scene.empty-submaterial"), 1u);
  EXPECT_EQ(tri_material(s.meshes[2]), (std::vector<std::int32_t>(7, 0)));
  EXPECT_EQ(tri_material(s.meshes[3]), (std::vector<std::int32_t>(7, kNone)));
  EXPECT_EQ(tri_material(s.meshes[4]), (std::vector<std::int32_t>(7, kNone)));
  EXPECT_EQ(count_code(d, "scene.material-ref"), 1u);
  // Submeshes ordered by material, contiguous index ranges.
  const Mesh& m0 = s.meshes[0];
  ASSERT_EQ(m0.submeshes.size(), 3u);
  EXPECT_EQ(m0.submeshes[0].first_index, 0u);
  EXPECT_EQ(m0.submeshes[1].first_index, m0.submeshes[0].index_count);
  EXPECT_EQ(s.nodes[0].material, 1);
}

TEST(SceneImport, MirroredNodeFacesOutwardInWorld) {
  // A tetrahedron whose file (world) winding faces outward, under a TM
  // mirrored in X, as the exporter writes it.
  ase::Document doc;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Mirror");
  o.tms[0] = test::tm_rows("Mirror", {-1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 0, 0});
  o.mesh = test::mesh({{5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {5, 0, 1}},
                      {face(0, 0, 2, 1, 1), face(1, 0, 1, 3, 1), face(2, 0, 3, 2, 1), face(3, 1, 2, 3, 1)});
  for (std::uint32_t smooth : {0u, 1u}) {
    for (ase::Face& f : o.mesh->faces) f.smoothing = smooth;
    Diagnostics d;
    const Scene s = run(doc, d);
    EXPECT_TRUE(s.nodes[0].mirrored);
    const Mesh& m = s.meshes[0];
    const Vec3 centre(5.25f, 0.25f, 0.25f);
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
      const Vec3 g = test::world_face_normal(m, s.nodes[0].world, t);
      const Vec3 a = transform_point(s.nodes[0].world, m.positions[m.indices[t * 3]]);
      EXPECT_GT(glm::dot(g, a - centre), 0.f) << "triangle " << t;  // outward in world
      // Smoothing a sharp tetrahedron can make a corner normal perpendicular to a
      // face; the face's corners together must still point outward.
      Vec3 sum(0.f);
      for (int k = 0; k < 3; ++k) {
        const Vec3 wn = test::world_normal(s.nodes[0].world, m.normals[m.indices[t * 3 + static_cast<std::size_t>(k)]]);
        EXPECT_GE(glm::dot(wn, g), -kExact) << "normal of triangle " << t << " smoothing " << smooth;
        sum += wn;
      }
      EXPECT_GT(glm::dot(sum, g), 0.f) << "triangle " << t << " smoothing " << smooth;
    }
  }
}

TEST(SceneImport, AxesD3DFollowsLectureRules) {
  ase::Document doc;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Tri");
  o.tms[0] = test::tm_rows("Tri", {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, {1, 2, 3});
  o.mesh = test::mesh({{1, 2, 3}, {1, 3, 3}, {0, 2, 3.5f}}, {face(0, 0, 1, 2)});
  ase::MapChannel ch;
  ch.tverts = {{0.1f, 0.2f, 0}, {0.3f, 0.4f, 0}, {0.5f, 0.9f, 0}};
  ch.tfaces = {iface(0, 0, 1, 2)};
  o.mesh->channels.push_back(ch);
  Diagnostics d;
  const Scene max = run(doc, d, Axes::kMax);
  const Scene d3d = run(doc, d, Axes::kD3D);
  const Scene gl = run(doc, d, Axes::kGL);
  const Mesh& a = max.meshes[0];
  const Mesh& b = d3d.meshes[0];
  ASSERT_EQ(a.positions.size(), b.positions.size());
  // Triangle (a, b, c) → (a, c, b), positions (x, z, y), uv (u, 1 − v).
  for (int k : {0, 1, 2}) {
    const int kd = k == 0 ? 0 : 3 - k;
    const Vec3 pm = a.positions[a.indices[static_cast<std::size_t>(k)]];
    const Vec3 pd = b.positions[b.indices[static_cast<std::size_t>(kd)]];
    EXPECT_TRUE(near(pd, Vec3(pm.x, pm.z, pm.y), kExact));
    const Vec2 um = a.uvs[0][a.indices[static_cast<std::size_t>(k)]];
    const Vec2 ud = b.uvs[0][b.indices[static_cast<std::size_t>(kd)]];
    EXPECT_NEAR(ud.x, um.x, kExact);
    EXPECT_NEAR(ud.y, 1.f - um.y, kExact);
  }
  // TM: rows 2↔3 (1-based: Y and Z rows) then columns 2↔3.
  const Mat4& wm = max.nodes[0].world;
  Mat4 lect = wm;
  std::swap(lect[1], lect[2]);
  for (int r = 0; r < 4; ++r) std::swap(lect[r][1], lect[r][2]);
  EXPECT_TRUE(near(d3d.nodes[0].world, lect, kExact));
  // GL keeps winding (a, b, c) and the world · local relation of the vertices.
  const Mesh& g = gl.meshes[0];
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec3 wmax = transform_point(wm, a.positions[a.indices[k]]);
    const Vec3 wgl = transform_point(gl.nodes[0].world, g.positions[g.indices[k]]);
    EXPECT_TRUE(near(wgl, Vec3(wmax.x, wmax.z, -wmax.y), 1e-4f));
  }
  // Every convention: world-space vertices are the file's, converted.
  for (const Scene* s : {&max, &d3d, &gl}) {
    const Mesh& m = s->meshes[0];
    for (std::size_t r = 0; r < m.positions.size(); ++r) {
      const Vec3 w = transform_point(s->nodes[0].world, m.positions[r]);
      EXPECT_TRUE(near(w, convert_point(s->axes, o.mesh->vertices[m.source_vertex[r]]), 1e-4f));
    }
  }
}

TEST(SceneImport, SingularTmAndNanVertices) {
  ase::Document doc;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Flat");
  o.tms[0] = test::tm_rows("Flat", {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 1, 1});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  o.mesh = test::mesh({{1, 1, 1}, {2, 1, 1}, {1, 2, 1}, {nan, 0, 0}}, {face(0, 0, 1, 2), face(1, 0, 1, 3)});
  Diagnostics d;
  const Scene s = run(doc, d);
  EXPECT_EQ(count_code(d, "scene.singular-tm"), 1u);
  const Mesh& m = s.meshes[0];
  for (std::size_t r = 0; r < m.positions.size(); ++r) {
    if (m.source_vertex[r] == 3) continue;
    EXPECT_TRUE(std::isfinite(m.positions[r].x) && std::isfinite(m.positions[r].z));
  }
  EXPECT_FALSE(m.bounds.empty());
  EXPECT_TRUE(std::isfinite(m.bounds.min.x) && std::isfinite(m.bounds.max.x));
  const Bounds wb = s.world_bounds();
  EXPECT_TRUE(std::isfinite(wb.min.x) && std::isfinite(wb.max.x));
}

TEST(SceneImport, HelperBoundsAndShapesInLocalSpace) {
  ase::Document doc;
  ase::Object& h = add_object(doc, ase::ObjectKind::kHelper, "Box");
  h.tms[0] = test::tm_translate("Box", {10, 0, 0});
  h.helper_class = "Dummy";
  h.bbox_min = Vec3(9, -1, -1);
  h.bbox_max = Vec3(11, 1, 1);
  ase::Object& sh = add_object(doc, ase::ObjectKind::kShape, "Line");
  sh.tms[0] = test::tm_translate("Line", {0, 0, 5});
  ase::ShapeLine line;
  line.points = {{0, 0, 5}, {1, 0, 5}};
  line.closed = true;
  sh.lines.push_back(line);
  Diagnostics d;
  const Scene s = run(doc, d);
  ASSERT_EQ(s.helpers.size(), 1u);
  EXPECT_EQ(s.helpers[0].helper_class, "Dummy");
  EXPECT_TRUE(near(s.helpers[0].bounds.min, Vec3(-1, -1, -1), kExact));
  EXPECT_TRUE(near(s.helpers[0].bounds.max, Vec3(1, 1, 1), kExact));
  ASSERT_EQ(s.shapes.size(), 1u);
  EXPECT_TRUE(s.shapes[0].lines[0].closed);
  EXPECT_TRUE(near(s.shapes[0].lines[0].points[1], Vec3(1, 0, 0), kExact));
}

TEST(SceneImport, MeshAnimationSnapshots) {
  ase::Document doc;
  doc.has_scene = true;
  doc.scene.has_frame_speed = doc.scene.has_ticks_per_frame = true;
  doc.scene.frame_speed = 25;
  doc.scene.ticks_per_frame = 192;
  ase::Object& o = add_object(doc, ase::ObjectKind::kGeom, "Morph");
  o.tms[0] = test::tm_translate("Morph", {0, 0, 1});
  o.mesh = test::mesh({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, {face(0, 0, 1, 2)});
  ase::Mesh snap = test::mesh({{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}, {face(0, 0, 1, 2)});
  snap.timevalue = 4800;
  ase::Mesh other = test::mesh({{0, 0, 2}, {1, 0, 2}, {0, 1, 2}}, {face(0, 0, 2, 1)});
  other.timevalue = 9600;
  o.mesh_animation = {snap, other};
  Diagnostics d;
  const Scene s = run(doc, d);
  const Mesh& m = s.meshes[0];
  ASSERT_EQ(m.snapshots.size(), 1u);
  EXPECT_EQ(count_code(d, "scene.mesh-animation-topology"), 1u);
  EXPECT_DOUBLE_EQ(m.snapshots[0].time_s, 1.0);
  ASSERT_EQ(m.snapshots[0].positions.size(), m.positions.size());
  for (std::size_t r = 0; r < m.positions.size(); ++r)
    EXPECT_TRUE(near(m.snapshots[0].positions[r], m.positions[r] + Vec3(0, 0, 1), kExact));
  EXPECT_EQ(s.time.ticks_per_second(), 4800.0);
}

TEST(SceneImport, MaterialsAndTextureWarningsOncePerPath) {
  ase::Document doc;
  ase::Material mat;
  mat.name = "Tex";
  ase::Map map;
  map.kind = ase::MapKind::kDiffuse;
  map.bitmap = "c:\\nowhere\\missing.tga";
  map.has_bitmap = true;
  map.u_tiling = 2.f;
  map.angle = 0.5f;
  ase::Map none = map;
  none.bitmap = "None";
  mat.maps = {map, map, none};
  doc.materials = {mat, mat};
  Diagnostics d;
  ImportOptions opt;
  opt.model_path = test::fixture("scene/textures/model.ase");
  const Scene s = import_ase(doc, opt, d);
  EXPECT_EQ(count_code(d, "scene.texture-not-found"), 1u);
  ASSERT_EQ(s.materials[0].maps.size(), 3u);
  EXPECT_EQ(s.materials[0].maps[0].kind, MapKind::kDiffuse);
  EXPECT_EQ(s.materials[0].maps[0].path, map.bitmap);
  EXPECT_TRUE(s.materials[0].maps[0].resolved.empty());
  EXPECT_FLOAT_EQ(s.materials[0].maps[0].tiling.x, 2.f);
  EXPECT_FLOAT_EQ(s.materials[0].maps[0].angle, 0.5f);
}

}  // namespace
}  // namespace asekit
