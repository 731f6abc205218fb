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

// A rectangle of an image in pixels: x right, y DOWN from the top-left
// corner (window / ImGui coordinates), x0 < x1, y0 < y1.
struct ScreenRect {
  float x0 = 0.f, y0 = 0.f, x1 = 0.f, y1 = 0.f;
  bool contains(float x, float y, float tolerance = 0.f) const {
    return x >= x0 - tolerance && x <= x1 + tolerance && y >= y0 - tolerance && y <= y1 + tolerance;
  }
};

// Where a world point lands in a width x height image seen by `camera`:
// (x, y) pixels as ScreenRect counts them, z = the eye-space depth (distance
// along the view direction; ≤ 0 behind the eye, where x, y are meaningless).
Vec3 project_to_image(const ViewCamera& camera, float width, float height, const Vec3& world);

// The world-space ray through pixel (x, y) of a width x height image:
// `origin` the eye, `dir` unit length.
struct Ray {
  Vec3 origin{0.f};
  Vec3 dir{0.f, 0.f, -1.f};
};
Ray image_ray(const ViewCamera& camera, float width, float height, float x, float y);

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
  // Frames `box` into `free`, a part of a window_w x window_h image (e.g. the
  // viewport a viewer's panels leave uncovered), keeping yaw / pitch: the
  // smallest distance at which all 8 corners project inside `free` shrunk by
  // `margin` (a fraction of its width / height on each side), centred in it.
  // The target ends up at the box centre's depth, shifted off-centre when
  // `free` is. An empty box or a degenerate rect resets as frame() does.
  void frame_in(const Bounds& box, float window_w, float window_h, const ScreenRect& free, float margin = 0.05f);

  // The view basis view_camera() uses (lookAt's right and up for forward()).
  void basis(Vec3& right, Vec3& up) const;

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
// each node's world; vertex-animated meshes include every snapshot; skinned
// meshes (Scene::skins) their skinned vertices, as the renderer draws them).
Bounds posed_bounds(const Scene& scene, std::span<const Mat4> worlds);
// The union of posed_bounds over `samples` evenly spaced times of `clip`
// (plus its start and end); the rest pose when clip is null. Allocates the
// pose buffers and one skinned copy of a mesh. Bounds are conservative (boxes
// of boxes) between samples only as far as the motion between them is small.
// `samples` ≤ 0: default_bound_samples (what the viewer and the tests use).
Bounds animated_bounds(const Scene& scene, const Clip* clip, int samples = 0);
// One sample per frame of the clip (its frames + 1), at least 32 and at most 256.
int default_bound_samples(const Scene& scene, const Clip* clip);

}  // namespace asekit::render
