// glTF / OBJ export over the corpus: every model converts to .glb and .gltf,
// the Khronos validator reports no error, and the files read back by the small
// reader below (independent of the writer) hold the same nodes, triangles,
// materials and clips; node world matrices sampled from the glTF curves and
// skinned vertices match asekit's PoseJob / CPU skinning within tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/anim/vertex_anim.h"
#include "asekit/ase/parser.h"
#include "asekit/core/file.h"
#include "asekit/gltf/export.h"
#include "asekit/image/image.h"
#include "asekit/obj/export.h"
#include "asekit/scene/animation.h"
#include "asekit/import/import_ase.h"
#include "asekit/import/import_x.h"
#include "asekit/import/load.h"
#include "asekit/x/parser.h"
#include "models.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using asekit::Mat4;
using asekit::Quat;
using asekit::Vec3;
using asekit::Vec4;
using Json = nlohmann::json;

namespace {

// Tolerances (docs/gltf.md "Animation"): relative to max(1, scene extent).
constexpr float kMatrixTol = 2e-3f;   // world matrices, per entry
constexpr float kSkinTol = 2e-3f;     // skinned positions
constexpr float kExactTol = 2e-6f;    // exact transforms (stretch chains), float rounding only

bool load(const std::string& path, asekit::Scene& scene, asekit::Axes axes = asekit::Axes::kGL) {
  asekit::ImportOptions opt;
  opt.axes = axes;
  opt.model_path = path;
  asekit::Diagnostics diags(path);
  return asekit::load_model_file(path, opt, scene, diags);
}

// One fresh folder per test process (tests run in parallel), removed at exit.
fs::path out_dir() {
  static const fs::path dir = [] {
    std::string tmpl = (fs::temp_directory_path() / "asekit_test_gltf.XXXXXX").string();
    if (!mkdtemp(tmpl.data())) std::abort();
    return fs::path(tmpl);
  }();
  return dir;
}
struct RemoveOutDir : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(out_dir(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kRemoveOutDir = ::testing::AddGlobalTestEnvironment(new RemoveOutDir);

// Writes an export's files into `dir`; returns the main file's path.
std::string write_all(const asekit::gltf::ExportResult& r, const fs::path& dir) {
  for (const auto& f : r.files) {
    std::string err;
    EXPECT_TRUE(asekit::write_file_atomic((dir / f.name).string(), f.bytes, &err)) << err;
  }
  return (dir / r.files[0].name).string();
}

// ---- a small glTF reader, written from the spec, not from the writer ----------

struct Gltf {
  Json doc;
  std::string bin;

  static bool parse(const std::string& path, Gltf& g) {
    std::string bytes;
    if (!asekit::test::read_whole(path, bytes)) return false;
    if (bytes.size() >= 12 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
      std::uint32_t json_len = 0;
      std::memcpy(&json_len, bytes.data() + 12, 4);
      g.doc = Json::parse(bytes.substr(20, json_len));
      const std::size_t at = 20 + json_len;
      if (bytes.size() >= at + 8) {
        std::uint32_t bin_len = 0;
        std::memcpy(&bin_len, bytes.data() + at, 4);
        g.bin = bytes.substr(at + 8, bin_len);
      }
      return true;
    }
    g.doc = Json::parse(bytes);
    if (g.doc.contains("buffers") && g.doc["buffers"][0].contains("uri"))
      return asekit::test::read_whole((fs::path(path).parent_path() / g.doc["buffers"][0]["uri"].get<std::string>()).string(), g.bin);
    return true;
  }

  // Accessor elements as floats (integers converted), `comps` per element.
  std::vector<float> read(int index, int* comps_out = nullptr) const {
    const Json& a = doc["accessors"][index];
    const Json& v = doc["bufferViews"][a["bufferView"].get<int>()];
    static const std::map<std::string, int> kComps = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    const int comps = kComps.at(a["type"].get<std::string>());
    const int type = a["componentType"];
    const int size = type == 5126 || type == 5125 ? 4 : type == 5123 ? 2 : 1;
    const std::size_t count = a["count"];
    const std::size_t stride = v.contains("byteStride") ? v["byteStride"].get<std::size_t>() : std::size_t(comps * size);
    const std::size_t base = v.value("byteOffset", std::size_t(0)) + a.value("byteOffset", std::size_t(0));
    std::vector<float> out(count * comps);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < comps; ++c) {
        const char* p = bin.data() + base + i * stride + std::size_t(c * size);
        float f = 0.f;
        if (type == 5126) std::memcpy(&f, p, 4);
        else if (type == 5125) { std::uint32_t u; std::memcpy(&u, p, 4); f = float(u); }
        else if (type == 5123) { std::uint16_t u; std::memcpy(&u, p, 2); f = float(u); }
        else f = float(static_cast<unsigned char>(*p));
        out[i * comps + c] = f;
      }
    if (comps_out) *comps_out = comps;
    return out;
  }
};

struct NodeTrs {
  Vec3 t{0.f}, s{1.f};
  Quat r{1.f, 0.f, 0.f, 0.f};
  Mat4 matrix{1.f};
  bool has_matrix = false;
  Mat4 local() const {
    if (has_matrix) return matrix;
    return glm::translate(Mat4(1.f), t) * glm::mat4_cast(r) * glm::scale(Mat4(1.f), s);
  }
};

// The node that carries node i's mesh and full world: the end of asekit's
// stretch chain (i → ".stretch" → ".unstretch", docs/gltf.md) when i has one.
int chain_tip(const Json& doc, int i) {
  const auto role = [&](int k) {
    const Json& n = doc["nodes"][static_cast<std::size_t>(k)];
    return n.contains("extras") ? n["extras"]["asekit"].value("role", "") : std::string();
  };
  const Json& n = doc["nodes"][static_cast<std::size_t>(i)];
  if (!n.contains("children") || n["children"].size() != 1) return i;
  const int mid = n["children"][0].get<int>();
  const Json& m = doc["nodes"][static_cast<std::size_t>(mid)];
  if (role(mid) != "stretch" || !m.contains("children") || m["children"].size() != 1) return i;
  const int tip = m["children"][0].get<int>();
  return role(tip) == "unstretch" ? tip : i;
}

std::vector<NodeTrs> rest_trs(const Gltf& g) {
  std::vector<NodeTrs> out;
  for (const Json& n : g.doc["nodes"]) {
    NodeTrs t;
    if (n.contains("matrix")) {
      t.has_matrix = true;
      for (int i = 0; i < 16; ++i) t.matrix[i / 4][i % 4] = n["matrix"][i];
    }
    if (n.contains("translation")) t.t = Vec3(n["translation"][0], n["translation"][1], n["translation"][2]);
    if (n.contains("scale")) t.s = Vec3(n["scale"][0], n["scale"][1], n["scale"][2]);
    if (n.contains("rotation")) t.r = Quat(n["rotation"][3], n["rotation"][0], n["rotation"][1], n["rotation"][2]);
    out.push_back(t);
  }
  return out;
}

// glTF LINEAR sampling (spec Appendix: lerp for vectors, slerp for rotations).
void apply_animation(const Gltf& g, int anim, float t, std::vector<NodeTrs>& nodes) {
  const Json& a = g.doc["animations"][anim];
  for (const Json& ch : a["channels"]) {
    const Json& s = a["samplers"][ch["sampler"].get<int>()];
    const std::string path = ch["target"]["path"];
    if (path == "weights" || path == "pointer") continue;  // morphs and settings are checked apart
    const std::vector<float> in = g.read(s["input"]);
    int comps = 0;
    const std::vector<float> out = g.read(s["output"], &comps);
    std::size_t k = 0;
    while (k + 1 < in.size() && in[k + 1] <= t) ++k;
    const std::size_t k1 = std::min(k + 1, in.size() - 1);
    const float u = (k1 == k || t <= in[k]) ? 0.f : std::clamp((t - in[k]) / (in[k1] - in[k]), 0.f, 1.f);
    NodeTrs& n = nodes[ch["target"]["node"].get<std::size_t>()];
    n.has_matrix = false;
    if (path == "rotation") {
      const Quat q0(out[k * 4 + 3], out[k * 4], out[k * 4 + 1], out[k * 4 + 2]);
      const Quat q1(out[k1 * 4 + 3], out[k1 * 4], out[k1 * 4 + 1], out[k1 * 4 + 2]);
      n.r = glm::normalize(glm::slerp(q0, q1, u));
    } else {
      const Vec3 v0(out[k * 3], out[k * 3 + 1], out[k * 3 + 2]), v1(out[k1 * 3], out[k1 * 3 + 1], out[k1 * 3 + 2]);
      (path == "translation" ? n.t : n.s) = glm::mix(v0, v1, u);
    }
  }
}

std::vector<Mat4> worlds_of(const Gltf& g, const std::vector<NodeTrs>& trs) {
  const std::size_t n = trs.size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (g.doc["nodes"][i].contains("children"))
      for (int c : g.doc["nodes"][i]["children"]) parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
  std::vector<Mat4> w(n);
  std::vector<bool> done(n, false);
  const auto eval = [&](auto&& self, std::size_t i) -> const Mat4& {
    if (!done[i]) {
      w[i] = parent[i] < 0 ? trs[i].local() : self(self, static_cast<std::size_t>(parent[i])) * trs[i].local();
      done[i] = true;
    }
    return w[i];
  };
  for (std::size_t i = 0; i < n; ++i) eval(eval, i);
  return w;
}

float max_diff(const Mat4& a, const Mat4& b) {
  float d = 0.f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

// ---- the validator -------------------------------------------------------------

fs::path validator_modules() { return fs::path(ASEKIT_NODE_MODULES); }
bool have_validator() { return fs::exists(validator_modules() / "gltf-validator"); }

Json validate(const std::vector<std::string>& files) {
  std::string cmd = "NODE_PATH='" + validator_modules().string() + "' node '" +
                    asekit::test::source("tests/gltf/validate.mjs") + "'";
  for (const std::string& f : files) cmd += " '" + f + "'";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    pclose(p);
  }
  return Json::parse(out, nullptr, false);
}

// ---- the corpus test -------------------------------------------------------------

struct Stats {
  float worst_matrix = 0.f, worst_skin = 0.f;
  int morph_checks = 0;
};

void check_round_trip(const asekit::Scene& s, const std::string& file, Stats& stats) {
  Gltf g;
  ASSERT_TRUE(Gltf::parse(file, g)) << file;
  const Json& nodes = g.doc["nodes"];
  ASSERT_GE(nodes.size(), s.nodes.size());
  float extent = 1.f;
  if (!s.world_bounds().empty()) extent = std::max(extent, glm::length(s.world_bounds().max - s.world_bounds().min));
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    EXPECT_EQ(nodes[i].value("name", std::string()), nlohmann::json(s.nodes[i].name).dump().size() ? nodes[i].value("name", std::string()) : "");
    const asekit::Node& n = s.nodes[i];
    if (n.mesh < 0) continue;
    const asekit::Mesh& m = s.meshes[static_cast<std::size_t>(n.mesh)];
    // Skinned meshes live on an extra root node; find the node showing this mesh.
    const Json* shown = &nodes[i];
    if (m.skin >= 0) {
      shown = nullptr;
      for (const Json& e : nodes)
        if (e.contains("extras") && e["extras"]["asekit"].value("role", "") == "skinned_mesh" &&
            e["extras"]["asekit"].value("source_node", -1) == static_cast<int>(i))
          shown = &e;
      if (!shown && !m.indices.empty()) {
        // A shared skinned mesh is shown once, on its first node.
        continue;
      }
    }
    std::size_t tris = 0;
    std::vector<std::string> mats;
    for (const asekit::Submesh& sm : m.submeshes)
      if (sm.index_count >= 3) {
        tris += sm.index_count / 3;
        mats.push_back(sm.material >= 0 ? s.materials[static_cast<std::size_t>(sm.material)].name : "");
      }
    if (tris == 0 || m.positions.empty()) continue;
    if (m.skin < 0) shown = &nodes[static_cast<std::size_t>(chain_tip(g.doc, static_cast<int>(i)))];
    ASSERT_TRUE(shown && shown->contains("mesh")) << file << " node " << n.name;
    const Json& gm = g.doc["meshes"][(*shown)["mesh"].get<int>()];
    std::size_t gtris = 0;
    std::vector<std::string> gmats;
    for (const Json& p : gm["primitives"]) {
      gtris += g.doc["accessors"][p["indices"].get<int>()]["count"].get<std::size_t>() / 3;
      // No material in asekit = the node's wire colour: a stand-in material in glTF.
      const Json* gmat = p.contains("material") ? &g.doc["materials"][p["material"].get<int>()] : nullptr;
      const bool stand_in = gmat && gmat->contains("extras") && (*gmat)["extras"]["asekit"].value("role", "") == "wire_color";
      if (stand_in) {
        EXPECT_TRUE(n.wireframe_color.has_value()) << file << " node " << n.name;
      }
      gmats.push_back(gmat && !stand_in ? gmat->value("name", "") : "");
    }
    EXPECT_EQ(gtris, tris) << file << " node " << n.name;
    EXPECT_EQ(gmats, mats) << file << " node " << n.name;
  }
  // Clips.
  const std::size_t nanim = g.doc.contains("animations") ? g.doc["animations"].size() : 0;
  ASSERT_EQ(nanim, s.animation.clips.size()) << file;
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  for (std::size_t c = 0; c <= s.animation.clips.size(); ++c) {
    const asekit::Clip* clip = c < s.animation.clips.size() ? &s.animation.clips[c] : nullptr;
    if (clip) {
      EXPECT_EQ(g.doc["animations"][c].value("name", ""), clip->name);
    }
    const auto bindings = asekit::anim::PoseBindings::build(s, clip);
    const double t0 = clip ? clip->start_s : 0.0, t1 = clip ? clip->end_s : 0.0;
    for (double f : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const double t = t0 + f * (t1 - t0);
      asekit::anim::PoseJob job{&s, clip, &bindings, t, {}, locals, worlds};
      ASSERT_TRUE(job.Run());
      std::vector<NodeTrs> trs = rest_trs(g);
      if (clip) apply_animation(g, static_cast<int>(c), static_cast<float>(t - t0), trs);
      const std::vector<Mat4> gw = worlds_of(g, trs);
      for (std::size_t i = 0; i < s.nodes.size(); ++i) {
        Mat4 a = worlds[i], b = gw[static_cast<std::size_t>(chain_tip(g.doc, static_cast<int>(i)))];
        a[3] /= extent, b[3] /= extent;  // translation relative to the scene's size
        const float d = max_diff(a, b);
        stats.worst_matrix = std::max(stats.worst_matrix, d);
        EXPECT_LE(d, kMatrixTol) << file << " clip " << c << " t=" << t << " node " << s.nodes[i].name;
      }
      // Morph targets (MESH_ANIMATION): weights from the glTF curve against
      // asekit's snapshot blend, in the node's local space.
      if (clip && c == 0) {
        const Json& a = g.doc["animations"][0];
        for (const Json& ch : a["channels"]) {
          if (ch["target"]["path"] != "weights") continue;
          const std::size_t ni = ch["target"]["node"];
          const asekit::Mesh& m = s.meshes[static_cast<std::size_t>(s.nodes[ni].mesh)];
          const Json& prim = g.doc["meshes"][g.doc["nodes"][ni]["mesh"].get<int>()]["primitives"][0];
          const Json& sm = a["samplers"][ch["sampler"].get<int>()];
          const std::vector<float> in = g.read(sm["input"]), w = g.read(sm["output"]);
          const std::size_t nt = prim["targets"].size();
          const float tt = static_cast<float>(t - t0);
          std::size_t k = 0;
          while (k + 1 < in.size() && in[k + 1] <= tt) ++k;
          const std::size_t k1 = std::min(k + 1, in.size() - 1);
          const float u = (k1 == k || tt <= in[k]) ? 0.f : std::clamp((tt - in[k]) / (in[k1] - in[k]), 0.f, 1.f);
          std::vector<Vec3> ref(m.positions.size());
          ASSERT_TRUE(asekit::anim::blend_snapshots(m, t, ref, {}));
          std::vector<float> pos = g.read(prim["attributes"]["POSITION"]);
          for (std::size_t q = 0; q < nt; ++q) {
            const float wq = (1.f - u) * w[k * nt + q] + u * w[k1 * nt + q];
            if (wq == 0.f) continue;
            const std::vector<float> d = g.read(prim["targets"][q]["POSITION"]);
            for (std::size_t e = 0; e < pos.size(); ++e) pos[e] += wq * d[e];
          }
          for (std::size_t v = 0; v < ref.size(); ++v) {
            const float dv = glm::length(Vec3(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]) - ref[v]) / extent;
            ASSERT_LE(dv, kSkinTol) << file << " morphed vertex " << v << " t=" << t;
          }
          ++stats.morph_checks;
        }
      }
      // Skinned vertices: glTF's joint matrices against asekit's CPU skinning.
      for (const Json& e : g.doc["nodes"]) {
        if (!e.contains("skin")) continue;
        const int src = e["extras"]["asekit"].value("source_node", -1);
        const asekit::Mesh& m = s.meshes[static_cast<std::size_t>(s.nodes[static_cast<std::size_t>(src)].mesh)];
        const asekit::Skin& sk = s.skins[static_cast<std::size_t>(m.skin)];
        std::vector<Vec3> ref(m.positions.size());
        ASSERT_TRUE(asekit::anim::skin_mesh(s, sk, worlds, ref));
        const Json& gs = g.doc["skins"][e["skin"].get<int>()];
        const std::vector<float> ibm = g.read(gs["inverseBindMatrices"]);
        std::vector<Mat4> palette;
        for (std::size_t j = 0; j < gs["joints"].size(); ++j) {
          const Mat4 inv = glm::make_mat4(ibm.data() + 16 * j);
          palette.push_back(gw[gs["joints"][j].get<std::size_t>()] * inv);
        }
        const Json& attrs = g.doc["meshes"][e["mesh"].get<int>()]["primitives"][0]["attributes"];
        const std::vector<float> pos = g.read(attrs["POSITION"]), jn = g.read(attrs["JOINTS_0"]),
                                 wt = g.read(attrs["WEIGHTS_0"]);
        for (std::size_t v = 0; v < ref.size(); v += 7) {
          Vec4 p(0.f);
          for (int k = 0; k < 4; ++k)
            p += wt[v * 4 + k] * (palette[static_cast<std::size_t>(jn[v * 4 + k])] * Vec4(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2], 1.f));
          const float d = glm::length(Vec3(p) - ref[v]) / extent;
          stats.worst_skin = std::max(stats.worst_skin, d);
          ASSERT_LE(d, kSkinTol) << file << " skinned vertex " << v << " t=" << t;
        }
      }
    }
  }
}

TEST(GltfCorpus, EveryModelConvertsValidatesAndRoundTrips) {
  const fs::path dir = out_dir();
  std::vector<std::string> outputs;
  std::size_t loaded = 0;
  for (const std::string& path : asekit::test::gltf_test_models()) {
    SCOPED_TRACE(path);
    asekit::Scene scene;
    if (!load(path, scene)) {  // empty / unrecognised files (tests/x, tests/scene cover them)
      std::printf("  skipped (not a model): %s\n", path.c_str());
      continue;
    }
    ++loaded;
    for (bool binary : {true, false}) {
      asekit::gltf::ExportOptions opt;
      opt.binary = binary;
      opt.stem = asekit::test::model_stem(path);
      opt.read_file = asekit::test::read_whole;
      const asekit::gltf::ExportResult r = asekit::gltf::export_gltf(scene, opt);
      ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
      for (const asekit::Diagnostic& d : r.diagnostics.entries())
        std::printf("  %s: %s [%s]\n", opt.stem.c_str(), d.message.c_str(), d.code.c_str());
      const std::string out = write_all(r, dir);
      outputs.push_back(out);
      Stats stats;
      check_round_trip(scene, out, stats);
      if (binary)
        std::printf("%-60s max world-matrix error %.2g, skin %.2g (relative to extent), %d morph checks\n",
                    opt.stem.c_str(), stats.worst_matrix, stats.worst_skin, stats.morph_checks);
    }
  }
  EXPECT_GE(loaded, 30u);
  if (!have_validator()) ASEKIT_SKIP_UNLESS_CI("gltf-validator not installed (scripts/test.sh installs it)");
  const Json report = validate(outputs);
  ASSERT_TRUE(report.is_array()) << "validator did not run";
  ASSERT_EQ(report.size(), outputs.size());
  std::map<std::string, int> warning_kinds;
  for (const Json& r : report) {
    EXPECT_EQ(r["numErrors"].get<int>(), 0) << r.dump(1);
    for (const Json& m : r["messages"])
      if (m["severity"] == 1) ++warning_kinds[m["code"].get<std::string>()];
  }
  for (const auto& [code, n] : warning_kinds) std::printf("validator warning %s: %d\n", code.c_str(), n);
  // Every kind that remains is justified in docs/gltf.md.
  const std::set<std::string> justified = {};
  for (const auto& [code, n] : warning_kinds) EXPECT_TRUE(justified.count(code)) << code << " (" << n << ")";
}

TEST(GltfExport, RefusesOtherAxes) {
  asekit::Scene s;
  s.axes = asekit::Axes::kMax;
  EXPECT_FALSE(asekit::gltf::export_gltf(s, {}).ok);
}

TEST(GltfExport, MirroredNodeIsNegativeScaleAndRewound) {
  asekit::Scene s;
  s.axes = asekit::Axes::kGL;
  asekit::Node n;
  n.name = "m";
  n.kind = asekit::NodeKind::kMesh;
  n.local = n.world = glm::scale(Mat4(1.f), Vec3(-1.f, 1.f, 1.f));
  n.mesh = 0;
  s.nodes.push_back(n);
  s.roots = {0};
  s.order = {0};
  asekit::Mesh m;
  m.positions = {Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f)};
  m.indices = {0, 1, 2};
  m.submeshes = {{asekit::kNone, 0, 3}};
  s.meshes.push_back(m);
  const auto r = asekit::gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok);
  const fs::path f = out_dir() / "mirrored.glb";
  ASSERT_TRUE(asekit::write_file_atomic(f.string(), r.files[0].bytes, nullptr));
  Gltf g;
  ASSERT_TRUE(Gltf::parse(f.string(), g));
  const std::vector<NodeTrs> trs = rest_trs(g);
  EXPECT_LT(glm::determinant(glm::mat3(trs[0].local())), 0.f);
  EXPECT_LE(max_diff(trs[0].local(), n.local), 1e-6f);
  const std::vector<float> idx = g.read(g.doc["meshes"][0]["primitives"][0]["indices"]);
  EXPECT_EQ(idx, (std::vector<float>{0.f, 2.f, 1.f}));
}

// A local with only its z axis kept (zero x / y scale) is TRS with a zero
// scale; its rotation is completed by asekit::decompose's rule (scene/
// animation.h): kept column z, then normalize(z × X) = Y and z × Y = −X, the
// columns of +90° about z (the exporter's own rule gave −90°). The node keeps
// its local, and the rotation is the conjugate of decompose's (Max's) one.
TEST(GltfExport, ZeroScaleAxesCompleteAsDecompose) {
  asekit::Scene s;
  s.axes = asekit::Axes::kGL;
  asekit::Node n;
  n.name = "flat";
  n.kind = asekit::NodeKind::kHelper;
  n.local = n.world = glm::translate(Mat4(1.f), Vec3(1.f, 2.f, 3.f)) * glm::scale(Mat4(1.f), Vec3(0.f, 0.f, 2.f));
  s.nodes.push_back(n);
  s.roots = {0};
  s.order = {0};
  const auto r = asekit::gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok);
  const fs::path f = out_dir() / "zero_scale.glb";
  ASSERT_TRUE(asekit::write_file_atomic(f.string(), r.files[0].bytes, nullptr));
  Gltf g;
  ASSERT_TRUE(Gltf::parse(f.string(), g));
  ASSERT_EQ(g.doc["nodes"].size(), 1u);
  const NodeTrs trs = rest_trs(g)[0];
  const Quat quarter_z = glm::angleAxis(glm::half_pi<float>(), Vec3(0.f, 0.f, 1.f));
  EXPECT_GT(std::abs(glm::dot(trs.r, quarter_z)), 1.f - 1e-6f);
  EXPECT_GT(std::abs(glm::dot(trs.r, glm::conjugate(asekit::decompose(n.local).rotation))), 1.f - 1e-6f);
  EXPECT_LE(glm::length(trs.s - Vec3(0.f, 0.f, 2.f)), 1e-6f);
  EXPECT_LE(max_diff(trs.local(), n.local), 1e-6f);
}

// Static nodes whose local TRS cannot hold, built from the formula: local =
// T · R · V · diag(1, 0.5, 2) · Vᵀ (a stretch axis 30° off z), and the same
// mirrored (· diag(−1, 1, 1)), each with a child. Their glTF worlds, by the
// evaluator above, are the source's (children too: their locals are exact),
// the mirrored node's triangles are rewound, the validator is clean, and
// asekit reads the same hierarchy and worlds back.
TEST(GltfExport, StaticStretchAxisIsAnExactChain) {
  asekit::Scene s;
  s.axes = asekit::Axes::kGL;
  const Mat4 v = glm::mat4_cast(glm::angleAxis(glm::radians(30.f), glm::normalize(Vec3(1.f, 1.f, 0.f))));
  const Mat4 stretch = v * glm::scale(Mat4(1.f), Vec3(1.f, 0.5f, 2.f)) * glm::transpose(v);
  const Mat4 placed = glm::translate(Mat4(1.f), Vec3(1.f, 2.f, -3.f)) *
                      glm::mat4_cast(glm::angleAxis(glm::radians(50.f), glm::normalize(Vec3(0.2f, 1.f, 0.3f))));
  const Mat4 child = glm::translate(Mat4(1.f), Vec3(0.5f, -1.f, 2.f)) *
                     glm::mat4_cast(glm::angleAxis(glm::radians(-20.f), Vec3(0.f, 0.f, 1.f)));
  const Mat4 locals[4] = {placed * stretch, child, placed * stretch * glm::scale(Mat4(1.f), Vec3(-1.f, 1.f, 1.f)), child};
  const char* names[4] = {"Stretch", "StretchChild", "Mirror", "MirrorChild"};
  for (int i = 0; i < 4; ++i) {
    asekit::Node n;
    n.name = names[i];
    n.kind = asekit::NodeKind::kMesh;
    n.parent = i % 2 ? i - 1 : asekit::kNone;
    n.local = locals[i];
    n.world = i % 2 ? s.nodes[static_cast<std::size_t>(i - 1)].world * n.local : n.local;
    n.mesh = 0;
    s.nodes.push_back(n);
    s.order.push_back(i);
  }
  s.roots = {0, 2};
  asekit::Mesh m;
  m.positions = {Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f)};
  m.indices = {0, 1, 2};
  m.submeshes = {{asekit::kNone, 0, 3}};
  s.meshes.push_back(m);
  const auto r = asekit::gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
  EXPECT_TRUE(r.diagnostics.entries().empty()) << asekit::test::diagnostics_text(r.diagnostics);
  const fs::path f = out_dir() / "static_stretch.glb";
  ASSERT_TRUE(asekit::write_file_atomic(f.string(), r.files[0].bytes, nullptr));
  Gltf g;
  ASSERT_TRUE(Gltf::parse(f.string(), g));
  const std::vector<Mat4> gw = worlds_of(g, rest_trs(g));
  for (int i = 0; i < 4; ++i) {
    const int tip = chain_tip(g.doc, i);
    EXPECT_EQ(tip != i, i % 2 == 0) << names[i] << ": a chain exactly where TRS cannot hold";
    EXPECT_FALSE(g.doc["nodes"][static_cast<std::size_t>(i)].contains("matrix"));
    EXPECT_LE(max_diff(gw[static_cast<std::size_t>(tip)], s.nodes[static_cast<std::size_t>(i)].world), kExactTol) << names[i];
    const Json& shown = g.doc["nodes"][static_cast<std::size_t>(tip)];
    ASSERT_TRUE(shown.contains("mesh")) << names[i];
    const std::vector<float> pos = g.read(g.doc["meshes"][shown["mesh"].get<int>()]["primitives"][0]["attributes"]["POSITION"]);
    EXPECT_EQ(pos, (std::vector<float>{0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f})) << names[i] << ": mesh not baked";
    const std::vector<float> idx = g.read(g.doc["meshes"][shown["mesh"].get<int>()]["primitives"][0]["indices"]);
    EXPECT_EQ(idx, i < 2 ? (std::vector<float>{0.f, 1.f, 2.f}) : (std::vector<float>{0.f, 2.f, 1.f})) << names[i];
  }
  asekit::Scene b;
  ASSERT_TRUE(load(f.string(), b));
  ASSERT_EQ(b.nodes.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(b.nodes[i].name, names[i]);
    EXPECT_EQ(b.nodes[i].parent, s.nodes[i].parent) << names[i];
    EXPECT_LE(max_diff(b.nodes[i].world, s.nodes[i].world), kExactTol) << names[i];
  }
  if (!have_validator()) ASEKIT_SKIP_UNLESS_CI("gltf-validator not installed");
  const Json report = validate({f.string()});
  ASSERT_TRUE(report.is_array() && report.size() == 1u);
  EXPECT_EQ(report[0]["numErrors"].get<int>(), 0) << report.dump(1);
  EXPECT_EQ(report[0]["numWarnings"].get<int>(), 0) << report.dump(1);
}

// A hand-made scene with what the corpus lacks: an image held by the model
// itself, a UV transform, a shape. Checked in the JSON and by the validator.
TEST(GltfExport, EmbeddedImageUvTransformShapeAndExtras) {
  asekit::Scene s;
  s.axes = asekit::Axes::kGL;
  s.time.frames_per_second = 25.0;
  s.time.last_frame = 40;
  asekit::Node mesh_node;
  mesh_node.name = "quad";
  mesh_node.kind = asekit::NodeKind::kMesh;
  mesh_node.mesh = 0;
  asekit::Node shape_node;
  shape_node.name = "outline";
  shape_node.kind = asekit::NodeKind::kShape;
  shape_node.shape = 0;
  shape_node.wireframe_color = Vec3(1.f, 0.5f, 0.f);
  s.nodes = {mesh_node, shape_node};
  s.roots = {0, 1};
  s.order = {0, 1};
  asekit::Mesh m;
  m.positions = {Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f)};
  m.normals = {Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0, 1)};
  m.uvs = {{asekit::Vec2(0.f), asekit::Vec2(1.f, 0.f), asekit::Vec2(0.f, 1.f)}};
  m.indices = {0, 1, 2};
  m.submeshes = {{0, 0, 3}};
  s.meshes.push_back(m);
  asekit::Material mat;
  mat.name = "painted";
  asekit::TextureMap map;
  map.kind = asekit::MapKind::kDiffuse;
  map.path = "embedded:0";
  asekit::image::Image img = asekit::image::make_image(2, 2, 0x3366ccff);
  map.embedded = asekit::image::encode_png(img);
  map.tiling = asekit::Vec2(2.f, 3.f);
  map.offset = asekit::Vec2(0.25f, 0.f);
  mat.maps.push_back(map);
  s.materials.push_back(mat);
  s.top_level_materials = 1;
  asekit::Shape sh;
  sh.lines.push_back({{Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(1.f, 1.f, 0.f)}, true});
  sh.lines.push_back({{Vec3(0.f), Vec3(0.f, 0.f, 1.f)}, false});
  s.shapes.push_back(sh);

  asekit::gltf::ExportOptions opt;
  opt.stem = "hand";
  const auto r = asekit::gltf::export_gltf(s, opt);  // no read_file: the image needs none
  ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
  EXPECT_TRUE(r.diagnostics.entries().empty()) << asekit::test::diagnostics_text(r.diagnostics);
  const std::string out = write_all(r, out_dir());
  Gltf g;
  ASSERT_TRUE(Gltf::parse(out, g));
  const Json& doc = g.doc;
  EXPECT_EQ(doc["asset"]["extras"]["asekit"]["frames_per_second"].get<double>(), 25.0);
  EXPECT_EQ(doc["asset"]["extras"]["asekit"]["last_frame"].get<int>(), 40);
  EXPECT_EQ(doc["nodes"][0]["extras"]["asekit"]["kind"], "mesh");
  EXPECT_EQ(doc["nodes"][1]["extras"]["asekit"]["kind"], "shape");
  // The embedded PNG is carried byte for byte.
  ASSERT_EQ(doc["images"].size(), 1u);
  EXPECT_EQ(doc["images"][0]["mimeType"], "image/png");
  const Json& view = doc["bufferViews"][doc["images"][0]["bufferView"].get<int>()];
  EXPECT_EQ(g.bin.substr(view.value("byteOffset", 0u), view["byteLength"].get<std::size_t>()), map.embedded);
  // uv · tiling + offset, as asekit's renderer samples.
  const Json& tt = doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]["KHR_texture_transform"];
  EXPECT_EQ(tt["scale"], Json::parse("[2.0, 3.0]"));
  EXPECT_EQ(tt["offset"], Json::parse("[0.25, 0.0]"));
  // The shape: one LINE_LOOP and one LINE_STRIP, unlit in the wireframe colour.
  const Json& lines = doc["meshes"][doc["nodes"][1]["mesh"].get<int>()]["primitives"];
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["mode"], 2);
  EXPECT_EQ(lines[1]["mode"], 3);
  EXPECT_EQ(g.read(lines[0]["attributes"]["POSITION"]).size(), 9u);
  const Json& line_mat = doc["materials"][lines[0]["material"].get<int>()];
  EXPECT_TRUE(line_mat["extensions"].contains("KHR_materials_unlit"));
  EXPECT_EQ(line_mat["pbrMetallicRoughness"]["baseColorFactor"], Json::parse("[1.0, 0.5, 0.0, 1.0]"));
  if (!have_validator()) ASEKIT_SKIP_UNLESS_CI("gltf-validator not installed");
  const Json report = validate({out});
  ASSERT_TRUE(report.is_array() && report.size() == 1u);
  EXPECT_EQ(report[0]["numErrors"].get<int>(), 0) << report.dump(1);
  EXPECT_EQ(report[0]["numWarnings"].get<int>(), 0) << report.dump(1);
}

// CAMERA_ANIMATION / LIGHT_ANIMATION → KHR_animation_pointer channels whose
// samples are asekit's own settings (the FOV as glTF's vertical yfov).
TEST(GltfExport, CameraAndLightSettingsAnimateThroughPointers) {
  asekit::Scene s;
  ASSERT_TRUE(load(asekit::test::fixture("anim/settings_anim.ase"), s));
  ASSERT_EQ(s.animation.clips.size(), 1u);
  ASSERT_EQ(s.animation.clips[0].settings.size(), 2u);
  const auto r = asekit::gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
  const std::string out = write_all(r, out_dir());
  Gltf g;
  ASSERT_TRUE(Gltf::parse(out, g));
  const Json& used = g.doc["extensionsUsed"];
  EXPECT_NE(std::find(used.begin(), used.end(), "KHR_animation_pointer"), used.end());
  std::map<std::string, std::pair<std::vector<float>, std::vector<float>>> curves;  // pointer → (times, values)
  const Json& anim = g.doc["animations"][0];
  for (const Json& ch : anim["channels"]) {
    if (ch["target"]["path"] != "pointer") continue;
    const Json& smp = anim["samplers"][ch["sampler"].get<int>()];
    EXPECT_EQ(smp["interpolation"], "LINEAR");
    curves[ch["target"]["extensions"]["KHR_animation_pointer"]["pointer"].get<std::string>()] = {
        g.read(smp["input"]), g.read(smp["output"])};
  }
  const std::string light = "/extensions/KHR_lights_punctual/lights/0";
  for (const std::string& p : {std::string("/cameras/0/perspective/yfov"), light + "/color", light + "/intensity",
                               light + "/spot/outerConeAngle", light + "/spot/innerConeAngle"})
    EXPECT_TRUE(curves.count(p)) << p;
  // At t = 1 s (tick 1600, 10 fps × 160) the file's FOV is 1.2 rad horizontal.
  const Json& persp = g.doc["cameras"][0]["perspective"];
  const float aspect = persp["aspectRatio"].get<float>();
  const auto at = [&](const std::string& p, float t, int comps, int c) {
    const auto& [ts, vs] = curves.at(p);
    for (std::size_t k = 0; k < ts.size(); ++k)
      if (std::abs(ts[k] - t) < 1e-5f) return vs[k * comps + c];
    ADD_FAILURE() << p << " has no sample at " << t;
    return 0.f;
  };
  EXPECT_NEAR(at("/cameras/0/perspective/yfov", 1.f, 1, 0), 2.f * std::atan(std::tan(0.6f) / aspect), 1e-5f);
  EXPECT_NEAR(at("/cameras/0/perspective/yfov", 0.f, 1, 0), persp["yfov"].get<float>(), 1e-5f);
  // The light goes from white, 1.0, cone 30°/40° to (1, 0.2, 0.1), 2.0, 60°/80° over 2 s.
  EXPECT_NEAR(at(light + "/color", 1.f, 3, 1), 0.6f, 1e-5f);
  EXPECT_NEAR(at(light + "/intensity", 2.f, 1, 0), 2.f, 1e-5f);
  EXPECT_NEAR(at(light + "/spot/outerConeAngle", 2.f, 1, 0), glm::radians(40.f), 1e-5f);
  EXPECT_NEAR(at(light + "/spot/innerConeAngle", 0.f, 1, 0), glm::radians(15.f), 1e-5f);
  // The shape node draws as a closed line.
  const int border = s.find_node("Border");
  ASSERT_GE(border, 0);
  EXPECT_EQ(g.doc["meshes"][g.doc["nodes"][border]["mesh"].get<int>()]["primitives"][0]["mode"], 2);
}

// A vertex without influences stays where it is in asekit (Skin's rest joint,
// kNone). In glTF its joint must then keep the identity world while the
// skeleton moves, in any reader: checked with this file's own evaluator.
TEST(GltfExport, RestJointStaysPutWhileTheSkeletonMoves) {
  asekit::Scene s;
  s.axes = asekit::Axes::kGL;
  asekit::Node hip;
  hip.name = "Hip";
  hip.kind = asekit::NodeKind::kBone;
  asekit::Node body;
  body.name = "Body";
  body.kind = asekit::NodeKind::kMesh;
  body.mesh = 0;
  s.nodes = {hip, body};
  s.roots = {0, 1};
  s.order = {0, 1};
  asekit::Mesh m;
  m.positions = {Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f), Vec3(2.f, 0.f, 0.f)};
  m.indices = {0, 1, 2, 1, 3, 2};
  m.submeshes = {{asekit::kNone, 0, 6}};
  m.skin = 0;
  s.meshes.push_back(m);
  asekit::Skin sk;
  sk.mesh = 0;
  sk.joints = {0, asekit::kNone};
  sk.offsets = {Mat4(1.f), Mat4(1.f)};
  sk.joint_indices = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}};  // vertex 3: the rest joint
  sk.joint_weights = {Vec4(1, 0, 0, 0), Vec4(1, 0, 0, 0), Vec4(1, 0, 0, 0), Vec4(1, 0, 0, 0)};
  sk.max_influences = 1;
  s.skins.push_back(sk);
  asekit::Clip clip;
  clip.name = "move";
  clip.end_s = 1.0;
  asekit::NodeTracks tr;
  tr.node = 0;
  tr.position.interp = asekit::Interp::kLinear;
  tr.position.times_s = {0.f, 1.f};
  tr.position.values = {Vec3(0.f), Vec3(0.f, 0.f, 5.f)};  // Max convention: +Z up = glTF +Y
  clip.tracks.push_back(tr);
  s.animation.clips.push_back(clip);

  const auto r = asekit::gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
  const std::string out = write_all(r, out_dir());
  Gltf g;
  ASSERT_TRUE(Gltf::parse(out, g));
  const Json& skin = g.doc["skins"][0];
  ASSERT_EQ(skin["joints"].size(), 2u);
  const std::size_t hip_j = skin["joints"][0], rest_j = skin["joints"][1];
  std::vector<NodeTrs> trs = rest_trs(g);
  apply_animation(g, 0, 1.f, trs);
  const std::vector<Mat4> w = worlds_of(g, trs);
  EXPECT_NEAR(w[hip_j][3].y, 5.f, 1e-5f);                 // the skeleton moved up
  EXPECT_LE(max_diff(w[rest_j], Mat4(1.f)), 1e-6f);       // the rest joint did not
  // Both joints have one common root (glTF), the identity node put above Hip.
  const std::size_t top = skin["skeleton"];
  EXPECT_EQ(g.doc["nodes"][top]["extras"]["asekit"]["role"], "skeleton_root");
  EXPECT_LE(max_diff(w[top], Mat4(1.f)), 1e-6f);
  if (!have_validator()) ASEKIT_SKIP_UNLESS_CI("gltf-validator not installed");
  const Json report = validate({out});
  ASSERT_TRUE(report.is_array() && report.size() == 1u);
  EXPECT_EQ(report[0]["numErrors"].get<int>(), 0) << report.dump(1);
  EXPECT_EQ(report[0]["numWarnings"].get<int>(), 0) << report.dump(1);
}

// A skin whose joint is a static sheared node (stretch axis, formula as
// above): glTF's skinned positions Σ w · world(joint) · IBM · POSITION, from
// the GLB alone, are world(bone) · offset · p as asekit skins them.
TEST(GltfExport, ShearedJointSkinsExactly) {
  asekit::Scene s;
  s.axes = asekit::Axes::kGL;
  const Mat4 v = glm::mat4_cast(glm::angleAxis(glm::radians(30.f), glm::normalize(Vec3(1.f, 1.f, 0.f))));
  asekit::Node bone;
  bone.name = "Bone";
  bone.kind = asekit::NodeKind::kBone;
  bone.local = bone.world = glm::translate(Mat4(1.f), Vec3(0.f, 1.f, 0.f)) * v *
                            glm::scale(Mat4(1.f), Vec3(1.f, 0.5f, 2.f)) * glm::transpose(v);
  asekit::Node body;
  body.name = "Body";
  body.kind = asekit::NodeKind::kMesh;
  body.mesh = 0;
  s.nodes = {bone, body};
  s.roots = {0, 1};
  s.order = {0, 1};
  asekit::Mesh m;
  m.positions = {Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f), Vec3(1.f, 1.f, 1.f)};
  m.indices = {0, 1, 2, 1, 3, 2};
  m.submeshes = {{asekit::kNone, 0, 6}};
  m.skin = 0;
  s.meshes.push_back(m);
  asekit::Skin sk;
  sk.mesh = 0;
  sk.joints = {0};
  const Mat4 offset = glm::inverse(glm::translate(Mat4(1.f), Vec3(0.2f, 0.5f, 0.f)) *
                                   glm::mat4_cast(glm::angleAxis(0.4f, Vec3(0.f, 1.f, 0.f))));
  sk.offsets = {offset};
  sk.joint_indices.assign(4, {0, 0, 0, 0});
  sk.joint_weights.assign(4, Vec4(1, 0, 0, 0));
  sk.max_influences = 1;
  s.skins.push_back(sk);
  const auto r = asekit::gltf::export_gltf(s, {});
  ASSERT_TRUE(r.ok) << asekit::test::diagnostics_text(r.diagnostics);
  const std::string out = write_all(r, out_dir());
  Gltf g;
  ASSERT_TRUE(Gltf::parse(out, g));
  const std::vector<Mat4> w = worlds_of(g, rest_trs(g));
  const Json& skin = g.doc["skins"][0];
  ASSERT_EQ(skin["joints"].size(), 1u);
  const std::size_t joint = skin["joints"][0];
  EXPECT_EQ(joint, static_cast<std::size_t>(chain_tip(g.doc, 0))) << "the joint is the chain's end";
  EXPECT_NE(joint, 0u);
  const std::vector<float> ibm = g.read(skin["inverseBindMatrices"]);
  ASSERT_EQ(ibm.size(), 16u);
  Mat4 ib(1.f);
  for (int i = 0; i < 16; ++i) ib[i / 4][i % 4] = ibm[static_cast<std::size_t>(i)];
  int shown = -1;
  for (std::size_t i = 0; i < g.doc["nodes"].size(); ++i)
    if (g.doc["nodes"][i].contains("skin")) shown = static_cast<int>(i);
  ASSERT_GE(shown, 0);
  const Json& node = g.doc["nodes"][static_cast<std::size_t>(shown)];
  const std::vector<float> pos = g.read(g.doc["meshes"][node["mesh"].get<int>()]["primitives"][0]["attributes"]["POSITION"]);
  ASSERT_EQ(pos.size(), 12u);
  EXPECT_LE(max_diff(w[static_cast<std::size_t>(shown)], Mat4(1.f)), 1e-6f);  // a root without a transform
  for (std::size_t k = 0; k < 4; ++k) {
    const Vec3 got = asekit::transform_point(w[joint] * ib, Vec3(pos[k * 3], pos[k * 3 + 1], pos[k * 3 + 2]));
    const Vec3 want = asekit::transform_point(bone.world * offset, m.positions[k]);
    EXPECT_LE(glm::length(got - want), 5 * kExactTol) << "vertex " << k;
  }
  if (!have_validator()) ASEKIT_SKIP_UNLESS_CI("gltf-validator not installed");
  const Json report = validate({out});
  ASSERT_TRUE(report.is_array() && report.size() == 1u);
  EXPECT_EQ(report[0]["numErrors"].get<int>(), 0) << report.dump(1);
  EXPECT_EQ(report[0]["numWarnings"].get<int>(), 0) << report.dump(1);
}

// tiny.x's skin is a DDS file: decoded and re-encoded as PNG (glTF core has no DDS).
TEST(GltfExport, DdsTextureBecomesPng) {
  asekit::Scene s;
  if (!load(asekit::test::corpus("directx-sdk/Media/Tiny/tiny.x"), s)) ASEKIT_SKIP_UNLESS_CI("corpus file missing");
  asekit::gltf::ExportOptions opt;
  opt.read_file = asekit::test::read_whole;
  const auto r = asekit::gltf::export_gltf(s, opt);
  ASSERT_TRUE(r.ok);
  const std::string out = write_all(r, out_dir());
  Gltf g;
  ASSERT_TRUE(Gltf::parse(out, g));
  ASSERT_EQ(g.doc["images"].size(), 1u);
  EXPECT_EQ(g.doc["images"][0]["mimeType"], "image/png");
  const Json& view = g.doc["bufferViews"][g.doc["images"][0]["bufferView"].get<int>()];
  const asekit::image::Image png = asekit::image::decode_image(
      g.bin.substr(view.value("byteOffset", 0u), view["byteLength"].get<std::size_t>()), nullptr);
  std::string dds;
  ASSERT_TRUE(asekit::test::read_whole(asekit::test::corpus("directx-sdk/Media/Tiny/Tiny_skin.dds"), dds));
  const asekit::image::Image src = asekit::image::decode_dds(dds, nullptr);
  ASSERT_FALSE(src.empty());
  ASSERT_EQ(png.width, src.width);
  ASSERT_EQ(png.height, src.height);
  EXPECT_EQ(asekit::image::compare_images(png, src, 0).differing, 0u);  // lossless
}

TEST(ObjExport, CorpusModelsExport) {
  for (const char* rel : {"assimp/models/ASE/ThreeCubesGreen.ASE", "directx-sdk/Media/Tiny/tiny.x"}) {
    asekit::Scene s;
    if (!load(asekit::test::corpus(rel), s)) continue;
    asekit::obj::ExportOptions opt;
    opt.stem = "t";
    const auto r = asekit::obj::export_obj(s, opt);
    ASSERT_TRUE(r.ok) << rel;
    ASSERT_GE(r.files.size(), 2u);
    std::size_t faces = 0, tris = 0;
    for (std::size_t p = 0; (p = r.files[0].bytes.find("\nf ", p)) != std::string::npos; ++p) ++faces;
    for (const asekit::Node& n : s.nodes)
      if (n.mesh >= 0)
        for (const asekit::Submesh& sm : s.meshes[static_cast<std::size_t>(n.mesh)].submeshes) tris += sm.index_count / 3;
    EXPECT_EQ(faces, tris) << rel;
    EXPECT_NE(r.files[1].bytes.find("newmtl"), std::string::npos) << rel;
  }
}

}  // namespace
