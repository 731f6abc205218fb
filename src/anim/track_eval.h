// track_eval.h (private to asekit_anim) — the inner loops shared by
// sampling.cpp (per-track API) and pose.cpp (the pose job's fast path), inline
// so the pose job does not pay a call per component.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "asekit/core/math.h"
#include "lanes.h"

namespace asekit::anim::detail {

// Index i of the segment [times[i], times[i+1]) that contains t, for a track
// with n >= 2 keys and times[0] < t < times[n−1]. `hint` (optional) is the
// cursor of the previous call.
inline std::uint32_t find_segment(const float* times, std::uint32_t n, float t, std::uint32_t* hint) {
  if (hint) {
    const std::uint32_t i = std::min(*hint, n - 2);
    // Playback moves by less than a key most of the time: try the cached
    // segment and its neighbours before searching.
    if (times[i] <= t) {
      if (t < times[i + 1]) return i;
      if (i + 2 < n && t < times[i + 2]) return *hint = i + 1;
    } else if (i > 0 && times[i - 1] <= t) {
      return *hint = i - 1;
    }
  }
  const float* it = std::upper_bound(times, times + n, t);
  auto i = static_cast<std::uint32_t>(std::max<std::ptrdiff_t>(0, (it - times) - 1));
  i = std::min(i, n - 2);
  if (hint) *hint = i;
  return i;
}

// The segment parameter for sampled tracks: hold across gaps wider than a step.
inline float sampled_u(float t0, float t1, float step, float t) {
  if (step > 0.f && t1 - t0 > 1.5f * step) {
    const float start = t1 - step;
    if (t <= start) return 0.f;
    return (t - start) / step;
  }
  return (t - t0) / (t1 - t0);
}

// w(u) = sin(u·θ) / sin(θ) for x = cos θ ≥ kSlerpSeriesMinCos, without trig: the
// series in (x − 1) of D. Eberly, "A Fast and Accurate Algorithm for Computing
// SLERP" (2011), truncated after 5 terms. Measured against double precision
// over u ∈ [0, 1] and θ ≤ 0.5 rad (a 57° rotation) its error is float rounding
// (1.1e−7); it grows beyond that, so wider arcs (rare between sampled keys)
// use the trig form.
inline constexpr float kSlerpSeriesMinCos = 0.88f;  // θ ≤ 0.495 rad

// The weights of the two keys, sin((1 − u)·θ) / sin θ and sin(u·θ) / sin θ, in
// lanes 0 and 1.
inline F4 slerp_weights(float u, float x) {
  constexpr int kTerms = 5;
  constexpr F4 kA[kTerms] = {F4{} + 1.f / 3, F4{} + 1.f / 10, F4{} + 1.f / 21, F4{} + 1.f / 36, F4{} + 1.f / 55};
  constexpr F4 kB[kTerms] = {F4{} + 1.f / 3, F4{} + 2.f / 5, F4{} + 3.f / 7, F4{} + 4.f / 9, F4{} + 5.f / 11};
  constexpr F4 kOne = F4{} + 1.f;
  const F4 uu{1.f - u, u, 0.f, 0.f};
  const F4 xm1 = splat(x - 1.f), u2 = uu * uu;
  F4 r = kOne;
  for (int i = kTerms - 1; i >= 0; --i) r = kOne + (kA[i] * u2 - kB[i]) * xm1 * r;
  return uu * r;
}

// Spherical interpolation along the shorter arc (asekit/anim/sampling.h's
// slerp_shortest), u in [0, 1].
inline Quat slerp_shortest(const Quat& a, const Quat& b_in, float u) {
  // Held samples (u = 0) are the common case in sampled tracks.
  if (u <= 0.f) return a;
  float d = glm::dot(a, b_in);
  const Quat b = d < 0.f ? -b_in : b_in;
  d = std::abs(d);
  if (d >= kSlerpSeriesMinCos) {
    const F4 w = slerp_weights(u, std::min(d, 1.f));
    return lanes_quat(quat_lanes(a) * splat(w[0]) + quat_lanes(b) * splat(w[1]));
  }
  const float theta = std::acos(d);
  const float s = std::sin(theta);
  return a * (std::sin((1.f - u) * theta) / s) + b * (std::sin(u * theta) / s);
}

// The upper 3x3 of Max's local S·R·T for a scale without scale axis
// (asekit::compose_local with an identity scale_axis), written out: Max row i
// (m[i]) is s_i times row i of rotation_matrix(r) (glm's mat3_cast of the
// conjugate).
struct SrRows {
  float m[3][3];
};

inline SrRows sr_rows(const Quat& r, const Vec3& s) {
  const float xx = r.x * r.x, yy = r.y * r.y, zz = r.z * r.z;
  const float xy = r.x * r.y, xz = r.x * r.z, yz = r.y * r.z;
  const float wx = r.w * r.x, wy = r.w * r.y, wz = r.w * r.z;
  return {{{s.x * (1.f - 2.f * (yy + zz)), s.x * 2.f * (xy - wz), s.x * 2.f * (xz + wy)},
           {s.y * 2.f * (xy + wz), s.y * (1.f - 2.f * (xx + zz)), s.y * 2.f * (yz - wx)},
           {s.z * 2.f * (xz - wy), s.z * 2.f * (yz + wx), s.z * (1.f - 2.f * (xx + yy))}}};
}

inline Mat4 compose_srt(const Vec3& p, const Quat& r, const Vec3& s) {
  const SrRows a = sr_rows(r, s);
  return Mat4(Vec4(a.m[0][0], a.m[0][1], a.m[0][2], 0.f), Vec4(a.m[1][0], a.m[1][1], a.m[1][2], 0.f),
              Vec4(a.m[2][0], a.m[2][1], a.m[2][2], 0.f), Vec4(p, 1.f));
}

// compose_local's test for a scale axis that is not the identity.
inline bool has_scale_axis(const Quat& scale_axis) { return std::abs(scale_axis.w) < 1.f - 1e-7f; }

}  // namespace asekit::anim::detail
