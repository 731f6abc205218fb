// asekit/render/camera.h — view cameras: orbit / pan / dolly, framing, the
// file's own cameras, and the animated bounds the auto camera frames.
//
// Axis convention: the scene's (import with Axes::kGL for rendering:
// right-handed, Y up, front view looking along −Z). Matrices are glm
// column-vector matrices (clip = projection · view · world · p), which is the
// same storage asekit/core/math.h uses. Angles are radians; distances are in
// scene units. Thread safety: value types and pure functions.
#pragma once

#include <cstdint>
#include <span>

#include "asekit/core/math.h"
#include "asekit/scene/scene.h"

namespace asekit::render {

// What the renderer needs from a camera for one frame.
struct ViewCamera {
  Mat4 view{1.f};          // world → eye (eye looks along −Z, Y up)
  Vec3 eye{0.f, 0.f, 5.f};
  float fov_y = 0.7854f;   // vertical field of view
  float near_clip = 0.1f, far_clip = 1000.f;
  Mat4 projection(float aspect) const;  // aspect = width / height
};

// An orbit camera around `target`: yaw about +Y (0 = looking along −Z from +Z),
// pitch up/down (positive = looking down on the target), `distance` from it.
class OrbitCamera {
 public:
  Vec3 target{0.f};
  float distance = 5.f;
  float yaw = 0.6f;
  float pitch = 0.35f;
  float fov_y = 0.7854f;

  void orbit(float dyaw, float dpitch);  // pitch clamped to ±89°
  // Moves target in the view plane by (dx, dy) fractions of the view height.
  void pan(float dx, float dy);
  // Multiplies the distance by `factor` (> 0), i.e. < 1 moves closer.
  void dolly(float factor);
  // Places the target at the box centre and picks the smallest distance at
  // which all 8 corners lie inside the image (keeping `margin`, a fraction of
  // the half-extent, free on each side) for the current yaw / pitch.
  void frame(const Bounds& box, float aspect, float margin = 0.08f);
  // The same for a point set (e.g. posed vertices), tighter than its box: the
  // distance is the smallest that keeps every point inside (with `margin`), and
  // the target is moved in the view plane until the points' projected extents are
  // centred (a few fixed rounds). Non-finite points are ignored; no points: as
  // frame() of an empty box.
  void frame_points(std::span<const Vec3> points, float aspect, float margin = 0.08f);

  Vec3 forward() const;  // unit view direction
  ViewCamera view_camera(const Bounds& scene_box) const;  // near / far fitted to the box
};

// The view of a file camera node at its current world matrix (from a pose),
// with `fov_x` the file's horizontal field of view: fov_y is derived for the
// image's aspect. Target cameras look at their target node's world position.
ViewCamera file_camera_view(const Scene& scene, std::int32_t node, std::span<const Mat4> worlds,
                            float fov_x, float aspect, const Bounds& scene_box);

// The horizontal FOV of a camera node at `time_s` (CAMERA_ANIMATION keys,
// linearly interpolated; the static Camera::fov_x without keys).
float camera_fov_x(const Scene& scene, const Clip* clip, std::int32_t node, double time_s);

// The world bounds of all meshes at one pose (mesh bounds' corners through
// each node's world; vertex-animated meshes include every snapshot).
Bounds posed_bounds(const Scene& scene, std::span<const Mat4> worlds);
// The union of posed_bounds over `samples` evenly spaced times of `clip`
// (plus its start and end); the rest pose when clip is null. Never allocates
// more than the pose buffers. Bounds are conservative (boxes of boxes).
Bounds animated_bounds(const Scene& scene, const Clip* clip, int samples = 32);

}  // namespace asekit::render
