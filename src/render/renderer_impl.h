// Internal to asekit_render: the state behind Renderer and the steps of one
// frame, split by file:
//   renderer.cpp  — programs, the order of a frame (Renderer::render), the
//                   transform-feedback test seam;
//   draw_list.cpp — lights, the draw list with its bone palettes (separate
//                   draws) and per-instance records (instanced draws);
//   passes.cpp    — material state, the surface / edge / selection passes and
//                   the line overlays.
#pragma once

#include <glm/mat3x3.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "gl_internal.h"

namespace asekit::render {

inline constexpr int kMaxLights = 8;
inline constexpr GLint kInstanceTextureUnit = 1;  // u_instances (unit 0: the diffuse map)
// Texels of an instance record before its joints: model matrix (4), normal matrix (3).
inline constexpr std::uint32_t kRecordHeaderTexels = 7;
inline constexpr std::uint32_t kJointTexels = 7;  // bone matrix (4), bone normal matrix (3)

struct LightData {
  Vec4 pos;    // w = 0: direction of travel
  Vec3 color;  // linear
  Vec4 spot{0.f, 0.f, -1.f, -2.f};
  float hot = 1.f;
};

// Uniform locations of one variant of the mesh program.
struct MeshProgram {
  GLuint id = 0;
  GLint model = -1, normal_matrix = -1, view_proj = -1, ambient = -1, diffuse = -1, specular = -1, emissive = -1,
        shine_exp = -1, shine_strength = -1, self_illum = -1, opacity = -1, use_vertex_color = -1, has_tex = -1,
        tex = -1, tex_amount = -1, uv_tiling = -1, uv_offset = -1, eye = -1, ambient_light = -1, light_count = -1,
        light_pos = -1, light_color = -1, light_spot = -1, light_hot = -1, flat_color = -1, encode_srgb = -1,
        skinned = -1, weight_slot = -1, weight_mode = -1;
  GLint instances = -1, instance_base = -1, instance_stride = -1;  // the instanced variant only
  void locate();  // fills the locations from `id`
};

// The records of one instanced draw: instance i's at texel base + i * stride.
struct InstanceRegion {
  std::uint32_t base = 0, stride = 0;
};

// One submesh draw, collected so transparent ones can be sorted.
struct DrawCmd {
  const DrawInstance* inst;  // separate: the instance; instanced: the first of the run
  std::size_t node;
  std::size_t mesh;
  const Submesh* sub;
  float depth;  // distance along the view axis (for back-to-front sorting)
  // Separate, skinned: the palette block of the mesh's batch 0 (per frame), and
  // the block step between batches (0: every batch uses one block, the bind pose).
  std::int32_t palette_block = -1;
  std::uint32_t block_step = 1;
  // Instanced (instance_count > 0): regions[region + b] holds skin batch b's
  // records (one region when rigid).
  std::uint32_t instance_count = 0;
  std::uint32_t region = 0;
};

// The camera as the passes use it.
struct FrameView {
  Mat4 view_proj{1.f};
  Vec3 eye{0.f};
  Vec3 view_axis{0.f, 0.f, -1.f};
  bool encode = false;  // the shaders encode sRGB (the framebuffer does not)
  Vec3 ambient_light{0.12f};
};

struct Renderer::Impl {
  MeshProgram separate_prog;   // separate draws: uniforms and the palette block
  MeshProgram instanced_prog;  // instanced draws: records in the instance buffer texture
  GLuint bound_program = 0;
  GLuint line_prog = 0;
  GLuint line_vao = 0, line_vbo = 0;
  std::size_t line_capacity = 0;  // in vertices; grows, never shrinks
  GLint line_view_proj = -1, line_encode = -1;
  LineBatch lines;
  std::vector<DrawCmd> opaque, transparent;
  std::vector<LightData> lights;
  // Bone palettes of separate draws: one block per skinned batch per frame, in
  // one uniform buffer that only grows (no reallocation once large enough).
  GLuint palette_ubo = 0;
  std::size_t palette_capacity = 0;  // bytes
  std::size_t block_stride = kPaletteBlockBytes;
  std::vector<float> palette_staging;
  std::vector<Mat4> palette;
  std::vector<glm::mat3> normal_palette;
  std::size_t blocks = 0;
  // Instance records of instanced draws: RGBA32F texels in one buffer texture
  // that only grows; a frame needing more than max_texels draws separately.
  GLuint instance_tbo = 0, instance_tex = 0;
  std::size_t instance_capacity = 0;  // bytes
  std::vector<float> instance_staging;
  std::vector<InstanceRegion> regions;
  std::size_t texels = 0;
  std::size_t max_texels = 65536;  // GL 3.3's guaranteed minimum until queried
  // Transform feedback program: the mesh vertex shader alone.
  GLuint tf_prog = 0;
  GLint tf_model = -1, tf_normal_matrix = -1, tf_view_proj = -1, tf_skinned = -1, tf_weight_slot = -1;

  ~Impl();

  // renderer.cpp
  void update_vertex_animation(std::span<const DrawInstance> instances);

  // draw_list.cpp
  void collect_lights(const FrameSettings& s, std::span<const DrawInstance> instances, FrameView& v);
  void build_draw_list(const FrameSettings& s, std::span<const DrawInstance> instances, const FrameView& v);
  void add_separate(const DrawInstance& di, std::size_t node, bool only_uninstanced, const FrameView& v);
  bool add_instanced(std::span<const DrawInstance> run, std::size_t node);
  // The skin palette of `mb` at `worlds` into `palette` / `normal_palette` (identities when `bind`).
  void compute_palette(const Scene& sc, const SceneGpu::MeshBuffers& mb, std::span<const Mat4> worlds, bool bind);
  // Appends one block per batch of `mb` (one when `bind`); returns the first block's index.
  std::int32_t add_palette(const Scene& sc, const SceneGpu::MeshBuffers& mb, std::span<const Mat4> worlds, bool bind);
  void upload_palettes();
  void upload_instances();
  void bind_block(std::size_t block) const;

  // passes.cpp
  void use(const MeshProgram& p);
  bool set_material(const MeshProgram& p, const SceneGpu& g, const DrawCmd& c);  // true: two-sided
  void set_frame_uniforms(const MeshProgram& p, const FrameSettings& s, const FrameView& v);
  void draw_cmd(const DrawCmd& c, const Vec4& flat, const FrameSettings& s, FrameStats& stats);
  void draw_surfaces(const FrameSettings& s, FrameStats& stats);
  void draw_edges(const FrameSettings& s, FrameStats& stats);
  void draw_selection(const FrameSettings& s, FrameStats& stats);
  void draw_line_overlays(const FrameSettings& s, std::span<const DrawInstance> instances, const FrameView& v,
                          FrameStats& stats);
  void draw_lines(const std::vector<LineVertex>& v);
};

// True when instanced draws take `sub` of mesh `mb` (else it is drawn per
// instance: transparent submeshes are sorted back to front, vertex-animated
// meshes have per-instance buffers).
bool instanceable(const Scene& sc, const SceneGpu::MeshBuffers& mb, const Submesh& sub);

// Skinned on the GPU (a skin with batches); its node matrix is then not applied.
inline bool is_skinned(const SceneGpu::MeshBuffers& mb) { return mb.skin >= 0 && !mb.batches.empty(); }

float srgb_to_linear(float c);

}  // namespace asekit::render
