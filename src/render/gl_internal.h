// Internal to asekit_render: the GL-side definitions behind renderer.h.
#pragma once

#include <epoxy/gl.h>

#include <string>
#include <vector>

#include "asekit/render/renderer.h"

namespace asekit::render {

// Vertex layout of the mesh program: interleaved position + normal (binding
// shared by static and per-instance dynamic buffers), then uv and colour.
// Skinned meshes add joint indices (u16 x4, batch-local) and weights.
inline constexpr GLuint kAttrPosition = 0, kAttrNormal = 1, kAttrUv = 2, kAttrColor = 3, kAttrJoints = 4,
                        kAttrWeights = 5;
inline constexpr GLuint kPaletteBinding = 0;  // uniform block binding of the bone palette
// Bytes of one palette block: kPaletteCapacity mat4, then as many std140 mat3 (3 vec4 each).
inline constexpr std::size_t kPaletteBlockBytes = kPaletteCapacity * (16 + 12) * sizeof(float);

// One skinned draw range: a submesh's triangles that reference at most the
// palette size's joints. `joints` maps batch-local joint numbers to Skin::joints indices.
struct SkinBatch {
  std::vector<std::uint32_t> joints;
  std::uint32_t first_index = 0, index_count = 0;   // into the mesh's ibo
  std::uint32_t first_vertex = 0, vertex_count = 0; // the vertices the batch's indices use
};

struct SceneGpu::MeshBuffers {
  GLuint vao = 0;
  GLuint pos_nrm = 0, uv = 0, color = 0, ibo = 0;
  GLsizei vertex_count = 0;  // uploaded vertices (with a split: the batches' copies)
  bool has_uv = false, has_color = false, animated = false;
  // Skinning (skin >= 0): joint / weight buffer, batches per submesh
  // (sub_batches[s] .. sub_batches[s + 1]); with a split, source_vertex maps
  // each uploaded vertex to its Scene mesh vertex (empty: identity).
  std::int32_t skin = -1;
  GLuint joints = 0, weights = 0;
  std::vector<SkinBatch> batches;
  std::vector<std::uint32_t> sub_batches;
  std::vector<std::uint32_t> source_vertex;
};

struct SceneGpu::Texture {
  GLuint id = 0;          // 0: no diffuse map
  bool checker = false;   // the map could not be loaded
  float amount = 1.f;
  Vec2 tiling{1.f}, offset{0.f};
};

struct InstanceGpu::Dynamic {
  GLuint vao = 0, pos_nrm = 0;
};

// Binds uv / colour / index buffers of `mb` and `pos_nrm` to the bound VAO.
// `planar`: pos_nrm holds all positions, then all normals (the per-instance
// dynamic layout, updated with two sub-uploads); else they are interleaved.
void setup_mesh_vao(const SceneGpu::MeshBuffers& mb, GLuint pos_nrm, bool planar);

// The line batches the overlays build each frame (positions in world space,
// colours sRGB).
struct LineVertex {
  Vec3 p;
  Vec4 c;
};
struct LineBatch {
  std::vector<LineVertex> depth_tested;
  std::vector<LineVertex> on_top;  // drawn without the depth test (skeleton, selection)
  void clear() {
    depth_tested.clear();
    on_top.clear();
  }
};

void build_overlays(const FrameSettings& s, std::span<const DrawInstance> instances, const Bounds& box,
                    LineBatch& out);

}  // namespace asekit::render
