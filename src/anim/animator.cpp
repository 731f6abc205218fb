#include "asekit/anim/animator.h"

#include <algorithm>
#include <cmath>

namespace asekit::anim {

Animator::Animator(std::shared_ptr<const ClipSet> set, std::size_t max_layers) : set_(std::move(set)) {
  const std::size_t n = set_->node_count();
  std::size_t cache = 0;
  for (std::size_t c = 0; c < set_->clips().size(); ++c) cache = std::max(cache, set_->cache_size(c));
  base_.cache.assign(cache, 0);
  target_.cache.assign(cache, 0);
  layers_.resize(max_layers);
  for (Layer& l : layers_) l.play.cache.assign(cache, 0), l.mask.assign(n, 0.f);
  pose_.resize(n);
  scratch_.resize(n);
  locals_.resize(n);
  worlds_.resize(n);
  if (!set_->clips().empty()) start(base_, 0, 0.0);
  evaluate();
}

void Animator::start(Playing& p, std::size_t clip, double time_s) const {
  p.clip = static_cast<std::int32_t>(clip);
  p.time_s = std::isfinite(time_s) ? std::clamp(time_s, 0.0, set_->clips()[clip].duration_s()) : 0.0;
  p.starting = true;
}

bool Animator::play(std::size_t clip, double time_s) {
  if (clip >= set_->clips().size()) return false;
  start(base_, clip, time_s);
  target_.clip = -1;
  return true;
}

bool Animator::transition_to(std::size_t clip, double duration_s) {
  if (clip >= set_->clips().size()) return false;
  if (!std::isfinite(duration_s) || duration_s <= 0.0) return play(clip);
  if (target_.clip >= 0) std::swap(base_, target_);  // fade from the running target
  start(target_, clip, 0.0);
  elapsed_s_ = 0.0;
  duration_s_ = duration_s;
  return true;
}

bool Animator::set_layer(std::size_t layer, std::size_t clip, std::span<const float> mask, float weight,
                         bool additive) {
  if (layer >= layers_.size() || clip >= set_->clips().size()) return false;
  if (!mask.empty() && mask.size() != set_->node_count()) return false;
  Layer& l = layers_[layer];
  start(l.play, clip, 0.0);
  l.weight = weight;
  l.additive = additive;
  l.masked = !mask.empty();
  std::copy(mask.begin(), mask.end(), l.mask.begin());
  return true;
}

bool Animator::set_layer_weight(std::size_t layer, float weight) {
  if (layer >= layers_.size() || layers_[layer].play.clip < 0) return false;
  layers_[layer].weight = weight;
  return true;
}

void Animator::clear_layer(std::size_t layer) {
  if (layer < layers_.size()) layers_[layer].play.clip = -1;
}

float Animator::transition_weight() const {
  return target_.clip >= 0 ? smoothstep01(elapsed_s_ / duration_s_) : 0.f;
}

double Animator::layer_time_s(std::size_t layer) const {
  return layer < layers_.size() && layers_[layer].play.clip >= 0 ? layers_[layer].play.time_s : 0.0;
}

void Animator::advance(Playing& p, double dt_s) {
  if (p.clip < 0) return;
  const ClipView& v = set_->clips()[p.clip];
  const double d = v.duration_s();
  const double delta = std::isfinite(dt_s) ? dt_s * v.speed : 0.0;
  const std::size_t room = kMaxEvents - event_count_;
  const std::size_t total = fire_events(v.event_times_s, d, v.loop, p.time_s, delta, p.starting,
                                        std::span<FiredEvent>(fired_.data(), room));
  const std::size_t kept = std::min(total, room);
  events_dropped_ += total - kept;
  for (std::size_t k = 0; k < kept; ++k) {
    const FiredEvent& f = fired_[k];
    events_[event_count_++] = AnimatorEvent{p.clip, f.id, f.clip_time_s, v.speed > 0.0 ? f.after_s / v.speed : 0.0};
  }
  p.starting = false;
  if (v.loop && d > 0.0) {
    p.time_s = std::fmod(p.time_s + delta, d);
    if (p.time_s < 0.0) p.time_s += d;
  } else {
    p.time_s = std::clamp(p.time_s + delta, 0.0, d);
  }
}

void Animator::update(double dt_s) {
  event_count_ = 0;
  events_dropped_ = 0;
  advance(base_, dt_s);
  if (target_.clip >= 0) {
    advance(target_, dt_s);
    if (std::isfinite(dt_s)) elapsed_s_ = std::max(0.0, elapsed_s_ + dt_s);
    if (elapsed_s_ >= duration_s_) {
      std::swap(base_, target_);
      target_.clip = -1;
    }
  }
  for (Layer& l : layers_)
    if (l.play.clip >= 0 && l.weight > 0.f) advance(l.play, dt_s);
  // Time order; equal times keep the order above (insertion sort is stable, few entries).
  for (std::size_t i = 1; i < event_count_; ++i)
    for (std::size_t j = i; j > 0 && events_[j].after_s < events_[j - 1].after_s; --j)
      std::swap(events_[j], events_[j - 1]);
  evaluate();
}

void Animator::sample(Playing& p, std::span<NodeTransform> out) const {
  set_->sample_local(static_cast<std::size_t>(p.clip), p.time_s, out, p.cache);
}

void Animator::evaluate() {
  const bool layered = std::any_of(layers_.begin(), layers_.end(),
                                   [](const Layer& l) { return l.play.clip >= 0 && l.weight > 0.f; });
  if (base_.clip >= 0 && target_.clip < 0 && !layered) {
    // One clip: sampled, then composed with the bindings' fixed parts; the same results as below.
    set_->sample_pose(static_cast<std::size_t>(base_.clip), base_.time_s, pose_, locals_, worlds_, base_.cache);
    return;
  }
  if (base_.clip >= 0 && target_.clip >= 0 && !layered) {
    // A crossfade: the source sampled into scratch_; the target sampled into pose_,
    // blended over the source and composed in one call. The same results as below.
    sample(base_, scratch_);
    set_->sample_pose_over(scratch_, transition_weight(), static_cast<std::size_t>(target_.clip), target_.time_s, pose_,
                           locals_, worlds_, target_.cache);
    return;
  }
  if (base_.clip >= 0) {
    sample(base_, pose_);
  } else {
    std::fill(pose_.begin(), pose_.end(), NodeTransform{});  // no clip: every node at its Node::local
  }
  if (target_.clip >= 0) {
    sample(target_, scratch_);
    const float w = transition_weight();
    const BlendInput in[] = {{pose_, 1.f - w, {}}, {scratch_, w, {}}};
    // At w = 0 only the source contributes: BlendJob copies it exactly.
    BlendJob{in, pose_}.Run();
  }
  for (Layer& l : layers_) {
    if (l.play.clip < 0 || !(l.weight > 0.f)) continue;
    sample(l.play, scratch_);
    const std::span<const float> mask = l.masked ? std::span<const float>(l.mask) : std::span<const float>();
    const std::span<const NodeTransform> ref =
        l.additive ? set_->first_frame(static_cast<std::size_t>(l.play.clip)) : std::span<const NodeTransform>();
    LayerJob{pose_, scratch_, l.weight, mask, ref}.Run();
  }
  ComposeJob{&set_->model(), set_->order(), pose_, locals_, worlds_}.Run();
}

}  // namespace asekit::anim
