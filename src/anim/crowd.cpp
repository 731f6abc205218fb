#include "asekit/anim/crowd.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace asekit::anim {

void update_parallel(std::span<Animator> animators, double dt_s, int threads) {
  // Blocks of 8: an update costs microseconds, so finer grains pay scheduling.
  const auto body = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, animators.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) animators[i].update(dt_s);
                      });
  };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(body);
  } else {
    body();
  }
}

void stagger(std::span<Animator> animators, std::size_t clip) {
  const std::size_t n = animators.size();
  for (std::size_t i = 0; i < n; ++i) {
    Animator& a = animators[i];
    if (clip >= a.clip_set().clips().size()) continue;
    a.play(clip, a.clip_set().clips()[clip].duration_s() * static_cast<double>(i) / static_cast<double>(n));
    a.evaluate();
  }
}

}  // namespace asekit::anim
