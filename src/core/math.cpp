// Polar decomposition (asekit/core/math.h): the eigenvectors of aᵀ·a are the
// stretch axes, the square roots of its eigenvalues the scale factors.
#include "asekit/core/math.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace asekit {

namespace {

using D3 = glm::dmat3;

// Cyclic Jacobi on a symmetric 3x3: b = v · diag(e) · vᵀ.
void jacobi(D3 b, D3& v, glm::dvec3& e) {
  v = D3(1.0);
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = b[1][0] * b[1][0] + b[2][0] * b[2][0] + b[2][1] * b[2][1];
    const double diag = b[0][0] * b[0][0] + b[1][1] * b[1][1] + b[2][2] * b[2][2];
    if (!(off > 1e-32 * diag)) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (b[q][p] == 0.0) continue;
        const double theta = (b[q][q] - b[p][p]) / (2.0 * b[q][p]);
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        D3 r(1.0);  // rotation in the (p, q) plane
        r[p][p] = c, r[q][q] = c, r[q][p] = s, r[p][q] = -s;
        b = glm::transpose(r) * b * r;
        v = v * r;
      }
  }
  e = glm::dvec3(b[0][0], b[1][1], b[2][2]);
}

// The column order and signs of `v` (kept proper) closest to `prefer`, with `e` permuted alike.
void align(const D3& prefer, D3& v, glm::dvec3& e) {
  static constexpr std::array<std::array<int, 3>, 6> kPerms = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  double best = -1e300;
  D3 best_v = v;
  glm::dvec3 best_e = e;
  for (const auto& p : kPerms)
    for (int signs = 0; signs < 8; ++signs) {
      D3 c;
      for (int i = 0; i < 3; ++i) c[i] = v[p[i]] * ((signs >> i & 1) ? -1.0 : 1.0);
      if (glm::determinant(c) < 0.0) continue;
      double score = 0.0;
      for (int i = 0; i < 3; ++i) score += glm::dot(c[i], prefer[i]);
      if (score > best) best = score, best_v = c, best_e = glm::dvec3(e[p[0]], e[p[1]], e[p[2]]);
    }
  v = best_v;
  e = best_e;
}

// Columns of `c` with zero scale completed to a proper orthonormal basis.
D3 orthonormal(D3 c, const bool ok[3]) {
  const int good = ok[0] + ok[1] + ok[2];
  if (good == 0) return D3(1.0);
  int i = ok[0] ? 0 : ok[1] ? 1 : 2;
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  c[i] = glm::normalize(c[i]);
  if (good == 1 || (!ok[j] && !ok[k])) {
    const glm::dvec3 helper = std::abs(c[i].x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    c[j] = glm::normalize(glm::cross(c[i], helper));
    c[k] = glm::cross(c[i], c[j]);
    return c;
  }
  if (ok[j]) {
    c[j] = glm::normalize(c[j] - glm::dot(c[j], c[i]) * c[i]);
    c[k] = glm::cross(c[i], c[j]);
  } else {
    c[k] = glm::normalize(c[k] - glm::dot(c[k], c[i]) * c[i]);
    c[j] = glm::cross(c[k], c[i]);
  }
  return c;
}

}  // namespace

Polar polar_decompose(const glm::mat3& a_in, const glm::mat3& prefer_axes) {
  Polar out;
  const D3 a(a_in);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!std::isfinite(a[c][r])) return out;
  D3 v;
  glm::dvec3 e;
  jacobi(glm::transpose(a) * a, v, e);
  const D3 prefer(prefer_axes);
  align(prefer, v, e);
  glm::dvec3 s(std::sqrt(std::max(e.x, 0.0)), std::sqrt(std::max(e.y, 0.0)), std::sqrt(std::max(e.z, 0.0)));
  const double top = std::max({s.x, s.y, s.z});
  // Keep the preferred frame when it diagonalises the stretch (equal scale
  // factors, an unchanged axis between samples, or no stretch axis at all).
  const D3 stretch = v * D3(s.x, 0, 0, 0, s.y, 0, 0, 0, s.z) * glm::transpose(v);
  const D3 in_prefer = glm::transpose(prefer) * stretch * prefer;
  const double off = std::max({std::abs(in_prefer[1][0]), std::abs(in_prefer[2][0]), std::abs(in_prefer[2][1])});
  if (off <= 1e-6 * top && std::abs(glm::determinant(prefer) - 1.0) < 1e-4) {
    v = prefer;
    s = glm::dvec3(in_prefer[0][0], in_prefer[1][1], in_prefer[2][2]);
  }
  // a · v = rotation · v · diag(s): its columns, divided by s, are rotation · v.
  D3 rv = a * v;
  bool ok[3];
  for (int i = 0; i < 3; ++i) {
    ok[i] = s[i] > 1e-12 * std::max(top, 1e-300) && s[i] > 0.0;
    if (ok[i]) rv[i] /= s[i];
  }
  if (glm::determinant(a) < 0.0) {
    s = -s;
    for (int i = 0; i < 3; ++i)
      if (ok[i]) rv[i] = -rv[i];
  }
  rv = orthonormal(rv, ok);
  out.rotation = glm::mat3(rv * glm::transpose(v));
  out.axes = glm::mat3(v);
  out.scale = Vec3(s);
  return out;
}

}  // namespace asekit
