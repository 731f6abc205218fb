// Names in legacy code pages through glTF (docs/encodings.md): ASE (CP949,
// Shift-JIS) → Scene → .gltf → Scene keeps every name, the JSON holds them as
// UTF-8, and the URIs of side files are percent-encoded (RFC 3986).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "asekit/core/file.h"
#include "asekit/gltf/export.h"
#include "asekit/import/load.h"
#include "models.h"

namespace {

namespace fs = std::filesystem;

TEST(GltfEncoding, NamesSurviveAseToGltfAndBack) {
  const fs::path src_dir = fs::path(ASEKIT_FIXTURES_DIR) / "encoding";
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("asekit_gltf_enc_" + std::to_string(rd()));
  fs::create_directories(dir);
  for (const char* model : {"hangul_cp949.ase", "japanese_sjis.ase", "western_cp1252.ase"}) {
    asekit::ImportOptions opt;
    opt.search_paths = {(src_dir / "textures").string()};
    opt.axes = asekit::Axes::kGL;
    asekit::Scene src;
    asekit::Diagnostics diags;
    ASSERT_TRUE(asekit::load_model_file((src_dir / model).string(), opt, src, diags));
    asekit::gltf::ExportOptions eo;
    eo.binary = false;
    eo.stem = "받침대";  // a UTF-8 stem: its URIs must be percent-encoded
    eo.read_file = [](const std::string& p, std::string& bytes) { return asekit::read_file(p, bytes); };
    const asekit::gltf::ExportResult r = asekit::gltf::export_gltf(src, eo);
    ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
    for (const asekit::Diagnostic& d : r.diagnostics.entries()) EXPECT_NE(d.code, "gltf.utf8") << d.message;
    const fs::path sub = dir / fs::path(model).stem();
    fs::create_directories(sub);
    for (const auto& f : r.files) {
      std::string err;
      ASSERT_TRUE(asekit::write_file_atomic((sub / f.name).string(), f.bytes, &err)) << err;
    }
    const nlohmann::json j = nlohmann::json::parse(r.files[0].bytes);
    // urllib.parse.quote('받침대.bin') and quote('받침대_0.png').
    EXPECT_EQ(j["buffers"][0]["uri"], "%EB%B0%9B%EC%B9%A8%EB%8C%80.bin");
    ASSERT_TRUE(j.contains("images"));
    EXPECT_EQ(j["images"][0]["uri"], "%EB%B0%9B%EC%B9%A8%EB%8C%80_0.png");
    // The JSON text holds the names as UTF-8 bytes, not \u escapes or U+FFFD.
    EXPECT_NE(r.files[0].bytes.find("\"" + src.nodes[0].name + "\""), std::string::npos);
    EXPECT_EQ(r.files[0].bytes.find("\xEF\xBF\xBD"), std::string::npos);

    asekit::Scene back;
    asekit::Diagnostics d2;
    ASSERT_TRUE(asekit::load_model_file((sub / r.files[0].name).string(), {}, back, d2));
    std::vector<std::string> a, b;
    for (const asekit::Node& n : src.nodes) a.push_back(n.name);
    for (const asekit::Node& n : back.nodes) {
      if (std::find(a.begin(), a.end(), n.name) != a.end()) b.push_back(n.name);
    }
    EXPECT_EQ(a, b) << model;
    ASSERT_FALSE(back.materials.empty());
    EXPECT_EQ(back.materials[0].name, src.materials[0].name);
    ASSERT_FALSE(back.materials[0].maps.empty());
    EXPECT_FALSE(back.materials[0].maps[0].resolved.empty()) << "the percent-encoded image URI was found";
  }
  fs::remove_all(dir);
}

}  // namespace
