#include "asekit/anim/model.h"

#include <utility>

namespace asekit::anim {

std::shared_ptr<const Model> Model::create(std::shared_ptr<const Scene> scene, std::size_t clip_index) {
  if (!scene) return nullptr;
  // make_shared cannot reach the private constructor.
  std::shared_ptr<Model> m(new Model());
  m->scene_ = std::move(scene);
  const auto& clips = m->scene_->animation.clips;
  m->clip_ = clip_index < clips.size() ? &clips[clip_index] : nullptr;
  m->bindings_ = PoseBindings::build(*m->scene_, m->clip_);
  return m;
}

std::shared_ptr<const Model> Model::create(std::shared_ptr<const Scene> scene, std::string_view clip_name) {
  if (!scene) return nullptr;
  const auto& clips = scene->animation.clips;
  for (std::size_t i = 0; i < clips.size(); ++i)
    if (clips[i].name == clip_name) return create(std::move(scene), i);
  return nullptr;
}

Clock Model::make_clock(PlayMode mode) const {
  if (clip_) return Clock::for_clip(*clip_, scene_->time, mode);
  const TimeInfo& t = scene_->time;
  return Clock(t.frame_to_seconds(t.first_frame), t.frame_to_seconds(t.last_frame), t.frames_per_second, mode);
}

Instance::Instance(std::shared_ptr<const Model> model, PlayMode mode)
    : model_(std::move(model)),
      clock_(model_->make_clock(mode)),
      cache_(model_->bindings().cache_size(), 0u),
      locals_(model_->node_count()),
      worlds_(model_->node_count()) {
  update_pose();
}

void Instance::frame_move(double dt_s) {
  clock_.advance(dt_s);
  update_pose();
}

void Instance::update_pose() {
  PoseJob job{&model_->scene(), model_->clip(), &model_->bindings(), clock_.time_s(), cache_, locals_, worlds_};
  job.Run();
}

}  // namespace asekit::anim
