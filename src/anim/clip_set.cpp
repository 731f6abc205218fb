#include "asekit/anim/clip_set.h"

#include <algorithm>
#include <cmath>

#include "asekit/core/axes.h"
#include "blend_eval.h"
#include "pose_eval.h"

namespace asekit::anim {

namespace {

bool in_range(std::int32_t i, std::size_t n) { return i >= 0 && static_cast<std::size_t>(i) < n; }

// Depth of node i (0 for a root); parent cycles (bad input) stop after n steps.
std::size_t depth_of(const Scene& scene, std::int32_t i) {
  const std::size_t n = scene.nodes.size();
  std::size_t d = 0;
  for (std::int32_t p = scene.nodes[i].parent; in_range(p, n) && d < n; p = scene.nodes[p].parent) ++d;
  return d;
}

bool is_descendant(const Scene& scene, std::int32_t node, std::int32_t ancestor) {
  const std::size_t n = scene.nodes.size();
  std::size_t steps = 0;
  for (std::int32_t i = node; in_range(i, n) && steps <= n; i = scene.nodes[i].parent, ++steps)
    if (i == ancestor) return true;
  return false;
}

// The topmost animated node with an animated descendant, else the topmost animated node.
std::int32_t topmost_animated(const Scene& scene, const std::vector<char>& animated) {
  const std::size_t n = scene.nodes.size();
  std::vector<char> has_child(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!animated[i]) continue;
    std::size_t steps = 0;
    for (std::int32_t p = scene.nodes[i].parent; in_range(p, n) && steps < n; p = scene.nodes[p].parent, ++steps)
      if (animated[p]) has_child[p] = 1;
  }
  std::int32_t best = -1, best_any = -1;
  std::size_t best_depth = n + 1, best_any_depth = n + 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (!animated[i]) continue;
    const std::size_t d = depth_of(scene, static_cast<std::int32_t>(i));
    if (d < best_any_depth) best_any = static_cast<std::int32_t>(i), best_any_depth = d;
    if (has_child[i] && d < best_depth) best = static_cast<std::int32_t>(i), best_depth = d;
  }
  return best >= 0 ? best : best_any;
}

bool is_identity_map(const std::vector<std::int32_t>& map, std::size_t n) {
  if (map.empty()) return true;
  if (map.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (map[i] != static_cast<std::int32_t>(i)) return false;
  return true;
}

void sanitize(ClipView& v) {
  if (!std::isfinite(v.start_s)) v.start_s = 0.0;
  if (!std::isfinite(v.end_s) || v.end_s < v.start_s) v.end_s = v.start_s;
  if (!std::isfinite(v.speed) || v.speed < 0.0) v.speed = 1.0;
  const double d = v.duration_s();
  for (double& t : v.event_times_s) t = std::isfinite(t) ? std::clamp(t, 0.0, d) : 0.0;
  std::stable_sort(v.event_times_s.begin(), v.event_times_s.end());
}

}  // namespace

double ClipView::duration_s() const { return std::max(0.0, end_s - start_s); }

double ClipView::source_time_s(double clip_time_s) const {
  return start_s + std::clamp(clip_time_s, 0.0, duration_s());
}

std::vector<std::int32_t> ClipSet::map_nodes_by_name(const Scene& model, const Scene& source) {
  std::vector<std::int32_t> map(source.nodes.size(), -1);
  for (std::size_t i = 0; i < source.nodes.size(); ++i) map[i] = model.find_node(source.nodes[i].name);
  for (std::int32_t& m : map)
    if (!in_range(m, model.nodes.size())) m = -1;
  return map;
}

std::int32_t ClipSet::default_root_node(const Scene& model, const Clip* clip) {
  std::vector<char> animated(model.nodes.size(), 0);
  if (clip)
    for (const NodeTracks& nt : clip->tracks)
      if (in_range(nt.node, animated.size())) animated[nt.node] = 1;
  return topmost_animated(model, animated);
}

std::shared_ptr<const ClipSet> ClipSet::from_scene(std::shared_ptr<const Scene> model) {
  if (!model) return nullptr;
  std::vector<ClipView> views;
  const auto& clips = model->animation.clips;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    ClipView v;
    v.name = clips[i].name;
    v.source = 0;
    v.source_clip = static_cast<std::int32_t>(i);
    v.start_s = clips[i].start_s;
    v.end_s = clips[i].end_s;
    v.loop = clips[i].loop;
    v.speed = clips[i].speed;
    for (const ClipEvent& e : clips[i].events) v.event_times_s.push_back(e.time_s);
    views.push_back(std::move(v));
  }
  if (views.empty()) {
    ClipView rest;
    rest.name = "rest";
    views.push_back(std::move(rest));
  }
  std::vector<Source> sources;
  sources.push_back(Source{model, {}});
  return create(std::move(model), std::move(sources), std::move(views), -1);
}

std::shared_ptr<const ClipSet> ClipSet::create(std::shared_ptr<const Scene> model, std::vector<Source> sources,
                                               std::vector<ClipView> clips, std::int32_t root_node) {
  if (!model) return nullptr;
  std::shared_ptr<ClipSet> set(new ClipSet());
  set->model_ = std::move(model);
  set->sources_ = std::move(sources);
  set->views_ = std::move(clips);
  const Scene& m = *set->model_;
  const std::size_t n = m.nodes.size();
  set->model_rest_ = rest_parts(m);
  set->up_ = convert_point(m.axes, Vec3(0.f, 0.f, 1.f));
  set->unbound_.assign(set->sources_.size(), 0);
  std::vector<std::vector<char>> counted(set->sources_.size());

  set->bound_.resize(set->views_.size());
  for (std::size_t c = 0; c < set->views_.size(); ++c) {
    ClipView& v = set->views_[c];
    sanitize(v);
    Bound& b = set->bound_[c];
    const Source* src = in_range(v.source, set->sources_.size()) ? &set->sources_[v.source] : nullptr;
    if (src && src->scene && in_range(v.source_clip, src->scene->animation.clips.size()))
      b.clip = &src->scene->animation.clips[v.source_clip];
    if (!b.clip) {
      b.bindings = PoseBindings::build(m, nullptr);
      continue;
    }
    const Scene& s = *src->scene;
    if (src->scene.get() == &m && is_identity_map(src->node_map, n)) {
      b.bindings = PoseBindings::build(m, b.clip);
    } else {
      b.bindings = PoseBindings::build(m, b.clip, src->node_map, set->model_rest_);
    }
    // Unbound tracks, each source clip counted once.
    auto& seen = counted[v.source];
    seen.resize(s.animation.clips.size(), 0);
    if (!seen[v.source_clip]) {
      seen[v.source_clip] = 1;
      const bool identity = src->scene.get() == &m && src->node_map.empty();
      for (const NodeTracks& nt : b.clip->tracks) {
        const std::int32_t to = identity ? nt.node
                                         : (in_range(nt.node, src->node_map.size()) ? src->node_map[nt.node] : -1);
        if (!in_range(to, n)) ++set->unbound_[v.source];
      }
    }
  }

  if (!in_range(root_node, n)) {
    root_node = -1;
    for (std::size_t c = 0; c < set->bound_.size() && root_node < 0; ++c) {
      if (!set->bound_[c].clip) continue;
      std::vector<char> animated(n, 0);
      for (std::size_t i = 0; i < n; ++i) animated[i] = set->bound_[c].bindings.track_of_node(i) >= 0;
      root_node = topmost_animated(m, animated);
    }
  }
  set->root_node_ = root_node;
  set->order_ = PoseBindings::build(m, nullptr).order();
  if (root_node >= 0) {
    for (const std::int32_t i : set->order_)
      if (is_descendant(m, i, root_node)) set->root_subtree_.push_back(i);
    const std::int32_t parent = m.nodes[root_node].parent;
    if (in_range(parent, n) && parent != root_node && std::abs(det3(m.nodes[parent].world)) > 1e-12f)
      set->root_bind_ = m.nodes[parent].world;
  }
  // The root's translation at each clip's first frame, and that frame's pose.
  std::vector<Mat4> locals(n), worlds(n);
  for (std::size_t c = 0; c < set->bound_.size(); ++c) {
    Bound& b = set->bound_[c];
    const double t0 = set->views_[c].source_time_s(0.0);
    b.first_frame.resize(n);
    LocalPoseJob local{&m, b.clip, &b.bindings, t0, {}, set->model_rest_, b.first_frame};
    local.Run();
    if (root_node < 0) continue;
    PoseJob job{&m, b.clip, &b.bindings, t0, {}, locals, worlds};
    if (job.Run()) b.root_start = Vec3(locals[root_node][3]);
    b.root_start_max = b.first_frame[root_node].translation;
  }
  return set;
}

std::int32_t ClipSet::find_clip(std::string_view name) const {
  for (std::size_t i = 0; i < views_.size(); ++i)
    if (views_[i].name == name) return static_cast<std::int32_t>(i);
  return -1;
}

std::size_t ClipSet::unbound_tracks(std::size_t source) const {
  return source < unbound_.size() ? unbound_[source] : 0;
}

std::size_t ClipSet::cache_size(std::size_t clip) const {
  return clip < bound_.size() ? bound_[clip].bindings.cache_size() : 0;
}

bool ClipSet::sample(std::size_t clip, double clip_time_s, std::span<Mat4> locals, std::span<Mat4> worlds,
                     std::span<std::uint32_t> cache) const {
  if (clip >= bound_.size() || !std::isfinite(clip_time_s)) return false;
  const Bound& b = bound_[clip];
  const PoseJob job{model_.get(), b.clip, &b.bindings, views_[clip].source_time_s(clip_time_s), cache, locals, worlds};
  if (!job.Run()) return false;
  apply_root_motion(clip, locals, worlds);
  return true;
}

bool ClipSet::sample_local(std::size_t clip, double clip_time_s, std::span<NodeTransform> out,
                           std::span<std::uint32_t> cache) const {
  if (clip >= bound_.size() || !std::isfinite(clip_time_s)) return false;
  const Bound& b = bound_[clip];
  const LocalPoseJob job{model_.get(), b.clip, &b.bindings, views_[clip].source_time_s(clip_time_s),
                         cache, model_rest_, out};
  if (!job.Run()) return false;
  apply_root_motion(clip, out);
  return true;
}

// The translation that cancels the root's ground-plane motion, in the root's parent
// space: `moved` (the root's local translation minus its first-frame value) seen in
// the parent's bind frame `bind`, its component along `up` removed, mapped back.
static Vec3 in_place_delta(const Mat4& bind, const Vec3& moved_local, const Vec3& up) {
  const Vec3 moved = transform_dir(bind, moved_local);
  const Vec3 ground = moved - glm::dot(moved, up) * up;
  return -transform_dir(glm::inverse(bind), ground);
}

// The root's translation (Max convention) with its ground-plane motion since the
// clip's first frame `start` removed; `bind` is the root's parent's bind world.
static Vec3 in_place_translation(const Scene& model, const Mat4& bind, const Vec3& t, const Vec3& start) {
  return t + in_place_delta(to_max_matrix(model.axes, bind), t - start, Vec3(0.f, 0.f, 1.f));
}

void ClipSet::apply_root_motion(std::size_t clip, std::span<NodeTransform> pose) const {
  if (clip >= views_.size() || views_[clip].root_motion != RootMotion::kInPlace || root_node_ < 0) return;
  if (pose.size() < model_->nodes.size() || !pose[root_node_].animated) return;
  Vec3& t = pose[root_node_].translation;
  t = in_place_translation(*model_, root_bind_, t, bound_[clip].root_start_max);
}

// ComposeJob's local and world of an animated node; `stretch`: the plan's fixed
// stretch of exactly these components (null: made from them).
[[gnu::always_inline]] static inline void compose_node(const NodeTransform& x, const glm::mat3* stretch,
                                                       const detail::AxesMap* convert, const Mat4* parent,
                                                       Mat4& local, Mat4& world) {
  Vec3 tr = x.translation, s = x.scale;
  Quat r = x.rotation, sa = x.scale_axis;
  if (convert) tr = convert->point(tr), r = convert->rotation(r), s = convert->scale(s), sa = convert->rotation(sa);
  if (detail::has_scale_axis(sa)) {
    const detail::Cols a = detail::stretched_cols(r, stretch ? *stretch : detail::stretch_matrix(s, sa));
    detail::compose_cols_world(a, tr, parent, local, world);
  } else {
    detail::compose_srt_world(tr, r, s, parent, local, world);
  }
}

// compose_node for a node whose scale and scale axis are its plan's fixed ones
// (scale_parts_fixed), with the stretch or scene-axes scale the bindings made
// from them: the same bits, fewer operations.
static bool scale_parts_fixed(const PoseBindings::TrackPlan& plan, const NodeTransform& x) {
  using Source = PoseBindings::Source;
  return plan.scale == Source::kFixed && plan.scale_axis == Source::kFixed && x.scale == plan.fixed_scale &&
         x.scale_axis == plan.fixed_scale_axis;
}

[[gnu::always_inline]] static inline void compose_planned(const NodeTransform& x, const PoseBindings::TrackPlan& plan,
                                                          const detail::AxesMap* convert, const Mat4* parent,
                                                          Mat4& local, Mat4& world) {
  const Vec3 p = convert ? convert->point(x.translation) : x.translation;
  const Quat r = convert ? convert->rotation(x.rotation) : x.rotation;
  const detail::Cols a = plan.fixed_stretch ? detail::stretched_cols(r, plan.stretch) : detail::sr_cols(r, plan.scene_scale);
  detail::compose_cols_world(a, p, parent, local, world);
}

// sample_pose's composing pass over `out` as sample_plans left it: ComposeJob's
// arithmetic, with the stretch and scale the bindings made once for the fixed
// components (the worlds of untracked nodes without a tracked ancestor too).
static void compose_sampled(const Scene& model, const PoseBindings& pb, std::span<const TransformParts> rest,
                            std::span<NodeTransform> out, std::span<Mat4> locals, std::span<Mat4> worlds) {
  const detail::AxesMap* convert = detail::axes_map(model.axes);
  const PoseBindings::TrackPlan* plans = pb.plans().data();
  for (const PoseBindings::Step& step : pb.steps()) {
    const std::int32_t i = step.node;
    const Mat4* parent = step.parent >= 0 && step.parent != i ? &worlds[step.parent] : nullptr;
    if (step.plan < 0) {
      detail::set_rest(out[i], rest[i]);
      locals[i] = model.nodes[i].local;
      if (step.fixed_world >= 0) {
        worlds[i] = pb.fixed_worlds()[step.fixed_world];
      } else {
        detail::set_world(parent, locals[i], step.affine_local, worlds[i]);
      }
      continue;
    }
    const PoseBindings::TrackPlan& plan = plans[step.plan];
    if (plan.simple || scale_parts_fixed(plan, out[i])) {
      compose_planned(out[i], plan, convert, parent, locals[i], worlds[i]);
    } else {
      compose_node(out[i], plan.fixed_stretch ? &plan.stretch : nullptr, convert, parent, locals[i], worlds[i]);
    }
  }
}

bool ClipSet::sample_pose(std::size_t clip, double clip_time_s, std::span<NodeTransform> out,
                          std::span<Mat4> locals, std::span<Mat4> worlds, std::span<std::uint32_t> cache) const {
  return sample_compose(clip, clip_time_s, nullptr, 1.f, out, locals, worlds, cache);
}

bool ClipSet::sample_pose_over(std::span<const NodeTransform> under, float weight, std::size_t clip,
                               double clip_time_s, std::span<NodeTransform> out, std::span<Mat4> locals,
                               std::span<Mat4> worlds, std::span<std::uint32_t> cache) const {
  if (under.size() < model_->nodes.size()) return false;
  return sample_compose(clip, clip_time_s, under.data(), weight, out, locals, worlds, cache);
}

// sample_pose(_over): `under` null, or the pose the clip blends over with `weight`.
bool ClipSet::sample_compose(std::size_t clip, double clip_time_s, const NodeTransform* under, float weight,
                             std::span<NodeTransform> out, std::span<Mat4> locals, std::span<Mat4> worlds,
                             std::span<std::uint32_t> cache) const {
  if (clip >= bound_.size() || !std::isfinite(clip_time_s)) return false;
  const Bound& b = bound_[clip];
  const LocalPoseJob check{model_.get(), b.clip, &b.bindings, views_[clip].source_time_s(clip_time_s),
                           cache, model_rest_, out};
  const std::size_t n = model_->nodes.size();
  if (!check.Validate() || locals.size() < n || worlds.size() < n) return false;
  const auto& nodes = model_->nodes;
  const auto t = static_cast<float>(check.time_s);
  const detail::AxesMap* convert = detail::axes_map(model_->axes);
  const std::int32_t in_place_root = views_[clip].root_motion == RootMotion::kInPlace ? root_node_ : -1;
  std::uint32_t* hints = cache.empty() ? nullptr : cache.data();
  const PoseBindings& pb = b.bindings;
  // BlendJob's weights for {under, 1 − weight}, {this clip, weight}.
  const float w_under = detail::usable(1.f - weight), w_clip = detail::usable(weight);
  const detail::Mix mix = detail::Mix::of(w_under, w_clip);
  // Unless `out` is `under`, the clip is sampled into `out` first (sample_plans),
  // then blended and composed node by node.
  const bool presampled = !under || under + n <= out.data() || out.data() + n <= under;
  if (presampled && b.clip)
    detail::sample_plans(pb, *b.clip, t, hints, out.data(), in_place_root, [&](const Vec3& p) {
      return in_place_translation(*model_, root_bind_, p, b.root_start_max);
    });
  if (!under) {
    compose_sampled(*model_, pb, model_rest_, out, locals, worlds);
    return true;
  }
  // The bindings' steps follow order() (both come from the model's Scene::order).
  for (const PoseBindings::Step& step : pb.steps_) {
    const std::int32_t i = step.node;
    // ComposeJob's parent: none for a root or a node that is its own parent.
    const Mat4* parent = step.parent >= 0 && step.parent != i ? &worlds[step.parent] : nullptr;
    if (step.plan < 0) {
      const TransformParts& r = model_rest_[i];
      const NodeTransform rest{r.position, r.rotation, r.scale, r.scale_axis, false};
      detail::blend2(out[i], under[i], rest, w_under, w_clip, mix);
      // ComposeJob's arithmetic (a fixed world need not hold: another pose is blended in).
      if (!out[i].animated) {
        locals[i] = nodes[i].local;
        detail::set_world(parent, locals[i], step.affine_local, worlds[i]);
        continue;
      }
      compose_node(out[i], nullptr, convert, parent, locals[i], worlds[i]);
      continue;
    }
    const PoseBindings::TrackPlan& plan = pb.plans_[step.plan];
    if (presampled) {
      detail::blend2(out[i], under[i], out[i], w_under, w_clip, mix);
    } else {
      const NodeTracks& nt = b.clip->tracks[plan.track];
      std::uint32_t* h = hints ? hints + 4 * static_cast<std::size_t>(plan.track) : nullptr;
      NodeTransform x = detail::sample_parts(plan, nt, t, h);
      if (i == in_place_root)
        x.translation = in_place_translation(*model_, root_bind_, x.translation, b.root_start_max);
      detail::blend2(out[i], under[i], x, w_under, w_clip, mix);
    }
    if (out[i].animated) {
      // What the bindings made once holds while the blend kept the clip's scale and axis.
      if (scale_parts_fixed(plan, out[i])) {
        compose_planned(out[i], plan, convert, parent, locals[i], worlds[i]);
      } else {
        compose_node(out[i], nullptr, convert, parent, locals[i], worlds[i]);
      }
    } else {
      locals[i] = nodes[i].local;
      detail::set_world(parent, locals[i], step.affine_local, worlds[i]);
    }
  }
  return true;
}

void ClipSet::apply_root_motion(std::size_t clip, std::span<Mat4> locals, std::span<Mat4> worlds) const {
  if (clip >= views_.size() || views_[clip].root_motion != RootMotion::kInPlace || root_node_ < 0) return;
  const std::size_t n = model_->nodes.size();
  if (locals.size() < n || worlds.size() < n) return;
  const std::int32_t parent = model_->nodes[root_node_].parent;
  const bool has_parent = in_range(parent, n) && parent != root_node_;
  const Vec3 local_delta = in_place_delta(root_bind_, Vec3(locals[root_node_][3]) - bound_[clip].root_start, up_);
  locals[root_node_][3] += Vec4(local_delta, 0.f);
  const Vec3 world_delta = has_parent ? transform_dir(worlds[parent], local_delta) : local_delta;
  for (const std::int32_t i : root_subtree_) worlds[i][3] += Vec4(world_delta, 0.f);
}

std::size_t fire_events(std::span<const double> event_times_s, double duration_s, bool loop, double t0_s,
                        double delta_s, bool starting, std::span<FiredEvent> out) {
  if (!std::isfinite(delta_s) || delta_s < 0.0 || !std::isfinite(t0_s) || !std::isfinite(duration_s)) return 0;
  const double d = std::max(0.0, duration_s);
  const double t0 = std::clamp(t0_s, 0.0, d);
  // Events outside [0, duration] never fire.
  const auto* first = std::lower_bound(event_times_s.data(), event_times_s.data() + event_times_s.size(), 0.0);
  const auto* last = std::upper_bound(first, event_times_s.data() + event_times_s.size(), d);
  const auto lo = static_cast<std::size_t>(first - event_times_s.data());
  const auto hi = static_cast<std::size_t>(last - event_times_s.data());
  std::size_t total = 0;
  const auto emit = [&](std::size_t id, double occurs) {
    if (total < out.size()) out[total] = FiredEvent{static_cast<std::uint32_t>(id), event_times_s[id], occurs - t0};
    ++total;
  };
  if (starting)
    for (std::size_t i = lo; i < hi && event_times_s[i] <= t0; ++i)
      if (event_times_s[i] == t0) emit(i, t0);
  const bool wraps = loop && d > 0.0;
  const double t1 = wraps ? t0 + delta_s : std::min(t0 + delta_s, d);
  for (std::size_t i = lo; i < hi && event_times_s[i] <= t1; ++i)
    if (event_times_s[i] > t0) emit(i, event_times_s[i]);
  if (!wraps || lo == hi) return total;
  // Pass k >= 1 of event e occurs at e + k·d. Every full pass fires every event, so
  // the loop ends within out.size() + 1 passes; the rest is counted arithmetically.
  for (double k = 1.0; event_times_s[lo] + k * d <= t1; k += 1.0) {
    if (total >= out.size()) {
      for (std::size_t i = lo; i < hi; ++i) {
        const double e = event_times_s[i];
        double k_max = std::floor((t1 - e) / d);
        while (e + (k_max + 1.0) * d <= t1) k_max += 1.0;
        while (k_max >= k && e + k_max * d > t1) k_max -= 1.0;
        if (k_max < k) continue;
        double passes = k_max - k + 1.0;
        if (k <= 1.0 && !(e + d > t0)) passes -= 1.0;
        total += static_cast<std::size_t>(passes);
      }
      return total;
    }
    for (std::size_t i = lo; i < hi; ++i) {
      const double occurs = event_times_s[i] + k * d;
      if (occurs > t1) break;
      if (occurs > t0) emit(i, occurs);
    }
  }
  return total;
}

}  // namespace asekit::anim
