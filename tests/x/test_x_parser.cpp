// X parser unit tests: header, encodings, lenient syntax, templates, references,
// diagnostics positions, and the four encodings of one fixture agreeing.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>

#include "asekit/x/parser.h"
#include "mszip.h"  // src/x: the MSZIP layer alone
#include "x_test_util.h"

namespace asekit::test {
namespace {

constexpr float kExact = 0.f;
constexpr float kFloatTol = 1e-6f;

std::string txt(std::string body) { return "xof 0303txt 0032\n" + body; }

bool has_code(const Diagnostics& d, std::string_view code) {
  for (const auto& e : d.entries())
    if (e.code == code) return true;
  return false;
}

TEST(XHeader, DetectsEncodingsAndRejectsOthers) {
  EXPECT_TRUE(x::looks_like_x("xof 0303txt 0032"));
  EXPECT_TRUE(x::looks_like_x("xof 0302bin 0064"));
  EXPECT_TRUE(x::looks_like_x("xof 0303tzip0032"));
  EXPECT_TRUE(x::looks_like_x("xof 0303bzip0032"));
  EXPECT_FALSE(x::looks_like_x("xof 0303zip 0032"));
  EXPECT_FALSE(x::looks_like_x("*3DSMAX_ASCIIEXPORT 200"));
  EXPECT_FALSE(x::looks_like_x(""));
  auto p = parse_x("xof 0303abcd0032");
  EXPECT_TRUE(has_code(p.diags, "x.header"));
  auto e = parse_x("");
  EXPECT_TRUE(e.diags.has_errors());
  auto t = parse_x("xof 0302txt 0064\n");
  EXPECT_FALSE(t.diags.has_errors()) << diag_text(t.diags);
  EXPECT_EQ(t.doc.header.minor, 2);
  EXPECT_EQ(t.doc.header.float_bits, 64);
}

TEST(XParser, ReadsTheFixtureFaithfully) {
  const std::string bytes = read_all(fixture("x/skinned_quad.x"));
  ASSERT_FALSE(bytes.empty());
  auto p = parse_x(bytes);
  EXPECT_EQ(p.diags.error_count(), 0u) << diag_text(p.diags);
  const x::Document& d = p.doc;
  EXPECT_TRUE(d.has_header_object);
  ASSERT_EQ(d.templates.size(), 1u);
  EXPECT_EQ(d.templates[0].name, "XSkinMeshHeader");
  EXPECT_EQ(d.templates[0].guid, "3cf169ce-ff7c-44ab-93c0-f78f62d172e2");
  EXPECT_EQ(d.templates[0].members, 3u);
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_EQ(d.frames[0].name, "Root");
  EXPECT_EQ(d.frames[1].name, "Bone1");
  EXPECT_EQ(d.frames[1].parent, 0);
  EXPECT_EQ(d.frames[2].parent, 1);
  // The lower-case "frametransformmatrix" is read: names compare case-insensitively.
  EXPECT_TRUE(d.frames[2].has_transform);
  EXPECT_FLOAT_EQ(d.frames[2].transform[3].y, 1.f);
  // The undeclared template between Frame Bone1's siblings was skipped, and
  // Bone1 after it was still read.
  ASSERT_EQ(d.unknown.size(), 1u);
  EXPECT_EQ(d.unknown[0].template_name, "UndeclaredThing");
  EXPECT_EQ(d.unknown[0].loc.loc.line, 25u);
  EXPECT_TRUE(has_code(p.diags, "x.unknown-template"));
  ASSERT_EQ(d.meshes.size(), 1u);
  const x::Mesh& m = d.meshes[0];
  EXPECT_EQ(m.name, "QuadMesh");
  EXPECT_EQ(m.frame, 0);
  ASSERT_EQ(m.vertices.size(), 6u);
  EXPECT_FLOAT_EQ(m.vertices[5].y, 1.f);  // "1.0E+00"
  ASSERT_EQ(m.faces.face_count(), 2u);
  EXPECT_EQ(m.faces.face_sizes[0], 4u);
  EXPECT_EQ(m.faces.face_indices.size(), 7u);
  EXPECT_TRUE(m.has_normals);
  EXPECT_EQ(m.normals.normals.size(), 2u);
  ASSERT_EQ(m.texcoords.size(), 1u);
  EXPECT_EQ(m.texcoords[0].size(), 6u);
  ASSERT_EQ(m.colors.size(), 2u);
  EXPECT_EQ(m.colors[1].index, 4u);
  ASSERT_TRUE(m.has_material_list);
  ASSERT_EQ(m.material_list.entries.size(), 2u);
  EXPECT_TRUE(m.material_list.entries[0].is_reference);
  EXPECT_EQ(m.material_list.entries[0].reference.name, "Shared");
  EXPECT_EQ(m.material_list.entries[1].material.name, "Inline");
  ASSERT_EQ(d.materials.size(), 1u);
  ASSERT_EQ(d.materials[0].texture_filenames.size(), 1u);
  EXPECT_EQ(d.materials[0].texture_filenames[0], "tex\\Skin.DDS");  // "\\" unescaped
  EXPECT_FLOAT_EQ(d.materials[0].face_color.a, 0.75f);
  EXPECT_FLOAT_EQ(d.materials[0].power, 20.f);
  EXPECT_TRUE(m.has_skin_header);
  EXPECT_EQ(m.skin_header.bones, 2u);
  ASSERT_EQ(m.skin_weights.size(), 2u);
  EXPECT_EQ(m.skin_weights[1].bone, "bone2");
  EXPECT_EQ(m.skin_weights[1].vertex_indices.size(), 4u);
  EXPECT_FLOAT_EQ(m.skin_weights[1].offset[3].y, -2.f);
  EXPECT_TRUE(d.has_ticks_per_second);
  EXPECT_EQ(d.ticks_per_second, 100u);
  ASSERT_EQ(d.animation_sets.size(), 2u);
  EXPECT_EQ(d.animation_sets[0].name, "Wave");
  EXPECT_TRUE(d.animation_sets[1].name.empty());
  const auto& a0 = d.animation_sets[0].animations[0];
  EXPECT_EQ(a0.frame.name, "Bone1");  // reference after the keys
  EXPECT_TRUE(a0.has_options);
  ASSERT_EQ(a0.keys.size(), 2u);
  EXPECT_EQ(a0.keys[0].type, 0u);
  EXPECT_EQ(a0.keys[0].ticks[1], 100u);
  EXPECT_NEAR(a0.keys[0].values[7], 0.70710678f, kFloatTol);
  const auto& a1 = d.animation_sets[0].animations[1];
  EXPECT_EQ(a1.frame.name, "Bone2");  // reference before the keys
  EXPECT_EQ(a1.keys[0].type, 4u);
  EXPECT_EQ(a1.keys[0].values.size(), 32u);
}

// Everything but locations must agree between encodings of the same content.
void expect_same(const x::Document& a, const x::Document& b, float tol) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].name, b.frames[i].name);
    EXPECT_EQ(a.frames[i].parent, b.frames[i].parent);
    EXPECT_EQ(a.frames[i].meshes, b.frames[i].meshes);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(a.frames[i].transform[c][r], b.frames[i].transform[c][r], tol);
  }
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t i = 0; i < a.meshes.size(); ++i) {
    const x::Mesh &ma = a.meshes[i], &mb = b.meshes[i];
    EXPECT_EQ(ma.name, mb.name);
    ASSERT_EQ(ma.vertices.size(), mb.vertices.size());
    for (std::size_t v = 0; v < ma.vertices.size(); ++v)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(ma.vertices[v][k], mb.vertices[v][k], tol);
    EXPECT_EQ(ma.faces.face_sizes, mb.faces.face_sizes);
    EXPECT_EQ(ma.faces.face_indices, mb.faces.face_indices);
    EXPECT_EQ(ma.normals.normals.size(), mb.normals.normals.size());
    EXPECT_EQ(ma.normals.faces.face_indices, mb.normals.faces.face_indices);
    ASSERT_EQ(ma.texcoords.size(), mb.texcoords.size());
    for (std::size_t t = 0; t < ma.texcoords.size(); ++t) EXPECT_EQ(ma.texcoords[t].size(), mb.texcoords[t].size());
    EXPECT_EQ(ma.colors.size(), mb.colors.size());
    EXPECT_EQ(ma.material_list.face_materials, mb.material_list.face_materials);
    ASSERT_EQ(ma.material_list.entries.size(), mb.material_list.entries.size());
    for (std::size_t e = 0; e < ma.material_list.entries.size(); ++e) {
      const auto &ea = ma.material_list.entries[e], &eb = mb.material_list.entries[e];
      EXPECT_EQ(ea.is_reference, eb.is_reference);
      EXPECT_EQ(ea.reference.name, eb.reference.name);
      EXPECT_EQ(ea.material.name, eb.material.name);
      EXPECT_EQ(ea.material.texture_filenames, eb.material.texture_filenames);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(ea.material.face_color[k], eb.material.face_color[k], tol);
    }
    ASSERT_EQ(ma.skin_weights.size(), mb.skin_weights.size());
    for (std::size_t s = 0; s < ma.skin_weights.size(); ++s) {
      EXPECT_EQ(ma.skin_weights[s].bone, mb.skin_weights[s].bone);
      EXPECT_EQ(ma.skin_weights[s].vertex_indices, mb.skin_weights[s].vertex_indices);
      ASSERT_EQ(ma.skin_weights[s].weights.size(), mb.skin_weights[s].weights.size());
      for (std::size_t w = 0; w < ma.skin_weights[s].weights.size(); ++w)
        EXPECT_NEAR(ma.skin_weights[s].weights[w], mb.skin_weights[s].weights[w], tol);
    }
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].texture_filenames, b.materials[i].texture_filenames);
  }
  EXPECT_EQ(a.ticks_per_second, b.ticks_per_second);
  ASSERT_EQ(a.animation_sets.size(), b.animation_sets.size());
  for (std::size_t s = 0; s < a.animation_sets.size(); ++s) {
    EXPECT_EQ(a.animation_sets[s].name, b.animation_sets[s].name);
    ASSERT_EQ(a.animation_sets[s].animations.size(), b.animation_sets[s].animations.size());
    for (std::size_t k = 0; k < a.animation_sets[s].animations.size(); ++k) {
      const auto &x1 = a.animation_sets[s].animations[k], &x2 = b.animation_sets[s].animations[k];
      EXPECT_EQ(x1.frame.name, x2.frame.name);
      ASSERT_EQ(x1.keys.size(), x2.keys.size());
      for (std::size_t j = 0; j < x1.keys.size(); ++j) {
        EXPECT_EQ(x1.keys[j].ticks, x2.keys[j].ticks);
        ASSERT_EQ(x1.keys[j].values.size(), x2.keys[j].values.size());
        for (std::size_t v = 0; v < x1.keys[j].values.size(); ++v)
          EXPECT_NEAR(x1.keys[j].values[v], x2.keys[j].values[v], tol);
      }
    }
  }
  EXPECT_EQ(a.unknown.size(), b.unknown.size());
}

TEST(XEncodings, FixtureTwinsDecodeToTheSameDocument) {
  const auto text = parse_x(read_all(fixture("x/skinned_quad.x")));
  for (const char* name : {"x/skinned_quad_bin.x", "x/skinned_quad_bin64.x", "x/skinned_quad_tzip.x",
                           "x/skinned_quad_bzip.x"}) {
    SCOPED_TRACE(name);
    const auto other = parse_x(read_all(fixture(name)), name);
    EXPECT_EQ(other.diags.error_count(), 0u) << diag_text(other.diags);
    expect_same(text.doc, other.doc, kFloatTol);
  }
}

TEST(XEncodings, CorpusCubeTextBinaryCompressedAgree) {
  const auto text = parse_x(read_all(corpus("assimp/models/X/test_cube_text.x")));
  const auto bin = parse_x(read_all(corpus("assimp/models/X/test_cube_binary.x")));
  const auto zip = parse_x(read_all(corpus("assimp/models/X/test_cube_compressed.x")));
  ASSERT_FALSE(text.doc.meshes.empty());
  EXPECT_EQ(zip.doc.header.encoding, x::Encoding::kBinaryZip);
  EXPECT_EQ(bin.diags.error_count() + zip.diags.error_count() + text.diags.error_count(), 0u);
  // The text file prints 6 decimals; binary holds the floats themselves.
  expect_same(text.doc, bin.doc, 1e-6f);
  expect_same(bin.doc, zip.doc, kExact);
}

TEST(XMszip, ChunksNeedThePreviousChunkAsDictionary) {
  const std::string zip = read_all(fixture("x/skinned_quad_tzip.x"));
  const std::string text = read_all(fixture("x/skinned_quad.x"));
  std::string out;
  Diagnostics d("tzip");
  ASSERT_TRUE(x::inflate_mszip(std::string_view(zip).substr(16), out, d)) << diag_text(d);
  EXPECT_EQ(out, text.substr(16));
  // Corrupting the second chunk's signature is reported, and the first chunk's
  // output is still there.
  std::string bad = zip;
  const std::size_t first = 16 + 4 + 4 + (static_cast<unsigned char>(bad[22]) | static_cast<unsigned char>(bad[23]) << 8);
  bad[first + 4] = 'X';
  Diagnostics d2("bad");
  EXPECT_FALSE(x::inflate_mszip(std::string_view(bad).substr(16), out, d2));
  EXPECT_EQ(out, text.substr(16, 256));
  EXPECT_TRUE(has_code(d2, "x.inflate"));
}

// An MSZIP body of `chunks` chunks, each `raw` zero bytes deflated on its own,
// declaring `total` bytes (header included).
std::string zero_bomb(std::uint32_t total, int chunks, std::uint16_t raw) {
  std::string body(4, '\0');
  std::memcpy(body.data(), &total, 4);
  const std::string zeros(raw, '\0');
  z_stream zs{};
  deflateInit2(&zs, 9, Z_DEFLATED, -MAX_WBITS, 9, Z_DEFAULT_STRATEGY);
  std::string packed(deflateBound(&zs, raw), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(zeros.data()));
  zs.avail_in = raw;
  zs.next_out = reinterpret_cast<Bytef*>(packed.data());
  zs.avail_out = static_cast<uInt>(packed.size());
  deflate(&zs, Z_FINISH);
  packed.resize(zs.total_out);
  deflateEnd(&zs);
  const auto size = static_cast<std::uint16_t>(packed.size() + 2);
  for (int c = 0; c < chunks; ++c) {
    body.append(reinterpret_cast<const char*>(&raw), 2).append(reinterpret_cast<const char*>(&size), 2);
    body += "CK" + packed;
  }
  return body;
}

TEST(XMszip, StopsAtTheDeclaredSize) {
  // 64 chunks of 32 KiB each declared as one chunk: the rest is a bomb.
  const std::string body = zero_bomb(16 + 32768, 64, 32768);
  std::string out;
  Diagnostics d("bomb");
  EXPECT_FALSE(x::inflate_mszip(body, out, d));
  EXPECT_EQ(out.size(), 32768u);
  EXPECT_TRUE(has_code(d, "x.inflate-size")) << diag_text(d);
  EXPECT_GT(d.error_count(), 0u);
}

TEST(XMszip, StopsAtABudgetOfTheInput) {
  // A declared size of 4 GiB does not admit more than 64 MiB + 32 x the
  // compressed bytes (parser.h); these chunks would make about 98 MB.
  const std::string body = zero_bomb(0xFFFFFFFFu, 1500, 65535);
  std::string out;
  Diagnostics d("bomb");
  EXPECT_FALSE(x::inflate_mszip(body, out, d));
  EXPECT_LE(out.size(), (64u << 20) + 32u * body.size());
  EXPECT_LT(out.size(), 1500u * 65535u);
  EXPECT_TRUE(has_code(d, "x.inflate-size")) << diag_text(d);
}

TEST(XParser, LenientSeparatorsAndReferences) {
  // Commas for semicolons, missing separators, trailing ";;;", {Name} without
  // blanks, a GUID reference, a comment with '#'.
  auto p = parse_x(txt("# comment\nMesh m { 3 0 0 0, 1 0 0; 0 1 0;;; 1; 3; 0; 1; 2;;; }\n"
                       "Frame f { {m} { <01234567-89ab-cdef-0123-456789abcdef> } }\n"));
  EXPECT_EQ(p.diags.error_count(), 0u) << diag_text(p.diags);
  ASSERT_EQ(p.doc.meshes.size(), 1u);
  EXPECT_EQ(p.doc.meshes[0].vertices.size(), 3u);
  EXPECT_EQ(p.doc.meshes[0].faces.face_indices.size(), 3u);
  ASSERT_EQ(p.doc.frames.size(), 1u);
  ASSERT_EQ(p.doc.frames[0].references.size(), 2u);
  EXPECT_EQ(p.doc.frames[0].references[0].name, "m");
  EXPECT_EQ(p.doc.frames[0].references[1].guid, "01234567-89ab-cdef-0123-456789abcdef");
}

TEST(XParser, UnknownObjectsDoNotSwallowSiblings) {
  auto p = parse_x(txt("Frame a { Foo { 1; { ref } Bar { 2; } } Frame b { } }\nFrame c { }\n"));
  EXPECT_EQ(p.diags.error_count(), 0u) << diag_text(p.diags);
  ASSERT_EQ(p.doc.frames.size(), 3u);
  EXPECT_EQ(p.doc.frames[1].name, "b");
  EXPECT_EQ(p.doc.frames[1].parent, 0);
  EXPECT_EQ(p.doc.frames[2].parent, -1);
  ASSERT_EQ(p.doc.unknown.size(), 1u);  // Bar is inside Foo: not listed separately
}

TEST(XParser, DeclaredTemplatesAreNotWarnedAbout) {
  auto p = parse_x(txt("template Foo { <11111111-2222-3333-4444-555555555555> DWORD n; [...] }\nFoo { 1; }\n"));
  ASSERT_EQ(p.doc.templates.size(), 1u);
  EXPECT_TRUE(p.doc.templates[0].open);
  ASSERT_EQ(p.doc.unknown.size(), 1u);
  EXPECT_TRUE(p.doc.unknown[0].declared);
  EXPECT_EQ(p.diags.warning_count(), 0u) << diag_text(p.diags);
}

TEST(XDiagnostics, TextLineColumnAndBinaryOffsets) {
  auto p = parse_x(txt("Mesh {\n  3;\n  0;0;0;,\n  1;0;0;;\n}\n"), "short.x");
  ASSERT_TRUE(p.diags.has_errors());
  const Diagnostic& e = p.diags.entries()[0];
  EXPECT_EQ(e.code, "x.count-mismatch");
  EXPECT_EQ(e.line, 6u);  // at the '}' where the third vertex was expected
  EXPECT_EQ(e.column, 1u);
  EXPECT_EQ(format(e).rfind("short.x:6:1: error:", 0), 0u) << format(e);
  // Binary: cut the fixture inside a float list; the offset points at the list.
  std::string bin = read_all(fixture("x/skinned_quad_bin.x"));
  bin.resize(bin.size() / 2);
  auto b = parse_x(bin, "cut.x");
  ASSERT_TRUE(b.diags.has_errors());
  bool any_offset = false;
  for (const auto& d : b.diags.entries()) {
    if (d.byte_offset >= 0) {
      any_offset = true;
      EXPECT_LE(d.byte_offset, static_cast<std::int64_t>(bin.size()));
      EXPECT_NE(format(d).find("cut.x:@"), std::string::npos);
    }
  }
  EXPECT_TRUE(any_offset);
}

TEST(XParser, HugeCountsReserveNothingBig) {
  auto p = parse_x(txt("Mesh { 2000000000; 1;2;3;, 4;5;6;; }\n"));
  EXPECT_TRUE(has_code(p.diags, "x.count-mismatch"));
  ASSERT_EQ(p.doc.meshes.size(), 1u);
  EXPECT_EQ(p.doc.meshes[0].vertices.size(), 2u);
  EXPECT_LT(p.doc.meshes[0].vertices.capacity(), 1000u);
  auto k = parse_x(txt("AnimationSet { Animation { AnimationKey { 0; 4000000000; 0; 4000000000; 1; } } }\n"));
  EXPECT_TRUE(k.diags.has_errors());
  auto s = parse_x(txt("Mesh { 1; 0;0;0;; 1; 4000000000; 0; }\n"));
  EXPECT_TRUE(s.diags.has_errors());
}

TEST(XParser, DeepNestingDoesNotRecurse) {
  std::string deep = "xof 0303txt 0032\n";
  for (int i = 0; i < 100000; ++i) deep += "Frame {\n";
  for (int i = 0; i < 100000; ++i) deep += "}\n";
  auto p = parse_x(deep);
  EXPECT_EQ(p.diags.error_count(), 0u);
  EXPECT_EQ(p.doc.frames.size(), 100000u);
  std::string unk = "xof 0303txt 0032\n";
  for (int i = 0; i < 100000; ++i) unk += "Foo {";
  auto u = parse_x(unk);  // unterminated: one error, no crash
  EXPECT_TRUE(has_code(u.diags, "x.unbalanced"));
}

TEST(XParser, BadKeysAreReported) {
  auto p = parse_x(txt("AnimationSet { Animation { {f} AnimationKey { 0; 2; 0; 3; 1,0,0;;, 10; 4; 1,0,0,0;;; }"
                       " AnimationKey { 9; 1; 0; 1; 5;;; } } }\n"));
  ASSERT_EQ(p.doc.animation_sets.size(), 1u);
  const auto& keys = p.doc.animation_sets[0].animations[0].keys;
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].ticks.size(), 1u);  // the 3-value rotation key is dropped
  EXPECT_TRUE(has_code(p.diags, "x.key-values"));
  EXPECT_TRUE(has_code(p.diags, "x.key-type"));
}

}  // namespace
}  // namespace asekit::test
