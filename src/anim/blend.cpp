#include "asekit/anim/blend.h"

#include <algorithm>
#include <cmath>

#include "blend_eval.h"

namespace asekit::anim {

namespace {

using detail::aligned;
using detail::mix2;
using detail::normalized_or;
using detail::usable;

// Accumulates weighted components; the rotations aligned to the first one added.
struct Accumulator {
  Vec3 translation{0.f}, scale{0.f};
  Quat rotation{0.f, 0.f, 0.f, 0.f}, scale_axis{0.f, 0.f, 0.f, 0.f};
  Quat first_rotation{1.f, 0.f, 0.f, 0.f}, first_axis{1.f, 0.f, 0.f, 0.f};
  float total = 0.f;
  int count = 0;
  bool animated = false;
  const NodeTransform* only = nullptr;

  void add(const NodeTransform& x, float w) {
    if (count == 0) first_rotation = x.rotation, first_axis = x.scale_axis, only = &x;
    ++count;
    total += w;
    translation += w * x.translation;
    scale += w * x.scale;
    rotation += w * aligned(x.rotation, first_rotation);
    scale_axis += w * aligned(x.scale_axis, first_axis);
    animated = animated || x.animated;
  }

  NodeTransform result() const {
    if (count == 1) return *only;
    const float inv = 1.f / total;
    return NodeTransform{translation * inv, normalized_or(rotation, first_rotation), scale * inv,
                         normalized_or(scale_axis, first_axis), animated};
  }
};

// base · nlerp(1, ref⁻¹ · q, w): the rotation from ref to q (Max: R = R_ref · D), weighted.
Quat add_rotation(const Quat& base, const Quat& ref, const Quat& q, float w) {
  const Quat id(1.f, 0.f, 0.f, 0.f);
  const Quat delta = aligned(glm::conjugate(ref) * q, id);
  return normalized_or(base * normalized_or((1.f - w) * id + w * delta, id), base);
}

}  // namespace

bool BlendJob::Validate() const {
  if (inputs.empty()) return false;
  const std::size_t n = output.size();
  return std::all_of(inputs.begin(), inputs.end(), [n](const BlendInput& in) {
    return in.pose.size() == n && (in.node_weights.empty() || in.node_weights.size() == n);
  });
}

bool BlendJob::Run() const {
  if (!Validate()) return false;
  // Two inputs with uniform weights (a crossfade): the same result without the general loop.
  if (inputs.size() == 2 && inputs[0].node_weights.empty() && inputs[1].node_weights.empty()) {
    const float wa = usable(inputs[0].weight), wb = usable(inputs[1].weight);
    const NodeTransform* a = inputs[0].pose.data();
    const NodeTransform* b = inputs[1].pose.data();
    const detail::Mix m = detail::Mix::of(wa, wb);
    for (std::size_t i = 0; i < output.size(); ++i)
      detail::blend2(output[i], a[i], b[i], wa, wb, m);
    return true;
  }
  for (std::size_t i = 0; i < output.size(); ++i) {
    Accumulator acc;
    for (const BlendInput& in : inputs) {
      const float w = usable(in.weight) * (in.node_weights.empty() ? 1.f : usable(in.node_weights[i]));
      if (w > 0.f) acc.add(in.pose[i], w);
    }
    output[i] = acc.count == 0 ? inputs.front().pose[i] : acc.result();
  }
  return true;
}

bool LayerJob::Validate() const {
  const std::size_t n = base.size();
  return layer.size() == n && (mask.empty() || mask.size() == n) && (reference.empty() || reference.size() == n);
}

bool LayerJob::Run() const {
  if (!Validate()) return false;
  const float lw = usable(weight);
  for (std::size_t i = 0; i < base.size(); ++i) {
    const float w = lw * (mask.empty() ? 1.f : usable(mask[i]));
    if (w <= 0.f) continue;
    const NodeTransform& x = layer[i];
    NodeTransform& b = base[i];
    if (reference.empty()) {
      if (w >= 1.f) {
        b = x;
      } else {
        mix2(b, b, x, detail::Mix::of(1.f - w, w));
      }
      continue;
    }
    if (!x.animated) continue;
    const NodeTransform& r = reference[i];
    b.translation += w * (x.translation - r.translation);
    b.rotation = add_rotation(b.rotation, r.rotation, x.rotation, w);
    b.scale_axis = add_rotation(b.scale_axis, r.scale_axis, x.scale_axis, w);
    Vec3 ratio(1.f);
    for (int k = 0; k < 3; ++k)
      if (std::abs(r.scale[k]) > 1e-12f) ratio[k] = x.scale[k] / r.scale[k];
    b.scale *= glm::mix(Vec3(1.f), ratio, w);
    b.animated = true;
  }
  return true;
}

std::vector<float> mask_weights(const Scene& model, std::span<const std::int32_t> include,
                                std::span<const std::int32_t> exclude) {
  const std::size_t n = model.nodes.size();
  std::vector<float> w(n, 0.f);
  // 1 = an include root, 2 = an exclude root; a node is in when an ancestor (or itself) is
  // an include root and none is an exclude root.
  std::vector<std::uint8_t> mark(n, 0);
  for (const std::int32_t i : include)
    if (i >= 0 && static_cast<std::size_t>(i) < n) mark[i] = std::max<std::uint8_t>(mark[i], 1);
  for (const std::int32_t i : exclude)
    if (i >= 0 && static_cast<std::size_t>(i) < n) mark[i] = 2;
  for (std::size_t i = 0; i < n; ++i) {
    bool in = false, out = false;
    std::size_t steps = 0;
    for (std::int32_t a = static_cast<std::int32_t>(i); a >= 0 && static_cast<std::size_t>(a) < n && steps <= n;
         a = model.nodes[a].parent, ++steps) {
      in = in || mark[a] == 1;
      out = out || mark[a] == 2;
    }
    w[i] = in && !out ? 1.f : 0.f;
  }
  return w;
}

float smoothstep01(double u) {
  const double x = std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 1.0;
  return static_cast<float>(x * x * (3.0 - 2.0 * x));
}

}  // namespace asekit::anim
