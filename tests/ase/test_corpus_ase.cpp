// Corpus tests: every real ASE file parses without errors and the counts read equal
// the entries in the file (counted independently with a trivial line scan);
// UTF-16 files give the same document as their ASCII twin; truncated files never crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "ase_test_util.h"
#include "asekit/core/text.h"
#include "test_paths.h"

namespace {

namespace fs = std::filesystem;
using namespace asekit;
using namespace asekit::ase;
using asekit::test::dump;
using asekit::test::find_diag;
using asekit::test::read_all;

std::vector<std::string> corpus_ase_files() {
  std::vector<std::string> out;
  const fs::path root = asekit::test::corpus("");
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    // assimp's ASE/TestFormatDetection is ASE without an extension (X/ has an .X one).
    if (ext == ".ase" ||
        (e.path().filename() == "TestFormatDetection" && e.path().parent_path().filename() == "ASE")) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct LineCounts {
  std::size_t vertices = 0, faces = 0, tverts = 0, tfaces = 0;
};

// Per GEOMOBJECT, in file order: the number of lines starting with each entry keyword.
std::vector<LineCounts> scan_counts(std::string_view text) {
  std::vector<LineCounts> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos) continue;
    line.remove_prefix(first);
    auto starts = [&](std::string_view kw) {
      return line.starts_with(kw) && line.size() > kw.size() && (line[kw.size()] == ' ' || line[kw.size()] == '\t');
    };
    if (starts("*GEOMOBJECT")) out.emplace_back();
    if (out.empty()) continue;
    if (starts("*MESH_VERTEX")) ++out.back().vertices;
    if (starts("*MESH_FACE")) ++out.back().faces;
    if (starts("*MESH_TVERT")) ++out.back().tverts;
    if (starts("*MESH_TFACE")) ++out.back().tfaces;
  }
  return out;
}

TEST(AseCorpus, EveryFileParsesAndCountsMatch) {
  const auto files = corpus_ase_files();
  ASSERT_GE(files.size(), 20u) << "no corpus at " << asekit::test::corpus("");
  std::size_t objects = 0, vertices = 0, faces = 0;
  for (const auto& path : files) {
    SCOPED_TRACE(path);
    const std::string bytes = read_all(path);
    Diagnostics d(path);
    const Document doc = parse(bytes, d);
    EXPECT_FALSE(d.has_errors()) << dump(d);
    if (bytes.empty()) {
      EXPECT_NE(find_diag(d, "ase.empty"), nullptr);
      continue;
    }
    EXPECT_TRUE(looks_like_ase(bytes));
    const DecodedText text = decode_text(bytes);
    const auto want = scan_counts(text.text);
    std::vector<const Object*> geoms;
    for (const auto& o : doc.objects) {
      if (o.kind == ObjectKind::kGeom) geoms.push_back(&o);
    }
    ASSERT_EQ(geoms.size(), want.size());
    for (std::size_t i = 0; i < geoms.size(); ++i) {
      SCOPED_TRACE(geoms[i]->name);
      LineCounts got;
      if (geoms[i]->mesh) {
        const Mesh& m = *geoms[i]->mesh;
        got.vertices = m.vertices.size();
        got.faces = m.faces.size();
        for (const auto& c : m.channels) {
          got.tverts += c.tverts.size();
          got.tfaces += c.tfaces.size();
        }
        EXPECT_EQ(static_cast<std::size_t>(m.declared_vertices), got.vertices);
        EXPECT_EQ(static_cast<std::size_t>(m.declared_faces), got.faces);
      }
      EXPECT_EQ(got.vertices, want[i].vertices);
      EXPECT_EQ(got.faces, want[i].faces);
      EXPECT_EQ(got.tverts, want[i].tverts);
      EXPECT_EQ(got.tfaces, want[i].tfaces);
      vertices += got.vertices;
      faces += got.faces;
    }
    objects += doc.objects.size();
  }
  std::printf("[ase corpus] %zu files, %zu objects, %zu vertices, %zu faces parsed\n", files.size(), objects,
              vertices, faces);
}

TEST(AseCorpus, KeyedAnimationFile) {
  const std::string path = asekit::test::corpus("tremulous/models/mapobjects/transit/janctf1support1.ase");
  Diagnostics d(path);
  const Document doc = parse(read_all(path), d);
  EXPECT_FALSE(d.has_errors()) << dump(d);
  std::size_t bezier_pos = 0, tcb_rot = 0, bezier_scale = 0;
  for (const auto& o : doc.objects) {
    for (const auto& a : o.tm_animations) {
      for (const auto& t : a.tracks) {
        if (t.block == "CONTROL_POS_BEZIER") {
          ++bezier_pos;
          EXPECT_EQ(t.stride, 10);
          ASSERT_EQ(t.key_count(), 1u);
          EXPECT_EQ(t.ticks[0], 3200);
          EXPECT_FLOAT_EQ(t.key(0)[9], 15.f);
        } else if (t.block == "CONTROL_ROT_TCB") {
          ++tcb_rot;
          EXPECT_EQ(t.stride, 9);
          EXPECT_EQ(t.key_count(), 2u);
        } else if (t.block == "CONTROL_SCALE_BEZIER") {
          ++bezier_scale;
          EXPECT_EQ(t.stride, 14);
          ASSERT_EQ(t.key_count(), 1u);
          EXPECT_FLOAT_EQ(std::abs(t.key(0)[0]), 0.3362f);
        }
      }
    }
  }
  EXPECT_EQ(bezier_pos, 2u);
  EXPECT_EQ(tcb_rot, 2u);
  EXPECT_EQ(bezier_scale, 2u);
}

TEST(AseCorpus, InvalidUVIndexParsesFine) {
  const std::string path = asekit::test::corpus("assimp/models/ASE/invalid/InvalidUVIndex.ase");
  Diagnostics d(path);
  const Document doc = parse(read_all(path), d);
  EXPECT_FALSE(d.has_errors()) << dump(d);
  EXPECT_FALSE(doc.objects.empty());
}

void expect_same(const Document& a, const Document& b, bool same_names) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  ASSERT_EQ(a.materials.size(), b.materials.size());
  EXPECT_EQ(a.version, b.version);
  // The BE twin renames some nodes and materials in Japanese on purpose; all else is equal.
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    if (same_names) {
      EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    }
    EXPECT_EQ(a.materials[i].diffuse, b.materials[i].diffuse);
  }
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const Object& x = a.objects[i];
    const Object& y = b.objects[i];
    if (same_names) {
      EXPECT_EQ(x.name, y.name);
    }
    EXPECT_EQ(x.loc.line, y.loc.line);
    EXPECT_EQ(x.loc.column, y.loc.column);
    ASSERT_EQ(x.tms.size(), y.tms.size());
    for (std::size_t t = 0; t < x.tms.size(); ++t) {
      for (int r = 0; r < 4; ++r) EXPECT_EQ(x.tms[t].row[r], y.tms[t].row[r]);
    }
    ASSERT_EQ(x.mesh.has_value(), y.mesh.has_value());
    if (!x.mesh) continue;
    ASSERT_EQ(x.mesh->vertices.size(), y.mesh->vertices.size());
    for (std::size_t v = 0; v < x.mesh->vertices.size(); ++v) EXPECT_EQ(x.mesh->vertices[v], y.mesh->vertices[v]);
    ASSERT_EQ(x.mesh->faces.size(), y.mesh->faces.size());
    for (std::size_t f = 0; f < x.mesh->faces.size(); ++f) {
      const Face& p = x.mesh->faces[f];
      const Face& q = y.mesh->faces[f];
      EXPECT_TRUE(std::equal(p.v, p.v + 3, q.v));
      EXPECT_EQ(p.smoothing, q.smoothing);
      EXPECT_EQ(p.edge_visible, q.edge_visible);
      EXPECT_EQ(p.mtlid, q.mtlid);
      EXPECT_EQ(p.loc.line, q.loc.line);
      EXPECT_EQ(p.loc.column, q.loc.column);
    }
    ASSERT_EQ(x.mesh->channels.size(), y.mesh->channels.size());
    for (std::size_t c = 0; c < x.mesh->channels.size(); ++c) {
      EXPECT_EQ(x.mesh->channels[c].tverts, y.mesh->channels[c].tverts);
    }
    ASSERT_EQ(x.mesh->normals.size(), y.mesh->normals.size());
  }
}

TEST(AseCorpus, Utf16GivesTheSameDocument) {
  Diagnostics d0("ascii"), d1("le"), d2("be");
  const Document ascii = parse(read_all(asekit::test::corpus("assimp/models/ASE/ThreeCubesGreen.ASE")), d0);
  const Document le = parse(read_all(asekit::test::corpus("assimp/models/ASE/ThreeCubesGreen_UTF16LE.ASE")), d1);
  const Document be = parse(read_all(asekit::test::corpus("assimp/models/ASE/ThreeCubesGreen_UTF16BE.ASE")), d2);
  EXPECT_FALSE(d0.has_errors() || d1.has_errors() || d2.has_errors()) << dump(d1) << dump(d2);
  EXPECT_EQ(ascii.objects.size(), 3u);
  expect_same(ascii, le, true);
  expect_same(ascii, be, false);
  EXPECT_EQ(be.objects.at(1).name, "\xE6\x97\xA5\xE6\x9C\xAC\xE8\xAA\x9E");  // 日本語, as UTF-8
}

void truncate_many(const std::string& rel, int cuts) {
  const std::string bytes = read_all(asekit::test::corpus(rel));
  ASSERT_FALSE(bytes.empty());
  int unbalanced = 0;
  for (int i = 1; i <= cuts; ++i) {
    const std::size_t at = bytes.size() * static_cast<std::size_t>(i) / static_cast<std::size_t>(cuts + 1);
    Diagnostics d("cut");
    const Document doc = parse(std::string_view(bytes).substr(0, at), d);
    if (find_diag(d, "ase.unbalanced") != nullptr) ++unbalanced;
    (void)doc;
  }
  EXPECT_GE(unbalanced, cuts * 9 / 10) << rel;
}

TEST(AseCorpus, TruncatedFilesNeverCrash) {
  truncate_many("assimp/models/ASE/RotatingCube.ASE", 50);
  truncate_many("assimp/models/ASE/MotionCaptureROM.ase", 50);
  truncate_many("assimp/models/ASE/ThreeCubesGreen_UTF16LE.ASE", 20);
  // Every prefix of a small file.
  const std::string small = read_all(asekit::test::shared_fixture("lecture_pyramid.ase"));
  for (std::size_t n = 0; n <= small.size(); ++n) {
    Diagnostics d;
    parse(std::string_view(small).substr(0, n), d);
  }
}

}  // namespace
