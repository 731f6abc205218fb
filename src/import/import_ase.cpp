// ase::Document → Scene (asekit/import/import_ase.h).
#include "asekit/import/import_ase.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <unordered_map>
#include <utility>

#include "asekit/ase/parser.h"
#include "asekit/core/file.h"
#include "asekit/import/resolve.h"
#include "import_animation.h"
#include "text_import.h"

namespace asekit {
namespace {

using DMat4 = glm::dmat4;
using DVec4 = glm::dvec4;

constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();
// |det| below this fraction of the product of the row lengths counts as singular.
constexpr double kSingularRelative = 1e-12;
// Beyond this many distinct smoothing masks at one vertex the exact per-mask
// sums would cost O(degree²); per-group sums are used instead.
constexpr std::size_t kMaxExactMasks = 64;

// The document's map slot as the Scene's (the same kinds, one for one).
MapKind scene_map_kind(ase::MapKind k) {
  switch (k) {
    case ase::MapKind::kDiffuse: return MapKind::kDiffuse;
    case ase::MapKind::kAmbient: return MapKind::kAmbient;
    case ase::MapKind::kSpecular: return MapKind::kSpecular;
    case ase::MapKind::kShine: return MapKind::kShine;
    case ase::MapKind::kShineStrength: return MapKind::kShineStrength;
    case ase::MapKind::kSelfIllum: return MapKind::kSelfIllum;
    case ase::MapKind::kOpacity: return MapKind::kOpacity;
    case ase::MapKind::kFilterColor: return MapKind::kFilterColor;
    case ase::MapKind::kBump: return MapKind::kBump;
    case ase::MapKind::kReflect: return MapKind::kReflect;
    case ase::MapKind::kRefract: return MapKind::kRefract;
    case ase::MapKind::kGeneric: return MapKind::kGeneric;
  }
  return MapKind::kGeneric;
}

// The inverse of a Max-convention matrix. A singular (or non-finite) matrix
// gets the inverse of its translation alone, so that points stay finite.
DMat4 safe_inverse(const Mat4& m, bool* singular) {
  const DMat4 d(m);
  const double det = glm::determinant(glm::dmat3(d));
  const double scale = glm::length(glm::dvec3(d[0])) * glm::length(glm::dvec3(d[1])) *
                       glm::length(glm::dvec3(d[2]));
  const bool bad = !is_finite(m) || !(std::abs(det) > kSingularRelative * scale) || scale == 0.0;
  if (singular) *singular = bad;
  if (!bad) return glm::inverse(d);
  DMat4 inv(1.0);
  if (is_finite(Vec3(m[3]))) {
    inv[3] = DVec4(-glm::dvec3(d[3]), 1.0);
  }
  return inv;
}

Vec3 xform(const DMat4& m, const Vec3& p) { return Vec3(m * DVec4(glm::dvec3(p), 1.0)); }

// Written entry index → list position. Files almost always write 0, 1, 2, ...
// so the identity is checked first and the map is only built when needed.
class IndexLookup {
 public:
  template <class T, class F>
  void build(const std::vector<T>& items, F index_of) {
    identity_ = true;
    size_ = items.size();
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (index_of(items[i]) != i) {
        identity_ = false;
        break;
      }
    }
    if (identity_) return;
    map_.reserve(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) map_.emplace(index_of(items[i]), static_cast<std::uint32_t>(i));
  }
  std::uint32_t find(std::uint32_t written) const {
    if (identity_) return written < size_ ? written : kNoIndex;
    auto it = map_.find(written);
    return it == map_.end() ? kNoIndex : it->second;
  }

 private:
  bool identity_ = true;
  std::size_t size_ = 0;
  std::unordered_map<std::uint32_t, std::uint32_t> map_;
};

// Per-corner normals of one ASE mesh in node-local space: from MESH_NORMALS
// where usable, else from smoothing groups. `det_sign` < 0 for mirrored nodes:
// local-space cross products then point inwards once the normal matrix maps
// them to world, so computed normals are negated to keep them outward.
struct NormalInput {
  const ase::Mesh* mesh = nullptr;
  const std::vector<Vec3>* local = nullptr;      // local positions
  const std::vector<std::uint8_t>* face_ok = nullptr;
  const IndexLookup* faces_by_index = nullptr;
  float det_sign = 1.f;
  Diagnostics* diags = nullptr;                  // null: do not report
};

void compute_smooth_normals(const NormalInput& in, const std::vector<std::uint8_t>& need_face,
                            std::vector<Vec3>& corner_n) {
  const ase::Mesh& m = *in.mesh;
  const std::vector<Vec3>& lp = *in.local;
  const std::size_t nf = m.faces.size();
  const std::size_t nv = lp.size();
  std::vector<Vec3> face_n(nf, Vec3(0.f));
  for (std::size_t f = 0; f < nf; ++f) {
    if (!(*in.face_ok)[f]) continue;
    const auto& v = m.faces[f].v;
    // Area-weighted: the unnormalised cross product.
    face_n[f] = glm::cross(lp[v[1]] - lp[v[0]], lp[v[2]] - lp[v[0]]) * in.det_sign;
    if (!is_finite(face_n[f])) face_n[f] = Vec3(0.f);
  }
  // Vertex → incident corners (CSR).
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!(*in.face_ok)[f]) continue;
    for (std::uint32_t vi : m.faces[f].v) ++start[vi + 1];
  }
  for (std::size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> corners(start[nv]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      if (!(*in.face_ok)[f]) continue;
      for (int k = 0; k < 3; ++k) corners[fill[m.faces[f].v[k]]++] = static_cast<std::uint32_t>(f * 3 + k);
    }
  }
  std::vector<std::pair<std::uint32_t, Vec3>> masks;
  Vec3 group_sum[32];
  for (std::size_t vi = 0; vi < nv; ++vi) {
    const std::uint32_t b = start[vi], e = start[vi + 1];
    if (b == e) continue;
    bool any_needed = false;
    for (std::uint32_t c = b; c < e; ++c) any_needed |= need_face[corners[c] / 3] != 0;
    if (!any_needed) continue;
    masks.clear();
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t sm = m.faces[corners[c] / 3].smoothing;
      if (sm == 0) continue;
      bool seen = false;
      for (auto& mk : masks) seen |= mk.first == sm;
      if (!seen) masks.emplace_back(sm, Vec3(0.f));
      if (masks.size() > kMaxExactMasks) break;
    }
    const bool exact = masks.size() <= kMaxExactMasks;
    if (exact) {
      for (auto& mk : masks) {
        Vec3 s(0.f);
        for (std::uint32_t c = b; c < e; ++c) {
          const std::uint32_t f = corners[c] / 3;
          // A face touching the vertex twice (degenerate) counts once per corner; harmless.
          if (m.faces[f].smoothing & mk.first) s += face_n[f];
        }
        mk.second = s;
      }
    } else {
      for (Vec3& g : group_sum) g = Vec3(0.f);
      for (std::uint32_t c = b; c < e; ++c) {
        const std::uint32_t f = corners[c] / 3;
        for (std::uint32_t sm = m.faces[f].smoothing; sm; sm &= sm - 1) group_sum[std::countr_zero(sm)] += face_n[f];
      }
    }
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t f = corners[c] / 3;
      if (!need_face[f]) continue;
      const std::uint32_t sm = m.faces[f].smoothing;
      const Vec3 flat = normalize_or(face_n[f], Vec3(0.f, 0.f, 1.f));
      Vec3 s = face_n[f];
      if (sm != 0) {
        if (exact) {
          for (auto& mk : masks)
            if (mk.first == sm) s = mk.second;
        } else {
          s = Vec3(0.f);
          for (std::uint32_t g = sm; g; g &= g - 1) s += group_sum[std::countr_zero(g)];
        }
      }
      corner_n[corners[c]] = normalize_or(s, flat);
    }
  }
}

// Returns 3 normals per face (index f*3+k), local space, unit length.
std::vector<Vec3> corner_normals(const NormalInput& in) {
  const ase::Mesh& m = *in.mesh;
  const std::size_t nf = m.faces.size();
  const std::size_t nv = in.local->size();
  std::vector<Vec3> corner_n(nf * 3, Vec3(0.f, 0.f, 1.f));
  std::vector<std::uint8_t> need(nf, 1);
  for (std::size_t f = 0; f < nf; ++f)
    if (!(*in.face_ok)[f]) need[f] = 0;

  if (m.has_normals && !m.normals.empty()) {
    std::vector<std::uint8_t> have(nf, 0);
    std::size_t unmatched = 0;
    for (const ase::FaceNormals& fnrm : m.normals) {
      const std::uint32_t f = in.faces_by_index->find(fnrm.face);
      if (f == kNoIndex) {
        ++unmatched;
        continue;
      }
      if (!(*in.face_ok)[f] || have[f]) continue;
      const ase::Face& face = m.faces[f];
      bool bad = fnrm.corner_count < 3;
      for (int k = 0; k < fnrm.corner_count && k < 3; ++k) {
        if (fnrm.corner_vertex[k] >= nv) {
          if (in.diags) {
            in.diags->error("scene.normal-index", fnrm.loc,
                            "normals of face " + std::to_string(fnrm.face) + " use vertex " +
                                std::to_string(fnrm.corner_vertex[k]) + ", mesh has " + std::to_string(nv) +
                                " vertices; normals computed instead");
          }
          bad = true;
          break;
        }
      }
      if (bad) continue;
      Vec3 n[3];
      for (int k = 0; k < 3; ++k) {
        // Corners are written in the face's order; match by vertex in case a
        // writer permuted them, falling back to the position.
        int pick = k;
        for (int j = 0; j < 3; ++j) {
          if (fnrm.corner_vertex[j] == face.v[k]) {
            pick = j;
            break;
          }
        }
        n[k] = fnrm.corner[pick];
        if (!is_finite(n[k]) || !(glm::dot(n[k], n[k]) > kMinDirectionLength2)) bad = true;
      }
      if (bad) continue;
      for (int k = 0; k < 3; ++k) corner_n[f * 3 + k] = glm::normalize(n[k]);
      have[f] = 1;
      need[f] = 0;
    }
    if (unmatched && in.diags) {
      in.diags->warning("scene.normal-face", m.loc,
                        std::to_string(unmatched) + " MESH_FACENORMAL entries name no face; ignored");
    }
  }
  bool any = false;
  for (std::uint8_t n : need) any |= n != 0;
  if (any) compute_smooth_normals(in, need, corner_n);
  return corner_n;
}

struct MaterialRef {
  std::int32_t scene_index = kNone;
  const ase::Material* doc = nullptr;
};

class Importer {
 public:
  Importer(const ase::Document& doc, const ImportOptions& opt, Diagnostics& diags, Scene& scene)
      : doc_(doc), opt_(opt), diags_(diags), scene_(scene) {}

  void run();

 private:
  void import_time();
  void import_materials();
  TextureMap make_map(const ase::Map& map, MapKind kind);
  ResolvedTexture resolve(const std::string& path, SourceLoc loc);
  std::vector<RawText> raw_strings() const;
  // A name of the file for a message: converted to UTF-8 like the Scene's.
  std::string show(const std::string& s) const { return "'" + printable(text_.decode(s).utf8) + "'"; }
  std::int32_t leaf_material(std::int32_t mat, std::int32_t mtlid, SourceLoc loc);
  void create_nodes();
  void resolve_hierarchy();
  void compute_transforms();
  void import_payloads();
  // build_mesh and its steps, in order.
  struct FaceGroups {
    std::vector<std::int32_t> materials;    // one per submesh, ascending (kNone first)
    std::vector<std::uint32_t> face_count;  // faces per submesh
    std::vector<std::uint32_t> face_order;  // kept faces, submesh by submesh, file order inside
  };
  struct Corners {                          // per render vertex
    std::vector<std::uint32_t> source;      // file vertex
    std::vector<Vec3> normal;               // local space, Max convention
    std::vector<std::uint32_t> tvert;       // per channel (r * channels + c), kNoIndex = none
    std::vector<std::uint32_t> cvert;       // colour vertex (when the mesh has colours)
    std::vector<std::uint32_t> rep_corner;  // the first face corner (f * 3 + k) that made it
  };
  void build_mesh(const ase::Object& obj, std::int32_t node_index);
  void assign_material(const ase::Object& obj, Node& node);
  std::vector<std::uint8_t> check_faces(const ase::Object& obj, std::size_t& dropped);
  std::vector<std::uint32_t> index_face_corners(const ase::Mesh& src, const IndexLookup& faces_by_index,
                                                const std::vector<ase::IndexFace>& ifaces, std::size_t nverts,
                                                const char* what, const std::string& list);
  FaceGroups group_faces(const ase::Mesh& src, const Node& node, const std::vector<std::uint8_t>& face_ok,
                         std::size_t dropped);
  Corners weld_corners(const ase::Mesh& src, const std::vector<std::uint32_t>& face_order, const std::vector<Vec3>& cn,
                       const std::vector<std::vector<std::uint32_t>>& tv, const std::vector<std::uint32_t>* cv,
                       std::vector<std::uint32_t>& indices);
  void fill_vertices(const ase::Mesh& src, const std::vector<Vec3>& lp, const Corners& rv, bool has_colors, Mesh& mesh);
  void build_snapshots(const ase::Object& obj, Node& node, Mesh& mesh, const DMat4& inv,
                       const std::vector<std::uint32_t>& rep_corner, float det_sign);
  void build_camera(const ase::Object& obj, std::int32_t node_index);
  void build_light(const ase::Object& obj, std::int32_t node_index);
  void build_helper(const ase::Object& obj, std::int32_t node_index);
  void build_shape(const ase::Object& obj, std::int32_t node_index);
  void convert_nodes();

  const ase::Document& doc_;
  const ImportOptions& opt_;
  Diagnostics& diags_;
  Scene& scene_;

  std::string model_dir_;
  text::TextDecoder text_;
  std::unordered_map<std::string, ResolvedTexture> resolved_;  // written path → resolved
  std::vector<const ase::Material*> doc_materials_;         // parallel to Scene::materials
  std::unordered_map<std::uint64_t, std::int32_t> leaf_cache_;
  std::vector<std::int32_t> object_node_;    // object → its node
  std::vector<std::int32_t> node_object_;    // node → object (targets too)
  std::vector<std::uint8_t> node_is_target_;
  std::vector<DMat4> inv_world_;             // Max convention
  std::vector<float> det_sign_;
  std::vector<std::uint8_t> warned_empty_slot_;
};

void Importer::run() {
  scene_.format = SourceFormat::kAse;
  scene_.source_path = opt_.model_path;
  scene_.axes = opt_.axes;
  if (!opt_.model_path.empty()) {
    model_dir_ = std::filesystem::path(opt_.model_path).parent_path().string();
    if (model_dir_.empty()) model_dir_ = ".";
  }
  text_ = prepare_text(raw_strings(), doc_.text_encoding, opt_.encoding, scene_, diags_);
  import_time();
  import_materials();
  create_nodes();
  resolve_hierarchy();
  compute_transforms();
  import_payloads();
  convert_nodes();
  import_ase_animation(doc_, scene_, diags_);
  decode_scene_text(scene_, text_);
}

// Every string that reaches the Scene (and the parents, which name nodes).
std::vector<RawText> Importer::raw_strings() const {
  std::vector<RawText> out;
  if (doc_.has_scene) out.push_back({doc_.scene.filename, "SCENE_FILENAME", doc_.scene.loc});
  std::vector<const ase::Material*> stack;
  for (const ase::Material& m : doc_.materials) stack.push_back(&m);
  std::vector<const ase::Map*> maps;
  while (!stack.empty()) {
    const ase::Material* m = stack.back();
    stack.pop_back();
    out.push_back({m->name, "material name", m->loc});
    out.push_back({m->material_class, "material class", m->loc});
    for (const ase::Material& sub : m->submaterials) stack.push_back(&sub);
    for (const ase::Map& map : m->maps) maps.push_back(&map);
    while (!maps.empty()) {
      const ase::Map* map = maps.back();
      maps.pop_back();
      out.push_back({map->bitmap, "texture path", map->loc});
      for (const ase::Map& child : map->children) maps.push_back(&child);
    }
  }
  for (const ase::Object& obj : doc_.objects) {
    out.push_back({obj.name, "node name", obj.loc});
    if (obj.has_parent) out.push_back({obj.parent, "parent name", obj.loc});
    if (!obj.helper_class.empty()) out.push_back({obj.helper_class, "helper class", obj.loc});
  }
  return out;
}

void Importer::import_time() {
  TimeInfo& t = scene_.time;
  if (!doc_.has_scene) return;
  const ase::SceneInfo& s = doc_.scene;
  if (s.has_first_frame) t.first_frame = s.first_frame;
  if (s.has_last_frame) t.last_frame = s.last_frame;
  if (s.has_frame_speed) {
    if (s.frame_speed > 0) {
      t.frames_per_second = s.frame_speed;
    } else {
      diags_.warning("scene.time", s.loc,
                     "SCENE_FRAMESPEED " + std::to_string(s.frame_speed) + " is not positive; using 30");
    }
  }
  if (s.has_ticks_per_frame) {
    if (s.ticks_per_frame > 0) {
      t.ticks_per_frame = s.ticks_per_frame;
    } else {
      diags_.warning("scene.time", s.loc,
                     "SCENE_TICKSPERFRAME " + std::to_string(s.ticks_per_frame) + " is not positive; using 160");
    }
  }
}

// Top-level materials first (file order), then their sub-materials breadth
// first, without recursion (nesting depth comes from the file).
void Importer::import_materials() {
  auto fill = [&](const ase::Material& src, std::int32_t parent) {
    Material m;
    m.name = src.name;
    m.material_class = src.material_class;
    m.ambient = src.ambient;
    m.diffuse = src.diffuse;
    m.specular = src.specular;
    m.shine = src.shine;
    m.shine_strength = src.shine_strength;
    m.opacity = 1.f - src.transparency;
    m.self_illum = src.self_illum;
    m.two_sided = src.two_sided;
    m.parent = parent;
    // Nested maps (e.g. a Mix's bitmaps) are listed after their parent with the
    // parent's kind, so a textured child is not lost.
    std::vector<std::pair<const ase::Map*, MapKind>> stack;
    for (auto it = src.maps.rbegin(); it != src.maps.rend(); ++it)
      stack.emplace_back(&*it, scene_map_kind(it->kind));
    while (!stack.empty()) {
      auto [map, kind] = stack.back();
      stack.pop_back();
      if (map->has_bitmap || map->children.empty()) m.maps.push_back(make_map(*map, kind));
      for (auto it = map->children.rbegin(); it != map->children.rend(); ++it) stack.emplace_back(&*it, kind);
    }
    scene_.materials.push_back(std::move(m));
    doc_materials_.push_back(&src);
  };
  for (const ase::Material& m : doc_.materials) fill(m, kNone);
  scene_.top_level_materials = scene_.materials.size();
  for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
    const ase::Material* src = doc_materials_[i];
    for (const ase::Material& sub : src->submaterials) {
      const auto child = static_cast<std::int32_t>(scene_.materials.size());
      fill(sub, static_cast<std::int32_t>(i));
      scene_.materials[i].submaterials.push_back(child);
      scene_.materials[i].submaterial_slots.push_back(sub.index);
    }
  }
  warned_empty_slot_.assign(scene_.materials.size(), 0);
}

TextureMap Importer::make_map(const ase::Map& map, MapKind kind) {
  TextureMap t;
  t.kind = kind;
  t.path = map.bitmap;
  t.amount = map.amount;
  t.offset = Vec2(map.u_offset, map.v_offset);
  t.tiling = Vec2(map.u_tiling, map.v_tiling);
  t.angle = map.angle;
  if (opt_.resolve_textures) {
    const ResolvedTexture r = resolve(map.bitmap, map.loc);
    t.resolved = r.path;
    t.matched = r.matched;
  }
  return t;
}

ResolvedTexture Importer::resolve(const std::string& path, SourceLoc loc) {
  if (path.empty()) return {};
  auto it = resolved_.find(path);
  if (it != resolved_.end()) return it->second;
  const std::string decoded = text_.decode(path).utf8;
  std::string refused;
  ResolvedTexture found = resolve_texture_name(decoded, path, model_dir_, opt_.search_paths, &refused);
  const bool none = path == "None" || path == "none" || path == "NONE";
  if (found.path.empty() && !refused.empty()) {
    diags_.warning("scene.texture-outside", loc,
                   "texture " + show(decoded) + " leads outside the allowed folders (" + show(refused) + "); refused");
  } else if (found.path.empty() && !none) {
    diags_.warning("scene.texture-not-found", loc, "texture " + show(decoded) + " not found; kept as written");
  }
  resolved_.emplace(path, found);
  return found;
}

// MATERIAL_REF + MESH_MTLID → a leaf material. See import_ase.h for the rule.
std::int32_t Importer::leaf_material(std::int32_t mat, std::int32_t mtlid, SourceLoc loc) {
  const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(mat)) << 32) |
                            static_cast<std::uint32_t>(mtlid);
  if (auto it = leaf_cache_.find(key); it != leaf_cache_.end()) return it->second;
  std::int32_t cur = mat;
  // The depth bound guards against pathological nesting; each level is a child.
  for (std::size_t depth = 0; cur != kNone && depth < scene_.materials.size(); ++depth) {
    const Material& m = scene_.materials[static_cast<std::size_t>(cur)];
    if (m.submaterials.empty()) break;
    const auto count = static_cast<std::int64_t>(m.submaterials.size());
    bool contiguous = true;
    std::int64_t max_slot = -1;
    for (std::size_t i = 0; i < m.submaterial_slots.size(); ++i) {
      contiguous &= m.submaterial_slots[i] == static_cast<int>(i);
      max_slot = std::max<std::int64_t>(max_slot, m.submaterial_slots[i]);
    }
    const ase::Material* src = doc_materials_[static_cast<std::size_t>(cur)];
    std::int64_t slots = count;
    if (!contiguous) {
      // 64-bit: SUBMATERIAL 2147483647 + 1 must not wrap. At least one slot:
      // children all numbered below 0 (and no NUMSUBMTLS) leave slot 0 empty.
      slots = std::max<std::int64_t>({max_slot + 1, src->has_numsubmtls ? src->declared_submaterials : 0, 1});
    }
    const std::int64_t slot = ((static_cast<std::int64_t>(mtlid) % slots) + slots) % slots;
    std::int32_t next = kNone;
    if (contiguous) {
      next = m.submaterials[static_cast<std::size_t>(slot)];
    } else {
      for (std::size_t i = 0; i < m.submaterial_slots.size(); ++i) {
        if (m.submaterial_slots[i] == slot) next = m.submaterials[i];
      }
      if (next == kNone && !warned_empty_slot_[static_cast<std::size_t>(cur)]) {
        warned_empty_slot_[static_cast<std::size_t>(cur)] = 1;
        diags_.warning("scene.empty-submaterial", loc,
                       "MESH_MTLID " + std::to_string(mtlid) + " selects empty slot " + std::to_string(slot) +
                           " of material " + show(m.name) + "; those faces get no material");
      }
    }
    cur = next;
  }
  leaf_cache_.emplace(key, cur);
  return cur;
}

NodeKind kind_of(ase::ObjectKind k) {
  switch (k) {
    case ase::ObjectKind::kGeom: return NodeKind::kMesh;
    case ase::ObjectKind::kHelper: return NodeKind::kHelper;
    case ase::ObjectKind::kShape: return NodeKind::kShape;
    case ase::ObjectKind::kCamera: return NodeKind::kCamera;
    case ase::ObjectKind::kLight: return NodeKind::kLight;
  }
  return NodeKind::kHelper;
}

void Importer::create_nodes() {
  scene_.nodes.reserve(doc_.objects.size() + 8);
  object_node_.assign(doc_.objects.size(), kNone);
  for (std::size_t oi = 0; oi < doc_.objects.size(); ++oi) {
    const ase::Object& obj = doc_.objects[oi];
    Node n;
    n.name = obj.name;
    n.kind = kind_of(obj.kind);
    n.world = obj.tms.empty() ? Mat4(1.f) : obj.tms[0].matrix();
    n.wireframe_color = obj.wireframe_color;
    object_node_[oi] = static_cast<std::int32_t>(scene_.nodes.size());
    scene_.nodes.push_back(std::move(n));
    node_object_.push_back(static_cast<std::int32_t>(oi));
    node_is_target_.push_back(0);
    const bool has_target = obj.tms.size() >= 2 &&
                            (obj.kind == ase::ObjectKind::kCamera || obj.kind == ase::ObjectKind::kLight);
    if (has_target) {
      Node t;
      t.name = obj.name + ".Target";
      t.kind = NodeKind::kTarget;
      t.world = obj.tms[1].matrix();
      t.target_of = object_node_[oi];
      scene_.nodes.push_back(std::move(t));
      node_object_.push_back(static_cast<std::int32_t>(oi));
      node_is_target_.push_back(1);
    }
  }
}

void Importer::resolve_hierarchy() {
  std::vector<Node>& nodes = scene_.nodes;
  const std::size_t n = nodes.size();
  std::unordered_map<std::string, std::int32_t> by_name;
  by_name.reserve(n);
  for (std::size_t i = 0; i < n; ++i) by_name.emplace(nodes[i].name, static_cast<std::int32_t>(i));
  for (std::size_t i = 0; i < n; ++i) {
    if (node_is_target_[i]) continue;  // target nodes have no parent: world = their NODE_TM
    const ase::Object& obj = doc_.objects[static_cast<std::size_t>(node_object_[i])];
    if (!obj.has_parent || obj.parent.empty()) continue;
    auto it = by_name.find(obj.parent);
    if (it == by_name.end()) {
      diags_.warning("scene.unknown-parent", obj.loc,
                     "node " + show(obj.name) + " names unknown parent " + show(obj.parent) +
                         "; made a root");
      continue;
    }
    nodes[i].parent = it->second;
  }
  // Break cycles: walk up from each node, marking the path; meeting the path
  // again means the last link closes a cycle.
  std::vector<std::uint8_t> state(n, 0);  // 0 new, 1 on the current path, 2 done
  std::vector<std::int32_t> path;
  for (std::size_t i = 0; i < n; ++i) {
    path.clear();
    std::int32_t cur = static_cast<std::int32_t>(i);
    while (cur != kNone && state[static_cast<std::size_t>(cur)] == 0) {
      state[static_cast<std::size_t>(cur)] = 1;
      path.push_back(cur);
      cur = nodes[static_cast<std::size_t>(cur)].parent;
    }
    if (cur != kNone && state[static_cast<std::size_t>(cur)] == 1) {
      const std::size_t last = static_cast<std::size_t>(path.back());
      const ase::Object& obj = doc_.objects[static_cast<std::size_t>(node_object_[last])];
      diags_.warning("scene.cycle", obj.loc,
                     "node " + show(nodes[last].name) + " closes a parent cycle through " +
                         show(nodes[static_cast<std::size_t>(cur)].name) + "; made a root");
      nodes[last].parent = kNone;
    }
    for (std::int32_t p : path) state[static_cast<std::size_t>(p)] = 2;
  }
  // Roots in file order, then a depth-first, parent-before-child order.
  std::vector<std::uint32_t> child_start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (nodes[i].parent == kNone) {
      scene_.roots.push_back(static_cast<std::int32_t>(i));
    } else {
      ++child_start[static_cast<std::size_t>(nodes[i].parent) + 1];
    }
  }
  for (std::size_t i = 0; i < n; ++i) child_start[i + 1] += child_start[i];
  std::vector<std::int32_t> children(child_start[n]);
  {
    std::vector<std::uint32_t> fill(child_start.begin(), child_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (nodes[i].parent != kNone) children[fill[static_cast<std::size_t>(nodes[i].parent)]++] = static_cast<std::int32_t>(i);
    }
  }
  scene_.order.reserve(n);
  std::vector<std::int32_t> stack;
  for (auto r = scene_.roots.rbegin(); r != scene_.roots.rend(); ++r) stack.push_back(*r);
  while (!stack.empty()) {
    const std::int32_t cur = stack.back();
    stack.pop_back();
    scene_.order.push_back(cur);
    const std::size_t c = static_cast<std::size_t>(cur);
    for (std::uint32_t k = child_start[c + 1]; k > child_start[c]; --k) stack.push_back(children[k - 1]);
  }
}

void Importer::compute_transforms() {
  std::vector<Node>& nodes = scene_.nodes;
  inv_world_.resize(nodes.size());
  det_sign_.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    bool singular = false;
    inv_world_[i] = safe_inverse(nodes[i].world, &singular);
    if (singular) {
      const ase::Object& obj = doc_.objects[static_cast<std::size_t>(node_object_[i])];
      const SourceLoc loc = obj.tms.empty() ? obj.loc : obj.tms[node_is_target_[i] ? 1 : 0].loc;
      diags_.warning("scene.singular-tm", loc,
                     "NODE_TM of " + show(nodes[i].name) +
                         " is singular or not finite; its inverse keeps only the translation");
    }
    const float det = det3(nodes[i].world);
    nodes[i].mirrored = det < 0.f;
    det_sign_[i] = det < 0.f ? -1.f : 1.f;
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::int32_t p = nodes[i].parent;
    if (p == kNone) {
      nodes[i].local = nodes[i].world;
    } else {
      nodes[i].local = Mat4(inv_world_[static_cast<std::size_t>(p)] * DMat4(nodes[i].world));
    }
  }
}

void Importer::import_payloads() {
  for (std::size_t oi = 0; oi < doc_.objects.size(); ++oi) {
    const ase::Object& obj = doc_.objects[oi];
    const std::int32_t ni = object_node_[oi];
    switch (obj.kind) {
      case ase::ObjectKind::kGeom: build_mesh(obj, ni); break;
      case ase::ObjectKind::kCamera: build_camera(obj, ni); break;
      case ase::ObjectKind::kLight: build_light(obj, ni); break;
      case ase::ObjectKind::kHelper: build_helper(obj, ni); break;
      case ase::ObjectKind::kShape: build_shape(obj, ni); break;
    }
  }
}

// Hash of a corner's identity; the key fields themselves are compared on hit.
inline std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}
inline std::uint32_t float_bits(float f) { return std::bit_cast<std::uint32_t>(f + 0.f); }  // -0 → +0

// MATERIAL_REF → Node::material (only top-level materials can be named).
void Importer::assign_material(const ase::Object& obj, Node& node) {
  if (obj.material_ref < 0) return;
  if (static_cast<std::size_t>(obj.material_ref) < scene_.top_level_materials) {
    node.material = obj.material_ref;
    return;
  }
  diags_.warning("scene.material-ref", obj.loc,
                 "node " + show(obj.name) + ": MATERIAL_REF " + std::to_string(obj.material_ref) +
                     " but the file has " + std::to_string(scene_.top_level_materials) + " materials; no material used");
}

// Faces whose corners name missing vertices cannot be drawn: 0 in the result
// (error at the face, one summary warning). `dropped` counts them.
std::vector<std::uint8_t> Importer::check_faces(const ase::Object& obj, std::size_t& dropped) {
  const ase::Mesh& src = *obj.mesh;
  const std::size_t nv = src.vertices.size(), nf = src.faces.size();
  std::vector<std::uint8_t> face_ok(nf, 1);
  dropped = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const ase::Face& face = src.faces[f];
    for (std::uint32_t v : face.v) {
      if (v >= nv) {
        diags_.error("scene.face-index", face.loc,
                     "face " + std::to_string(face.index) + " uses vertex " + std::to_string(v) + ", mesh has " +
                         std::to_string(nv) + " vertices; face dropped");
        face_ok[f] = 0;
        ++dropped;
        break;
      }
    }
  }
  if (dropped) {
    diags_.warning("scene.faces-dropped", src.loc,
                   "mesh of " + show(obj.name) + ": " + std::to_string(dropped) + " of " + std::to_string(nf) +
                       " faces dropped (vertex index out of range)");
  }
  return face_ok;
}

// MESH_TFACELIST / MESH_CFACELIST: per face corner, the index into the
// channel's (colour) vertex list, kNoIndex where no index face names the face
// or an index is out of range (those corners get 0).
std::vector<std::uint32_t> Importer::index_face_corners(const ase::Mesh& src, const IndexLookup& faces_by_index,
                                                        const std::vector<ase::IndexFace>& ifaces, std::size_t nverts,
                                                        const char* what, const std::string& list) {
  std::vector<std::uint32_t> corner_idx(src.faces.size() * 3, kNoIndex);
  std::size_t unmatched = 0;
  for (const ase::IndexFace& t : ifaces) {
    const std::uint32_t f = faces_by_index.find(t.index);
    if (f == kNoIndex) {
      ++unmatched;
      continue;
    }
    bool ok = true;
    for (std::uint32_t v : t.v) {
      if (v >= nverts) {
        diags_.error("scene.tface-index", t.loc,
                     std::string(what) + " " + std::to_string(t.index) + " uses " + list + " entry " +
                         std::to_string(v) + ", the list has " + std::to_string(nverts) +
                         "; that face's values set to 0");
        ok = false;
        break;
      }
    }
    if (!ok) continue;
    for (int k = 0; k < 3; ++k) corner_idx[f * 3 + k] = t.v[k];
  }
  if (unmatched) {
    diags_.warning("scene.tface-unmatched", src.loc,
                   std::to_string(unmatched) + " " + what + " entries name no face; ignored");
  }
  return corner_idx;
}

// File normals of a mirrored node: no real file here shows which way they
// point, so trust the geometry: if they mostly disagree with the outward local
// normal, negate them.
void orient_mirrored_normals(const ase::Mesh& src, const std::vector<Vec3>& lp, const std::vector<std::uint8_t>& face_ok,
                             float det_sign, std::vector<Vec3>& cn) {
  double agree = 0.0;
  for (std::size_t f = 0; f < src.faces.size(); ++f) {
    if (!face_ok[f]) continue;
    const auto& v = src.faces[f].v;
    const Vec3 g = glm::cross(lp[v[1]] - lp[v[0]], lp[v[2]] - lp[v[0]]) * det_sign;
    agree += glm::dot(g, cn[f * 3] + cn[f * 3 + 1] + cn[f * 3 + 2]);
  }
  if (agree < 0.0)
    for (Vec3& n : cn) n = -n;
}

// Triangles by material: the submesh of each kept face (sorted by Scene
// material index, kNone first) and the faces in submesh order.
Importer::FaceGroups Importer::group_faces(const ase::Mesh& src, const Node& node,
                                           const std::vector<std::uint8_t>& face_ok, std::size_t dropped) {
  const std::size_t nf = src.faces.size();
  std::vector<std::int32_t> face_material(nf, kNone);
  for (std::size_t f = 0; f < nf; ++f) {
    if (face_ok[f] && node.material != kNone) face_material[f] = leaf_material(node.material, src.faces[f].mtlid, src.faces[f].loc);
  }
  FaceGroups g;
  for (std::size_t f = 0; f < nf; ++f)
    if (face_ok[f]) g.materials.push_back(face_material[f]);
  std::sort(g.materials.begin(), g.materials.end());
  g.materials.erase(std::unique(g.materials.begin(), g.materials.end()), g.materials.end());
  g.face_count.assign(g.materials.size(), 0);
  // Counting sort keeps file order inside each submesh.
  std::vector<std::uint32_t> slot(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!face_ok[f]) continue;
    slot[f] = static_cast<std::uint32_t>(std::lower_bound(g.materials.begin(), g.materials.end(), face_material[f]) -
                                         g.materials.begin());
    ++g.face_count[slot[f]];
  }
  std::vector<std::uint32_t> pos(g.materials.size(), 0);
  for (std::size_t k = 1; k < g.materials.size(); ++k) pos[k] = pos[k - 1] + g.face_count[k - 1];
  g.face_order.resize(nf - dropped);
  for (std::size_t f = 0; f < nf; ++f)
    if (face_ok[f]) g.face_order[pos[slot[f]]++] = static_cast<std::uint32_t>(f);
  return g;
}

// One render vertex per distinct (vertex, normal, tvert per channel, cvert),
// found with an open-addressing hash; mesh.indices gets the triangles in
// `face_order`, rewound for axes that flip handedness.
Importer::Corners Importer::weld_corners(const ase::Mesh& src, const std::vector<std::uint32_t>& face_order,
                                         const std::vector<Vec3>& cn, const std::vector<std::vector<std::uint32_t>>& tv,
                                         const std::vector<std::uint32_t>* cv, std::vector<std::uint32_t>& indices) {
  const std::size_t nch = tv.size();
  const bool has_colors = cv != nullptr;
  const std::size_t ncorners = face_order.size() * 3;
  std::size_t table_size = 16;
  while (table_size < ncorners * 2) table_size <<= 1;
  std::vector<std::uint32_t> table(table_size, kNoIndex);
  Corners out;
  out.source.reserve(ncorners / 2 + 4);
  out.normal.reserve(ncorners / 2 + 4);
  out.rep_corner.reserve(ncorners / 2 + 4);
  if (has_colors) out.cvert.reserve(ncorners / 2 + 4);
  out.tvert.reserve((ncorners / 2 + 4) * nch);
  indices.reserve(ncorners);
  const bool flip = axes_flip_winding(opt_.axes);
  static constexpr int kOrder[2][3] = {{0, 1, 2}, {0, 2, 1}};
  const int* order = kOrder[flip ? 1 : 0];
  for (std::uint32_t f : face_order) {
    for (int kk = 0; kk < 3; ++kk) {
      const std::uint32_t c = f * 3 + static_cast<std::uint32_t>(order[kk]);
      const std::uint32_t v = src.faces[f].v[order[kk]];
      const Vec3& n = cn[c];
      const std::uint32_t col = has_colors ? (*cv)[c] : kNoIndex;
      std::uint64_t h = mix(v, float_bits(n.x));
      h = mix(h, float_bits(n.y));
      h = mix(h, float_bits(n.z));
      h = mix(h, col);
      for (std::size_t ch = 0; ch < nch; ++ch) h = mix(h, tv[ch][c]);
      std::size_t slot = static_cast<std::size_t>(h) & (table_size - 1);
      std::uint32_t found = kNoIndex;
      while (table[slot] != kNoIndex) {
        const std::uint32_t r = table[slot];
        bool same = out.source[r] == v && float_bits(out.normal[r].x) == float_bits(n.x) &&
                    float_bits(out.normal[r].y) == float_bits(n.y) && float_bits(out.normal[r].z) == float_bits(n.z) &&
                    (!has_colors || out.cvert[r] == col);
        for (std::size_t ch = 0; same && ch < nch; ++ch) same = out.tvert[r * nch + ch] == tv[ch][c];
        if (same) {
          found = r;
          break;
        }
        slot = (slot + 1) & (table_size - 1);
      }
      if (found == kNoIndex) {
        found = static_cast<std::uint32_t>(out.source.size());
        table[slot] = found;
        out.source.push_back(v);
        out.normal.push_back(n);
        out.rep_corner.push_back(c);
        if (has_colors) out.cvert.push_back(col);
        for (std::size_t ch = 0; ch < nch; ++ch) out.tvert.push_back(tv[ch][c]);
      }
      indices.push_back(found);
    }
  }
  return out;
}

// The render vertices' attributes in Scene::axes: positions (local space),
// normals, UVs per channel (0 where a corner has none), colours.
void Importer::fill_vertices(const ase::Mesh& src, const std::vector<Vec3>& lp, const Corners& rv, bool has_colors,
                             Mesh& mesh) {
  const std::size_t nr = rv.source.size();
  const std::size_t nch = src.channels.size();
  const Axes axes = opt_.axes;
  mesh.positions.resize(nr);
  mesh.normals.resize(nr);
  for (std::size_t r = 0; r < nr; ++r) {
    mesh.positions[r] = convert_point(axes, lp[rv.source[r]]);
    mesh.normals[r] = convert_point(axes, rv.normal[r]);
    const Vec3& p = mesh.positions[r];
    if (is_finite(p)) mesh.bounds.add(p);
  }
  mesh.uvs.resize(nch);
  for (std::size_t ch = 0; ch < nch; ++ch) {
    const std::vector<Vec3>& tverts = src.channels[ch].tverts;
    std::vector<Vec2>& uv = mesh.uvs[ch];
    uv.resize(nr);
    for (std::size_t r = 0; r < nr; ++r) {
      const std::uint32_t t = rv.tvert[r * nch + ch];
      const Vec2 raw = t == kNoIndex ? Vec2(0.f) : Vec2(tverts[t].x, tverts[t].y);
      uv[r] = convert_uv(axes, raw);
    }
  }
  if (has_colors) {
    mesh.colors.resize(nr);
    for (std::size_t r = 0; r < nr; ++r) {
      const std::uint32_t t = rv.cvert[r];
      mesh.colors[r] = t == kNoIndex ? Vec4(0.f, 0.f, 0.f, 1.f) : Vec4(src.cverts[t], 1.f);
    }
  }
}

// GEOMOBJECT → the node's material and its Mesh: vertices into local space,
// bad faces dropped, corner normals, faces grouped by material, corners welded.
void Importer::build_mesh(const ase::Object& obj, std::int32_t node_index) {
  Node& node = scene_.nodes[static_cast<std::size_t>(node_index)];
  assign_material(obj, node);
  if (!obj.mesh) return;
  const ase::Mesh& src = *obj.mesh;
  const DMat4& inv = inv_world_[static_cast<std::size_t>(node_index)];
  const float det_sign = det_sign_[static_cast<std::size_t>(node_index)];
  const std::size_t nv = src.vertices.size();
  const std::size_t nf = src.faces.size();
  node.source_vertices = static_cast<std::uint32_t>(nv);
  node.source_faces = static_cast<std::uint32_t>(nf);

  std::vector<Vec3> lp(nv);
  for (std::size_t i = 0; i < nv; ++i) lp[i] = xform(inv, src.vertices[i]);
  std::size_t dropped = 0;
  const std::vector<std::uint8_t> face_ok = check_faces(obj, dropped);
  IndexLookup faces_by_index;
  faces_by_index.build(src.faces, [](const ase::Face& f) { return static_cast<std::size_t>(f.index); });

  const std::size_t nch = src.channels.size();
  std::vector<std::vector<std::uint32_t>> tv(nch);
  for (std::size_t c = 0; c < nch; ++c) {
    tv[c] = index_face_corners(src, faces_by_index, src.channels[c].tfaces, src.channels[c].tverts.size(), "tface",
                               "channel " + std::to_string(src.channels[c].channel) + " texture vertex");
  }
  const bool has_colors = !src.cverts.empty();
  std::vector<std::uint32_t> cv;
  if (has_colors) cv = index_face_corners(src, faces_by_index, src.cfaces, src.cverts.size(), "cface", "vertex colour");

  NormalInput nin;
  nin.mesh = &src;
  nin.local = &lp;
  nin.face_ok = &face_ok;
  nin.faces_by_index = &faces_by_index;
  nin.det_sign = det_sign;
  nin.diags = &diags_;
  std::vector<Vec3> cn = corner_normals(nin);
  if (det_sign < 0.f && src.has_normals) orient_mirrored_normals(src, lp, face_ok, det_sign, cn);

  const FaceGroups groups = group_faces(src, node, face_ok, dropped);
  Mesh mesh;
  mesh.source_vertices = static_cast<std::uint32_t>(nv);
  mesh.source_faces = static_cast<std::uint32_t>(nf);
  Corners rv = weld_corners(src, groups.face_order, cn, tv, has_colors ? &cv : nullptr, mesh.indices);
  fill_vertices(src, lp, rv, has_colors, mesh);
  std::uint32_t first = 0;
  for (std::size_t k = 0; k < groups.materials.size(); ++k) {
    mesh.submeshes.push_back(Submesh{groups.materials[k], first * 3, groups.face_count[k] * 3});
    first += groups.face_count[k];
  }
  mesh.source_vertex = std::move(rv.source);
  if (!obj.mesh_animation.empty()) build_snapshots(obj, node, mesh, inv, rv.rep_corner, det_sign);
  node.mesh = static_cast<std::int32_t>(scene_.meshes.size());
  scene_.meshes.push_back(std::move(mesh));
}

void Importer::build_snapshots(const ase::Object& obj, Node& node, Mesh& mesh, const DMat4& inv,
                               const std::vector<std::uint32_t>& rep_corner, float det_sign) {
  const ase::Mesh& base = *obj.mesh;
  for (const ase::Mesh& snap : obj.mesh_animation) {
    bool same = snap.vertices.size() == base.vertices.size() && snap.faces.size() == base.faces.size();
    for (std::size_t f = 0; same && f < base.faces.size(); ++f) {
      same = std::equal(std::begin(base.faces[f].v), std::end(base.faces[f].v), std::begin(snap.faces[f].v));
    }
    if (!same) {
      diags_.warning("scene.mesh-animation-topology", snap.loc,
                     "MESH_ANIMATION of " + show(node.name) + " at tick " + std::to_string(snap.timevalue) +
                         " has a different topology than the mesh; snapshot skipped");
      continue;
    }
    std::vector<Vec3> lp(snap.vertices.size());
    for (std::size_t i = 0; i < lp.size(); ++i) lp[i] = xform(inv, snap.vertices[i]);
    std::vector<std::uint8_t> face_ok(snap.faces.size(), 1);
    for (std::size_t f = 0; f < snap.faces.size(); ++f)
      for (std::uint32_t v : snap.faces[f].v)
        if (v >= lp.size()) face_ok[f] = 0;
    IndexLookup by_index;
    by_index.build(snap.faces, [](const ase::Face& f) { return static_cast<std::size_t>(f.index); });
    NormalInput nin;
    nin.mesh = &snap;
    nin.local = &lp;
    nin.face_ok = &face_ok;
    nin.faces_by_index = &by_index;
    nin.det_sign = det_sign;
    const std::vector<Vec3> cn = corner_normals(nin);
    Mesh::Snapshot s;
    s.time_s = scene_.time.tick_to_seconds(snap.timevalue);
    s.positions.resize(mesh.source_vertex.size());
    s.normals.resize(mesh.source_vertex.size());
    for (std::size_t r = 0; r < mesh.source_vertex.size(); ++r) {
      s.positions[r] = convert_point(scene_.axes, lp[mesh.source_vertex[r]]);
      s.normals[r] = convert_point(scene_.axes, cn[rep_corner[r]]);
    }
    mesh.snapshots.push_back(std::move(s));
  }
}

void Importer::build_camera(const ase::Object& obj, std::int32_t node_index) {
  Camera cam;
  if (!obj.camera.empty()) {
    const ase::CameraSettings& s = obj.camera.front();
    cam.fov_x = s.fov;
    cam.near_clip = s.near_clip;
    cam.far_clip = s.far_clip;
    cam.target_distance = s.target_distance;
  }
  cam.fov_y = 2.f * std::atan(std::tan(cam.fov_x * 0.5f) / kAseCameraAspect);
  if (node_index + 1 < static_cast<std::int32_t>(scene_.nodes.size()) &&
      scene_.nodes[static_cast<std::size_t>(node_index) + 1].target_of == node_index) {
    cam.has_target = true;
    cam.target_node = node_index + 1;
  }
  scene_.nodes[static_cast<std::size_t>(node_index)].camera = static_cast<std::int32_t>(scene_.cameras.size());
  scene_.cameras.push_back(cam);
}

void Importer::build_light(const ase::Object& obj, std::int32_t node_index) {
  Light light;
  const std::string& t = obj.light_type;
  if (t == "Omni") {
    light.type = LightType::kOmni;
  } else if (t == "Target" || t == "Free" || t == "TargetSpot" || t == "FreeSpot") {
    light.type = LightType::kSpot;
  } else if (t == "Directional" || t == "TargetDirect" || t == "FreeDirect") {
    light.type = LightType::kDirectional;
  } else {
    diags_.warning("scene.light-type", obj.loc,
                   "light " + show(obj.name) + " has unknown LIGHT_TYPE " + show(t) + "; treated as omni");
  }
  if (!obj.light.empty()) {
    const ase::LightSettings& s = obj.light.front();
    light.color = s.color;
    light.intensity = s.intensity;
    light.hotspot = glm::radians(s.hotspot);
    light.falloff = glm::radians(s.falloff);
  }
  light.enabled = obj.light_use;
  light.shadows = !obj.light_shadows.empty() && obj.light_shadows != "Off";
  if (node_index + 1 < static_cast<std::int32_t>(scene_.nodes.size()) &&
      scene_.nodes[static_cast<std::size_t>(node_index) + 1].target_of == node_index) {
    light.has_target = true;
    light.target_node = node_index + 1;
  }
  scene_.nodes[static_cast<std::size_t>(node_index)].light = static_cast<std::int32_t>(scene_.lights.size());
  scene_.lights.push_back(light);
}

void Importer::build_helper(const ase::Object& obj, std::int32_t node_index) {
  Helper h;
  h.helper_class = obj.helper_class;
  if (obj.bbox_min && obj.bbox_max) {
    const DMat4& inv = inv_world_[static_cast<std::size_t>(node_index)];
    const Vec3 lo = *obj.bbox_min, hi = *obj.bbox_max;
    // The box is world-aligned; its local bounds enclose its 8 corners.
    for (int i = 0; i < 8; ++i) {
      const Vec3 corner((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
      const Vec3 p = convert_point(scene_.axes, xform(inv, corner));
      if (is_finite(p)) h.bounds.add(p);
    }
  }
  scene_.nodes[static_cast<std::size_t>(node_index)].helper = static_cast<std::int32_t>(scene_.helpers.size());
  scene_.helpers.push_back(std::move(h));
}

void Importer::build_shape(const ase::Object& obj, std::int32_t node_index) {
  Shape shape;
  const DMat4& inv = inv_world_[static_cast<std::size_t>(node_index)];
  for (const ase::ShapeLine& line : obj.lines) {
    Shape::Line l;
    l.closed = line.closed;
    l.points.reserve(line.points.size());
    for (const Vec3& p : line.points) l.points.push_back(convert_point(scene_.axes, xform(inv, p)));
    shape.lines.push_back(std::move(l));
  }
  scene_.nodes[static_cast<std::size_t>(node_index)].shape = static_cast<std::int32_t>(scene_.shapes.size());
  scene_.shapes.push_back(std::move(shape));
}

// The one place node matrices change convention (meshes convert as they are built).
void Importer::convert_nodes() {
  if (scene_.axes == Axes::kMax) return;
  for (Node& n : scene_.nodes) {
    n.world = convert_matrix(scene_.axes, n.world);
    n.local = convert_matrix(scene_.axes, n.local);
  }
}

}  // namespace

Scene import_ase(const ase::Document& doc, const ImportOptions& options, Diagnostics& diags) {
  Scene scene;
  Importer(doc, options, diags, scene).run();
  return scene;
}

}  // namespace asekit
