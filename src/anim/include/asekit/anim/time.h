// asekit/anim/time.h — ticks ↔ frames ↔ seconds, and a playback Clock.
//
// Scene time (asekit/scene/scene.h TimeInfo): seconds = frame / frames_per_second
// = tick / (frames_per_second · ticks_per_frame), all measured from frame 0 (not
// from first_frame), so a clip spanning frames 10..20 runs from 10/fps seconds.
// Frames may be fractional. Thread safety: a Clock is a value type, not shared.
#pragma once

#include "asekit/scene/animation.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

inline double ticks_to_seconds(const TimeInfo& t, double ticks) { return ticks / t.ticks_per_second(); }
inline double seconds_to_ticks(const TimeInfo& t, double s) { return s * t.ticks_per_second(); }
inline double frames_to_seconds(const TimeInfo& t, double frame) { return frame / t.frames_per_second; }
inline double seconds_to_frames(const TimeInfo& t, double s) { return s * t.frames_per_second; }
inline double frames_to_ticks(const TimeInfo& t, double frame) { return frame * t.ticks_per_frame; }
inline double ticks_to_frames(const TimeInfo& t, double ticks) { return ticks / t.ticks_per_frame; }

enum class PlayMode : unsigned char {
  kLoop,      // wraps from end to start (and start to end with negative speed)
  kOnce,      // stops (pauses) at the end it runs into
  kPingPong,  // runs forth and back; negative speed runs the same path backwards
};

// Playback time over [start_s, end_s]. advance(dt) moves by dt · speed while
// playing; step_frames() and seek() work while paused too. A zero-length range
// stays at start_s.
class Clock {
 public:
  Clock() = default;
  Clock(double start_s, double end_s, double frames_per_second, PlayMode mode = PlayMode::kLoop);
  static Clock for_clip(const Clip& clip, const TimeInfo& time, PlayMode mode = PlayMode::kLoop) {
    return Clock(clip.start_s, clip.end_s, time.frames_per_second, mode);
  }

  void play() { playing_ = true; }
  void pause() { playing_ = false; }
  bool playing() const { return playing_; }
  void set_speed(double speed) { speed_ = speed; }  // 1 = real time; negative plays backwards
  double speed() const { return speed_; }
  void set_mode(PlayMode mode);
  PlayMode mode() const { return mode_; }

  // Moves the clock by dt_s · speed (only while playing); returns time_s().
  double advance(double dt_s);
  // Moves by `frames` frames (of frames_per_second), in the playing direction
  // for ping-pong, whether playing or not.
  void step_frames(double frames);
  // Jumps to time_s (clamped to the range); ping-pong continues forwards.
  void seek(double time_s);

  double time_s() const;
  double start_s() const { return start_s_; }
  double end_s() const { return end_s_; }
  // +1 when time advances with positive speed at this point, −1 on ping-pong's way back.
  int direction() const;

 private:
  void move(double delta_s);

  double start_s_ = 0.0, end_s_ = 0.0, fps_ = 30.0;
  PlayMode mode_ = PlayMode::kLoop;
  double speed_ = 1.0;
  bool playing_ = true;
  // Position along the path: [0, L] for loop / once, [0, 2L) for ping-pong
  // where phase > L is the way back.
  double phase_ = 0.0;
};

}  // namespace asekit::anim
