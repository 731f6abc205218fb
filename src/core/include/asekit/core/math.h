// asekit/core/math.h — the vector and matrix types used across asekit.
//
// Matrices follow 3ds Max's ROW-VECTOR convention in meaning, stored in glm:
//   for a Mat4 m, m[i] (glm column i) holds Max's TM_ROWi, i.e. m[0..2] are the
//   images of the X, Y, Z axes and m[3] is the translation (w = 1). glm's
//   column-vector product `m * vec4(p, 1)` then equals Max's `p · M`.
//   Composition: Max's  World = Local · ParentWorld  is  world = parent * local
//   in glm. JSON output (docs/cli.md) prints m[0..3] as rows 0..3.
// All angles are radians. Single precision throughout, like the files.
#pragma once

#include <cmath>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace asekit {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat4 = glm::mat4;
using Quat = glm::quat;  // glm: (w, x, y, z) constructor order, Hamilton product

// Axis-aligned bounds; empty when min > max.
struct Bounds {
  Vec3 min{1e30f};
  Vec3 max{-1e30f};
  bool empty() const { return min.x > max.x; }
  void add(const Vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
};

// Squared length below which a vector has no usable direction (normalize_or).
inline constexpr float kMinDirectionLength2 = 1e-30f;

// True when every component is finite (no NaN, no infinity).
inline bool is_finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline bool is_finite(const Mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

// v / |v|, or `fallback` when v is (near) zero — |v|² not above
// kMinDirectionLength2 — or not finite. The one "safe normalize" of asekit.
inline Vec3 normalize_or(const Vec3& v, const Vec3& fallback) {
  const float l2 = glm::dot(v, v);
  if (!(l2 > kMinDirectionLength2) || !std::isfinite(l2)) return fallback;
  return v / std::sqrt(l2);
}

// Row-vector matrix from Max's four TM rows.
inline Mat4 mat_from_rows(const Vec3& r0, const Vec3& r1, const Vec3& r2, const Vec3& r3) {
  return Mat4(Vec4(r0, 0.f), Vec4(r1, 0.f), Vec4(r2, 0.f), Vec4(r3, 1.f));
}

// Transforms a point / direction with a Max-convention matrix (p · M).
inline Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * Vec4(p, 1.f)); }
inline Vec3 transform_dir(const Mat4& m, const Vec3& d) { return Vec3(m * Vec4(d, 0.f)); }

// Determinant of the upper 3x3: negative for mirrored transforms.
inline float det3(const Mat4& m) { return glm::determinant(glm::mat3(m)); }

// Polar decomposition of a 3x3 matrix in glm's column-vector sense:
//   a = rotation · axes · diag(scale) · axesᵀ
// with `rotation` and `axes` proper rotations (det +1) and the symmetric
// stretch axes·diag(scale)·axesᵀ. A mirrored matrix (det < 0) gets all three
// scale factors negated so `rotation` stays proper (as 3ds Max's own
// decomposition does). Exact for every matrix with no zero scale; a zero
// scale keeps a rotation completed to an orthonormal basis. Non-finite input
// gives the identity. The eigenvector frame is not unique (order, sign, and
// any frame within equal scale factors): the result is the one closest to
// `prefer_axes` (identity by default), and `prefer_axes` itself when it
// diagonalises the stretch within rounding, so a stretch-free matrix gets
// identity axes and the same matrix sampled over time gets continuous axes.
// Computed in double precision. Thread-safe (pure).
struct Polar {
  glm::mat3 rotation{1.f};
  glm::mat3 axes{1.f};
  Vec3 scale{1.f};
};
Polar polar_decompose(const glm::mat3& a, const glm::mat3& prefer_axes = glm::mat3(1.f));

}  // namespace asekit
