// pose_eval.h (private to asekit_anim) — the per-node arithmetic of the pose
// jobs (pose.cpp) and of ClipSet's one-pass sample-and-compose (clip_set.cpp),
// inline, so that every path composes with the same operations in the same order
// and their results agree bit for bit.
#pragma once

#include <cstdint>
#include <type_traits>

#include "asekit/anim/pose.h"
#include "asekit/anim/sampling.h"
#include "asekit/core/axes.h"
#include "asekit/core/math.h"
#include "lanes.h"
#include "track_eval.h"

namespace asekit::anim::detail {

using Source = PoseBindings::Source;

// world = parent * local when local's last row-vector column is (0,0,0,1): the
// same sums in the same order as glm's 4x4 product, without the terms that
// multiply those zeros, a column at a time.
// `out` must not alias `parent` or `local`.
[[gnu::always_inline]] inline void mul_affine(const Mat4& parent, const Mat4& local, Mat4& out) {
  const F4 q0 = column(parent, 0), q1 = column(parent, 1), q2 = column(parent, 2);
  for (int j = 0; j < 3; ++j)
    set_column(out, j, q0 * splat(local[j][0]) + q1 * splat(local[j][1]) + q2 * splat(local[j][2]));
  set_column(out, 3, q0 * splat(local[3][0]) + q1 * splat(local[3][1]) + q2 * splat(local[3][2]) + column(parent, 3));
}

[[gnu::always_inline]] inline void compose_world(const Mat4& parent, const Mat4& local, bool affine_local,
                                                 Mat4& out) {
  if (affine_local) {
    mul_affine(parent, local, out);
  } else {
    out = parent * local;
  }
}

// worlds[i] from its parent's world (null: a root, or a parent outside the
// node list, which the importer never writes). With the file-order fallback a
// parent listed after its child contributes the world this buffer held before.
[[gnu::always_inline]] inline void set_world(const Mat4* parent, const Mat4& local, bool affine_local, Mat4& out) {
  if (parent) {
    compose_world(*parent, local, affine_local, out);
  } else {
    out = local;
  }
}

// The upper 3x3 of an affine local: glm column j (= Max row j) in lanes 0–2 of
// c[j], lane 3 zero.
struct Cols {
  F4 c[3];
};

[[gnu::always_inline]] inline Cols sr_cols(const Quat& r, const Vec3& s) {
  const SrRows a = sr_rows(r, s);
  Cols out;
  for (int j = 0; j < 3; ++j) out.c[j] = F4{a.m[j][0], a.m[j][1], a.m[j][2], 0.f};
  return out;
}

// locals[i] = the affine local with upper 3x3 `a` and translation p, and
// worlds[i] = parent * locals[i] (the same sums as mul_affine), from the
// columns while they are in registers: storing a matrix and reading it back as
// vectors stalls on store forwarding. A null parent makes the world the local.
[[gnu::always_inline]] inline void compose_cols_world(const Cols& a, const Vec3& p, const Mat4* parent,
                                                      Mat4& local, Mat4& world) {
  const F4 t{p.x, p.y, p.z, 1.f};
  for (int j = 0; j < 3; ++j) set_column(local, j, xyz0(a.c[j]));
  set_column(local, 3, t);
  if (!parent) {
    for (int j = 0; j < 3; ++j) set_column(world, j, xyz0(a.c[j]));
    set_column(world, 3, t);
    return;
  }
  const F4 q0 = column(*parent, 0), q1 = column(*parent, 1), q2 = column(*parent, 2);
  for (int j = 0; j < 3; ++j)
    set_column(world, j, q0 * splat(a.c[j][0]) + q1 * splat(a.c[j][1]) + q2 * splat(a.c[j][2]));
  set_column(world, 3, q0 * splat(p.x) + q1 * splat(p.y) + q2 * splat(p.z) + column(*parent, 3));
}

// compose_srt(p, r, s) as compose_cols_world.
[[gnu::always_inline]] inline void compose_srt_world(const Vec3& p, const Quat& r, const Vec3& s, const Mat4* parent,
                                                     Mat4& local, Mat4& world) {
  compose_cols_world(sr_cols(r, s), p, parent, local, world);
}

// The columns of glm's mat3 * mat3 with the same products and sums per entry,
// in the same order (column j = a[0]·b[j][0] + a[1]·b[j][1] + a[2]·b[j][2]), so
// the same bits.
[[gnu::always_inline]] inline Cols mul3_cols(const glm::mat3& a, const glm::mat3& b) {
  const F4 a0{a[0][0], a[0][1], a[0][2], 0.f}, a1{a[1][0], a[1][1], a[1][2], 0.f}, a2{a[2][0], a[2][1], a[2][2], 0.f};
  Cols r;
  for (int j = 0; j < 3; ++j) r.c[j] = a0 * splat(b[j][0]) + a1 * splat(b[j][1]) + a2 * splat(b[j][2]);
  return r;
}

inline glm::mat3 mul3(const glm::mat3& a, const glm::mat3& b) {
  const Cols c = mul3_cols(a, b);
  glm::mat3 r;
  for (int j = 0; j < 3; ++j) r[j] = glm::vec3(c.c[j][0], c.c[j][1], c.c[j][2]);
  return r;
}

// compose_local's stretch S = Rs⁻¹·diag(s)·Rs (asekit/scene/animation.h) with the
// same operations, so that a stretch computed once (a node whose scale and scale
// axis never change, PoseBindings) gives compose_local's matrix bit for bit.
inline glm::mat3 stretch_matrix(const Vec3& scale, const Quat& scale_axis) {
  const glm::mat3 rs = glm::mat3_cast(glm::conjugate(scale_axis));
  const glm::mat3 s(scale.x, 0.f, 0.f, 0.f, scale.y, 0.f, 0.f, 0.f, scale.z);
  return mul3(mul3(rs, s), glm::transpose(rs));
}

// The upper 3x3 of compose_local(p, r, s, sa) from stretch_matrix(s, sa).
[[gnu::always_inline]] inline Cols stretched_cols(const Quat& r, const glm::mat3& stretch) {
  return mul3_cols(glm::mat3_cast(glm::conjugate(r)), stretch);
}

inline bool is_affine(const Mat4& m) { return m[0][3] == 0.f && m[1][3] == 0.f && m[2][3] == 0.f && m[3][3] == 1.f; }

// convert_matrix(axes, compose(p, r, s, sa)) without touching the matrix: the
// basis change C is a signed permutation, so it maps the parts instead. A
// point (and the translation) maps like convert_point; scale factors follow
// the same permutation (the signs cancel in C⁻¹·diag(s)·C); a rotation keeps
// its angle and turns its axis like a point, negated when C mirrors (det −1),
// which is the same for the quaternion's vector part.
struct AxesMap {
  int source[3];  // component r of the image is sign[r] times component source[r]
  float sign[3];
  float det;

  explicit AxesMap(Axes axes) {
    glm::mat3 images;
    for (int k = 0; k < 3; ++k) {
      Vec3 unit(0.f);
      unit[k] = 1.f;
      images[k] = convert_point(axes, unit);
      for (int r = 0; r < 3; ++r)
        if (images[k][r] != 0.f) source[r] = k, sign[r] = images[k][r];
    }
    det = glm::determinant(images);
  }

  // Indexing through a pointer: glm's operator[] is a switch on the index.
  Vec3 point(const Vec3& v) const {
    const float* c = &v.x;
    return {sign[0] * c[source[0]], sign[1] * c[source[1]], sign[2] * c[source[2]]};
  }
  Vec3 scale(const Vec3& s) const {
    const float* c = &s.x;
    return {c[source[0]], c[source[1]], c[source[2]]};
  }
  Quat rotation(const Quat& q) const {
    const Vec3 axis = point(Vec3(q.x, q.y, q.z)) * det;
    return Quat(q.w, axis.x, axis.y, axis.z);
  }
};

inline const AxesMap* axes_map(Axes axes) {
  static const AxesMap kD3D(Axes::kD3D), kGL(Axes::kGL);
  switch (axes) {
    case Axes::kMax: return nullptr;
    case Axes::kD3D: return &kD3D;
    case Axes::kGL: return &kGL;
  }
  return nullptr;
}

// sample() for a kSampled / kLinear track with at least two keys, inline.
template <class Track>
[[gnu::always_inline]] inline auto interpolate(const Track& tr, float t, std::uint32_t* hint) {
  const float* times = tr.times_s.data();
  const auto n = static_cast<std::uint32_t>(tr.times_s.size());
  if (t <= times[0]) return tr.values[0];
  if (t >= times[n - 1]) return tr.values[n - 1];
  const std::uint32_t i = detail::find_segment(times, n, t, hint);
  const float t0 = times[i], t1 = times[i + 1];
  const float u = tr.interp == Interp::kSampled ? detail::sampled_u(t0, t1, tr.step_s, t) : (t - t0) / (t1 - t0);
  if constexpr (std::is_same_v<Track, QuatTrack>) {
    return detail::slerp_shortest(tr.values[i], tr.values[i + 1], u);
  } else {
    return glm::mix(tr.values[i], tr.values[i + 1], u);
  }
}

// A component that is not Source::kFixed.
template <class Track>
[[gnu::always_inline]] inline auto evaluate(Source source, const Track& tr, float t, std::uint32_t* hint) {
  return source == Source::kInterpolated ? interpolate(tr, t, hint) : sample(tr, t, hint);
}

// A tracked node's components at t (Max convention, animated): the plan's fixed
// ones (most scale tracks, many positions; tested inline so they cost no call),
// the others sampled with the track's four cursors `h` (null: none).
[[gnu::always_inline]] inline NodeTransform sample_parts(const PoseBindings::TrackPlan& plan, const NodeTracks& nt,
                                                         float t, std::uint32_t* h) {
  NodeTransform x;
  x.translation = plan.position == Source::kFixed ? plan.fixed_position
                                                  : evaluate(plan.position, nt.position, t, h ? h + 0 : nullptr);
  x.rotation = plan.rotation == Source::kFixed ? plan.fixed_rotation
                                               : evaluate(plan.rotation, nt.rotation, t, h ? h + 1 : nullptr);
  x.scale = plan.scale == Source::kFixed ? plan.fixed_scale : evaluate(plan.scale, nt.scale, t, h ? h + 2 : nullptr);
  x.scale_axis = plan.scale_axis == Source::kFixed ? plan.fixed_scale_axis
                                                   : evaluate(plan.scale_axis, nt.scale_axis, t, h ? h + 3 : nullptr);
  x.animated = true;
  return x;
}

// out = the rest components r, not animated, a field at a time (a NodeTransform
// made on the stack and copied whole stalls the next read: blend_eval.h's mix2).
[[gnu::always_inline]] inline void set_rest(NodeTransform& out, const TransformParts& r) {
  out.translation = r.position, out.rotation = r.rotation, out.scale = r.scale, out.scale_axis = r.scale_axis;
  out.animated = false;
}

// LocalPoseJob's sampling of each tracked node (a step with a plan) into
// out[node]; the node `root` (−1: none) has its translation replaced by
// adjust(translation) (the in-place root). Untracked nodes are left as they are.
template <class Adjust>
inline void sample_plans(const PoseBindings& pb, const Clip& clip, float t, std::uint32_t* hints, NodeTransform* out,
                         std::int32_t root, const Adjust& adjust) {
  const PoseBindings::TrackPlan* plans = pb.plans().data();
  for (const std::int32_t k : pb.sample_order()) {
    const PoseBindings::TrackPlan& plan = plans[k];
    const NodeTracks& nt = clip.tracks[plan.track];
    std::uint32_t* h = hints ? hints + 4 * static_cast<std::size_t>(plan.track) : nullptr;
    NodeTransform& o = out[plan.node];
    if (plan.simple) {
      o.translation = plan.position == Source::kFixed ? plan.fixed_position : interpolate(nt.position, t, h);
      o.rotation =
          plan.rotation == Source::kFixed ? plan.fixed_rotation : interpolate(nt.rotation, t, h ? h + 1 : nullptr);
      o.scale = plan.fixed_scale, o.scale_axis = plan.fixed_scale_axis;
      o.animated = true;
    } else {
      o = sample_parts(plan, nt, t, h);
    }
    if (plan.node == root) o.translation = adjust(o.translation);
  }
}

}  // namespace asekit::anim::detail
