// SkinningJob's SSE2 path (1- and 2-influence shortcut, 16-byte stores that run
// into the next vertex) against a double-precision reference, on sub-spans.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "asekit/anim/skinning.h"

namespace asekit::anim {
namespace {

TEST(SkinningSimd, MatchesDoubleReferenceOnSubSpans) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<Mat4> palette(6);
  for (Mat4& m : palette) {
    m = glm::rotate(Mat4(1.f), 3.f * u(rng), glm::normalize(Vec3(u(rng), u(rng), u(rng)) + Vec3(0, 0, 2)));
    m = glm::translate(Mat4(1.f), Vec3(u(rng), u(rng), u(rng)) * 5.f) * m * glm::scale(Mat4(1.f), Vec3(1.5f));
  }
  constexpr std::size_t kN = 64;
  std::vector<Vec3> pos(kN), nrm(kN);
  std::vector<std::array<std::uint16_t, 4>> ji(kN);
  std::vector<Vec4> jw(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    pos[i] = Vec3(u(rng), u(rng), u(rng)) * 10.f;
    nrm[i] = glm::normalize(Vec3(u(rng), u(rng), u(rng)) + Vec3(0.1f));
    for (auto& j : ji[i]) j = static_cast<std::uint16_t>(rng() % 7);  // 6 is out of range: clamped to 0
    const std::size_t influences = 1 + i % 4;
    Vec4 w(0.f);
    for (std::size_t k = 0; k < influences; ++k) w[static_cast<int>(k)] = 0.1f + std::abs(u(rng));
    jw[i] = w / (w.x + w.y + w.z + w.w);
  }
  // A sub-span in the middle: the vertices around it must stay untouched.
  const Vec3 sentinel(-777.f);
  std::vector<Vec3> out(kN + 2, sentinel), out_n(kN + 2, sentinel);
  const std::span<Vec3> op(out.data() + 1, kN), on(out_n.data() + 1, kN);
  SkinningJob job{palette, {}, ji, jw, pos, nrm, op, on};
  ASSERT_TRUE(job.Run());
  EXPECT_EQ(out.front(), sentinel);
  EXPECT_EQ(out.back(), sentinel);
  EXPECT_EQ(out_n.back(), sentinel);
  for (std::size_t i = 0; i < kN; ++i) {
    glm::dvec3 p(0.0), n(0.0);
    for (int k = 0; k < 4; ++k) {
      const std::size_t j = ji[i][k] < palette.size() ? ji[i][k] : 0;
      const glm::dmat4 m(palette[j]);
      p += double(jw[i][k]) * glm::dvec3(m * glm::dvec4(glm::dvec3(pos[i]), 1.0));
      n += double(jw[i][k]) * glm::dvec3(m * glm::dvec4(glm::dvec3(nrm[i]), 0.0));
    }
    n = glm::normalize(n);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(op[i][c], p[c], 1e-4) << i;
      EXPECT_NEAR(on[i][c], n[c], 1e-5) << i;
    }
  }
  // Positions only: the same positions.
  std::vector<Vec3> only(kN);
  SkinningJob positions_only{palette, {}, ji, jw, pos, {}, only, {}};
  ASSERT_TRUE(positions_only.Run());
  for (std::size_t i = 0; i < kN; ++i) EXPECT_EQ(only[i], op[i]);
}

}  // namespace
}  // namespace asekit::anim
