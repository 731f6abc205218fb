#include "asekit/scene/reorient.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <string>

#include "asekit/core/text.h"

namespace asekit {

namespace {

// The Max-convention track keys of a root node get R_max on the parent side:
// local' = R_max · local (glm), i.e. p' = R p and rotation matrices R · r.
void rotate_root_track(NodeTracks& t, const glm::mat3& r) {
  const Quat qr = glm::normalize(glm::quat_cast(r));
  // rotation_matrix(q) = mat_cast(conjugate(q)): conjugate(q') = qr · conjugate(q).
  auto rotate_q = [&qr](const Quat& q) { return glm::normalize(q * glm::conjugate(qr)); };
  for (Vec3& p : t.position.values) p = r * p;
  for (Vec3& p : t.position.in_tangents) p = r * p;
  for (Vec3& p : t.position.out_tangents) p = r * p;
  for (Quat& q : t.rotation.values) q = rotate_q(q);
  t.rest_position = r * t.rest_position;
  t.rest_rotation = rotate_q(t.rest_rotation);
}

void rotate_skinned_mesh(Mesh& m, Skin& skin, const Mat4& rotation) {
  const glm::mat3 r(rotation);
  const Mat4 inverse = glm::transpose(rotation);
  for (Vec3& p : m.positions) p = r * p;
  for (Vec3& n : m.normals) n = r * n;
  for (Mesh::Snapshot& s : m.snapshots) {
    for (Vec3& p : s.positions) p = r * p;
    for (Vec3& n : s.normals) n = r * n;
  }
  Bounds b;
  for (const Vec3& p : m.positions) b.add(p);
  m.bounds = b;
  for (Mat4& o : skin.offsets) o = o * inverse;
}

}  // namespace

std::optional<UpAxis> parse_up_axis(std::string_view s) {
  if (iequals_ascii(s, "y")) return UpAxis::kY;
  if (iequals_ascii(s, "z")) return UpAxis::kZ;
  return std::nullopt;
}

const char* to_string(UpAxis u) { return u == UpAxis::kY ? "y" : "z"; }

Mat4 rotation_between(const Vec3& from, const Vec3& to) {
  const float lf = glm::length(from), lt = glm::length(to);
  if (!(lf > 0.f) || !(lt > 0.f)) return Mat4(1.f);
  const Vec3 a = from / lf, b = to / lt;
  const float c = std::clamp(glm::dot(a, b), -1.f, 1.f);
  Vec3 axis = glm::cross(a, b);
  if (glm::length(axis) < 1e-6f) {
    if (c > 0.f) return Mat4(1.f);
    // Opposite: any axis perpendicular to a.
    axis = glm::cross(a, std::abs(a.x) < 0.9f ? Vec3(1.f, 0.f, 0.f) : Vec3(0.f, 1.f, 0.f));
  }
  return glm::rotate(Mat4(1.f), std::acos(c), glm::normalize(axis));
}

bool rotate_scene(Scene& scene, const Mat4& rotation) {
  const glm::mat3 r(rotation);
  if (std::abs(glm::determinant(r) - 1.f) > 1e-3f) return false;
  Mat4 rot(r);  // no translation
  for (Node& n : scene.nodes) {
    n.world = rot * n.world;
    if (n.parent == kNone) n.local = rot * n.local;
  }
  const glm::mat3 r_max(to_max_matrix(scene.axes, rot));
  for (Clip& clip : scene.animation.clips) {
    for (NodeTracks& t : clip.tracks) {
      if (t.node >= 0 && static_cast<std::size_t>(t.node) < scene.nodes.size() &&
          scene.nodes[static_cast<std::size_t>(t.node)].parent == kNone) {
        rotate_root_track(t, r_max);
      }
    }
  }
  for (Skin& skin : scene.skins) {
    if (skin.mesh >= 0 && static_cast<std::size_t>(skin.mesh) < scene.meshes.size()) {
      rotate_skinned_mesh(scene.meshes[static_cast<std::size_t>(skin.mesh)], skin, rot);
    }
  }
  return true;
}

Mat4 reorient_up(Scene& scene, Axes file_axes, UpAxis up) {
  // Directions through Max, the hub every conversion of axes.h goes through.
  const Vec3 file_up = up == UpAxis::kY ? Vec3(0.f, 1.f, 0.f) : Vec3(0.f, 0.f, 1.f);
  const Vec3 native_up = file_axes == Axes::kMax ? Vec3(0.f, 0.f, 1.f) : Vec3(0.f, 1.f, 0.f);
  const Vec3 from = convert_point(scene.axes, to_max_point(file_axes, file_up));
  const Vec3 to = convert_point(scene.axes, to_max_point(file_axes, native_up));
  const Mat4 r = rotation_between(from, to);
  if (r != Mat4(1.f)) rotate_scene(scene, r);
  return r;
}

}  // namespace asekit
