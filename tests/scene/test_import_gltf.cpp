// glTF importer (asekit/import/import_gltf.h): small hand-written documents,
// one feature each, checked against values worked out by hand from the glTF
// 2.0 spec; then malformed inputs, which must give diagnostics and no crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/core/axes.h"
#include "asekit/core/file.h"
#include "asekit/import/import_gltf.h"
#include "asekit/import/load.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using asekit::Axes;
using asekit::Diagnostics;
using asekit::Mat4;
using asekit::Quat;
using asekit::Scene;
using asekit::Vec2;
using asekit::Vec3;
using asekit::Vec4;
using Json = nlohmann::json;

namespace {

constexpr float kTol = 1e-5f;      // exact data, float rounding only
constexpr float kPoseTol = 1e-4f;  // composed / converted matrices

constexpr int kByte = 5120, kUByte = 5121, kUShort = 5123, kUInt = 5125, kFloat = 5126;

std::string base64(std::string_view in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const auto v = (std::uint32_t(std::uint8_t(in[i])) << 16) | (std::uint32_t(std::uint8_t(in[i + 1])) << 8) |
                   std::uint8_t(in[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(k[(v >> s) & 63]);
  }
  if (i < in.size()) {
    std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) v |= std::uint32_t(std::uint8_t(in[i + 1])) << 8;
    out.push_back(k[(v >> 18) & 63]);
    out.push_back(k[(v >> 12) & 63]);
    out.push_back(i + 1 < in.size() ? k[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

// Builds a glTF document with one binary buffer.
struct Doc {
  Json j = {{"asset", {{"version", "2.0"}}}};
  std::string bin;

  int view(const void* data, std::size_t size, int stride = 0) {
    while (bin.size() % 4) bin.push_back('\0');
    Json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (stride) v["byteStride"] = stride;
    bin.append(static_cast<const char*>(data), size);
    j["bufferViews"].push_back(v);
    return static_cast<int>(j["bufferViews"].size() - 1);
  }
  template <class T>
  int accessor(const std::vector<T>& v, int ctype, const char* type, std::size_t count, bool normalized = false) {
    Json a = {{"bufferView", view(v.data(), v.size() * sizeof(T))}, {"componentType", ctype}, {"count", count},
              {"type", type}};
    if (normalized) a["normalized"] = true;
    j["accessors"].push_back(a);
    return static_cast<int>(j["accessors"].size() - 1);
  }
  int floats(const std::vector<float>& v, const char* type, int comps) {
    return accessor(v, kFloat, type, v.size() / static_cast<std::size_t>(comps));
  }
  Json& node(Json n) {
    j["nodes"].push_back(std::move(n));
    return j["nodes"].back();
  }
  std::string gltf() const {
    Json d = j;
    if (!bin.empty())
      d["buffers"] = Json::array({{{"byteLength", bin.size()},
                                   {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return d.dump();
  }
  std::string glb() const {
    Json d = j;
    std::string b = bin;
    while (b.size() % 4) b.push_back('\0');
    if (!b.empty()) d["buffers"] = Json::array({{{"byteLength", b.size()}}});
    std::string js = d.dump();
    while (js.size() % 4) js.push_back(' ');
    std::string out;
    auto u32 = [&](std::uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
    u32(0x46546C67u);
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + js.size() + (b.empty() ? 0 : 8 + b.size())));
    u32(static_cast<std::uint32_t>(js.size()));
    u32(0x4E4F534Au);
    out += js;
    if (!b.empty()) {
      u32(static_cast<std::uint32_t>(b.size()));
      u32(0x004E4942u);
      out += b;
    }
    return out;
  }
};

Scene import(const std::string& bytes, Diagnostics& d, Axes axes = Axes::kGL, const std::string& model = {}) {
  asekit::ImportOptions opt;
  opt.axes = axes;
  opt.model_path = model;
  return asekit::import_gltf(bytes, opt, d);
}

bool has_code(const Diagnostics& d, const std::string& code) {
  for (const auto& e : d.entries())
    if (e.code == code) return true;
  return false;
}

std::string dump(const Diagnostics& d) {
  std::string s;
  for (const auto& e : d.entries()) s += asekit::format(e) + "\n";
  return s;
}

float max_diff(const Mat4& a, const Mat4& b) {
  float m = 0.f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m = std::max(m, std::abs(a[c][r] - b[c][r]));
  return m;
}

Mat4 trs(const Vec3& t, const Quat& r, const Vec3& s) {
  return glm::translate(Mat4(1.f), t) * glm::mat4_cast(r) * glm::scale(Mat4(1.f), s);
}

std::vector<Mat4> pose(const Scene& s, std::size_t clip, double t) {
  const asekit::Clip* c = clip < s.animation.clips.size() ? &s.animation.clips[clip] : nullptr;
  const auto b = asekit::anim::PoseBindings::build(s, c);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  asekit::anim::PoseJob job{&s, c, &b, t, {}, locals, worlds};
  EXPECT_TRUE(job.Run());
  return worlds;
}

// A unique folder under the system temp dir, removed by the destructor.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("asekit_gltf_import_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void write(const fs::path& p, const std::string& bytes) {
  std::string err;
  ASSERT_TRUE(asekit::write_file_atomic(p.string(), bytes, &err)) << err;
}

// One triangle mesh (positions + normals), optionally with uv.
int triangle_mesh(Doc& d) {
  const int pos = d.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  const int nor = d.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  d.j["meshes"].push_back({{"primitives", Json::array({{{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}}}})}});
  return static_cast<int>(d.j["meshes"].size() - 1);
}

}  // namespace

TEST(ImportGltf, Detection) {
  EXPECT_TRUE(asekit::looks_like_gltf("{\"asset\":{\"version\":\"2.0\"}}"));
  EXPECT_TRUE(asekit::looks_like_gltf("  \n{ \"nodes\": [], \"asset\": {} }"));
  EXPECT_TRUE(asekit::looks_like_gltf(std::string("glTF\x02\0\0\0", 8)));
  EXPECT_FALSE(asekit::looks_like_gltf("*3DSMAX_ASCIIEXPORT 200"));
  EXPECT_FALSE(asekit::looks_like_gltf("{\"foo\": 1}"));
  EXPECT_EQ(asekit::detect_model_format("{\"asset\":{}}"), asekit::ModelFormat::kGltf);
  EXPECT_STREQ(asekit::to_string(asekit::ModelFormat::kGltf), "gltf");
  EXPECT_EQ(asekit::native_axes(asekit::ModelFormat::kGltf), Axes::kGL);
}

TEST(ImportGltf, TrsMatrixAndHierarchy) {
  Doc d;
  const Quat r = glm::normalize(Quat(0.9f, 0.1f, -0.3f, 0.2f));
  d.node({{"name", "root"}, {"translation", {1, 2, 3}}, {"rotation", {r.x, r.y, r.z, r.w}}, {"scale", {1, 2, 0.5}},
          {"children", {1, 2}}});
  const Mat4 m = trs(Vec3(0.5f, 0.f, -1.f), glm::angleAxis(0.7f, Vec3(0, 1, 0)), Vec3(1.f));
  Json mj = Json::array();
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) mj.push_back(m[c][k]);
  d.node({{"name", "child"}, {"matrix", mj}});
  d.node(Json::object());  // unnamed
  Diagnostics diags("t.gltf");
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.nodes.size(), 3u);
  EXPECT_EQ(s.format, asekit::SourceFormat::kGltf);
  EXPECT_EQ(s.nodes[2].name, "node2");
  EXPECT_EQ(s.nodes[1].parent, 0);
  EXPECT_EQ(s.nodes[2].parent, 0);
  EXPECT_EQ(s.roots, std::vector<std::int32_t>{0});
  const Mat4 root = trs(Vec3(1, 2, 3), r, Vec3(1, 2, 0.5f));
  EXPECT_LT(max_diff(s.nodes[0].local, root), kTol);
  EXPECT_LT(max_diff(s.nodes[1].local, m), kTol);
  EXPECT_LT(max_diff(s.nodes[1].world, root * m), kTol);
  EXPECT_EQ(s.nodes[0].kind, asekit::NodeKind::kHelper);
  // The same file in Max axes: every matrix is the conversion of the GL one.
  Diagnostics d2;
  const Scene sm = import(d.gltf(), d2, Axes::kMax);
  EXPECT_LT(max_diff(sm.nodes[1].world,
                     asekit::convert_matrix(Axes::kMax, asekit::to_max_matrix(Axes::kGL, root * m))),
            kTol);
}

TEST(ImportGltf, TwoPrimitivesIndexedAndNot) {
  Doc d;
  const int pos = d.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3", 3);
  const int nor = d.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int idx = d.accessor(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, kUShort, "SCALAR", 6);
  const int pos2 = d.floats({5, 0, 0, 6, 0, 0, 5, 1, 0}, "VEC3", 3);
  const int nor2 = d.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  d.j["materials"] = Json::array({{{"name", "a"}}, {{"name", "b"}}});
  d.j["meshes"].push_back({{"primitives", Json::array({
      {{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}}, {"indices", idx}, {"material", 1}},
      {{"attributes", {{"POSITION", pos2}, {"NORMAL", nor2}}}},
      // Same attributes as the first: shares its vertices.
      {{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}}, {"indices", idx}, {"material", 0}}})}});
  d.node({{"name", "m"}, {"mesh", 0}});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.meshes.size(), 1u);
  const asekit::Mesh& m = s.meshes[0];
  EXPECT_EQ(m.positions.size(), 7u);
  ASSERT_EQ(m.submeshes.size(), 3u);
  EXPECT_EQ(m.submeshes[0].material, 1);
  EXPECT_EQ(m.submeshes[1].material, asekit::kNone);
  EXPECT_EQ(m.submeshes[2].material, 0);
  EXPECT_EQ(m.submeshes[0].index_count, 6u);
  EXPECT_EQ(m.submeshes[1].index_count, 3u);
  EXPECT_EQ(m.indices[m.submeshes[1].first_index], 4u);
  EXPECT_EQ(m.indices[m.submeshes[2].first_index + 5], 3u);
  EXPECT_EQ(s.nodes[0].kind, asekit::NodeKind::kMesh);
  EXPECT_EQ(s.nodes[0].mesh, 0);
}

TEST(ImportGltf, StripFanAndFlatNormals) {
  Doc d;
  const int pos = d.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
  d.j["meshes"].push_back({{"primitives", Json::array({{{"attributes", {{"POSITION", pos}}}, {"mode", 5}},
                                                       {{"attributes", {{"POSITION", pos}}}, {"mode", 6}}})}});
  d.node({{"mesh", 0}});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.meshes.size(), 1u);
  const asekit::Mesh& m = s.meshes[0];
  ASSERT_EQ(m.submeshes.size(), 2u);
  EXPECT_EQ(m.submeshes[0].index_count, 6u);  // strip: (0,1,2) (2,1,3)
  EXPECT_EQ(m.submeshes[1].index_count, 6u);  // fan: (0,1,2) (0,2,3)
  // No NORMAL: flat normals on split corners; every triangle faces +Z.
  EXPECT_EQ(m.positions.size(), 12u);
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    const Vec3 n = glm::cross(b - a, c - a);
    if (t / 3 == 3) EXPECT_LT(n.z, 0.f);  // fan (0,2,3) winds clockwise for this quad order
    else EXPECT_GT(n.z, 0.f) << t;
    EXPECT_NEAR(std::abs(m.normals[m.indices[t]].z), 1.f, kTol);
  }
  // The strip's second triangle is (v1, v3, v2) (glTF 2.0 §3.7.2.1).
  EXPECT_EQ(m.positions[m.indices[3]], Vec3(1, 0, 0));
  EXPECT_EQ(m.positions[m.indices[4]], Vec3(1, 1, 0));
  EXPECT_EQ(m.positions[m.indices[5]], Vec3(0, 1, 0));
}

TEST(ImportGltf, NormalizedTexcoordsColorsAndSparse) {
  Doc d;
  const int pos = d.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  const int nor = d.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int uv0 = d.accessor(std::vector<std::uint8_t>{0, 255, 51, 102, 255, 0, 0, 0}, kUByte, "VEC2", 3, true);
  const int uv1 = d.accessor(std::vector<std::uint16_t>{0, 65535, 13107, 26214, 65535, 0}, kUShort, "VEC2", 3, true);
  const int col = d.floats({1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC3", 3);
  d.j["meshes"].push_back({{"primitives", Json::array({{{"attributes", {{"POSITION", pos}, {"NORMAL", nor},
      {"TEXCOORD_0", uv0}, {"TEXCOORD_1", uv1}, {"COLOR_0", col}}}}})}});
  // Sparse: POSITION of vertex 2 replaced with (0, 0, 7), on top of the dense data.
  std::vector<std::uint8_t> sidx{2};
  std::vector<float> sval{0, 0, 7};
  const int iv = d.view(sidx.data(), 1), vv = d.view(sval.data(), 12);
  Json sparse_acc = d.j["accessors"][pos];
  sparse_acc["sparse"] = {{"count", 1}, {"indices", {{"bufferView", iv}, {"componentType", kUByte}}}, {"values", {{"bufferView", vv}}}};
  d.j["accessors"].push_back(sparse_acc);
  const int spos = static_cast<int>(d.j["accessors"].size() - 1);
  // A sparse accessor without bufferView: zeros except vertex 1.
  Json zero_acc = {{"componentType", kFloat}, {"count", 3}, {"type", "VEC3"},
                   {"sparse", {{"count", 1}, {"indices", {{"bufferView", iv}, {"componentType", kUByte}}}, {"values", {{"bufferView", vv}}}}}};
  d.j["accessors"].push_back(zero_acc);
  const int zpos = static_cast<int>(d.j["accessors"].size() - 1);
  d.j["meshes"].push_back({{"primitives", Json::array({{{"attributes", {{"POSITION", spos}, {"NORMAL", nor}}}}})}});
  d.j["meshes"].push_back({{"primitives", Json::array({{{"attributes", {{"POSITION", zpos}, {"NORMAL", nor}}}}})}});
  d.node({{"mesh", 0}});
  d.node({{"mesh", 1}});
  d.node({{"mesh", 2}});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.meshes.size(), 3u);
  const asekit::Mesh& m = s.meshes[0];
  ASSERT_EQ(m.uvs.size(), 2u);
  EXPECT_NEAR(m.uvs[0][0].y, 1.f, kTol);
  EXPECT_NEAR(m.uvs[0][1].x, 0.2f, kTol);
  EXPECT_NEAR(m.uvs[0][1].y, 0.4f, kTol);
  EXPECT_NEAR(m.uvs[1][1].x, 0.2f, kTol);
  EXPECT_NEAR(m.uvs[1][1].y, 0.4f, kTol);
  ASSERT_EQ(m.colors.size(), 3u);
  EXPECT_EQ(m.colors[1], Vec4(0, 1, 0, 1));  // vec3 colour → alpha 1
  EXPECT_EQ(s.meshes[1].positions[2], Vec3(0, 0, 7));
  EXPECT_EQ(s.meshes[1].positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(s.meshes[2].positions[2], Vec3(0, 0, 7));
  EXPECT_EQ(s.meshes[2].positions[1], Vec3(0, 0, 0));
  // Max axes: UV (u, 1 − v), positions converted.
  Diagnostics d2;
  const Scene sm = import(d.gltf(), d2, Axes::kMax);
  EXPECT_NEAR(sm.meshes[0].uvs[0][1].y, 0.6f, kTol);
  EXPECT_EQ(sm.meshes[1].positions[2], asekit::to_max_point(Axes::kGL, Vec3(0, 0, 7)));
}

TEST(ImportGltf, SkinU8AndU16) {
  for (const bool u16 : {false, true}) {
    Doc d;
    const int pos = d.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int nor = d.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
    int joints, weights;
    if (u16) {
      joints = d.accessor(std::vector<std::uint16_t>{0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0}, kUShort, "VEC4", 3);
      weights = d.accessor(std::vector<std::uint16_t>{65535, 0, 0, 0, 65535, 0, 0, 0, 32768, 16384, 16383, 0}, kUShort,
                           "VEC4", 3, true);
    } else {
      joints = d.accessor(std::vector<std::uint8_t>{0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}, kUByte, "VEC4", 3);
      weights = d.floats({1, 0, 0, 0, 1, 0, 0, 0, 0.25f, 0.25f, 0, 0}, "VEC4", 4);
    }
    const Mat4 ibm0(1.f), ibm1 = glm::inverse(glm::translate(Mat4(1.f), Vec3(0, 2, 0)));
    std::vector<float> ibm(32);
    std::memcpy(ibm.data(), &ibm0, 64);
    std::memcpy(ibm.data() + 16, &ibm1, 64);
    const int ibm_acc = d.accessor(ibm, kFloat, "MAT4", 2);
    d.j["meshes"].push_back({{"primitives", Json::array({{{"attributes", {{"POSITION", pos}, {"NORMAL", nor},
        {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}}}})}});
    d.node({{"name", "hip"}, {"children", {1}}});
    d.node({{"name", "knee"}, {"translation", {0, 2, 0}}});
    d.node({{"name", "skinned"}, {"mesh", 0}, {"skin", 0}, {"translation", {100, 0, 0}}});
    d.j["skins"].push_back({{"joints", {0, 1}}, {"inverseBindMatrices", ibm_acc}});
    Diagnostics diags;
    const Scene s = import(d.gltf(), diags);
    EXPECT_FALSE(diags.has_errors()) << dump(diags);
    ASSERT_EQ(s.skins.size(), 1u);
    const asekit::Skin& sk = s.skins[0];
    EXPECT_EQ(sk.joints, (std::vector<std::int32_t>{0, 1}));
    EXPECT_EQ(s.nodes[0].kind, asekit::NodeKind::kBone);
    EXPECT_EQ(s.nodes[2].kind, asekit::NodeKind::kMesh);
    EXPECT_LT(max_diff(sk.offsets[1], ibm1), kTol);
    ASSERT_EQ(sk.joint_weights.size(), 3u);
    EXPECT_NEAR(sk.joint_weights[2][0] + sk.joint_weights[2][1], 1.f, 1e-4f);
    EXPECT_EQ(sk.max_influences, u16 ? 2u : 2u);
    // At rest the skinned mesh is the mesh itself (node transform ignored).
    const auto worlds = pose(s, 99, 0.0);
    std::vector<Vec3> out(3);
    ASSERT_TRUE(asekit::anim::skin_mesh(s, sk, worlds, out));
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[v][k], s.meshes[0].positions[v][k], 1e-4f) << v;
  }
}

TEST(ImportGltf, ChannelsLinearStepCubicAgainstPoseJob) {
  Doc d;
  const Quat rest_r = glm::normalize(Quat(0.8f, 0.2f, 0.4f, -0.1f));
  d.node({{"name", "lin"}, {"translation", {1, 0, 0}}, {"children", {1}}});
  d.node({{"name", "step"}, {"rotation", {rest_r.x, rest_r.y, rest_r.z, rest_r.w}}});
  d.node({{"name", "cubic"}, {"scale", {1, 1, 1}}});
  const int t01 = d.floats({0, 1}, "SCALAR", 1);
  const int t02 = d.floats({0, 2}, "SCALAR", 1);
  const Quat q1 = glm::angleAxis(glm::half_pi<float>(), Vec3(0, 1, 0));
  const int rot = d.floats({0, 0, 0, 1, q1.x, q1.y, q1.z, q1.w}, "VEC4", 4);
  const int scl = d.floats({1, 1, 1, 1, 3, 1}, "VEC3", 3);
  const int stp = d.floats({0, 0, 0, 0, 5, 0}, "VEC3", 3);
  // CUBICSPLINE: [in, value, out] per key; key 0 value 0 out (4,0,0), key 1 value (2,0,0) in 0.
  const int cub = d.floats({0, 0, 0, 0, 0, 0, 4, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0}, "VEC3", 3);
  d.j["animations"].push_back(
      {{"name", "clip"},
       {"samplers", Json::array({{{"input", t01}, {"output", rot}},
                                 {{"input", t01}, {"output", scl}, {"interpolation", "LINEAR"}},
                                 {{"input", t01}, {"output", stp}, {"interpolation", "STEP"}},
                                 {{"input", t02}, {"output", cub}, {"interpolation", "CUBICSPLINE"}}})},
       {"channels", Json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                                 {{"sampler", 1}, {"target", {{"node", 0}, {"path", "scale"}}}},
                                 {{"sampler", 2}, {"target", {{"node", 1}, {"path", "translation"}}}},
                                 {{"sampler", 3}, {"target", {{"node", 2}, {"path", "translation"}}}}})}});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.animation.clips.size(), 1u);
  const asekit::Clip& c = s.animation.clips[0];
  EXPECT_EQ(c.name, "clip");
  EXPECT_DOUBLE_EQ(c.start_s, 0.0);
  EXPECT_DOUBLE_EQ(c.end_s, 2.0);
  auto lin_local = [&](float u) {
    const Quat q = glm::slerp(Quat(1, 0, 0, 0), q1, u);
    return trs(Vec3(1, 0, 0), q, Vec3(1, 1 + 2 * u, 1));
  };
  for (const double t : {0.0, 0.25, 0.5, 1.0, 1.5}) {
    const auto w = pose(s, 0, t);
    const float u = static_cast<float>(std::min(t, 1.0));
    EXPECT_LT(max_diff(w[0], lin_local(u)), kPoseTol) << t;
    const Vec3 step_t = t < 1.0 ? Vec3(0.f) : Vec3(0, 5, 0);
    EXPECT_LT(max_diff(w[1], lin_local(u) * trs(step_t, rest_r, Vec3(1.f))), kPoseTol) << t;
  }
  // Cubic: x(t) = h00·0 + h10·dt·4 + h01·2 + h11·dt·0 with dt = 2, u = t / 2.
  for (const double t : {0.0, 0.5, 1.0, 2.0}) {
    const double u = t / 2.0;
    const double x = (u * u * u - 2 * u * u + u) * 2.0 * 4.0 + (-2 * u * u * u + 3 * u * u) * 2.0;
    const auto w = pose(s, 0, t);
    EXPECT_NEAR(w[2][3].x, x, 1e-4) << t;
  }
}

// Rotation keys go through q_max = rotation_from_matrix(to_max_matrix(kGL,
// mat4_cast(q))): PoseJob must reproduce each node's glTF TRS matrix exactly,
// also with a single negative scale factor.
TEST(ImportGltf, AnimatedTrsReproducesNodeMatrix) {
  Doc d;
  const std::vector<std::pair<Quat, Vec3>> cases = {
      {glm::normalize(Quat(0.3f, -0.5f, 0.7f, 0.2f)), Vec3(1, 2, 0.5f)},
      {glm::angleAxis(2.5f, glm::normalize(Vec3(1, 1, 0))), Vec3(-1, 1, 1)},
      {Quat(1, 0, 0, 0), Vec3(2, 3, 4)}};
  const int times = d.floats({0, 1}, "SCALAR", 1);
  Json samplers = Json::array(), channels = Json::array();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [q, sc] = cases[i];
    d.node({{"translation", {1.f + float(i), -2, 3}}});
    const int r = d.floats({q.x, q.y, q.z, q.w, q.x, q.y, q.z, q.w}, "VEC4", 4);
    const int s = d.floats({sc.x, sc.y, sc.z, sc.x, sc.y, sc.z}, "VEC3", 3);
    samplers.push_back({{"input", times}, {"output", r}});
    samplers.push_back({{"input", times}, {"output", s}});
    channels.push_back({{"sampler", samplers.size() - 2}, {"target", {{"node", i}, {"path", "rotation"}}}});
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", i}, {"path", "scale"}}}});
  }
  d.j["animations"].push_back({{"samplers", samplers}, {"channels", channels}});
  for (const Axes axes : {Axes::kGL, Axes::kMax, Axes::kD3D}) {
    Diagnostics diags;
    const Scene s = import(d.gltf(), diags, axes);
    EXPECT_FALSE(diags.has_errors()) << dump(diags);
    const auto w = pose(s, 0, 0.5);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const Mat4 gl = trs(Vec3(1.f + float(i), -2, 3), cases[i].first, cases[i].second);
      const Mat4 want = axes == Axes::kGL ? gl : asekit::convert_matrix(axes, asekit::to_max_matrix(Axes::kGL, gl));
      EXPECT_LT(max_diff(w[i], want), kPoseTol) << i << " axes " << int(axes);
    }
  }
}

TEST(ImportGltf, MorphWeightsBecomeSnapshots) {
  Doc d;
  const int pos = d.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  const int nor = d.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int dp = d.floats({0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3", 3);
  d.j["meshes"].push_back({{"primitives", Json::array({{{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}},
                                                        {"targets", Json::array({{{"POSITION", dp}}})}}})},
                           {"weights", {0.0}}});
  d.node({{"mesh", 0}});
  const int t = d.floats({0, 1, 2}, "SCALAR", 1);
  const int w = d.floats({0, 1, 0.5f}, "SCALAR", 1);
  d.j["animations"].push_back({{"samplers", Json::array({{{"input", t}, {"output", w}}})},
                               {"channels", Json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})},
                               {"extras", {{"asekit", {{"start_s", 10.0}, {"end_s", 12.0}}}}}});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.meshes.size(), 1u);
  const auto& snaps = s.meshes[0].snapshots;
  ASSERT_EQ(snaps.size(), 3u);
  EXPECT_DOUBLE_EQ(snaps[1].time_s, 11.0);
  EXPECT_NEAR(snaps[0].positions[1].y, 0.f, kTol);
  EXPECT_NEAR(snaps[1].positions[1].y, 1.f, kTol);
  EXPECT_NEAR(snaps[2].positions[2].y, 1.5f, kTol);
  EXPECT_DOUBLE_EQ(s.animation.clips[0].start_s, 10.0);
  EXPECT_DOUBLE_EQ(s.animation.clips[0].end_s, 12.0);
}

TEST(ImportGltf, CamerasAndLights) {
  Doc d;
  d.j["cameras"] = Json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"aspectRatio", 1.5},
                                                                           {"znear", 0.5}, {"zfar", 500}}}}});
  d.j["extensions"]["KHR_lights_punctual"]["lights"] = Json::array(
      {{{"type", "spot"}, {"color", {1, 0.5, 0}}, {"intensity", 2}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.4}}}},
       {{"type", "directional"}, {"extras", {{"enabled", false}}}}});
  const Quat fix = glm::angleAxis(-glm::half_pi<float>(), Vec3(1, 0, 0));
  // 0: asekit-style camera node with its view child (folded); 2: a plain glTF camera node.
  d.node({{"name", "Cam"}, {"translation", {0, 0, 5}}, {"children", {1}}, {"extras", {{"asekit", {{"kind", "camera"}}}}}});
  d.node({{"name", "Cam.view"}, {"rotation", {fix.x, fix.y, fix.z, fix.w}}, {"camera", 0},
          {"extras", {{"asekit", {{"role", "camera"}, {"source_node", 0}}}}}});
  d.node({{"name", "plain"}, {"camera", 0}, {"rotation", {0, 0.7071068, 0, 0.7071068}}});
  d.node({{"name", "spot"}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  d.node({{"name", "sun"}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.nodes.size(), 7u);  // Cam, plain, spot, sun, then plain.view, spot.view, sun.view (Cam.view is folded)
  EXPECT_EQ(s.nodes[0].name, "Cam");
  EXPECT_EQ(s.nodes[0].kind, asekit::NodeKind::kCamera);
  ASSERT_GE(s.nodes[0].camera, 0);
  const asekit::Camera& cam = s.cameras[static_cast<std::size_t>(s.nodes[0].camera)];
  EXPECT_NEAR(cam.fov_y, 0.8f, kTol);
  EXPECT_NEAR(std::tan(cam.fov_x / 2) / std::tan(cam.fov_y / 2), 1.5f, 1e-4f);
  EXPECT_NEAR(cam.near_clip, 0.5f, kTol);
  EXPECT_NEAR(cam.far_clip, 500.f, kTol);
  // The plain node's view child looks down the glTF node's −Z.
  const std::int32_t pv = s.find_node("plain.view");
  ASSERT_GE(pv, 0);
  EXPECT_EQ(s.nodes[static_cast<std::size_t>(pv)].parent, 1);
  const Vec3 dir = asekit::anim::view_direction(s.nodes[static_cast<std::size_t>(pv)].world, Axes::kGL);
  const Vec3 want = glm::mat3(s.nodes[1].world) * Vec3(0, 0, -1);
  EXPECT_LT(glm::length(dir - want), 1e-4f);
  // asekit's own camera node: its view is the node's converted −Z (Max −Z ⇒ GL −Y).
  const Vec3 cam_dir = asekit::anim::view_direction(s.nodes[0].world, Axes::kGL);
  EXPECT_LT(glm::length(cam_dir - Vec3(0, -1, 0)), 1e-4f);
  const std::int32_t sv = s.find_node("spot.view");
  ASSERT_GE(sv, 0);
  const asekit::Light& spot = s.lights[static_cast<std::size_t>(s.nodes[static_cast<std::size_t>(sv)].light)];
  EXPECT_EQ(spot.type, asekit::LightType::kSpot);
  EXPECT_NEAR(spot.hotspot, 0.4f, kTol);
  EXPECT_NEAR(spot.falloff, 0.8f, kTol);
  EXPECT_NEAR(spot.intensity, 2.f, kTol);
  EXPECT_EQ(spot.color, Vec3(1, 0.5f, 0));
  const asekit::Light& sun = s.lights[1];
  EXPECT_EQ(sun.type, asekit::LightType::kDirectional);
  EXPECT_FALSE(sun.enabled);
}

TEST(ImportGltf, MaterialsTexturesAndEmbeddedImage) {
  Doc d;
  const std::string png("\x89PNG\r\n\x1a\nfake", 12);
  d.j["images"] = Json::array({{{"uri", "data:image/png;base64," + base64(png)}},
                               {{"bufferView", d.view(png.data(), png.size())}, {"mimeType", "image/png"}}});
  d.j["textures"] = Json::array({{{"source", 0}}, {{"source", 1}}});
  d.j["materials"] = Json::array(
      {{{"name", "m"},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", {0.5, 0.25, 1, 0.5}},
          {"roughnessFactor", 0.3},
          {"baseColorTexture",
           {{"index", 0},
            {"extensions", {{"KHR_texture_transform", {{"offset", {0.1, 0.2}}, {"scale", {2, 3}}, {"rotation", 0.5}}}}}}}}},
        {"normalTexture", {{"index", 1}}},
        {"emissiveFactor", {0.1, 0.2, 0.3}},
        {"doubleSided", true},
        {"extensions", {{"KHR_materials_specular", {{"specularFactor", 0.6}, {"specularColorFactor", {1, 0, 0}}}}}}},
       Json::object()});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.materials.size(), 2u);
  const asekit::Material& m = s.materials[0];
  EXPECT_EQ(m.name, "m");
  EXPECT_EQ(m.diffuse, Vec3(0.5f, 0.25f, 1.f));
  EXPECT_NEAR(m.opacity, 0.5f, kTol);
  EXPECT_NEAR(m.shine, 0.7f, kTol);
  EXPECT_NEAR(m.shine_strength, 0.6f, kTol);
  EXPECT_EQ(m.specular, Vec3(1, 0, 0));
  EXPECT_EQ(m.emissive, Vec3(0.1f, 0.2f, 0.3f));
  EXPECT_TRUE(m.two_sided);
  ASSERT_EQ(m.maps.size(), 2u);
  EXPECT_EQ(m.maps[0].kind, asekit::MapKind::kDiffuse);
  EXPECT_EQ(m.maps[0].path, "embedded:0");
  EXPECT_EQ(m.maps[0].embedded, png);
  EXPECT_EQ(m.maps[0].mime, "image/png");
  EXPECT_NEAR(m.maps[0].offset.x, 0.1f, kTol);
  EXPECT_NEAR(m.maps[0].offset.y, 0.2f, kTol);
  EXPECT_EQ(m.maps[0].tiling, Vec2(2, 3));
  EXPECT_NEAR(m.maps[0].angle, 0.5f, kTol);
  EXPECT_EQ(m.maps[1].kind, asekit::MapKind::kBump);
  EXPECT_EQ(m.maps[1].path, "embedded:1");
  EXPECT_EQ(m.maps[1].embedded, png);
  // Defaults of a bare material: white, opaque, rough (shine 0), single-sided.
  EXPECT_EQ(s.materials[1].diffuse, Vec3(1.f));
  EXPECT_EQ(s.materials[1].shine, 0.f);
  EXPECT_EQ(s.materials[1].name, "material1");
}

TEST(ImportGltf, GlbContainer) {
  Doc d;
  triangle_mesh(d);
  d.node({{"name", "tri"}, {"mesh", 0}});
  Diagnostics diags;
  const Scene s = import(d.glb(), diags);
  EXPECT_FALSE(diags.has_errors()) << dump(diags);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(s.nodes[0].name, "tri");
}

TEST(ImportGltf, ExternalBufferAndImageRefusals) {
  TempDir dir;
  fs::create_directories(dir.path / "model");
  Doc d;
  triangle_mesh(d);
  d.node({{"mesh", 0}});
  d.j["images"] = Json::array({{{"uri", "tex%20a.png"}}, {{"uri", "../secret.png"}}, {{"uri", "/etc/passwd"}}});
  d.j["textures"] = Json::array({{{"source", 0}}, {{"source", 1}}, {{"source", 2}}});
  d.j["materials"] = Json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                                  {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}},
                                  {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 2}}}}}}});
  Json j = d.j;
  j["buffers"] = Json::array({{{"byteLength", d.bin.size()}, {"uri", "mesh%20data.bin"}}});
  write(dir.path / "model" / "mesh data.bin", d.bin);
  write(dir.path / "model" / "tex a.png", "png");
  write(dir.path / "secret.png", "png");
  const std::string model = (dir.path / "model" / "m.gltf").string();
  write(model, j.dump());
  {
    asekit::Scene s;
    Diagnostics diags;
    asekit::ImportOptions opt;
    opt.axes = Axes::kGL;
    ASSERT_TRUE(asekit::load_gltf_file(model, opt, s, diags));
    EXPECT_FALSE(diags.has_errors()) << dump(diags);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].positions[2], Vec3(0, 1, 0));
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(fs::path(s.materials[0].maps[0].resolved).filename(), "tex a.png");
    EXPECT_TRUE(s.materials[1].maps[0].resolved.empty());
    EXPECT_TRUE(s.materials[2].maps[0].resolved.empty());
    EXPECT_TRUE(has_code(diags, "gltf.uri-refused"));
    // The format detector dispatches to the importer too.
    asekit::Scene s2;
    Diagnostics d2;
    asekit::ModelFormat f{};
    ASSERT_TRUE(asekit::load_model_file(model, opt, s2, d2, asekit::ModelFormat::kUnknown, &f));
    EXPECT_EQ(f, asekit::ModelFormat::kGltf);
    EXPECT_EQ(s2.meshes.size(), 1u);
  }
  for (const char* bad : {"../model/mesh%20data.bin", "/etc/passwd", "C:/x.bin", "http://example.com/x.bin", "%2e%2e/x.bin", "a%zz"}) {
    Json jb = d.j;
    jb["buffers"] = Json::array({{{"byteLength", d.bin.size()}, {"uri", bad}}});
    Diagnostics diags;
    const Scene s = import(jb.dump(), diags, Axes::kGL, model);
    EXPECT_TRUE(has_code(diags, "gltf.uri-refused")) << bad << "\n" << dump(diags);
    EXPECT_TRUE(s.meshes.empty()) << bad;
  }
}

// Images and buffers go through the one containment check: a symlink (file or
// folder) leading out is refused, and without the model's path neither is read
// from the working folder (images used to resolve against ".").
TEST(ImportGltf, SymlinksAndUnknownModelPathRefuseAlike) {
  TempDir dir;
  fs::create_directories(dir.path / "model");
  fs::create_directories(dir.path / "outside");
  Doc d;
  triangle_mesh(d);
  d.node({{"mesh", 0}});
  write(dir.path / "outside" / "mesh.bin", d.bin);
  write(dir.path / "outside" / "secret.png", "png");
  write(dir.path / "model" / "tex.png", "png");
  fs::create_symlink(dir.path / "outside" / "mesh.bin", dir.path / "model" / "mesh.bin");
  fs::create_symlink(dir.path / "outside" / "secret.png", dir.path / "model" / "secret.png");
  fs::create_directory_symlink(dir.path / "outside", dir.path / "model" / "out");
  Json j = d.j;
  j["images"] = Json::array({{{"uri", "secret.png"}}, {{"uri", "out/secret.png"}}, {{"uri", "tex.png"}}});
  j["textures"] = Json::array({{{"source", 0}}, {{"source", 1}}, {{"source", 2}}});
  j["materials"] = Json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                                {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}},
                                {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 2}}}}}}});
  for (const char* uri : {"mesh.bin", "out/mesh.bin"}) {
    j["buffers"] = Json::array({{{"byteLength", d.bin.size()}, {"uri", uri}}});
    Diagnostics diags;
    const Scene s = import(j.dump(), diags, Axes::kGL, (dir.path / "model" / "m.gltf").string());
    EXPECT_TRUE(has_code(diags, "gltf.uri-refused")) << uri << "\n" << dump(diags);
    EXPECT_TRUE(s.meshes.empty()) << uri;
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_TRUE(s.materials[0].maps[0].resolved.empty());
    EXPECT_TRUE(s.materials[1].maps[0].resolved.empty());
    EXPECT_EQ(fs::path(s.materials[2].maps[0].resolved).filename(), "tex.png");
    EXPECT_TRUE(has_code(diags, "scene.texture-outside")) << dump(diags);
  }
  // From memory, run inside the model's folder: nothing is read from ".".
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path / "model");
  Diagnostics diags;
  const Scene s = import(j.dump(), diags, Axes::kGL, {});
  fs::current_path(cwd);
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_TRUE(s.materials[2].maps[0].resolved.empty()) << s.materials[2].maps[0].resolved;
  EXPECT_TRUE(has_code(diags, "gltf.external")) << dump(diags);
}

// ---- malformed input: diagnostics, never a crash -----------------------------

TEST(ImportGltfMalformed, TruncatedGlbAtEveryOffset) {
  Doc d;
  triangle_mesh(d);
  d.node({{"mesh", 0}});
  const std::string glb = d.glb();
  for (std::size_t n = 0; n < glb.size(); ++n) {
    Diagnostics diags;
    (void)import(glb.substr(0, n), diags);
    EXPECT_TRUE(diags.has_errors()) << n;
  }
}

TEST(ImportGltfMalformed, WrongChunkLengths) {
  Doc d;
  triangle_mesh(d);
  d.node({{"mesh", 0}});
  const std::string glb = d.glb();
  for (const std::uint32_t len : {0u, 3u, 0x7FFFFFFFu, 0xFFFFFFFFu}) {
    std::string b = glb;
    std::memcpy(&b[12], &len, 4);
    Diagnostics diags;
    (void)import(b, diags);
    EXPECT_TRUE(diags.has_errors()) << len;
  }
  std::string b = glb;
  const std::uint32_t huge = 0xFFFFFFF0u;
  std::uint32_t json_len = 0;
  std::memcpy(&json_len, &b[12], 4);
  std::memcpy(&b[20 + json_len], &huge, 4);  // BIN chunk length
  Diagnostics diags;
  const Scene s = import(b, diags);
  EXPECT_TRUE(has_code(diags, "gltf.glb-chunk")) << dump(diags);
  EXPECT_TRUE(s.meshes.empty());
}

TEST(ImportGltfMalformed, AccessorsPastTheirBytes) {
  Doc d;
  triangle_mesh(d);
  d.node({{"mesh", 0}});
  const auto run = [&](auto edit, const char* code) {
    Doc e = d;
    edit(e.j);
    Diagnostics diags;
    const Scene s = import(e.gltf(), diags);
    EXPECT_TRUE(has_code(diags, code)) << code << "\n" << dump(diags);
    EXPECT_TRUE(s.meshes.empty()) << code;
  };
  run([](Json& j) { j["accessors"][0]["count"] = 4; }, "gltf.accessor-range");
  run([](Json& j) { j["accessors"][0]["count"] = 4000000000ull; }, "gltf.accessor");
  run([](Json& j) { j["accessors"][0]["count"] = 1ull << 40; }, "gltf.accessor");
  run([](Json& j) { j["accessors"][0]["byteOffset"] = 1ull << 62; }, "gltf.accessor-range");
  run([](Json& j) { j["bufferViews"][0]["byteLength"] = 1ull << 62; }, "gltf.view-range");
  run([](Json& j) { j["bufferViews"][0]["byteOffset"] = 0xFFFFFFFFFFFFFFF0ull; }, "gltf.view-range");
  run([](Json& j) { j["bufferViews"][0]["byteStride"] = 4; }, "gltf.stride");
  run([](Json& j) { j["accessors"][0]["componentType"] = 5124; }, "gltf.accessor");
  run([](Json& j) { j["accessors"][0]["type"] = "VEC7"; }, "gltf.accessor");
  run([](Json& j) { j["accessors"][0]["bufferView"] = 99; }, "gltf.index");
  run([](Json& j) { j["accessors"][0].erase("bufferView"); j["accessors"][0]["count"] = 3000000000ull; },
      "gltf.accessor");
  // A no-bufferView accessor whose zeros would exceed the budget.
  run([](Json& j) { j["accessors"][0].erase("bufferView"); j["accessors"][0]["count"] = 2000000000ull; },
      "gltf.budget");
  run([](Json& j) {
        j["accessors"][0]["sparse"] = {{"count", 1000000}, {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                       {"values", {{"bufferView", 0}}}};
      },
      "gltf.sparse");
  run([](Json& j) {
        j["accessors"][0]["sparse"] = {{"count", 2}, {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                       {"values", {{"bufferView", 0}}}};
      },
      "gltf.sparse");  // indices 0, 0: not increasing
}

TEST(ImportGltfMalformed, HierarchyCyclesAndTwoParents) {
  Doc d;
  d.node({{"name", "a"}, {"children", {1}}});
  d.node({{"name", "b"}, {"children", {2}}});
  d.node({{"name", "c"}, {"children", {0, 3, 3, 99, -1, "x"}}});  // cycle, self ok? 3 twice
  d.node({{"name", "d"}, {"children", {3}}});                       // self
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_TRUE(has_code(diags, "gltf.cycle")) << dump(diags);
  EXPECT_TRUE(has_code(diags, "gltf.two-parents")) << dump(diags);
  EXPECT_TRUE(has_code(diags, "gltf.index")) << dump(diags);
  ASSERT_EQ(s.nodes.size(), 4u);
  EXPECT_EQ(s.nodes[0].parent, asekit::kNone);
  EXPECT_EQ(s.nodes[2].parent, 1);
  EXPECT_EQ(s.nodes[3].parent, 2);
  EXPECT_EQ(s.order.size(), 4u);
  // A long chain: no recursion anywhere.
  Doc chain;
  for (int i = 0; i < 20000; ++i) chain.node({{"children", {i + 1}}});
  chain.node(Json::object());
  Diagnostics d2;
  const Scene sc = import(chain.gltf(), d2);
  EXPECT_FALSE(d2.has_errors());
  EXPECT_EQ(sc.order.size(), 20001u);
  EXPECT_EQ(sc.nodes.back().parent, 19999);
}

TEST(ImportGltfMalformed, BadBase64AndDataUris) {
  Doc d;
  triangle_mesh(d);
  d.node({{"mesh", 0}});
  for (const std::string uri : {"data:application/octet-stream;base64,AAA*", "data:application/octet-stream;base64,A",
                                "data:application/octet-stream;base64,AA=A", "data:application/octet-stream,plain",
                                "data:;base64,AA AA"}) {
    Json j = d.j;
    j["buffers"] = Json::array({{{"byteLength", 36}, {"uri", uri}}});
    Diagnostics diags;
    const Scene s = import(j.dump(), diags);
    EXPECT_TRUE(diags.has_errors()) << uri;
    EXPECT_TRUE(s.meshes.empty()) << uri;
  }
}

TEST(ImportGltfMalformed, JsonSyntaxAndDepth) {
  {
    Diagnostics diags("bad.gltf");
    (void)import("{\n  \"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [ x ]\n}", diags);
    ASSERT_TRUE(has_code(diags, "gltf.json")) << dump(diags);
    EXPECT_EQ(diags.entries()[0].line, 3u);
    EXPECT_EQ(diags.entries()[0].column, 14u);
  }
  {
    std::string deep = "{\"asset\":{\"version\":\"2.0\"},\"extras\":";
    deep += std::string(200000, '[');
    deep += std::string(200000, ']');
    deep += "}";
    Diagnostics diags;
    (void)import(deep, diags);
    EXPECT_TRUE(has_code(diags, "gltf.json-depth")) << dump(diags);
  }
  for (const char* s : {"", "{", "[]", "{\"asset\": 5}", "{\"asset\":{},\"nodes\":5,\"meshes\":{},\"accessors\":\"x\"}",
                        "{\"asset\":{},\"nodes\":[5,null,{\"mesh\":-1,\"children\":{}}],\"scenes\":[{\"nodes\":[0]}]}",
                        "{\"asset\":{},\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":0}}],\"samplers\":[{}]}]}",
                        "\xEF\xBB\xBF{\"asset\":{\"version\":\"3.0\"}}"}) {
    Diagnostics diags;
    (void)import(s, diags);
    EXPECT_TRUE(diags.has_errors() || diags.warning_count() > 0) << s;
  }
}

TEST(ImportGltfMalformed, BadAnimationData) {
  Doc d;
  d.node({{"name", "n"}});
  const int t = d.floats({1, 0}, "SCALAR", 1);  // decreasing
  const int v = d.floats({0, 0, 0, 1, 1, 1}, "VEC3", 3);
  const int t3 = d.floats({0, 1, 2}, "SCALAR", 1);
  d.j["animations"].push_back({{"samplers", Json::array({{{"input", t}, {"output", v}}, {{"input", t3}, {"output", v}},
                                                         {{"input", t3}, {"output", v}, {"interpolation", "CUBICSPLINE"}}})},
                               {"channels", Json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}},
                                                         {{"sampler", 1}, {"target", {{"node", 0}, {"path", "translation"}}}},
                                                         {{"sampler", 2}, {"target", {{"node", 0}, {"path", "scale"}}}},
                                                         {{"sampler", 1}, {"target", {{"node", 0}, {"path", "weights"}}}},
                                                         {{"sampler", 7}, {"target", {{"node", 0}, {"path", "scale"}}}}})}});
  Diagnostics diags;
  const Scene s = import(d.gltf(), diags);
  EXPECT_TRUE(diags.has_errors());
  ASSERT_EQ(s.animation.clips.size(), 1u);
  EXPECT_TRUE(s.animation.clips[0].tracks.empty());
}

// tests/fixtures/gltf/features.{gltf,glb} (also the fuzzer's seeds): one file
// with most features at once, as text with data: URIs and as GLB.
TEST(ImportGltf, FeatureFixtures) {
  for (const char* name : {"gltf/features.gltf", "gltf/features.glb"}) {
    SCOPED_TRACE(name);
    Scene s;
    Diagnostics diags;
    asekit::ImportOptions opt;
    opt.axes = Axes::kGL;
    ASSERT_TRUE(asekit::load_model_file(std::string(ASEKIT_FIXTURES_DIR) + "/" + name, opt, s, diags));
    EXPECT_FALSE(diags.has_errors()) << dump(diags);
    ASSERT_EQ(s.nodes.size(), 5u);  // hip, knee, skinned, morph, morph.view (the camera child is folded into knee)
    EXPECT_EQ(s.nodes[1].camera, 0);
    EXPECT_EQ(s.nodes[0].kind, asekit::NodeKind::kBone);
    ASSERT_EQ(s.skins.size(), 1u);
    EXPECT_EQ(s.meshes[static_cast<std::size_t>(s.nodes[3].mesh)].snapshots.size(), 3u);
    EXPECT_GE(s.nodes[3].shape, 0);
    EXPECT_EQ(s.time.last_frame, 30);
    ASSERT_EQ(s.animation.clips.size(), 1u);
    EXPECT_EQ(s.animation.clips[0].name, "move");
    EXPECT_FALSE(s.materials[0].maps.empty());
    EXPECT_FALSE(s.materials[0].maps[0].embedded.empty());
    // The cubic translation of hip at t = 0.5 is the middle key's value (0, 1, 0).
    const auto w = pose(s, 0, 0.5);
    EXPECT_NEAR(w[0][3].y, 1.f, 1e-5f);
  }
}

// Every glTF fixture (handwritten ones and asekit exports, also fuzz seeds)
// reads without an error.
TEST(ImportGltf, EveryFixtureReads) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(std::string(ASEKIT_FIXTURES_DIR) + "/gltf")) {
    SCOPED_TRACE(e.path().string());
    Scene s;
    Diagnostics diags;
    asekit::ImportOptions opt;
    opt.axes_from_format = true;
    asekit::ModelFormat f{};
    ASSERT_TRUE(asekit::load_model_file(e.path().string(), opt, s, diags, asekit::ModelFormat::kUnknown, &f));
    EXPECT_EQ(f, asekit::ModelFormat::kGltf);
    EXPECT_EQ(s.axes, Axes::kGL);
    EXPECT_FALSE(diags.has_errors()) << dump(diags);
    EXPECT_FALSE(s.nodes.empty());
    ++n;
  }
  EXPECT_GE(n, 4u);
}
