// asekit/anim/crowd.h — many Animators updated in parallel (a crowd).
//
//   std::vector<Animator> crowd;  // e.g. hundreds of instances of one ClipSet
//   update_parallel(crowd, dt_s, 2);
//
// Each animator is updated by exactly one worker (oneTBB's parallel_for over
// blocks of animators); animators only share their immutable ClipSet, so the
// result equals updating them one after another. `threads` <= 0 uses TBB's
// default (all cores). The Animators' update never allocates; the scheduler may.
// Thread safety: call from one thread at a time for a given span.
#pragma once

#include <span>

#include "asekit/anim/animator.h"

namespace asekit::anim {

void update_parallel(std::span<Animator> animators, double dt_s, int threads = 0);

// Staggered start times for a crowd: animator i plays `clip` from
// (i / count) of its duration (so neighbours are out of step).
void stagger(std::span<Animator> animators, std::size_t clip);

}  // namespace asekit::anim
