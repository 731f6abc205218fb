// asekit/anim/crowd.h — many Animators updated in parallel (a crowd).
//
//   std::vector<Animator> crowd;  // e.g. hundreds of instances of one ClipSet
//   CrowdUpdater updater(2);      // once, kept as long as the crowd
//   updater.update(crowd, dt_s);  // every frame
//
// Each animator is updated by exactly one worker (oneTBB's parallel_for over
// blocks of animators); animators only share their immutable ClipSet, so the
// result equals updating them one after another. The Animators' update never
// allocates; the scheduler may.
#pragma once

#include <memory>
#include <span>

#include "asekit/anim/animator.h"

namespace asekit::anim {

// The worker pool of a crowd: made once (with its thread count) and used for
// every frame, so a frame pays no pool set-up. `threads` <= 0 uses TBB's
// default (all cores). Thread safety: update() from one thread at a time.
class CrowdUpdater {
 public:
  explicit CrowdUpdater(int threads = 0);
  ~CrowdUpdater();
  CrowdUpdater(const CrowdUpdater&) = delete;
  CrowdUpdater& operator=(const CrowdUpdater&) = delete;

  // Advances every animator by dt_s seconds (Animator::update).
  void update(std::span<Animator> animators, double dt_s);

 private:
  struct Pool;
  std::unique_ptr<Pool> pool_;
};

// Staggered start times for a crowd: animator i plays `clip` from
// (i / count) of its duration (so neighbours are out of step).
void stagger(std::span<Animator> animators, std::size_t clip);

}  // namespace asekit::anim
