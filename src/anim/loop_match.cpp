#include "asekit/anim/loop_match.h"

#include <algorithm>
#include <cmath>

#include "asekit/anim/pose.h"

namespace asekit::anim {

namespace {

bool locals_at(const Scene& scene, const Clip* clip, const PoseBindings& b, double t, std::vector<Mat4>& locals) {
  std::vector<Mat4> worlds(scene.nodes.size());
  std::vector<std::uint32_t> cache(b.cache_size());
  locals.resize(scene.nodes.size());
  PoseJob job{&scene, clip, &b, t, cache, locals, worlds};
  return job.Run();
}

}  // namespace

std::vector<LoopMismatch> loop_mismatch(const Scene& scene, const Clip* clip) {
  std::vector<LoopMismatch> out;
  if (!clip) return out;
  const PoseBindings b = PoseBindings::build(scene, clip);
  std::vector<Mat4> first, last;
  if (!locals_at(scene, clip, b, clip->start_s, first) || !locals_at(scene, clip, b, clip->end_s, last)) return out;
  out.reserve(scene.nodes.size());
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    LoopMismatch m;
    m.node = static_cast<std::int32_t>(i);
    m.position_distance = glm::length(Vec3(last[i][3]) - Vec3(first[i][3]));
    const Quat a = decompose(first[i]).rotation, c = decompose(last[i]).rotation;
    const float dot = std::min(1.f, std::abs(glm::dot(a, c)));
    m.rotation_angle = 2.f * std::acos(dot);
    if (!std::isfinite(m.position_distance)) m.position_distance = 0.f;
    if (!std::isfinite(m.rotation_angle)) m.rotation_angle = 0.f;
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const LoopMismatch& x, const LoopMismatch& y) {
    if (x.rotation_angle != y.rotation_angle) return x.rotation_angle > y.rotation_angle;
    if (x.position_distance != y.position_distance) return x.position_distance > y.position_distance;
    return x.node < y.node;
  });
  return out;
}

}  // namespace asekit::anim
