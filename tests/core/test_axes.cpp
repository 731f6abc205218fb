#include <gtest/gtest.h>

#include "asekit/core/axes.h"

using namespace asekit;

namespace {
constexpr float kTol = 1e-5f;
void expect_near(const Vec3& a, const Vec3& b) {
  EXPECT_NEAR(a.x, b.x, kTol);
  EXPECT_NEAR(a.y, b.y, kTol);
  EXPECT_NEAR(a.z, b.z, kTol);
}
}  // namespace

TEST(Axes, LecturePointAndUvRules) {
  // The lecture: *MESH_VERTEX 0 19.6581 -24.7863 66.1019 → (19.6581, 66.1019, -24.7863).
  expect_near(convert_point(Axes::kD3D, {19.6581f, -24.7863f, 66.1019f}), {19.6581f, 66.1019f, -24.7863f});
  // *MESH_TVERT 3 0.4811 0.6722 → U = 0.4811, V = 1 - 0.6722.
  const Vec2 uv = convert_uv(Axes::kD3D, {0.4811f, 0.6722f});
  EXPECT_NEAR(uv.x, 0.4811f, kTol);
  EXPECT_NEAR(uv.y, 1.f - 0.6722f, kTol);
  EXPECT_TRUE(axes_flip_winding(Axes::kD3D));
  EXPECT_FALSE(axes_flip_winding(Axes::kGL));
  expect_near(convert_point(Axes::kGL, {1, 2, 3}), {1, 3, -2});
}

TEST(Axes, LectureMatrixRuleSwapRowsThenColumns) {
  // A general matrix with distinct entries; rows written as in TM_ROW0..3.
  const Mat4 m = mat_from_rows({1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12});
  const Mat4 d = convert_matrix(Axes::kD3D, m);
  // Swap rows 2 and 3 (Y and Z rows), then columns 2 and 3, by hand.
  float r[4][3] = {{1, 2, 3}, {7, 8, 9}, {4, 5, 6}, {10, 11, 12}};
  for (auto& row : r) std::swap(row[1], row[2]);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(d[i][j], r[i][j], kTol) << i << "," << j;
}

TEST(Axes, ConversionCommutesWithTransformAndComposition) {
  const Mat4 a = mat_from_rows({0, 1, 0}, {-1, 0, 0}, {0, 0, 2}, {3, 4, 5});
  const Mat4 b = mat_from_rows({1, 0, 0}, {0, 0, 1}, {0, -1, 0}, {-1, 2, 0.5f});
  const Vec3 p{0.3f, -2.f, 7.f};
  for (Axes ax : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
    // Converting then transforming equals transforming then converting.
    expect_near(transform_point(convert_matrix(ax, a), convert_point(ax, p)),
                convert_point(ax, transform_point(a, p)));
    // World = Local · Parent survives conversion.
    const Mat4 lhs = convert_matrix(ax, b * a);
    const Mat4 rhs = convert_matrix(ax, b) * convert_matrix(ax, a);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) EXPECT_NEAR(lhs[i][j], rhs[i][j], 1e-4f);
  }
  EXPECT_GT(det3(convert_matrix(Axes::kGL, Mat4(1.f))), 0.f);
}

TEST(Axes, ParseNames) {
  EXPECT_EQ(parse_axes("d3d"), Axes::kD3D);
  EXPECT_EQ(parse_axes("gl"), Axes::kGL);
  EXPECT_EQ(parse_axes("max"), Axes::kMax);
  EXPECT_FALSE(parse_axes("opengl").has_value());
  EXPECT_EQ(to_string(Axes::kGL), "gl");
}

TEST(Axes, ToMaxUndoesEveryConversion) {
  const Mat4 m = mat_from_rows({1, 2, 3}, {4, 5, 6}, {7, 8, 9.5f}, {10, 11, 12});
  const Vec3 p{0.3f, -2.f, 7.f};
  for (Axes ax : {Axes::kMax, Axes::kD3D, Axes::kGL}) {
    expect_near(to_max_point(ax, convert_point(ax, p)), p);
    const Mat4 back = to_max_matrix(ax, convert_matrix(ax, m));
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) EXPECT_NEAR(back[i][j], m[i][j], kTol) << to_string(ax);
    const Vec2 uv = to_max_uv(ax, convert_uv(ax, {0.25f, 0.75f}));
    EXPECT_NEAR(uv.x, 0.25f, kTol);
    EXPECT_NEAR(uv.y, 0.75f, kTol);
  }
  // glTF's +Y up is Max's +Z up.
  expect_near(to_max_point(Axes::kGL, {0, 1, 0}), {0, 0, 1});
}
