// asekit/anim/skinning.h — linear blend skinning on the CPU (ozz-style jobs).
//
// Two steps, so that a GPU path can reuse the first and be compared with the
// second:
//   1. SkinPaletteJob: palette[j] = BoneWorld(skin.joints[j]) · offsets[j] in
//      row-vector terms, i.e. glm  worlds[joints[j]] * offsets[j]  — the matrix a
//      vertex shader's bone palette holds. A joint whose node is kNone (the rest
//      joint, asekit/scene/scene.h Skin) gets offsets[j] (identity). Optionally
//      also the normal matrices: the inverse transpose of each palette entry's
//      upper 3x3 (exact for non-uniform scale; falls back to the 3x3 itself when
//      singular).
//   2. SkinningJob: for each vertex v with joints j_k and weights w_k,
//        out_position = Σ w_k · (palette[j_k] * (v, 1))
//        out_normal   = normalize(Σ w_k · (normal_palette[j_k] * n))
//      (row-vector: Σ w_k · v · Offset · BoneWorld). Without a normal palette the
//      normals use each palette entry's upper 3x3 (right for rotations and
//      uniform scale, which is what X skeletons hold). The blended matrix is
//      built once per vertex (4 × 12 multiply-adds) and applied to the position
//      and the normal: straight-line float code over spans, which compilers
//      vectorise; no allocation, no branches on data except the index clamp.
// Spaces: the input positions are the rest mesh (Scene::meshes[skin.mesh]);
// the worlds come from asekit/anim/pose.h (Scene::axes); the output is world
// space. Joint indices ≥ palette size are clamped to 0 (the importer never
// writes them; the clamp keeps hostile data in bounds).
// Spans: callers may pass sub-ranges of a mesh (matching ranges of all per-
// vertex spans) to split the work across threads.
// Thread safety: Run() reads its inputs and writes its outputs only.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "asekit/core/math.h"
#include "asekit/scene/scene.h"

namespace asekit::anim {

struct SkinPaletteJob {
  const Skin* skin = nullptr;
  std::span<const Mat4> worlds;          // per Scene node (PoseJob output)
  std::span<Mat4> palette;               // ≥ skin->joints.size()
  std::span<glm::mat3> normal_palette;   // optional: empty, or ≥ skin->joints.size()

  bool Validate() const;
  bool Run() const;  // false (nothing written) when !Validate()
};

struct SkinningJob {
  std::span<const Mat4> palette;
  std::span<const glm::mat3> normal_palette;               // optional (empty: palette 3x3)
  std::span<const std::array<std::uint16_t, 4>> joint_indices;
  std::span<const Vec4> joint_weights;
  std::span<const Vec3> positions;                         // rest positions
  std::span<const Vec3> normals;                           // optional: empty, or one per vertex
  std::span<Vec3> out_positions;                           // one per vertex
  std::span<Vec3> out_normals;                             // needed iff normals is not empty

  // Non-empty palette; every per-vertex span the size of `positions`;
  // normal_palette empty or as long as the palette; normals and out_normals
  // both empty or both sized.
  bool Validate() const;
  bool Run() const;  // false (nothing written) when !Validate()
};

// Convenience for tools (allocates the palette; per-frame code should own the
// buffers and run the two jobs): skins `scene.meshes[skin.mesh]` with `worlds`
// (PoseJob output) into out_positions / out_normals (each one per render
// vertex; out_normals may be empty). False when the inputs do not fit.
bool skin_mesh(const Scene& scene, const Skin& skin, std::span<const Mat4> worlds, std::span<Vec3> out_positions,
               std::span<Vec3> out_normals = {});

// How far a skin's offsets are from the inverses of the given worlds: the
// largest |offset_j · world_j − I| entry over the joints (row-vector terms; glm
// world * offset). ≈ 0 when `worlds` hold the bind pose (as test_cube_text.x's
// frames do; tiny.x's do not, x-format.md). Rest joints (kNone) are skipped.
// Returns +inf when a joint's node is outside `worlds`.
float bind_pose_residual(const Skin& skin, std::span<const Mat4> worlds);

}  // namespace asekit::anim
