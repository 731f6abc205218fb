#include "asekit/core/axes.h"

namespace asekit {

std::string_view to_string(Axes a) {
  switch (a) {
    case Axes::kMax: return "max";
    case Axes::kD3D: return "d3d";
    case Axes::kGL: return "gl";
  }
  return "max";
}

std::optional<Axes> parse_axes(std::string_view s) {
  if (s == "max") return Axes::kMax;
  if (s == "d3d") return Axes::kD3D;
  if (s == "gl") return Axes::kGL;
  return std::nullopt;
}

Mat4 axes_basis(Axes a) {
  switch (a) {
    case Axes::kMax: return Mat4(1.f);
    case Axes::kD3D:  // (x, y, z) → (x, z, y)
      return mat_from_rows({1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 0});
    case Axes::kGL:  // (x, y, z) → (x, z, −y)
      return mat_from_rows({1, 0, 0}, {0, 0, -1}, {0, 1, 0}, {0, 0, 0});
  }
  return Mat4(1.f);
}

bool axes_flip_winding(Axes a) { return a == Axes::kD3D; }

Vec3 convert_point(Axes a, const Vec3& p) {
  switch (a) {
    case Axes::kMax: return p;
    case Axes::kD3D: return {p.x, p.z, p.y};
    case Axes::kGL: return {p.x, p.z, -p.y};
  }
  return p;
}

Vec2 convert_uv(Axes a, const Vec2& uv) {
  if (a == Axes::kMax) return uv;
  return {uv.x, 1.f - uv.y};
}

Mat4 convert_matrix(Axes a, const Mat4& m) {
  if (a == Axes::kMax) return m;
  // Row-vector M' = C⁻¹ · M · C. In glm's column-vector storage of the same
  // numbers that is  C_glm · M_glm · C_glm⁻¹  (rows ↔ columns swap the order).
  // For D3D, C is its own inverse and this is exactly "swap rows 2 and 3, then
  // columns 2 and 3" of the 4x4.
  // C is a signed permutation, so its inverse is its transpose: no glm::inverse
  // per call (this runs once per animated node per pose).
  static const Mat4 kC[2] = {axes_basis(Axes::kD3D), axes_basis(Axes::kGL)};
  static const Mat4 kCt[2] = {glm::transpose(kC[0]), glm::transpose(kC[1])};
  const int i = a == Axes::kD3D ? 0 : 1;
  return kC[i] * m * kCt[i];
}

Vec3 to_max_point(Axes a, const Vec3& p) {
  switch (a) {
    case Axes::kMax: return p;
    case Axes::kD3D: return {p.x, p.z, p.y};
    case Axes::kGL: return {p.x, -p.z, p.y};  // inverse of (x, y, z) → (x, z, −y)
  }
  return p;
}

Vec2 to_max_uv(Axes a, const Vec2& uv) { return convert_uv(a, uv); }  // (u, 1 − v) is its own inverse

Mat4 to_max_matrix(Axes a, const Mat4& m) {
  if (a == Axes::kMax) return m;
  static const Mat4 kC[2] = {axes_basis(Axes::kD3D), axes_basis(Axes::kGL)};
  static const Mat4 kCt[2] = {glm::transpose(kC[0]), glm::transpose(kC[1])};
  const int i = a == Axes::kD3D ? 0 : 1;
  return kCt[i] * m * kC[i];
}

}  // namespace asekit
