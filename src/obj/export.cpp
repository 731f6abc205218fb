// Scene → OBJ + MTL. World-space, triangles only; see asekit/obj/export.h.
#include "asekit/obj/export.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/anim/vertex_anim.h"
#include "asekit/core/text.h"

namespace asekit::obj {

namespace {

void put(std::string& out, float v) {
  if (!std::isfinite(v)) v = 0.f;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void put(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// "key x y z\n"
void put_vec3(std::string& out, const char* key, const Vec3& v) {
  out += key;
  for (int i = 0; i < 3; ++i) out += ' ', put(out, v[i]);
  out += '\n';
}

// OBJ / MTL names end at whitespace; file names must survive any file system.
// UTF-8 characters from U+00C0 on (Scene names are UTF-8: Hangul, kana, "é")
// are kept in both; other bytes and ASCII that does not fit become '_'.
std::string safe_name(std::string_view s, bool file) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80 ? 1 : utf8_sequence_length(s, i);
    if (n > 1 && c > 0xC2) {
      out.append(s.substr(i, n));
    } else {
      const bool ok = file ? (std::isalnum(c) || c == '.' || c == '-' || c == '_') : (c > 32 && c < 127);
      out.push_back(ok ? static_cast<char>(c) : '_');
    }
    i += n == 0 ? 1 : n;
  }
  return out.empty() ? std::string("unnamed") : out;
}

const char* mtl_key(MapKind kind) {
  switch (kind) {
    case MapKind::kDiffuse: return "map_Kd";
    case MapKind::kAmbient: return "map_Ka";
    case MapKind::kSpecular: return "map_Ks";
    case MapKind::kShine: case MapKind::kShineStrength: return "map_Ns";
    case MapKind::kOpacity: return "map_d";
    case MapKind::kBump: return "map_bump";
    case MapKind::kSelfIllum: return "map_Ke";
    default: return nullptr;
  }
}

// One export: the .mtl written as materials are first used, the .obj node by node.
class Writer {
 public:
  Writer(const Scene& scene, const ExportOptions& opt, ExportResult& res) : scene_(scene), opt_(opt), res_(res) {}

  bool evaluate_pose();
  void write_node(std::size_t ni);
  void finish();

 private:
  void warn(std::string_view code, std::string message);
  const std::string* material(std::int32_t mi);
  void write_maps(const Material& m);
  std::string copy_texture(const TextureMap& map);  // output name, or empty when unreadable
  bool world_vertices(std::size_t ni, const Mesh& m, bool has_normals);
  void write_faces(const Mesh& m, bool has_uv, bool has_normals);

  const Scene& scene_;
  const ExportOptions& opt_;
  ExportResult& res_;
  std::set<std::string> warned_;
  std::vector<Mat4> worlds_;
  // Materials: only those used, under unique OBJ-safe names.
  std::map<std::int32_t, std::string> mat_name_;
  std::set<std::string> used_names_;
  std::map<std::string, std::string> copied_;  // resolved path → output name
  std::string mtl_ = "# asekit OBJ export\n";
  std::string obj_ = "# asekit OBJ export\nmtllib " + opt_.stem + ".mtl\n";
  std::uint64_t base_v_ = 1, base_t_ = 1, base_n_ = 1;  // OBJ indices are 1-based and global
  std::vector<Vec3> pos_, nor_;                          // the node being written, world space
};

void Writer::warn(std::string_view code, std::string message) {
  if (!warned_.insert(message).second) return;
  res_.diagnostics.warning(code, {}, std::move(message));
}

// The rest worlds, or the pose of opt_.clip at opt_.time_s.
bool Writer::evaluate_pose() {
  const std::size_t nn = scene_.nodes.size();
  std::vector<Mat4> locals(nn);
  worlds_.resize(nn);
  const Clip* clip = opt_.posed ? opt_.clip : nullptr;
  const anim::PoseBindings bindings = anim::PoseBindings::build(scene_, clip);
  anim::PoseJob job{&scene_, clip, &bindings, opt_.time_s, {}, locals, worlds_};
  if (!job.Run()) {
    res_.diagnostics.error("obj.pose", {}, "cannot evaluate the pose");
    return false;
  }
  if (!opt_.posed)
    for (std::size_t i = 0; i < nn; ++i) worlds_[i] = scene_.nodes[i].world;
  return true;
}

// The material's OBJ name, writing its `newmtl` block on first use; null for kNone.
const std::string* Writer::material(std::int32_t mi) {
  if (mi < 0 || static_cast<std::size_t>(mi) >= scene_.materials.size()) return nullptr;
  if (auto it = mat_name_.find(mi); it != mat_name_.end()) return &it->second;
  const Material& m = scene_.materials[static_cast<std::size_t>(mi)];
  std::string name = safe_name(m.name, false);
  for (int k = 2; used_names_.count(name); ++k) name = safe_name(m.name, false) + "_" + std::to_string(k);
  used_names_.insert(name);
  mtl_ += "\nnewmtl " + name + "\n";
  put_vec3(mtl_, "Ka", m.ambient);
  put_vec3(mtl_, "Kd", m.diffuse);
  put_vec3(mtl_, "Ks", m.specular * std::clamp(m.shine_strength, 0.f, 1.f));
  Vec3 ke = m.emissive;
  if (ke == Vec3(0.f) && m.self_illum > 0.f) ke = m.diffuse * m.self_illum;
  if (ke != Vec3(0.f)) put_vec3(mtl_, "Ke", ke);
  // Max glossiness 0..1 → Phong exponent (Max uses 2^(10·gloss) up to ~1000).
  mtl_ += "Ns ", put(mtl_, std::clamp(std::exp2(10.f * std::clamp(m.shine, 0.f, 1.f)), 1.f, 1000.f)), mtl_ += '\n';
  mtl_ += "d ", put(mtl_, std::clamp(m.opacity, 0.f, 1.f)), mtl_ += '\n';
  mtl_ += m.shine_strength > 0.f ? "illum 2\n" : "illum 1\n";
  write_maps(m);
  return &(mat_name_[mi] = name);
}

void Writer::write_maps(const Material& m) {
  for (const TextureMap& map : m.maps) {
    if (map.resolved.empty()) continue;
    const char* key = mtl_key(map.kind);
    if (!key) {
      warn("obj.map-kind", "material \"" + printable(m.name) + "\": " + to_string(map.kind) + " map has no MTL key: not exported");
      continue;
    }
    const std::string ref = copy_texture(map);
    if (ref.empty()) continue;
    mtl_ += key;
    mtl_ += ' ';
    mtl_ += ref;
    mtl_ += '\n';
  }
}

std::string Writer::copy_texture(const TextureMap& map) {
  if (auto it = copied_.find(map.resolved); it != copied_.end()) return it->second;
  if (!opt_.read_file) return map.resolved;
  std::string bytes;
  if (!opt_.read_file(map.resolved, bytes)) {
    warn("obj.texture-read", "texture \"" + printable(map.resolved) + "\" cannot be read: not exported");
    return {};
  }
  // Named after the model's (UTF-8) name of the map, not the file found,
  // whose bytes may be a legacy code page.
  const std::string& label = map.path.empty() ? map.resolved : map.path;
  const std::size_t slash = label.find_last_of("/\\");
  std::string ref = opt_.stem + "_" + std::to_string(copied_.size()) + "_" +
                    safe_name(slash == std::string::npos ? label : label.substr(slash + 1), true);
  copied_[map.resolved] = ref;
  res_.files.push_back({ref, std::move(bytes)});
  return ref;
}

// pos_ / nor_ ← the mesh of node `ni` in world space: snapshots blended when
// posed, then skinned, or else transformed by the node's world.
bool Writer::world_vertices(std::size_t ni, const Mesh& m, bool has_normals) {
  const std::size_t n = m.positions.size();
  pos_.assign(m.positions.begin(), m.positions.end());
  nor_.assign(n, Vec3(0.f));
  if (has_normals) std::copy(m.normals.begin(), m.normals.end(), nor_.begin());
  if (opt_.posed && !m.snapshots.empty())
    anim::blend_snapshots(m, opt_.time_s, pos_, has_normals ? std::span<Vec3>(nor_) : std::span<Vec3>());
  const Skin* skin = m.skin >= 0 && static_cast<std::size_t>(m.skin) < scene_.skins.size()
                         ? &scene_.skins[static_cast<std::size_t>(m.skin)]
                         : nullptr;
  if (skin) {
    std::vector<Vec3> sp(n), sn(has_normals ? n : 0);
    if (!anim::skin_mesh(scene_, *skin, worlds_, sp, sn)) return false;
    pos_.swap(sp);
    if (has_normals) nor_.swap(sn);
    return true;
  }
  const Mat4& w = worlds_[ni];
  const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(w)));
  for (Vec3& p : pos_) p = transform_point(w, p);
  for (Vec3& v : nor_) {
    const Vec3 t = nm * v;
    const float len = glm::length(t);
    v = len > 0.f ? t / len : t;
  }
  return true;
}

void Writer::write_node(std::size_t ni) {
  const Node& node = scene_.nodes[ni];
  if (node.mesh < 0 || static_cast<std::size_t>(node.mesh) >= scene_.meshes.size()) return;
  const Mesh& m = scene_.meshes[static_cast<std::size_t>(node.mesh)];
  const std::size_t n = m.positions.size();
  if (n == 0 || m.indices.size() < 3) return;
  const bool has_normals = m.normals.size() == n;
  if (!world_vertices(ni, m, has_normals))
    warn("obj.skin", "skin of node \"" + printable(node.name) + "\" could not be applied: rest mesh written");
  obj_ += "o " + safe_name(node.name, false) + "\n";
  for (const Vec3& p : pos_) put_vec3(obj_, "v", p);
  const bool has_uv = !m.uvs.empty() && m.uvs[0].size() == n;
  const bool flip_v = scene_.axes != Axes::kMax;  // gl / d3d store (u, 1 − v)
  if (has_uv)
    for (const Vec2& t : m.uvs[0]) obj_ += "vt ", put(obj_, t.x), obj_ += ' ', put(obj_, flip_v ? 1.f - t.y : t.y), obj_ += '\n';
  if (has_normals)
    for (const Vec3& v : nor_) put_vec3(obj_, "vn", v);
  write_faces(m, has_uv, has_normals);
  base_v_ += n;
  if (has_uv) base_t_ += n;
  if (has_normals) base_n_ += n;
}

// One `usemtl` per submesh, then its triangles counter-clockwise ("f v/t/n").
void Writer::write_faces(const Mesh& m, bool has_uv, bool has_normals) {
  const std::size_t n = m.positions.size();
  const bool rewind = axes_flip_winding(scene_.axes);  // d3d: clockwise fronts
  for (const Submesh& sm : m.submeshes) {
    if (std::size_t(sm.first_index) + sm.index_count > m.indices.size()) continue;
    if (const std::string* name = material(sm.material)) obj_ += "usemtl " + *name + "\n";
    for (std::uint32_t i = 0; i + 2 < sm.index_count; i += 3) {
      std::uint32_t c[3] = {m.indices[sm.first_index + i], m.indices[sm.first_index + i + 1],
                            m.indices[sm.first_index + i + 2]};
      if (rewind) std::swap(c[1], c[2]);
      if (c[0] >= n || c[1] >= n || c[2] >= n) continue;
      obj_ += 'f';
      for (std::uint32_t v : c) {
        obj_ += ' ';
        put(obj_, base_v_ + v);
        if (has_uv || has_normals) obj_ += '/';
        if (has_uv) put(obj_, base_t_ + v);
        if (has_normals) obj_ += '/', put(obj_, base_n_ + v);
      }
      obj_ += '\n';
    }
  }
}

void Writer::finish() {
  res_.files.insert(res_.files.begin(), OutputFile{opt_.stem + ".mtl", std::move(mtl_)});
  res_.files.insert(res_.files.begin(), OutputFile{opt_.stem + ".obj", std::move(obj_)});
  res_.ok = true;
}

}  // namespace

ExportResult export_obj(const Scene& scene, const ExportOptions& opt) {
  ExportResult res;
  Writer w(scene, opt, res);
  if (!w.evaluate_pose()) return res;
  for (std::size_t ni = 0; ni < scene.nodes.size(); ++ni) w.write_node(ni);
  w.finish();
  return res;
}

}  // namespace asekit::obj
