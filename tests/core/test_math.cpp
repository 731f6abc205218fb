// The vector helpers of core/math.h every module shares.
#include <gtest/gtest.h>

#include <limits>

#include "asekit/core/math.h"

using namespace asekit;

namespace {
constexpr float kTol = 1e-6f;
constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();
}  // namespace

TEST(Math, NormalizeOrGivesUnitLengthOrTheFallback) {
  const Vec3 n = normalize_or(Vec3(3.f, 0.f, 4.f), Vec3(0.f, 0.f, 1.f));
  EXPECT_NEAR(n.x, 0.6f, kTol);
  EXPECT_NEAR(n.z, 0.8f, kTol);
  const Vec3 fallback(0.f, 1.f, 0.f);
  EXPECT_EQ(normalize_or(Vec3(0.f), fallback), fallback);
  EXPECT_EQ(normalize_or(Vec3(1e-16f, 0.f, 0.f), fallback), fallback);  // |v|² = 1e-32 < 1e-30
  EXPECT_EQ(normalize_or(Vec3(kNaN, 0.f, 0.f), fallback), fallback);
  EXPECT_EQ(normalize_or(Vec3(kInf, 0.f, 0.f), fallback), fallback);
  EXPECT_EQ(normalize_or(Vec3(3e19f, 3e19f, 3e19f), fallback), fallback);  // |v|² overflows
  const Vec3 small = normalize_or(Vec3(1e-14f, 0.f, 0.f), fallback);       // |v|² = 1e-28: kept
  EXPECT_NEAR(small.x, 1.f, kTol);
}

TEST(Math, IsFiniteChecksEveryComponent) {
  EXPECT_TRUE(is_finite(Vec3(1.f, -2.f, 3e38f)));
  for (int i = 0; i < 3; ++i) {
    Vec3 v(0.f);
    v[i] = kNaN;
    EXPECT_FALSE(is_finite(v)) << i;
    v[i] = -kInf;
    EXPECT_FALSE(is_finite(v)) << i;
  }
  EXPECT_TRUE(is_finite(Mat4(1.f)));
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      Mat4 m(1.f);
      m[c][r] = kNaN;
      EXPECT_FALSE(is_finite(m)) << c << r;
    }
}

// The degenerate-axis rule (documented at asekit::decompose, scene/animation.h):
// rotation columns along zero-scale axes complete a proper orthonormal basis.
TEST(Math, PolarCompletesDegenerateAxesByTheDocumentedRule) {
  // One kept axis a = Z: b = normalize(Z × X) = Y, then a × b = Z × Y = −X.
  const Polar one = polar_decompose(glm::mat3(Vec3(0.f), Vec3(0.f), Vec3(0.f, 0.f, 5.f)));
  EXPECT_EQ(one.axes, glm::mat3(1.f));
  EXPECT_NEAR(one.scale.z, 5.f, kTol);
  EXPECT_NEAR(one.scale.x, 0.f, kTol);
  const glm::mat3 want(Vec3(0.f, 1.f, 0.f), Vec3(-1.f, 0.f, 0.f), Vec3(0.f, 0.f, 1.f));
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(one.rotation[c][r], want[c][r], kTol) << c << r;
  EXPECT_NEAR(glm::determinant(one.rotation), 1.f, kTol);
  // Two kept axes X, Z (Y zero): Z stays, the missing Y column is Z × X = Y.
  const Polar two = polar_decompose(glm::mat3(Vec3(2.f, 0.f, 0.f), Vec3(0.f), Vec3(0.f, 0.f, 3.f)));
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(two.rotation[c][r], c == r ? 1.f : 0.f, kTol) << c << r;
  // Nothing kept: identity.
  const Polar none = polar_decompose(glm::mat3(0.f));
  EXPECT_EQ(none.rotation, glm::mat3(1.f));
}
