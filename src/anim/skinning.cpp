#include "asekit/anim/skinning.h"

#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace asekit::anim {

bool SkinPaletteJob::Validate() const {
  if (!skin || skin->offsets.size() != skin->joints.size() || palette.size() < skin->joints.size()) return false;
  if (!normal_palette.empty() && normal_palette.size() < skin->joints.size()) return false;
  for (const std::int32_t j : skin->joints)
    if (j != kNone && (j < 0 || static_cast<std::size_t>(j) >= worlds.size())) return false;
  return true;
}

bool SkinPaletteJob::Run() const {
  if (!Validate()) return false;
  for (std::size_t j = 0; j < skin->joints.size(); ++j) {
    const std::int32_t node = skin->joints[j];
    palette[j] = node == kNone ? skin->offsets[j] : worlds[node] * skin->offsets[j];
    if (!normal_palette.empty()) {
      const glm::mat3 m(palette[j]);
      const float det = glm::determinant(m);
      normal_palette[j] = std::abs(det) > 1e-20f && std::isfinite(det) ? glm::transpose(glm::inverse(m)) : m;
    }
  }
  return true;
}

bool SkinningJob::Validate() const {
  const std::size_t n = positions.size();
  if (palette.empty() || joint_indices.size() != n || joint_weights.size() != n || out_positions.size() != n)
    return false;
  if (!normal_palette.empty() && normal_palette.size() != palette.size()) return false;
  if (normals.empty() != out_normals.empty()) return false;
  if (!normals.empty() && (normals.size() != n || out_normals.size() != n)) return false;
  return true;
}

#if defined(__SSE2__)
namespace {

// One vertex's blended palette columns (glm storage: column k of the affine
// matrix) with SSE2 (the x86-64 baseline): the same products and sums, in the
// same order, as the portable loop below.
struct Blended {
  __m128 c0, c1, c2, c3;
};

[[gnu::always_inline]] inline Blended blend_columns(const float* m0, const float* m1, const float* m2, const float* m3,
                                                    const Vec4& w) {
  const __m128 wx = _mm_set1_ps(w.x), wy = _mm_set1_ps(w.y), wz = _mm_set1_ps(w.z), ww = _mm_set1_ps(w.w);
  Blended b;
  __m128* c[4] = {&b.c0, &b.c1, &b.c2, &b.c3};
  // Most vertices of a skinned mesh have one or two influences: zero weights
  // add exact zeros (for a finite palette), so they are skipped.
  if (w.z == 0.f && w.w == 0.f) {
    for (int k = 0; k < 4; ++k)
      *c[k] = _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(m0 + 4 * k), wx), _mm_mul_ps(_mm_loadu_ps(m1 + 4 * k), wy));
    return b;
  }
  for (int k = 0; k < 4; ++k) {
    const __m128 s = _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(m0 + 4 * k), wx),
                                                      _mm_mul_ps(_mm_loadu_ps(m1 + 4 * k), wy)),
                                           _mm_mul_ps(_mm_loadu_ps(m2 + 4 * k), wz)),
                                _mm_mul_ps(_mm_loadu_ps(m3 + 4 * k), ww));
    *c[k] = s;
  }
  return b;
}

// x·c0 + y·c1 + z·c2 (+ c3 when `point`).
[[gnu::always_inline]] inline __m128 apply(const Blended& b, const Vec3& v, bool point) {
  __m128 r = _mm_add_ps(_mm_add_ps(_mm_mul_ps(b.c0, _mm_set1_ps(v.x)), _mm_mul_ps(b.c1, _mm_set1_ps(v.y))),
                        _mm_mul_ps(b.c2, _mm_set1_ps(v.z)));
  return point ? _mm_add_ps(r, b.c3) : r;
}

// Stores x, y, z of v at dst. `spill`: dst + 1 exists and is written later, so
// one 16-byte store may run over into it.
[[gnu::always_inline]] inline void store3(Vec3* dst, __m128 v, bool spill) {
  if (spill) {
    _mm_storeu_ps(&dst->x, v);
    return;
  }
  alignas(16) float f[4];
  _mm_store_ps(f, v);
  *dst = Vec3(f[0], f[1], f[2]);
}

// v / |v| (SSE2 has no dot-product instruction: two shuffles and adds), or
// `fallback` for a zero vector.
[[gnu::always_inline]] inline __m128 normalize3(__m128 v, const Vec3& fallback) {
  const __m128 sq = _mm_mul_ps(v, v);
  const __m128 l2 = _mm_add_ss(_mm_add_ss(sq, _mm_shuffle_ps(sq, sq, 1)), _mm_shuffle_ps(sq, sq, 2));
  if (!(_mm_cvtss_f32(l2) > 1e-30f)) return _mm_setr_ps(fallback.x, fallback.y, fallback.z, 0.f);
  // 1 / sqrt(l2), both correctly rounded: the portable loop's value, without libm's errno path.
  const __m128 inv = _mm_div_ss(_mm_set_ss(1.f), _mm_sqrt_ss(l2));
  return _mm_mul_ps(v, _mm_shuffle_ps(inv, inv, 0));
}

template <bool kNormals>
void skin_sse2(const SkinningJob& job) {
  const std::size_t n = job.positions.size();
  const auto np = static_cast<std::uint32_t>(job.palette.size());
  const Mat4* pal = job.palette.data();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& ji = job.joint_indices[i];
    const std::uint32_t j0 = ji[0] < np ? ji[0] : 0, j1 = ji[1] < np ? ji[1] : 0, j2 = ji[2] < np ? ji[2] : 0,
                        j3 = ji[3] < np ? ji[3] : 0;
    const Blended b = blend_columns(&pal[j0][0][0], &pal[j1][0][0], &pal[j2][0][0], &pal[j3][0][0], job.joint_weights[i]);
    const bool spill = i + 1 < n;
    store3(&job.out_positions[i], apply(b, job.positions[i], true), spill);
    if constexpr (kNormals) {
      const Vec3& nin = job.normals[i];
      store3(&job.out_normals[i], normalize3(apply(b, nin, false), nin), spill);
    }
  }
}

}  // namespace
#endif

bool SkinningJob::Run() const {
  if (!Validate()) return false;
  const std::size_t n = positions.size();
  const auto np = static_cast<std::uint32_t>(palette.size());
  const Mat4* pal = palette.data();
  const bool with_normals = !normals.empty();
  const bool own_normals = !normal_palette.empty();
#if defined(__SSE2__)
  // Positions (and normals through the palette's 3x3) with SSE2.
  if (!own_normals) {
    with_normals ? skin_sse2<true>(*this) : skin_sse2<false>(*this);
    return true;
  }
#endif
  for (std::size_t i = 0; i < n; ++i) {
    const auto& ji = joint_indices[i];
    const Vec4 w = joint_weights[i];
    // Blend the affine rows (3 columns × 4 of glm storage = 12 floats).
    const std::uint32_t j0 = ji[0] < np ? ji[0] : 0, j1 = ji[1] < np ? ji[1] : 0, j2 = ji[2] < np ? ji[2] : 0,
                        j3 = ji[3] < np ? ji[3] : 0;
    Vec4 c0 = pal[j0][0] * w.x + pal[j1][0] * w.y + pal[j2][0] * w.z + pal[j3][0] * w.w;
    Vec4 c1 = pal[j0][1] * w.x + pal[j1][1] * w.y + pal[j2][1] * w.z + pal[j3][1] * w.w;
    Vec4 c2 = pal[j0][2] * w.x + pal[j1][2] * w.y + pal[j2][2] * w.z + pal[j3][2] * w.w;
    Vec4 c3 = pal[j0][3] * w.x + pal[j1][3] * w.y + pal[j2][3] * w.z + pal[j3][3] * w.w;
    const Vec3 p = positions[i];
    out_positions[i] = Vec3(c0 * p.x + c1 * p.y + c2 * p.z + c3);
    if (!with_normals) continue;
    const Vec3 nin = normals[i];
    Vec3 nout;
    if (own_normals) {
      const glm::mat3* npal = normal_palette.data();
      const glm::mat3 m = npal[j0] * w.x + npal[j1] * w.y + npal[j2] * w.z + npal[j3] * w.w;
      nout = m * nin;
    } else {
      nout = Vec3(c0) * nin.x + Vec3(c1) * nin.y + Vec3(c2) * nin.z;
    }
    const float l2 = glm::dot(nout, nout);
    out_normals[i] = l2 > 1e-30f ? nout * (1.f / std::sqrt(l2)) : nin;
  }
  return true;
}

bool skin_mesh(const Scene& scene, const Skin& skin, std::span<const Mat4> worlds, std::span<Vec3> out_positions,
               std::span<Vec3> out_normals) {
  if (skin.mesh < 0 || static_cast<std::size_t>(skin.mesh) >= scene.meshes.size()) return false;
  const Mesh& mesh = scene.meshes[skin.mesh];
  std::vector<Mat4> palette(skin.joints.size());
  std::vector<glm::mat3> normal_palette(out_normals.empty() ? 0 : skin.joints.size());
  const SkinPaletteJob pj{&skin, worlds, palette, normal_palette};
  if (!pj.Run()) return false;
  const bool normals = !out_normals.empty() && mesh.normals.size() == mesh.positions.size();
  const SkinningJob sj{palette, normal_palette, skin.joint_indices, skin.joint_weights, mesh.positions,
                       normals ? std::span<const Vec3>(mesh.normals) : std::span<const Vec3>(), out_positions,
                       normals ? out_normals : std::span<Vec3>()};
  return sj.Run();
}

float bind_pose_residual(const Skin& skin, std::span<const Mat4> worlds) {
  float worst = 0.f;
  for (std::size_t j = 0; j < skin.joints.size() && j < skin.offsets.size(); ++j) {
    const std::int32_t node = skin.joints[j];
    if (node == kNone) continue;
    if (node < 0 || static_cast<std::size_t>(node) >= worlds.size()) return std::numeric_limits<float>::infinity();
    const Mat4 m = worlds[node] * skin.offsets[j];
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) {
        const float d = std::abs(m[c][r] - (c == r ? 1.f : 0.f));
        worst = std::isfinite(d) ? std::max(worst, d) : std::numeric_limits<float>::infinity();
      }
  }
  return worst;
}

}  // namespace asekit::anim
