// The glTF exporter's diagnostics (asekit/gltf/export.h "Errors"): each
// problem built into a small Scene gives its documented code and severity,
// about Scene data (no file, no position), each distinct message once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "asekit/gltf/export.h"
#include "asekit/image/image.h"

namespace asekit {
namespace {

std::size_t count_code(const Diagnostics& d, std::string_view code) {
  return static_cast<std::size_t>(std::count_if(d.entries().begin(), d.entries().end(),
                                                [&](const Diagnostic& e) { return e.code == code; }));
}

std::string all(const Diagnostics& d) {
  std::string s;
  for (const Diagnostic& x : d.entries()) s += format(x) + " [" + x.code + "]\n";
  return s;
}

// One mesh node "tri" with a triangle (material 0 when `material`).
Scene triangle_scene(bool material = false) {
  Scene s;
  s.axes = Axes::kGL;
  Mesh m;
  m.positions = {Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f)};
  m.indices = {0, 1, 2};
  m.submeshes = {{material ? 0 : kNone, 0, 3}};
  s.meshes.push_back(m);
  Node n;
  n.name = "tri";
  n.kind = NodeKind::kMesh;
  n.mesh = 0;
  s.nodes.push_back(n);
  s.order = {0};
  s.roots = {0};
  return s;
}

void expect_only_warnings_about_scene_data(const gltf::ExportResult& r) {
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.diagnostics.error_count(), 0u) << all(r.diagnostics);
  for (const Diagnostic& d : r.diagnostics.entries()) {
    EXPECT_EQ(d.severity, Severity::kWarning) << d.code;
    EXPECT_TRUE(d.file.empty()) << d.code;
    EXPECT_EQ(d.line, 0u) << d.code;
    EXPECT_FALSE(d.message.empty()) << d.code;
  }
}

TEST(GltfDiagnostics, CleanSceneHasNone) {
  const gltf::ExportResult r = gltf::export_gltf(triangle_scene(), {});
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.diagnostics.entries().empty()) << all(r.diagnostics);
}

TEST(GltfDiagnostics, OtherAxesAreAnErrorWithNoFiles) {
  Scene s = triangle_scene();
  s.axes = Axes::kMax;
  const gltf::ExportResult r = gltf::export_gltf(s, {});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.files.empty());
  ASSERT_EQ(r.diagnostics.entries().size(), 1u) << all(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.axes");
  EXPECT_EQ(r.diagnostics.entries()[0].severity, Severity::kError);
}

// Material maps: a specular map (no core equivalent), a diffuse map with a UVW
// angle that read_file cannot read, then the same with no reader at all, and
// bytes that are no image.
TEST(GltfDiagnostics, MaterialAndTextureProblems) {
  Scene s = triangle_scene(true);
  Material mat;
  mat.name = "Mat";
  TextureMap diffuse;
  diffuse.path = diffuse.resolved = "missing.png";
  diffuse.angle = 0.5f;
  TextureMap specular;
  specular.kind = MapKind::kSpecular;
  specular.path = specular.resolved = "spec.png";
  mat.maps = {diffuse, specular};
  s.materials.push_back(mat);

  gltf::ExportOptions opt;
  opt.read_file = [](const std::string&, std::string&) { return false; };
  gltf::ExportResult r = gltf::export_gltf(s, opt);
  expect_only_warnings_about_scene_data(r);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.map-kind"), 1u) << all(r.diagnostics);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.texture-read"), 1u) << all(r.diagnostics);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.texture-decode"), 0u) << all(r.diagnostics);
  // The angle is reported only for a texture that is written.
  EXPECT_EQ(count_code(r.diagnostics, "gltf.uv-angle"), 0u) << all(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries().size(), 2u) << all(r.diagnostics);

  r = gltf::export_gltf(s, {});  // no reader
  expect_only_warnings_about_scene_data(r);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.texture-read"), 1u) << all(r.diagnostics);

  opt.read_file = [](const std::string&, std::string& b) {
    b = "not an image";
    return true;
  };
  r = gltf::export_gltf(s, opt);
  expect_only_warnings_about_scene_data(r);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.texture-decode"), 1u) << all(r.diagnostics);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.texture-read"), 0u) << all(r.diagnostics);
}

// An image embedded in the model that cannot be decoded, with a UVW angle:
// the angle is reported once the texture exists, so here only the decode.
TEST(GltfDiagnostics, EmbeddedImageThatCannotBeDecoded) {
  Scene s = triangle_scene(true);
  Material mat;
  TextureMap map;
  map.path = "embedded:0";
  map.embedded = "DDS junk";
  mat.maps = {map};
  s.materials.push_back(mat);
  const gltf::ExportResult r = gltf::export_gltf(s, {});
  expect_only_warnings_about_scene_data(r);
  ASSERT_EQ(r.diagnostics.entries().size(), 1u) << all(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.texture-decode");
}

// A texture that is written, with a UVW angle glTF cannot hold: the map is
// kept, the angle reported.
TEST(GltfDiagnostics, UvAngleOfAWrittenTexture) {
  Scene s = triangle_scene(true);
  Material mat;
  mat.name = "Mat";
  TextureMap map;
  map.path = map.resolved = "red.png";
  map.angle = 0.5f;
  mat.maps = {map};
  s.materials.push_back(mat);
  gltf::ExportOptions opt;
  opt.read_file = [](const std::string&, std::string& b) {
    b = image::encode_png(image::make_image(2, 2, 0xff0000ffu));
    return true;
  };
  const gltf::ExportResult r = gltf::export_gltf(s, opt);
  expect_only_warnings_about_scene_data(r);
  ASSERT_EQ(r.diagnostics.entries().size(), 1u) << all(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.uv-angle");
  EXPECT_NE(r.files[0].bytes.find("baseColorTexture"), std::string::npos);
}

// Two submeshes past the vertices give the same message: reported once; a
// non-finite position is written at the origin.
TEST(GltfDiagnostics, MeshProblemsReportedOnce) {
  Scene s = triangle_scene();
  Mesh& m = s.meshes[0];
  m.positions[1].x = std::numeric_limits<float>::quiet_NaN();
  m.indices = {0, 1, 2, 0, 1, 7, 7, 1, 0};
  m.submeshes = {{kNone, 0, 3}, {kNone, 3, 3}, {kNone, 6, 3}};
  const gltf::ExportResult r = gltf::export_gltf(s, {});
  expect_only_warnings_about_scene_data(r);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.submesh-index"), 1u) << all(r.diagnostics);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.position"), 1u) << all(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries().size(), 2u) << all(r.diagnostics);
}

TEST(GltfDiagnostics, TooManySnapshotsAreNoMorphTargets) {
  Scene s = triangle_scene();
  s.meshes[0].snapshots.resize(1025);
  for (Mesh::Snapshot& snap : s.meshes[0].snapshots) snap.positions = s.meshes[0].positions;
  const gltf::ExportResult r = gltf::export_gltf(s, {});
  expect_only_warnings_about_scene_data(r);
  ASSERT_EQ(r.diagnostics.entries().size(), 1u) << all(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.vertex-animation");
}

// A node with a mesh and a shape, a singular sheared local (x and y axes not
// orthogonal, no z axis), a name that is not UTF-8 and scene extras that are
// not a JSON object.
TEST(GltfDiagnostics, NodeAndTextProblems) {
  Scene s = triangle_scene();
  Shape shape;
  shape.lines.push_back({{Vec3(0.f), Vec3(1.f, 0.f, 0.f)}, false});
  s.shapes.push_back(shape);
  s.nodes[0].shape = 0;
  Node sheared;
  sheared.name = "bad\xff";
  sheared.kind = NodeKind::kHelper;
  sheared.local[1] = Vec4(1.f, 1.f, 0.f, 0.f);
  sheared.local[2] = Vec4(0.f);
  sheared.world = sheared.local;
  s.nodes.push_back(sheared);
  s.order = {0, 1};
  s.roots = {0, 1};
  gltf::ExportOptions opt;
  opt.scene_extras = "[1, 2]";
  const gltf::ExportResult r = gltf::export_gltf(s, opt);
  expect_only_warnings_about_scene_data(r);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.shape"), 1u) << all(r.diagnostics);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.shear"), 1u) << all(r.diagnostics);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.utf8"), 1u) << all(r.diagnostics);
  EXPECT_EQ(count_code(r.diagnostics, "gltf.extras"), 1u) << all(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries().size(), 4u) << all(r.diagnostics);
}

}  // namespace
}  // namespace asekit
