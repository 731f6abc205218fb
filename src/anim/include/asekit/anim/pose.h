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
// once per animated node (only when axes != kMax): the sampled position,
// rotation and scale are mapped through the axes' signed permutation before
// composing, which equals convert_matrix of the composed local; a node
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
#include "asekit/scene/animation.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

// Per-node evaluation data precomputed from a Scene and a Clip: indices (not
// pointers), the values of components that never change, and the worlds of
// nodes with no animated ancestor. It stays valid while neither the Scene nor
// the Clip is modified (moving them is fine).
class PoseBindings {
 public:
  // `clip` may be null: the rest pose (Node::local). Tracks whose node index is
  // out of range are ignored (the importer never writes them).
  static PoseBindings build(const Scene& scene, const Clip* clip);
  // A clip of another scene (an animation source) played on `model`: node_map[k] is
  // the model node the source's node k drives (−1, or out of range: unbound; a
  // track whose node is unbound is skipped). Components a track lacks take the
  // model's rest value, `model_rest[node]` (rest_parts(model) when empty), so a
  // source's own bind offsets never leak in. The PoseJob then runs with
  // scene = &model and this clip.
  static PoseBindings build(const Scene& model, const Clip* clip, std::span<const std::int32_t> node_map,
                            std::span<const TransformParts> model_rest = {});

  std::size_t node_count() const { return track_of_node_.size(); }
  // Hint cursors a PoseJob may use: 4 per track (asekit/anim/sampling.h).
  std::size_t cache_size() const { return cache_size_; }
  std::int32_t track_of_node(std::size_t node) const { return track_of_node_[node]; }
  const std::vector<std::int32_t>& order() const { return order_; }

  // The evaluation plan PoseJob::Run() follows: an implementation detail, not
  // a contract (public only so the job's helpers can name the types).
  //
  // How one component (position, rotation, scale, scale axis) of a track is
  // evaluated: a value fixed for the whole clip (no keys: the rest value; one
  // key, or all keys equal under sampled / linear / step interpolation), the
  // inline sampled / linear path, or asekit/anim/sampling.h's sample().
  enum class Source : std::uint8_t { kFixed, kInterpolated, kGeneral };
  struct TrackPlan {
    std::int32_t track = -1;  // Clip::tracks index
    std::int32_t node = -1;   // Scene::nodes index
    Source position = Source::kFixed, rotation = Source::kFixed, scale = Source::kFixed,
           scale_axis = Source::kFixed;
    Vec3 fixed_position{0.f};
    Quat fixed_rotation{1.f, 0.f, 0.f, 0.f};
    Vec3 fixed_scale{1.f};
    Quat fixed_scale_axis{1.f, 0.f, 0.f, 0.f};
    // Scale and scale axis both fixed, the axis not the identity: their stretch
    // matrix (compose_local's Rs⁻¹·diag(s)·Rs, in the scene's axes), made once.
    bool fixed_stretch = false;
    glm::mat3 stretch{1.f};
    // Scale and scale axis fixed, position and rotation each fixed or
    // interpolated (sampled / linear): the pose jobs' short path. scene_scale is
    // fixed_scale in the scene's axes.
    bool simple = false;
    Vec3 scene_scale{1.f};
  };
  // One node in evaluation order.
  struct Step {
    std::int32_t node = -1;
    std::int32_t parent = -1;       // -1: none (or out of range)
    std::int32_t plan = -1;         // plans_ index, -1: Node::local
    std::int32_t fixed_world = -1;  // fixed_worlds_ index when neither the node nor an ancestor is animated
    // The local's last column (row-vector sense) is (0,0,0,1) and the node is
    // not its own parent: the world may be written in place by a 3x4 product.
    bool affine_local = false;
  };  std::span<const Step> steps() const { return steps_; }
  std::span<const TrackPlan> plans() const { return plans_; }
  // The plans grouped by how they sample (simple first, then by the position's
  // and the rotation's Source), so that a pass over them branches alike in runs;
  // and the nodes without a plan.
  std::span<const std::int32_t> sample_order() const { return sample_order_; }
  std::span<const std::int32_t> untracked() const { return untracked_; }
  std::span<const Mat4> fixed_worlds() const { return fixed_worlds_; }


 private:
  friend struct PoseJob;
  friend struct LocalPoseJob;
  friend class ClipSet;  // its sample_pose()
  static PoseBindings build_impl(const Scene& scene, const Clip* clip, std::span<const std::int32_t> node_map,
                                 std::span<const TransformParts> model_rest, bool mapped);

  std::vector<std::int32_t> track_of_node_;  // Clip::tracks index or -1
  std::vector<std::int32_t> order_;          // Scene::order, or 0..n−1 when that is unusable
  std::size_t cache_size_ = 0;
  std::vector<Step> steps_;                  // order_, with what each node needs
  std::vector<TrackPlan> plans_;
  std::vector<std::int32_t> sample_order_;   // plans_ indices
  std::vector<std::int32_t> untracked_;      // nodes
  std::vector<Mat4> fixed_worlds_;
};

// Each node's rest decomposition in the Max convention (what an untracked
// component holds): the rest values of the first model clip's track of that node
// when there is one (the importer's own decomposition), else decompose() of the
// node's local converted back to Max. Allocates; for building bindings.
std::vector<TransformParts> rest_parts(const Scene& model);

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

// One node's local transform as the components the tracks hold, in the Max
// (source) convention: local = S·R·T with S = Rs⁻¹·diag(scale)·Rs (Rs the
// scale_axis rotation; asekit/scene/animation.h). A mirrored node has all three
// scale factors negative. `animated`: some track drives the node; a node that
// is not animated composes as its Node::local exactly (which may hold shear the
// components cannot), the components then hold the rest decomposition.
// Aligned to 16 bytes (64 in all), so that a copy moves four whole 16-byte
// blocks: the 60-byte layout was copied with overlapping moves that the next
// read of the copy could not take from the store buffer.
struct alignas(16) NodeTransform {
  Vec3 translation{0.f};
  Quat rotation{1.f, 0.f, 0.f, 0.f};
  Vec3 scale{1.f};
  Quat scale_axis{1.f, 0.f, 0.f, 0.f};
  bool animated = false;
};

// The sampling half of PoseJob: the same components PoseJob composes, written as
// NodeTransforms for blending (asekit/anim/blend.h), without composing. Nodes
// without a track get `rest[node]` (rest_parts() of the scene, or the ClipSet's
// model rest) and animated = false.
struct LocalPoseJob {
  const Scene* scene = nullptr;
  const Clip* clip = nullptr;              // null: rest pose
  const PoseBindings* bindings = nullptr;  // built from this scene and clip
  double time_s = 0.0;
  std::span<std::uint32_t> cache;          // empty, or bindings->cache_size() entries
  std::span<const TransformParts> rest;    // scene->nodes.size() entries
  std::span<NodeTransform> output;         // scene->nodes.size() entries

  bool Validate() const;  // PoseJob's checks, with rest and output sized
  bool Run() const;       // false (writing nothing) when !Validate()
};

// The composing half of PoseJob: locals and worlds (in scene->axes) from
// NodeTransforms, over `order` (parents before children, e.g.
// PoseBindings::order()). Equals PoseJob's output for LocalPoseJob's input up
// to float rounding.
struct ComposeJob {
  const Scene* scene = nullptr;
  std::span<const std::int32_t> order;     // scene->nodes.size() entries, each a node index
  std::span<const NodeTransform> pose;     // scene->nodes.size() entries
  std::span<Mat4> locals;                  // scene->nodes.size() entries
  std::span<Mat4> worlds;                  // scene->nodes.size() entries

  bool Validate() const;  // non-null scene, spans sized, order entries in range
  bool Run() const;       // false (writing nothing) when !Validate()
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
