// HeadlessRenderer's framing on posed vertices (asekit/render/offline.h):
// contact sheets frame the frames they show, not the clip's box of boxes.
#include <vector>

#include "asekit/anim/skinning.h"
#include "asekit/render/offline.h"

namespace asekit::render {

namespace {

// The world positions of every mesh vertex of `scene` at `worlds` (skinned
// meshes skinned on the CPU as the GPU does, when `skin`), each through `placement`.
// Vertex animation is left out (the rest positions frame it).
void add_posed_vertices(const Scene& scene, std::span<const Mat4> worlds, const Mat4& placement, bool skin,
                        std::vector<Vec3>& out) {
  std::vector<Vec3> positions, normals;
  for (std::size_t i = 0; i < scene.nodes.size() && i < worlds.size(); ++i) {
    const Node& n = scene.nodes[i];
    if (n.mesh == kNone) continue;
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(n.mesh)];
    if (skin && mesh.skin != kNone) {
      positions.resize(mesh.positions.size());
      normals.resize(mesh.positions.size());
      if (anim::skin_mesh(scene, scene.skins[static_cast<std::size_t>(mesh.skin)], worlds, positions, normals)) {
        for (const Vec3& p : positions) out.push_back(transform_point(placement, p));
        continue;
      }
    }
    const Mat4 w = placement * worlds[i];
    for (const Vec3& p : mesh.positions) out.push_back(transform_point(w, p));
  }
}

}  // namespace

void HeadlessRenderer::frame_times(std::span<const double> times) {
  std::vector<Vec3> points;
  std::vector<Mat4> attached;
  for (double t : times) {
    pose_model(t);
    add_posed_vertices(*scene_, worlds_, Mat4(1.f), true, points);
    for (std::size_t i = 0; i < attached_gpu_.size(); ++i) {
      if (!attached_gpu_[i]) continue;
      pose_attached(i, t, attached);
      // Attached models are drawn unskinned (DrawInstance::skinning false in render()).
      add_posed_vertices(attached_gpu_[i]->scene(), attached, options_.attached[i].place(worlds_), false, points);
    }
  }
  if (points.empty()) return;
  orbit_.frame_points(points, static_cast<float>(options_.width) / static_cast<float>(std::max(1, options_.height)));
}

ViewCamera HeadlessRenderer::camera(double time_s) {
  if (camera_node_ == kNone) return orbit_.view_camera(bounds_);
  pose_model(time_s);
  const float aspect = static_cast<float>(options_.width) / static_cast<float>(std::max(1, options_.height));
  return file_camera_view(*scene_, camera_node_, worlds_, camera_fov_x(*scene_, clip_, camera_node_, time_s), aspect,
                          bounds_);
}

}  // namespace asekit::render
