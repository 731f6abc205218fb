// Blending jobs: the invariants of issue 14 on a hand-built scene with mirrored,
// stretched and sheared nodes, and on tiny_4anim.x.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "anim_scenes.h"
#include "asekit/anim/blend.h"
#include "asekit/anim/clip_set.h"
#include "asekit/import/load.h"
#include "test_paths.h"

namespace asekit::anim {
namespace {

constexpr float kRounding = 2e-5f;  // float rounding through a 4-level hierarchy

void expect_mat_near(const Mat4& a, const Mat4& b, float tol) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) ASSERT_NEAR(a[c][r], b[c][r], tol) << "m[" << c << "][" << r << "]";
}

bool same_bits(const NodeTransform& a, const NodeTransform& b) {
  return a.translation == b.translation && a.rotation == b.rotation && a.scale == b.scale &&
         a.scale_axis == b.scale_axis && a.animated == b.animated;
}

struct Composed {
  std::vector<Mat4> locals, worlds;
};

Composed compose(const ClipSet& set, std::span<const NodeTransform> pose) {
  Composed c{std::vector<Mat4>(set.node_count()), std::vector<Mat4>(set.node_count())};
  EXPECT_TRUE((ComposeJob{&set.model(), set.order(), pose, c.locals, c.worlds}.Run()));
  return c;
}

std::vector<NodeTransform> sample(const ClipSet& set, std::size_t clip, double t) {
  std::vector<NodeTransform> p(set.node_count());
  EXPECT_TRUE(set.sample_local(clip, t, p));
  return p;
}

BlendInput bi(std::span<const NodeTransform> pose, float weight, std::span<const float> node_weights = {}) {
  return BlendInput{pose, weight, node_weights};
}

std::vector<NodeTransform> blend(std::initializer_list<BlendInput> inputs) {
  std::vector<BlendInput> in(inputs);
  std::vector<NodeTransform> out(in.front().pose.size());
  EXPECT_TRUE((BlendJob{in, out}.Run()));
  return out;
}

std::shared_ptr<const ClipSet> blend_set() {
  return ClipSet::from_scene(std::make_shared<const Scene>(test_scenes::blend_scene()));
}

TEST(Blend, ComposeOfLocalPoseEqualsPoseJob) {
  auto set = blend_set();
  std::vector<Mat4> l(set->node_count()), w(set->node_count());
  for (std::size_t c = 0; c < 2; ++c)
    for (double t : {0.0, 0.35, 1.2, 2.0}) {
      ASSERT_TRUE(set->sample(c, t, l, w));
      const Composed got = compose(*set, sample(*set, c, t));
      for (std::size_t i = 0; i < l.size(); ++i) expect_mat_near(got.worlds[i], w[i], kRounding);
    }
}

TEST(Blend, OneAndZeroIsTheFirstExactly) {
  auto set = blend_set();
  const auto a = sample(*set, 0, 0.7), b = sample(*set, 1, 1.3);
  const auto out = blend({bi(a, 1.f), bi(b, 0.f)});
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_bits(out[i], a[i])) << i;
  const auto neg = blend({bi(a, -2.f), bi(b, 1.f)});  // negative counts as 0
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_bits(neg[i], b[i])) << i;
}

// A pose blended with itself at any weights (2 and 3 inputs, per-node weights too)
// composes to the same locals and worlds: mirrored flips, stretch axes and shear kept.
TEST(Blend, SelfBlendChangesNothing) {
  auto set = blend_set();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> weight(0.01f, 5.f);
  for (double t : {0.0, 0.5, 1.5}) {
    const auto a = sample(*set, 0, t);
    const Composed ref = compose(*set, a);
    std::vector<float> per_node(a.size());
    for (float& w : per_node) w = weight(rng);
    // The same rotation written as −q must blend on the short arc.
    auto flipped = a;
    for (NodeTransform& x : flipped) x.rotation = -x.rotation, x.scale_axis = -x.scale_axis;
    for (const auto& out : {blend({bi(a, 0.5f), bi(a, 0.5f)}), blend({bi(a, weight(rng)), bi(a, weight(rng)), bi(a, weight(rng))}),
                            blend({bi(a, 1.f, per_node), bi(a, 0.3f)}), blend({bi(a, 0.4f), bi(flipped, 0.6f)})}) {
      const Composed got = compose(*set, out);
      for (std::size_t i = 0; i < a.size(); ++i) {
        expect_mat_near(got.locals[i], ref.locals[i], kRounding);
        expect_mat_near(got.worlds[i], ref.worlds[i], kRounding);
        EXPECT_EQ(det3(got.worlds[i]) < 0.f, det3(ref.worlds[i]) < 0.f) << "flip of node " << i;
      }
    }
    // The sheared static node is composed from its Node::local, bit for bit.
    const std::int32_t shear = set->model().find_node("Shear");
    EXPECT_EQ(compose(*set, blend({bi(a, 0.3f), bi(a, 0.7f)})).locals[shear], set->model().nodes[shear].local);
    EXPECT_LT(det3(ref.worlds[set->model().find_node("Mirror")]), 0.f);
  }
}

// Two inputs (a crossfade's or a replace layer's blend): a component both hold bit
// for bit comes out bit for bit, at any weights; the others are the weighted sum.
TEST(Blend, TwoInputsKeepSharedComponentsExactly) {
  auto set = blend_set();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> weight(0.01f, 5.f);
  for (double t : {0.0, 0.5, 1.5}) {
    const auto a = sample(*set, 0, t);
    for (int k = 0; k < 20; ++k) {
      const float wa = weight(rng), wb = weight(rng);
      const auto self = blend({bi(a, wa), bi(a, wb)});
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_bits(self[i], a[i])) << "node " << i;
      const auto b = sample(*set, 1, t);
      auto mixed = a;  // b's translations, a's rotations, scales and axes
      for (std::size_t i = 0; i < a.size(); ++i) mixed[i].translation = b[i].translation;
      const auto out = blend({bi(a, wa), bi(mixed, wb)});
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(out[i].rotation, a[i].rotation);
        EXPECT_EQ(out[i].scale, a[i].scale);
        EXPECT_EQ(out[i].scale_axis, a[i].scale_axis);
        const Vec3 expect = (wa * a[i].translation + wb * b[i].translation) / (wa + wb);
        EXPECT_NEAR(glm::distance(out[i].translation, expect), 0.f, kRounding * (1.f + glm::length(expect)));
      }
    }
  }
}

TEST(Blend, WeightsAreScaleInvariantAndNormalised) {
  auto set = blend_set();
  const auto a = sample(*set, 0, 0.9), b = sample(*set, 1, 0.4);
  const Composed x = compose(*set, blend({bi(a, 0.3f), bi(b, 0.7f)}));
  const Composed y = compose(*set, blend({bi(a, 3.f), bi(b, 7.f)}));
  for (std::size_t i = 0; i < a.size(); ++i) expect_mat_near(x.worlds[i], y.worlds[i], kRounding);
  // A halfway blend of translations is their midpoint; of rotations the short-arc nlerp.
  const auto half = blend({bi(a, 1.f), bi(b, 1.f)});
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(glm::distance(half[i].translation, 0.5f * (a[i].translation + b[i].translation)), 0.f, 1e-5f);
    const Quat qb = glm::dot(a[i].rotation, b[i].rotation) < 0.f ? -b[i].rotation : b[i].rotation;
    const Quat mid = glm::normalize(a[i].rotation + qb);
    EXPECT_NEAR(std::abs(glm::dot(half[i].rotation, mid)), 1.f, 1e-6f);
  }
}

TEST(Blend, ValidateRejectsMismatchedInputs) {
  auto set = blend_set();
  const auto a = sample(*set, 0, 0.0);
  std::vector<NodeTransform> out(a.size()), short_out(a.size() - 1);
  std::vector<float> short_weights(2);
  const BlendInput ok[] = {bi(a, 1.f)};
  const BlendInput bad_weights[] = {bi(a, 1.f, short_weights)};
  EXPECT_FALSE((BlendJob{std::span<const BlendInput>(), out}.Run()));
  EXPECT_FALSE((BlendJob{ok, short_out}.Run()));
  EXPECT_FALSE((BlendJob{bad_weights, out}.Run()));
  std::vector<NodeTransform> base = a;
  EXPECT_FALSE((LayerJob{base, short_out, 1.f, {}, {}}.Run()));
  EXPECT_FALSE((LayerJob{base, a, 1.f, short_weights, {}}.Run()));
  EXPECT_FALSE((ComposeJob{&set->model(), {}, a, std::span<Mat4>(), std::span<Mat4>()}.Run()));
}

TEST(Layer, NodesOutsideTheMaskKeepTheBaseExactly) {
  auto set = blend_set();
  const Scene& m = set->model();
  const std::int32_t arm = m.find_node("Arm");
  const std::int32_t include[] = {m.find_node("Spine")}, exclude[] = {arm};
  const std::vector<float> mask = mask_weights(m, include, exclude);
  EXPECT_EQ(mask, (std::vector<float>{0, 1, 0, 0, 1, 1, 1}));
  const auto base = sample(*set, 0, 1.1), layer = sample(*set, 1, 0.3);
  for (float w : {0.35f, 1.f}) {
    auto out = base;
    ASSERT_TRUE((LayerJob{out, layer, w, mask, {}}.Run()));
    const Composed got = compose(*set, out), ref = compose(*set, base);
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (mask[i] == 0.f) {
        EXPECT_TRUE(same_bits(out[i], base[i])) << i;
        EXPECT_EQ(got.locals[i], ref.locals[i]) << i;
      } else if (w == 1.f) {
        EXPECT_TRUE(same_bits(out[i], layer[i])) << i;
      }
    }
  }
  // Weight 0 changes nothing at all.
  auto out = base;
  ASSERT_TRUE((LayerJob{out, layer, 0.f, mask, {}}.Run()));
  for (std::size_t i = 0; i < mask.size(); ++i) EXPECT_TRUE(same_bits(out[i], base[i]));
}

TEST(Layer, AdditiveIsRelativeToTheFirstFrame) {
  auto set = blend_set();
  const auto base = sample(*set, 0, 0.8), layer = sample(*set, 1, 1.4);
  const std::span<const NodeTransform> ref = set->first_frame(1);
  // The layer at its own first frame adds nothing.
  auto same = base;
  ASSERT_TRUE((LayerJob{same, ref, 1.f, {}, ref}.Run()));
  const Composed a = compose(*set, same), b = compose(*set, base);
  for (std::size_t i = 0; i < base.size(); ++i) expect_mat_near(a.worlds[i], b.worlds[i], kRounding);
  // Added onto its own first frame at weight 1 it reproduces the layer.
  std::vector<NodeTransform> onto(ref.begin(), ref.end());
  ASSERT_TRUE((LayerJob{onto, layer, 1.f, {}, ref}.Run()));
  const Composed c = compose(*set, onto), d = compose(*set, layer);
  for (std::size_t i = 0; i < base.size(); ++i) expect_mat_near(c.worlds[i], d.worlds[i], 1e-4f);
  // Half the weight: half the translation offset.
  auto half = base;
  ASSERT_TRUE((LayerJob{half, layer, 0.5f, {}, ref}.Run()));
  EXPECT_NEAR(glm::distance(half[0].translation, base[0].translation + 0.5f * (layer[0].translation - ref[0].translation)),
              0.f, 1e-5f);
}

TEST(Layer, MaskWeightsOfBadIndicesAndCycles) {
  Scene s = test_scenes::blend_scene();
  s.nodes[0].parent = 3;  // a cycle Root → Hand → Arm → Spine → Root
  const std::int32_t include[] = {1, 99, -4};
  const std::vector<float> w = mask_weights(s, include);
  EXPECT_EQ(w[1], 1.f);
  EXPECT_EQ(w.size(), s.nodes.size());
}

// tiny_4anim.x: two clips crossfaded halfway equal neither, and a clip blended
// with itself equals it, over the whole skinned skeleton.
TEST(BlendCorpus, Tiny4AnimSelfBlend) {
  Scene s;
  Diagnostics d;
  ASSERT_TRUE(load_model_file(test::corpus("directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x"), {}, s, d));
  auto set = ClipSet::from_scene(std::make_shared<const Scene>(std::move(s)));
  ASSERT_GE(set->clips().size(), 2u);
  const auto a = sample(*set, 0, 0.4 * set->clips()[0].duration_s());
  const auto b = sample(*set, 1, 0.2 * set->clips()[1].duration_s());
  const Composed ref = compose(*set, a);
  const Composed self = compose(*set, blend({bi(a, 0.25f), bi(a, 0.75f)}));
  const Composed mixed = compose(*set, blend({bi(a, 0.5f), bi(b, 0.5f)}));
  float differs = 0.f;
  for (std::size_t i = 0; i < a.size(); ++i) {
    expect_mat_near(self.worlds[i], ref.worlds[i], 1e-3f);  // tiny's units are ~100s
    differs = std::max(differs, glm::distance(Vec3(mixed.worlds[i][3]), Vec3(ref.worlds[i][3])));
  }
  EXPECT_GT(differs, 1.f);
}

}  // namespace
}  // namespace asekit::anim
