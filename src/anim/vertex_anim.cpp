#include "asekit/anim/vertex_anim.h"

#include <algorithm>

namespace asekit::anim {

bool blend_snapshots(const Mesh& mesh, double time_s, std::span<Vec3> positions, std::span<Vec3> normals) {
  const std::size_t n = mesh.positions.size();
  if (positions.size() < n || (!normals.empty() && normals.size() < n)) return false;
  const bool want_normals = !normals.empty();
  const auto& snaps = mesh.snapshots;
  if (snaps.empty()) {
    std::copy(mesh.positions.begin(), mesh.positions.end(), positions.begin());
    if (want_normals) {
      if (mesh.normals.size() < n) return false;
      std::copy_n(mesh.normals.begin(), n, normals.begin());
    }
    return true;
  }
  auto it = std::upper_bound(snaps.begin(), snaps.end(), time_s,
                             [](double t, const Mesh::Snapshot& s) { return t < s.time_s; });
  const Mesh::Snapshot& a = it == snaps.begin() ? snaps.front() : *(it - 1);
  const Mesh::Snapshot& b = it == snaps.end() ? snaps.back() : *it;
  if (a.positions.size() != n || b.positions.size() != n) return false;
  if (want_normals && (a.normals.size() != n || b.normals.size() != n)) return false;
  const double span_s = b.time_s - a.time_s;
  const float u = span_s > 0.0 ? static_cast<float>(std::clamp((time_s - a.time_s) / span_s, 0.0, 1.0)) : 0.f;
  for (std::size_t i = 0; i < n; ++i) positions[i] = glm::mix(a.positions[i], b.positions[i], u);
  if (want_normals) {
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 v = glm::mix(a.normals[i], b.normals[i], u);
      const float len = glm::length(v);
      normals[i] = len > 0.f ? v / len : a.normals[i];
    }
  }
  return true;
}

}  // namespace asekit::anim
