// Scene meshes and shapes → glTF meshes, morph targets (export_builder.h).
#include "export_builder.h"

namespace asekit::gltf::export_detail {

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

namespace {

// Normals go through the inverse transpose of the baked matrix.
glm::mat3 normal_matrix(const Mat4* bake) {
  return glm::transpose(glm::inverse(bake ? glm::mat3(*bake) : glm::mat3(1.f)));
}

// Unit normal for glTF: a degenerate one gets an arbitrary unit axis.
Vec3 unit_normal(const Vec3& v) {
  const float len = glm::length(v);
  return (len > 1e-20f && std::isfinite(len)) ? v / len : Vec3(0.f, 1.f, 0.f);
}

}  // namespace

// The attributes every primitive of mesh `m` shares: POSITION (baked,
// non-finite ones at the origin; also returned in `pos`), NORMAL, TEXCOORD_n,
// COLOR_0 and, when skinned, JOINTS_0 / WEIGHTS_0.
Json Builder::vertex_attributes(const Mesh& m, bool skinned, const Mat4* bake, std::vector<Vec3>& pos) {
  const std::size_t n = m.positions.size();
  pos = m.positions;
  if (bake)
    for (Vec3& p : pos) p = transform_point(*bake, p);
  bool bad = false;
  for (Vec3& p : pos)
    if (!is_finite(p)) p = Vec3(0.f), bad = true;
  if (bad) warn("gltf.position", "mesh of node with non-finite positions: those vertices written at the origin");
  Json attrs = {{"POSITION", vec3_accessor(pos, kArrayBuffer, true)}};
  if (m.normals.size() == n) {
    const glm::mat3 bake_n = normal_matrix(bake);
    std::vector<Vec3> nor(m.normals);
    for (Vec3& v : nor) v = unit_normal(bake_n * v);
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
  if (skinned && m.skin >= 0 && static_cast<std::size_t>(m.skin) < scene_.skins.size())
    skin_attributes(scene_.skins[static_cast<std::size_t>(m.skin)], n, attrs);
  return attrs;
}

// JOINTS_0 / WEIGHTS_0 of `n` vertices: weights clamped to ≥ 0, those of
// joints out of range dropped, renormalised (a vertex with none bound to
// joint 0), unused slots on joint 0.
void Builder::skin_attributes(const Skin& sk, std::size_t n, Json& attrs) {
  if (sk.joint_indices.size() != n || sk.joint_weights.size() != n) return;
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

// MESH_ANIMATION snapshots as morph targets: target k = snapshot k − rest
// (`pos`, the baked positions), so one-hot weights reproduce a snapshot and
// linear weights asekit's blend; NORMAL deltas when `with_normals`. None when
// a snapshot's vertex count differs; skinned or over-long ones are not
// exported (a warning).
Json Builder::morph_targets(const Mesh& m, bool skinned, const Mat4* bake, const std::vector<Vec3>& pos,
                            bool with_normals) {
  Json targets = Json::array();
  if (m.snapshots.empty()) return targets;
  if (skinned || m.snapshots.size() > 1024) {
    warn("gltf.vertex-animation", "vertex animation of a skinned or very long mesh animation not exported");
    return targets;
  }
  const std::size_t n = m.positions.size();
  for (const Mesh::Snapshot& s : m.snapshots)
    if (s.positions.size() != n) return targets;
  const glm::mat3 bake_n = normal_matrix(bake);
  for (const Mesh::Snapshot& s : m.snapshots) {
    std::vector<Vec3> d(n);
    for (std::size_t v = 0; v < n; ++v) {
      d[v] = (bake ? transform_point(*bake, s.positions[v]) : s.positions[v]) - pos[v];
      if (!is_finite(d[v])) d[v] = Vec3(0.f);
    }
    Json t = {{"POSITION", vec3_accessor(d, kArrayBuffer, true)}};
    if (with_normals && s.normals.size() == n) {
      for (std::size_t v = 0; v < n; ++v) {
        const Vec3 sn = bake_n * s.normals[v], rn = bake_n * m.normals[v];
        const float len = glm::length(sn);
        Vec3 a = len > 1e-20f ? sn / len : Vec3(0.f, 1.f, 0.f);
        const float len0 = glm::length(rn);
        const Vec3 b = len0 > 1e-20f ? rn / len0 : Vec3(0.f, 1.f, 0.f);
        d[v] = is_finite(a - b) ? a - b : Vec3(0.f);
      }
      t["NORMAL"] = vec3_accessor(d, kArrayBuffer, false);
    }
    targets.push_back(std::move(t));
  }
  return targets;
}

namespace {

// Triangle indices as `T`, each triangle's last two swapped when `flip`.
template <typename T>
std::vector<T> narrowed(std::span<const std::uint32_t> src, bool flip) {
  std::vector<T> idx(src.size());
  for (std::size_t i = 0; i < src.size(); i += 3) {
    idx[i] = static_cast<T>(src[i]);
    idx[i + 1] = static_cast<T>(src[flip ? i + 2 : i + 1]);
    idx[i + 2] = static_cast<T>(src[flip ? i + 1 : i + 2]);
  }
  return idx;
}

}  // namespace

// The index accessor of a submesh's triangles (`src`, all below `hi`) in the
// smallest type whose primitive-restart value (all ones) is never used.
int Builder::index_accessor(std::span<const std::uint32_t> src, std::uint32_t hi, bool flip) {
  int view = 0, type = kUInt;
  if (hi < 0xFFu) {
    const std::vector<std::uint8_t> idx = narrowed<std::uint8_t>(src, flip);
    view = add_view(idx.data(), idx.size(), kElementArrayBuffer), type = kUByte;
  } else if (hi < 0xFFFFu) {
    const std::vector<std::uint16_t> idx = narrowed<std::uint16_t>(src, flip);
    view = add_view(idx.data(), idx.size() * 2, kElementArrayBuffer), type = kUShort;
  } else if (flip) {
    const std::vector<std::uint32_t> idx = narrowed<std::uint32_t>(src, flip);
    view = add_view(idx.data(), idx.size() * 4, kElementArrayBuffer);
  } else {
    view = add_view(src.data(), src.size_bytes(), kElementArrayBuffer);
  }
  return add_accessor(view, type, src.size(), "SCALAR");
}

int Builder::mesh(std::int32_t mesh_index, bool flip, bool skinned, const Mat4* bake, int bake_key,
                  std::int32_t wire_node) {
  const Mesh& m = scene_.meshes[static_cast<std::size_t>(mesh_index)];
  const bool needs_wire = std::any_of(m.submeshes.begin(), m.submeshes.end(),
                                      [](const Submesh& sm) { return sm.material == kNone; });
  if (!needs_wire) wire_node = kNone;
  const auto key = std::make_tuple(mesh_index, flip, skinned, bake_key, wire_node);
  if (auto it = mesh_of_.find(key); it != mesh_of_.end()) return it->second;
  int result = -1;
  const std::size_t n = m.positions.size();
  if (n == 0 || m.indices.size() < 3) {
    mesh_of_[key] = result;
    return result;
  }
  std::vector<Vec3> pos;
  const Json attrs = vertex_attributes(m, skinned, bake, pos);
  const Json targets = morph_targets(m, skinned, bake, pos, attrs.contains("NORMAL"));
  Json prims = Json::array();
  for (const Submesh& sm : m.submeshes) {
    if (sm.index_count < 3 || std::size_t(sm.first_index) + sm.index_count > m.indices.size()) continue;
    const std::uint32_t count = sm.index_count - sm.index_count % 3;
    std::span<const std::uint32_t> src(m.indices.data() + sm.first_index, count);
    std::uint32_t hi = 0;
    for (std::uint32_t i : src) hi = std::max(hi, i);
    if (hi >= n) {
      warn("gltf.submesh-index", "submesh with out-of-range indices skipped");
      continue;
    }
    Json p = {{"attributes", attrs}, {"indices", index_accessor(src, hi, flip)}, {"mode", 4}};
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
      if (is_finite(p)) pts.push_back(p);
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

}  // namespace asekit::gltf::export_detail
