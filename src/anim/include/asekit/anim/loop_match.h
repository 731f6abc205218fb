// asekit/anim/loop_match.h — how well a looping clip closes: per node, the
// difference between its local transform at the clip's last and first frame.
//
// Poses are evaluated with PoseJob (asekit/anim/pose.h) at clip->start_s and
// clip->end_s; locals are in Scene::axes. The position difference is the
// distance between the two local translations (scene units); the rotation
// difference is the angle (radians, 0..π) of the relative rotation between the
// rotation parts of the two locals (polar decomposition, so scale does not
// count). A null clip or a pose that cannot be evaluated gives an empty list.
// Allocates the pose buffers. Thread safety: reentrant.
#pragma once

#include <cstdint>
#include <vector>

#include "asekit/scene/scene.h"

namespace asekit::anim {

struct LoopMismatch {
  std::int32_t node = -1;        // Scene::nodes index
  float position_distance = 0.f; // scene units
  float rotation_angle = 0.f;    // radians, 0..π
};

// One entry per node, the worst first: sorted by rotation angle, then by
// position distance (both descending), then by node index.
std::vector<LoopMismatch> loop_mismatch(const Scene& scene, const Clip* clip);

}  // namespace asekit::anim
