#include "asekit/render/camera.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"

namespace asekit::render {

namespace {
constexpr float kMaxPitch = 1.553f;  // 89°

Vec3 box_center(const Bounds& b) { return b.empty() ? Vec3(0.f) : (b.min + b.max) * 0.5f; }
float box_radius(const Bounds& b) { return b.empty() ? 1.f : std::max(1e-4f, glm::length(b.max - b.min) * 0.5f); }

void clip_planes(ViewCamera& vc, const Bounds& box) {
  const float r = box_radius(box);
  const float d = glm::length(box_center(box) - vc.eye);
  // The grid reaches about 3 radii out; keep it and the model in range while
  // keeping the depth ratio small enough for 24-bit depth.
  vc.far_clip = d + r * 6.f;
  vc.near_clip = std::max(vc.far_clip * 1e-4f, d - r * 2.f);
}
}  // namespace

Mat4 ViewCamera::projection(float aspect) const {
  return glm::perspective(fov_y, std::max(aspect, 1e-4f), near_clip, far_clip);
}

void OrbitCamera::orbit(float dyaw, float dpitch) {
  yaw += dyaw;
  pitch = std::clamp(pitch + dpitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::basis(Vec3& right, Vec3& up) const {
  const Vec3 f = forward();
  // As view_camera(): near the poles lookAt's world-up is replaced by the yaw direction.
  const Vec3 world_up = std::abs(pitch) > 1.55f ? Vec3(-std::sin(yaw), 0.f, -std::cos(yaw)) : Vec3(0.f, 1.f, 0.f);
  right = glm::normalize(glm::cross(f, world_up));
  up = glm::cross(right, f);
}

Vec3 OrbitCamera::forward() const {
  // yaw 0, pitch 0: looking along −Z; positive pitch looks down.
  return glm::normalize(Vec3(-std::sin(yaw) * std::cos(pitch), -std::sin(pitch), -std::cos(yaw) * std::cos(pitch)));
}

void OrbitCamera::pan(float dx, float dy) {
  const Vec3 f = forward();
  const Vec3 right = glm::normalize(glm::cross(f, Vec3(0.f, 1.f, 0.f)));
  const Vec3 up = glm::cross(right, f);
  const float h = 2.f * distance * std::tan(fov_y * 0.5f);
  target += (right * dx + up * dy) * h;
}

void OrbitCamera::dolly(float factor) {
  if (factor > 0.f && std::isfinite(factor)) distance = std::max(1e-4f, distance * factor);
}

void OrbitCamera::frame(const Bounds& box, float aspect, float margin) {
  if (box.empty()) {
    target = Vec3(0.f);
    distance = 5.f;
    return;
  }
  target = box_center(box);
  const Vec3 f = forward();
  const Vec3 right = glm::normalize(glm::cross(f, Vec3(0.f, 1.f, 0.f)));
  const Vec3 up = glm::cross(right, f);
  const float ty = std::tan(fov_y * 0.5f) * (1.f - margin);
  const float tx = std::tan(fov_y * 0.5f) * std::max(aspect, 1e-4f) * (1.f - margin);
  // A corner c (camera coordinates x, y and depth z toward the viewer) stays
  // inside when |x| ≤ tx · (d − z): d ≥ z + |x| / tx, likewise for y.
  float d = 1e-4f;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c((i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y,
                 (i & 4) ? box.max.z : box.min.z);
    const Vec3 rel = c - target;
    const float x = glm::dot(rel, right), y = glm::dot(rel, up), z = -glm::dot(rel, f);
    d = std::max({d, z + std::abs(x) / tx, z + std::abs(y) / ty});
  }
  // Keep the eye clear of the box so the near plane does not cut the model.
  distance = std::max(d, box_radius(box) * 0.2f);
}

void OrbitCamera::frame_points(std::span<const Vec3> points, float aspect, float margin) {
  const Vec3 f = forward();
  const Vec3 right = glm::normalize(glm::cross(f, Vec3(0.f, 1.f, 0.f)));
  const Vec3 up = glm::cross(right, f);
  Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  Bounds box;
  for (const Vec3& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Vec3 c(glm::dot(p, right), glm::dot(p, up), glm::dot(p, f));
    lo = glm::min(lo, c), hi = glm::max(hi, c);
    box.add(p);
  }
  if (box.empty()) {
    frame(box, aspect, margin);
    return;
  }
  const Vec3 mid = (lo + hi) * 0.5f;
  target = right * mid.x + up * mid.y + f * mid.z;
  const float ty = std::tan(fov_y * 0.5f) * (1.f - margin);
  const float tx = std::tan(fov_y * 0.5f) * std::max(aspect, 1e-4f) * (1.f - margin);
  // The smallest distance keeping every point inside, then the target moved by
  // the projected extents' off-centre (perspective shifts near points more); a
  // few rounds converge for any set that fits in front of the camera.
  constexpr int kRounds = 6;
  for (int round = 0; round <= kRounds; ++round) {
    float d = 1e-4f;
    for (const Vec3& p : points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Vec3 rel = p - target;
      const float x = glm::dot(rel, right), y = glm::dot(rel, up), z = -glm::dot(rel, f);
      d = std::max({d, z + std::abs(x) / tx, z + std::abs(y) / ty});
    }
    distance = std::max(d, box_radius(box) * 0.2f);
    if (round == kRounds) break;
    float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
    for (const Vec3& p : points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Vec3 rel = p - target;
      const float depth = std::max(distance + glm::dot(rel, f), 1e-6f);
      const float u = glm::dot(rel, right) / depth, v = glm::dot(rel, up) / depth;
      x0 = std::min(x0, u), x1 = std::max(x1, u), y0 = std::min(y0, v), y1 = std::max(y1, v);
    }
    target += right * ((x0 + x1) * 0.5f * distance) + up * ((y0 + y1) * 0.5f * distance);
  }
}

namespace {

// One image axis of frame_in(): corners at lateral offsets `lat` and depths
// `depth` (along the view, relative to the box centre) must land in NDC
// [lo, hi] with `t` = tan of the half field of view along that axis. Returns
// the least eye distance for which some lateral eye offset fits them all.
float least_distance(const float* lat, const float* depth, int n, float lo, float hi, float t) {
  // Corner i fits when lo·t·(z_i + d) ≤ x_i − e ≤ hi·t·(z_i + d); an offset e
  // exists for all corners when every pair (i, j) agrees, linear in d.
  float d = -1e30f;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      d = std::max(d, (lat[j] - lat[i] - hi * t * depth[j] + lo * t * depth[i]) / ((hi - lo) * t));
    }
  }
  return d;
}

// The lateral offset, among those that fit every corner at distance d, that
// leaves equal room on both sides of the projected extent. The projections
// fall as the offset grows, so the balance is found by bisection.
float centred_offset(const float* lat, const float* depth, int n, float lo, float hi, float t, float d) {
  float emin = -1e30f, emax = 1e30f;
  for (int i = 0; i < n; ++i) {
    emin = std::max(emin, lat[i] - hi * t * (depth[i] + d));
    emax = std::min(emax, lat[i] - lo * t * (depth[i] + d));
  }
  if (!(emax > emin)) return 0.5f * (emin + emax);
  auto imbalance = [&](float e) {
    float pmin = 1e30f, pmax = -1e30f;
    for (int i = 0; i < n; ++i) {
      const float p = (lat[i] - e) / (t * (depth[i] + d));
      pmin = std::min(pmin, p), pmax = std::max(pmax, p);
    }
    return (pmin - lo) - (hi - pmax);  // room below minus room above
  };
  float a = emin, b = emax;
  for (int k = 0; k < 60; ++k) {
    const float m = 0.5f * (a + b);
    if (imbalance(m) > 0.f) a = m; else b = m;
  }
  return 0.5f * (a + b);
}

}  // namespace

void OrbitCamera::frame_in(const Bounds& box, float window_w, float window_h, const ScreenRect& free, float margin) {
  const float mx = (free.x1 - free.x0) * margin, my = (free.y1 - free.y0) * margin;
  const ScreenRect r{free.x0 + mx, free.y0 + my, free.x1 - mx, free.y1 - my};
  if (box.empty() || !(window_w > 0.f) || !(window_h > 0.f) || !(r.x1 > r.x0) || !(r.y1 > r.y0)) {
    frame(box, window_h > 0.f ? window_w / window_h : 1.f);
    return;
  }
  const Vec3 centre = box_center(box);
  const Vec3 f = forward();
  Vec3 right, up;
  basis(right, up);
  float xs[8], ys[8], zs[8];
  float nearest = 1e30f;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c((i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y, (i & 4) ? box.max.z : box.min.z);
    const Vec3 rel = c - centre;
    xs[i] = glm::dot(rel, right);
    ys[i] = glm::dot(rel, up);
    zs[i] = glm::dot(rel, f);
    nearest = std::min(nearest, zs[i]);
  }
  // The rect in normalised device coordinates (y up).
  const float ax0 = 2.f * r.x0 / window_w - 1.f, ax1 = 2.f * r.x1 / window_w - 1.f;
  const float ay0 = 1.f - 2.f * r.y1 / window_h, ay1 = 1.f - 2.f * r.y0 / window_h;
  const float ty = std::tan(fov_y * 0.5f), tx = ty * window_w / window_h;
  float d = std::max(least_distance(xs, zs, 8, ax0, ax1, tx), least_distance(ys, zs, 8, ay0, ay1, ty));
  // Every corner in front of the eye, with room for the near plane.
  d = std::max({d, -nearest + box_radius(box) * 0.2f, 1e-4f});
  const float ex = centred_offset(xs, zs, 8, ax0, ax1, tx, d);
  const float ey = centred_offset(ys, zs, 8, ay0, ay1, ty, d);
  target = centre + right * ex + up * ey;
  distance = d;
}

Vec3 project_to_image(const ViewCamera& camera, float width, float height, const Vec3& world) {
  const Vec4 eye = camera.view * Vec4(world, 1.f);
  const Vec4 clip = camera.projection(width / std::max(height, 1e-4f)) * eye;
  const float w = std::abs(clip.w) > 1e-20f ? clip.w : 1e-20f;
  return Vec3((clip.x / w * 0.5f + 0.5f) * width, (0.5f - clip.y / w * 0.5f) * height, -eye.z);
}

Ray image_ray(const ViewCamera& camera, float width, float height, float x, float y) {
  const float t = std::tan(camera.fov_y * 0.5f);
  const float nx = (2.f * x / std::max(width, 1e-4f) - 1.f) * t * width / std::max(height, 1e-4f);
  const float ny = (1.f - 2.f * y / std::max(height, 1e-4f)) * t;
  const Mat4 inv = glm::inverse(camera.view);
  Ray r;
  r.origin = Vec3(inv[3]);
  r.dir = glm::normalize(Vec3(inv * Vec4(nx, ny, -1.f, 0.f)));
  return r;
}

ViewCamera OrbitCamera::view_camera(const Bounds& scene_box) const {
  ViewCamera vc;
  vc.fov_y = fov_y;
  vc.eye = target - forward() * distance;
  const float pitch_abs = std::abs(pitch);
  const Vec3 up = pitch_abs > 1.55f ? Vec3(-std::sin(yaw), 0.f, -std::cos(yaw)) : Vec3(0.f, 1.f, 0.f);
  vc.view = glm::lookAt(vc.eye, target, up);
  Bounds b = scene_box;
  if (b.empty()) b.add(target);
  b.add(target);
  clip_planes(vc, b);
  // The eye may be far from the box centre (dolly out): keep the target in range.
  vc.far_clip = std::max(vc.far_clip, distance + box_radius(b) * 6.f);
  vc.near_clip = std::max(vc.far_clip * 1e-4f, std::min(vc.near_clip, distance * 0.5f));
  return vc;
}

ViewCamera file_camera_view(const Scene& scene, std::int32_t node, std::span<const Mat4> worlds, float fov_x,
                            float aspect, const Bounds& scene_box) {
  ViewCamera vc;
  if (node < 0 || static_cast<std::size_t>(node) >= scene.nodes.size() || worlds.size() < scene.nodes.size()) {
    return vc;
  }
  const Node& n = scene.nodes[static_cast<std::size_t>(node)];
  Mat4 w = worlds[static_cast<std::size_t>(node)];
  if (n.camera != kNone) {
    const Camera& cam = scene.cameras[static_cast<std::size_t>(n.camera)];
    if (cam.has_target && cam.target_node != kNone && static_cast<std::size_t>(cam.target_node) < worlds.size()) {
      w = anim::look_at_target(w, worlds[static_cast<std::size_t>(cam.target_node)], scene.axes);
    }
  }
  vc.eye = Vec3(w[3]);
  const Vec3 dir = anim::view_direction(w, scene.axes);
  Vec3 up = transform_dir(w, convert_point(scene.axes, Vec3(0.f, 1.f, 0.f)));
  if (!(glm::length(up) > 1e-8f)) up = Vec3(0.f, 1.f, 0.f);
  vc.view = glm::lookAt(vc.eye, vc.eye + dir, glm::normalize(up));
  const float fx = std::clamp(fov_x, 0.01f, 3.1f);
  vc.fov_y = 2.f * std::atan(std::tan(fx * 0.5f) / std::max(aspect, 1e-4f));
  Bounds b = scene_box;
  b.add(vc.eye);
  clip_planes(vc, b);
  vc.near_clip = std::max(vc.far_clip * 1e-4f, 1e-3f * box_radius(b));
  return vc;
}

float camera_fov_x(const Scene& scene, const Clip* clip, std::int32_t node, double time_s) {
  if (node < 0 || static_cast<std::size_t>(node) >= scene.nodes.size()) return 0.7854f;
  const Node& n = scene.nodes[static_cast<std::size_t>(node)];
  float fov = n.camera != kNone ? scene.cameras[static_cast<std::size_t>(n.camera)].fov_x : 0.7854f;
  if (!clip) return fov;
  for (const SettingsTrack& t : clip->settings) {
    if (t.node != node || t.keys.empty()) continue;
    const auto& k = t.keys;
    const auto ts = static_cast<float>(time_s);
    if (ts <= k.front().time_s) return k.front().fov > 0.f ? k.front().fov : fov;
    if (ts >= k.back().time_s) return k.back().fov > 0.f ? k.back().fov : fov;
    for (std::size_t i = 1; i < k.size(); ++i) {
      if (ts <= k[i].time_s) {
        const float span = k[i].time_s - k[i - 1].time_s;
        const float u = span > 0.f ? (ts - k[i - 1].time_s) / span : 1.f;
        const float v = k[i - 1].fov + (k[i].fov - k[i - 1].fov) * u;
        return v > 0.f ? v : fov;
      }
    }
  }
  return fov;
}

Bounds posed_bounds(const Scene& scene, std::span<const Mat4> worlds) {
  Bounds out;
  if (worlds.size() < scene.nodes.size()) return out;
  std::vector<Vec3> skinned;
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    const Node& n = scene.nodes[i];
    if (n.mesh == kNone) continue;
    const Mesh& m = scene.meshes[static_cast<std::size_t>(n.mesh)];
    if (m.skin != kNone && static_cast<std::size_t>(m.skin) < scene.skins.size()) {
      // Drawn skinned (the node's own matrix is not applied): bound the skinned vertices.
      skinned.resize(m.positions.size());
      if (anim::skin_mesh(scene, scene.skins[static_cast<std::size_t>(m.skin)], worlds, skinned)) {
        for (const Vec3& p : skinned) {
          if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) out.add(p);
        }
        continue;
      }
    }
    Bounds local = m.bounds;
    for (const Mesh::Snapshot& s : m.snapshots) {
      for (const Vec3& p : s.positions) local.add(p);
    }
    if (local.empty()) continue;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p((c & 1) ? local.max.x : local.min.x, (c & 2) ? local.max.y : local.min.y,
                   (c & 4) ? local.max.z : local.min.z);
      const Vec3 w = transform_point(worlds[i], p);
      if (std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z)) out.add(w);
    }
  }
  return out;
}

int default_bound_samples(const Scene& scene, const Clip* clip) {
  if (!clip) return 1;
  const double frames = (clip->end_s - clip->start_s) * scene.time.frames_per_second;
  if (!std::isfinite(frames)) return 32;
  return static_cast<int>(std::clamp(std::ceil(frames) + 1.0, 32.0, 256.0));
}

Bounds animated_bounds(const Scene& scene, const Clip* clip, int samples) {
  const std::size_t n = scene.nodes.size();
  std::vector<Mat4> locals(n), worlds(n);
  const anim::PoseBindings b = anim::PoseBindings::build(scene, clip);
  std::vector<std::uint32_t> cache(b.cache_size());
  Bounds out;
  if (samples <= 0) samples = default_bound_samples(scene, clip);
  const int count = clip ? std::max(2, samples) : 1;
  for (int i = 0; i < count; ++i) {
    const double t = clip ? clip->start_s + (clip->end_s - clip->start_s) * i / (count - 1) : 0.0;
    anim::PoseJob job{&scene, clip, &b, t, cache, locals, worlds};
    if (!job.Run()) {
      for (std::size_t k = 0; k < n; ++k) worlds[k] = scene.nodes[k].world;
    }
    const Bounds pb = posed_bounds(scene, worlds);
    if (!pb.empty()) {
      out.add(pb.min);
      out.add(pb.max);
    }
  }
  return out;
}

}  // namespace asekit::render
