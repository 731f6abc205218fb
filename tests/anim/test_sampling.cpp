// Track sampling, S·R·T and the lecture's quaternion formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "asekit/anim/sampling.h"
#include "asekit/core/axes.h"

namespace asekit::anim {
namespace {

constexpr float kExact = 1e-5f;  // float arithmetic on values of order 1
constexpr float kPi = 3.14159265358979f;

void expect_mat_near(const Mat4& a, const Mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], tol) << "m[" << c << "][" << r << "]";
}

// The lecture's D3DX quaternion → row-vector matrix (D3DXMatrixRotationQuaternion),
// written from its documented formula, rows as asekit stores them (m[i] = row i).
Mat4 d3dx_matrix(float x, float y, float z, float w) {
  return mat_from_rows({1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)},
                       {2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w)},
                       {2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)}, {0, 0, 0});
}

struct D3dxQuat {
  float x, y, z, w;
};
// The lecture's reading of a CONTROL_ROT_SAMPLE, y and z swapped for D3D.
D3dxQuat lecture_quat(float ax, float ay, float az, float angle) {
  const float s = std::sin(angle / 2.f);
  return {s * ax, s * az, s * ay, std::cos(angle / 2.f)};
}
// D3DXQuaternionMultiply(out, q1, q2): "q1 followed by q2" = Hamilton q2 ⊗ q1.
D3dxQuat d3dx_multiply(const D3dxQuat& q1, const D3dxQuat& q2) {
  const Quat a(q2.w, q2.x, q2.y, q2.z), b(q1.w, q1.x, q1.y, q1.z);
  const Quat r = a * b;
  return {r.x, r.y, r.z, r.w};
}

TEST(LectureFormulas, QuaternionFromAxisAngleMatchesD3dConversion) {
  // The lecture's sample line: *CONTROL_ROT_SAMPLE 960 0.0749 -0.0561 -0.9956 0.0723
  const float cases[][4] = {{0.0749f, -0.0561f, -0.9956f, 0.0723f}, {0.7106f, 0.4975f, 0.4975f, 1.9060f},
                            {0.f, 0.f, 1.f, kPi / 2}, {-0.2271f, -0.6886f, 0.6886f, 2.6949f}};
  for (const auto& c : cases) {
    const D3dxQuat ql = lecture_quat(c[0], c[1], c[2], c[3]);
    const Mat4 lecture = d3dx_matrix(ql.x, ql.y, ql.z, ql.w);
    const Mat4 ours = convert_matrix(Axes::kD3D, rotation_matrix(quat_from_axis_angle({c[0], c[1], c[2]}, c[3])));
    // The sample axes are written with 4 decimals, so not exactly unit: the
    // lecture does not normalise, asekit does. Compare unit-axis versions.
    const Vec3 ax = glm::normalize(Vec3(c[0], c[1], c[2]));
    const D3dxQuat qn = lecture_quat(ax.x, ax.y, ax.z, c[3]);
    expect_mat_near(d3dx_matrix(qn.x, qn.y, qn.z, qn.w), ours, kExact);
    expect_mat_near(lecture, ours, 2e-4f);
  }
}

TEST(LectureFormulas, AccumulationMatchesD3dxMultiply) {
  // q_k = D3DXQuaternionMultiply(q_{k-1}, d_k) in the lecture; q_{k-1} * d_k here.
  const D3dxQuat d1 = lecture_quat(0.f, 0.f, 1.f, 0.7f);
  const D3dxQuat d2 = lecture_quat(0.6f, 0.8f, 0.f, 1.1f);
  const D3dxQuat q2 = d3dx_multiply(d1, d2);
  const Quat ours = quat_from_axis_angle({0, 0, 1}, 0.7f) * quat_from_axis_angle({0.6f, 0.8f, 0.f}, 1.1f);
  expect_mat_near(d3dx_matrix(q2.x, q2.y, q2.z, q2.w), convert_matrix(Axes::kD3D, rotation_matrix(ours)), kExact);
}

TEST(Convention, RotationRowsAreTheColumnMatrixOfTheQuaternion) {
  // 90° about Z: the column-vector matrix [[0,-1,0],[1,0,0],[0,0,1]] read as
  // rows: row 0 (image of X) = (0,-1,0), row 1 = (1,0,0).
  const Mat4 r = rotation_matrix(quat_from_axis_angle({0, 0, 1}, kPi / 2));
  expect_mat_near(r, mat_from_rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 0}), kExact);
  EXPECT_NEAR(glm::dot(rotation_from_matrix(r), quat_from_axis_angle({0, 0, 1}, kPi / 2)), 1.f, kExact);
}

TEST(Convention, ComposeIsScaleRotationTranslation) {
  const Quat q = quat_from_axis_angle({0, 0, 1}, kPi / 2);
  const Mat4 l = compose_local({1, 2, 3}, q, {2, 3, 4}, Quat(1, 0, 0, 0));
  // Max: row i = s_i · rotation row i; row 3 = translation.
  expect_mat_near(l, mat_from_rows({0, -2, 0}, {3, 0, 0}, {0, 0, 4}, {1, 2, 3}), kExact);
  // Scale axis: the scale frame's X is row 0 of rotation_matrix(scale_axis); for
  // +45° about Z (Max's sense, the conjugate of the usual one) that is
  // (1,−1,0)/√2, so that diagonal is stretched.
  const Mat4 s = compose_local({0, 0, 0}, Quat(1, 0, 0, 0), {2, 1, 1}, quat_from_axis_angle({0, 0, 1}, kPi / 4));
  const Vec3 d = transform_dir(s, glm::normalize(Vec3(1, -1, 0)));
  const Vec3 e = transform_dir(s, glm::normalize(Vec3(1, 1, 0)));
  EXPECT_NEAR(glm::length(d), 2.f, kExact);
  EXPECT_NEAR(glm::length(e), 1.f, kExact);
}

TEST(Convention, DecomposeMirroredPutsSignIntoScale) {
  const Mat4 m = mat_from_rows({0, -2, 0}, {-3, 0, 0}, {0, 0, 4}, {5, 6, 7});  // det < 0
  const TransformParts p = decompose(m);
  EXPECT_LT(p.scale.x, 0.f);
  EXPECT_LT(p.scale.y, 0.f);
  EXPECT_LT(p.scale.z, 0.f);
  EXPECT_LT(p.residual, kExact);
  expect_mat_near(compose_local(p.position, p.rotation, p.scale, p.scale_axis), m, kExact);
}

Vec3Track vec_track(Interp interp, std::vector<float> t, std::vector<Vec3> v) {
  Vec3Track tr;
  tr.interp = interp;
  tr.times_s = std::move(t);
  tr.values = std::move(v);
  return tr;
}

TEST(Sampling, HoldAcrossGapThenInterpolateLastStep) {
  const float step = 1.f / 30.f;
  Vec3Track tr = vec_track(Interp::kSampled, {0.f, 10 * step, 11 * step}, {{0, 0, 0}, {1, 0, 0}, {3, 0, 0}});
  tr.step_s = step;
  EXPECT_NEAR(sample(tr, 5 * step).x, 0.f, kExact);     // held
  EXPECT_NEAR(sample(tr, 9 * step).x, 0.f, kExact);     // still held at the last step's start
  EXPECT_NEAR(sample(tr, 9.5f * step).x, 0.5f, 1e-4f);  // only the last step interpolates
  EXPECT_NEAR(sample(tr, 10 * step).x, 1.f, kExact);
  EXPECT_NEAR(sample(tr, 10.5f * step).x, 2.f, 1e-4f);  // neighbouring samples: plain linear
  EXPECT_NEAR(sample(tr, 20 * step).x, 3.f, kExact);    // after the last: clamp
  EXPECT_NEAR(sample(tr, -1.f).x, 0.f, kExact);

  QuatTrack q;
  q.interp = Interp::kSampled;
  q.step_s = step;
  q.times_s = {0.f, 10 * step};
  q.values = {Quat(1, 0, 0, 0), quat_from_axis_angle({0, 0, 1}, 1.f)};
  EXPECT_NEAR(glm::dot(sample(q, 4 * step), q.values[0]), 1.f, kExact);
  EXPECT_NEAR(glm::dot(sample(q, 9.5f * step), quat_from_axis_angle({0, 0, 1}, 0.5f)), 1.f, 1e-4f);
}

TEST(Sampling, HintGivesSameResultAsSearch) {
  Vec3Track tr = vec_track(Interp::kLinear, {0, 1, 2, 3, 4}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {5, 0, 0}, {2, 0, 0}});
  std::uint32_t hint = 0;
  for (float t = 4.2f; t > -0.5f; t -= 0.07f) EXPECT_FLOAT_EQ(sample(tr, t, &hint).x, sample(tr, t).x);
  for (float t = -0.5f; t < 4.5f; t += 0.37f) EXPECT_FLOAT_EQ(sample(tr, t, &hint).x, sample(tr, t).x);
}

TEST(Sampling, SlerpTakesShortestArc) {
  QuatTrack q;
  q.interp = Interp::kLinear;
  q.times_s = {0.f, 1.f};
  q.values = {quat_from_axis_angle({0, 0, 1}, 0.2f), -quat_from_axis_angle({0, 0, 1}, 0.4f)};  // sign flipped
  EXPECT_NEAR(std::abs(glm::dot(sample(q, 0.5f), quat_from_axis_angle({0, 0, 1}, 0.3f))), 1.f, kExact);
}

// The trig-free series (small arcs) and the trig form (wide arcs) against
// slerp in double precision, over the whole shortest-arc range.
TEST(Sampling, SlerpMatchesDoublePrecision) {
  constexpr float kSlerpTol = 5e-7f;  // float rounding of unit quaternion components
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  const Quat a = glm::normalize(Quat(0.9f, 0.1f, -0.3f, 0.2f));
  for (int k = 0; k <= 180; ++k) {
    const double half = 1.5707 * k / 180.0;  // half of the rotation angle, up to ≈ π / 2
    const glm::dquat d(std::cos(half), axis * std::sin(half));
    const glm::dquat ad(a.w, a.x, a.y, a.z);
    const glm::dquat bd = ad * d;
    const Quat b(static_cast<float>(bd.w), static_cast<float>(bd.x), static_cast<float>(bd.y),
                 static_cast<float>(bd.z));
    for (int j = 0; j <= 20; ++j) {
      const double u = j / 20.0;
      const glm::dquat ud(std::cos(u * half), axis * std::sin(u * half));
      const glm::dquat want = ad * ud;
      const Quat got = slerp_shortest(a, k % 2 ? -b : b, static_cast<float>(u));
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], kSlerpTol) << "half angle " << half << " u " << u;
    }
  }
}

// Catmull–Rom in its polynomial form (not the Hermite basis the implementation
// uses): TCB with T = C = B = 0 on evenly spaced keys is exactly this.
float catmull_rom(float p0, float p1, float p2, float p3, float u) {
  return 0.5f * (2 * p1 + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u * u +
                 (-p0 + 3 * p1 - 3 * p2 + p3) * u * u * u);
}

// A cubic Bezier by de Casteljau (independent of the Hermite polynomials).
float casteljau(float b0, float b1, float b2, float b3, float u) {
  const float a = b0 + (b1 - b0) * u, b = b1 + (b2 - b1) * u, c = b2 + (b3 - b2) * u;
  const float d = a + (b - a) * u, e = b + (c - b) * u;
  return d + (e - d) * u;
}

TEST(Sampling, TcbDefaultsAreCatmullRom) {
  Vec3Track tr = vec_track(Interp::kTcb, {0, 1, 2, 3}, {{0, 0, 0}, {1, 0, 0}, {4, 0, 0}, {2, 0, 0}});
  tr.tcb.assign(4, TcbParams{});
  for (float u : {0.f, 0.25f, 0.5f, 0.75f}) EXPECT_NEAR(sample(tr, 1 + u).x, catmull_rom(0, 1, 4, 2, u), 1e-4f) << u;
}

TEST(Sampling, TcbParametersAgainstBezierForm) {
  // Kochanek–Bartels (1984) tangents for key 1 and 2, written out here:
  //   out_i = (1−T)(1−C)(1+B)/2·(P_i − P_{i−1}) + (1−T)(1+C)(1−B)/2·(P_{i+1} − P_i)
  //   in_i  = (1−T)(1+C)(1+B)/2·(P_i − P_{i−1}) + (1−T)(1−C)(1−B)/2·(P_{i+1} − P_i)
  // Hermite segment with tangents m0, m1 == Bezier with b1 = p0 + m0/3, b2 = p1 − m1/3.
  const float p[4] = {0, 1, 4, 2};
  const TcbParams k1{0.3f, -0.2f, 0.5f, 0, 0}, k2{-0.4f, 0.6f, -0.1f, 0, 0};
  Vec3Track tr = vec_track(Interp::kTcb, {0, 1, 2, 3}, {{p[0], 0, 0}, {p[1], 0, 0}, {p[2], 0, 0}, {p[3], 0, 0}});
  tr.tcb = {TcbParams{}, k1, k2, TcbParams{}};
  const float out1 = (1 - k1.tension) * (1 - k1.continuity) * (1 + k1.bias) / 2 * (p[1] - p[0]) +
                     (1 - k1.tension) * (1 + k1.continuity) * (1 - k1.bias) / 2 * (p[2] - p[1]);
  const float in2 = (1 - k2.tension) * (1 + k2.continuity) * (1 + k2.bias) / 2 * (p[2] - p[1]) +
                    (1 - k2.tension) * (1 - k2.continuity) * (1 - k2.bias) / 2 * (p[3] - p[2]);
  for (float u : {0.1f, 0.4f, 0.8f})
    EXPECT_NEAR(sample(tr, 1 + u).x, casteljau(p[1], p[1] + out1 / 3, p[2] - in2 / 3, p[2], u), 1e-4f) << u;
  // Tension 1 everywhere: zero tangents, so the segment is p1 + (p2 − p1)(3u² − 2u³).
  for (auto& k : tr.tcb) k.tension = 1.f;
  EXPECT_NEAR(sample(tr, 1.25f).x, 1 + 3 * (3 * 0.0625f - 2 * 0.015625f), 1e-4f);
}

TEST(Sampling, TcbEaseSlowsAtTheKeys) {
  Vec3Track tr = vec_track(Interp::kTcb, {0, 1}, {{0, 0, 0}, {1, 0, 0}});
  tr.tcb = {TcbParams{1, 0, 0, 0, 1}, TcbParams{1, 0, 0, 1, 0}};  // ease out of key 0, into key 1
  EXPECT_NEAR(sample(tr, 0.5f).x, 0.5f, 1e-4f);
  EXPECT_LT(sample(tr, 0.05f).x, 0.05f * 0.05f * 3.f);  // slower than without ease (3u² − 2u³)
  EXPECT_NEAR(tcb_ease(0.25f, 0.5f, 0.5f), 0.125f, kExact);  // k = 1, u < a: u²/a
}

TEST(Sampling, QuaternionTcbSameAxisPassesKeysAndIsSmooth) {
  QuatTrack q;
  q.interp = Interp::kTcb;
  q.times_s = {0, 1, 2, 3};
  const float ang[4] = {0.f, 0.5f, 1.5f, 1.8f};
  for (float a : ang) q.values.push_back(quat_from_axis_angle({0, 0, 1}, a));
  q.tcb.assign(4, TcbParams{});
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::abs(glm::dot(sample(q, float(k)), q.values[k])), 1.f, kExact);
  // Same axis: squad stays on that axis, and the angle follows a smooth curve
  // through the keys, matching Catmull-Rom of the angles closely in the middle.
  const Quat m = sample(q, 1.5f);
  EXPECT_NEAR(std::abs(m.z), std::sqrt(1 - m.w * m.w), kExact);
  const float angle = 2.f * std::atan2(std::abs(m.z), std::abs(m.w));
  EXPECT_NEAR(angle, catmull_rom(ang[0], ang[1], ang[2], ang[3], 0.5f), 0.02f);
  // Continuity across a key: left and right limits agree.
  EXPECT_NEAR(std::abs(glm::dot(sample(q, 1.999f), sample(q, 2.001f))), 1.f, 1e-5f);
}

TEST(Sampling, BezierUsesWrittenTangents) {
  Vec3Track tr = vec_track(Interp::kBezier, {0, 2}, {{0, 0, 0}, {1, 0, 0}});
  tr.out_tangents = {{3, 0, 0}, {0, 0, 0}};
  tr.in_tangents = {{0, 0, 0}, {0, 3, 0}};
  // Control points: b1 = p0 + out·Δt/3 = (2,0,0), b2 = p1 + in·Δt/3 = (1,2,0).
  for (float u : {0.2f, 0.5f, 0.9f}) {
    const Vec3 v = sample(tr, 2 * u);
    EXPECT_NEAR(v.x, casteljau(0, 2, 1, 1, u), 1e-4f);
    EXPECT_NEAR(v.y, casteljau(0, 0, 2, 0, u), 1e-4f);
  }
  // The derivative at the first key is the out tangent (units per second).
  const float h = 1e-3f;
  EXPECT_NEAR((sample(tr, h).x - sample(tr, 0).x) / h, 3.f, 0.01f);
}

TEST(Sampling, SingleKeyIsConstant) {
  Vec3Track tr = vec_track(Interp::kBezier, {3.2f}, {{1, 2, 3}});
  tr.in_tangents = tr.out_tangents = {{0, 0, 0}};
  EXPECT_EQ(sample(tr, 0.f), Vec3(1, 2, 3));
  EXPECT_EQ(sample(tr, 9.f), Vec3(1, 2, 3));
}

TEST(Sampling, SettingsInterpolateLinearly) {
  SettingsTrack st;
  SettingsKey a, b;
  a.time_s = 0;
  a.fov = 1;
  b.time_s = 2;
  b.fov = 2;
  st.keys = {a, b};
  EXPECT_NEAR(sample(st, 0.5f).fov, 1.25f, kExact);
  EXPECT_NEAR(sample(st, 5.f).fov, 2.f, kExact);
}

}  // namespace
}  // namespace asekit::anim
