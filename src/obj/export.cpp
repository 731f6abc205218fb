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
#include "asekit/core/diagnostics.h"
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

const char* mtl_key(std::string_view kind) {
  if (kind == "diffuse") return "map_Kd";
  if (kind == "ambient") return "map_Ka";
  if (kind == "specular") return "map_Ks";
  if (kind == "shine" || kind == "shinestrength") return "map_Ns";
  if (kind == "opacity") return "map_d";
  if (kind == "bump") return "map_bump";
  if (kind == "selfillum") return "map_Ke";
  return nullptr;
}

}  // namespace

ExportResult export_obj(const Scene& scene, const ExportOptions& opt) {
  ExportResult res;
  std::set<std::string> warned;
  const auto warn = [&](std::string w) {
    if (warned.insert(w).second) res.warnings.push_back(std::move(w));
  };
  const std::size_t nn = scene.nodes.size();
  std::vector<Mat4> locals(nn), worlds(nn);
  const Clip* clip = opt.posed ? opt.clip : nullptr;
  const anim::PoseBindings bindings = anim::PoseBindings::build(scene, clip);
  anim::PoseJob job{&scene, clip, &bindings, opt.time_s, {}, locals, worlds};
  if (!job.Run()) {
    res.error = "cannot evaluate the pose";
    return res;
  }
  if (!opt.posed)
    for (std::size_t i = 0; i < nn; ++i) worlds[i] = scene.nodes[i].world;

  // Materials: only those used, under unique OBJ-safe names.
  std::map<std::int32_t, std::string> mat_name;
  std::set<std::string> used_names;
  std::string mtl = "# asekit OBJ export\n";
  std::map<std::string, std::string> copied;  // resolved path → output name
  const auto material = [&](std::int32_t mi) -> const std::string* {
    if (mi < 0 || static_cast<std::size_t>(mi) >= scene.materials.size()) return nullptr;
    if (auto it = mat_name.find(mi); it != mat_name.end()) return &it->second;
    const Material& m = scene.materials[static_cast<std::size_t>(mi)];
    std::string name = safe_name(m.name, false);
    for (int k = 2; used_names.count(name); ++k) name = safe_name(m.name, false) + "_" + std::to_string(k);
    used_names.insert(name);
    mtl += "\nnewmtl " + name + "\n";
    const auto rgb = [&](const char* key, const Vec3& c) {
      mtl += key;
      for (int i = 0; i < 3; ++i) mtl += ' ', put(mtl, c[i]);
      mtl += '\n';
    };
    rgb("Ka", m.ambient);
    rgb("Kd", m.diffuse);
    rgb("Ks", m.specular * std::clamp(m.shine_strength, 0.f, 1.f));
    Vec3 ke = m.emissive;
    if (ke == Vec3(0.f) && m.self_illum > 0.f) ke = m.diffuse * m.self_illum;
    if (ke != Vec3(0.f)) rgb("Ke", ke);
    // Max glossiness 0..1 → Phong exponent (Max uses 2^(10·gloss) up to ~1000).
    mtl += "Ns ", put(mtl, std::clamp(std::exp2(10.f * std::clamp(m.shine, 0.f, 1.f)), 1.f, 1000.f)), mtl += '\n';
    mtl += "d ", put(mtl, std::clamp(m.opacity, 0.f, 1.f)), mtl += '\n';
    mtl += m.shine_strength > 0.f ? "illum 2\n" : "illum 1\n";
    for (const TextureMap& map : m.maps) {
      const char* key = mtl_key(map.kind);
      if (map.resolved.empty()) continue;
      if (!key) {
        warn("material \"" + printable(m.name) + "\": " + map.kind + " map has no MTL key: not exported");
        continue;
      }
      std::string ref;
      if (auto it = copied.find(map.resolved); it != copied.end()) {
        ref = it->second;
      } else if (!opt.read_file) {
        ref = map.resolved;
      } else {
        std::string bytes;
        if (!opt.read_file(map.resolved, bytes)) {
          warn("texture \"" + printable(map.resolved) + "\" cannot be read: not exported");
          continue;
        }
        // Named after the model's (UTF-8) name of the map, not the file found,
        // whose bytes may be a legacy code page.
        const std::string& label = map.path.empty() ? map.resolved : map.path;
        const std::size_t slash = label.find_last_of("/\\");
        ref = opt.stem + "_" + std::to_string(copied.size()) + "_" +
              safe_name(slash == std::string::npos ? label : label.substr(slash + 1), true);
        copied[map.resolved] = ref;
        res.files.push_back({ref, std::move(bytes)});
      }
      mtl += key;
      mtl += ' ';
      mtl += ref;
      mtl += '\n';
    }
    return &(mat_name[mi] = name);
  };

  std::string obj = "# asekit OBJ export\nmtllib " + opt.stem + ".mtl\n";
  std::uint64_t base_v = 1, base_t = 1, base_n = 1;
  const bool flip_v = scene.axes != Axes::kMax;        // gl / d3d store (u, 1 − v)
  const bool rewind = axes_flip_winding(scene.axes);   // d3d: clockwise fronts
  std::vector<Vec3> pos, nor;
  for (std::size_t ni = 0; ni < nn; ++ni) {
    const Node& node = scene.nodes[ni];
    if (node.mesh < 0 || static_cast<std::size_t>(node.mesh) >= scene.meshes.size()) continue;
    const Mesh& m = scene.meshes[static_cast<std::size_t>(node.mesh)];
    const std::size_t n = m.positions.size();
    if (n == 0 || m.indices.size() < 3) continue;
    pos.assign(m.positions.begin(), m.positions.end());
    nor.assign(n, Vec3(0.f));
    const bool has_normals = m.normals.size() == n;
    if (has_normals) std::copy(m.normals.begin(), m.normals.end(), nor.begin());
    if (opt.posed && !m.snapshots.empty()) anim::blend_snapshots(m, opt.time_s, pos, has_normals ? std::span<Vec3>(nor) : std::span<Vec3>());
    const Skin* skin = m.skin >= 0 && static_cast<std::size_t>(m.skin) < scene.skins.size()
                           ? &scene.skins[static_cast<std::size_t>(m.skin)]
                           : nullptr;
    if (skin) {
      std::vector<Vec3> sp(n), sn(has_normals ? n : 0);
      if (anim::skin_mesh(scene, *skin, worlds, sp, sn)) {
        pos.swap(sp);
        if (has_normals) nor.swap(sn);
      } else {
        warn("skin of node \"" + printable(node.name) + "\" could not be applied: rest mesh written");
      }
    } else {
      const Mat4& w = worlds[ni];
      const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(w)));
      for (Vec3& p : pos) p = transform_point(w, p);
      for (Vec3& v : nor) {
        const Vec3 t = nm * v;
        const float len = glm::length(t);
        v = len > 0.f ? t / len : t;
      }
    }
    obj += "o " + safe_name(node.name, false) + "\n";
    for (const Vec3& p : pos) {
      obj += 'v';
      for (int i = 0; i < 3; ++i) obj += ' ', put(obj, p[i]);
      obj += '\n';
    }
    const bool has_uv = !m.uvs.empty() && m.uvs[0].size() == n;
    if (has_uv) {
      for (const Vec2& t : m.uvs[0]) {
        obj += "vt ", put(obj, t.x), obj += ' ', put(obj, flip_v ? 1.f - t.y : t.y), obj += '\n';
      }
    }
    if (has_normals) {
      for (const Vec3& v : nor) {
        obj += "vn";
        for (int i = 0; i < 3; ++i) obj += ' ', put(obj, v[i]);
        obj += '\n';
      }
    }
    for (const Submesh& sm : m.submeshes) {
      if (std::size_t(sm.first_index) + sm.index_count > m.indices.size()) continue;
      if (const std::string* name = material(sm.material)) obj += "usemtl " + *name + "\n";
      for (std::uint32_t i = 0; i + 2 < sm.index_count; i += 3) {
        std::uint32_t c[3] = {m.indices[sm.first_index + i], m.indices[sm.first_index + i + 1],
                              m.indices[sm.first_index + i + 2]};
        if (rewind) std::swap(c[1], c[2]);
        if (c[0] >= n || c[1] >= n || c[2] >= n) continue;
        obj += 'f';
        for (std::uint32_t v : c) {
          obj += ' ';
          put(obj, base_v + v);
          if (has_uv || has_normals) obj += '/';
          if (has_uv) put(obj, base_t + v);
          if (has_normals) obj += '/', put(obj, base_n + v);
        }
        obj += '\n';
      }
    }
    base_v += n;
    if (has_uv) base_t += n;
    if (has_normals) base_n += n;
  }
  res.files.insert(res.files.begin(), OutputFile{opt.stem + ".mtl", std::move(mtl)});
  res.files.insert(res.files.begin(), OutputFile{opt.stem + ".obj", std::move(obj)});
  res.ok = true;
  return res;
}

}  // namespace asekit::obj
