// blend_eval.h (private to asekit_anim) — BlendJob's per-node arithmetic
// (blend.cpp), inline, shared with ClipSet's one-pass crossfade (clip_set.cpp)
// so that both give the same bits.
#pragma once

#include <cmath>

#include "asekit/anim/pose.h"
#include "asekit/core/math.h"

namespace asekit::anim::detail {

// A weight as blending counts it: negative and non-finite weights are 0.
inline float usable(float w) { return std::isfinite(w) && w > 0.f ? w : 0.f; }

inline Quat aligned(const Quat& q, const Quat& to) { return glm::dot(q, to) < 0.f ? -q : q; }

inline Quat normalized_or(const Quat& q, const Quat& fallback) {
  const float d = glm::dot(q, q);
  return d > 1e-30f ? q * (1.f / std::sqrt(d)) : fallback;
}

// a·(1 − w) + b·w for 0 < w < 1: the weighted blend of two inputs, inline. A
// component both inputs hold bit for bit is kept as it is (the weighted sum
// would round it): blending a pose with itself is exact, and a stretch both
// clips share stays the one ClipSet made once.
inline NodeTransform mix2(const NodeTransform& a, const NodeTransform& b, float wa, float wb) {
  const float inv = 1.f / (wa + wb);
  const float ua = wa * inv, ub = wb * inv;
  const auto mix_quat = [&](const Quat& qa, const Quat& qb) {
    return qa == qb ? qa : normalized_or(ua * qa + ub * aligned(qb, qa), qa);
  };
  const auto mix_vec = [&](const Vec3& va, const Vec3& vb) { return va == vb ? va : ua * va + ub * vb; };
  return NodeTransform{mix_vec(a.translation, b.translation), mix_quat(a.rotation, b.rotation),
                       mix_vec(a.scale, b.scale), mix_quat(a.scale_axis, b.scale_axis), a.animated || b.animated};
}

// BlendJob's result for two inputs with uniform weights wa, wb (already usable()).
inline NodeTransform blend2(const NodeTransform& a, const NodeTransform& b, float wa, float wb) {
  return wb <= 0.f ? a : wa <= 0.f ? b : mix2(a, b, wa, wb);
}

}  // namespace asekit::anim::detail
