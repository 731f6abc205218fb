// asekit/anim/clip_set.h — the multi-clip model of one character, and when events fire.
//
//   auto set = ClipSet::from_scene(model);                     // once, allocates
//   std::vector<Mat4> locals(n), worlds(n);
//   std::vector<std::uint32_t> cache(set->cache_size(c));        // optional
//   set->sample(c, clip_time_s, locals, worlds, cache);           // per frame, no allocation
//
// A ClipSet is immutable: the model Scene (its nodes are the skeleton), the source
// scenes clips come from (index 0 may be the model itself), for each source a node
// map source node → model node (by name; −1 = unbound), the root node root motion
// acts on, and one PoseBindings per clip (tracks remapped through the node map; key
// data is shared with the source scenes, never copied).
//
// Times: a clip's own timeline runs from 0 to duration_s() seconds ("clip time");
// ClipView::source_time_s() maps it onto the source clip's timeline (seconds from
// the source scene's frame 0, asekit/anim/time.h). Matrices are in model().axes,
// as PoseJob writes them (asekit/anim/pose.h).
//
// Root motion kInPlace: the root node's translation in the ground plane (Max's XY
// plane, i.e. normal to the model's up axis) is held at its value at the clip's
// first frame; its height is kept. The plane is measured in the frame of the root's
// parent's bind world (Node::world), which is the world frame when the root's
// ancestors are not animated (the usual case for a root bone).
//
// Thread safety: a ClipSet is immutable and may be shared across threads; sample()
// only reads it and writes the caller's spans (a cache must not be shared).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/core/math.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

enum class RootMotion : std::uint8_t { kKeep, kInPlace };

// A clip as a game plays it: an inclusive range [start_s, end_s] of one source
// clip's timeline (seconds). No key data is copied.
struct ClipView {
  std::string name;
  std::int32_t source = -1;       // index into ClipSet's sources (−1: rest pose)
  std::int32_t source_clip = -1;  // index into that source scene's animation.clips (−1: rest pose)
  double start_s = 0.0, end_s = 0.0;
  bool loop = true;
  double speed = 1.0;             // playback rate (an animator's clock runs at this speed)
  RootMotion root_motion = RootMotion::kKeep;
  std::vector<double> event_times_s;  // clip time (0..duration), sorted; event ids = positions

  double duration_s() const;                       // end_s − start_s, >= 0
  double source_time_s(double clip_time_s) const;  // start_s + clamp(t, 0, duration)
};

class ClipSet {
 public:
  struct Source {
    std::shared_ptr<const Scene> scene;
    std::vector<std::int32_t> node_map;  // per source node: model node or −1 (empty: identity)
  };

  // One ClipView per clip of `model` (its full range, its Clip::loop, speed and
  // event times, keep: event ids are positions in Clip::events); a model
  // without clips gets one rest-pose view named "rest". Root: default_root_node().
  // Null for a null model.
  static std::shared_ptr<const ClipSet> from_scene(std::shared_ptr<const Scene> model);

  // The general form (the character module calls this). Bad input is tolerated, not
  // reported: a view whose source / source_clip is out of range plays the rest pose;
  // a node-map entry out of the model's range counts as unbound; event times are
  // clamped into [0, duration] and sorted; a negative or non-finite speed becomes 1;
  // end_s < start_s becomes start_s. root_node < 0 (or out of range) picks
  // default_root_node(). Unbound tracks are counted per source (unbound_tracks()).
  // Null for a null model.
  static std::shared_ptr<const ClipSet> create(std::shared_ptr<const Scene> model, std::vector<Source> sources,
                                               std::vector<ClipView> clips, std::int32_t root_node = -1);

  // Node map by name from `source` onto `model` (exact name match, first model node of
  // that name; −1 where the model has none).
  static std::vector<std::int32_t> map_nodes_by_name(const Scene& model, const Scene& source);

  // The topmost node animated by `clip` (tracks of the model's own nodes) that has an
  // animated descendant; else the topmost animated node; −1 when nothing is animated.
  static std::int32_t default_root_node(const Scene& model, const Clip* clip);

  const Scene& model() const { return *model_; }
  const std::shared_ptr<const Scene>& model_ptr() const { return model_; }
  std::size_t node_count() const { return model_->nodes.size(); }
  std::span<const ClipView> clips() const { return views_; }
  std::span<const Source> sources() const { return sources_; }
  std::int32_t find_clip(std::string_view name) const;  // −1 when absent
  std::int32_t root_node() const { return root_node_; }
  std::size_t unbound_tracks(std::size_t source) const;  // 0 for an out-of-range source

  // The source clip of view `clip` (null: rest pose) and its bindings onto the model.
  // Precondition: clip < clips().size().
  const Clip* source_clip(std::size_t clip) const { return bound_[clip].clip; }
  const PoseBindings& bindings(std::size_t clip) const { return bound_[clip].bindings; }

  // The pose of view `clip` at clip time t (clamped to [0, duration]), root motion
  // applied, into caller spans of node_count() entries. `cache` is empty or
  // cache_size(clip) entries (zero them once). Returns false, writing nothing, for an
  // out-of-range clip, short spans, a short cache or a non-finite time. No allocation.
  bool sample(std::size_t clip, double clip_time_s, std::span<Mat4> locals, std::span<Mat4> worlds,
              std::span<std::uint32_t> cache = {}) const;
  std::size_t cache_size(std::size_t clip) const;  // 0 for an out-of-range clip

  // Root motion of view `clip` applied to a pose sampled without it: locals[root] and
  // the worlds of the root's subtree. Used by sample().
  void apply_root_motion(std::size_t clip, std::span<Mat4> locals, std::span<Mat4> worlds) const;

  // The same pose as sample(), as local components for blending (asekit/anim/blend.h):
  // LocalPoseJob's output with root motion applied to the root's translation. `out`
  // has node_count() entries. Same failures as sample(); no allocation.
  bool sample_local(std::size_t clip, double clip_time_s, std::span<NodeTransform> out,
                    std::span<std::uint32_t> cache = {}) const;
  // sample_local() and ComposeJob{&model(), order(), out, locals, worlds} in one call
  // over the nodes, with the same arithmetic: `out`, `locals` and `worlds` equal what
  // those two write, bit for bit (an Animator playing one clip runs this). All three
  // have node_count() entries. Same failures as sample(); no allocation.
  bool sample_pose(std::size_t clip, double clip_time_s, std::span<NodeTransform> out, std::span<Mat4> locals,
                   std::span<Mat4> worlds, std::span<std::uint32_t> cache = {}) const;
  // The same with the clip's pose blended over `under` before composing, as
  // BlendJob{{under, 1 − weight}, {the clip's pose, weight}} does (a crossfade):
  // `out` equals sample_local() then that BlendJob, and locals / worlds its
  // ComposeJob, bit for bit. `under` has node_count() entries and may be `out`.
  // Also false for a short `under`.
  bool sample_pose_over(std::span<const NodeTransform> under, float weight, std::size_t clip, double clip_time_s,
                        std::span<NodeTransform> out, std::span<Mat4> locals, std::span<Mat4> worlds,
                        std::span<std::uint32_t> cache = {}) const;
  // The pose of view `clip` at its first frame (what additive layers are relative to).
  // Precondition: clip < clips().size().
  std::span<const NodeTransform> first_frame(std::size_t clip) const { return bound_[clip].first_frame; }
  // The parents-first node order every pose of this set is composed in (ComposeJob).
  std::span<const std::int32_t> order() const { return order_; }

  // The model's rest decomposition (Max convention) of each node: the model's own
  // track rest values where a model clip animates the node, else decompose() of the
  // node's local. What an unbound or untracked component holds.
  std::span<const TransformParts> model_rest() const { return model_rest_; }
  // Nodes of the root's subtree (the root first), empty without a root.
  std::span<const std::int32_t> root_subtree() const { return root_subtree_; }

 private:
  struct Bound {
    const Clip* clip = nullptr;
    PoseBindings bindings;
    Vec3 root_start{0.f};      // the root's local translation at the clip's first frame (model axes)
    Vec3 root_start_max{0.f};  // the same in the Max convention
    std::vector<NodeTransform> first_frame;
  };
  void apply_root_motion(std::size_t clip, std::span<NodeTransform> pose) const;
  bool sample_compose(std::size_t clip, double clip_time_s, const NodeTransform* under, float weight,
                      std::span<NodeTransform> out, std::span<Mat4> locals, std::span<Mat4> worlds,
                      std::span<std::uint32_t> cache) const;
  ClipSet() = default;

  std::shared_ptr<const Scene> model_;
  std::vector<Source> sources_;
  std::vector<ClipView> views_;
  std::vector<Bound> bound_;
  std::vector<std::size_t> unbound_;
  std::vector<TransformParts> model_rest_;
  std::vector<std::int32_t> root_subtree_;
  std::vector<std::int32_t> order_;
  Mat4 root_bind_{1.f};  // the root's parent's bind world (model axes), identity without a parent
  std::int32_t root_node_ = -1;
  Vec3 up_{0.f, 0.f, 1.f};  // the model's up axis, in model axes
};

// Events (docs character.md "events[]"): which events fire while a clip's time
// advances from t0_s by delta_s (clip time; t0 is clamped to [0, duration]).
//   - fires for t0 < t_event ≤ t1, in time order (equal times: by id);
//   - looping: across a wrap the rest of the loop fires, then from the start, once per
//     pass for deltas longer than a loop; reaching the end exactly counts as a wrap
//     (as a looping Clock shows time 0 there), so an event at time 0 fires at each
//     wrap, after an event at the end time of the same wrap;
//   - `starting` (playback starts at t0): an event exactly at t0 fires first, too;
//   - one-shot clips (or a zero duration) stop at the end;
//   - a negative or non-finite delta (scrubbing backwards) fires nothing.
// Equivalently: on the unrolled timeline, event e's k-th pass (k >= 0) occurs at
// e + k·duration (k = 0 only when not looping) and fires when t0 < e + k·duration ≤
// t0 + delta, in order of that position, then k, then id.
// `event_times_s` must be sorted (ClipSet::create sorts them). Writes at most
// out.size() entries, in firing order, and returns how many fire in total (which may
// exceed out.size(): retry with a bigger buffer). No allocation; pure.
struct FiredEvent {
  std::uint32_t id = 0;       // position in event_times_s
  double clip_time_s = 0.0;   // the event's time
  double after_s = 0.0;       // clip time advanced since t0 when it fired (0..delta)
};
std::size_t fire_events(std::span<const double> event_times_s, double duration_s, bool loop, double t0_s,
                        double delta_s, bool starting, std::span<FiredEvent> out);

}  // namespace asekit::anim
