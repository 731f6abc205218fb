// glTF meshes and skins → Scene meshes, shapes and skins (import_gltf_importer.h).
#include "import_gltf_importer.h"

namespace asekit::gltf_import {

// asekit's exports move a skinned mesh by its skin's extras.asekit.rebind
// (and its inverse into the inverse bind matrices) for other readers' sake:
// undone here, so the rest mesh and the offsets come back as they were.
Mat4 Importer::skin_rebind(std::int64_t gskin) {
  if (gskin < 0) return Mat4(1.f);
  const Json* ax = asekit_extras(array("skins")[static_cast<std::size_t>(gskin)]);
  const Json* rb = ax ? member(*ax, "rebind") : nullptr;
  if (!rb || !rb->is_array() || rb->size() != 16) return Mat4(1.f);
  Mat4 m(1.f);
  for (int c = 0; c < 16; ++c) {
    if (!(*rb)[static_cast<std::size_t>(c)].is_number()) return Mat4(1.f);
    m[c / 4][c % 4] = (*rb)[static_cast<std::size_t>(c)].get<float>();
  }
  return is_finite(m) && std::abs(glm::determinant(glm::mat3(m))) > 1e-12f ? m : Mat4(1.f);
}

// What every primitive shares: UV channels, colours, the morph target count
// (the smallest of the triangle primitives') and the default weights.
void Importer::scan_primitives(const Json& gmesh, const Json& prims, MeshBuild& b) {
  std::size_t targets = std::numeric_limits<std::size_t>::max();
  for (const Json& p : prims) {
    const Json* attrs = member(p, "attributes");
    if (!attrs || !attrs->is_object()) continue;
    for (int c = 0; c < kMaxTexcoords; ++c)
      if (member(*attrs, ("TEXCOORD_" + std::to_string(c)).c_str())) b.uv_channels = std::max(b.uv_channels, c + 1);
    b.any_color = b.any_color || member(*attrs, "COLOR_0");
    std::uint64_t mode = 4;
    if (member(p, "mode") && as_uint(member(p, "mode"), mode) && mode < 4) continue;  // points / lines: no morphs
    const Json* t = member(p, "targets");
    targets = std::min(targets, t && t->is_array() ? t->size() : std::size_t{0});
  }
  if (targets == std::numeric_limits<std::size_t>::max()) targets = 0;
  if (targets > kMaxMorphTargets) {
    warning("gltf.morph", b.mpath, std::to_string(targets) + " morph targets; more than " +
                                       std::to_string(kMaxMorphTargets) + " are not read");
    targets = 0;
  }
  b.targets = targets;
  b.default_weights.assign(targets, 0.f);
  if (const Json* w = member(gmesh, "weights"); w && targets > 0 && !num_array(w, targets, b.default_weights.data()))
    b.default_weights.assign(targets, 0.f);
}

// A primitive's mode, POSITION (rebind undone) and indices (0..n-1 when it
// has none); false when it is dropped.
bool Importer::read_primitive(const Json& p, const MeshBuild& b, Primitive& out) {
  const std::string& ppath = out.path;
  if (member(p, "mode") && (!as_uint(member(p, "mode"), out.mode) || out.mode > 6)) {
    error("gltf.mode", ppath + "/mode", "not 0..6; primitive dropped");
    return false;
  }
  if (out.mode == 0) {
    warning("gltf.points", ppath, "POINTS primitive dropped (asekit has no point clouds)");
    return false;
  }
  out.attrs = member(p, "attributes");
  if (!out.attrs || !out.attrs->is_object() || !member(*out.attrs, "POSITION")) {
    error("gltf.mesh", ppath + "/attributes", "no POSITION; primitive dropped");
    return false;
  }
  int comps = 0;
  if (!read_accessor(member(*out.attrs, "POSITION"), ppath + "/attributes/POSITION", out.pos, comps, out.n)) return false;
  if (comps != 3) {
    error("gltf.accessor", ppath + "/attributes/POSITION", "not VEC3; primitive dropped");
    return false;
  }
  if (b.rebind != Mat4(1.f))
    for (std::size_t v = 0; v + 2 < out.pos.size(); v += 3) {
      const Vec3 q = transform_point(b.unbind, Vec3(out.pos[v], out.pos[v + 1], out.pos[v + 2]));
      out.pos[v] = q.x, out.pos[v + 1] = q.y, out.pos[v + 2] = q.z;
    }
  if (out.n > std::numeric_limits<std::uint32_t>::max() / 2) return false;
  return read_indices(p, out);
}

bool Importer::read_indices(const Json& p, Primitive& out) {
  const std::string& ppath = out.path;
  const Json* ij = member(p, "indices");
  if (!ij) {
    if (!charge(out.n * 4, ppath)) return false;
    out.idx.resize(out.n);
    for (std::size_t k = 0; k < out.n; ++k) out.idx[k] = static_cast<std::uint32_t>(k);
    return true;
  }
  std::size_t ni = 0;
  int ic = 0;
  if (!read_accessor(ij, ppath + "/indices", out.idx, ic, ni, true)) return false;
  if (ic != 1) {
    error("gltf.accessor", ppath + "/indices", "not SCALAR; primitive dropped");
    return false;
  }
  const auto bad = std::find_if(out.idx.begin(), out.idx.end(), [&](std::uint32_t v) { return v >= out.n; });
  if (bad != out.idx.end()) {
    error("gltf.index-range", ppath + "/indices",
          "index " + std::to_string(*bad) + " at " + std::to_string(bad - out.idx.begin()) + " is past the " +
              std::to_string(out.n) + " vertices; primitive dropped");
    return false;
  }
  return true;
}

// LINES / LINE_LOOP / LINE_STRIP → lines of the node's Shape; LINES segments sharing ends are chained.
void Importer::add_lines(const Json& p, const Primitive& prim, MeshBuild& b) {
  if (!charge(prim.idx.size() * sizeof(Vec3), prim.path)) return;
  std::uint64_t lm = 0;
  if (b.line_material == kNone && as_uint(member(p, "material"), lm) && lm < static_cast<std::uint64_t>(b.material_count))
    b.line_material = static_cast<std::int32_t>(lm);
  const std::vector<std::uint32_t>& idx = prim.idx;
  if (prim.mode == 1) {
    for (std::size_t k = 0; k + 1 < idx.size(); k += 2) {
      if (k == 0 || idx[k] != idx[k - 1]) b.shape.lines.emplace_back().points.push_back(cp(prim.position(idx[k])));
      b.shape.lines.back().points.push_back(cp(prim.position(idx[k + 1])));
    }
  } else if (!idx.empty()) {
    Shape::Line line;
    for (const std::uint32_t v : idx) line.points.push_back(cp(prim.position(v)));
    line.closed = prim.mode == 2;
    b.shape.lines.push_back(std::move(line));
  }
}

// Triangles in accessor vertex indices, counter-clockwise as glTF says
// (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN).
bool Importer::triangle_list(const Primitive& prim, std::vector<std::uint32_t>& tris) {
  const std::vector<std::uint32_t>& idx = prim.idx;
  if (!charge(idx.size() * 3 * 4, prim.path)) return false;
  if (prim.mode == 4) {
    if (idx.size() % 3 != 0)
      warning("gltf.mesh", prim.path + "/indices",
              std::to_string(idx.size()) + " indices is not a multiple of 3; the rest dropped");
    tris.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(idx.size() - idx.size() % 3));
    return true;
  }
  for (std::size_t k = 0; k + 2 < idx.size(); ++k) {
    std::uint32_t a, b, c;
    if (prim.mode == 5) {
      a = idx[k], b = idx[k + 1 + k % 2], c = idx[k + 2 - k % 2];
    } else {
      a = idx[0], b = idx[k + 1], c = idx[k + 2];
    }
    if (a == b || b == c || a == c) continue;  // stitching triangles of strips
    tris.insert(tris.end(), {a, b, c});
  }
  return true;
}

// NORMAL (rebind undone); false when present but unusable (primitive dropped).
bool Importer::read_normals(const Primitive& prim, const MeshBuild& b, std::vector<float>& nor) {
  std::size_t nn = 0;
  int nc = 0;
  if (!read_accessor(member(*prim.attrs, "NORMAL"), prim.path + "/attributes/NORMAL", nor, nc, nn) || nc != 3 ||
      nn != prim.n) {
    error("gltf.accessor", prim.path + "/attributes/NORMAL", "unusable (not VEC3 or count differs); primitive dropped");
    return false;
  }
  if (b.rebind != Mat4(1.f))
    for (std::size_t v = 0; v + 2 < nor.size(); v += 3) {
      const Vec3 q = glm::normalize(b.unbind_n * Vec3(nor[v], nor[v + 1], nor[v + 2]));
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) nor[v] = q.x, nor[v + 1] = q.y, nor[v + 2] = q.z;
    }
  return true;
}

// A triangle primitive: render vertices, then its Submesh. A primitive with
// normals shares its vertex set with earlier primitives that use the same
// attributes (asekit's exports); without normals every corner gets its own
// vertex and the face's normal, as glTF's flat-normal rule requires.
void Importer::add_triangles(const Json& p, const Primitive& prim, MeshBuild& b) {
  std::vector<std::uint32_t> tris;
  if (!triangle_list(prim, tris)) return;
  const bool has_normals = member(*prim.attrs, "NORMAL") != nullptr;
  std::vector<float> nor;
  if (has_normals && !read_normals(prim, b, nor)) return;
  const std::string group =
      prim.attrs->dump(-1, ' ', false, Json::error_handler_t::replace) + "|" +
      (member(p, "targets") ? member(p, "targets")->dump(-1, ' ', false, Json::error_handler_t::replace) : "");
  std::uint32_t base = static_cast<std::uint32_t>(b.mesh.positions.size());
  std::vector<std::uint32_t> src;  // new render vertices: accessor vertex of each
  bool shared = false;
  if (has_normals) {
    if (auto it = b.group_base.find(group); it != b.group_base.end()) {
      base = it->second;
      shared = true;
    } else {
      src.resize(prim.n);
      for (std::size_t k = 0; k < prim.n; ++k) src[k] = static_cast<std::uint32_t>(k);
      b.group_base.emplace(group, base);
    }
  } else {
    src = tris;
  }
  if (!shared) {
    const std::size_t per_vertex = sizeof(Vec3) * 2 + 4 + static_cast<std::size_t>(b.uv_channels) * 8 + 16 +
                                   b.targets * 24 + (b.gskin >= 0 ? 24 : 0);
    if (!charge(src.size() * per_vertex, prim.path)) return;
    add_vertices(prim, src, has_normals ? &nor : nullptr, b);
    add_morph_deltas(p, prim, src, base, b);
    if (b.gskin >= 0) add_influences(prim, src, b);
  }
  add_submesh(p, prim, tris, base, has_normals, b);
}

// An optional attribute of POSITION's count (`want_comps` 0: 3 or 4); a bad
// one is dropped with an error, the primitive kept.
bool Importer::optional_attribute(const Primitive& prim, const char* name, int want_comps, std::vector<float>& out,
                                  int* got) {
  out.clear();
  const Json* a = member(*prim.attrs, name);
  if (!a) return false;
  std::size_t cnt = 0;
  int c = 0;
  const std::string apath = prim.path + "/attributes/" + name;
  if (!read_accessor(a, apath, out, c, cnt)) return false;
  if (cnt != prim.n || (want_comps > 0 && c != want_comps) || (want_comps == 0 && c != 3 && c != 4)) {
    error("gltf.accessor", apath, "count or type does not match POSITION; attribute dropped");
    out.clear();
    return false;
  }
  if (got) *got = c;
  return true;
}

// Render vertices for accessor vertices `src`: position, normal (`nor`, or the
// face's when null), UVs, colour.
void Importer::add_vertices(const Primitive& prim, const std::vector<std::uint32_t>& src, const std::vector<float>* nor,
                            MeshBuild& b) {
  Mesh& mesh = b.mesh;
  std::vector<std::vector<float>> uv(static_cast<std::size_t>(b.uv_channels));
  for (int c = 0; c < b.uv_channels; ++c)
    optional_attribute(prim, ("TEXCOORD_" + std::to_string(c)).c_str(), 2, uv[static_cast<std::size_t>(c)]);
  std::vector<float> col;
  int col_comps = 4;
  optional_attribute(prim, "COLOR_0", 0, col, &col_comps);
  for (std::size_t r = 0; r < src.size(); ++r) {
    const std::uint32_t v = src[r];
    mesh.positions.push_back(cp(prim.position(v)));
    Vec3 normal;
    if (nor) {
      normal = Vec3((*nor)[v * 3], (*nor)[v * 3 + 1], (*nor)[v * 3 + 2]);
    } else {
      const std::size_t t0 = r - r % 3;
      normal = glm::cross(prim.position(src[t0 + 1]) - prim.position(src[t0]),
                          prim.position(src[t0 + 2]) - prim.position(src[t0]));
    }
    mesh.normals.push_back(normalize_or(cp(normal), cp(Vec3(0.f, 1.f, 0.f))));
    mesh.source_vertex.push_back(v);
    for (int c = 0; c < b.uv_channels; ++c) {
      const auto& u = uv[static_cast<std::size_t>(c)];
      mesh.uvs[static_cast<std::size_t>(c)].push_back(u.empty() ? Vec2(0.f) : cuv(Vec2(u[v * 2], u[v * 2 + 1])));
    }
    if (b.any_color) {
      Vec4 cv(1.f);
      if (!col.empty())
        for (int k = 0; k < col_comps; ++k) cv[k] = col[v * static_cast<std::size_t>(col_comps) + static_cast<std::size_t>(k)];
      mesh.colors.push_back(cv);
    }
  }
  mesh.source_vertices += static_cast<std::uint32_t>(nor ? prim.n : src.size());
}

// Morph target deltas of the new render vertices (zero where a target lacks the attribute).
void Importer::add_morph_deltas(const Json& p, const Primitive& prim, const std::vector<std::uint32_t>& src,
                                std::uint32_t base, MeshBuild& b) {
  const Json* tj = member(p, "targets");
  for (std::size_t k = 0; k < b.targets; ++k) {
    const Json& target = (*tj)[k];
    const std::string tpath = prim.path + "/targets/" + std::to_string(k);
    std::vector<float> d;
    for (int which = 0; which < 2; ++which) {
      const char* name = which == 0 ? "POSITION" : "NORMAL";
      auto& dst = which == 0 ? b.morph.dpos[k] : b.morph.dnor[k];
      dst.resize(base, Vec3(0.f));
      std::size_t cnt = 0;
      int c = 0;
      const Json* a = member(target, name);
      const bool ok = a && read_accessor(a, tpath + "/" + name, d, c, cnt) && c == 3 && cnt == prim.n;
      if (a && !ok) error("gltf.accessor", tpath + "/" + name, "unusable morph target attribute; zero used");
      for (const std::uint32_t v : src) dst.push_back(ok ? cp(Vec3(d[v * 3], d[v * 3 + 1], d[v * 3 + 2])) : Vec3(0.f));
    }
  }
}

// Skin influences: every JOINTS_k / WEIGHTS_k set, merged per joint, the 4 largest kept.
void Importer::add_influences(const Primitive& prim, const std::vector<std::uint32_t>& src, MeshBuild& b) {
  std::vector<std::vector<std::uint32_t>> js;
  std::vector<std::vector<float>> ws;
  for (int s = 0; s < 4; ++s) {
    const std::string jn = "JOINTS_" + std::to_string(s), wn = "WEIGHTS_" + std::to_string(s);
    const Json* ja = member(*prim.attrs, jn.c_str());
    const Json* wa = member(*prim.attrs, wn.c_str());
    if (!ja || !wa) break;
    std::vector<std::uint32_t> j;
    std::vector<float> w;
    std::size_t cj = 0, cw = 0;
    int kj = 0, kw = 0;
    if (!read_accessor(ja, prim.path + "/attributes/" + jn, j, kj, cj, true) ||
        !read_accessor(wa, prim.path + "/attributes/" + wn, w, kw, cw) || kj != 4 || kw != 4 || cj != prim.n ||
        cw != prim.n) {
      error("gltf.skin", prim.path + "/attributes/" + jn, "joints / weights unusable; influences dropped");
      break;
    }
    js.push_back(std::move(j));
    ws.push_back(std::move(w));
  }
  bool reported = false;
  std::vector<std::pair<float, std::uint32_t>> cur;
  for (const std::uint32_t v : src) {
    cur.clear();
    for (std::size_t s = 0; s < js.size(); ++s)
      for (std::size_t k = 0; k < 4; ++k) {
        const std::uint32_t j = js[s][v * 4 + k];
        const float w = ws[s][v * 4 + k];
        if (!(w > 0.f) || !std::isfinite(w)) continue;
        if (j >= b.joint_count || j > 65535) {
          if (!reported)
            error("gltf.skin", prim.path + "/attributes/JOINTS_" + std::to_string(s),
                  "joint " + std::to_string(j) + " past the skin's " + std::to_string(b.joint_count) +
                      " joints; such influences dropped");
          reported = true;
          continue;
        }
        auto same = std::find_if(cur.begin(), cur.end(), [&](const auto& e) { return e.second == j; });
        if (same != cur.end()) same->first += w;
        else cur.emplace_back(w, j);
      }
    add_vertex_influences(cur, b);
  }
}

// One vertex's merged influences: the 4 largest, renormalised; none → the rest joint.
void Importer::add_vertex_influences(std::vector<std::pair<float, std::uint32_t>>& cur, MeshBuild& b) {
  b.src_max_inf = std::max(b.src_max_inf, static_cast<std::uint32_t>(cur.size()));
  std::sort(cur.begin(), cur.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  if (cur.size() > 4) cur.resize(4);
  float sum = 0.f;
  for (const auto& e : cur) sum += e.first;
  std::array<std::uint16_t, 4> ji{0, 0, 0, 0};
  Vec4 wi(0.f);
  if (cur.empty() || !(sum > 0.f) || !std::isfinite(sum)) {
    b.need_rest_joint = true;
    ji[0] = 0xFFFF;  // patched to the rest joint in build_skin
    wi[0] = 1.f;
  } else {
    b.max_inf = std::max(b.max_inf, static_cast<std::uint32_t>(cur.size()));
    for (std::size_t k = 0; k < cur.size(); ++k) {
      ji[k] = static_cast<std::uint16_t>(cur[k].second);
      wi[static_cast<int>(k)] = cur[k].first / sum;
    }
  }
  b.joint_idx.push_back(ji);
  b.joint_w.push_back(wi);
}

// The primitive's triangles into render vertices as one Submesh (rewound when flipped).
void Importer::add_submesh(const Json& p, const Primitive& prim, const std::vector<std::uint32_t>& tris,
                           std::uint32_t base, bool has_normals, MeshBuild& b) {
  Mesh& mesh = b.mesh;
  Submesh sm;
  sm.first_index = static_cast<std::uint32_t>(mesh.indices.size());
  std::uint64_t mat = 0;
  if (const Json* mj = member(p, "material")) {
    if (!as_uint(mj, mat) || mat >= static_cast<std::uint64_t>(b.material_count))
      error("gltf.index", prim.path + "/material", "not a material index; no material");
    else if (!wire_material_[mat])  // asekit's stand-in for "no material, drawn in the wire colour" stays none
      sm.material = static_cast<std::int32_t>(mat);
  }
  for (std::size_t k = 0; k + 2 < tris.size(); k += 3) {
    std::uint32_t a, bb, c;
    if (has_normals) a = base + tris[k], bb = base + tris[k + 1], c = base + tris[k + 2];
    else a = base + static_cast<std::uint32_t>(k), bb = a + 1, c = a + 2;
    mesh.indices.push_back(a);
    mesh.indices.push_back(b.flip_all ? c : bb);
    mesh.indices.push_back(b.flip_all ? bb : c);
  }
  sm.index_count = static_cast<std::uint32_t>(mesh.indices.size()) - sm.first_index;
  mesh.source_faces += sm.index_count / 3;
  if (sm.index_count > 0) mesh.submeshes.push_back(sm);
}

// The Skin of Scene mesh `mi`: joints, offsets (inverse bind matrices, rebind
// applied), the rest joint when some vertex has no influence.
void Importer::build_skin(MeshBuild& b, std::int32_t mi) {
  const std::string spath = "/skins/" + std::to_string(b.gskin);
  const Json& gs = array("skins")[static_cast<std::size_t>(b.gskin)];
  Skin skin;
  skin.mesh = mi;
  const Json* joints = member(gs, "joints");
  std::vector<float> ibm;
  int ic = 0;
  std::size_t icount = 0;
  if (const Json* ij = member(gs, "inverseBindMatrices")) {
    if (!read_accessor(ij, spath + "/inverseBindMatrices", ibm, ic, icount) || ic != 16 || icount < b.joint_count) {
      error("gltf.skin", spath + "/inverseBindMatrices", "unusable or fewer than the joints; identity used");
      ibm.clear();
    }
  }
  std::int32_t rest = kNone;
  for (std::size_t k = 0; k < b.joint_count; ++k) {
    std::uint64_t j = 0;
    std::int32_t node = kNone;
    if (!as_uint(&(*joints)[k], j) || j >= gcount_) {
      error("gltf.index", spath + "/joints/" + std::to_string(k), "not a node index; rest joint used");
    } else {
      node = scene_of_[static_cast<std::size_t>(j)];
    }
    Mat4 m(1.f);
    if (node != kNone && !ibm.empty()) {
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = ibm[k * 16 + static_cast<std::size_t>(c * 4 + r)];
      m = m * b.rebind;
      if (!is_finite(m)) m = Mat4(1.f);
    }
    if (node == kNone && rest == kNone) rest = static_cast<std::int32_t>(k);
    skin.joints.push_back(node);
    skin.offsets.push_back(node == kNone ? Mat4(1.f) : cm(m));
  }
  if (b.need_rest_joint && rest == kNone) {
    rest = static_cast<std::int32_t>(skin.joints.size());
    skin.joints.push_back(kNone);
    skin.offsets.push_back(Mat4(1.f));
  }
  for (auto& ji : b.joint_idx)
    if (ji[0] == 0xFFFF) ji[0] = static_cast<std::uint16_t>(rest);
  if (skin.joints.size() <= 65536 && b.joint_idx.size() == b.mesh.positions.size()) {
    skin.joint_indices = std::move(b.joint_idx);
    skin.joint_weights = std::move(b.joint_w);
    skin.max_influences = b.max_inf;
    skin.source_max_influences = b.src_max_inf;
    b.mesh.skin = static_cast<std::int32_t>(scene_.skins.size());
    scene_.skins.push_back(std::move(skin));
  } else {
    error("gltf.skin", spath, "skin not usable with mesh " + std::to_string(b.gm) + "; mesh kept unskinned");
  }
}

// One Scene mesh (and shape, for line primitives) per (glTF mesh, skin, rewound).
std::pair<std::int32_t, std::int32_t> Importer::build_mesh(std::uint64_t gm, std::int64_t gskin, bool flip) {
  const auto key = std::make_tuple(gm, gskin, flip);
  if (auto it = built_.find(key); it != built_.end()) return it->second;
  auto& result = built_[key];
  result = {kNone, kNone};
  const Json& gmesh = array("meshes")[static_cast<std::size_t>(gm)];
  MeshBuild b;
  b.gm = gm;
  b.gskin = gskin;
  b.mpath = "/meshes/" + std::to_string(gm);
  b.rebind = skin_rebind(gskin);
  b.unbind = glm::inverse(b.rebind);
  b.unbind_n = glm::transpose(glm::mat3(b.rebind));
  const Json* prims = member(gmesh, "primitives");
  if (!prims || !prims->is_array()) {
    error("gltf.mesh", b.mpath + "/primitives", "missing or not an array");
    return result;
  }
  if (gskin >= 0) {
    const Json* j = member(array("skins")[static_cast<std::size_t>(gskin)], "joints");
    b.joint_count = j && j->is_array() ? j->size() : 0;
  }
  scan_primitives(gmesh, *prims, b);
  b.mesh.uvs.assign(static_cast<std::size_t>(b.uv_channels), {});
  b.morph.dpos.assign(b.targets, {});
  b.morph.dnor.assign(b.targets, {});
  b.flip_all = flip != (axes_flip_winding(axes_) != axes_flip_winding(Axes::kGL));
  b.material_count = static_cast<std::int32_t>(scene_.materials.size());
  for (std::size_t pi = 0; pi < prims->size(); ++pi) {
    const Json& p = (*prims)[pi];
    Primitive prim;
    prim.path = b.mpath + "/primitives/" + std::to_string(pi);
    if (!read_primitive(p, b, prim)) continue;
    if (prim.mode == 1 || prim.mode == 2 || prim.mode == 3) add_lines(p, prim, b);
    else add_triangles(p, prim, b);
  }
  if (!b.shape.lines.empty()) {
    result.second = static_cast<std::int32_t>(scene_.shapes.size());
    scene_.shapes.push_back(std::move(b.shape));
    shape_material_.push_back(b.line_material);
  }
  if (b.mesh.indices.empty()) return result;
  result.first = finish_mesh(b);
  return result;
}

// Bounds, default morph weights on the rest shape, the skin; the mesh's index.
std::int32_t Importer::finish_mesh(MeshBuild& b) {
  Mesh& mesh = b.mesh;
  for (const Vec3& p : mesh.positions) mesh.bounds.add(p);
  for (std::size_t k = 0; k < b.targets; ++k) {
    if (b.default_weights[k] == 0.f) continue;
    for (std::size_t v = 0; v < mesh.positions.size() && v < b.morph.dpos[k].size(); ++v)
      mesh.positions[v] += b.default_weights[k] * b.morph.dpos[k][v];
  }
  const auto mi = static_cast<std::int32_t>(scene_.meshes.size());
  if (b.gskin >= 0) build_skin(b, mi);
  scene_.meshes.push_back(std::move(mesh));
  morph_.push_back(std::move(b.morph));
  morph_count_.push_back(b.targets);
  return mi;
}

}  // namespace asekit::gltf_import
