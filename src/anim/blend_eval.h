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

// a·ua + b·ub: the weighted blend of two inputs, inline. A component both inputs
// hold bit for bit is kept as it is (the weighted sum would round it): blending
// a pose with itself is exact, and a stretch both clips share stays the one
// ClipSet made once.
inline NodeTransform mix2(const NodeTransform& a, const NodeTransform& b, Mix m) {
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
  return NodeTransform{mix_vec(a.translation, b.translation), mix_quat(a.rotation, b.rotation),
                       mix_vec(a.scale, b.scale), mix_quat(a.scale_axis, b.scale_axis), a.animated || b.animated};
}

// BlendJob's result for two inputs with uniform weights wa, wb (already usable()),
// m = Mix::of(wa, wb).
inline NodeTransform blend2(const NodeTransform& a, const NodeTransform& b, float wa, float wb, Mix m) {
  return wb <= 0.f ? a : wa <= 0.f ? b : mix2(a, b, m);
}

}  // namespace asekit::anim::detail
