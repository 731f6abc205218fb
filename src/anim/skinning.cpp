#include "asekit/anim/skinning.h"

#include <cmath>
#include <limits>

namespace asekit::anim {

bool SkinPaletteJob::Validate() const {
  if (!skin || skin->offsets.size() != skin->joints.size() || palette.size() < skin->joints.size()) return false;
  if (!normal_palette.empty() && normal_palette.size() < skin->joints.size()) return false;
  for (const std::int32_t j : skin->joints)
    if (j != kNone && (j < 0 || static_cast<std::size_t>(j) >= worlds.size())) return false;
  return true;
}

bool SkinPaletteJob::Run() const {
  if (!Validate()) return false;
  for (std::size_t j = 0; j < skin->joints.size(); ++j) {
    const std::int32_t node = skin->joints[j];
    palette[j] = node == kNone ? skin->offsets[j] : worlds[node] * skin->offsets[j];
    if (!normal_palette.empty()) {
      const glm::mat3 m(palette[j]);
      const float det = glm::determinant(m);
      normal_palette[j] = std::abs(det) > 1e-20f && std::isfinite(det) ? glm::transpose(glm::inverse(m)) : m;
    }
  }
  return true;
}

bool SkinningJob::Validate() const {
  const std::size_t n = positions.size();
  if (palette.empty() || joint_indices.size() != n || joint_weights.size() != n || out_positions.size() != n)
    return false;
  if (!normal_palette.empty() && normal_palette.size() != palette.size()) return false;
  if (normals.empty() != out_normals.empty()) return false;
  if (!normals.empty() && (normals.size() != n || out_normals.size() != n)) return false;
  return true;
}

bool SkinningJob::Run() const {
  if (!Validate()) return false;
  const std::size_t n = positions.size();
  const auto np = static_cast<std::uint32_t>(palette.size());
  const Mat4* pal = palette.data();
  const bool with_normals = !normals.empty();
  const bool own_normals = !normal_palette.empty();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& ji = joint_indices[i];
    const Vec4 w = joint_weights[i];
    // Blend the affine rows (3 columns × 4 of glm storage = 12 floats).
    const std::uint32_t j0 = ji[0] < np ? ji[0] : 0, j1 = ji[1] < np ? ji[1] : 0, j2 = ji[2] < np ? ji[2] : 0,
                        j3 = ji[3] < np ? ji[3] : 0;
    Vec4 c0 = pal[j0][0] * w.x + pal[j1][0] * w.y + pal[j2][0] * w.z + pal[j3][0] * w.w;
    Vec4 c1 = pal[j0][1] * w.x + pal[j1][1] * w.y + pal[j2][1] * w.z + pal[j3][1] * w.w;
    Vec4 c2 = pal[j0][2] * w.x + pal[j1][2] * w.y + pal[j2][2] * w.z + pal[j3][2] * w.w;
    Vec4 c3 = pal[j0][3] * w.x + pal[j1][3] * w.y + pal[j2][3] * w.z + pal[j3][3] * w.w;
    const Vec3 p = positions[i];
    out_positions[i] = Vec3(c0 * p.x + c1 * p.y + c2 * p.z + c3);
    if (!with_normals) continue;
    const Vec3 nin = normals[i];
    Vec3 nout;
    if (own_normals) {
      const glm::mat3* npal = normal_palette.data();
      const glm::mat3 m = npal[j0] * w.x + npal[j1] * w.y + npal[j2] * w.z + npal[j3] * w.w;
      nout = m * nin;
    } else {
      nout = Vec3(c0) * nin.x + Vec3(c1) * nin.y + Vec3(c2) * nin.z;
    }
    const float l2 = glm::dot(nout, nout);
    out_normals[i] = l2 > 1e-30f ? nout * (1.f / std::sqrt(l2)) : nin;
  }
  return true;
}

bool skin_mesh(const Scene& scene, const Skin& skin, std::span<const Mat4> worlds, std::span<Vec3> out_positions,
               std::span<Vec3> out_normals) {
  if (skin.mesh < 0 || static_cast<std::size_t>(skin.mesh) >= scene.meshes.size()) return false;
  const Mesh& mesh = scene.meshes[skin.mesh];
  std::vector<Mat4> palette(skin.joints.size());
  std::vector<glm::mat3> normal_palette(out_normals.empty() ? 0 : skin.joints.size());
  const SkinPaletteJob pj{&skin, worlds, palette, normal_palette};
  if (!pj.Run()) return false;
  const bool normals = !out_normals.empty() && mesh.normals.size() == mesh.positions.size();
  const SkinningJob sj{palette, normal_palette, skin.joint_indices, skin.joint_weights, mesh.positions,
                       normals ? std::span<const Vec3>(mesh.normals) : std::span<const Vec3>(), out_positions,
                       normals ? out_normals : std::span<Vec3>()};
  return sj.Run();
}

float bind_pose_residual(const Skin& skin, std::span<const Mat4> worlds) {
  float worst = 0.f;
  for (std::size_t j = 0; j < skin.joints.size() && j < skin.offsets.size(); ++j) {
    const std::int32_t node = skin.joints[j];
    if (node == kNone) continue;
    if (node < 0 || static_cast<std::size_t>(node) >= worlds.size()) return std::numeric_limits<float>::infinity();
    const Mat4 m = worlds[node] * skin.offsets[j];
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) {
        const float d = std::abs(m[c][r] - (c == r ? 1.f : 0.f));
        worst = std::isfinite(d) ? std::max(worst, d) : std::numeric_limits<float>::infinity();
      }
  }
  return worst;
}

}  // namespace asekit::anim
