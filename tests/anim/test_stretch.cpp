// Rest decomposition with a stretch axis (docs/ase-format.md, NODE_TM =
// f · Uᵀ · diag(TM_SCALE) · U · Q): tests/fixtures/anim/stretch_axis.ase has
// nodes built from that formula with a rotation track only (plain and
// mirrored) and an animated scale axis; their untracked components come from
// the rest, so the first frame must give NODE_TM and a mid frame the formula.
#include <gtest/gtest.h>

#include "asekit/anim/pose.h"
#include "asekit/import/import_ase.h"
#include "stretch_formula.h"
#include "test_paths.h"

namespace asekit::anim {
namespace {

constexpr float kFileRounding = 2e-5f;  // the fixture's 6 decimals, through one product

std::int32_t find(const Scene& s, const std::string& name) {
  for (std::size_t i = 0; i < s.nodes.size(); ++i)
    if (s.nodes[i].name == name) return static_cast<std::int32_t>(i);
  return -1;
}

float max_diff(const Mat4& a, const Mat4& b) {
  float d = 0.f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

std::vector<Mat4> worlds_at(const Scene& s, double t) {
  const Clip* clip = &s.animation.clips.at(0);
  const PoseBindings b = PoseBindings::build(s, clip);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  PoseJob job{&s, clip, &b, t, {}, locals, worlds};
  EXPECT_TRUE(job.Run());
  return worlds;
}

class StretchAxis : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = test::fixture("anim/stretch_axis.ase");
    Diagnostics d(path);
    ImportOptions o;
    o.model_path = path;
    o.resolve_textures = false;
    ASSERT_TRUE(load_ase_file(path, o, scene_, d));
    ASSERT_EQ(scene_.animation.clips.size(), 1u);
    for (const Diagnostic& e : d.entries()) ADD_FAILURE() << e.code << ": " << e.message;
  }
  Scene scene_;
};

TEST_F(StretchAxis, FirstFrameIsNodeTm) {
  const std::vector<Mat4> w = worlds_at(scene_, 0.0);
  for (const char* name : {"Stretch", "Mirror", "Spin"}) {
    const std::int32_t i = find(scene_, name);
    ASSERT_GE(i, 0) << name;
    EXPECT_LT(max_diff(w[i], scene_.nodes[i].world), kFileRounding) << name;
  }
  EXPECT_LT(max_diff(w[find(scene_, "Stretch")], test::fixture_stretch(0.0, 1.0, {0, 0, 0})), kFileRounding);
  EXPECT_LT(max_diff(w[find(scene_, "Mirror")], test::fixture_stretch(0.0, -1.0, {6, 0, 0})), kFileRounding);
}

TEST_F(StretchAxis, MidFrameFollowsTheFormula) {
  // Frame 5 (tick 800) lies between the samples at ticks 640 and 960.
  for (const double t : {5.0 / 30.0, 7.0 / 30.0, 10.0 / 30.0}) {
    const std::vector<Mat4> w = worlds_at(scene_, t);
    EXPECT_LT(max_diff(w[find(scene_, "Stretch")], test::fixture_stretch(t, 1.0, {0, 0, 0})), kFileRounding) << t;
    EXPECT_LT(max_diff(w[find(scene_, "Mirror")], test::fixture_stretch(t, -1.0, {6, 0, 0})), kFileRounding) << t;
    EXPECT_LT(max_diff(w[find(scene_, "Spin")], test::fixture_spin(t)), kFileRounding) << t;
  }
}

TEST(PolarDecompose, ReproducesAShearedMatrixAndPrefersContinuity) {
  const Mat4 m = test::node_tm({1, 2, 3}, {0.3, -1, 0.2}, 0.9, {1, 0.5, 2}, {0.2, 1, 0.4}, 0.7, -1.0);
  const TransformParts p = decompose(m);
  EXPECT_LT(p.residual, 1e-5f);
  EXPECT_LT(p.scale.x, 0.f);  // mirrored: all three negative
  EXPECT_LT(max_diff(compose_local(p.position, p.rotation, p.scale, p.scale_axis), m), 1e-5f);
  // The same stretch decomposed again near the previous axis gives that axis back.
  const TransformParts q = decompose(m, p.scale_axis);
  EXPECT_GT(std::abs(glm::dot(q.scale_axis, p.scale_axis)), 1.f - 1e-6f);
  // No stretch axis: identity axis, row lengths as scale.
  const TransformParts plain = decompose(mat_from_rows({0, 2, 0}, {-3, 0, 0}, {0, 0, 4}, {0, 0, 0}));
  EXPECT_EQ(plain.scale_axis, Quat(1.f, 0.f, 0.f, 0.f));
  EXPECT_NEAR(plain.scale.x, 2.f, 1e-6f);
  EXPECT_NEAR(plain.scale.y, 3.f, 1e-6f);
  EXPECT_NEAR(plain.scale.z, 4.f, 1e-6f);
}

}  // namespace
}  // namespace asekit::anim
