#include "asekit/anim/pose.h"

#include <cmath>

#include "asekit/anim/sampling.h"
#include "asekit/core/axes.h"

namespace asekit::anim {

PoseBindings PoseBindings::build(const Scene& scene, const Clip* clip) {
  PoseBindings b;
  const std::size_t n = scene.nodes.size();
  b.track_of_node_.assign(n, -1);
  if (clip) {
    for (std::size_t i = 0; i < clip->tracks.size(); ++i) {
      const std::int32_t node = clip->tracks[i].node;
      if (node >= 0 && static_cast<std::size_t>(node) < n) b.track_of_node_[node] = static_cast<std::int32_t>(i);
    }
    b.cache_size_ = 4 * clip->tracks.size();
  }
  // Scene::order must list every node once with parents first; fall back to
  // file order (which ASE guarantees parents-first) if it does not.
  bool usable = scene.order.size() == n;
  std::vector<char> seen(n, 0);
  for (std::size_t k = 0; usable && k < n; ++k) {
    const std::int32_t i = scene.order[k];
    if (i < 0 || static_cast<std::size_t>(i) >= n || seen[i]) {
      usable = false;
      break;
    }
    const std::int32_t p = scene.nodes[i].parent;
    if (p >= 0 && (static_cast<std::size_t>(p) >= n || !seen[p])) usable = false;
    seen[i] = 1;
  }
  if (usable) {
    b.order_ = scene.order;
  } else {
    b.order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) b.order_[i] = static_cast<std::int32_t>(i);
  }
  return b;
}

bool PoseJob::Validate() const {
  if (!scene || !bindings) return false;
  const std::size_t n = scene->nodes.size();
  if (bindings->node_count() != n || locals.size() < n || worlds.size() < n) return false;
  if (!cache.empty() && cache.size() < bindings->cache_size()) return false;
  if (bindings->cache_size() > 0 && (!clip || clip->tracks.size() * 4 != bindings->cache_size())) return false;
  return std::isfinite(time_s);
}

bool PoseJob::Run() const {
  if (!Validate()) return false;
  const auto& nodes = scene->nodes;
  const bool convert = scene->axes != Axes::kMax;
  const auto t = static_cast<float>(time_s);
  std::uint32_t* hints = cache.empty() ? nullptr : cache.data();
  const std::size_t n = nodes.size();
  for (const std::int32_t i : bindings->order()) {
    const Node& node = nodes[i];
    const std::int32_t track = bindings->track_of_node(static_cast<std::size_t>(i));
    Mat4 local;
    if (track >= 0) {
      local = sample_local(clip->tracks[track], t, hints ? hints + 4 * static_cast<std::size_t>(track) : nullptr);
      if (convert) local = convert_matrix(scene->axes, local);
    } else {
      local = node.local;
    }
    locals[i] = local;
    // A parent outside the node list is treated as none (Validate-level input
    // checks would cost a pass; the importer never writes one).
    const std::int32_t p = node.parent;
    worlds[i] = (p >= 0 && static_cast<std::size_t>(p) < n) ? worlds[p] * local : local;
  }
  return true;
}

namespace {
// The shortest rotation taking unit vector a to unit vector b (column-vector sense).
Quat rotation_between(const Vec3& a, const Vec3& b) {
  const float d = glm::dot(a, b);
  if (d < -1.f + 1e-6f) {
    Vec3 axis = glm::cross(Vec3(1.f, 0.f, 0.f), a);
    if (glm::length(axis) < 1e-3f) axis = glm::cross(Vec3(0.f, 1.f, 0.f), a);
    axis = glm::normalize(axis);
    return Quat(0.f, axis.x, axis.y, axis.z);
  }
  const Vec3 c = glm::cross(a, b);
  return glm::normalize(Quat(1.f + d, c.x, c.y, c.z));
}
}  // namespace

Vec3 view_direction(const Mat4& node_world, Axes axes) {
  const Vec3 local_view = convert_point(axes, Vec3(0.f, 0.f, -1.f));
  const Vec3 d = transform_dir(node_world, local_view);
  const float len = glm::length(d);
  return len > 0.f ? d / len : d;
}

Mat4 look_at_target(const Mat4& node_world, const Mat4& target_world, Axes axes) {
  const Vec3 from = view_direction(node_world, axes);
  Vec3 to = Vec3(target_world[3]) - Vec3(node_world[3]);
  const float len = glm::length(to);
  if (!(len > 1e-12f) || !(glm::length(from) > 0.5f)) return node_world;
  to /= len;
  // Rotating the axis images (glm columns 0..2) turns the node without moving it.
  const glm::mat3 r = glm::mat3_cast(rotation_between(from, to));
  Mat4 out = node_world;
  for (int i = 0; i < 3; ++i) out[i] = Vec4(r * Vec3(node_world[i]), 0.f);
  return out;
}

}  // namespace asekit::anim
