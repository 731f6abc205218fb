// Every parser diagnostic: its code and its line:column, from authored fixtures
// under tests/fixtures/ase or in-memory strings.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ase_test_util.h"
#include "test_paths.h"

namespace {

using namespace asekit;
using namespace asekit::ase;
using asekit::test::count_diag;
using asekit::test::dump;
using asekit::test::find_diag;
using asekit::test::read_all;

struct Parsed {
  Diagnostics diags;
  Document doc;
};

Parsed parse_fixture(const std::string& name) {
  const std::string path = asekit::test::fixture("ase/" + name);
  const std::string bytes = read_all(path);
  EXPECT_FALSE(bytes.empty()) << path;
  Parsed p{Diagnostics(path), {}};
  p.doc = parse(bytes, p.diags);
  return p;
}

Parsed parse_text(std::string_view text) {
  Parsed p{Diagnostics("mem.ase"), {}};
  p.doc = parse(text, p.diags);
  return p;
}

void expect_at(const Diagnostics& d, std::string_view code, std::uint32_t line, std::uint32_t column,
               Severity sev = Severity::kError) {
  const Diagnostic* e = find_diag(d, code);
  ASSERT_NE(e, nullptr) << "no " << code << " in:\n" << dump(d);
  EXPECT_EQ(e->line, line) << format(*e);
  EXPECT_EQ(e->column, column) << format(*e);
  EXPECT_EQ(e->severity, sev) << format(*e);
}

TEST(AseDiagnostics, LecturePyramidCountMismatch) {
  const std::string path = asekit::test::shared_fixture("lecture_pyramid.ase");
  Diagnostics d(path);
  const Document doc = parse(read_all(path), d);
  // MESH_NUMFACES 7 but 6 faces: reported at the FACE_LIST's closing brace (line 21, col 5).
  expect_at(d, "ase.count-mismatch", 21, 5);
  EXPECT_EQ(d.error_count(), 1u) << dump(d);
  const Mesh& m = *doc.objects.at(0).mesh;
  EXPECT_EQ(m.vertices.size(), 5u);
  ASSERT_EQ(m.faces.size(), 6u);
  // The out-of-range vertex 5 is import's to report; the parser keeps the face and its position.
  EXPECT_EQ(m.faces[4].v[1], 5u);
  EXPECT_EQ(m.faces[4].loc.line, 19u);
  EXPECT_EQ(m.faces[4].loc.column, 7u);
  EXPECT_EQ(m.faces[5].loc.line, 20u);
  EXPECT_NE(format(*find_diag(d, "ase.count-mismatch")).find("lecture_pyramid.ase:21:5: error:"),
            std::string::npos);
}

TEST(AseDiagnostics, EmptyFile) {
  const std::string path = asekit::test::corpus("assimp/models/invalid/empty.ase");
  Diagnostics d(path);
  const Document doc = parse(read_all(path), d);
  expect_at(d, "ase.empty", 1, 1, Severity::kWarning);
  EXPECT_TRUE(doc.objects.empty());
  Parsed blank = parse_text(" \r\n\t\n");
  EXPECT_NE(find_diag(blank.diags, "ase.empty"), nullptr);
}

TEST(AseDiagnostics, UnknownKeywordsAndBlocks) {
  Parsed p = parse_fixture("unknown_keyword.ase");
  // *SCENE_TICKSPERF (truncated keyword, as in the corpus) on line 3, col 2.
  expect_at(p.diags, "ase.unknown-keyword", 3, 2, Severity::kWarning);
  EXPECT_EQ(count_diag(p.diags, "ase.unknown-keyword"), 3u) << dump(p.diags);
  EXPECT_FALSE(p.diags.has_errors()) << dump(p.diags);
  ASSERT_EQ(p.doc.unknown.size(), 3u);
  EXPECT_EQ(p.doc.unknown[0].keyword, "SCENE_TICKSPERF");
  EXPECT_FALSE(p.doc.unknown[0].is_block);
  EXPECT_EQ(p.doc.unknown[1].keyword, "FANCY_BLOCK");
  EXPECT_TRUE(p.doc.unknown[1].is_block);
  EXPECT_EQ(p.doc.unknown[1].loc.line, 6u);
  EXPECT_EQ(p.doc.unknown[2].keyword, "NODE_MYSTERY");
  EXPECT_EQ(p.doc.unknown[2].loc.column, 2u);
  // What follows the skipped parts is read normally.
  EXPECT_EQ(p.doc.scene.frame_speed, 30);
  ASSERT_EQ(p.doc.objects.size(), 1u);
  EXPECT_EQ(p.doc.objects[0].name, "Box");
}

TEST(AseDiagnostics, ExtraClosingBrace) {
  Parsed p = parse_fixture("extra_close.ase");
  expect_at(p.diags, "ase.unbalanced", 5, 1);
  ASSERT_EQ(p.doc.objects.size(), 2u);
  EXPECT_EQ(p.doc.objects[1].name, "B");
}

TEST(AseDiagnostics, TruncatedFileKeepsWhatWasRead) {
  Parsed p = parse_fixture("truncated.ase");
  // Reported once, at the innermost open block (MESH_VERTEX_LIST, line 6 col 5).
  expect_at(p.diags, "ase.unbalanced", 6, 5);
  EXPECT_EQ(count_diag(p.diags, "ase.unbalanced"), 1u);
  const Mesh& m = *p.doc.objects.at(0).mesh;
  EXPECT_EQ(m.vertices.size(), 1u);  // the cut line has only two coordinates
  EXPECT_NE(find_diag(p.diags, "ase.syntax"), nullptr);
}

TEST(AseDiagnostics, UnclosedGroups) {
  Parsed p = parse_fixture("unclosed_group.ase");
  expect_at(p.diags, "ase.unbalanced", 2, 1);  // Inner was closed; Outer is not
  ASSERT_EQ(p.doc.objects.size(), 1u);
  EXPECT_EQ(p.doc.objects[0].groups, (std::vector<std::string>{"Outer", "Inner"}));
}

TEST(AseDiagnostics, TopLevelKeywordInsideABlockClosesIt) {
  // Blender's exporter v2.51 leaves a MATERIAL open (corpus: mundo_tree.ase).
  Parsed p = parse_fixture("missing_brace.ase");
  expect_at(p.diags, "ase.missing-brace", 9, 1, Severity::kWarning);
  EXPECT_FALSE(p.diags.has_errors()) << dump(p.diags);
  ASSERT_EQ(p.doc.materials.size(), 1u);
  EXPECT_EQ(p.doc.materials[0].submaterials.size(), 1u);
  ASSERT_EQ(p.doc.objects.size(), 2u);
  EXPECT_EQ(p.doc.objects[0].name, "A");
  EXPECT_EQ(p.doc.objects[1].groups, (std::vector<std::string>{"G"}));
}

TEST(AseDiagnostics, NonFiniteNumbersAreKept) {
  Parsed p = parse_fixture("non_finite.ase");
  expect_at(p.diags, "ase.non-finite", 7, 22, Severity::kWarning);
  EXPECT_EQ(count_diag(p.diags, "ase.non-finite"), 3u) << dump(p.diags);
  EXPECT_FALSE(p.diags.has_errors()) << dump(p.diags);
  const auto& v = p.doc.objects.at(0).mesh->vertices;
  ASSERT_EQ(v.size(), 3u);
  EXPECT_TRUE(std::isnan(v[0].x));
  EXPECT_TRUE(std::isinf(v[1].y) && v[1].y < 0);
  EXPECT_TRUE(std::isnan(v[2].x));
  EXPECT_FLOAT_EQ(v[2].y, 1e-08f);
  EXPECT_FLOAT_EQ(v[2].z, 150.f);
}

TEST(AseDiagnostics, HugeDeclaredCountsReserveNothingBig) {
  Parsed p = parse_fixture("huge_count.ase");
  const Mesh& m = *p.doc.objects.at(0).mesh;
  EXPECT_EQ(m.declared_vertices, 2000000000);
  EXPECT_EQ(m.vertices.size(), 1u);
  EXPECT_LE(m.vertices.capacity(), 64u);
  EXPECT_LE(m.faces.capacity(), 64u);
  EXPECT_LE(p.doc.materials.capacity(), 64u);
  // MESH_VERTEX_LIST closes on line 9, col 5.
  expect_at(p.diags, "ase.count-mismatch", 9, 5);
  EXPECT_EQ(count_diag(p.diags, "ase.count-mismatch"), 3u) << dump(p.diags);
}

TEST(AseDiagnostics, HugeCountFromMemoryToo) {
  Parsed p = parse_text("*GEOMOBJECT { *MESH { *MESH_NUMFACES 2000000000 *MESH_FACE_LIST {\n}\n}\n}");
  EXPECT_LE(p.doc.objects.at(0).mesh->faces.capacity(), 8u);
  expect_at(p.diags, "ase.count-mismatch", 2, 1);
}

TEST(AseDiagnostics, DeepNestingDoesNotRecurse) {
  std::string s = "*3DSMAX_ASCIIEXPORT 200\n*GEOMOBJECT {\n*FOO ";
  s += std::string(10000, '{');
  s += std::string(10000, '}');
  s += "\n*NODE_NAME \"after\"\n}\n";
  s += std::string(10000, '{') + std::string(10000, '}') + "\n";
  Parsed p = parse_text(s);
  ASSERT_EQ(p.doc.objects.size(), 1u);
  EXPECT_EQ(p.doc.objects[0].name, "after");
  expect_at(p.diags, "ase.syntax", 6, 1);  // the anonymous top-level block

  // Deep groups (explicit stack) and deep sub-materials (bounded recursion).
  std::string g;
  for (int i = 0; i < 10000; ++i) g += "*GROUP \"g\" {\n";
  g += "*HELPEROBJECT { *NODE_NAME \"h\" }\n";
  for (int i = 0; i < 10000; ++i) g += "}\n";
  Parsed pg = parse_text(g);
  EXPECT_FALSE(pg.diags.has_errors()) << dump(pg.diags);
  EXPECT_EQ(pg.doc.objects.at(0).groups.size(), 10000u);

  std::string m = "*MATERIAL_LIST {\n*MATERIAL 0 {\n";
  for (int i = 0; i < 10000; ++i) m += "*SUBMATERIAL 0 {\n";
  for (int i = 0; i < 10000; ++i) m += "}\n";
  for (int i = 0; i < 10000; ++i) m += "*MAP_DIFFUSE {\n";
  for (int i = 0; i < 10000; ++i) m += "}\n";
  m += "}\n}\n";
  Parsed pm = parse_text(m);
  EXPECT_NE(find_diag(pm.diags, "ase.too-deep"), nullptr) << dump(pm.diags);
  EXPECT_EQ(find_diag(pm.diags, "ase.unbalanced"), nullptr) << dump(pm.diags);
  EXPECT_EQ(pm.doc.materials.size(), 1u);
}

TEST(AseDiagnostics, NonAsciiBytesKeptRaw) {
  Parsed p = parse_fixture("non_ascii.ase");
  EXPECT_FALSE(p.diags.has_errors()) << dump(p.diags);
  EXPECT_EQ(p.doc.materials.at(0).name, "\xc7\xd1\xb1\xdb mat");
  EXPECT_EQ(p.doc.materials.at(0).maps.at(0).bitmap, "d:\\\\\xc5\xd8\xbd\xba\xc3\xc4\\\\caf\xe9.jpg");
  EXPECT_EQ(p.doc.objects.at(0).name, "\xb9\xda\xbd\xba ?01");
}

TEST(AseDiagnostics, MissingClosingQuote) {
  Parsed p = parse_fixture("missing_quote.ase");
  expect_at(p.diags, "ase.unterminated-string", 3, 14);
  const Object& o = p.doc.objects.at(0);
  EXPECT_EQ(o.name, "Broken name");
  EXPECT_EQ(o.parent, "Root");  // the next line is read normally
}

TEST(AseDiagnostics, NumberThatDoesNotParse) {
  Parsed p = parse_fixture("bad_number.ase");
  expect_at(p.diags, "ase.syntax", 8, 26);
  const Mesh& m = *p.doc.objects.at(0).mesh;
  EXPECT_EQ(m.vertices.size(), 1u);  // that entry is dropped
  EXPECT_EQ(find_diag(p.diags, "ase.count-mismatch"), nullptr) << dump(p.diags);
}

TEST(AseDiagnostics, KeyLineWithTooFewNumbers) {
  Parsed p = parse_fixture("short_key.ase");
  expect_at(p.diags, "ase.syntax", 8, 7);
  const Track& t = p.doc.objects.at(0).tm_animations.at(0).tracks.at(0);
  ASSERT_EQ(t.key_count(), 2u);
  EXPECT_EQ(t.ticks[1], 320);
  EXPECT_FLOAT_EQ(t.key(1)[2], 4.f);
}

TEST(AseDiagnostics, SmoothingGroupOutOfRange) {
  Parsed p = parse_fixture("smoothing_range.ase");
  expect_at(p.diags, "ase.smoothing-group", 7, 70, Severity::kWarning);
  EXPECT_FALSE(p.diags.has_errors()) << dump(p.diags);
  const auto& f = p.doc.objects.at(0).mesh->faces;
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].smoothing, 1u | (1u << 31));
  EXPECT_EQ(f[0].mtlid, 3);
  EXPECT_EQ(f[1].smoothing, 0u);
}

TEST(AseDiagnostics, StrayTextInABlock) {
  Parsed p = parse_fixture("stray_text.ase");
  expect_at(p.diags, "ase.syntax", 4, 3);
  EXPECT_EQ(count_diag(p.diags, "ase.syntax"), 1u) << dump(p.diags);
  EXPECT_EQ(p.doc.objects.at(0).material_ref, 2);
}

TEST(AseDiagnostics, MissingBraceAndMissingArguments) {
  Parsed p = parse_text("*GEOMOBJECT {\n  *MESH\n  *NODE_NAME\n  *WIREFRAME_COLOR 1 2\n}\n");
  expect_at(p.diags, "ase.syntax", 2, 3);  // *MESH without '{'
  EXPECT_EQ(count_diag(p.diags, "ase.syntax"), 3u) << dump(p.diags);
  EXPECT_FALSE(p.doc.objects.at(0).mesh.has_value());
}

TEST(AseDiagnostics, FaceWithoutCorner) {
  Parsed p = parse_text("*GEOMOBJECT {\n*MESH {\n*MESH_NUMFACES 1\n*MESH_FACE_LIST {\n *MESH_FACE 0: A: 1 B: 2\n}\n}\n}\n");
  expect_at(p.diags, "ase.syntax", 5, 2);
  EXPECT_TRUE(p.doc.objects.at(0).mesh->faces.empty());
}

TEST(AseDiagnostics, MessagesCarryTheFilePath) {
  Diagnostics d("some/dir/model.ase");
  parse("*GEOMOBJECT {\n  *WHAT 1\n}\n", d);
  ASSERT_EQ(d.entries().size(), 1u);
  EXPECT_EQ(d.entries()[0].file, "some/dir/model.ase");
  EXPECT_NE(format(d.entries()[0]).find("some/dir/model.ase:2:3: warning:"), std::string::npos)
      << format(d.entries()[0]);
}

}  // namespace
