// asekit/render/renderer.h — draws Scenes at poses with OpenGL 3.3 core.
//
// The renderer consumes a Scene plus per-node world matrices (from
// asekit/anim/pose.h or anim::Instance) and never reads files other than the
// textures a Scene's materials resolved. Split as a shared model and cheap clones:
//   SceneGpu    — the GPU buffers and textures of one Scene, shared by every
//                 instance drawn from it (one upload per model);
//   InstanceGpu — what one instance needs on top: buffers for vertex-animated
//                 meshes, allocated once and updated in place each frame;
//   Renderer    — shaders and overlay buffers; render() draws a frame, its
//                 instances one by one or instanced (FrameSettings::instancing).
// Scene axes: any, but cameras and the grid assume Y up, so import with
// Axes::kGL. Lighting is computed in linear light from the material's colours
// (taken as sRGB), and written sRGB-encoded.
// Ownership: a SceneGpu keeps a pointer to its Scene, which must outlive it.
// Thread safety: all GL objects belong to the context current at creation;
// create, use and destroy them on that context's thread with it current.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/render/camera.h"
#include "asekit/render/context.h"
#include "asekit/scene/scene.h"

namespace asekit::render {

class SceneGpu;
class InstanceGpu;

struct Overlays {
  bool grid = true;        // ground grid at the model's lowest point, spacing scaled to its size
  bool axes = false;       // world X/Y/Z axes at the origin (red, green, blue)
  bool wireframe = false;  // mesh edges over the shaded model
  bool skeleton = false;   // lines from each node to its parent, joint markers
  bool bounds = false;     // each mesh node's box
  bool normals = false;    // vertex normals as short lines
  bool gizmos = true;      // helpers, shapes, cameras and lights as line gizmos
  std::int32_t selected = kNone;  // node drawn highlighted (edges, box; its joint and bones in the skeleton), or kNone
};

// How DrawInstances that share a model are drawn (FrameSettings::instancing).
//   kSeparate:  each instance's submeshes one after another, per-instance
//               uniforms (model matrix, bone palette block): draw calls grow
//               with the instance count.
//   kInstanced: each run of consecutive instances with the same model is drawn
//               with one instanced draw per submesh (per skin batch), the
//               per-instance model matrices and bone palettes read by
//               gl_InstanceID from a buffer texture (GL 3.3 core). Transparent
//               submeshes (sorted back to front) and vertex-animated meshes
//               (per-instance buffers) are still drawn per instance, as is a
//               frame whose records exceed GL_MAX_TEXTURE_BUFFER_SIZE. The
//               image equals kSeparate's (within the golden tolerance;
//               tests/render); FrameStats counts fewer draw calls.
enum class InstanceDrawing { kSeparate, kInstanced };

struct FrameSettings {
  ViewCamera camera;
  Vec3 background{0.20f, 0.22f, 0.25f};  // sRGB, 0..1
  bool shaded = true;                    // false: wireframe only (with overlays)
  bool file_lights = true;               // use the scene's lights when it has any
  bool backface_culling = true;          // cull back faces of single-sided materials
  Overlays overlays;
  // Bone weight colours: a node index (a skin joint) colours skinned meshes by
  // each vertex's weight for that joint (blue 0 → green → red 1, lightly
  // shaded); meshes it does not influence show weight 0. kNone: normal shading.
  std::int32_t weight_joint = kNone;
  // Box the grid and gizmo sizes scale to (e.g. animated_bounds). Empty: the
  // instances' current posed bounds.
  Bounds scene_box;
  // More line segments to draw, world space, depth-tested, in `lines_color`
  // (sRGB): e.g. a character's hit volumes as wireframes.
  std::vector<std::pair<Vec3, Vec3>> lines;
  Vec4 lines_color{1.f, 0.85f, 0.2f, 1.f};
  InstanceDrawing instancing = InstanceDrawing::kSeparate;
};

// One model instance to draw. `worlds` has one matrix per Scene node (as
// PoseJob writes them); `placement` is applied on top (world' = placement · world).
struct DrawInstance {
  const SceneGpu* model = nullptr;
  std::span<const Mat4> worlds;
  Mat4 placement{1.f};
  double time_s = 0.0;            // for vertex animation
  InstanceGpu* dynamic = nullptr; // needed only when the model has vertex animation
  // Skinned meshes (Scene::skins) are skinned on the GPU with the palette
  // worlds[joint] · offset; their own node matrix is not applied (D3DX), only
  // `placement`. false: they are drawn at their bind pose (the rest mesh).
  bool skinning = true;
};

// GPU skinning: the bone palette is a uniform block of kPaletteCapacity
// matrices (plus their normal matrices: 112 bytes a joint, 14 KiB in all, under
// GL 3.3's guaranteed 16 KiB block). A skin with more joints than the palette
// size SceneGpu::create was given is split at upload into batches of at most
// that many joints (per submesh, triangles taken in order; the corners of a
// batch's triangles are copied into the batch with its own joint numbering).
inline constexpr std::uint32_t kPaletteCapacity = 128;
inline constexpr std::uint32_t kMinPaletteSize = 12;  // 3 corners × 4 influences: one triangle always fits

struct FrameStats {
  std::uint32_t draw_calls = 0;  // an instanced draw counts once
  std::uint64_t triangles = 0;   // over all instances
};

class SceneGpu {
 public:
  // Uploads meshes and loads textures (materials' TextureMap::resolved). A map
  // that cannot be loaded uses a checker texture and reports one warning
  // "render.texture" naming the path tried into `diags` (per distinct path);
  // maps without a resolved path are reported only when `warn_unresolved`.
  // `palette_size` (clamped to kMinPaletteSize..kPaletteCapacity): the most
  // joints one skinned draw may reference; larger skins are split (tests pass
  // a small size to exercise the split).
  static std::unique_ptr<SceneGpu> create(const Scene& scene, Diagnostics& diags, bool warn_unresolved = true,
                                          std::uint32_t palette_size = kPaletteCapacity);
  ~SceneGpu();
  SceneGpu(const SceneGpu&) = delete;
  SceneGpu& operator=(const SceneGpu&) = delete;

  const Scene& scene() const { return *scene_; }
  bool has_vertex_animation() const;
  // Textures that fell back to the checker (paths as tried, or as written when unresolved).
  const std::vector<std::string>& missing_textures() const { return missing_; }
  // Skinning batches of Scene mesh `mesh` (0 when not skinned), and the number
  // of vertices uploaded for it (more than the mesh's when a split copied
  // corners into several batches).
  std::size_t skin_batch_count(std::size_t mesh) const;
  std::size_t uploaded_vertex_count(std::size_t mesh) const;

  struct MeshBuffers;
  struct Texture;

 private:
  SceneGpu() = default;
  friend class Renderer;
  friend struct RendererTesting;
  friend class InstanceGpu;
  const Scene* scene_ = nullptr;
  std::vector<MeshBuffers> meshes_;
  std::vector<Texture> textures_;             // per Scene material: its diffuse map, or empty
  std::vector<std::string> missing_;
  std::uint32_t checker_ = 0;
};

class InstanceGpu {
 public:
  // Allocates the dynamic buffers for the model's vertex-animated meshes.
  static std::unique_ptr<InstanceGpu> create(const SceneGpu& model);
  ~InstanceGpu();
  InstanceGpu(const InstanceGpu&) = delete;
  InstanceGpu& operator=(const InstanceGpu&) = delete;

  struct Dynamic;

 private:
  InstanceGpu() = default;
  friend class Renderer;
  const SceneGpu* model_ = nullptr;
  std::vector<Dynamic> meshes_;  // per Scene mesh (empty entries for static meshes)
  std::vector<Vec3> scratch_positions_, scratch_normals_;
  double uploaded_time_s_ = -1e300;
};

class Renderer {
 public:
  // Compiles the shaders; null with the GL info log in *error on failure.
  static std::unique_ptr<Renderer> create(std::string* error);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws one frame into ctx.framebuffer() (ctx current), clearing it first.
  // Does not swap. Instances with a null model are skipped.
  void render(Context& ctx, const FrameSettings& settings, std::span<const DrawInstance> instances);
  const FrameStats& stats() const { return stats_; }

  struct Impl;

 private:
  friend struct RendererTesting;  // the project's test seams (src/render/testing, not installed)
  Renderer() = default;
  std::unique_ptr<Impl> impl_;
  FrameStats stats_;
};

}  // namespace asekit::render
