// The verified NODE_TM formula of docs/ase-format.md, written out in double
// precision for tests: the upper 3x3 is f · Uᵀ · diag(s) · U · Q (row vectors),
// Q = Rod(rot_axis, rot_angle), U = Rod(scale_axis, scale_angle). Independent
// of asekit's own rotation and decomposition code. Also what
// tests/fixtures/anim/make_stretch.py wrote into stretch_axis.ase.
#pragma once

#include <cmath>

#include "asekit/core/math.h"

namespace asekit::test {

using DM3 = glm::dmat3;  // indexed [row][col] here: a plain 3x3 array

inline DM3 rod(glm::dvec3 a, double t) {
  a = glm::normalize(a);
  const double c = std::cos(t), s = std::sin(t);
  const double k[3][3] = {{0, -a.z, a.y}, {a.z, 0, -a.x}, {-a.y, a.x, 0}};
  DM3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = c * (i == j) + s * k[i][j] + (1 - c) * a[i] * a[j];
  return r;
}

inline DM3 mul(const DM3& a, const DM3& b) {
  DM3 r(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

inline DM3 tr(const DM3& a) {
  DM3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
  return r;
}

// NODE_TM (asekit storage: m[i] = row i) from the formula.
inline Mat4 node_tm(glm::dvec3 pos, glm::dvec3 rot_axis, double rot_angle, glm::dvec3 scale, glm::dvec3 scale_axis,
                    double scale_angle, double f) {
  const DM3 u = rod(scale_axis, scale_angle);
  DM3 s(0.0);
  s[0][0] = scale.x, s[1][1] = scale.y, s[2][2] = scale.z;
  const DM3 m = mul(mul(mul(tr(u), s), u), rod(rot_axis, rot_angle));
  Mat4 out(1.f);
  for (int i = 0; i < 3; ++i) out[i] = Vec4(Vec3(glm::dvec3(m[i][0], m[i][1], m[i][2]) * f), 0.f);
  out[3] = Vec4(Vec3(pos), 1.f);
  return out;
}

// The fixture's nodes at time t (seconds; 30 frames per second, 160 ticks per frame).
inline double fixture_rot_angle(double t_s) { return 0.4 + 0.12 * (t_s * 4800.0 / 320.0); }
inline Mat4 fixture_stretch(double t_s, double f, glm::dvec3 pos) {
  return node_tm(pos, {0, 0, 1}, fixture_rot_angle(t_s), {1, 0.5, 2}, {1, 0, 0}, std::acos(-1.0) / 6, f);
}
// Spin: the scale axis angle lerps from 0 to 60° (12° every 320 ticks); the
// axis stays x, so slerp of the axis is a lerp of the angle.
inline Mat4 fixture_spin(double t_s) {
  const double angle = std::acos(-1.0) / 180.0 * 12.0 * (t_s * 4800.0 / 320.0);
  return node_tm({-6, 0, 0}, {0, 0, 1}, 0.0, {1, 0.5, 2}, {1, 0, 0}, angle, 1.0);
}

}  // namespace asekit::test
