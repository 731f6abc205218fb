// The glTF importer's private parts (src/import/import_gltf*.cpp): the
// Importer that maps a gltf::Document (asekit/gltf/reader.h) to a Scene, one
// file per responsibility — import_gltf.cpp (entry, timeline, finishing),
// import_gltf_nodes.cpp (nodes, hierarchy, asekit's helper-node folding,
// cameras and lights), import_gltf_mesh.cpp (meshes and skins),
// import_gltf_materials.cpp (materials, textures, images),
// import_gltf_animation.cpp (animations, clip extras). Not a public header.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "asekit/core/axes.h"
#include "asekit/core/math.h"
#include "asekit/core/text.h"
#include "asekit/gltf/reader.h"
#include "asekit/import/options.h"
#include "asekit/scene/scene.h"

namespace asekit {
namespace gltf_import {

using gltf::as_num;
using gltf::as_uint;
using gltf::empty_array;
using gltf::Json;
using gltf::member;
using gltf::num_array;
using gltf::str;

// CUBICSPLINE segments are resampled at this many linear sub-steps.
inline constexpr int kCubicSteps = 8;
inline constexpr std::size_t kMaxMorphTargets = 1024;
inline constexpr int kMaxTexcoords = 8;

enum class Kind : std::uint8_t { kNone, kCamera, kLight, kSkinnedMesh, kRestJoint, kSkeletonRoot, kStretch, kUnstretch };

inline std::string show(const std::string& s) { return "'" + printable(s) + "'"; }

// extras.asekit of an object, or null.
inline const Json* asekit_extras(const Json& o) {
  const Json* e = member(o, "extras");
  return e ? member(*e, "asekit") : nullptr;
}

// glTF TRS of a node (glTF's own axes), kept for animation rest values.
struct NodeTrs {
  Vec3 t{0.f};
  Quat r{1.f, 0.f, 0.f, 0.f};
  Vec3 s{1.f};
  bool from_matrix = false;
};

struct ImageData {
  bool done = false;
  std::string path, resolved, embedded, mime;
};

// A camera / light property animated through KHR_animation_pointer.
enum class SettingField : std::uint8_t { kYfov, kColor, kIntensity, kInner, kOuter, kNone };
struct Setting {
  bool light = false;
  std::size_t index = 0;  // glTF camera / light index
  SettingField field = SettingField::kNone;
};
struct Curve {
  std::vector<float> times, values;  // timeline seconds; comps values per time
  int comps = 1;
};
// Per (is light, glTF index): one curve per SettingField.
using Curves = std::map<std::pair<bool, std::size_t>, std::array<Curve, 5>>;

// Linear interpolation of a curve at t (held outside its keys).
inline float curve_at(const Curve& c, float t, int comp) {
  const auto& ts = c.times;
  const auto v = [&](std::size_t k) { return c.values[k * static_cast<std::size_t>(c.comps) + static_cast<std::size_t>(comp)]; };
  if (t <= ts.front()) return v(0);
  if (t >= ts.back()) return v(ts.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  const float span = ts[k] - ts[k - 1];
  const float u = span > 0.f ? (t - ts[k - 1]) / span : 1.f;
  return v(k - 1) + (v(k) - v(k - 1)) * u;
}

// Per Scene mesh: morph target deltas (Scene axes) per render vertex, for snapshots.
struct Morph {
  std::vector<std::vector<Vec3>> dpos, dnor;
};

// One glTF primitive's accessor data (glTF axes).
struct Primitive {
  std::string path;              // JSON path of the primitive
  std::uint64_t mode = 4;        // glTF primitive mode
  const Json* attrs = nullptr;
  std::vector<float> pos;        // POSITION, 3 per vertex
  std::size_t n = 0;             // vertices
  std::vector<std::uint32_t> idx;
  Vec3 position(std::uint32_t v) const { return Vec3(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]); }
};

// A Scene mesh (and shape) being built from one glTF mesh.
struct MeshBuild {
  std::uint64_t gm = 0;          // glTF mesh
  std::int64_t gskin = -1;       // glTF skin (−1: none)
  std::string mpath;
  Mat4 rebind{1.f}, unbind{1.f};
  glm::mat3 unbind_n{1.f};
  std::size_t joint_count = 0;
  int uv_channels = 0;
  bool any_color = false;
  std::size_t targets = 0;       // morph targets
  std::vector<float> default_weights;
  bool flip_all = false;         // rewind every triangle
  std::int32_t material_count = 0;
  Mesh mesh;
  Morph morph;
  std::vector<std::array<std::uint16_t, 4>> joint_idx;
  std::vector<Vec4> joint_w;
  bool need_rest_joint = false;
  std::uint32_t max_inf = 0, src_max_inf = 0;
  Shape shape;
  std::int32_t line_material = kNone;
  std::map<std::string, std::uint32_t> group_base;  // attribute set → first render vertex
};

// One animation channel, its target resolved and its keys read.
struct Channel {
  std::string path, sampler_path;  // JSON paths of the channel and its sampler
  std::string target;              // target.path: "translation", "rotation", "scale", "weights", "pointer"
  std::uint64_t gnode = 0;         // glTF node (not for pointers)
  std::int32_t node = kNone;       // Scene node (kNone: pointer, or weights of a folded node)
  bool is_pointer = false;
  Setting setting;                 // pointers: the camera / light setting
  int comps = 0;                   // components per value
  bool cubic = false;
  Interp mode = Interp::kLinear;
  std::size_t per_key = 1;         // values per key time (weights: morph targets)
  std::size_t stride = 0;          // per_key × comps
  std::vector<float> st, sv;       // sample times (file timeline) and st.size() × stride values
};

class Importer {
 public:
  Importer(std::string_view bytes, const ImportOptions& opt, Diagnostics& diags)
      : bytes_(bytes), opt_(opt), diags_(diags) {}
  Scene run();

 private:
  // ---- diagnostics
  void error(std::string_view code, const std::string& path, const std::string& msg) { reader_.error(code, path, msg); }
  void warning(std::string_view code, const std::string& path, const std::string& msg) {
    reader_.warning(code, path, msg);
  }
  void warn_once(std::string_view code, const std::string& key, const std::string& msg) {
    if (warned_.insert(std::string(code) + key).second) diags_.warning(code, SourceLoc{}, msg);
  }
  bool charge(std::uint64_t bytes, const std::string& path) { return reader_.charge(bytes, path); }
  const Json& array(const char* key) { return reader_.array(key); }
  template <class T>
  bool read_accessor(const Json* index_json, const std::string& path, std::vector<T>& out, int& comps,
                     std::size_t& count, bool want_uint = false) {
    return reader_.read_accessor(index_json, path, out, comps, count, want_uint);
  }

  // ---- conversions (glTF is kGL)
  Vec3 cp(const Vec3& p) const { return axes_ == Axes::kGL ? p : convert_point(axes_, to_max_point(Axes::kGL, p)); }
  Mat4 cm(const Mat4& m) const {
    return axes_ == Axes::kGL ? m : convert_matrix(axes_, to_max_matrix(Axes::kGL, m));
  }
  Vec2 cuv(const Vec2& uv) const { return axes_ == Axes::kGL ? uv : convert_uv(axes_, to_max_uv(Axes::kGL, uv)); }
  static Vec3 max_point(const Vec3& p) { return to_max_point(Axes::kGL, p); }
  // rotation_from_matrix(to_max_matrix(kGL, mat4_cast(q))) without the
  // matrices: the basis change P is a proper rotation, so P·R(q)·Pᵀ is R of
  // (w, P·v), and rotation_from_matrix reads the conjugate (animation.h).
  static Quat max_rotation(const Quat& q) {
    static const glm::mat3 kP = glm::transpose(glm::mat3(axes_basis(Axes::kGL)));
    const Vec3 v = kP * Vec3(q.x, q.y, q.z);
    return glm::normalize(Quat(q.w, -v.x, -v.y, -v.z));
  }
  static Vec3 max_scale(const Vec3& s) {
    // Scale factors follow the axis permutation without its signs.
    const Vec3 p = to_max_point(Axes::kGL, Vec3(1.f, 2.f, 3.f));
    Vec3 out;
    for (int i = 0; i < 3; ++i) out[i] = s[static_cast<int>(std::lround(std::abs(p[i]))) - 1];
    return out;
  }

  // ---- stages
  void import_materials();
  std::vector<bool> wire_material_;  // per glTF material: asekit's wire-colour stand-in (role "wire_color")
  const ImageData& image(std::uint64_t index);
  void resolve_image(const gltf::ImageSource& src, const std::string& path, ImageData& img);
  bool texture_map(const Json* info, MapKind kind, const std::string& path, TextureMap& out);
  void read_nodes();
  void read_role(const Json& gnode, Node& node);
  void build_hierarchy();
  void link_children();
  std::vector<std::vector<std::int32_t>> children_and_worlds();
  void fold_helpers(const std::vector<std::vector<std::int32_t>>& kids);
  void fold_chains(const std::vector<std::vector<std::int32_t>>& kids);
  void make_nodes(const std::vector<std::vector<std::int32_t>>& kids);
  void read_node_extras(const Json& gnode, std::size_t scene_index);
  void attach_content();
  std::pair<std::int32_t, std::int32_t> build_mesh(std::uint64_t gm, std::int64_t gskin, bool flip);
  Mat4 skin_rebind(std::int64_t gskin);
  void scan_primitives(const Json& gmesh, const Json& prims, MeshBuild& b);
  bool read_primitive(const Json& p, const MeshBuild& b, Primitive& out);
  bool read_indices(const Json& p, Primitive& out);
  void add_lines(const Json& p, const Primitive& prim, MeshBuild& b);
  bool triangle_list(const Primitive& prim, std::vector<std::uint32_t>& tris);
  bool read_normals(const Primitive& prim, const MeshBuild& b, std::vector<float>& nor);
  void add_triangles(const Json& p, const Primitive& prim, MeshBuild& b);
  bool optional_attribute(const Primitive& prim, const char* name, int want_comps, std::vector<float>& out,
                          int* got = nullptr);
  void add_vertices(const Primitive& prim, const std::vector<std::uint32_t>& src, const std::vector<float>* nor,
                    MeshBuild& b);
  void add_morph_deltas(const Json& p, const Primitive& prim, const std::vector<std::uint32_t>& src,
                        std::uint32_t base, MeshBuild& b);
  void add_influences(const Primitive& prim, const std::vector<std::uint32_t>& src, MeshBuild& b);
  void add_vertex_influences(std::vector<std::pair<float, std::uint32_t>>& cur, MeshBuild& b);
  void add_submesh(const Json& p, const Primitive& prim, const std::vector<std::uint32_t>& tris, std::uint32_t base,
                   bool has_normals, MeshBuild& b);
  void build_skin(MeshBuild& b, std::int32_t mi);
  std::int32_t finish_mesh(MeshBuild& b);
  void import_cameras_lights();
  Camera read_camera(const Json& c, std::size_t index);  // /cameras/index
  Light read_light(const Json& l, std::size_t index);    // KHR_lights_punctual's lights[index]
  // The scene node that carries node g's camera or light (kNone: none): a camera /
  // light node of asekit's own export folds into its parent; any other node gets
  // a ".view" child turned by `view_fix`.
  std::int32_t view_node(std::size_t g, const Mat4& view_fix);
  void import_animations();
  void import_animation(const Json& an, std::size_t ai);
  bool channel_target(const Json& ch, const Json& samplers, Channel& c, std::uint64_t& si);
  std::size_t weights_per_key(std::uint64_t gnode) const;
  bool channel_samples(const Json& s, Channel& c, double& last);
  bool resample(const std::vector<float>& times, const std::vector<float>& values, Channel& c);
  void settings_channel(Channel& c, double start, Curves& curves);
  void weights_channel(const Channel& c, double start);
  NodeTracks new_track(std::int32_t node, std::size_t gtop, const std::string& cpath);
  void node_channel(const Channel& c, double start, Clip& clip, std::unordered_map<std::int32_t, std::size_t>& track_of);
  void read_clip_extras(const Json& extras, const std::string& path, Clip& clip);
  void settings_tracks(const Curves& curves, Clip& clip);
  Setting parse_pointer(const std::string& pointer) const;
  void import_time();
  void read_scene_extras();
  void finish_nodes();

  std::string_view bytes_;
  const ImportOptions& opt_;
  Diagnostics& diags_;
  Axes axes_ = Axes::kGL;
  Scene scene_;
  gltf::Reader reader_{diags_};
  std::string model_dir_;
  std::set<std::string> warned_;
  std::vector<ImageData> images_;
  // Nodes.
  std::size_t gcount_ = 0;
  std::vector<std::int32_t> gparent_;   // glTF parent per glTF node
  std::vector<Kind> role_;
  std::vector<std::int32_t> scene_of_;  // glTF node → Scene node (kNone: folded)
  std::vector<std::int64_t> source_node_;
  // asekit's stretch chains (node → ".stretch" → ".unstretch", docs/gltf.md):
  // per glTF node, the chain's top node (kNone: not in a chain).
  std::vector<std::int32_t> chain_top_;
  std::vector<std::int32_t> chain_stretch_;  // per glTF top node: its ".stretch" node (kNone: none)
  std::vector<NodeTrs> trs_;
  std::vector<Mat4> glocal_, gworld_;   // glTF axes
  std::vector<std::int32_t> mesh_of_node_;  // Scene mesh shown by each glTF node (morph weights)
  std::vector<std::int64_t> gmesh_of_node_;
  std::map<std::tuple<std::uint64_t, std::int64_t, bool>, std::pair<std::int32_t, std::int32_t>> built_;
  std::vector<Morph> morph_;            // per Scene mesh
  std::vector<bool> explicit_kind_;
  std::vector<std::uint64_t> morph_count_;  // per Scene mesh
  // Per glTF camera / light: the Scene nodes carrying it (settings tracks).
  std::vector<std::vector<std::int32_t>> camera_nodes_, light_nodes_;
  std::vector<double> camera_aspect_;  // glTF aspectRatio, 0 when absent
  std::vector<std::int32_t> shape_material_;  // per Scene shape: the material of its first line primitive
};

}  // namespace gltf_import
}  // namespace asekit
