// Scene → glTF 2.0. The Scene is already in glTF's axes (kGL), so this file
// only re-packs data; the few places where glTF's rules differ from asekit's
// (camera view axis, mirrored winding, skinned mesh nodes) are commented where
// they are handled. Mapping and tolerances: docs/gltf.md.
#include "asekit/gltf/export.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <tuple>

#include "asekit/anim/pose.h"
#include "asekit/anim/sampling.h"
#include "asekit/core/diagnostics.h"
#include "asekit/core/text.h"

namespace asekit::gltf {

namespace {

using Json = nlohmann::ordered_json;

constexpr int kFloat = 5126, kUByte = 5121, kUShort = 5123, kUInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
// The animation sample budget (node samples for the whole export): at least
// this many, else this many per key of the input.
constexpr std::size_t kMinSampleBudget = std::size_t{1} << 20;
constexpr std::size_t kSamplesPerKey = 256;
// GLB stores its lengths as 32-bit (glTF 2.0 "GLB File Format Specification").
constexpr std::size_t kMaxGlbBytes = 0xFFFFFFFFu;

// Below this a local's upper 3x3 is taken as exactly T·R·S (shear-free).
constexpr float kTrsResidual = 1e-4f;

// Floats as JSON numbers that print as the shortest decimal of the float, not
// of the double it widens to.
double num(float v) {
  if (!std::isfinite(v)) return 0.0;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}

Json vec(std::initializer_list<float> v) {
  Json a = Json::array();
  for (float f : v) a.push_back(num(f));
  return a;
}

bool finite3(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A colour channel / factor as glTF allows it: in [0, 1], `fallback` when not finite.
float unit(float v, float fallback = 0.f) { return std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : fallback; }

// A plain material of one colour, no metal (wire-colour stand-ins, shape lines).
Json colour_material(const std::string& name, const Vec3& c, float fallback) {
  return {{"name", name},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", vec({unit(c.r, fallback), unit(c.g, fallback), unit(c.b, fallback), 1.f})},
            {"metallicFactor", 0.0},
            {"roughnessFactor", 1.0}}}};
}

// A local (glm column-vector) matrix as glTF TRS: T·R·S with unit R; a
// negative determinant becomes a negative scale on all three axes so that R
// stays a proper rotation (glTF allows negative scale).
struct Trs {
  Vec3 t{0.f};
  Quat r{1.f, 0.f, 0.f, 0.f};
  Vec3 s{1.f};
  float residual = 0.f;
};

Trs decompose_trs(const Mat4& m) {
  Trs out;
  out.t = Vec3(m[3]);
  const glm::mat3 a(m);
  const float sign = glm::determinant(a) < 0.f ? -1.f : 1.f;
  Vec3 axis[3];
  bool ok[3];
  int good = 0;
  for (int i = 0; i < 3; ++i) {
    const float len = glm::length(a[i]);
    ok[i] = len > 1e-12f && std::isfinite(len);
    out.s[i] = ok[i] ? sign * len : 0.f;
    if (ok[i]) axis[i] = a[i] / out.s[i], ++good;
  }
  // Degenerate locals (a zero axis: scene.x's "Camera") are still TRS with a
  // zero scale; the missing axes of the rotation are completed to a proper
  // orthonormal basis, as the validator's own decomposition expects.
  if (good == 3) {
    // Gram–Schmidt absorbs the file's rounding.
    axis[0] = glm::normalize(axis[0]);
    axis[1] = glm::normalize(axis[1] - glm::dot(axis[1], axis[0]) * axis[0]);
    axis[2] = glm::cross(axis[0], axis[1]);
  } else if (good == 2) {
    const int miss = !ok[0] ? 0 : !ok[1] ? 1 : 2;
    const int i = (miss + 1) % 3, j = (miss + 2) % 3;
    axis[i] = glm::normalize(axis[i]);
    axis[j] = glm::normalize(axis[j] - glm::dot(axis[j], axis[i]) * axis[i]);
    axis[miss] = glm::cross(axis[i], axis[j]);
  } else if (good == 1) {
    const int i = ok[0] ? 0 : ok[1] ? 1 : 2, j = (i + 1) % 3, k = (i + 2) % 3;
    axis[i] = glm::normalize(axis[i]);
    const Vec3 helper = std::abs(axis[i].x) < 0.9f ? Vec3(1.f, 0.f, 0.f) : Vec3(0.f, 1.f, 0.f);
    axis[j] = glm::normalize(glm::cross(helper, axis[i]));
    axis[k] = glm::cross(axis[i], axis[j]);
  } else {
    axis[0] = Vec3(1.f, 0.f, 0.f), axis[1] = Vec3(0.f, 1.f, 0.f), axis[2] = Vec3(0.f, 0.f, 1.f);
  }
  out.r = glm::normalize(glm::quat_cast(glm::mat3(axis[0], axis[1], axis[2])));
  if (!std::isfinite(out.r.w) || !std::isfinite(out.r.x) || !std::isfinite(out.r.y) || !std::isfinite(out.r.z))
    out.r = Quat(1.f, 0.f, 0.f, 0.f);
  const glm::mat3 back = glm::mat3_cast(out.r) * glm::mat3(out.s.x, 0.f, 0.f, 0.f, out.s.y, 0.f, 0.f, 0.f, out.s.z);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      const float d = std::abs(back[c][r] - a[c][r]);
      out.residual = std::max(out.residual, std::isfinite(d) ? d : 1e30f);
    }
  if (!finite3(out.t)) out.t = Vec3(0.f);
  return out;
}

// A local as the stretch chain's parts: local = T · R · V · diag(s) · Vᵀ
// (core/math.h polar_decompose), V the frame closest to `prefer`.
struct Chain {
  Vec3 t{0.f};
  Quat r{1.f, 0.f, 0.f, 0.f}, v{1.f, 0.f, 0.f, 0.f};
  Vec3 s{1.f};
};
Chain decompose_chain(const Mat4& m, const Quat& prefer) {
  Chain c;
  c.t = finite3(Vec3(m[3])) ? Vec3(m[3]) : Vec3(0.f);
  const Polar p = polar_decompose(glm::mat3(m), glm::mat3_cast(prefer));
  c.r = glm::normalize(glm::quat_cast(p.rotation));
  c.v = glm::normalize(glm::quat_cast(p.axes));
  if (glm::dot(c.v, prefer) < 0.f) c.v = -c.v;
  c.s = p.scale;
  return c;
}

class Builder {
 public:
  Builder(const Scene& s, const ExportOptions& o) : scene_(s), opt_(o) {}
  ExportResult run();

 private:
  // Binary buffer.
  int add_view(const void* data, std::size_t size, int target) {
    while (bin_.size() % 4 != 0) bin_.push_back('\0');
    Json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
    if (target != 0) v["target"] = target;
    bin_.append(static_cast<const char*>(data), size);
    views_.push_back(std::move(v));
    return static_cast<int>(views_.size() - 1);
  }
  int add_accessor(int view, int component, std::size_t count, const char* type, Json min = {}, Json max = {},
                   bool normalized = false) {
    Json a = {{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}};
    if (normalized) a["normalized"] = true;
    if (!min.is_null()) a["min"] = std::move(min);
    if (!max.is_null()) a["max"] = std::move(max);
    accessors_.push_back(std::move(a));
    return static_cast<int>(accessors_.size() - 1);
  }
  int vec3_accessor(std::span<const Vec3> v, int target, bool with_bounds) {
    const int view = add_view(v.data(), v.size_bytes(), target);
    if (!with_bounds) return add_accessor(view, kFloat, v.size(), "VEC3");
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const Vec3& p : v) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    return add_accessor(view, kFloat, v.size(), "VEC3", vec({lo.x, lo.y, lo.z}), vec({hi.x, hi.y, hi.z}));
  }

  void warn(std::string w) {
    if (warned_.insert(w).second) result_.warnings.push_back(std::move(w));
  }

  // ExportOptions' extra keys: the members of `text` (a JSON object) added to
  // target's extras; asekit's own "asekit" key is never replaced.
  void add_extras(Json& target, const std::string& text) {
    if (text.empty()) return;
    Json add = Json::parse(text, nullptr, false);
    if (!add.is_object()) {
      warn("extras that are not a JSON object were dropped");
      return;
    }
    Json& extras = target["extras"];
    for (auto it = add.begin(); it != add.end(); ++it)
      if (it.key() != "asekit") extras[it.key()] = std::move(it.value());
  }

  int material(std::int32_t index);
  int texture(const TextureMap& map);
  Json texture_info(int texture, const TextureMap& map, const std::string& material_name);
  int shape_mesh(std::int32_t shape_index, const Node& node);
  int mesh(std::int32_t mesh_index, bool flip, bool skinned, const Mat4* bake = nullptr, int bake_key = -1,
           std::int32_t wire_node = kNone);
  int wire_material(std::int32_t node);
  void cameras_and_lights();
  void skins();
  int skeleton_root(std::int32_t root);
  Mat4 rest_rebind(const Skin& sk) const;
  void animations();
  void settings_channels(const Clip& clip, const std::vector<double>& times, const std::function<int()>& input,
                         Json& samplers, Json& channels);
  Json node_json(std::int32_t i);
  bool needs_chain(std::int32_t i);

  const Scene& scene_;
  const ExportOptions& opt_;
  ExportResult result_;
  std::set<std::string> warned_;
  std::string bin_;
  Json views_ = Json::array(), accessors_ = Json::array(), meshes_ = Json::array(), materials_ = Json::array(),
       textures_ = Json::array(), images_ = Json::array(), nodes_ = Json::array(), cameras_ = Json::array(),
       lights_ = Json::array(), skins_ = Json::array(), animations_ = Json::array();
  std::vector<int> roots_;
  std::map<std::int32_t, int> material_of_;
  std::map<std::string, int> texture_of_;
  std::map<std::int32_t, int> camera_of_node_, light_of_node_;  // Scene node → glTF camera / light
  std::map<std::int32_t, int> shape_bake_;  // Scene shape → glTF mesh (−1: nothing drawable)
  std::map<std::tuple<std::int32_t, bool, bool, int, std::int32_t>, int> mesh_of_;
  std::map<std::int32_t, int> wire_material_of_;  // Scene node → its wire-colour material
  std::map<std::int32_t, int> skeleton_root_of_;  // Scene root node → the identity root added above it
  std::set<std::string> extensions_;
  std::vector<int> morph_node_;     // per Scene mesh: glTF node that shows its morph targets, −1
  std::vector<int> morph_targets_;  // per Scene mesh: morph target count
  std::vector<std::vector<int>> children_;  // per Scene node
  // Nodes with a stretch axis (or shear) TRS cannot hold, static or animated:
  // the node keeps T·R, a child ".stretch" (role "stretch") carries V·S and
  // its child ".unstretch" (role "unstretch") Vᵀ, with the mesh, children and
  // joint references; their glTF indices (−1: no chain). docs/gltf.md
  // "Stretch axes".
  std::vector<int> stretch_mid_, stretch_tip_;
  std::vector<Json> chain_nodes_;
  int tip(std::int32_t i) const {
    return i >= 0 && static_cast<std::size_t>(i) < stretch_tip_.size() && stretch_tip_[static_cast<std::size_t>(i)] >= 0
               ? stretch_tip_[static_cast<std::size_t>(i)]
               : i;
  }
};

// ---- materials -----------------------------------------------------------

// Max / D3D material → metallic-roughness (docs/gltf.md "Materials").
int Builder::material(std::int32_t index) {
  if (index < 0 || static_cast<std::size_t>(index) >= scene_.materials.size()) return -1;
  if (auto it = material_of_.find(index); it != material_of_.end()) return it->second;
  const Material& m = scene_.materials[static_cast<std::size_t>(index)];
  const float alpha = unit(m.opacity);
  Json pbr = {{"baseColorFactor", vec({unit(m.diffuse.r), unit(m.diffuse.g), unit(m.diffuse.b), alpha})},
              {"metallicFactor", 0.0}};
  // Glossiness (shine) only matters when the highlight is visible at all.
  const float level = unit(m.shine_strength);
  const bool has_specular = level > 0.f && (m.specular.r + m.specular.g + m.specular.b) > 0.f;
  const float roughness = has_specular ? std::clamp(1.f - unit(m.shine), 0.f, 1.f) : 1.f;
  pbr["roughnessFactor"] = num(roughness);
  Json out = {{"name", m.name}};
  Json ext = Json::object();
  for (const TextureMap& map : m.maps) {
    if (map.resolved.empty() && map.embedded.empty()) continue;
    if (map.kind == "diffuse" && !pbr.contains("baseColorTexture")) {
      const int t = texture(map);
      if (t >= 0) pbr["baseColorTexture"] = texture_info(t, map, m.name);
    } else {
      warn("material \"" + printable(m.name) + "\": " + map.kind + " map not exported (no glTF core equivalent)");
    }
  }
  out["pbrMetallicRoughness"] = std::move(pbr);
  Vec3 emissive = m.emissive;
  if (emissive == Vec3(0.f) && m.self_illum > 0.f) emissive = m.diffuse * unit(m.self_illum);
  if (emissive != Vec3(0.f))
    out["emissiveFactor"] = vec({unit(emissive.r), unit(emissive.g), unit(emissive.b)});
  if (alpha < 1.f) out["alphaMode"] = "BLEND";
  if (m.two_sided) out["doubleSided"] = true;
  // KHR_materials_specular keeps the coloured specular of Max / D3D, which the
  // core model (a fixed dielectric F0 of 0.04) cannot express.
  if (has_specular) {
    ext["KHR_materials_specular"] = {
        {"specularFactor", num(level)},
        {"specularColorFactor", vec({unit(m.specular.r), unit(m.specular.g), unit(m.specular.b)})}};
    extensions_.insert("KHR_materials_specular");
  }
  if (!ext.empty()) out["extensions"] = std::move(ext);
  // The source material as asekit holds it, so asekit's importer gets the
  // same material back (the PBR factors above are approximations).
  const auto v3 = [](const Vec3& c) { return vec({c.r, c.g, c.b}); };
  out["extras"] = {{"asekit",
                    {{"class", m.material_class},
                     {"ambient", v3(m.ambient)},
                     {"diffuse", v3(m.diffuse)},
                     {"specular", v3(m.specular)},
                     {"emissive", v3(m.emissive)},
                     {"shine", num(m.shine)},
                     {"shine_strength", num(m.shine_strength)},
                     {"self_illum", num(m.self_illum)},
                     {"opacity", num(m.opacity)}}}};
  materials_.push_back(std::move(out));
  const int k = static_cast<int>(materials_.size() - 1);
  material_of_[index] = k;
  return k;
}

// A texture reference with asekit's UV transform (the renderer samples at
// uv · tiling + offset, in Scene UVs) as KHR_texture_transform, which applies
// offset + rotation · (scale · uv): the same map with rotation 0.
Json Builder::texture_info(int texture, const TextureMap& map, const std::string& material_name) {
  Json info = {{"index", texture}};
  const bool finite = std::isfinite(map.offset.x) && std::isfinite(map.offset.y) && std::isfinite(map.tiling.x) &&
                      std::isfinite(map.tiling.y);
  if (finite && (map.offset != Vec2(0.f) || map.tiling != Vec2(1.f))) {
    Json tt = Json::object();
    if (map.offset != Vec2(0.f)) tt["offset"] = vec({map.offset.x, map.offset.y});
    if (map.tiling != Vec2(1.f)) tt["scale"] = vec({map.tiling.x, map.tiling.y});
    info["extensions"] = {{"KHR_texture_transform", std::move(tt)}};
    extensions_.insert("KHR_texture_transform");
  }
  if (std::isfinite(map.angle) && map.angle != 0.f)
    warn("material \"" + printable(material_name) +
         "\": UVW angle not exported (asekit does not apply it when rendering either)");
  return info;
}

int Builder::texture(const TextureMap& map) {
  // Images the model file held itself are keyed apart from file paths.
  const std::string key = map.embedded.empty() ? map.resolved : std::string("\x01") + map.path;
  const std::string& label = map.embedded.empty() ? map.resolved : map.path;
  if (auto it = texture_of_.find(key); it != texture_of_.end()) return it->second;
  int result = -1;
  std::string bytes, png, mime;
  if (!map.embedded.empty()) {
    if (!to_gltf_image(map.embedded, png, mime))
      warn("texture \"" + printable(label) + "\": image data not decodable: not exported");
  } else if (!opt_.read_file) {
    warn("texture \"" + printable(map.resolved) + "\" not exported (no file reader)");
  } else if (!opt_.read_file(map.resolved, bytes)) {
    warn("texture \"" + printable(map.resolved) + "\" cannot be read: not exported");
  } else if (!to_gltf_image(bytes, png, mime)) {
    warn("texture \"" + printable(map.resolved) + "\": not an image asekit can decode: not exported");
  }
  if (!png.empty()) {
    Json image = Json::object();
    const std::size_t k = images_.size();
    if (opt_.binary) {
      image["bufferView"] = add_view(png.data(), png.size(), 0);
      image["mimeType"] = mime;
    } else {
      const std::string name = opt_.stem + "_" + std::to_string(k) + (mime == "image/png" ? ".png" : ".jpg");
      image["uri"] = percent_encode_uri(name);  // the stem may be UTF-8 (docs/gltf.md)
      result_.files.push_back({name, std::move(png)});
    }
    // The name as the model wrote it (UTF-8), not the file found on disk,
    // whose bytes may be a legacy code page.
    const std::size_t slash = map.path.find_last_of("/\\");
    image["name"] = slash == std::string::npos ? map.path : map.path.substr(slash + 1);
    images_.push_back(std::move(image));
    textures_.push_back({{"sampler", 0}, {"source", k}});
    result = static_cast<int>(textures_.size() - 1);
  }
  texture_of_[key] = result;
  return result;
}

// ---- meshes ----------------------------------------------------------------

// `bake`: a matrix applied to the vertices (normals by its inverse transpose),
// for a skinned mesh moved to its rest pose (skins()); `bake_key` keeps such
// copies apart.
// Triangles without a material are drawn by asekit (as by Max) in the node's
// wire colour; other readers get the same from a plain material tagged
// extras.asekit.role "wire_color", which asekit's importer reads back as none.
int Builder::wire_material(std::int32_t node) {
  if (auto it = wire_material_of_.find(node); it != wire_material_of_.end()) return it->second;
  const Node& n = scene_.nodes[static_cast<std::size_t>(node)];
  Json mat = colour_material(n.name + ".wire", n.wireframe_color.value_or(Vec3(0.7f)), 0.7f);
  mat["extras"] = {{"asekit", {{"role", "wire_color"}}}};
  materials_.push_back(std::move(mat));
  const int k = static_cast<int>(materials_.size() - 1);
  wire_material_of_[node] = k;
  return k;
}

int Builder::mesh(std::int32_t mesh_index, bool flip, bool skinned, const Mat4* bake, int bake_key,
                  std::int32_t wire_node) {
  const Mesh& mm = scene_.meshes[static_cast<std::size_t>(mesh_index)];
  const bool needs_wire = std::any_of(mm.submeshes.begin(), mm.submeshes.end(),
                                      [](const Submesh& sm) { return sm.material == kNone; });
  if (!needs_wire) wire_node = kNone;
  const auto key = std::make_tuple(mesh_index, flip, skinned, bake_key, wire_node);
  if (auto it = mesh_of_.find(key); it != mesh_of_.end()) return it->second;
  const Mesh& m = scene_.meshes[static_cast<std::size_t>(mesh_index)];
  int result = -1;
  const std::size_t n = m.positions.size();
  if (n == 0 || m.indices.size() < 3) {
    mesh_of_[key] = result;
    return result;
  }
  // Attributes shared by all primitives of the mesh.
  std::vector<Vec3> pos(m.positions);
  const glm::mat3 bake3 = bake ? glm::mat3(*bake) : glm::mat3(1.f);
  const glm::mat3 bake_n = glm::transpose(glm::inverse(bake3));
  if (bake)
    for (Vec3& p : pos) p = transform_point(*bake, p);
  bool bad = false;
  for (Vec3& p : pos)
    if (!finite3(p)) p = Vec3(0.f), bad = true;
  if (bad) warn("mesh of node with non-finite positions: those vertices written at the origin");
  Json attrs = {{"POSITION", vec3_accessor(pos, kArrayBuffer, true)}};
  if (m.normals.size() == n) {
    std::vector<Vec3> nor(m.normals);
    for (Vec3& v : nor) {
      v = bake_n * v;
      const float len = glm::length(v);
      // glTF requires unit normals; a degenerate one gets an arbitrary unit axis.
      v = (len > 1e-20f && std::isfinite(len)) ? v / len : Vec3(0.f, 1.f, 0.f);
    }
    attrs["NORMAL"] = vec3_accessor(nor, kArrayBuffer, false);
  }
  for (std::size_t c = 0; c < m.uvs.size(); ++c) {
    if (m.uvs[c].size() != n) continue;
    std::vector<Vec2> uv(m.uvs[c]);
    for (Vec2& t : uv)
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) t = Vec2(0.f);
    const int view = add_view(uv.data(), uv.size() * sizeof(Vec2), kArrayBuffer);
    attrs["TEXCOORD_" + std::to_string(c)] = add_accessor(view, kFloat, n, "VEC2");
  }
  if (m.colors.size() == n) {
    std::vector<Vec4> col(m.colors);
    for (Vec4& c : col)
      for (int i = 0; i < 4; ++i) c[i] = std::isfinite(c[i]) ? std::clamp(c[i], 0.f, 1.f) : 1.f;
    const int view = add_view(col.data(), col.size() * sizeof(Vec4), kArrayBuffer);
    attrs["COLOR_0"] = add_accessor(view, kFloat, n, "VEC4");
  }
  if (skinned && m.skin >= 0 && static_cast<std::size_t>(m.skin) < scene_.skins.size()) {
    const Skin& sk = scene_.skins[static_cast<std::size_t>(m.skin)];
    if (sk.joint_indices.size() == n && sk.joint_weights.size() == n) {
      std::vector<std::array<std::uint16_t, 4>> joints(sk.joint_indices);
      std::vector<Vec4> weights(n);
      for (std::size_t v = 0; v < n; ++v) {
        // Renormalised in double: the validator checks the sum at float precision.
        double w[4], sum = 0.0;
        for (int k = 0; k < 4; ++k) {
          w[k] = std::isfinite(sk.joint_weights[v][k]) ? std::max(0.0, double(sk.joint_weights[v][k])) : 0.0;
          if (joints[v][k] >= sk.joints.size()) w[k] = 0.0;
          sum += w[k];
        }
        if (!(sum > 0.0)) w[0] = sum = 1.0, joints[v] = {0, 0, 0, 0};
        for (int k = 0; k < 4; ++k) {
          weights[v][k] = static_cast<float>(w[k] / sum);
          if (weights[v][k] == 0.f) joints[v][k] = 0;
        }
      }
      attrs["JOINTS_0"] = add_accessor(add_view(joints.data(), joints.size() * 8, kArrayBuffer), kUShort, n, "VEC4");
      attrs["WEIGHTS_0"] =
          add_accessor(add_view(weights.data(), weights.size() * sizeof(Vec4), kArrayBuffer), kFloat, n, "VEC4");
    }
  }
  // MESH_ANIMATION snapshots as morph targets: target k = snapshot k − rest, so
  // one-hot weights reproduce a snapshot and linear weights asekit's blend.
  Json targets = Json::array();
  if (!skinned && !m.snapshots.empty() && m.snapshots.size() <= 1024) {
    bool fits = true;
    for (const Mesh::Snapshot& s : m.snapshots) fits = fits && s.positions.size() == n;
    for (std::size_t k = 0; fits && k < m.snapshots.size(); ++k) {
      const Mesh::Snapshot& s = m.snapshots[k];
      std::vector<Vec3> d(n);
      for (std::size_t v = 0; v < n; ++v) {
        d[v] = (bake ? transform_point(*bake, s.positions[v]) : s.positions[v]) - pos[v];
        if (!finite3(d[v])) d[v] = Vec3(0.f);
      }
      Json t = {{"POSITION", vec3_accessor(d, kArrayBuffer, true)}};
      if (attrs.contains("NORMAL") && s.normals.size() == n) {
        for (std::size_t v = 0; v < n; ++v) {
          const Vec3 sn = bake_n * s.normals[v], rn = bake_n * m.normals[v];
          const float len = glm::length(sn);
          Vec3 a = len > 1e-20f ? sn / len : Vec3(0.f, 1.f, 0.f);
          const float len0 = glm::length(rn);
          const Vec3 b = len0 > 1e-20f ? rn / len0 : Vec3(0.f, 1.f, 0.f);
          d[v] = finite3(a - b) ? a - b : Vec3(0.f);
        }
        t["NORMAL"] = vec3_accessor(d, kArrayBuffer, false);
      }
      targets.push_back(std::move(t));
    }
    if (!fits) targets = Json::array();
  } else if (!m.snapshots.empty()) {
    warn("vertex animation of a skinned or very long mesh animation not exported");
  }

  Json prims = Json::array();
  for (const Submesh& sm : m.submeshes) {
    if (sm.index_count < 3 || std::size_t(sm.first_index) + sm.index_count > m.indices.size()) continue;
    const std::uint32_t count = sm.index_count - sm.index_count % 3;
    std::span<const std::uint32_t> src(m.indices.data() + sm.first_index, count);
    std::uint32_t hi = 0;
    for (std::uint32_t i : src) hi = std::max(hi, i);
    if (hi >= n) {
      warn("submesh with out-of-range indices skipped");
      continue;
    }
    // Smallest type whose primitive-restart value (all ones) is never used.
    int view = 0, type = kUInt;
    if (hi < 0xFFu) {
      std::vector<std::uint8_t> idx(count);
      for (std::uint32_t i = 0; i < count; i += 3) {
        idx[i] = static_cast<std::uint8_t>(src[i]);
        idx[i + 1] = static_cast<std::uint8_t>(src[flip ? i + 2 : i + 1]);
        idx[i + 2] = static_cast<std::uint8_t>(src[flip ? i + 1 : i + 2]);
      }
      view = add_view(idx.data(), idx.size(), kElementArrayBuffer), type = kUByte;
    } else if (hi < 0xFFFFu) {
      std::vector<std::uint16_t> idx(count);
      for (std::uint32_t i = 0; i < count; i += 3) {
        idx[i] = static_cast<std::uint16_t>(src[i]);
        idx[i + 1] = static_cast<std::uint16_t>(src[flip ? i + 2 : i + 1]);
        idx[i + 2] = static_cast<std::uint16_t>(src[flip ? i + 1 : i + 2]);
      }
      view = add_view(idx.data(), idx.size() * 2, kElementArrayBuffer), type = kUShort;
    } else if (flip) {
      std::vector<std::uint32_t> idx(count);
      for (std::uint32_t i = 0; i < count; i += 3) idx[i] = src[i], idx[i + 1] = src[i + 2], idx[i + 2] = src[i + 1];
      view = add_view(idx.data(), idx.size() * 4, kElementArrayBuffer);
    } else {
      view = add_view(src.data(), src.size_bytes(), kElementArrayBuffer);
    }
    Json p = {{"attributes", attrs}, {"indices", add_accessor(view, type, count, "SCALAR")}, {"mode", 4}};
    const int mat = sm.material == kNone && wire_node != kNone ? wire_material(wire_node) : material(sm.material);
    if (mat >= 0) p["material"] = mat;
    if (!targets.empty()) p["targets"] = targets;
    prims.push_back(std::move(p));
  }
  if (!prims.empty()) {
    Json j = {{"primitives", std::move(prims)}};
    if (!targets.empty()) {
      j["weights"] = std::vector<double>(targets.size(), 0.0);
      morph_targets_[static_cast<std::size_t>(mesh_index)] = static_cast<int>(targets.size());
    }
    meshes_.push_back(std::move(j));
    result = static_cast<int>(meshes_.size() - 1);
  }
  mesh_of_[key] = result;
  return result;
}

// Shapes (splines, already sampled to polylines) as LINE_STRIP / LINE_LOOP
// primitives, drawn unlit in the node's wireframe colour as asekit's overlay
// does (KHR_materials_unlit).
int Builder::shape_mesh(std::int32_t shape_index, const Node& node) {
  const Shape& sh = scene_.shapes[static_cast<std::size_t>(shape_index)];
  if (auto it = shape_bake_.find(shape_index); it != shape_bake_.end()) return it->second;
  Json prims = Json::array();
  Json mat = colour_material(node.name + ".line", node.wireframe_color.value_or(Vec3(1.f)), 1.f);
  mat["extensions"] = {{"KHR_materials_unlit", Json::object()}};
  int material_index = -1;
  for (const Shape::Line& line : sh.lines) {
    std::vector<Vec3> pts;
    for (const Vec3& p : line.points)
      if (finite3(p)) pts.push_back(p);
    if (pts.size() < 2) continue;
    if (material_index < 0) {
      materials_.push_back(mat);
      material_index = static_cast<int>(materials_.size() - 1);
      extensions_.insert("KHR_materials_unlit");
    }
    prims.push_back({{"attributes", {{"POSITION", vec3_accessor(pts, kArrayBuffer, true)}}},
                     {"mode", line.closed ? 2 : 3},
                     {"material", material_index}});
  }
  int result = -1;
  if (!prims.empty()) {
    meshes_.push_back({{"name", node.name}, {"primitives", std::move(prims)}});
    result = static_cast<int>(meshes_.size() - 1);
  }
  shape_bake_[shape_index] = result;
  return result;
}

// ---- nodes -----------------------------------------------------------------

void put_trs(Json& j, const Trs& t) {
  if (t.t != Vec3(0.f)) j["translation"] = vec({t.t.x, t.t.y, t.t.z});
  if (t.r != Quat(1.f, 0.f, 0.f, 0.f)) j["rotation"] = vec({t.r.x, t.r.y, t.r.z, t.r.w});
  if (t.s != Vec3(1.f)) j["scale"] = vec({t.s.x, t.s.y, t.s.z});
}

// A node needs the stretch chain when its local has shear TRS cannot hold
// (beyond rounding), or a track carries a scale axis. A singular local
// cannot be split so: it keeps its nearest TRS, with a warning.
bool Builder::needs_chain(std::int32_t i) {
  const Node& n = scene_.nodes[static_cast<std::size_t>(i)];
  const bool singular = !(std::abs(det3(n.local)) > 1e-20f);
  const Trs trs = decompose_trs(n.local);
  const glm::mat3 l3(n.local);
  const float scale_sum = glm::length(l3[0]) + glm::length(l3[1]) + glm::length(l3[2]);
  if (trs.residual > kTrsResidual * std::max(1.f, scale_sum)) {
    if (!singular) return true;
    warn("node \"" + printable(n.name) + "\": sheared transform written as its nearest TRS");
    return false;
  }
  if (singular) return false;
  for (const Clip& c : scene_.animation.clips)
    for (const NodeTracks& t : c.tracks)
      if (t.node == i && !t.scale_axis.empty()) return true;
  return false;
}

Json Builder::node_json(std::int32_t i) {
  const Node& n = scene_.nodes[static_cast<std::size_t>(i)];
  Json j = {{"name", n.name}};
  Json extras = {{"kind", to_string(n.kind)}};
  if (n.wireframe_color && finite3(*n.wireframe_color))
    extras["wireframe_color"] = vec({n.wireframe_color->r, n.wireframe_color->g, n.wireframe_color->b});
  // glTF nodes hold only TRS-decomposable transforms (a sheared `matrix` is
  // invalid too): a local TRS cannot hold becomes the stretch chain (below).
  const Trs trs = decompose_trs(n.local);
  // Helper objects (Max dummies) have a class and a box that asekit's overlay
  // draws; glTF has neither, so they travel in extras.
  if (n.helper >= 0 && static_cast<std::size_t>(n.helper) < scene_.helpers.size()) {
    const Helper& h = scene_.helpers[static_cast<std::size_t>(n.helper)];
    Json hj = {{"class", h.helper_class}};
    if (!h.bounds.empty() && finite3(h.bounds.min) && finite3(h.bounds.max)) {
      hj["min"] = vec({h.bounds.min.x, h.bounds.min.y, h.bounds.min.z});
      hj["max"] = vec({h.bounds.max.x, h.bounds.max.y, h.bounds.max.z});
    }
    extras["helper"] = std::move(hj);
  }
  j["extras"] = {{"asekit", std::move(extras)}};
  if (static_cast<std::size_t>(i) < opt_.node_extras.size()) add_extras(j, opt_.node_extras[static_cast<std::size_t>(i)]);
  put_trs(j, trs);
  if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < scene_.meshes.size()) {
    const Mesh& m = scene_.meshes[static_cast<std::size_t>(n.mesh)];
    const bool skinned = m.skin >= 0 && static_cast<std::size_t>(m.skin) < scene_.skins.size();
    if (!skinned) {
      // asekit keeps mirrored nodes' triangles facing outward in WORLD space;
      // glTF reverses the front face of negative-determinant nodes itself, so
      // the local order must be counter-clockwise: rewind once here.
      const std::int32_t wire = n.wireframe_color ? i : kNone;
      const int k = mesh(n.mesh, det3(n.world) < 0.f, false, nullptr, -1, wire);
      if (k >= 0) {
        j["mesh"] = k;
        if (morph_targets_[static_cast<std::size_t>(n.mesh)] > 0 && morph_node_[static_cast<std::size_t>(n.mesh)] < 0)
          morph_node_[static_cast<std::size_t>(n.mesh)] = tip(i);
      }
    }
  }
  if (n.shape >= 0 && static_cast<std::size_t>(n.shape) < scene_.shapes.size()) {
    if (j.contains("mesh")) {
      warn("node \"" + printable(n.name) + "\": has a mesh and a shape; the shape is not exported");
    } else {
      const int k = shape_mesh(n.shape, n);
      if (k >= 0) j["mesh"] = k;
    }
  }
  if (!children_[static_cast<std::size_t>(i)].empty()) j["children"] = children_[static_cast<std::size_t>(i)];
  if (stretch_tip_[static_cast<std::size_t>(i)] >= 0) {
    const Chain c = decompose_chain(n.local, Quat(1.f, 0.f, 0.f, 0.f));
    Json tip_node = {{"name", n.name + ".unstretch"}, {"extras", {{"asekit", {{"role", "unstretch"}}}}}};
    const Quat vt = glm::conjugate(c.v);
    if (vt != Quat(1.f, 0.f, 0.f, 0.f)) tip_node["rotation"] = vec({vt.x, vt.y, vt.z, vt.w});
    for (const char* key : {"mesh", "children"})
      if (j.contains(key)) tip_node[key] = j[key], j.erase(key);
    Json mid = {{"name", n.name + ".stretch"},
                {"children", Json::array({stretch_tip_[static_cast<std::size_t>(i)]})},
                {"extras", {{"asekit", {{"role", "stretch"}}}}}};
    put_trs(mid, Trs{Vec3(0.f), c.v, c.s, 0.f});
    j.erase("translation"), j.erase("rotation"), j.erase("scale");
    put_trs(j, Trs{c.t, c.r, Vec3(1.f), 0.f});
    j["children"] = Json::array({stretch_mid_[static_cast<std::size_t>(i)]});
    chain_nodes_.push_back(std::move(mid));
    chain_nodes_.push_back(std::move(tip_node));
  }
  return j;
}

// glTF cameras and lights look down their node's −Z with +Y up; a Max node
// converted to GL axes looks down local −Y with −Z up. A child node turned by
// −90° about X carries the camera / light.
const Quat kViewFix = glm::angleAxis(-glm::half_pi<float>(), Vec3(1.f, 0.f, 0.f));

void Builder::cameras_and_lights() {
  for (std::size_t i = 0; i < scene_.nodes.size(); ++i) {
    const Node& n = scene_.nodes[i];
    Json child = {{"name", n.name + ".view"}, {"rotation", vec({kViewFix.x, kViewFix.y, kViewFix.z, kViewFix.w})}};
    if (n.camera >= 0 && static_cast<std::size_t>(n.camera) < scene_.cameras.size()) {
      const Camera& c = scene_.cameras[static_cast<std::size_t>(n.camera)];
      float yfov = c.fov_y;
      if (!(yfov > 1e-4f && yfov < 3.14f)) yfov = 0.7854f;
      float znear = c.near_clip > 1e-6f ? c.near_clip : 0.01f;
      float zfar = c.far_clip > znear ? c.far_clip : znear * 1000.f;
      Json persp = {{"yfov", num(yfov)}, {"znear", num(znear)}, {"zfar", num(zfar)}};
      if (c.fov_x > 1e-4f && c.fov_x < 3.14f)
        persp["aspectRatio"] = num(std::tan(c.fov_x * 0.5f) / std::tan(yfov * 0.5f));
      cameras_.push_back({{"name", n.name}, {"type", "perspective"}, {"perspective", persp}});
      camera_of_node_[static_cast<std::int32_t>(i)] = static_cast<int>(cameras_.size() - 1);
      child["camera"] = cameras_.size() - 1;
      child["extras"] = {{"asekit", {{"source_node", i}, {"role", "camera"}}}};
    } else if (n.light >= 0 && static_cast<std::size_t>(n.light) < scene_.lights.size()) {
      const Light& l = scene_.lights[static_cast<std::size_t>(n.light)];
      Json lj = {{"name", n.name},
                 {"color", vec({std::max(0.f, l.color.r), std::max(0.f, l.color.g), std::max(0.f, l.color.b)})},
                 {"intensity", num(std::isfinite(l.intensity) ? std::max(0.f, l.intensity) : 1.f)}};
      if (l.type == LightType::kOmni) {
        lj["type"] = "point";
      } else if (l.type == LightType::kDirectional) {
        lj["type"] = "directional";
      } else {
        lj["type"] = "spot";
        // Max's hotspot / falloff are full cone angles; glTF wants half angles
        // with 0 ≤ inner < outer ≤ π/2.
        const float outer = std::clamp(l.falloff * 0.5f, 1e-3f, glm::half_pi<float>());
        const float inner = std::clamp(l.hotspot * 0.5f, 0.f, outer * 0.999f);
        lj["spot"] = {{"innerConeAngle", num(inner)}, {"outerConeAngle", num(outer)}};
      }
      if (!l.enabled) lj["extras"] = {{"enabled", false}};
      lights_.push_back(std::move(lj));
      light_of_node_[static_cast<std::int32_t>(i)] = static_cast<int>(lights_.size() - 1);
      child["extensions"] = {{"KHR_lights_punctual", {{"light", lights_.size() - 1}}}};
      child["extras"] = {{"asekit", {{"source_node", i}, {"role", "light"}}}};
      extensions_.insert("KHR_lights_punctual");
    } else {
      continue;
    }
    nodes_.push_back(std::move(child));
    nodes_[static_cast<std::size_t>(tip(static_cast<std::int32_t>(i)))]["children"].push_back(nodes_.size() - 1);
  }
}

// The identity node put above a root node `root` (once), replacing it in the
// scene's root list; extras.asekit.role "skeleton_root" (asekit's importer
// folds it away).
int Builder::skeleton_root(std::int32_t root) {
  if (auto it = skeleton_root_of_.find(root); it != skeleton_root_of_.end()) return it->second;
  nodes_.push_back({{"name", "asekit.skeleton_root"},
                    {"children", Json::array({root})},
                    {"extras", {{"asekit", {{"role", "skeleton_root"}}}}}});
  const int k = static_cast<int>(nodes_.size() - 1);
  std::replace(roots_.begin(), roots_.end(), static_cast<int>(root), k);
  skeleton_root_of_[root] = k;
  return k;
}

// The rest skinning matrix (joint world · inverse bind) of the joint with
// the largest total weight, when it is finite, invertible and keeps the
// winding; the identity otherwise (and for a mesh already at its bind pose).
Mat4 Builder::rest_rebind(const Skin& sk) const {
  std::vector<double> total(sk.joints.size(), 0.0);
  for (std::size_t v = 0; v < sk.joint_indices.size() && v < sk.joint_weights.size(); ++v)
    for (int i = 0; i < 4; ++i)
      if (sk.joint_indices[v][i] < total.size()) total[sk.joint_indices[v][i]] += sk.joint_weights[v][i];
  const auto best = std::max_element(total.begin(), total.end());
  if (best == total.end()) return Mat4(1.f);
  const std::int32_t joint = sk.joints[static_cast<std::size_t>(best - total.begin())];
  if (joint < 0 || static_cast<std::size_t>(joint) >= scene_.nodes.size()) return Mat4(1.f);
  const Mat4 m = scene_.nodes[static_cast<std::size_t>(joint)].world * sk.offsets[static_cast<std::size_t>(best - total.begin())];
  const float det = glm::determinant(glm::mat3(m));
  for (int c = 0; c < 4; ++c)
    if (!std::isfinite(m[c].x) || !std::isfinite(m[c].y) || !std::isfinite(m[c].z) || !std::isfinite(m[c].w))
      return Mat4(1.f);
  if (!(det > 1e-6f) || std::abs(m[0][3]) + std::abs(m[1][3]) + std::abs(m[2][3]) > 0.f) return Mat4(1.f);
  Mat4 d = m - Mat4(1.f);
  float off = 0.f;
  for (int c = 0; c < 4; ++c) off = std::max({off, std::abs(d[c].x), std::abs(d[c].y), std::abs(d[c].z)});
  return off < 1e-6f ? Mat4(1.f) : m;
}

// Skinned meshes go to extra ROOT nodes without a transform: glTF ignores the
// transform of a skinned mesh node (as asekit does) and the validator warns
// when such a node is not a root or has one.
void Builder::skins() {
  for (std::size_t si = 0; si < scene_.skins.size(); ++si) {
    const Skin& sk = scene_.skins[si];
    if (sk.mesh < 0 || static_cast<std::size_t>(sk.mesh) >= scene_.meshes.size() || sk.joints.empty() ||
        sk.offsets.size() != sk.joints.size())
      continue;
    std::int32_t owner = kNone;
    for (std::size_t i = 0; i < scene_.nodes.size() && owner == kNone; ++i)
      if (scene_.nodes[i].mesh == sk.mesh) owner = static_cast<std::int32_t>(i);
    const auto top = [&](std::int32_t i) {
      for (int guard = 0; guard < 100000 && scene_.nodes[static_cast<std::size_t>(i)].parent != kNone; ++guard)
        i = scene_.nodes[static_cast<std::size_t>(i)].parent;
      return i;
    };
    std::int32_t root = kNone;
    bool common = true;
    for (std::int32_t j : sk.joints) {
      if (j == kNone) continue;
      const std::int32_t t = top(j);
      if (root == kNone) root = t;
      common = common && t == root;
    }
    std::vector<int> joints;
    std::vector<Mat4> ibm(sk.offsets);
    for (std::size_t k = 0; k < sk.joints.size(); ++k) {
      if (sk.joints[k] != kNone) {
        // A chained joint's exact world is its ".unstretch" node's.
        joints.push_back(tip(sk.joints[k]));
        continue;
      }
      // The rest joint: a node whose world is the identity at every time (its
      // vertices stay at rest, as asekit's kNone joint keeps them). glTF wants
      // one common root for the joints, so the joints' root and the rest joint
      // become the children of an identity root node added for that.
      Json rest = {{"name", "asekit.rest_joint"}, {"extras", {{"asekit", {{"role", "rest_joint"}}}}}};
      if (root != kNone) {
        nodes_.push_back(std::move(rest));
        const int rest_index = static_cast<int>(nodes_.size() - 1);
        nodes_[static_cast<std::size_t>(skeleton_root(root))]["children"].push_back(rest_index);
      } else {
        nodes_.push_back(std::move(rest));
        roots_.push_back(static_cast<int>(nodes_.size() - 1));
      }
      joints.push_back(static_cast<int>(nodes_.size() - 1));
    }
    // Other readers (VTK, so f3d) bound and clip a skinned mesh by its
    // un-skinned POSITIONs: where the rest frames are not the bind pose
    // (tiny.x holds a walk frame) those lie away from what is drawn and
    // whole limbs fall outside the clipping range. Moving the vertices by the
    // rest skinning matrix of the most-weighted joint, and its inverse into
    // every inverse bind matrix, keeps the skinning exact and puts the
    // un-skinned mesh where the skinned one is drawn.
    const Mat4 rebind = rest_rebind(sk);
    const Mat4 unbind = glm::inverse(rebind);
    for (Mat4& m : ibm) m = m * unbind;
    Json skin = {{"joints", joints},
                 {"inverseBindMatrices",
                  add_accessor(add_view(ibm.data(), ibm.size() * sizeof(Mat4), 0), kFloat, ibm.size(), "MAT4")}};
    if (common && root != kNone) {
      const auto w = skeleton_root_of_.find(root);
      skin["skeleton"] = w != skeleton_root_of_.end() ? w->second : root;
    }
    if (owner != kNone) skin["name"] = scene_.nodes[static_cast<std::size_t>(owner)].name;
    if (rebind != Mat4(1.f)) {
      Json rb = Json::array();
      for (int c = 0; c < 16; ++c) rb.push_back(num(rebind[c / 4][c % 4]));
      skin["extras"] = {{"asekit", {{"rebind", std::move(rb)}}}};
    }
    skins_.push_back(std::move(skin));
    const bool moved = rebind != Mat4(1.f);
    const int k = moved ? mesh(sk.mesh, false, true, &rebind, -2 - static_cast<int>(si)) : mesh(sk.mesh, false, true);
    if (k < 0) continue;
    Json node = {{"name", (owner != kNone ? scene_.nodes[static_cast<std::size_t>(owner)].name : std::string("mesh")) +
                              ".skinned"},
                 {"mesh", k},
                 {"skin", skins_.size() - 1},
                 {"extras", {{"asekit", {{"source_node", owner}, {"role", "skinned_mesh"}}}}}};
    nodes_.push_back(std::move(node));
    roots_.push_back(static_cast<int>(nodes_.size() - 1));
  }
}

// ---- animation ---------------------------------------------------------------

// Key times, plus for sampled tracks the start of the last step before each
// wide gap (the value holds until there: anim's sampled_u), so LINEAR output
// at these times alone reproduces the track.
template <class Track>
void collect_times(const Track& tr, std::vector<double>& out) {
  out.insert(out.end(), tr.times_s.begin(), tr.times_s.end());
  if (tr.interp != Interp::kSampled || !(tr.step_s > 0.f)) return;
  for (std::size_t k = 1; k < tr.times_s.size(); ++k)
    if (tr.times_s[k] - tr.times_s[k - 1] > 1.5f * tr.step_s) out.push_back(double(tr.times_s[k]) - tr.step_s);
}

// The uniform sample grid costs (samples × animated nodes) for each clip; the
// whole export shares one budget proportional to the input (its key count),
// so a file with a few keys far apart cannot ask for gigabytes.
std::size_t sample_budget(const Scene& scene) {
  std::size_t keys = 0;
  for (const Clip& c : scene.animation.clips)
    for (const NodeTracks& t : c.tracks)
      keys += t.position.times_s.size() + t.rotation.times_s.size() + t.scale.times_s.size() +
              t.scale_axis.times_s.size();
  return std::max<std::size_t>(kMinSampleBudget, kSamplesPerKey * keys);
}

// Whether a track's keys alone, played LINEAR, miss its curve: only such
// channels need the uniform grid (linear / sampled keys are exact at the keys).
bool needs_grid(const NodeTracks& t) {
  const auto curved = [](Interp i) { return i == Interp::kTcb || i == Interp::kBezier; };
  return curved(t.position.interp) || curved(t.rotation.interp) || curved(t.scale.interp) || !t.scale_axis.empty();
}

void Builder::animations() {
  const double rate = opt_.sample_rate > 0.0 ? opt_.sample_rate
                      : scene_.time.frames_per_second > 0.0 ? scene_.time.frames_per_second
                                                            : 30.0;
  std::size_t budget = sample_budget(scene_);
  std::vector<Mat4> locals(scene_.nodes.size()), worlds(scene_.nodes.size());
  for (std::size_t ci = 0; ci < scene_.animation.clips.size(); ++ci) {
    const Clip& clip = scene_.animation.clips[ci];
    const double t0 = std::isfinite(clip.start_s) ? clip.start_s : 0.0;
    const double t1 = std::isfinite(clip.end_s) && clip.end_s > t0 ? clip.end_s : t0;
    // Sample times: every key inside the clip (linear keys are then exact)
    // plus a uniform grid for the curves between (TCB, Bezier, scale axes).
    std::vector<double> times = {t0, t1};
    bool grid_wanted = false;
    for (const NodeTracks& tr : clip.tracks) {
      collect_times(tr.position, times);
      collect_times(tr.rotation, times);
      collect_times(tr.scale, times);
      collect_times(tr.scale_axis, times);
      grid_wanted = grid_wanted || needs_grid(tr);
      // Held keys jump: a sample just before each key keeps the step sharp.
      if (tr.position.interp == Interp::kStep || tr.rotation.interp == Interp::kStep ||
          tr.scale.interp == Interp::kStep) {
        for (float k : tr.position.times_s) times.push_back(double(k) - 1e-4);
        for (float k : tr.rotation.times_s) times.push_back(double(k) - 1e-4);
        for (float k : tr.scale.times_s) times.push_back(double(k) - 1e-4);
      }
    }
    for (const SettingsTrack& st : clip.settings)
      for (const SettingsKey& k : st.keys) times.push_back(k.time_s);
    const double span = t1 - t0;
    std::size_t grid = grid_wanted ? static_cast<std::size_t>(std::min(1e9, std::floor(span * rate))) : 0;
    const std::size_t per_sample = std::max<std::size_t>(1, clip.tracks.size());
    const std::size_t affordable = budget / per_sample > times.size() ? budget / per_sample - times.size() : 0;
    double step = 1.0 / rate;
    if (grid > affordable) {
      warn("clip \"" + printable(clip.name) + "\": resampling grid limited to " + std::to_string(affordable) +
           " samples (input-proportional budget); curves between keys are coarser");
      grid = affordable;
      step = grid > 0 ? span / static_cast<double>(grid) : span;
    }
    budget -= std::min(budget, (times.size() + grid) * per_sample);
    for (std::size_t k = 1; k < grid; ++k) times.push_back(t0 + double(k) * step);
    std::erase_if(times, [&](double t) { return !(t >= t0 && t <= t1); });
    std::sort(times.begin(), times.end());
    // Merge times closer than float precision of the output.
    std::vector<double> merged;
    for (double t : times)
      if (merged.empty() || float(t - t0) > float(merged.back() - t0)) merged.push_back(t);
    times.swap(merged);

    const anim::PoseBindings bindings = anim::PoseBindings::build(scene_, &clip);
    std::vector<std::uint32_t> cache(bindings.cache_size(), 0u);
    std::vector<std::int32_t> animated;
    for (std::size_t i = 0; i < scene_.nodes.size(); ++i)
      if (bindings.track_of_node(i) >= 0) animated.push_back(static_cast<std::int32_t>(i));

    const std::size_t nt = times.size();
    std::vector<Vec3> tv(animated.size() * nt), sv(animated.size() * nt);
    std::vector<Quat> rv(animated.size() * nt), av(animated.size() * nt);
    for (std::size_t k = 0; k < nt; ++k) {
      anim::PoseJob job{&scene_, &clip, &bindings, times[k], cache, locals, worlds};
      if (!job.Run()) break;
      for (std::size_t a = 0; a < animated.size(); ++a) {
        const std::size_t ni = static_cast<std::size_t>(animated[a]);
        Trs trs;
        if (stretch_tip_[ni] >= 0) {
          const Chain c = decompose_chain(locals[ni], k > 0 ? av[a * nt + k - 1] : Quat(1.f, 0.f, 0.f, 0.f));
          trs = Trs{c.t, c.r, c.s, 0.f};
          av[a * nt + k] = c.v;
        } else {
          trs = decompose_trs(locals[ni]);
        }
        tv[a * nt + k] = trs.t;
        sv[a * nt + k] = trs.s;
        Quat q = trs.r;
        // Keep consecutive quaternions in one hemisphere so LINEAR slerp takes
        // the short way, as asekit's own slerp does.
        if (k > 0 && glm::dot(q, rv[a * nt + k - 1]) < 0.f) q = -q;
        rv[a * nt + k] = q;
      }
    }

    Json channels = Json::array(), samplers = Json::array();
    std::vector<float> tf(nt);
    for (std::size_t k = 0; k < nt; ++k) tf[k] = static_cast<float>(times[k] - t0);
    int input = -1;
    const auto get_input = [&] {
      if (input < 0)
        input = add_accessor(add_view(tf.data(), tf.size() * 4, 0), kFloat, nt, "SCALAR", vec({tf.front()}),
                             vec({tf.back()}));
      return input;
    };
    const auto add_channel = [&](int node, const char* path, const void* data, std::size_t bytes, std::size_t count,
                                 const char* type, int in) {
      const int out = add_accessor(add_view(data, bytes, 0), kFloat, count, type);
      samplers.push_back({{"input", in}, {"interpolation", "LINEAR"}, {"output", out}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
    };
    const auto quat_channel = [&](int node, const std::vector<Quat>& values, std::size_t a, bool conjugate) {
      std::vector<float> q(nt * 4);
      for (std::size_t k = 0; k < nt; ++k) {
        const Quat r = conjugate ? glm::conjugate(values[a * nt + k]) : values[a * nt + k];
        q[k * 4] = r.x, q[k * 4 + 1] = r.y, q[k * 4 + 2] = r.z, q[k * 4 + 3] = r.w;
      }
      add_channel(node, "rotation", q.data(), q.size() * 4, nt, "VEC4", get_input());
    };
    for (std::size_t a = 0; a < animated.size(); ++a) {
      const int node = animated[a];
      if (const int mid = stretch_mid_[static_cast<std::size_t>(node)]; mid >= 0) {
        // The stretch chain: every part animated, on the clip's one time input.
        add_channel(node, "translation", &tv[a * nt], nt * 12, nt, "VEC3", get_input());
        quat_channel(node, rv, a, false);
        add_channel(mid, "scale", &sv[a * nt], nt * 12, nt, "VEC3", get_input());
        quat_channel(mid, av, a, false);
        quat_channel(stretch_tip_[static_cast<std::size_t>(node)], av, a, true);
        continue;
      }
      const Trs rest = decompose_trs(scene_.nodes[static_cast<std::size_t>(node)].local);
      const auto constant3 = [&](const std::vector<Vec3>& v, const Vec3& r) {
        for (std::size_t k = 0; k < nt; ++k)
          if (glm::any(glm::greaterThan(glm::abs(v[a * nt + k] - r), Vec3(1e-6f * std::max(1.f, glm::length(r))))))
            return false;
        return true;
      };
      bool rconst = true;
      for (std::size_t k = 0; k < nt && rconst; ++k) rconst = std::abs(glm::dot(rv[a * nt + k], rest.r)) > 1.f - 1e-7f;
      // Channels equal to the static node TRS for the whole clip add nothing.
      if (!constant3(tv, rest.t)) add_channel(node, "translation", &tv[a * nt], nt * 12, nt, "VEC3", get_input());
      if (!rconst) {
        std::vector<float> q(nt * 4);
        for (std::size_t k = 0; k < nt; ++k) {
          const Quat& r = rv[a * nt + k];
          q[k * 4] = r.x, q[k * 4 + 1] = r.y, q[k * 4 + 2] = r.z, q[k * 4 + 3] = r.w;
        }
        add_channel(node, "rotation", q.data(), q.size() * 4, nt, "VEC4", get_input());
      }
      if (!constant3(sv, rest.s)) add_channel(node, "scale", &sv[a * nt], nt * 12, nt, "VEC3", get_input());
    }
    // Morph weights (ASE MESH_ANIMATION, on the first clip): one-hot at each
    // snapshot time, linear in between, held before the first / after the last.
    if (ci == 0) {
      for (std::size_t mi = 0; mi < scene_.meshes.size(); ++mi) {
        const int node = morph_node_[mi];
        const int count = morph_targets_[mi];
        if (node < 0 || count <= 0) continue;
        const Mesh& m = scene_.meshes[mi];
        std::vector<float> st, w;
        for (std::size_t k = 0; k < m.snapshots.size(); ++k) {
          const float t = static_cast<float>(std::max(0.0, m.snapshots[k].time_s - t0));
          if (!st.empty() && !(t > st.back())) continue;
          st.push_back(t);
          for (std::size_t q = 0; q < m.snapshots.size(); ++q) w.push_back(q == k ? 1.f : 0.f);
        }
        if (st.empty()) continue;
        const int in = add_accessor(add_view(st.data(), st.size() * 4, 0), kFloat, st.size(), "SCALAR",
                                    vec({st.front()}), vec({st.back()}));
        add_channel(node, "weights", w.data(), w.size() * 4, w.size(), "SCALAR", in);
      }
    }
    settings_channels(clip, times, get_input, samplers, channels);
    if (channels.empty()) {
      // glTF requires at least one channel: a clip that moves nothing keeps its
      // name and length through a constant channel on the first animated node,
      // or on node 0.
      const int node = animated.empty() ? 0 : animated.front();
      if (scene_.nodes.empty()) continue;
      const Trs rest = decompose_trs(scene_.nodes[static_cast<std::size_t>(node)].local);
      std::vector<Vec3> v(nt, rest.t);
      add_channel(node, "translation", v.data(), nt * 12, nt, "VEC3", get_input());
    }
    Json anim = {{"name", clip.name}, {"channels", std::move(channels)}, {"samplers", std::move(samplers)}};
    anim["extras"] = {{"asekit", {{"start_s", t0}, {"end_s", t1}}}};
    add_extras(anim, ci < opt_.animation_extras.size() ? opt_.animation_extras[ci] : clip.extras_json);
    animations_.push_back(std::move(anim));
  }
}

// Camera / light settings over time (ASE CAMERA_ANIMATION / LIGHT_ANIMATION)
// as KHR_animation_pointer channels on the glTF camera / light properties,
// sampled at the clip's times like the node channels: yfov (from asekit's
// horizontal FOV and the exported aspect ratio), light colour, intensity and
// spot cone half-angles.
// `input` is the clip's time accessor, shared with the node channels.
void Builder::settings_channels(const Clip& clip, const std::vector<double>& times, const std::function<int()>& input,
                                Json& samplers, Json& channels) {
  const auto add = [&](const std::string& pointer, const std::vector<float>& values, int comps) {
    const int in = input();
    const int out = add_accessor(add_view(values.data(), values.size() * 4, 0), kFloat, values.size() / comps,
                                 comps == 1 ? "SCALAR" : "VEC3");
    samplers.push_back({{"input", in}, {"interpolation", "LINEAR"}, {"output", out}});
    channels.push_back({{"sampler", samplers.size() - 1},
                        {"target", {{"path", "pointer"},
                                    {"extensions", {{"KHR_animation_pointer", {{"pointer", pointer}}}}}}}});
    extensions_.insert("KHR_animation_pointer");
  };
  if (times.empty()) return;
  for (const SettingsTrack& st : clip.settings) {
    if (st.keys.empty()) continue;
    if (auto c = camera_of_node_.find(st.node); c != camera_of_node_.end()) {
      const Json& persp = cameras_[static_cast<std::size_t>(c->second)]["perspective"];
      const float aspect = persp.contains("aspectRatio") ? persp["aspectRatio"].get<float>() : 1.f;
      std::vector<float> yfov;
      bool varies = false;
      for (double t : times) {
        const float fx = anim::sample(st, static_cast<float>(t)).fov;
        float fy = (fx > 1e-4f && fx < 3.14f) ? 2.f * std::atan(std::tan(fx * 0.5f) / aspect) : persp["yfov"].get<float>();
        if (!(fy > 1e-4f && fy < 3.14f)) fy = persp["yfov"].get<float>();
        varies = varies || (!yfov.empty() && yfov.back() != fy);
        yfov.push_back(fy);
      }
      if (varies) add("/cameras/" + std::to_string(c->second) + "/perspective/yfov", yfov, 1);
    } else if (auto l = light_of_node_.find(st.node); l != light_of_node_.end()) {
      const Json& lj = lights_[static_cast<std::size_t>(l->second)];
      const std::string base = "/extensions/KHR_lights_punctual/lights/" + std::to_string(l->second);
      std::vector<float> color, intensity, inner, outer;
      for (double t : times) {
        const SettingsKey k = anim::sample(st, static_cast<float>(t));
        for (int i = 0; i < 3; ++i) color.push_back(std::isfinite(k.color[i]) ? std::max(0.f, k.color[i]) : 0.f);
        intensity.push_back(std::isfinite(k.intensity) ? std::max(0.f, k.intensity) : 0.f);
        const float o = std::clamp(std::isfinite(k.falloff) ? k.falloff * 0.5f : 0.f, 1e-3f, glm::half_pi<float>());
        outer.push_back(o);
        inner.push_back(std::clamp(std::isfinite(k.hotspot) ? k.hotspot * 0.5f : 0.f, 0.f, o * 0.999f));
      }
      // Whether any sample differs from the first (vectors of `comps` floats).
      const auto varies = [](const std::vector<float>& v, std::size_t comps) {
        for (std::size_t i = comps; i < v.size(); ++i)
          if (v[i] != v[i % comps]) return true;
        return false;
      };
      if (varies(color, 3)) add(base + "/color", color, 3);
      if (varies(intensity, 1)) add(base + "/intensity", intensity, 1);
      if (lj.contains("spot") && varies(outer, 1)) add(base + "/spot/outerConeAngle", outer, 1);
      if (lj.contains("spot") && varies(inner, 1)) add(base + "/spot/innerConeAngle", inner, 1);
    }
  }
}

ExportResult Builder::run() {
  if (scene_.axes != Axes::kGL) {
    result_.error = "the scene must be imported with axes = gl for glTF export";
    return result_;
  }
  result_.files.push_back({});  // the main file, filled last
  morph_node_.assign(scene_.meshes.size(), -1);
  morph_targets_.assign(scene_.meshes.size(), 0);
  children_.assign(scene_.nodes.size(), {});
  for (std::size_t c = 0; c < scene_.nodes.size(); ++c) {
    const std::int32_t p = scene_.nodes[c].parent;
    if (p >= 0 && static_cast<std::size_t>(p) < scene_.nodes.size()) children_[static_cast<std::size_t>(p)].push_back(static_cast<int>(c));
  }
  stretch_mid_.assign(scene_.nodes.size(), -1);
  stretch_tip_.assign(scene_.nodes.size(), -1);
  int next = static_cast<int>(scene_.nodes.size());
  for (std::size_t i = 0; i < scene_.nodes.size(); ++i)
    if (needs_chain(static_cast<std::int32_t>(i))) stretch_mid_[i] = next++, stretch_tip_[i] = next++;
  for (std::size_t i = 0; i < scene_.nodes.size(); ++i) nodes_.push_back(node_json(static_cast<std::int32_t>(i)));
  for (Json& c : chain_nodes_) nodes_.push_back(std::move(c));
  for (std::int32_t r : scene_.roots)
    if (r >= 0 && static_cast<std::size_t>(r) < scene_.nodes.size()) roots_.push_back(r);
  cameras_and_lights();
  skins();
  animations();

  // The timeline asekit read (glTF has no frame rate), so a re-import keeps it.
  const TimeInfo& ti = scene_.time;
  Json asset_extras = {{"frames_per_second", ti.frames_per_second},
                       {"ticks_per_frame", ti.ticks_per_frame},
                       {"first_frame", ti.first_frame},
                       {"last_frame", ti.last_frame},
                       {"source_format", scene_.format == SourceFormat::kX     ? "x"
                                          : scene_.format == SourceFormat::kAse ? "ase"
                                                                                : "gltf"}};
  Json doc = {{"asset", {{"version", "2.0"}, {"generator", opt_.generator}, {"extras", {{"asekit", asset_extras}}}}}};
  if (!extensions_.empty()) doc["extensionsUsed"] = std::vector<std::string>(extensions_.begin(), extensions_.end());
  if (!roots_.empty()) {
    doc["scene"] = 0;
    doc["scenes"] = Json::array({{{"name", "Scene"}, {"nodes", roots_}}});
    add_extras(doc["scenes"][0], opt_.scene_extras);
  }
  const auto put = [&](const char* key, Json& arr) {
    if (!arr.empty()) doc[key] = std::move(arr);
  };
  put("nodes", nodes_);
  put("meshes", meshes_);
  put("materials", materials_);
  if (!textures_.empty()) {
    doc["samplers"] = Json::array({{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}}});
  }
  put("textures", textures_);
  put("images", images_);
  put("cameras", cameras_);
  put("skins", skins_);
  put("animations", animations_);
  put("accessors", accessors_);
  put("bufferViews", views_);
  if (!lights_.empty()) doc["extensions"] = {{"KHR_lights_punctual", {{"lights", std::move(lights_)}}}};
  while (bin_.size() % 4 != 0) bin_.push_back('\0');
  if (!bin_.empty()) {
    Json buf = {{"byteLength", bin_.size()}};
    if (!opt_.binary) buf["uri"] = percent_encode_uri(opt_.stem + ".bin");
    doc["buffers"] = Json::array({buf});
  }
  // Scene strings are UTF-8 (docs/encodings.md); should one not be, it is
  // replaced by U+FFFD, never silently.
  std::string json;
  try {
    json = doc.dump(-1, ' ', false, Json::error_handler_t::strict);
  } catch (const Json::type_error&) {
    warn("a string is not valid UTF-8: its bad bytes are written as U+FFFD");
    json = doc.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
  if (opt_.binary) {
    while (json.size() % 4 != 0) json.push_back(' ');
    std::string glb;
    const auto u32 = [&](std::size_t v) {
      const std::uint32_t x = static_cast<std::uint32_t>(v);
      glb.append(reinterpret_cast<const char*>(&x), 4);  // glTF is little-endian, as are asekit's targets
    };
    const std::size_t total = 12 + 8 + json.size() + (bin_.empty() ? 0 : 8 + bin_.size());
    if (total > std::min(kMaxGlbBytes, opt_.max_glb_bytes)) {
      result_.error = "the GLB would be " + std::to_string(total) +
                      " bytes, over the format's 4 GiB limit (its lengths are 32-bit); write .gltf instead";
      result_.files.clear();
      return std::move(result_);
    }
    glb.reserve(total);
    u32(0x46546C67u);  // "glTF"
    u32(2);
    u32(total);
    u32(json.size());
    u32(0x4E4F534Au);  // "JSON"
    glb += json;
    if (!bin_.empty()) {
      u32(bin_.size());
      u32(0x004E4942u);  // "BIN\0"
      glb += bin_;
    }
    result_.files[0] = {opt_.stem + ".glb", std::move(glb)};
  } else {
    result_.files[0] = {opt_.stem + ".gltf", std::move(json)};
    if (!bin_.empty()) result_.files.insert(result_.files.begin() + 1, OutputFile{opt_.stem + ".bin", std::move(bin_)});
  }
  result_.ok = true;
  return std::move(result_);
}

}  // namespace

ExportResult export_gltf(const Scene& scene, const ExportOptions& opt) {
  try {
    return Builder(scene, opt).run();
  } catch (const std::exception& e) {
    // Only allocation failures can get here (invalid UTF-8 is handled at the dump).
    ExportResult r;
    r.error = std::string("glTF export failed: ") + e.what();
    return r;
  }
}

}  // namespace asekit::gltf
