// asekit/anim/pose.h — a Scene's local and world matrices at a time (ozz-style job).
//
//   PoseBindings b = PoseBindings::build(scene, &clip);   // once, allocates
//   std::vector<Mat4> locals(scene.nodes.size()), worlds(scene.nodes.size());
//   std::vector<std::uint32_t> cache(b.cache_size());      // optional
//   PoseJob job{&scene, &clip, &b, time_s, cache, locals, worlds};
//   if (job.Validate()) job.Run();                          // per frame, no allocation
//
// Output: for every node i (Scene::nodes index), locals[i] and worlds[i] in
// Scene::axes, with the row-vector meaning of asekit/core/math.h (world = parent
// * local in glm). Tracks are evaluated in the source convention and converted
// once per animated node with convert_matrix (only when axes != kMax); a node
// without a track uses Node::local as is, and a component without a track keeps
// its rest value (NodeTracks::rest_*). Worlds are composed over Scene::order
// (parents before children), without recursion.
// The time is seconds on the scene timeline (asekit/anim/time.h); outside the
// clip's keys every track holds its first / last value.
// Thread safety: Run() only reads the scene / clip / bindings and writes the
// caller's spans; many jobs may run concurrently with distinct outputs and caches.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "asekit/core/math.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

// Per-node evaluation data precomputed from a Scene and a Clip. Holds indices,
// not pointers, so it stays valid while the Scene is not modified.
class PoseBindings {
 public:
  // `clip` may be null: the rest pose (Node::local). Tracks whose node index is
  // out of range are ignored (the importer never writes them).
  static PoseBindings build(const Scene& scene, const Clip* clip);

  std::size_t node_count() const { return track_of_node_.size(); }
  // Hint cursors a PoseJob may use: 4 per track (asekit/anim/sampling.h).
  std::size_t cache_size() const { return cache_size_; }
  std::int32_t track_of_node(std::size_t node) const { return track_of_node_[node]; }
  const std::vector<std::int32_t>& order() const { return order_; }

 private:
  std::vector<std::int32_t> track_of_node_;  // Clip::tracks index or -1
  std::vector<std::int32_t> order_;          // Scene::order, or 0..n−1 when that is unusable
  std::size_t cache_size_ = 0;
};

struct PoseJob {
  const Scene* scene = nullptr;
  const Clip* clip = nullptr;              // null: rest pose
  const PoseBindings* bindings = nullptr;  // built from this scene and clip
  double time_s = 0.0;
  std::span<std::uint32_t> cache;          // empty, or bindings->cache_size() entries (zeroed once)
  std::span<Mat4> locals;                  // scene->nodes.size() entries
  std::span<Mat4> worlds;                  // scene->nodes.size() entries

  // True when the inputs are consistent: non-null scene and bindings, bindings
  // built for this many nodes, output spans large enough, cache empty or large
  // enough, clip non-null whenever the bindings reference tracks.
  bool Validate() const;
  // Evaluates the pose; returns false (writing nothing) when !Validate().
  bool Run() const;
};

// The world matrix of a target camera / light that faces its target: the
// node's world (in `axes`) turned by the smallest rotation that points its view
// axis (Max local −Z, i.e. convert_point(axes, (0,0,−1)) in node space) at the
// target's world position. Keeps translation, scale and roll as they were.
// When the node already faces its target (as exported target cameras do), the
// result equals `node_world` up to rounding.
Mat4 look_at_target(const Mat4& node_world, const Mat4& target_world, Axes axes);

// The view axis of a camera / light node (unit, world space, in `axes`).
Vec3 view_direction(const Mat4& node_world, Axes axes);

}  // namespace asekit::anim
