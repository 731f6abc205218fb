// lanes.h (private to asekit_anim) — four float lanes for the pose arithmetic,
// as a GCC / Clang vector type: SSE2 on x86-64 (the baseline), NEON on ARM,
// scalar code elsewhere, from one source. Each lane takes the same IEEE
// operations in the same order as the scalar expression it replaces, so the
// results are the same bits (no FMA contraction: the baseline targets have none).
#pragma once

#include <cstdint>
#include <cstring>

#include "asekit/core/math.h"

namespace asekit::anim::detail {

using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

[[gnu::always_inline]] inline F4 splat(float x) { return F4{x, x, x, x}; }

[[gnu::always_inline]] inline F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

[[gnu::always_inline]] inline void store4(float* p, F4 v) { std::memcpy(p, &v, sizeof v); }

// Column j of a 4x4 matrix (glm is column-major, 16 contiguous bytes per column).
[[gnu::always_inline]] inline F4 column(const Mat4& m, int j) { return load4(&m[j][0]); }
[[gnu::always_inline]] inline void set_column(Mat4& m, int j, F4 v) { store4(&m[j][0], v); }

// Lanes 0–2 of v with lane 3 +0 exactly (a product with a negative factor
// would leave −0 there).
[[gnu::always_inline]] inline F4 xyz0(F4 v) {
  return __builtin_bit_cast(F4, __builtin_bit_cast(I4, v) & I4{-1, -1, -1, 0});
}

// glm::qua stores x, y, z, w (lanes 0–3).
[[gnu::always_inline]] inline F4 quat_lanes(const Quat& q) { return F4{q.x, q.y, q.z, q.w}; }
[[gnu::always_inline]] inline Quat lanes_quat(F4 v) { return Quat(v[3], v[0], v[1], v[2]); }

}  // namespace asekit::anim::detail
