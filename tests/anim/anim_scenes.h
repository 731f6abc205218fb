// Hand-built scenes shared by the blending and animator tests.
#pragma once

#include <memory>

#include "asekit/core/math.h"
#include "asekit/scene/scene.h"

namespace asekit::anim::test_scenes {

// Root → Spine → {Arm → Hand, Mirror → Stretch}, plus a static sheared node under
// Spine. Clip "a" and clip "b" animate Root, Spine, Arm, Mirror (negative scale)
// and Stretch (a scale along a rotated axis) differently; clip b has events.
inline Scene blend_scene() {
  Scene s;
  const auto node = [&](const char* name, std::int32_t parent, const Mat4& local) {
    Node n;
    n.name = name;
    n.parent = parent;
    n.local = local;
    n.world = parent >= 0 ? s.nodes[parent].world * local : local;
    s.order.push_back(static_cast<std::int32_t>(s.nodes.size()));
    if (parent < 0) s.roots.push_back(static_cast<std::int32_t>(s.nodes.size()));
    s.nodes.push_back(n);
  };
  node("Root", -1, mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 10}));
  node("Spine", 0, mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 5}));
  node("Arm", 1, mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {3, 0, 0}));
  node("Hand", 2, mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0}));
  node("Mirror", 1, mat_from_rows({-1, 0, 0}, {0, -1, 0}, {0, 0, -1}, {-3, 0, 0}));
  node("Stretch", 4, mat_from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}));
  node("Shear", 1, mat_from_rows({1, 0.4f, 0}, {0, 1, 0}, {0.2f, 0, 1}, {0, 0, 2}));
  const auto clip = [&](const char* name, float k) {
    Clip c;
    c.name = name;
    c.start_s = 0, c.end_s = 2;
    const auto lin = [](auto& tr, auto v0, auto v1, auto v2) {
      tr.interp = Interp::kLinear;
      tr.times_s = {0, 1, 2};
      tr.values = {v0, v1, v2};
    };
    NodeTracks root;
    root.node = 0;
    lin(root.position, Vec3(0, 0, 10), Vec3(4 * k, 1, 10 + k), Vec3(8 * k, -2, 10));
    lin(root.rotation, Quat(1, 0, 0, 0), quat_from_axis_angle({0, 0, 1}, 0.7f * k), quat_from_axis_angle({0, 0, 1}, 1.4f * k));
    NodeTracks spine;
    spine.node = 1;
    spine.rest_position = {0, 0, 5};
    lin(spine.rotation, quat_from_axis_angle({1, 0, 0}, 0.2f * k), quat_from_axis_angle({0, 1, 0}, -0.9f * k),
        quat_from_axis_angle({1, 1, 0}, 2.5f));
    NodeTracks arm;
    arm.node = 2;
    arm.rest_position = {3, 0, 0};
    lin(arm.rotation, Quat(1, 0, 0, 0), quat_from_axis_angle({0, 0, 1}, 3.0f * k), quat_from_axis_angle({0, 1, 0}, -2.f));
    lin(arm.scale, Vec3(1), Vec3(1 + k, 1, 1), Vec3(0.5f, 2, 1));
    NodeTracks mirror;
    mirror.node = 4;
    mirror.rest_position = {-3, 0, 0};
    lin(mirror.scale, Vec3(-1), Vec3(-1 - k, -1, -2), Vec3(-1, -0.5f * k - 0.1f, -1));
    lin(mirror.rotation, Quat(1, 0, 0, 0), quat_from_axis_angle({0, 0, 1}, k), Quat(1, 0, 0, 0));
    NodeTracks stretch;
    stretch.node = 5;
    stretch.rest_position = {0, 1, 0};
    lin(stretch.scale, Vec3(1, 2, 0.5f), Vec3(2, 1, 1), Vec3(1.5f * k, 0.7f, 3));
    lin(stretch.scale_axis, quat_from_axis_angle({1, 2, 3}, 0.6f), quat_from_axis_angle({0, 1, 0}, 0.8f * k),
        quat_from_axis_angle({3, 1, 0}, -1.1f));
    c.tracks = {root, spine, arm, mirror, stretch};
    return c;
  };
  s.animation.clips = {clip("a", 1.f), clip("b", -0.6f)};
  return s;
}

}  // namespace asekit::anim::test_scenes
