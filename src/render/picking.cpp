#include "asekit/render/picking.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "asekit/anim/skinning.h"

namespace asekit::render {

namespace {

bool finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// The mesh of `node` as drawn at this pose; false when it has none.
bool posed_mesh(const Scene& scene, std::span<const Mat4> worlds, std::size_t node, std::vector<Vec3>& out) {
  const Node& n = scene.nodes[node];
  if (n.mesh == kNone || static_cast<std::size_t>(n.mesh) >= scene.meshes.size()) return false;
  const Mesh& m = scene.meshes[static_cast<std::size_t>(n.mesh)];
  out.resize(m.positions.size());
  if (m.skin != kNone && static_cast<std::size_t>(m.skin) < scene.skins.size()) {
    return anim::skin_mesh(scene, scene.skins[static_cast<std::size_t>(m.skin)], worlds, out);
  }
  for (std::size_t v = 0; v < m.positions.size(); ++v) out[v] = transform_point(worlds[node], m.positions[v]);
  return true;
}

// The skin joint (as a node) with the largest weight over the hit triangle.
std::int32_t heaviest_joint(const Skin& skin, const std::uint32_t* corners, const float* bary) {
  std::int32_t best = kNone;
  float best_w = -1.f;
  // At most 12 candidates: every influence of the three corners.
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 4; ++k) {
      const std::uint16_t j = skin.joint_indices[corners[c]][k];
      if (skin.joint_weights[corners[c]][k] <= 0.f || j >= skin.joints.size() || skin.joints[j] == kNone) continue;
      float sum = 0.f;
      for (int c2 = 0; c2 < 3; ++c2) {
        for (int k2 = 0; k2 < 4; ++k2) {
          if (skin.joint_indices[corners[c2]][k2] == j) sum += bary[c2] * skin.joint_weights[corners[c2]][k2];
        }
      }
      if (sum > best_w) {
        best_w = sum;
        best = skin.joints[j];
      }
    }
  }
  return best;
}

Pick pick_mesh(const Scene& scene, std::span<const Mat4> worlds, const Ray& ray) {
  Pick best;
  std::vector<Vec3> posed;
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    if (!posed_mesh(scene, worlds, i, posed)) continue;
    const Mesh& m = scene.meshes[static_cast<std::size_t>(scene.nodes[i].mesh)];
    const Skin* skin = m.skin != kNone && static_cast<std::size_t>(m.skin) < scene.skins.size()
                           ? &scene.skins[static_cast<std::size_t>(m.skin)]
                           : nullptr;
    if (skin && (skin->joint_indices.size() < posed.size() || skin->joint_weights.size() < posed.size())) skin = nullptr;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const std::uint32_t* tri = &m.indices[t];
      if (tri[0] >= posed.size() || tri[1] >= posed.size() || tri[2] >= posed.size()) continue;
      float d = 0.f, u = 0.f, v = 0.f;
      if (!ray_triangle(ray, posed[tri[0]], posed[tri[1]], posed[tri[2]], d, u, v)) continue;
      if (best.source != PickSource::kNone && d >= best.distance) continue;
      const float bary[3] = {1.f - u - v, u, v};
      const std::int32_t joint = skin ? heaviest_joint(*skin, tri, bary) : kNone;
      best = {joint != kNone ? joint : static_cast<std::int32_t>(i), PickSource::kMesh, d};
    }
  }
  return best;
}

Pick pick_skeleton(const Scene& scene, std::span<const Mat4> worlds, const ViewCamera& camera, float width,
                   float height, Vec2 at, float tolerance_px) {
  std::vector<Vec3> screen(scene.nodes.size());
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    screen[i] = project_to_image(camera, width, height, Vec3(worlds[i][3]));
  }
  auto visible = [&](std::size_t i) { return screen[i].z > camera.near_clip && finite(screen[i]); };
  Pick joint, bone;
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    const Node& n = scene.nodes[i];
    if (n.kind == NodeKind::kTarget || !visible(i)) continue;
    const float dj = glm::length(Vec2(screen[i]) - at);
    if (dj <= tolerance_px && (joint.source == PickSource::kNone || dj < joint.distance)) {
      joint = {static_cast<std::int32_t>(i), PickSource::kJoint, dj};
    }
    if (n.parent == kNone || static_cast<std::size_t>(n.parent) >= scene.nodes.size()) continue;
    const auto p = static_cast<std::size_t>(n.parent);
    if (!visible(p)) continue;
    const float db = point_segment_distance(at, Vec2(screen[p]), Vec2(screen[i]));
    if (db <= tolerance_px && (bone.source == PickSource::kNone || db < bone.distance)) {
      bone = {n.parent, PickSource::kBone, db};
    }
  }
  return joint.source != PickSource::kNone ? joint : bone;
}

}  // namespace

float point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.f ? std::clamp(glm::dot(p - a, ab) / len2, 0.f, 1.f) : 0.f;
  return glm::length(p - (a + ab * t));
}

bool ray_triangle(const Ray& ray, const Vec3& a, const Vec3& b, const Vec3& c, float& t, float& u, float& v) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 p = glm::cross(ray.dir, e2);
  const float det = glm::dot(e1, p);
  if (!(std::abs(det) > 1e-12f)) return false;
  const float inv = 1.f / det;
  const Vec3 s = ray.origin - a;
  u = glm::dot(s, p) * inv;
  if (u < 0.f || u > 1.f) return false;
  const Vec3 q = glm::cross(s, e1);
  v = glm::dot(ray.dir, q) * inv;
  if (v < 0.f || u + v > 1.f) return false;
  t = glm::dot(e2, q) * inv;
  return t > 0.f && std::isfinite(t);
}

Pick pick_node(const Scene& scene, std::span<const Mat4> worlds, const ViewCamera& camera, float width,
               float height, float x, float y, bool skeleton, float tolerance_px) {
  if (worlds.size() < scene.nodes.size() || !(width > 0.f) || !(height > 0.f)) return {};
  if (skeleton) {
    const Pick p = pick_skeleton(scene, worlds, camera, width, height, Vec2(x, y), tolerance_px);
    if (p.source != PickSource::kNone) return p;
  }
  return pick_mesh(scene, worlds, image_ray(camera, width, height, x, y));
}

Bounds node_bounds(const Scene& scene, std::span<const Mat4> worlds, std::int32_t node) {
  Bounds out;
  if (node < 0 || static_cast<std::size_t>(node) >= scene.nodes.size() || worlds.size() < scene.nodes.size()) {
    return out;
  }
  const auto n = static_cast<std::size_t>(node);
  out.add(Vec3(worlds[n][3]));
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    if (scene.nodes[i].parent == node) out.add(Vec3(worlds[i][3]));
  }
  std::vector<Vec3> posed;
  if (posed_mesh(scene, worlds, n, posed)) {
    for (const Vec3& p : posed) {
      if (finite(p)) out.add(p);
    }
  }
  for (const Skin& skin : scene.skins) {
    const auto j = std::find(skin.joints.begin(), skin.joints.end(), node);
    if (j == skin.joints.end() || skin.mesh == kNone) continue;
    const auto ji = static_cast<std::uint16_t>(j - skin.joints.begin());
    std::int32_t mesh_node = kNone;
    for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
      if (scene.nodes[i].mesh == skin.mesh) mesh_node = static_cast<std::int32_t>(i);
    }
    if (mesh_node == kNone || !posed_mesh(scene, worlds, static_cast<std::size_t>(mesh_node), posed)) continue;
    for (std::size_t v = 0; v < posed.size() && v < skin.joint_indices.size() && v < skin.joint_weights.size(); ++v) {
      for (int k = 0; k < 4; ++k) {
        if (skin.joint_indices[v][k] == ji && skin.joint_weights[v][k] >= 0.25f && finite(posed[v])) out.add(posed[v]);
      }
    }
  }
  return out;
}

}  // namespace asekit::render
