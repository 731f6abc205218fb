// The exporter's limits: one resampling budget for the whole export,
// proportional to the input (a tiny file with keys at tick 0 and 2^31 − 1 on
// 40 nodes asked main for a 1.1 GB GLB), only curved channels resampled, and
// GLB output over its 32-bit lengths refused instead of written with a
// wrapped header.
#include <gtest/gtest.h>

#include <string>

#include "asekit/ase/parser.h"
#include "asekit/gltf/export.h"
#include "asekit/import/import_ase.h"
#include "models.h"

namespace {

using namespace asekit;

// 40 helper nodes, each with two position keys at tick 0 and 2^31 − 1, TCB
// (curved: needs the grid) or linear (exact at its keys).
std::string far_keys(bool tcb) {
  std::string s = "*3DSMAX_ASCIIEXPORT 200\n*SCENE { *SCENE_FIRSTFRAME 0 *SCENE_LASTFRAME 13421772 "
                  "*SCENE_FRAMESPEED 30 *SCENE_TICKSPERFRAME 160 }\n";
  for (int i = 0; i < 40; ++i) {
    const std::string name = "\"N" + std::to_string(i) + "\"";
    s += "*HELPEROBJECT { *NODE_NAME " + name + " *HELPER_CLASS \"Dummy\" *NODE_TM { *NODE_NAME " + name +
         " *TM_ROW0 1 0 0 *TM_ROW1 0 1 0 *TM_ROW2 0 0 1 *TM_ROW3 0 0 0 }\n";
    s += "*TM_ANIMATION { *NODE_NAME " + name;
    if (tcb)
      s += " *CONTROL_POS_TCB { *CONTROL_TCB_POS_KEY 0 0 0 0 25 0 0 0 0 *CONTROL_TCB_POS_KEY 2147483647 5 0 0 25 0 0 0 0 }";
    else
      s += " *CONTROL_POS_TRACK { *CONTROL_POS_SAMPLE 0 0 0 0 *CONTROL_POS_SAMPLE 2147483647 5 0 0 }";
    s += " } }\n";
  }
  return s;
}

Scene import_text(const std::string& text) {
  Diagnostics d("far.ase");
  const ase::Document doc = ase::parse(text, d);
  ImportOptions o;
  o.axes = Axes::kGL;
  o.resolve_textures = false;
  Scene s = import_ase(doc, o, d);
  EXPECT_EQ(s.animation.clips.size(), 1u);
  return s;
}

TEST(GltfBudget, FarApartCurvedKeysStayProportionalToTheInput) {
  const std::string text = far_keys(true);
  const Scene s = import_text(text);
  const gltf::ExportResult r = gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok) << test::diagnostics_text(r.diagnostics);
  // 80 keys → the 2^20 node-sample floor: about 2^20 / 40 times, 4 + 12 bytes each per node.
  EXPECT_LT(r.files[0].bytes.size(), std::size_t{24} << 20);
  ASSERT_EQ(r.diagnostics.entries().size(), 1u) << test::diagnostics_text(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.resample-budget");
  EXPECT_EQ(r.diagnostics.entries()[0].severity, Severity::kWarning);
  EXPECT_NE(r.diagnostics.entries()[0].message.find("resampling grid limited"), std::string::npos);
}

TEST(GltfBudget, LinearKeysAreNotResampled) {
  const Scene s = import_text(far_keys(false));
  const gltf::ExportResult r = gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok) << test::diagnostics_text(r.diagnostics);
  EXPECT_LT(r.files[0].bytes.size(), std::size_t{64} << 10);  // two samples per channel
  EXPECT_TRUE(r.diagnostics.entries().empty()) << test::diagnostics_text(r.diagnostics);
}

TEST(GltfBudget, GlbOverItsLimitIsRefused) {
  const Scene s = import_text(far_keys(false));
  gltf::ExportOptions o;
  o.max_glb_bytes = 1000;  // stands in for GLB's 4 GiB − 1, which a test cannot write
  const gltf::ExportResult r = gltf::export_gltf(s, o);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.files.empty());
  ASSERT_EQ(r.diagnostics.entries().size(), 1u) << test::diagnostics_text(r.diagnostics);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.glb-size");
  EXPECT_EQ(r.diagnostics.entries()[0].severity, Severity::kError);
  EXPECT_NE(r.diagnostics.entries()[0].message.find("4 GiB"), std::string::npos);
}

}  // namespace
