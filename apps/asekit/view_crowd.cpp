// The viewer's crowd (docs/viewer.md): the Crowd field shows N instances of the
// model on a square grid, each with its own Animator on a staggered clock
// (anim/crowd.h: instance i starts at i/N of the clip), updated in parallel by
// the viewer clock's step (so pause, speed and scrubbing apply to all), and
// drawn instanced (render::InstanceDrawing::kInstanced), as `asekit render
// --crowd N` draws them.
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "asekit/anim/crowd.h"
#include "view_app.h"

namespace asekit::view {

void Viewer::ui_crowd() {
  if (!model_ || !ImGui::CollapsingHeader("Crowd")) return;
  ImGui::SliderInt("Crowd", &crowd_count_, 1, kMaxCrowd, "%d", ImGuiSliderFlags_AlwaysClamp);
  crowd_count_ = std::clamp(crowd_count_, 1, kMaxCrowd);
  ImGui::TextDisabled("instances on a grid, staggered clocks, drawn instanced");
}

std::span<const render::DrawInstance> Viewer::crowd_draws() {
  if (!model_ || crowd_count_ <= 1) {
    const bool had_crowd = crowd_ != nullptr;
    crowd_.reset();
    if (had_crowd && model_) frame_model();  // back on the one model
    return {};
  }
  const auto count = static_cast<std::size_t>(std::min(crowd_count_, kMaxCrowd));
  const anim::Instance& inst = *model_->instance;
  const double now_s = inst.clock().time_s();
  if (crowd_ && crowd_->scene == model_->scene && crowd_->clip == model_->clip_index &&
      crowd_->animators.size() == count) {
    crowd_->updater.update(crowd_->animators, now_s - crowd_->last_time_s);
    crowd_->last_time_s = now_s;
    return crowd_->draws;
  }
  auto c = std::make_unique<Crowd>();
  c->scene = model_->scene;
  c->clip = model_->clip_index;
  c->set = anim::ClipSet::from_scene(model_->scene);
  c->animators.reserve(count);
  for (std::size_t i = 0; i < count; ++i) c->animators.emplace_back(c->set);
  anim::stagger(c->animators, c->clip);
  // The staggered clocks start where the viewer's clock is (clip time).
  const auto& clips = model_->scene->animation.clips;
  c->updater.update(c->animators, c->clip < clips.size() ? now_s - clips[c->clip].start_s : 0.0);
  c->last_time_s = now_s;
  const Bounds& one = model_->bounds;
  const Vec3 size = one.empty() ? Vec3(1.f) : one.max - one.min;
  const float spacing = 1.25f * std::max({size.x, size.z, 1e-3f});  // the viewer is Y up
  const auto cols = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(count))));
  const float half = static_cast<float>(cols - 1) / 2.f;
  c->draws.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3 offset(spacing * (static_cast<float>(i % cols) - half), 0.f,
                      spacing * (static_cast<float>(i / cols) - half));
    render::DrawInstance& d = c->draws[i];
    d.model = model_->gpu.get();
    d.worlds = c->animators[i].worlds();
    d.placement = glm::translate(Mat4(1.f), offset);
    if (!one.empty()) c->box.add(one.min + offset), c->box.add(one.max + offset);
  }
  // A new model, clip or count: the camera frames the whole grid.
  crowd_ = std::move(c);
  frame_model();
  return crowd_->draws;
}

}  // namespace asekit::view
