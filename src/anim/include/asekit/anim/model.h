// asekit/anim/model.h — the lecture's model / instance split in modern C++.
//
// A Model is the immutable, shared part: the loaded Scene plus the evaluation
// data precomputed for one clip. An Instance is the cheap per-object part: a
// Clock and a pose buffer. A hundred Instances of one Model share one loaded
// file (the lecture's "clone" of a CMdl).
//
//   auto model = Model::create(std::make_shared<const Scene>(std::move(scene)));
//   Instance a(model), b(model);
//   b.clock().seek(1.0);
//   a.frame_move(dt_s);               // advances a's clock, re-evaluates a's pose
//   draw(a.worlds());
//
// Matrices are in Scene::axes (asekit/anim/pose.h). frame_move() never
// allocates; construction allocates the pose buffers once.
// Thread safety: a Model is immutable and may be shared across threads; each
// Instance must be used by one thread at a time.
#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/time.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

class Model {
 public:
  // Binds clip `clip_index` of the scene (no clip, i.e. the rest pose, when the
  // scene has none or the index is out of range). Returns null for a null scene.
  static std::shared_ptr<const Model> create(std::shared_ptr<const Scene> scene, std::size_t clip_index = 0);
  // The clip named `clip_name`; null when the scene has no such clip.
  static std::shared_ptr<const Model> create(std::shared_ptr<const Scene> scene, std::string_view clip_name);

  const Scene& scene() const { return *scene_; }
  const Clip* clip() const { return clip_; }  // null: rest pose only
  const PoseBindings& bindings() const { return bindings_; }
  std::size_t node_count() const { return scene_->nodes.size(); }

  // A clock over the clip's range (over the scene's frames when there is no clip).
  Clock make_clock(PlayMode mode = PlayMode::kLoop) const;

 private:
  Model() = default;
  std::shared_ptr<const Scene> scene_;
  const Clip* clip_ = nullptr;
  PoseBindings bindings_;
};

class Instance {
 public:
  // Precondition: model is not null. Evaluates the pose at the clock's start.
  explicit Instance(std::shared_ptr<const Model> model, PlayMode mode = PlayMode::kLoop);

  // Advances the clock by dt_s (times its speed, while playing) and evaluates the pose.
  void frame_move(double dt_s);
  // Evaluates the pose at the clock's current time (after seek / step).
  void update_pose();

  Clock& clock() { return clock_; }
  const Clock& clock() const { return clock_; }
  const Model& model() const { return *model_; }
  std::span<const Mat4> locals() const { return locals_; }
  std::span<const Mat4> worlds() const { return worlds_; }

 private:
  std::shared_ptr<const Model> model_;
  Clock clock_;
  std::vector<std::uint32_t> cache_;
  std::vector<Mat4> locals_;
  std::vector<Mat4> worlds_;
};

}  // namespace asekit::anim
