// asekit/anim/blend.h — blending local poses (ozz-style jobs over caller buffers).
//
//   set->sample_local(a, t, pose_a);  set->sample_local(b, t, pose_b);
//   const BlendInput in[] = {{pose_a, 0.7f}, {pose_b, 0.3f}};
//   BlendJob{in, out}.Run();                                       // weighted blend
//   LayerJob{out, pose_c, 1.f, mask}.Run();                        // a clip on a mask
//   ComposeJob{&set->model(), set->order(), out, locals, worlds}.Run();  // the hierarchy
//
// Poses are NodeTransform spans (asekit/anim/pose.h: local components in the Max
// convention, one per model node). What blends: translations and scale factors
// linearly; rotations by normalised quaternion interpolation on the short arc
// (each input aligned to the first contributing one); the stretch axis of a
// scale (scale_axis) as a rotation, the same way. Components are blended, never
// matrices, so mirrored nodes (negative scale factors) and stretch axes stay
// exact: a node to which only one input contributes is copied bit for bit, and
// blending a pose with itself at any weights gives it back up to float rounding
// (~1e−7); with two inputs of uniform weights (BlendJob) or a replace layer, a
// component both hold bit for bit comes out bit for bit. A node is animated in the result when a contributing input animates
// it; a node no contributing input animates keeps its Node::local in ComposeJob.
//
// Weights are normalised per node (only their ratios matter); negative and
// non-finite weights count as 0. No job allocates. Thread safety: jobs only read
// their inputs and write their outputs; distinct outputs may run concurrently.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

struct BlendInput {
  std::span<const NodeTransform> pose;  // one entry per node
  float weight = 1.f;
  std::span<const float> node_weights;  // empty: 1 for every node; else one factor per node
};

// output[i] = the weighted blend of inputs[k].pose[i] with weights
// weight_k · node_weights_k[i]. Where every weight is 0 the first input is copied.
// `output` may be one of the inputs' poses (each node is read before it is written).
struct BlendJob {
  std::span<const BlendInput> inputs;
  std::span<NodeTransform> output;

  // At least one input; every pose, node_weights (when given) and the output sized
  // alike.
  bool Validate() const;
  bool Run() const;  // false (writing nothing) when !Validate()
};

// A layer over `base`, in place. Per node w = weight · mask[i] (mask empty: 1):
//   replace (reference empty): w <= 0 keeps base exactly, w >= 1 copies the layer,
//     otherwise blends base and layer with weights 1 − w and w (BlendJob's rules);
//   additive (reference = the layer clip's first frame, ClipSet::first_frame()):
//     base plus w times the layer's difference from the reference: translation
//     + w·(t − t_ref), rotation · nlerp(1, q_ref⁻¹·q, w), scale · mix(1, s / s_ref, w)
//     (a zero reference scale factor contributes 1), the stretch axis turned like the
//     rotation.
//     Nodes the layer does not animate, and w <= 0, keep base exactly.
struct LayerJob {
  std::span<NodeTransform> base;
  std::span<const NodeTransform> layer;
  float weight = 1.f;
  std::span<const float> mask;                // empty, or one weight per node (0..1)
  std::span<const NodeTransform> reference;   // empty: replace; else additive

  bool Validate() const;  // spans sized alike (mask and reference empty or sized)
  bool Run() const;       // false (writing nothing) when !Validate()
};

// Per-node weights of a mask: 1 for every node under an `include` root (the root
// too), 0 under an `exclude` root (which wins), 0 elsewhere (docs character.md
// "masks[]"). Indices out of range are ignored. Allocates (built once).
std::vector<float> mask_weights(const Scene& model, std::span<const std::int32_t> include,
                                std::span<const std::int32_t> exclude = {});

// smoothstep(0, 1, u): the crossfade weight at fraction u of a transition (clamped).
float smoothstep01(double u);

}  // namespace asekit::anim
