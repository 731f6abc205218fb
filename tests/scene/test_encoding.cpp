// Legacy encodings end to end through load_model_file (docs/encodings.md):
// fixtures from tests/fixtures/encoding/make_fixtures.py, whose expected names
// are Python's codecs' text; texture files are found under their UTF-8 names
// (or raw CP949 bytes) and compared as paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cstdlib>
#include <random>

#include "asekit/core/text.h"
#include "asekit/import/load.h"
#include "test_paths.h"

namespace {

namespace fs = std::filesystem;
const fs::path kDir = fs::path(ASEKIT_FIXTURES_DIR) / "encoding";

struct Loaded {
  asekit::Scene scene;
  asekit::Diagnostics diags;
};

Loaded load(const fs::path& path, const std::string& encoding = "", bool texture_dir = true) {
  Loaded l;
  asekit::ImportOptions opt;
  opt.encoding = encoding;
  if (texture_dir) opt.search_paths = {(kDir / "textures").string()};
  EXPECT_TRUE(asekit::load_model_file(path.string(), opt, l.scene, l.diags)) << path;
  return l;
}

std::vector<std::string> node_names(const asekit::Scene& s) {
  std::vector<std::string> out;
  for (const asekit::Node& n : s.nodes) out.push_back(n.name);
  return out;
}

bool same_file(const std::string& a, const fs::path& b) {
  std::error_code ec;
  return !a.empty() && fs::equivalent(a, b, ec);
}

int count_code(const asekit::Diagnostics& d, const std::string& code) {
  int n = 0;
  for (const asekit::Diagnostic& e : d.entries()) n += e.code == code;
  return n;
}

TEST(Encoding, HangulCp949NamesAndTexture) {
  const Loaded l = load(kDir / "hangul_cp949.ase");
  const asekit::Scene& s = l.scene;
  EXPECT_EQ(s.text.encoding, "CP949");
  EXPECT_TRUE(s.text.guessed);
  EXPECT_EQ(s.text.decided_by, "detected");
  ASSERT_EQ(node_names(s), (std::vector<std::string>{"받침대", "전등갓"}));
  EXPECT_EQ(s.nodes[1].parent, 0);  // NODE_PARENT matched before decoding
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "램프재질");
  ASSERT_EQ(s.materials[0].maps.size(), 1u);
  const asekit::TextureMap& t = s.materials[0].maps[0];
  EXPECT_EQ(t.path, "C:\\프로젝트\\텍스처\\램프.png");
  EXPECT_TRUE(same_file(t.resolved, kDir / "textures" / "램프.png")) << t.resolved;
  EXPECT_EQ(t.matched, asekit::TextureMatch::kDecodedName);
  EXPECT_EQ(count_code(l.diags, "scene.encoding"), 0);
  EXPECT_EQ(count_code(l.diags, "scene.texture-not-found"), 0);
}

TEST(Encoding, Utf16CopiesGiveTheSameScene) {
  const Loaded ref = load(kDir / "hangul_cp949.ase");
  for (const char* f : {"hangul_utf16le.ase", "hangul_utf16be.ase"}) {
    const Loaded l = load(kDir / f);
    EXPECT_EQ(l.scene.text.encoding, std::string(f).find("le") != std::string::npos ? "UTF-16LE" : "UTF-16BE");
    EXPECT_FALSE(l.scene.text.guessed);
    EXPECT_EQ(node_names(l.scene), node_names(ref.scene)) << f;
    ASSERT_EQ(l.scene.materials.size(), 1u);
    EXPECT_EQ(l.scene.materials[0].name, ref.scene.materials[0].name);
    EXPECT_EQ(l.scene.materials[0].maps[0].path, ref.scene.materials[0].maps[0].path);
    EXPECT_TRUE(same_file(l.scene.materials[0].maps[0].resolved, kDir / "textures" / "램프.png"));
  }
}

TEST(Encoding, JapaneseShiftJis) {
  const Loaded l = load(kDir / "japanese_sjis.ase");
  EXPECT_EQ(l.scene.text.encoding, "CP932");
  EXPECT_EQ(node_names(l.scene), (std::vector<std::string>{"カタカナ2", "日本語"}));
  EXPECT_EQ(l.scene.materials[0].name, "木目");
  EXPECT_TRUE(same_file(l.scene.materials[0].maps[0].resolved, kDir / "textures" / "木目.png"));
}

TEST(Encoding, WesternCp1252AndUnicodeCaseFolding) {
  const Loaded l = load(kDir / "western_cp1252.ase");
  EXPECT_EQ(l.scene.text.encoding, "CP1252");
  EXPECT_EQ(node_names(l.scene), (std::vector<std::string>{"Café"}));
  EXPECT_EQ(l.scene.materials[0].name, "Matériau");
  // The file says "Été.png", the folder holds "été.png".
  EXPECT_TRUE(same_file(l.scene.materials[0].maps[0].resolved, kDir / "textures" / "été.png"));
}

TEST(Encoding, UndecodableBytesWarnOnceWithPositionAndKeepTheName) {
  const Loaded l = load(kDir / "undecodable_cp949.ase");
  EXPECT_EQ(l.scene.text.encoding, "CP949");
  EXPECT_EQ(l.scene.text.undecodable, 1u);
  ASSERT_EQ(l.scene.nodes.size(), 3u);
  EXPECT_EQ(l.scene.nodes[0].name, "받침대");
  EXPECT_EQ(l.scene.nodes[2].name, "bad\xEF\xBF\xBD\x0Fname\xEF\xBF\xBD");
  ASSERT_EQ(count_code(l.diags, "scene.encoding"), 1);
  for (const asekit::Diagnostic& d : l.diags.entries()) {
    if (d.code != "scene.encoding") continue;
    EXPECT_EQ(d.severity, asekit::Severity::kWarning);
    // The third *GEOMOBJECT: find its line in the file independently.
    std::ifstream in(kDir / "undecodable_cp949.ase", std::ios::binary);
    std::string line;
    std::uint32_t no = 0, third = 0, seen = 0;
    while (std::getline(in, line)) {
      ++no;
      if (line.rfind("*GEOMOBJECT", 0) == 0 && ++seen == 3) third = no;
    }
    EXPECT_EQ(d.line, third);
    EXPECT_EQ(d.column, 1u);
    EXPECT_NE(d.message.find("bad\\xC7\\x0Fname\\xFF"), std::string::npos) << d.message;
  }
}

TEST(Encoding, ImportMessagesNameTheDecodedNames) {
  std::random_device rd;
  const fs::path f = fs::temp_directory_path() / ("asekit_enc_msg_" + std::to_string(rd()) + ".ase");
  // NODE_NAME "받침대 재질", NODE_PARENT "한글 없음" (no such node), in CP949.
  {
    std::ofstream(f, std::ios::binary) << "*3DSMAX_ASCIIEXPORT 200\n*GEOMOBJECT {\n\t*NODE_NAME \""
                                       << "\xB9\xDE\xC4\xA7\xB4\xEB \xC0\xE7\xC1\xFA\"\n\t*NODE_PARENT \""
                                       << "\xC7\xD1\xB1\xDB \xBE\xF8\xC0\xBD\"\n}\n";
  }
  const Loaded l = load(f, "", false);
  fs::remove(f);
  bool found = false;
  for (const asekit::Diagnostic& d : l.diags.entries()) {
    if (d.code == "scene.unknown-parent") found = d.message.find("'받침대 재질'") != std::string::npos &&
                                                  d.message.find("'한글 없음'") != std::string::npos;
  }
  EXPECT_TRUE(found);
}

TEST(Encoding, OverrideWins) {
  const Loaded l = load(kDir / "hangul_cp949.ase", "CP1252");
  EXPECT_EQ(l.scene.text.encoding, "CP1252");
  EXPECT_EQ(l.scene.text.decided_by, "option");
  EXPECT_FALSE(l.scene.text.guessed);
  // B9 DE C4 A7 B4 EB in the CP1252 table: ¹ Þ Ä § ´ ë.
  EXPECT_EQ(l.scene.nodes[0].name, "¹ÞÄ§´ë");
}

TEST(Encoding, RawBytesFileNameIsTheSecondCandidate) {
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("asekit_enc_" + std::to_string(rd()));
  fs::create_directories(dir);
  fs::copy_file(kDir / "hangul_cp949.ase", dir / "model.ase");
  // "램프.png" as CP949 bytes, as an archive unpacked on Linux leaves it.
  const std::string raw_name = "\xB7\xA5\xC7\xC1.png";
  { std::ofstream(dir / raw_name, std::ios::binary) << "not read"; }
  const Loaded l = load(dir / "model.ase", "", false);
  const asekit::TextureMap& t = l.scene.materials[0].maps[0];
  EXPECT_TRUE(same_file(t.resolved, dir / raw_name)) << t.resolved;
  EXPECT_EQ(t.matched, asekit::TextureMatch::kRawBytes);
  // With the UTF-8 name present too, the decoded name wins.
  { std::ofstream(dir / "램프.png", std::ios::binary) << "not read"; }
  const Loaded both = load(dir / "model.ase", "", false);
  EXPECT_TRUE(same_file(both.scene.materials[0].maps[0].resolved, dir / "램프.png"));
  EXPECT_EQ(both.scene.materials[0].maps[0].matched, asekit::TextureMatch::kDecodedName);
  fs::remove_all(dir);
}

TEST(Encoding, XFileFramesMaterialsTexturesAndAnimationSets) {
  const Loaded l = load(kDir / "hangul_cp949.x");
  const asekit::Scene& s = l.scene;
  EXPECT_EQ(s.text.encoding, "CP949");
  ASSERT_FALSE(s.nodes.empty());
  EXPECT_EQ(s.nodes[0].name, "받침대");
  ASSERT_FALSE(s.materials.empty());
  EXPECT_EQ(s.materials[0].name, "램프재질");
  ASSERT_EQ(s.materials[0].maps.size(), 1u);
  EXPECT_EQ(s.materials[0].maps[0].path, "텍스처\\램프.png");
  EXPECT_TRUE(same_file(s.materials[0].maps[0].resolved, kDir / "textures" / "램프.png"));
  ASSERT_EQ(s.animation.clips.size(), 1u);
  EXPECT_EQ(s.animation.clips[0].name, "걷기");
  EXPECT_FALSE(s.animation.clips[0].tracks.empty());  // the animation found its frame by its raw name
}

TEST(Encoding, ThreeCubesGreenUtf16BeNames) {
  const fs::path f = fs::path(ASEKIT_CORPUS_DIR) / "assimp" / "models" / "ASE" / "ThreeCubesGreen_UTF16BE.ASE";
  if (!fs::exists(f)) ASEKIT_SKIP_UNLESS_CI(f.string() + " missing");
  const Loaded l = load(f);
  const std::vector<std::string> names = node_names(l.scene);
  EXPECT_NE(std::find(names.begin(), names.end(), "カタカナ2"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "日本語"), names.end());
  EXPECT_EQ(l.scene.text.encoding, "UTF-16BE");
}

TEST(Encoding, EveryCorpusSceneStringIsUtf8) {
  const fs::path root = fs::path(ASEKIT_CORPUS_DIR);
  if (!fs::exists(root)) ASEKIT_SKIP_UNLESS_CI("corpus missing");
  for (const char* sub : {"assimp/models/ASE", "assimp/models/X"}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(root / sub, ec)) {
      if (!e.is_regular_file() || e.file_size() > 4u << 20) continue;
      asekit::Scene s;
      asekit::Diagnostics d;
      if (!asekit::load_model_file(e.path().string(), {}, s, d)) continue;
      for (const asekit::Node& n : s.nodes) EXPECT_TRUE(asekit::is_valid_utf8(n.name)) << e.path();
      for (const asekit::Material& m : s.materials) {
        EXPECT_TRUE(asekit::is_valid_utf8(m.name)) << e.path();
        for (const asekit::TextureMap& t : m.maps) EXPECT_TRUE(asekit::is_valid_utf8(t.path)) << e.path();
      }
    }
  }
}

}  // namespace
