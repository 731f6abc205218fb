// asekit/scene/animation.h — the animation a Scene carries, as data.
//
// Tracks describe each node's LOCAL (parent-relative) transform over time, in
// the Max convention for every source format (the exception to scene.h's
// "everything in Scene::axes" rule, stated there): right-handed, Z up, row
// vectors; rotations as ordinary Hamilton quaternions whose column-vector
// matrix, read as a row-vector matrix, is Max's rotation rows
// (docs/ase-format.md). ASE keys are Max already; the X importer converts its
// keys from Direct3D and the glTF importer from GL (asekit/core/axes.h
// to_max_*). The evaluator (asekit/anim/pose.h) converts each evaluated local
// matrix to Scene::axes.
//
// Times are seconds from the start of the scene timeline (tick / ticks per
// second). Rotation keys are ABSOLUTE: relative ASE rotation samples are
// accumulated by the importer (q_k = q_{k-1} * d_k, glm's quaternion product).
// A node without some track keeps that component of its static local
// transform: NodeTracks::rest_*, the decomposition of `Scene::nodes[i].local`
// converted back to Max.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "asekit/core/math.h"

namespace asekit {

// How keys of a track are interpolated.
enum class Interp : std::uint8_t {
  kSampled,  // exporter samples: linear / slerp, with hold across gaps wider than step
  kLinear,   // linear / slerp between keys
  kTcb,      // Kochanek–Bartels (tension, continuity, bias, ease in / out)
  kBezier,   // cubic with in / out tangents
  kStep,     // hold each key until the next
};

struct TcbParams {
  float tension = 0.f, continuity = 0.f, bias = 0.f, ease_in = 0.f, ease_out = 0.f;
};

// A vector track (position or scale factors).
struct Vec3Track {
  Interp interp = Interp::kSampled;
  std::vector<float> times_s;
  std::vector<Vec3> values;
  std::vector<TcbParams> tcb;      // kTcb: one per key
  std::vector<Vec3> in_tangents;   // kBezier: one per key
  std::vector<Vec3> out_tangents;  // kBezier: one per key
  float step_s = 0.f;              // kSampled: the sampling step (inferred), 0 = unknown
  bool empty() const { return times_s.empty(); }
};

// A rotation track (absolute quaternions).
struct QuatTrack {
  Interp interp = Interp::kSampled;
  std::vector<float> times_s;
  std::vector<Quat> values;
  std::vector<TcbParams> tcb;      // kTcb: one per key
  float step_s = 0.f;
  bool empty() const { return times_s.empty(); }
};

// The animated transform of one node: local = S · R · T (row-vector), where
// S = Rs⁻¹ · diag(scale) · Rs with Rs the scale-axis rotation.
struct NodeTracks {
  std::int32_t node = -1;          // Scene::nodes index
  Vec3Track position;
  QuatTrack rotation;
  Vec3Track scale;
  QuatTrack scale_axis;            // rotation of the scale axes (keys parallel to `scale`)
  // The static decomposition of the node's local matrix in the Max
  // convention, used for components without a track.
  Vec3 rest_position{0.f};
  Quat rest_rotation{1.f, 0.f, 0.f, 0.f};
  Vec3 rest_scale{1.f};
  Quat rest_scale_axis{1.f, 0.f, 0.f, 0.f};
};

// Settings of a camera or light over time (ASE CAMERA_ANIMATION / LIGHT_ANIMATION).
struct SettingsKey {
  float time_s = 0.f;
  float fov = 0.f, near_clip = 0.f, far_clip = 0.f;  // cameras
  Vec3 color{1.f};                                   // lights
  float intensity = 1.f, hotspot = 0.f, falloff = 0.f;
};

struct SettingsTrack {
  std::int32_t node = -1;
  std::vector<SettingsKey> keys;
};

// A named time range with the tracks that play in it.
// An event a clip carries (glTF import of a character export: the animation's
// extras.events, docs/gltf.md "Characters").
struct ClipEvent {
  double time_s = 0.0;    // seconds from the clip's start (clip time)
  std::string name;
  std::string bone;       // empty: none
  std::string data_json;  // compact JSON text of the event's data; empty: none
};

struct Clip {
  std::string name;
  double start_s = 0.0;
  double end_s = 0.0;
  std::vector<NodeTracks> tracks;      // only animated nodes
  std::vector<SettingsTrack> settings;
  // How a game plays the clip: looping and playback rate (glTF import: the
  // animation's extras.loop / extras.speed; other formats: loop, speed 1).
  bool loop = true;
  double speed = 1.0;
  std::vector<ClipEvent> events;       // sorted by time_s
  // glTF import: the animation's `extras` other than asekit's own "asekit" key,
  // as compact JSON object text (a character export's loop, speed and events,
  // docs/gltf.md "Characters"); empty when there are none or for other formats.
  // The glTF exporter writes it back.
  std::string extras_json;
};

struct Animation {
  std::vector<Clip> clips;             // ASE: one clip spanning the scene's frames
  bool empty() const { return clips.empty(); }
};


// ---- The rotation convention, executable (used by the importer and asekit/anim) ----

// Max axis-angle (as written in ASE: axis, then angle in radians) → quaternion
// (axis·sin(θ/2), cos(θ/2)); identity when the axis is (near) zero or the angle
// is not finite.
inline Quat quat_from_axis_angle(const Vec3& axis, float angle_rad) {
  const float len = glm::length(axis);
  if (!(len > 1e-12f) || !std::isfinite(angle_rad)) return Quat(1.f, 0.f, 0.f, 0.f);
  const Vec3 v = axis * (std::sin(angle_rad * 0.5f) / len);
  return Quat(std::cos(angle_rad * 0.5f), v.x, v.y, v.z);
}

// Max's rotation rows of q in asekit storage (m[i] = row i): the column-vector
// matrix of q read as a row-vector matrix, i.e. glm's mat4_cast(conjugate(q)).
inline Mat4 rotation_matrix(const Quat& q) { return glm::mat4_cast(glm::conjugate(q)); }

// Inverse of rotation_matrix for a matrix whose upper 3x3 is a proper rotation.
inline Quat rotation_from_matrix(const Mat4& m) {
  return glm::normalize(glm::quat_cast(glm::transpose(glm::mat3(m))));
}

// Max local = S·R·T with S = Rs⁻¹·diag(scale)·Rs (Rs = rotation_matrix(scale_axis)).
inline Mat4 compose_local(const Vec3& position, const Quat& rotation, const Vec3& scale,
                          const Quat& scale_axis) {
  const glm::mat3 r = glm::mat3_cast(glm::conjugate(rotation));
  glm::mat3 s(scale.x, 0.f, 0.f, 0.f, scale.y, 0.f, 0.f, 0.f, scale.z);
  if (std::abs(scale_axis.w) < 1.f - 1e-7f) {
    const glm::mat3 rs = glm::mat3_cast(glm::conjugate(scale_axis));
    s = rs * s * glm::transpose(rs);
  }
  Mat4 out(r * s);
  out[3] = Vec4(position, 1.f);
  return out;
}

// Decomposition of a Max-convention affine matrix into compose_local's parts
// by a polar decomposition (M = Stretch · Q, docs/ase-format.md): the
// symmetric stretch becomes scale along scale_axis, so every nonsingular
// matrix, sheared ones included, is reproduced exactly. A mirrored matrix
// (negative determinant) gets all three scale factors negated so the rotation
// stays proper (as 3ds Max's own decomposition does). The scale axis is the
// identity whenever the stretch is along the principal directions, otherwise
// the frame closest to `prefer_axis` (pass the previous key's axis for a
// continuous track). `residual` is the largest absolute difference between the
// input's upper 3x3 and the recomposed one (rounding only, or a zero scale).
// Degenerate axes (core/math.h polar_decompose): a scale factor at or below
// 1e-12 of the largest counts as zero, and the rotation's columns along such
// axes are completed to a proper orthonormal basis from the kept ones — one
// kept column a: b = normalize(a × h), h = X unless |a.x| ≥ 0.9 (then Y), and
// a × b; two kept: the later one made orthogonal to the earlier (Gram–Schmidt),
// the third their cross product; none: identity. Non-finite input gives the
// identity parts. The importers (rest values, X matrix keys, glTF matrix
// nodes) and the pose job all decompose with this function.
struct TransformParts {
  Vec3 position{0.f};
  Quat rotation{1.f, 0.f, 0.f, 0.f};
  Vec3 scale{1.f};
  Quat scale_axis{1.f, 0.f, 0.f, 0.f};
  float residual = 0.f;
};

inline TransformParts decompose(const Mat4& m, const Quat& prefer_axis = Quat(1.f, 0.f, 0.f, 0.f)) {
  TransformParts parts;
  parts.position = Vec3(m[3]);
  // In glm's terms the upper 3x3 is Qᵀ · Uᵀ·S·U: rotation = Qᵀ, axes = Uᵀ,
  // and compose_local builds Qᵀ from conjugate(rotation), Uᵀ from conjugate(scale_axis).
  const Polar p = polar_decompose(glm::mat3(m), glm::mat3_cast(glm::conjugate(prefer_axis)));
  parts.rotation = glm::normalize(glm::conjugate(glm::quat_cast(p.rotation)));
  parts.scale = p.scale;
  if (p.axes != glm::mat3(1.f)) {
    parts.scale_axis = glm::normalize(glm::conjugate(glm::quat_cast(p.axes)));
    if (glm::dot(parts.scale_axis, prefer_axis) < 0.f) parts.scale_axis = -parts.scale_axis;
  }
  const Mat4 back = compose_local(parts.position, parts.rotation, parts.scale, parts.scale_axis);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) parts.residual = std::max(parts.residual, std::abs(back[c][r] - m[c][r]));
  return parts;
}

}  // namespace asekit
