// asekit/obj/export.h: the OBJ / MTL text of a hand-built scene, written out by
// hand from the format's rules, and the "obj.*" diagnostics.
#include <gtest/gtest.h>

#include <algorithm>

#include "asekit/obj/export.h"

namespace {

using namespace asekit;

// One triangle node at (10, 0, 0) in Max axes, with material "Mat A".
Scene triangle_scene() {
  Scene s;
  s.axes = Axes::kMax;
  Mesh m;
  m.positions = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}};
  m.normals = {{0.f, 0.f, 1.f}, {0.f, 0.f, 1.f}, {0.f, 0.f, 1.f}};
  m.uvs = {{{0.f, 0.f}, {1.f, 0.f}, {0.f, 0.5f}}};
  m.indices = {0, 1, 2};
  m.submeshes = {{0, 0, 3}};
  s.meshes.push_back(m);
  Material mat;
  mat.name = "Mat A";
  mat.diffuse = Vec3(0.5f, 0.25f, 1.f);
  s.materials.push_back(mat);
  s.top_level_materials = 1;
  Node n;
  n.name = "tri";
  n.kind = NodeKind::kMesh;
  n.mesh = 0;
  n.world = n.local = mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {10, 0, 0});
  s.nodes.push_back(n);
  s.order = {0};
  s.roots = {0};
  return s;
}

std::size_t count_code(const Diagnostics& d, std::string_view code) {
  return static_cast<std::size_t>(std::count_if(d.entries().begin(), d.entries().end(),
                                                [&](const Diagnostic& e) { return e.code == code; }));
}

TEST(ObjExport, WritesWorldVerticesMaterialAndFaces) {
  const Scene s = triangle_scene();
  obj::ExportOptions opt;
  opt.stem = "t";
  const obj::ExportResult r = obj::export_obj(s, opt);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.files.size(), 2u);
  EXPECT_EQ(r.files[0].name, "t.obj");
  EXPECT_EQ(r.files[1].name, "t.mtl");
  // World = local · world (translation 10 along x); Max keeps (u, v) so OBJ's v is the file's.
  EXPECT_EQ(r.files[0].bytes,
            "# asekit OBJ export\nmtllib t.mtl\n"
            "o tri\n"
            "v 10 0 0\nv 11 0 0\nv 10 1 0\n"
            "vt 0 0\nvt 1 0\nvt 0 0.5\n"
            "vn 0 0 1\nvn 0 0 1\nvn 0 0 1\n"
            "usemtl Mat_A\n"
            "f 1/1/1 2/2/2 3/3/3\n");
  // Ks = specular × level (0), Ns = 2^(10·0) = 1, d = opacity, illum 1 without a level.
  EXPECT_EQ(r.files[1].bytes,
            "# asekit OBJ export\n"
            "\nnewmtl Mat_A\nKa 0 0 0\nKd 0.5 0.25 1\nKs 0 0 0\nNs 1\nd 1\nillum 1\n");
  EXPECT_EQ(r.diagnostics.entries().size(), 0u);
}

TEST(ObjExport, D3DScenesAreRewoundAndFlipV) {
  Scene s = triangle_scene();
  s.axes = Axes::kD3D;  // the numbers are taken as they are: only winding and v change
  const obj::ExportResult r = obj::export_obj(s, obj::ExportOptions{});
  ASSERT_TRUE(r.ok);
  const std::string& o = r.files[0].bytes;
  EXPECT_NE(o.find("vt 0 1\nvt 1 1\nvt 0 0.5\n"), std::string::npos) << o;
  EXPECT_NE(o.find("f 1/1/1 3/3/3 2/2/2\n"), std::string::npos) << o;
}

TEST(ObjExport, ProblemsAreDiagnosticsWithCodesReportedOnce) {
  Scene s = triangle_scene();
  TextureMap reflect;
  reflect.kind = MapKind::kReflect;  // no MTL key
  reflect.resolved = "/textures/sky.png";
  TextureMap diffuse;
  diffuse.kind = MapKind::kDiffuse;
  diffuse.path = "wood.bmp";
  diffuse.resolved = "/textures/missing.bmp";
  s.materials[0].maps = {reflect, diffuse, reflect};
  // A second node using the same material: the material (and its warnings) is written once.
  Node twin = s.nodes[0];
  twin.name = "twin";
  s.nodes.push_back(twin);
  s.order = {0, 1};
  s.roots = {0, 1};

  obj::ExportOptions opt;
  opt.read_file = [](const std::string&, std::string&) { return false; };
  const obj::ExportResult r = obj::export_obj(s, opt);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(count_code(r.diagnostics, "obj.map-kind"), 1u);
  EXPECT_EQ(count_code(r.diagnostics, "obj.texture-read"), 1u);
  EXPECT_EQ(r.diagnostics.warning_count(), 2u);
  EXPECT_FALSE(r.diagnostics.has_errors());
  for (const Diagnostic& d : r.diagnostics.entries()) {
    EXPECT_EQ(d.severity, Severity::kWarning);
    EXPECT_EQ(d.line, 0u);  // about Scene data, not a position in a file
    EXPECT_FALSE(d.message.empty());
  }
  // Reported once: the map-kind warning names the kind, the read warning the file.
  ASSERT_EQ(r.diagnostics.entries().size(), 2u);
  EXPECT_NE(r.diagnostics.entries()[0].message, r.diagnostics.entries()[1].message);
  EXPECT_EQ(r.files.size(), 2u);  // no texture copied
  EXPECT_EQ(r.files[1].bytes.find("map_"), std::string::npos) << r.files[1].bytes;
}

TEST(ObjExport, ReadableTexturesAreCopiedUnderSafeNames) {
  Scene s = triangle_scene();
  TextureMap diffuse;
  diffuse.kind = MapKind::kDiffuse;
  diffuse.path = "C:\\maps\\wood grain.bmp";
  diffuse.resolved = "/textures/wood grain.bmp";
  s.materials[0].maps = {diffuse};
  obj::ExportOptions opt;
  opt.stem = "m";
  opt.read_file = [](const std::string& p, std::string& b) {
    b = "BM" + p;
    return true;
  };
  const obj::ExportResult r = obj::export_obj(s, opt);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.files.size(), 3u);
  EXPECT_EQ(r.files[2].name, "m_0_wood_grain.bmp");
  EXPECT_EQ(r.files[2].bytes, "BM/textures/wood grain.bmp");
  EXPECT_NE(r.files[1].bytes.find("map_Kd m_0_wood_grain.bmp\n"), std::string::npos) << r.files[1].bytes;
  EXPECT_TRUE(r.diagnostics.entries().empty());
}

// glTF's emissive maps ("self_illum" in its importer) and ASE's self-illumination
// maps ("selfillum") are one kind, so both become the MTL emission map.
TEST(ObjExport, EmissiveMapsOfEveryFormatAreMapKe) {
  ASSERT_EQ(parse_map_kind("self_illum"), MapKind::kSelfIllum);
  ASSERT_EQ(parse_map_kind("selfillum"), MapKind::kSelfIllum);
  EXPECT_EQ(parse_map_kind("emission"), std::nullopt);
  for (const char* spelling : {"self_illum", "selfillum"}) {
    Scene s = triangle_scene();
    TextureMap glow;
    glow.kind = *parse_map_kind(spelling);
    glow.resolved = "/textures/glow.png";
    s.materials[0].maps = {glow};
    obj::ExportOptions opt;
    opt.stem = "m";
    opt.read_file = [](const std::string&, std::string& b) {
      b = "PNG";
      return true;
    };
    const obj::ExportResult r = obj::export_obj(s, opt);
    ASSERT_TRUE(r.ok) << spelling;
    ASSERT_EQ(r.files.size(), 3u) << spelling;
    EXPECT_NE(r.files[1].bytes.find("map_Ke m_0_glow.png\n"), std::string::npos) << spelling << r.files[1].bytes;
    EXPECT_EQ(count_code(r.diagnostics, "obj.map-kind"), 0u) << spelling;
  }
}

TEST(ObjExport, UnusableSkinIsAWarningAndTheRestMeshIsWritten) {
  Scene s = triangle_scene();
  Skin skin;
  skin.mesh = 0;
  skin.joints = {0};
  skin.offsets = {};  // one joint, no offset: cannot be applied
  s.skins.push_back(skin);
  s.meshes[0].skin = 0;
  const obj::ExportResult r = obj::export_obj(s, obj::ExportOptions{});
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(count_code(r.diagnostics, "obj.skin"), 1u);
  EXPECT_NE(r.files[0].bytes.find("v 0 0 0\nv 1 0 0\nv 0 1 0\n"), std::string::npos) << r.files[0].bytes;
}

}  // namespace
