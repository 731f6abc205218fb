#include "asekit/anim/time.h"

#include <algorithm>
#include <cmath>

namespace asekit::anim {

Clock::Clock(double start_s, double end_s, double frames_per_second, PlayMode mode)
    : start_s_(start_s), end_s_(std::max(start_s, end_s)), fps_(frames_per_second > 0 ? frames_per_second : 30.0),
      mode_(mode) {}

void Clock::set_mode(PlayMode mode) {
  const double t = time_s();
  const int dir = direction();
  mode_ = mode;
  seek(t);
  // Keep heading the same way when switching into ping-pong on the way back.
  const double len = end_s_ - start_s_;
  if (mode_ == PlayMode::kPingPong && dir < 0 && len > 0.0) phase_ = 2.0 * len - phase_;
}

double Clock::advance(double dt_s) {
  if (playing_) move(dt_s * speed_);
  return time_s();
}

void Clock::step_frames(double frames) { move(frames / fps_); }

void Clock::seek(double time_s) { phase_ = std::clamp(time_s, start_s_, end_s_) - start_s_; }

double Clock::time_s() const {
  const double len = end_s_ - start_s_;
  if (mode_ == PlayMode::kPingPong && phase_ > len) return start_s_ + (2.0 * len - phase_);
  return start_s_ + phase_;
}

int Clock::direction() const {
  return mode_ == PlayMode::kPingPong && phase_ > end_s_ - start_s_ ? -1 : 1;
}

void Clock::move(double delta_s) {
  const double len = end_s_ - start_s_;
  if (len <= 0.0 || !std::isfinite(delta_s)) return;
  switch (mode_) {
    case PlayMode::kLoop:
      phase_ = std::fmod(phase_ + delta_s, len);
      if (phase_ < 0.0) phase_ += len;
      break;
    case PlayMode::kOnce:
      phase_ += delta_s;
      if (phase_ >= len || phase_ <= 0.0) {
        phase_ = std::clamp(phase_, 0.0, len);
        playing_ = false;
      }
      break;
    case PlayMode::kPingPong:
      phase_ = std::fmod(phase_ + delta_s, 2.0 * len);
      if (phase_ < 0.0) phase_ += 2.0 * len;
      break;
  }
}

}  // namespace asekit::anim
