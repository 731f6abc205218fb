// blend_eval.h (private to asekit_anim) — BlendJob's per-node arithmetic
// (blend.cpp), inline, shared with ClipSet's one-pass crossfade (clip_set.cpp)
// so that both give the same bits.
#pragma once

#include <cmath>

#include "asekit/anim/pose.h"
#include "asekit/core/math.h"
#include "lanes.h"

namespace asekit::anim::detail {

// A weight as blending counts it: negative and non-finite weights are 0.
inline float usable(float w) { return std::isfinite(w) && w > 0.f ? w : 0.f; }

inline Quat aligned(const Quat& q, const Quat& to) { return glm::dot(q, to) < 0.f ? -q : q; }

inline Quat normalized_or(const Quat& q, const Quat& fallback) {
  const float d = glm::dot(q, q);
  return d > 1e-30f ? q * (1.f / std::sqrt(d)) : fallback;
}

// Two weights wa, wb > 0 normalised, as mix2 takes them (made once per pose when
// the weights are uniform).
struct Mix {
  float ua, ub;
  static Mix of(float wa, float wb) {
    const float inv = 1.f / (wa + wb);
    return {wa * inv, wb * inv};
  }
};

// out = a·ua + b·ub: the weighted blend of two inputs, inline. A component both
// inputs hold bit for bit is kept as it is (the weighted sum would round it):
// blending a pose with itself is exact, and a stretch both clips share stays the
// one ClipSet made once. `out` may be `a` or `b`. The fields are stored one by
// one: a NodeTransform assembled on the stack and copied whole is read back
// across its field stores, which the store buffer cannot forward.
[[gnu::always_inline]] inline void mix2(NodeTransform& out, const NodeTransform& a, const NodeTransform& b, Mix m) {
  const auto mix_quat = [&](const Quat& qa, const Quat& qb) {
    if (qa == qb) return qa;
    const F4 q = quat_lanes(qa) * splat(m.ua) + quat_lanes(aligned(qb, qa)) * splat(m.ub);
    const float d = (q[3] * q[3] + q[0] * q[0]) + (q[1] * q[1] + q[2] * q[2]);  // glm::dot's order
    return d > 1e-30f ? lanes_quat(q * splat(1.f / std::sqrt(d))) : qa;       // normalized_or
  };
  // The mix made either way, so the compiler may select rather than branch:
  // whether two positions agree changes from node to node (tracked or not).
  const auto mix_vec = [&](const Vec3& va, const Vec3& vb) {
    const Vec3 mixed = m.ua * va + m.ub * vb;
    return va == vb ? va : mixed;
  };
  const Vec3 translation = mix_vec(a.translation, b.translation), scale = mix_vec(a.scale, b.scale);
  const Quat rotation = mix_quat(a.rotation, b.rotation), scale_axis = mix_quat(a.scale_axis, b.scale_axis);
  const bool animated = a.animated || b.animated;
  out.translation = translation, out.rotation = rotation, out.scale = scale, out.scale_axis = scale_axis;
  out.animated = animated;
}

// out = BlendJob's result for two inputs with uniform weights wa, wb (already
// usable()), m = Mix::of(wa, wb); `out` may be `a` or `b`.
[[gnu::always_inline]] inline void blend2(NodeTransform& out, const NodeTransform& a, const NodeTransform& b, float wa,
                                          float wb, Mix m) {
  if (wb <= 0.f) {
    if (&out != &a) out = a;
  } else if (wa <= 0.f) {
    if (&out != &b) out = b;
  } else {
    mix2(out, a, b, m);
  }
}

}  // namespace asekit::anim::detail
