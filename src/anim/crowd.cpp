#include "asekit/anim/crowd.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <optional>

namespace asekit::anim {

// An arena of its own when a thread count is given, else TBB's implicit one.
struct CrowdUpdater::Pool {
  std::optional<tbb::task_arena> arena;
};

CrowdUpdater::CrowdUpdater(int threads) : pool_(std::make_unique<Pool>()) {
  if (threads > 0) pool_->arena.emplace(threads);
}
CrowdUpdater::~CrowdUpdater() = default;

void CrowdUpdater::update(std::span<Animator> animators, double dt_s) {
  // Blocks of 8: an update costs microseconds, so finer grains pay scheduling.
  const auto body = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, animators.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) animators[i].update(dt_s);
                      });
  };
  if (pool_->arena) {
    pool_->arena->execute(body);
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
