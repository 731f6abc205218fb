// The glTF exporter's private parts (src/gltf/export*.cpp): the Builder that
// turns a Scene into glTF JSON plus one binary buffer, one file per
// responsibility — export.cpp (the stages and the container),
// export_materials.cpp (materials, textures), export_meshes.cpp (meshes,
// shapes), export_nodes.cpp (nodes, TRS and stretch chains, cameras, lights),
// export_skins.cpp, export_animation.cpp. Not a public header.
#pragma once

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
#include "asekit/core/math.h"
#include "asekit/core/text.h"
#include "asekit/gltf/writer.h"

#include "asekit/gltf/export.h"

namespace asekit::gltf::export_detail {

using Json = nlohmann::ordered_json;

// The animation sample budget (node samples for the whole export): at least
// this many, else this many per key of the input.
inline constexpr std::size_t kMinSampleBudget = std::size_t{1} << 20;
inline constexpr std::size_t kSamplesPerKey = 256;
// GLB stores its lengths as 32-bit (glTF 2.0 "GLB File Format Specification").
inline constexpr std::size_t kMaxGlbBytes = 0xFFFFFFFFu;

// Below this a local's upper 3x3 is taken as exactly T·R·S (shear-free).
inline constexpr float kTrsResidual = 1e-4f;

// Floats as JSON numbers that print as the shortest decimal of the float, not
// of the double it widens to.
inline double num(float v) {
  if (!std::isfinite(v)) return 0.0;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}

inline Json vec(std::initializer_list<float> v) {
  Json a = Json::array();
  for (float f : v) a.push_back(num(f));
  return a;
}

// A colour channel / factor as glTF allows it: in [0, 1], `fallback` when not finite.
inline float unit(float v, float fallback = 0.f) { return std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : fallback; }

// A plain material of one colour, no metal (wire-colour stand-ins, shape lines).
inline Json colour_material(const std::string& name, const Vec3& c, float fallback) {
  return {{"name", name},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", vec({unit(c.r, fallback), unit(c.g, fallback), unit(c.b, fallback), 1.f})},
            {"metallicFactor", 0.0},
            {"roughnessFactor", 1.0}}}};
}

// A local (glm column-vector) matrix as glTF TRS: T·R·S with unit R, from
// asekit::decompose (scene/animation.h: its rotation is Max's, the conjugate
// of glTF's; its degenerate-axis rule completes R). A negative determinant
// becomes a negative scale on all three axes so that R stays a proper rotation
// (glTF allows negative scale). A stretch off the node's axes (shear, which
// TRS cannot hold) keeps the stretch's diagonal as scale; `residual` is the
// largest absolute difference between the local's upper 3x3 and R·S (1e30
// when not finite). A non-finite axis counts as a zero one, a non-finite
// translation as the origin.
struct Trs {
  Vec3 t{0.f};
  Quat r{1.f, 0.f, 0.f, 0.f};
  Vec3 s{1.f};
  float residual = 0.f;
};

inline Trs decompose_trs(const Mat4& m) {
  Mat4 finite_axes = m;
  for (int c = 0; c < 3; ++c)
    if (!is_finite(Vec3(m[c]))) finite_axes[c] = Vec4(0.f);
  const TransformParts p = decompose(finite_axes);
  Trs out;
  out.t = is_finite(p.position) ? p.position : Vec3(0.f);
  out.r = glm::conjugate(p.rotation);
  out.s = p.scale;
  if (p.scale_axis != Quat(1.f, 0.f, 0.f, 0.f)) {
    const glm::mat3 u = glm::mat3_cast(glm::conjugate(p.scale_axis));
    const glm::mat3 stretch = u * glm::mat3(p.scale.x, 0.f, 0.f, 0.f, p.scale.y, 0.f, 0.f, 0.f, p.scale.z) *
                              glm::transpose(u);
    out.s = Vec3(stretch[0][0], stretch[1][1], stretch[2][2]);
  }
  const glm::mat3 a(m);
  const glm::mat3 back = glm::mat3_cast(out.r) * glm::mat3(out.s.x, 0.f, 0.f, 0.f, out.s.y, 0.f, 0.f, 0.f, out.s.z);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      const float d = std::abs(back[c][r] - a[c][r]);
      out.residual = std::max(out.residual, std::isfinite(d) ? d : 1e30f);
    }
  return out;
}

// A local as the stretch chain's parts: local = T · R · V · diag(s) · Vᵀ
// (core/math.h polar_decompose), V the frame closest to `prefer`.
struct Chain {
  Vec3 t{0.f};
  Quat r{1.f, 0.f, 0.f, 0.f}, v{1.f, 0.f, 0.f, 0.f};
  Vec3 s{1.f};
};
inline Chain decompose_chain(const Mat4& m, const Quat& prefer) {
  Chain c;
  c.t = is_finite(Vec3(m[3])) ? Vec3(m[3]) : Vec3(0.f);
  const Polar p = polar_decompose(glm::mat3(m), glm::mat3_cast(prefer));
  c.r = glm::normalize(glm::quat_cast(p.rotation));
  c.v = glm::normalize(glm::quat_cast(p.axes));
  if (glm::dot(c.v, prefer) < 0.f) c.v = -c.v;
  c.s = p.scale;
  return c;
}

// One clip's samples per animated node (a) and time (k), at a * nt + k:
// translation, rotation, scale, and the stretch chain's axes (av).
struct ClipSamples {
  std::vector<std::int32_t> animated;  // Scene nodes with a track
  std::size_t nt = 0;
  std::vector<Vec3> tv, sv;
  std::vector<Quat> rv, av;
};

// The glTF animation being built: its channels and samplers, and the clip's
// times (seconds from its start) with their accessor (−1 until first used).
struct ChannelSet {
  Json channels = Json::array(), samplers = Json::array();
  std::vector<float> times;
  int input = -1;
};

class Builder {
 public:
  Builder(const Scene& s, const ExportOptions& o) : scene_(s), opt_(o) {}
  ExportResult run();

 private:
  // Binary buffer.
  int add_view(const void* data, std::size_t size, int target) { return writer_.add_view(data, size, target); }
  int add_accessor(int view, int component, std::size_t count, const char* type, Json min = {}, Json max = {},
                   bool normalized = false) {
    return writer_.add_accessor(view, component, count, type, std::move(min), std::move(max), normalized);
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

  // A warning with its code (export.h), each distinct message once.
  void warn(std::string_view code, std::string message) {
    if (!warned_.insert(message).second) return;
    result_.diagnostics.warning(code, {}, std::move(message));
  }
  // Refuses the export: the error with its code, no files.
  ExportResult fail(std::string_view code, std::string message) {
    result_.diagnostics.error(code, {}, std::move(message));
    result_.files.clear();
    return std::move(result_);
  }

  // ExportOptions' extra keys: the members of `text` (a JSON object) added to
  // target's extras; asekit's own "asekit" key is never replaced.
  void add_extras(Json& target, const std::string& text) {
    if (text.empty()) return;
    Json add = Json::parse(text, nullptr, false);
    if (!add.is_object()) {
      warn("gltf.extras", "extras that are not a JSON object were dropped");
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
  Json vertex_attributes(const Mesh& m, bool skinned, const Mat4* bake, std::vector<Vec3>& pos);
  void skin_attributes(const Skin& sk, std::size_t n, Json& attrs);
  Json morph_targets(const Mesh& m, bool skinned, const Mat4* bake, const std::vector<Vec3>& pos, bool with_normals);
  int index_accessor(std::span<const std::uint32_t> src, std::uint32_t hi, bool flip);
  int wire_material(std::int32_t node);
  void cameras_and_lights();
  void skins();
  int skeleton_root(std::int32_t root);
  Mat4 rest_rebind(const Skin& sk) const;
  void animations();
  std::vector<double> clip_times(const Clip& clip, double t0, double t1, double rate, std::size_t& budget);
  ClipSamples sample_clip(const Clip& clip, const std::vector<double>& times, std::vector<Mat4>& locals,
                          std::vector<Mat4>& worlds);
  int time_input(ChannelSet& cs);
  void add_channel(ChannelSet& cs, int node, const char* path, const void* data, std::size_t bytes, std::size_t count,
                   const char* type, int input);
  void quat_channel(ChannelSet& cs, int node, const std::vector<Quat>& values, std::size_t a, bool conjugate);
  void node_channels(const ClipSamples& s, ChannelSet& cs);
  void morph_channels(double t0, ChannelSet& cs);
  void settings_channels(const Clip& clip, const std::vector<double>& times, const std::function<int()>& input,
                         Json& samplers, Json& channels);
  Json node_json(std::int32_t i);
  bool needs_chain(std::int32_t i);

  const Scene& scene_;
  const ExportOptions& opt_;
  ExportResult result_;
  std::set<std::string> warned_;
  BufferWriter writer_;
  Json meshes_ = Json::array(), materials_ = Json::array(),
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

}  // namespace asekit::gltf::export_detail
