#include "asekit/anim/pose.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "pose_eval.h"

namespace asekit::anim {

namespace {

using Source = PoseBindings::Source;
using detail::axes_map;
using detail::AxesMap;
using detail::compose_cols_world;
using detail::compose_srt_world;
using detail::compose_world;
using detail::is_affine;
using detail::set_world;

// All keys bitwise equal, so sampled / linear / step interpolation returns that key.
template <class T>
bool all_equal(const std::vector<T>& values) {
  return std::all_of(values.begin(), values.end(), [&](const T& v) { return v == values.front(); });
}

template <class Track, class Value>
Source plan_component(const Track& tr, const Value& rest, Value& fixed) {
  if (tr.empty()) {
    fixed = rest;
    return Source::kFixed;
  }
  const bool simple = tr.interp == Interp::kSampled || tr.interp == Interp::kLinear || tr.interp == Interp::kStep;
  if (tr.values.size() == 1 || (simple && all_equal(tr.values))) {
    fixed = tr.values.front();
    return Source::kFixed;
  }
  return tr.interp == Interp::kSampled || tr.interp == Interp::kLinear ? Source::kInterpolated : Source::kGeneral;
}

}  // namespace

std::vector<TransformParts> rest_parts(const Scene& model) {
  const std::size_t n = model.nodes.size();
  std::vector<TransformParts> rest(n);
  std::vector<char> done(n, 0);
  for (const Clip& clip : model.animation.clips) {
    for (const NodeTracks& nt : clip.tracks) {
      if (nt.node < 0 || static_cast<std::size_t>(nt.node) >= n || done[nt.node]) continue;
      TransformParts& r = rest[nt.node];
      r.position = nt.rest_position, r.rotation = nt.rest_rotation, r.scale = nt.rest_scale;
      r.scale_axis = nt.rest_scale_axis, r.residual = 0.f;
      done[nt.node] = 1;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!done[i]) rest[i] = decompose(to_max_matrix(model.axes, model.nodes[i].local));
  return rest;
}

PoseBindings PoseBindings::build(const Scene& scene, const Clip* clip) { return build_impl(scene, clip, {}, {}, false); }

PoseBindings PoseBindings::build(const Scene& model, const Clip* clip, std::span<const std::int32_t> node_map,
                                 std::span<const TransformParts> model_rest) {
  std::vector<TransformParts> computed;
  if (model_rest.size() < model.nodes.size()) {
    computed = rest_parts(model);
    model_rest = computed;
  }
  return build_impl(model, clip, node_map, model_rest, true);
}

PoseBindings PoseBindings::build_impl(const Scene& scene, const Clip* clip, std::span<const std::int32_t> node_map,
                                      std::span<const TransformParts> model_rest, bool mapped) {
  PoseBindings b;
  const std::size_t n = scene.nodes.size();
  b.track_of_node_.assign(n, -1);
  if (clip) {
    for (std::size_t i = 0; i < clip->tracks.size(); ++i) {
      std::int32_t node = clip->tracks[i].node;
      if (mapped) node = node >= 0 && static_cast<std::size_t>(node) < node_map.size() ? node_map[node] : -1;
      if (node >= 0 && static_cast<std::size_t>(node) < n) b.track_of_node_[node] = static_cast<std::int32_t>(i);
    }
    b.cache_size_ = 4 * clip->tracks.size();
  }
  // Scene::order must list every node once with parents first; fall back to
  // file order (which ASE guarantees parents-first) if it does not.
  bool usable = scene.order.size() == n;
  std::vector<char> seen(n, 0);
  for (std::size_t k = 0; usable && k < n; ++k) {
    const std::int32_t i = scene.order[k];
    if (i < 0 || static_cast<std::size_t>(i) >= n || seen[i]) {
      usable = false;
      break;
    }
    const std::int32_t p = scene.nodes[i].parent;
    if (p >= 0 && (static_cast<std::size_t>(p) >= n || !seen[p])) usable = false;
    seen[i] = 1;
  }
  if (usable) {
    b.order_ = scene.order;
  } else {
    b.order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) b.order_[i] = static_cast<std::int32_t>(i);
  }

  // The evaluation plan. A node whose world depends on no track gets it
  // computed here, with the same arithmetic Run() would use.
  std::vector<Mat4> worlds(n);
  std::vector<char> fixed(n, 0);
  b.steps_.reserve(n);
  for (const std::int32_t i : b.order_) {
    const Node& node = scene.nodes[i];
    Step step;
    step.node = i;
    const std::int32_t p = node.parent;
    step.parent = p >= 0 && static_cast<std::size_t>(p) < n ? p : -1;
    // A node that is its own parent (bad input) must not take the in-place
    // affine product: its world is both an operand and the result.
    const bool self_parent = step.parent == i;
    const std::int32_t track = b.track_of_node_[i];
    if (track >= 0) {
      const NodeTracks& nt = clip->tracks[track];
      TrackPlan plan;
      plan.track = track;
      plan.node = i;
      TransformParts rest;
      if (mapped) {
        rest = model_rest[i];
      } else {
        rest.position = nt.rest_position, rest.rotation = nt.rest_rotation, rest.scale = nt.rest_scale;
        rest.scale_axis = nt.rest_scale_axis;
      }
      plan.position = plan_component(nt.position, rest.position, plan.fixed_position);
      plan.rotation = plan_component(nt.rotation, rest.rotation, plan.fixed_rotation);
      plan.scale = plan_component(nt.scale, rest.scale, plan.fixed_scale);
      plan.scale_axis = plan_component(nt.scale_axis, rest.scale_axis, plan.fixed_scale_axis);
      if (plan.scale == Source::kFixed && plan.scale_axis == Source::kFixed) {
        // In the scene's axes, as Run() converts the components before composing.
        const AxesMap* convert = axes_map(scene.axes);
        const Vec3 s = convert ? convert->scale(plan.fixed_scale) : plan.fixed_scale;
        const Quat sa = convert ? convert->rotation(plan.fixed_scale_axis) : plan.fixed_scale_axis;
        plan.fixed_stretch = detail::has_scale_axis(sa);
        if (plan.fixed_stretch) plan.stretch = detail::stretch_matrix(s, sa);
        plan.scene_scale = s;
        plan.simple = plan.position != Source::kGeneral && plan.rotation != Source::kGeneral;
      }
      step.plan = static_cast<std::int32_t>(b.plans_.size());
      step.affine_local = !self_parent;  // S·R·T; axis conversion keeps the last column
      b.plans_.push_back(plan);
    } else {
      step.affine_local = !self_parent && is_affine(node.local);
      if (step.parent < 0 || fixed[step.parent]) {
        if (step.parent < 0) {
          worlds[i] = node.local;
        } else {
          compose_world(worlds[step.parent], node.local, step.affine_local, worlds[i]);
        }
        fixed[i] = 1;
        step.fixed_world = static_cast<std::int32_t>(b.fixed_worlds_.size());
        b.fixed_worlds_.push_back(worlds[i]);
      }
    }
    b.steps_.push_back(step);
    if (step.plan < 0) b.untracked_.push_back(i);
  }
  b.sample_order_.resize(b.plans_.size());
  for (std::size_t k = 0; k < b.plans_.size(); ++k) b.sample_order_[k] = static_cast<std::int32_t>(k);
  const auto kind = [&](std::int32_t k) {
    const TrackPlan& p = b.plans_[static_cast<std::size_t>(k)];
    return std::tuple(!p.simple, p.position, p.rotation);
  };
  std::stable_sort(b.sample_order_.begin(), b.sample_order_.end(),
                   [&](std::int32_t x, std::int32_t y) { return kind(x) < kind(y); });
  return b;
}

bool PoseJob::Validate() const {
  if (!scene || !bindings) return false;
  const std::size_t n = scene->nodes.size();
  if (bindings->node_count() != n || locals.size() < n || worlds.size() < n) return false;
  if (!cache.empty() && cache.size() < bindings->cache_size()) return false;
  if (bindings->cache_size() > 0 && (!clip || clip->tracks.size() * 4 != bindings->cache_size())) return false;
  return std::isfinite(time_s);
}

bool PoseJob::Run() const {
  if (!Validate()) return false;
  const auto& nodes = scene->nodes;
  const AxesMap* convert = axes_map(scene->axes);
  const auto t = static_cast<float>(time_s);
  std::uint32_t* hints = cache.empty() ? nullptr : cache.data();
  const Mat4* fixed_worlds = bindings->fixed_worlds_.data();
  const PoseBindings::TrackPlan* plans = bindings->plans_.data();
  for (const PoseBindings::Step& step : bindings->steps_) {
    const std::int32_t i = step.node;
    if (step.fixed_world >= 0) {
      locals[i] = nodes[i].local;
      worlds[i] = fixed_worlds[step.fixed_world];
      continue;
    }
    const Mat4* parent = step.parent >= 0 ? &worlds[step.parent] : nullptr;
    if (step.plan < 0) {
      locals[i] = nodes[i].local;
      set_world(parent, locals[i], step.affine_local, worlds[i]);
      continue;
    }
    const PoseBindings::TrackPlan& plan = plans[step.plan];
    const NodeTracks& nt = clip->tracks[plan.track];
    std::uint32_t* h = hints ? hints + 4 * static_cast<std::size_t>(plan.track) : nullptr;
    const NodeTransform x = detail::sample_parts(plan, nt, t, h);
    Vec3 p = x.translation, s = x.scale;
    Quat r = x.rotation, sa = x.scale_axis;
    if (convert) p = convert->point(p), r = convert->rotation(r), s = convert->scale(s), sa = convert->rotation(sa);
    if (detail::has_scale_axis(sa) && !step.affine_local) {  // its own parent (bad input)
      locals[i] = compose_local(p, r, s, sa);
      set_world(parent, locals[i], false, worlds[i]);
    } else if (detail::has_scale_axis(sa)) {
      const detail::Cols a = detail::stretched_cols(r, plan.fixed_stretch ? plan.stretch : detail::stretch_matrix(s, sa));
      compose_cols_world(a, p, parent, locals[i], worlds[i]);
    } else if (!step.affine_local) {  // its own parent (bad input): the product needs a temporary
      locals[i] = detail::compose_srt(p, r, s);
      set_world(parent, locals[i], false, worlds[i]);
    } else {
      compose_srt_world(p, r, s, parent, locals[i], worlds[i]);
    }
  }
  return true;
}

bool LocalPoseJob::Validate() const {
  if (!scene || !bindings) return false;
  const std::size_t n = scene->nodes.size();
  if (bindings->node_count() != n || output.size() < n || rest.size() < n) return false;
  if (!cache.empty() && cache.size() < bindings->cache_size()) return false;
  if (bindings->cache_size() > 0 && (!clip || clip->tracks.size() * 4 != bindings->cache_size())) return false;
  return std::isfinite(time_s);
}

bool LocalPoseJob::Run() const {
  if (!Validate()) return false;
  for (const std::int32_t i : bindings->untracked_) detail::set_rest(output[i], rest[i]);
  if (!bindings->plans_.empty())
    detail::sample_plans(*bindings, *clip, static_cast<float>(time_s), cache.empty() ? nullptr : cache.data(),
                         output.data(), -1, [](const Vec3& p) { return p; });
  return true;
}

bool ComposeJob::Validate() const {
  if (!scene) return false;
  const std::size_t n = scene->nodes.size();
  if (order.size() != n || pose.size() < n || locals.size() < n || worlds.size() < n) return false;
  return std::all_of(order.begin(), order.end(),
                     [n](std::int32_t i) { return i >= 0 && static_cast<std::size_t>(i) < n; });
}

bool ComposeJob::Run() const {
  if (!Validate()) return false;
  const auto& nodes = scene->nodes;
  const std::size_t n = nodes.size();
  const AxesMap* convert = axes_map(scene->axes);
  for (const std::int32_t i : order) {
    const std::int32_t p = nodes[i].parent;
    const bool self_parent = p == i;
    const Mat4* parent = p >= 0 && static_cast<std::size_t>(p) < n && !self_parent ? &worlds[p] : nullptr;
    const NodeTransform& x = pose[i];
    if (!x.animated) {
      locals[i] = nodes[i].local;
      set_world(parent, locals[i], is_affine(locals[i]), worlds[i]);
      continue;
    }
    Vec3 tr = x.translation, s = x.scale;
    Quat r = x.rotation, sa = x.scale_axis;
    if (convert) tr = convert->point(tr), r = convert->rotation(r), s = convert->scale(s), sa = convert->rotation(sa);
    if (detail::has_scale_axis(sa)) {
      compose_cols_world(detail::stretched_cols(r, detail::stretch_matrix(s, sa)), tr, parent, locals[i], worlds[i]);
    } else {
      compose_srt_world(tr, r, s, parent, locals[i], worlds[i]);
    }
  }
  return true;
}

namespace {
// The shortest rotation taking unit vector a to unit vector b (column-vector sense).
Quat rotation_between(const Vec3& a, const Vec3& b) {
  const float d = glm::dot(a, b);
  if (d < -1.f + 1e-6f) {
    Vec3 axis = glm::cross(Vec3(1.f, 0.f, 0.f), a);
    if (glm::length(axis) < 1e-3f) axis = glm::cross(Vec3(0.f, 1.f, 0.f), a);
    axis = glm::normalize(axis);
    return Quat(0.f, axis.x, axis.y, axis.z);
  }
  const Vec3 c = glm::cross(a, b);
  return glm::normalize(Quat(1.f + d, c.x, c.y, c.z));
}
}  // namespace

Vec3 view_direction(const Mat4& node_world, Axes axes) {
  const Vec3 local_view = convert_point(axes, Vec3(0.f, 0.f, -1.f));
  const Vec3 d = transform_dir(node_world, local_view);
  const float len = glm::length(d);
  return len > 0.f ? d / len : d;
}

Mat4 look_at_target(const Mat4& node_world, const Mat4& target_world, Axes axes) {
  const Vec3 from = view_direction(node_world, axes);
  Vec3 to = Vec3(target_world[3]) - Vec3(node_world[3]);
  const float len = glm::length(to);
  if (!(len > 1e-12f) || !(glm::length(from) > 0.5f)) return node_world;
  to /= len;
  // Rotating the axis images (glm columns 0..2) turns the node without moving it.
  const glm::mat3 r = glm::mat3_cast(rotation_between(from, to));
  Mat4 out = node_world;
  for (int i = 0; i < 3; ++i) out[i] = Vec4(r * Vec3(node_world[i]), 0.f);
  return out;
}

}  // namespace asekit::anim
