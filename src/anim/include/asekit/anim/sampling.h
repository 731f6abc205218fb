// asekit/anim/sampling.h — evaluating one animation track, and S·R·T.
//
// Conventions (asekit/scene/animation.h, asekit/core/math.h):
//   - Everything here is in the SOURCE convention of the tracks (ASE: Max,
//     right-handed, Z up, row vectors). No axis conversion happens here; the
//     pose job (asekit/anim/pose.h) converts results once.
//   - A rotation is a Hamilton quaternion q whose ordinary column-vector matrix,
//     read as a row-vector matrix, is Max's rotation rows. rotation_matrix(q)
//     returns that matrix in asekit's storage (m[i] = Max row i), which in glm's
//     own terms is mat4_cast(conjugate(q)). Max's R_k = R_{k-1}·D_k is then the
//     plain glm product q_k = q_{k-1} * d_k.
//   - Times are seconds (float, like the tracks).
//
// Sampling rules per Interp (times outside the keys clamp to the first / last):
//   kSampled: between written samples a and b: if b − a exceeds the track's step
//             (by more than half a step) the value HOLDS a until b − step, then
//             interpolates over the last step (ASE omits unchanged samples);
//             otherwise linear / shortest-arc slerp over [a, b].
//   kLinear:  linear / shortest-arc slerp.
//   kStep:    the previous key's value.
//   kTcb:     Kochanek–Bartels: Hermite segments whose tangents come from
//             tension / continuity / bias of each key, scaled for uneven key
//             spacing (2·Δ_i / (Δ_{i−1} + Δ_i)); ease: key i's ease_out and key
//             i+1's ease_in remap the segment parameter (ease values in [0, 1]).
//             End keys use the single neighbouring chord (times (1 − tension)).
//             Quaternions: the same tangents in log space, squad between keys.
//   kBezier:  cubic Bezier per segment with control points
//             v_i + out_i·Δt/3 and v_{i+1} + in_{i+1}·Δt/3 (tangents are
//             derivatives in value units per SECOND; the in tangent points
//             backwards in time, as 3ds Max's in handle). Quaternion tracks have
//             no tangents and fall back to kLinear.
//
// `hint` (optional) is a per-track cursor: the key index found last time. With a
// hint, forward or backward playback finds its key in O(1); without, a binary
// search. Sampling never allocates. Thread safety: pure functions; a hint must not
// be shared between threads.
#pragma once

#include <cstdint>

#include "asekit/core/math.h"
#include "asekit/scene/animation.h"

namespace asekit::anim {

// The convention helpers live with the data they define (asekit/scene/animation.h).
using asekit::compose_local;
using asekit::decompose;
using asekit::quat_from_axis_angle;
using asekit::rotation_from_matrix;
using asekit::rotation_matrix;
using asekit::TransformParts;

// Spherical interpolation along the shorter arc; u in [0, 1]. Arcs up to
// ≈ 57° (consecutive samples) use a trig-free series, wider ones sin / acos;
// both agree with double-precision slerp to float rounding (≈ 1e−7 per
// component for unit inputs). u ≤ 0 returns `a` exactly.
Quat slerp_shortest(const Quat& a, const Quat& b, float u);

// Kochanek–Bartels ease (from key i's ease_out `a`, key i+1's ease_in `b`).
float tcb_ease(float u, float a, float b);

// The value of a track at time t_s. Precondition: !track.empty() and the key
// arrays sized as animation.h says (the importer guarantees it).
Vec3 sample(const Vec3Track& track, float t_s, std::uint32_t* hint = nullptr);
Quat sample(const QuatTrack& track, float t_s, std::uint32_t* hint = nullptr);

// A node's Max-convention local matrix at t_s: each component from its track,
// or the rest value when the track is empty. `hints` may be null or point to 4
// cursors (position, rotation, scale, scale axis).
Mat4 sample_local(const NodeTracks& tracks, float t_s, std::uint32_t* hints = nullptr);

// Camera / light settings at t_s, linearly interpolated; clamps outside the keys.
// Precondition: !track.keys.empty().
SettingsKey sample(const SettingsTrack& track, float t_s);

}  // namespace asekit::anim
