// asekit/anim/animator.h — one character instance playing clips of a ClipSet.
//
//   Animator a(set);                        // allocates its buffers once
//   a.play(set->find_clip("walk"));
//   a.set_layer(0, wave, upper_body_mask, 1.f);
//   a.transition_to(run, 0.25);
//   a.update(dt_s);                         // per frame: no allocation
//   draw(a.worlds());  for (auto& e : a.events()) ...
//
// What plays: a base clip with its clock; during a transition (crossfade) the
// target starts at its first frame and its weight rises by smoothstep from 0 to 1
// over the duration while the source keeps playing (BlendJob of the two poses);
// when the duration has passed the target is the base. A transition started
// during another one fades from the running target (the old source is dropped).
// Then each layer in index order: a clip on a mask with a weight, replace or
// additive relative to its clip's first frame (LayerJob). Every clip has its own
// clock in clip time (seconds, 0..duration): it advances by dt · the view's speed,
// wraps when the view loops, and stops at the end otherwise. Root motion is the
// view's (ClipSet). Poses: locals / worlds in the model's axes (ComposeJob).
//
// Events: each update fires, for every clip playing in it (base, transition target,
// layers with a weight > 0), fire_events() over that clip's step — so a clip that
// starts (play, transition, set_layer) fires an event at its start time — and lists
// them in time order: by `after_s`, the seconds into the update's dt at which each
// fired (clip time / speed), then base, target, layers. At most kMaxEvents are kept
// per update (events_dropped() counts the rest). A negative dt moves clocks back
// and fires nothing.
//
// Thread safety: an Animator belongs to one thread at a time; many Animators
// sharing one ClipSet may update concurrently.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "asekit/anim/blend.h"
#include "asekit/anim/clip_set.h"

namespace asekit::anim {

struct AnimatorEvent {
  std::int32_t clip = -1;      // ClipSet view index
  std::uint32_t id = 0;        // position in that view's event_times_s
  double clip_time_s = 0.0;    // the event's time on the clip
  double after_s = 0.0;        // seconds into the update's dt when it fired
};

class Animator {
 public:
  static constexpr std::size_t kMaxEvents = 64;

  // Precondition: set is not null. Plays clip 0 from its start (the rest pose when
  // the set has no clip). `max_layers` layers can be set.
  explicit Animator(std::shared_ptr<const ClipSet> set, std::size_t max_layers = 4);

  // Plays `clip` from clip time `time_s` (clamped), cancelling a transition. False
  // for an out-of-range clip (nothing changes).
  bool play(std::size_t clip, double time_s = 0.0);
  // Crossfades to `clip` over duration_s (<= 0 or not finite: play(clip)).
  bool transition_to(std::size_t clip, double duration_s);
  // Layer `layer` plays `clip` from its start on `mask` (empty: every node; else one
  // weight per node, e.g. mask_weights()) with `weight`; copied, no allocation.
  // False for an out-of-range layer or clip, or a mask of the wrong size.
  bool set_layer(std::size_t layer, std::size_t clip, std::span<const float> mask, float weight,
                 bool additive = false);
  bool set_layer_weight(std::size_t layer, float weight);
  void clear_layer(std::size_t layer);

  // Advances every clock by dt_s, fires events, evaluates the pose.
  void update(double dt_s);
  // Evaluates the pose at the current clock times (no events).
  void evaluate();

  std::span<const Mat4> locals() const { return locals_; }
  std::span<const Mat4> worlds() const { return worlds_; }
  std::span<const NodeTransform> local_pose() const { return pose_; }
  std::span<const AnimatorEvent> events() const { return {events_.data(), event_count_}; }
  std::size_t events_dropped() const { return events_dropped_; }

  std::int32_t clip() const { return base_.clip; }        // the base clip
  double time_s() const { return base_.time_s; }          // the base clip's clock
  bool in_transition() const { return target_.clip >= 0; }
  std::int32_t target_clip() const { return target_.clip; }
  double target_time_s() const { return target_.time_s; }
  float transition_weight() const;                        // 0 without a transition
  double layer_time_s(std::size_t layer) const;           // 0 for an unset layer
  const ClipSet& clip_set() const { return *set_; }

 private:
  struct Playing {
    std::int32_t clip = -1;
    double time_s = 0.0;
    bool starting = false;
    std::vector<std::uint32_t> cache;  // sized for the largest clip once
  };
  struct Layer {
    Playing play;
    float weight = 0.f;
    bool additive = false;
    bool masked = false;
    std::vector<float> mask;  // node_count() entries, allocated once
  };

  void start(Playing& p, std::size_t clip, double time_s) const;
  void advance(Playing& p, double dt_s);
  void sample(Playing& p, std::span<NodeTransform> out) const;

  std::shared_ptr<const ClipSet> set_;
  Playing base_, target_;
  double elapsed_s_ = 0.0, duration_s_ = 0.0;
  std::vector<Layer> layers_;
  std::vector<NodeTransform> pose_, scratch_;
  std::vector<Mat4> locals_, worlds_;
  std::array<AnimatorEvent, kMaxEvents> events_{};
  std::array<FiredEvent, kMaxEvents> fired_{};
  std::size_t event_count_ = 0, events_dropped_ = 0;
};

}  // namespace asekit::anim
