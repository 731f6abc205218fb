// Internal to asekit_render: the GL-side definitions behind renderer.h.
#pragma once

#include <epoxy/gl.h>

#include <string>
#include <vector>

#include "asekit/render/renderer.h"

namespace asekit::render {

// Vertex layout of the mesh program: interleaved position + normal (binding
// shared by static and per-instance dynamic buffers), then uv and colour.
inline constexpr GLuint kAttrPosition = 0, kAttrNormal = 1, kAttrUv = 2, kAttrColor = 3;

struct SceneGpu::MeshBuffers {
  GLuint vao = 0;
  GLuint pos_nrm = 0, uv = 0, color = 0, ibo = 0;
  GLsizei vertex_count = 0;
  bool has_uv = false, has_color = false, animated = false;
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
