// x::Document → Scene (asekit/import/import_x.h).
#include "asekit/import/import_x.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "asekit/core/axes.h"
#include "asekit/core/file.h"
#include "asekit/core/text.h"
#include "asekit/import/resolve.h"
#include "asekit/x/parser.h"
#include "text_import.h"

namespace asekit {
namespace {

constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();
// Largest difference between a matrix key and its S·R·T rebuild before the
// lost shear is reported.
constexpr float kShearTolerance = 1e-3f;
// Below this last key tick a file without AnimTicksPerSecond is frame-keyed.
constexpr std::uint64_t kFrameKeyedLimit = 240;

using x::report;

// Names → indices with an exact match first, then an ASCII case-insensitive one.
class NameIndex {
 public:
  void add(const std::string& name, std::int32_t index) {
    exact_.emplace(name, index);  // first wins
    folded_.emplace(to_lower_ascii(name), index);
  }
  std::int32_t find(const std::string& name) const {
    if (auto it = exact_.find(name); it != exact_.end()) return it->second;
    if (auto it = folded_.find(to_lower_ascii(name)); it != folded_.end()) return it->second;
    return kNone;
  }

 private:
  std::unordered_map<std::string, std::int32_t> exact_, folded_;
};

// One SkinWeights entry: file vertex, joint, weight as written.
struct Influence {
  std::uint32_t vertex;
  std::uint16_t joint;
  float weight;
};

class Importer {
 public:
  Importer(const x::Document& doc, const ImportOptions& opt, Diagnostics& diags)
      : doc_(doc), opt_(opt), diags_(diags) {}
  Scene run();

 private:
  // File (D3D) → Max: the y/z swap; then Max → Scene::axes.
  Mat4 to_max(const Mat4& m) const { return convert_matrix(Axes::kD3D, m); }
  Mat4 cm(const Mat4& m) const { return opt_.axes == Axes::kD3D ? m : convert_matrix(opt_.axes, to_max(m)); }
  Vec3 cp(const Vec3& p) const {
    return opt_.axes == Axes::kD3D ? p : convert_point(opt_.axes, convert_point(Axes::kD3D, p));
  }
  // X UVs have their origin at the top left, as d3d / gl Scene UVs do.
  Vec2 cuv(const Vec2& uv) const { return opt_.axes == Axes::kMax ? Vec2(uv.x, 1.f - uv.y) : uv; }
  bool flip_winding() const { return axes_flip_winding(Axes::kD3D) != axes_flip_winding(opt_.axes); }

  void import_time();
  void import_materials();
  void create_nodes();
  // build_mesh and its steps, in order.
  struct FaceData {                         // per face of the document mesh
    std::vector<std::uint32_t> first;       // offsets into the face index list (count + 1)
    std::vector<char> good;                 // usable (3+ corners, indices in range)
    std::vector<std::uint32_t> normal_first;  // MeshNormals face offsets; empty: not usable
    std::vector<Vec3> decl_normals;         // DeclData NORMAL per file vertex, or empty
    std::vector<std::int32_t> material;     // Scene material (kNone for bad faces)
  };
  std::int32_t build_mesh(std::size_t doc_mesh);
  std::vector<char> usable_faces(const x::Mesh& src, const std::vector<std::uint32_t>& first);
  std::vector<std::uint32_t> normal_face_offsets(const x::Mesh& src);
  std::vector<std::vector<Vec2>> vertex_uvs(const x::Mesh& src, std::vector<Vec3>& decl_normals);
  std::vector<Vec4> vertex_colors(const x::Mesh& src);
  std::vector<std::int32_t> face_materials(std::size_t doc_mesh, const std::vector<char>& good);
  void weld_faces(const x::Mesh& src, const FaceData& fd, Mesh& mesh);
  void attach_meshes();
  void import_skin(std::size_t doc_mesh, std::int32_t scene_mesh);
  std::vector<Influence> collect_influences(const x::Mesh& src, Skin& skin, std::size_t& oob);
  void import_animation();
  Clip import_clip(std::size_t set);
  void read_key(const x::AnimationKey& k, NodeTracks& t, double& t0, double& t1);
  ResolvedTexture resolve(const std::string& path, const x::Location& loc);
  std::int32_t add_material(const x::Material& m);
  double choose_ticks_per_second();
  std::vector<RawText> raw_strings() const;
  // A name of the file for a message: converted to UTF-8 like the Scene's.
  std::string show(const std::string& s) const { return "'" + printable(text_.decode(s).utf8) + "'"; }

  const x::Document& doc_;
  const ImportOptions& opt_;
  Diagnostics& diags_;
  Scene scene_;
  std::string model_dir_;
  double tps_ = 4800.0;          // ticks per second used for every key (choose_ticks_per_second)
  std::size_t alpha_zero_ = 0;  // materials whose faceColor alpha 0 was taken as opaque
  x::Location alpha_zero_loc_;
  text::TextDecoder text_;
  std::unordered_set<std::string> warned_paths_;
  NameIndex frame_names_, material_names_;
  // Per doc mesh: its Scene mesh, and the Scene material of each list entry.
  std::vector<std::int32_t> scene_mesh_of_;
  std::vector<std::vector<std::int32_t>> entry_material_;
};

Scene Importer::run() {
  scene_.format = SourceFormat::kX;
  scene_.axes = opt_.axes;
  if (!opt_.model_path.empty()) {
    scene_.source_path = opt_.model_path;
    model_dir_ = std::filesystem::path(opt_.model_path).parent_path().string();
    if (model_dir_.empty()) model_dir_ = ".";
  }
  tps_ = choose_ticks_per_second();
  text_ = prepare_text(raw_strings(), TextEncoding::kBytes, opt_.encoding, scene_, diags_);
  import_materials();
  if (alpha_zero_ > 0)
    report(diags_, Severity::kNote, "scene.x-alpha-zero", alpha_zero_loc_,
           std::to_string(alpha_zero_) +
               " material(s) with faceColor alpha 0 drawn opaque, as Direct3D draws them without alpha blending");
  create_nodes();
  scene_mesh_of_.assign(doc_.meshes.size(), kNone);
  for (std::size_t i = 0; i < doc_.meshes.size(); ++i) scene_mesh_of_[i] = build_mesh(i);
  attach_meshes();
  for (std::size_t i = 0; i < doc_.meshes.size(); ++i)
    if (!doc_.meshes[i].skin_weights.empty()) import_skin(i, scene_mesh_of_[i]);
  import_animation();
  import_time();
  decode_scene_text(scene_, text_);
  return std::move(scene_);
}

// Ticks per second: --ticks-per-second, else AnimTicksPerSecond, else
// D3DX's 4800, except for FRAME-keyed files (docs/x-notes.md "Time"): no
// AnimTicksPerSecond, keys on whole ticks, and a last key below 240 (the
// animation would play for under 1/20 s at 4800, as Blitz3D's mak_running.x
// with keys 0..23 does): then the keys are frames at 30 per second.
double Importer::choose_ticks_per_second() {
  if (opt_.ticks_per_second > 0.0 && std::isfinite(opt_.ticks_per_second)) return opt_.ticks_per_second;
  if (doc_.has_ticks_per_second) return doc_.ticks_per_second > 0 ? doc_.ticks_per_second : 4800.0;
  std::uint64_t last = 0;
  std::size_t keys = 0;
  x::Location where;
  for (const x::AnimationSet& set : doc_.animation_sets)
    for (const x::Animation& an : set.animations)
      for (const x::AnimationKey& k : an.keys) {
        for (const auto tick : k.ticks) last = std::max<std::uint64_t>(last, tick);
        keys += k.ticks.size();
        if (keys > 0 && where.loc.line == 0) where = k.loc;
      }
  if (keys < 3 || last == 0 || last >= kFrameKeyedLimit) return 4800.0;
  report(diags_, Severity::kNote, "scene.x-frame-keys", where,
         "no AnimTicksPerSecond and keys end at tick " + std::to_string(last) +
             ": keys taken as frames at 30 per second (--ticks-per-second overrides)");
  return 30.0;
}

// Frame, mesh, material and animation set names and TextureFilename strings:
// everything that reaches the Scene.
std::vector<RawText> Importer::raw_strings() const {
  std::vector<RawText> out;
  auto add = [&](const std::string& s, const char* what, const x::Location& at) {
    out.push_back({s, what, at.loc, at.byte});
  };
  auto add_material = [&](const x::Material& m) {
    add(m.name, "material name", m.loc);
    for (const std::string& f : m.texture_filenames) add(f, "TextureFilename", m.loc);
  };
  for (const x::Frame& f : doc_.frames) add(f.name, "frame name", f.loc);
  for (const x::Material& m : doc_.materials) add_material(m);
  for (const x::Mesh& m : doc_.meshes) {
    add(m.name, "mesh name", m.loc);
    for (const x::MaterialEntry& e : m.material_list.entries)
      if (!e.is_reference) add_material(e.material);
  }
  for (const x::AnimationSet& a : doc_.animation_sets) add(a.name, "animation set name", a.loc);
  return out;
}

void Importer::import_time() {
  const double tps = tps_;
  TimeInfo& t = scene_.time;
  t.ticks_per_frame = std::max(1, static_cast<int>(std::lround(tps / 30.0)));
  t.frames_per_second = tps / t.ticks_per_frame;
  t.first_frame = 0;
  double end_s = 0.0;
  for (const Clip& c : scene_.animation.clips) end_s = std::max(end_s, c.end_s);
  // Ticks are DWORDs: a hostile file can put the end beyond int's range.
  t.last_frame = static_cast<int>(std::clamp(std::ceil(end_s * t.frames_per_second - 1e-6), 0.0, 2e9));
}

ResolvedTexture Importer::resolve(const std::string& path, const x::Location& loc) {
  if (!opt_.resolve_textures || path.empty()) return {};
  const std::string decoded = text_.decode(path).utf8;
  std::string refused;
  ResolvedTexture found = resolve_texture_name(decoded, path, model_dir_, opt_.search_paths, &refused);
  if (found.path.empty() && warned_paths_.insert(path).second) {
    if (!refused.empty())
      report(diags_, Severity::kWarning, "scene.texture-outside", loc,
             "texture " + show(decoded) + " leads outside the allowed folders (" + show(refused) + "); refused");
    else
      report(diags_, Severity::kWarning, "scene.texture-not-found", loc,
             "texture " + show(decoded) + " not found; kept as written");
  }
  return found;
}

std::int32_t Importer::add_material(const x::Material& m) {
  Material out;
  out.name = m.name;
  out.material_class = "X";
  out.diffuse = Vec3(m.face_color);
  out.ambient = out.diffuse;
  // Direct3D blends only when the application turns alpha blending on, and
  // the SDK viewers draw meshes opaque: alpha 0 (invisible under blending,
  // never what an author means) is an unused field. Other alphas are kept as
  // the transparency an application that blends would show (docs/x-notes.md).
  out.opacity = m.face_color.a;
  if (out.opacity == 0.f) {
    out.opacity = 1.f;
    if (alpha_zero_++ == 0) alpha_zero_loc_ = m.loc;
  }
  out.specular = m.specular;
  out.shine = std::clamp(m.power / 100.f, 0.f, 1.f);
  if (!std::isfinite(out.shine)) out.shine = 0.f;
  out.shine_strength = (m.power > 0.f && glm::dot(m.specular, m.specular) > 0.f) ? 1.f : 0.f;
  out.emissive = m.emissive;
  for (const std::string& f : m.texture_filenames) {
    TextureMap t;
    t.kind = MapKind::kDiffuse;
    t.path = f;
    const ResolvedTexture r = resolve(f, m.loc);
    t.resolved = r.path;
    t.matched = r.matched;
    out.maps.push_back(std::move(t));
  }
  const auto index = static_cast<std::int32_t>(scene_.materials.size());
  scene_.materials.push_back(std::move(out));
  if (!m.name.empty()) material_names_.add(m.name, index);
  return index;
}

void Importer::import_materials() {
  for (const x::Material& m : doc_.materials) add_material(m);
  entry_material_.resize(doc_.meshes.size());
  for (std::size_t i = 0; i < doc_.meshes.size(); ++i) {
    for (const x::MaterialEntry& e : doc_.meshes[i].material_list.entries)
      entry_material_[i].push_back(e.is_reference ? kNone : add_material(e.material));
  }
  // References resolve after every material is known (they may point forward).
  for (std::size_t i = 0; i < doc_.meshes.size(); ++i) {
    const auto& entries = doc_.meshes[i].material_list.entries;
    for (std::size_t k = 0; k < entries.size(); ++k) {
      if (!entries[k].is_reference) continue;
      const std::int32_t m = material_names_.find(entries[k].reference.name);
      if (m == kNone)
        report(diags_, Severity::kWarning, "scene.material-ref", entries[k].reference.loc,
               "material reference " + show(entries[k].reference.name) + " names no material");
      entry_material_[i][k] = m;
    }
  }
  scene_.top_level_materials = scene_.materials.size();
}

void Importer::create_nodes() {
  std::unordered_set<std::string> bones;
  for (const x::Mesh& m : doc_.meshes)
    for (const x::SkinWeights& s : m.skin_weights) bones.insert(s.bone);
  scene_.nodes.resize(doc_.frames.size());
  for (std::size_t i = 0; i < doc_.frames.size(); ++i) {
    const x::Frame& f = doc_.frames[i];
    Node& n = scene_.nodes[i];
    n.name = f.name.empty() ? "frame" + std::to_string(i) : f.name;
    n.parent = f.parent;
    n.kind = NodeKind::kFrame;
    n.local = cm(f.transform);
    frame_names_.add(n.name, static_cast<std::int32_t>(i));
  }
  // A bone may be named with another case than its frame: mark through the lookup.
  for (const std::string& b : bones) {
    const std::int32_t i = frame_names_.find(b);
    if (i != kNone) scene_.nodes[i].kind = NodeKind::kBone;
  }
}

// Smooth area-weighted vertex normals of the usable faces (in the file's
// convention), for faces whose file normals cannot be used.
std::vector<Vec3> smooth_normals(const x::Mesh& src, const std::vector<std::uint32_t>& first,
                                 const std::vector<char>& good) {
  std::vector<Vec3> computed(src.vertices.size(), Vec3(0.f));
  for (std::size_t f = 0; f < good.size(); ++f) {
    if (!good[f]) continue;
    const std::uint32_t* idx = &src.faces.face_indices[first[f]];
    const Vec3& a = src.vertices[idx[0]];
    for (std::uint32_t j = 1; j + 1 < src.faces.face_sizes[f]; ++j) {
      // Left-handed, clockwise front: the front normal is (c − a) × (b − a).
      const Vec3 n = glm::cross(src.vertices[idx[j + 1]] - a, src.vertices[idx[j]] - a);
      for (std::uint32_t c : {idx[0], idx[j], idx[j + 1]}) computed[c] += n;
    }
  }
  for (Vec3& n : computed) n = normalize_or(n, Vec3(0.f, 1.f, 0.f));
  return computed;
}

// Offsets of each face into a flat index array (face_count + 1 entries).
std::vector<std::uint32_t> face_offsets(const x::FaceList& faces) {
  const std::size_t nf = faces.face_count();
  std::vector<std::uint32_t> first(nf + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) first[f + 1] = first[f] + faces.face_sizes[f];
  return first;
}

// Which faces are usable (3+ corners, vertex indices in range); bad ones are
// reported once per mesh with a count.
std::vector<char> Importer::usable_faces(const x::Mesh& src, const std::vector<std::uint32_t>& first) {
  const auto nv = static_cast<std::uint32_t>(src.vertices.size());
  const std::size_t nf = src.faces.face_count();
  std::vector<char> good(nf, 1);
  std::size_t bad = 0, first_bad = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t k = src.faces.face_sizes[f];
    bool ok = k >= 3;
    for (std::uint32_t j = 0; ok && j < k; ++j) ok = src.faces.face_indices[first[f] + j] < nv;
    if (!ok) {
      if (bad++ == 0) first_bad = f;
      good[f] = 0;
    }
  }
  if (bad)
    report(diags_, Severity::kError, "scene.face-index", src.loc,
           std::to_string(bad) + " face(s) of mesh " + show(src.name) + " (first: face " + std::to_string(first_bad) +
               ") have fewer than 3 corners or vertex indices past the " + std::to_string(nv) + " vertices; dropped");
  return good;
}

// MeshNormals' face offsets when its face list matches the mesh's, else empty
// (with a warning when it exists but does not match: normals are computed).
std::vector<std::uint32_t> Importer::normal_face_offsets(const x::Mesh& src) {
  const x::MeshNormals& mn = src.normals;
  const std::size_t nf = src.faces.face_count();
  if (src.has_normals && mn.faces.face_count() == nf) return face_offsets(mn.faces);
  if (src.has_normals)
    report(diags_, Severity::kWarning, "scene.normals", mn.loc,
           "MeshNormals has " + std::to_string(mn.faces.face_count()) + " faces, the mesh " + std::to_string(nf) +
               "; normals computed");
  return {};
}

// UV sets per file vertex: MeshTextureCoords, else a DeclData TEXCOORD FLOAT2
// (a DeclData NORMAL FLOAT3 fills `decl_normals` when there is no MeshNormals).
std::vector<std::vector<Vec2>> Importer::vertex_uvs(const x::Mesh& src, std::vector<Vec3>& decl_normals) {
  const auto nv = static_cast<std::uint32_t>(src.vertices.size());
  std::vector<std::vector<Vec2>> uvsets;
  for (const auto& t : src.texcoords) uvsets.push_back(t);
  for (const x::DeclData& dd : src.decl_data) {
    static constexpr std::uint32_t kTypeDwords[17] = {1, 2, 3, 4, 1, 1, 1, 2, 1, 1, 2, 1, 2, 1, 1, 1, 2};
    std::uint32_t stride = 0;
    bool known = true;
    for (const auto& e : dd.elements) {
      if (e.type >= 17) known = false;
      else stride += kTypeDwords[e.type];
    }
    if (!known || stride == 0 || dd.data.size() != static_cast<std::size_t>(stride) * nv) {
      report(diags_, Severity::kWarning, "scene.decldata", dd.loc, "DeclData layout does not match the vertices; ignored");
      continue;
    }
    std::uint32_t off = 0;
    for (const auto& e : dd.elements) {
      auto fl = [&](std::uint32_t v, std::uint32_t k) { return std::bit_cast<float>(dd.data[v * stride + off + k]); };
      if (e.usage == 5 && e.type == 1 && src.texcoords.empty()) {  // TEXCOORD, FLOAT2
        std::vector<Vec2> uv(nv);
        for (std::uint32_t v = 0; v < nv; ++v) uv[v] = Vec2(fl(v, 0), fl(v, 1));
        uvsets.push_back(std::move(uv));
      } else if (e.usage == 3 && e.type == 2 && !src.has_normals && decl_normals.empty()) {  // NORMAL, FLOAT3
        decl_normals.resize(nv);
        for (std::uint32_t v = 0; v < nv; ++v) decl_normals[v] = Vec3(fl(v, 0), fl(v, 1), fl(v, 2));
      }
      off += kTypeDwords[e.type];
    }
  }
  for (auto& uv : uvsets) {
    if (uv.size() < nv) {
      report(diags_, Severity::kWarning, "scene.texcoords", src.loc,
             "MeshTextureCoords has " + std::to_string(uv.size()) + " entries for " + std::to_string(nv) +
                 " vertices; the rest get (0, 0)");
      uv.resize(nv, Vec2(0.f));
    }
  }
  return uvsets;
}

// MeshVertexColors per file vertex (white where none is given); empty without.
std::vector<Vec4> Importer::vertex_colors(const x::Mesh& src) {
  const auto nv = static_cast<std::uint32_t>(src.vertices.size());
  std::vector<Vec4> colors;
  if (src.colors.empty()) return colors;
  colors.assign(nv, Vec4(1.f));
  std::size_t oob = 0;
  for (const auto& c : src.colors) {
    if (c.index < nv) colors[c.index] = c.color;
    else ++oob;
  }
  if (oob)
    report(diags_, Severity::kError, "scene.color-index", src.loc,
           std::to_string(oob) + " vertex colour(s) name vertices past the end; ignored");
  return colors;
}

// MeshMaterialList → the Scene material of each usable face (kNone for the
// others); the last face material repeats when the list is short.
std::vector<std::int32_t> Importer::face_materials(std::size_t mi, const std::vector<char>& good) {
  const x::Mesh& src = doc_.meshes[mi];
  const std::size_t nf = good.size();
  const auto& fm = src.material_list.face_materials;
  const auto& entries = entry_material_[mi];
  if (src.has_material_list && !fm.empty() && fm.size() != nf && fm.size() != 1)
    report(diags_, Severity::kWarning, "scene.material-count", src.material_list.loc,
           std::to_string(fm.size()) + " face materials for " + std::to_string(nf) + " faces; the last repeats");
  std::vector<std::int32_t> out(nf, kNone);
  if (fm.empty()) return out;
  bool warned = false;
  for (std::size_t f = 0; f < nf; ++f) {
    if (!good[f]) continue;
    const std::uint32_t m = fm[std::min(f, fm.size() - 1)];
    if (m < entries.size()) {
      out[f] = entries[m];
      continue;
    }
    if (!warned)
      report(diags_, Severity::kError, "scene.material-index", src.material_list.loc,
             "face material " + std::to_string(m) + " past the " + std::to_string(entries.size()) + " materials");
    warned = true;
  }
  return out;
}

// Render vertices, one per (vertex, MeshNormals corner) pair, and the
// triangles (fans of each face, rewound when the handedness flips) grouped
// into one Submesh per material in ascending order.
void Importer::weld_faces(const x::Mesh& src, const FaceData& fd, Mesh& mesh) {
  const x::MeshNormals& mn = src.normals;
  const std::size_t nf = fd.good.size();
  const bool normals_match = !fd.normal_first.empty();
  auto file_normals_ok = [&](std::size_t f) {
    if (!normals_match || mn.faces.face_sizes[f] != src.faces.face_sizes[f]) return false;
    for (std::uint32_t j = 0; j < src.faces.face_sizes[f]; ++j)
      if (mn.faces.face_indices[fd.normal_first[f] + j] >= mn.normals.size()) return false;
    return true;
  };
  std::vector<Vec3> computed;  // smooth_normals, computed on first need
  auto fallback_normal = [&](std::uint32_t v) -> Vec3 {
    if (!fd.decl_normals.empty()) return fd.decl_normals[v];
    if (computed.empty()) computed = smooth_normals(src, fd.first, fd.good);
    return computed[v];
  };
  // The chain of render vertices per file vertex is short (a handful of
  // normals at most), so a linear scan is enough.
  std::vector<std::uint32_t> head(src.vertices.size(), kNoIndex), next_of;
  std::vector<std::uint32_t> normal_key;
  auto render_vertex = [&](std::uint32_t v, std::uint32_t nkey, const Vec3& normal) {
    for (std::uint32_t r = head[v]; r != kNoIndex; r = next_of[r])
      if (normal_key[r] == nkey) return r;
    const auto r = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back(cp(src.vertices[v]));
    mesh.normals.push_back(normalize_or(cp(normal), Vec3(0.f, 0.f, 1.f)));
    mesh.source_vertex.push_back(v);
    normal_key.push_back(nkey);
    next_of.push_back(head[v]);
    head[v] = r;
    return r;
  };
  std::unordered_map<std::int32_t, std::vector<std::uint32_t>> by_material;
  std::vector<std::int32_t> material_order;
  const bool flip = flip_winding();
  std::vector<std::uint32_t> corner;
  for (std::size_t f = 0; f < nf; ++f) {
    if (!fd.good[f]) continue;
    const std::uint32_t k = src.faces.face_sizes[f];
    const bool fn = file_normals_ok(f);
    corner.resize(k);
    for (std::uint32_t j = 0; j < k; ++j) {
      const std::uint32_t v = src.faces.face_indices[fd.first[f] + j];
      if (fn) {
        const std::uint32_t n = mn.faces.face_indices[fd.normal_first[f] + j];
        corner[j] = render_vertex(v, n, mn.normals[n]);
      } else {
        corner[j] = render_vertex(v, kNoIndex, fallback_normal(v));
      }
    }
    auto [it, inserted] = by_material.try_emplace(fd.material[f]);
    if (inserted) material_order.push_back(fd.material[f]);
    for (std::uint32_t j = 1; j + 1 < k; ++j) {
      it->second.push_back(corner[0]);
      it->second.push_back(flip ? corner[j + 1] : corner[j]);
      it->second.push_back(flip ? corner[j] : corner[j + 1]);
    }
  }
  std::sort(material_order.begin(), material_order.end());
  for (const std::int32_t m : material_order) {
    const auto& tris = by_material[m];
    Submesh s;
    s.material = m;
    s.first_index = static_cast<std::uint32_t>(mesh.indices.size());
    s.index_count = static_cast<std::uint32_t>(tris.size());
    mesh.indices.insert(mesh.indices.end(), tris.begin(), tris.end());
    mesh.submeshes.push_back(s);
  }
}

// Mesh → Scene mesh: usable faces, normals, UVs, colours and materials per
// face, then the welded render vertices. Returns its Scene::meshes index.
std::int32_t Importer::build_mesh(std::size_t mi) {
  const x::Mesh& src = doc_.meshes[mi];
  Mesh mesh;
  mesh.source_vertices = static_cast<std::uint32_t>(src.vertices.size());
  mesh.source_faces = static_cast<std::uint32_t>(src.faces.face_count());
  FaceData fd;
  fd.first = face_offsets(src.faces);
  fd.good = usable_faces(src, fd.first);
  fd.normal_first = normal_face_offsets(src);
  const std::vector<std::vector<Vec2>> uvsets = vertex_uvs(src, fd.decl_normals);
  const std::vector<Vec4> colors = vertex_colors(src);
  fd.material = face_materials(mi, fd.good);
  weld_faces(src, fd, mesh);
  for (const auto& uv : uvsets) {
    std::vector<Vec2> out(mesh.positions.size());
    for (std::size_t r = 0; r < out.size(); ++r) out[r] = cuv(uv[mesh.source_vertex[r]]);
    mesh.uvs.push_back(std::move(out));
  }
  if (!colors.empty()) {
    mesh.colors.resize(mesh.positions.size());
    for (std::size_t r = 0; r < mesh.colors.size(); ++r) mesh.colors[r] = colors[mesh.source_vertex[r]];
  }
  for (const Vec3& p : mesh.positions) mesh.bounds.add(p);
  const auto index = static_cast<std::int32_t>(scene_.meshes.size());
  scene_.meshes.push_back(std::move(mesh));
  return index;
}

void Importer::attach_meshes() {
  auto add_node = [&](std::string name, std::int32_t parent, std::int32_t mesh) {
    Node n;
    n.name = std::move(name);
    n.parent = parent;
    n.kind = NodeKind::kMesh;
    n.mesh = mesh;
    scene_.nodes.push_back(std::move(n));
  };
  auto attach = [&](std::int32_t frame, std::int32_t mesh, const std::string& mesh_name, std::size_t k) {
    Node& fnode = scene_.nodes[frame];
    if (fnode.mesh == kNone) {
      fnode.mesh = mesh;
      return;
    }
    add_node(mesh_name.empty() ? fnode.name + ".mesh" + std::to_string(k) : mesh_name, frame, mesh);
  };
  NameIndex top_meshes;
  for (std::size_t i = 0; i < doc_.meshes.size(); ++i)
    if (doc_.meshes[i].frame < 0 && !doc_.meshes[i].name.empty())
      top_meshes.add(doc_.meshes[i].name, static_cast<std::int32_t>(i));
  std::vector<char> referenced(doc_.meshes.size(), 0);
  for (std::size_t f = 0; f < doc_.frames.size(); ++f) {
    const x::Frame& fr = doc_.frames[f];
    std::size_t k = 0;
    for (const std::int32_t m : fr.meshes) attach(static_cast<std::int32_t>(f), scene_mesh_of_[m], doc_.meshes[m].name, k++);
    for (const x::Reference& r : fr.references) {
      const std::int32_t m = top_meshes.find(r.name);
      if (m == kNone) {
        report(diags_, Severity::kWarning, "scene.unknown-reference", r.loc,
               "frame " + show(fr.name) + " references " + show(r.name) + ", which is no top-level mesh");
        continue;
      }
      referenced[m] = 1;
      attach(static_cast<std::int32_t>(f), scene_mesh_of_[m], doc_.meshes[m].name, k++);
    }
  }
  for (std::size_t i = 0; i < doc_.meshes.size(); ++i)
    if (doc_.meshes[i].frame < 0 && !referenced[i])
      add_node(doc_.meshes[i].name.empty() ? "mesh" + std::to_string(i) : doc_.meshes[i].name, kNone, scene_mesh_of_[i]);
  // Frames precede their children and mesh nodes follow their frames, so file
  // order is an evaluation order.
  const std::size_t n = scene_.nodes.size();
  scene_.order.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Node& node = scene_.nodes[i];
    scene_.order[i] = static_cast<std::int32_t>(i);
    node.world = node.parent >= 0 ? scene_.nodes[node.parent].world * node.local : node.local;
    node.mirrored = det3(node.world) < 0.f;
    if (node.parent < 0) scene_.roots.push_back(static_cast<std::int32_t>(i));
    if (node.mesh != kNone) {
      node.source_vertices = scene_.meshes[node.mesh].source_vertices;
      node.source_faces = scene_.meshes[node.mesh].source_faces;
    }
  }
}

// SkinWeights → joints (one per named frame, offsets in Scene::axes) and the
// in-range influences; `oob` counts those naming vertices past the end.
std::vector<Influence> Importer::collect_influences(const x::Mesh& src, Skin& skin, std::size_t& oob) {
  std::vector<Influence> inf;
  std::unordered_map<std::int32_t, std::uint16_t> joint_of_node;
  const std::size_t nv = src.vertices.size();
  for (const x::SkinWeights& s : src.skin_weights) {
    const std::int32_t node = frame_names_.find(s.bone);
    if (node == kNone) {
      report(diags_, Severity::kWarning, "scene.unknown-bone", s.loc,
             "SkinWeights names bone " + show(s.bone) + ", which is no frame; its influences are ignored");
      continue;
    }
    auto [it, inserted] = joint_of_node.try_emplace(node, static_cast<std::uint16_t>(skin.joints.size()));
    if (inserted) {
      if (skin.joints.size() >= 65535) {
        report(diags_, Severity::kError, "scene.skin-bones", s.loc, "more than 65535 bones; the rest ignored");
        break;
      }
      skin.joints.push_back(node);
      skin.offsets.push_back(cm(s.offset));
    } else {
      report(diags_, Severity::kWarning, "scene.duplicate-bone", s.loc,
             "bone " + show(s.bone) + " has a second SkinWeights; its weights are added to the first");
    }
    for (std::size_t k = 0; k < s.vertex_indices.size(); ++k) {
      if (s.vertex_indices[k] >= nv) {
        if (oob++ == 0)
          report(diags_, Severity::kError, "scene.skin-index", s.loc,
                 "SkinWeights of " + show(s.bone) + " names vertex " + std::to_string(s.vertex_indices[k]) +
                     " of " + std::to_string(nv) + "; such influences are dropped");
        continue;
      }
      inf.push_back({s.vertex_indices[k], it->second, s.weights[k]});
    }
  }
  return inf;
}

// Per file vertex: the 4 largest merged positive weights, renormalised (Skin's
// rule in asekit/scene/scene.h); a vertex with none is bound to the rest joint,
// added to `skin` on first need.
void reduce_influences(std::vector<Influence>& inf, std::size_t nv, Skin& skin,
                       std::vector<std::array<std::uint16_t, 4>>& vj, std::vector<Vec4>& vw) {
  std::stable_sort(inf.begin(), inf.end(), [](const Influence& a, const Influence& b) { return a.vertex < b.vertex; });
  vj.assign(nv, {0, 0, 0, 0});
  vw.assign(nv, Vec4(0.f));
  std::vector<std::pair<float, std::uint16_t>> cur;
  std::int32_t rest_joint = -1;
  for (std::size_t a = 0, v = 0; v < nv; ++v) {
    cur.clear();
    for (; a < inf.size() && inf[a].vertex == v; ++a) {
      const float w = inf[a].weight;
      if (!(w > 0.f) || !std::isfinite(w)) continue;
      auto same = std::find_if(cur.begin(), cur.end(), [&](const auto& p) { return p.second == inf[a].joint; });
      if (same != cur.end()) same->first += w;
      else cur.emplace_back(w, inf[a].joint);
    }
    skin.source_max_influences = std::max(skin.source_max_influences, static_cast<std::uint32_t>(cur.size()));
    std::sort(cur.begin(), cur.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    if (cur.size() > 4) cur.resize(4);
    float sum = 0.f;
    for (const auto& p : cur) sum += p.first;
    if (cur.empty() || !(sum > 0.f) || !std::isfinite(sum)) {
      if (rest_joint < 0) {
        rest_joint = static_cast<std::int32_t>(skin.joints.size());
        skin.joints.push_back(kNone);
        skin.offsets.push_back(Mat4(1.f));
      }
      vj[v] = {static_cast<std::uint16_t>(rest_joint), 0, 0, 0};
      vw[v] = Vec4(1.f, 0.f, 0.f, 0.f);
      continue;
    }
    skin.max_influences = std::max(skin.max_influences, static_cast<std::uint32_t>(cur.size()));
    for (std::size_t k = 0; k < cur.size(); ++k) {
      vj[v][k] = cur[k].second;
      vw[v][static_cast<int>(k)] = cur[k].first / sum;
    }
  }
}

// The mesh's SkinWeights → a Skin of Scene mesh `scene_mesh`, per render vertex.
void Importer::import_skin(std::size_t mi, std::int32_t scene_mesh) {
  const x::Mesh& src = doc_.meshes[mi];
  Mesh& mesh = scene_.meshes[scene_mesh];
  Skin skin;
  skin.mesh = scene_mesh;
  std::size_t oob = 0;
  std::vector<Influence> inf = collect_influences(src, skin, oob);
  if (skin.joints.empty()) return;
  std::vector<std::array<std::uint16_t, 4>> vj;
  std::vector<Vec4> vw;
  reduce_influences(inf, src.vertices.size(), skin, vj, vw);
  if (oob > 1)
    report(diags_, Severity::kError, "scene.skin-index", src.loc,
           std::to_string(oob) + " skin influences named vertices past the end in all");
  skin.joint_indices.resize(mesh.positions.size());
  skin.joint_weights.resize(mesh.positions.size());
  for (std::size_t r = 0; r < mesh.positions.size(); ++r) {
    skin.joint_indices[r] = vj[mesh.source_vertex[r]];
    skin.joint_weights[r] = vw[mesh.source_vertex[r]];
  }
  mesh.skin = static_cast<std::int32_t>(scene_.skins.size());
  scene_.skins.push_back(std::move(skin));
}

void Importer::import_animation() {
  for (std::size_t si = 0; si < doc_.animation_sets.size(); ++si) scene_.animation.clips.push_back(import_clip(si));
}

// AnimationSet si → one Clip: per animated frame a NodeTracks (rest values
// from its FrameTransformMatrix), the keys of all its Animations.
Clip Importer::import_clip(std::size_t si) {
  const x::AnimationSet& set = doc_.animation_sets[si];
  Clip clip;
  clip.name = set.name.empty() ? "clip" + std::to_string(si) : set.name;
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  std::unordered_map<std::int32_t, std::size_t> track_of_node;
  std::size_t spline = 0;  // reported once per clip
  x::Location spline_loc;
  for (const x::Animation& an : set.animations) {
    if (!an.has_frame) {
      report(diags_, Severity::kWarning, "scene.unknown-frame", an.loc, "Animation names no frame; skipped");
      continue;
    }
    const std::int32_t node = frame_names_.find(an.frame.name);
    if (node == kNone || static_cast<std::size_t>(node) >= doc_.frames.size()) {
      report(diags_, Severity::kWarning, "scene.unknown-frame", an.frame.loc,
             "Animation names frame " + show(an.frame.name) + ", which does not exist; skipped");
      continue;
    }
    if (an.has_options && an.position_quality == 0 && spline++ == 0) spline_loc = an.loc;
    auto [it, inserted] = track_of_node.try_emplace(node, clip.tracks.size());
    if (inserted) {
      NodeTracks t;
      t.node = node;
      const TransformParts rest = decompose(to_max(doc_.frames[node].transform));
      t.rest_position = rest.position;
      t.rest_rotation = rest.rotation;
      t.rest_scale = rest.scale;
      t.rest_scale_axis = rest.scale_axis;
      clip.tracks.push_back(std::move(t));
    }
    NodeTracks& t = clip.tracks[it->second];
    for (const x::AnimationKey& k : an.keys) read_key(k, t, t0, t1);
  }
  if (spline)
    report(diags_, Severity::kWarning, "scene.spline", spline_loc,
           std::to_string(spline) + " animation(s) of clip " + show(clip.name) +
               " ask for spline positions; played linearly");
  if (t1 >= t0) {
    clip.start_s = t0;
    clip.end_s = t1;
  }
  return clip;
}

// One AnimationKey into `t`'s tracks (type 0 rotation, 1 scale, 2 position,
// 3 / 4 matrices decomposed), keys in time order, converted to Max; t0 / t1
// widen to the key times.
void Importer::read_key(const x::AnimationKey& k, NodeTracks& t, double& t0, double& t1) {
  const double tps = tps_;
  const std::uint32_t stride = x::key_stride(k.type);
  if (stride == 0 || k.ticks.empty()) return;
  // Keys are played in time order; files write them so, but make sure.
  std::vector<std::size_t> order(k.ticks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (!std::is_sorted(k.ticks.begin(), k.ticks.end()))
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return k.ticks[a] < k.ticks[b]; });
  const std::size_t keys = order.size();
  auto clear_vec = [keys](Vec3Track& v) {
    v = Vec3Track{};
    v.interp = Interp::kLinear;
    v.times_s.reserve(keys);
    v.values.reserve(keys);
  };
  auto clear_quat = [keys](QuatTrack& q) {
    q = QuatTrack{};
    q.interp = Interp::kLinear;
    q.times_s.reserve(keys);
    q.values.reserve(keys);
  };
  if (k.type == 0) clear_quat(t.rotation);
  else if (k.type == 1) clear_vec(t.scale);
  else if (k.type == 2) clear_vec(t.position);
  else {
    clear_quat(t.rotation);
    clear_vec(t.scale);
    clear_vec(t.position);
    clear_quat(t.scale_axis);
  }
  bool warned_shear = false;
  Quat prev_axis(1.f, 0.f, 0.f, 0.f);
  Quat prev(1.f, 0.f, 0.f, 0.f);
  for (const std::size_t i : order) {
    const float time = static_cast<float>(k.ticks[i] / tps);
    t0 = std::min(t0, static_cast<double>(time));
    t1 = std::max(t1, static_cast<double>(time));
    const float* v = &k.values[i * stride];
    if (k.type == 0) {
      // Stored (w, x, y, z); with asekit's rotation_matrix (which reads a
      // quaternion's column-vector matrix as row-vector rows) the stored
      // quaternion is used as is — x-format.md's "conjugate for
      // column-vector maths" is the conjugate inside rotation_matrix.
      const Quat qf(v[0], v[1], v[2], v[3]);
      Quat q = glm::length(qf) > 1e-12f ? glm::normalize(qf) : Quat(1.f, 0.f, 0.f, 0.f);
      q = rotation_from_matrix(to_max(rotation_matrix(q)));
      if (glm::dot(q, prev) < 0.f) q = -q;
      prev = q;
      t.rotation.times_s.push_back(time);
      t.rotation.values.push_back(q);
    } else if (k.type == 1 || k.type == 2) {
      Vec3Track& tr = k.type == 1 ? t.scale : t.position;
      tr.times_s.push_back(time);
      tr.values.push_back(convert_point(Axes::kD3D, Vec3(v[0], v[1], v[2])));
    } else {
      Mat4 m;
      for (int r = 0; r < 4; ++r) m[r] = Vec4(v[4 * r], v[4 * r + 1], v[4 * r + 2], v[4 * r + 3]);
      // Polar: shear becomes a scale axis, continuous from key to key.
      const TransformParts p = decompose(to_max(m), prev_axis);
      prev_axis = p.scale_axis;
      if (p.residual > kShearTolerance && !warned_shear) {
        warned_shear = true;
        report(diags_, Severity::kWarning, "scene.matrix-key-shear", k.loc,
               "matrix keys with a zero scale cannot be decomposed exactly; approximated");
      }
      Quat q = p.rotation;
      if (glm::dot(q, prev) < 0.f) q = -q;
      prev = q;
      t.position.times_s.push_back(time);
      t.position.values.push_back(p.position);
      t.rotation.times_s.push_back(time);
      t.rotation.values.push_back(q);
      t.scale.times_s.push_back(time);
      t.scale.values.push_back(p.scale);
      t.scale_axis.times_s.push_back(time);
      t.scale_axis.values.push_back(p.scale_axis);
    }
  }
  const auto& axes = t.scale_axis.values;
  if (std::all_of(axes.begin(), axes.end(), [](const Quat& q) { return std::abs(q.w) > 1.f - 1e-7f; }))
    t.scale_axis = QuatTrack{};
}

}  // namespace

Scene import_x(const x::Document& doc, const ImportOptions& options, Diagnostics& diags) {
  return Importer(doc, options, diags).run();
}

}  // namespace asekit
