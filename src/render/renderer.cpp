#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/anim/vertex_anim.h"
#include "gl_internal.h"

namespace asekit::render {

namespace {

constexpr int kMaxLights = 8;

// Skinned meshes: Σ w_k · palette[j_k] · (v, 1) and Σ w_k · normal_palette[j_k] · n
// (asekit/anim/skinning.h), the palette holding the batch's joints; u_model is
// then the instance placement only. The same shader feeds transform feedback
// (Renderer::skin_on_gpu), so the tests compare exactly what is drawn.
const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_col;
layout(location = 4) in uvec4 a_joints;
layout(location = 5) in vec4 a_weights;
layout(std140) uniform Palette {
  mat4 u_bones[PALETTE];
  mat3 u_bone_normals[PALETTE];
};
uniform int u_skinned;
uniform int u_weight_slot;  // batch-local joint whose weight is shown, or -1
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
out vec3 v_pos;
out vec3 v_nrm;
out vec2 v_uv;
out vec4 v_col;
out float v_weight;
void main() {
  vec4 p = vec4(a_pos, 1.0);
  vec3 n = a_nrm;
  float ws = 0.0;
  if (u_skinned != 0) {
    vec3 sp = vec3(0.0), sn = vec3(0.0);
    for (int k = 0; k < 4; ++k) {
      uint j = min(a_joints[k], uint(PALETTE - 1));
      float wk = a_weights[k];
      sp += wk * (u_bones[j] * p).xyz;
      sn += wk * (u_bone_normals[j] * a_nrm);
      if (int(j) == u_weight_slot) ws += wk;
    }
    p = vec4(sp, 1.0);
    n = sn;
  }
  vec4 w = u_model * p;
  v_pos = w.xyz;
  v_nrm = u_normal_matrix * n;
  v_uv = a_uv;
  v_col = a_col;
  v_weight = ws;
  gl_Position = u_view_proj * w;
}
)";

// Blinn-Phong in linear light. Material colours are display (sRGB) values as
// 3ds Max shows them, so they are decoded first.
const char* kMeshFs = R"(#version 330 core
in vec3 v_pos;
in vec3 v_nrm;
in vec2 v_uv;
in vec4 v_col;
in float v_weight;
uniform int u_weight_mode;        // != 0: colour by v_weight (bone weight view)
uniform vec3 u_ambient, u_diffuse, u_specular;
uniform vec3 u_emissive;          // D3D emissive (X emissiveColor), scaled by the texture as fixed-function MODULATE does
uniform float u_shine_exp, u_shine_strength, u_self_illum, u_opacity;
uniform int u_use_vertex_color;
uniform int u_has_tex;
uniform sampler2D u_tex;
uniform float u_tex_amount;
uniform vec2 u_uv_tiling, u_uv_offset;
uniform vec3 u_eye;
uniform vec3 u_ambient_light;
uniform int u_light_count;
uniform vec4 u_light_pos[8];      // w = 0: xyz is the direction light travels
uniform vec3 u_light_color[8];
uniform vec4 u_light_spot[8];     // xyz: spot direction, w: cos(falloff / 2), or -2 when not a spot
uniform float u_light_hot[8];     // cos(hotspot / 2)
uniform vec4 u_flat_color;        // a > 0: unlit colour (wireframe, highlight)
uniform int u_encode_srgb;
out vec4 o_color;
vec3 to_linear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c)); }
vec3 to_srgb(vec3 c) { return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c)); }
void main() {
  if (u_flat_color.a > 0.0) {
    vec3 f = to_linear(u_flat_color.rgb);
    o_color = vec4(u_encode_srgb != 0 ? to_srgb(f) : f, 1.0);
    return;
  }
  vec3 n = normalize(v_nrm);
  if (!gl_FrontFacing) n = -n;
  vec3 kd = to_linear(u_diffuse);
  vec3 ka = to_linear(u_ambient);
  vec3 ke = to_linear(u_emissive);
  if (u_has_tex != 0) {
    vec3 t = texture(u_tex, v_uv * u_uv_tiling + u_uv_offset).rgb;
    kd = mix(kd, t, u_tex_amount);
    ka = mix(ka, t, u_tex_amount);
    ke *= mix(vec3(1.0), t, u_tex_amount);
  }
  if (u_use_vertex_color != 0) {
    kd *= to_linear(v_col.rgb);
    ka *= to_linear(v_col.rgb);
    ke *= to_linear(v_col.rgb);
  }
  vec3 ks = to_linear(u_specular) * u_shine_strength;
  if (u_weight_mode != 0) {
    float x = clamp(v_weight, 0.0, 1.0);
    vec3 heat = vec3(clamp(2.0 * x - 1.0, 0.0, 1.0), 1.0 - abs(2.0 * x - 1.0), clamp(1.0 - 2.0 * x, 0.0, 1.0));
    kd = to_linear(heat);
    ka = kd * 2.0;
    ks = vec3(0.0);
  }
  vec3 v = normalize(u_eye - v_pos);
  vec3 c = ka * u_ambient_light;
  for (int i = 0; i < u_light_count; ++i) {
    vec3 l;
    float atten = 1.0;
    if (u_light_pos[i].w == 0.0) {
      l = -normalize(u_light_pos[i].xyz);
    } else {
      l = normalize(u_light_pos[i].xyz - v_pos);
      if (u_light_spot[i].w > -1.5) {
        float cd = dot(-l, normalize(u_light_spot[i].xyz));
        atten = smoothstep(u_light_spot[i].w, max(u_light_hot[i], u_light_spot[i].w + 1e-4), cd);
      }
    }
    float ndl = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), u_shine_exp) : 0.0;
    c += atten * u_light_color[i] * (kd * ndl + ks * spec);
  }
  if (u_weight_mode == 0) c += kd * u_self_illum + ke;
  o_color = vec4(u_encode_srgb != 0 ? to_srgb(c) : c, u_opacity);
}
)";

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_col;
uniform mat4 u_view_proj;
out vec4 v_col;
void main() {
  v_col = a_col;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

const char* kLineFs = R"(#version 330 core
in vec4 v_col;
uniform int u_encode_srgb;
out vec4 o_color;
vec3 to_linear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c)); }
void main() {
  // Overlay colours are given as display (sRGB) values.
  o_color = vec4(u_encode_srgb != 0 ? v_col.rgb : to_linear(v_col.rgb), v_col.a);
}
)";

GLuint compile(GLenum type, const char* src, std::string* log) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char buf[4096];
    GLsizei n = 0;
    glGetShaderInfoLog(s, sizeof buf, &n, buf);
    if (log) *log = std::string("shader compile failed: ") + std::string(buf, static_cast<std::size_t>(n));
    glDeleteShader(s);
    return 0;
  }
  return s;
}

// `fs` null: a vertex-only program capturing `feedback` (transform feedback).
GLuint link(const char* vs, const char* fs, std::string* log, const std::vector<const char*>& feedback = {}) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, log);
  if (!v) return 0;
  const GLuint f = fs ? compile(GL_FRAGMENT_SHADER, fs, log) : 0;
  if (fs && !f) {
    glDeleteShader(v);
    return 0;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  if (f) glAttachShader(p, f);
  if (!feedback.empty()) {
    glTransformFeedbackVaryings(p, static_cast<GLsizei>(feedback.size()), feedback.data(), GL_INTERLEAVED_ATTRIBS);
  }
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char buf[4096];
    GLsizei n = 0;
    glGetProgramInfoLog(p, sizeof buf, &n, buf);
    if (log) *log = std::string("shader link failed: ") + std::string(buf, static_cast<std::size_t>(n));
    glDeleteProgram(p);
    return 0;
  }
  return p;
}

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

struct LightData {
  Vec4 pos;    // w = 0: direction of travel
  Vec3 color;  // linear
  Vec4 spot{0.f, 0.f, -1.f, -2.f};
  float hot = 1.f;
};

// One submesh draw, collected so transparent ones can be sorted.
struct DrawCmd {
  const DrawInstance* inst;
  std::size_t node;
  std::size_t mesh;
  const Submesh* sub;
  float depth;  // distance along the view axis (for back-to-front sorting)
  // Skinned: the palette block of the mesh's batch 0 (per frame), and the
  // block step between batches (0: every batch uses one block, the bind pose).
  std::int32_t palette_block = -1;
  std::uint32_t block_step = 1;
};

// The mesh vertex shader with the palette size filled in.
std::string mesh_vs_source() {
  std::string src = kMeshVs;
  const std::size_t eol = src.find('\n');
  src.insert(eol + 1, "#define PALETTE " + std::to_string(kPaletteCapacity) + "\n");
  return src;
}

constexpr std::size_t kNormalsOffset = kPaletteCapacity * 16;  // floats: where the mat3 array starts

// Writes a batch's palette block (std140: mat4 array, then mat3 columns padded to vec4).
void fill_block(float* block, const SkinBatch& b, std::span<const Mat4> palette,
                std::span<const glm::mat3> normals) {
  for (std::size_t i = 0; i < b.joints.size() && i < kPaletteCapacity; ++i) {
    const std::uint32_t j = b.joints[i];
    const Mat4& m = j < palette.size() ? palette[j] : Mat4(1.f);
    std::copy(glm::value_ptr(m), glm::value_ptr(m) + 16, block + i * 16);
    const glm::mat3 nm = j < normals.size() ? normals[j] : glm::mat3(1.f);
    float* dst = block + kNormalsOffset + i * 12;
    for (int c = 0; c < 3; ++c) {
      dst[c * 4 + 0] = nm[c][0];
      dst[c * 4 + 1] = nm[c][1];
      dst[c * 4 + 2] = nm[c][2];
      dst[c * 4 + 3] = 0.f;
    }
  }
}

}  // namespace

struct Renderer::Impl {
  GLuint mesh_prog = 0, line_prog = 0;
  GLuint line_vao = 0, line_vbo = 0;
  std::size_t line_capacity = 0;  // in vertices; grows, never shrinks
  LineBatch lines;
  std::vector<DrawCmd> opaque, transparent;
  std::vector<LightData> lights;
  struct {
    GLint model, normal_matrix, view_proj, ambient, diffuse, specular, emissive, shine_exp, shine_strength, self_illum,
        opacity, use_vertex_color, has_tex, tex, tex_amount, uv_tiling, uv_offset, eye, ambient_light,
        light_count, light_pos, light_color, light_spot, light_hot, flat_color, encode_srgb;
  } u{};
  GLint line_view_proj = -1, line_encode = -1;
  GLint u_skinned = -1, u_weight_slot = -1, u_weight_mode = -1;
  // Bone palettes: one block per skinned batch per frame, in one uniform
  // buffer that only grows (no reallocation once large enough).
  GLuint palette_ubo = 0;
  std::size_t palette_capacity = 0;  // bytes
  std::size_t block_stride = kPaletteBlockBytes;
  std::vector<float> palette_staging;
  std::vector<Mat4> palette;
  std::vector<glm::mat3> normal_palette;
  std::size_t blocks = 0;
  // Transform feedback program: the mesh vertex shader alone.
  GLuint tf_prog = 0;
  GLint tf_model = -1, tf_normal_matrix = -1, tf_view_proj = -1, tf_skinned = -1, tf_weight_slot = -1;

  // Appends one block per batch of `mb` skinned with `worlds` (identity when
  // `bind`) to the staging copy; returns the first block's index.
  std::int32_t add_palette(const Scene& sc, const SceneGpu::MeshBuffers& mb, std::span<const Mat4> worlds, bool bind) {
    const Skin& skin = sc.skins[static_cast<std::size_t>(mb.skin)];
    const std::size_t nj = skin.joints.size();
    if (palette.size() < nj) {
      palette.resize(nj);
      normal_palette.resize(nj);
    }
    const std::span<Mat4> pal(palette.data(), nj);
    const std::span<glm::mat3> npal(normal_palette.data(), nj);
    const anim::SkinPaletteJob job{&skin, worlds, pal, npal};
    if (bind || !job.Run()) {
      std::fill(pal.begin(), pal.end(), Mat4(1.f));
      std::fill(npal.begin(), npal.end(), glm::mat3(1.f));
    }
    const std::size_t count = bind ? 1 : mb.batches.size();
    const std::size_t floats = block_stride / sizeof(float);
    const auto first = static_cast<std::int32_t>(blocks);
    if (palette_staging.size() < (blocks + count) * floats) palette_staging.resize((blocks + count) * floats * 2);
    for (std::size_t b = 0; b < count; ++b) {
      fill_block(palette_staging.data() + (blocks + b) * floats, mb.batches[b], pal, npal);
    }
    blocks += count;
    return first;
  }

  void upload_palettes() {
    if (blocks == 0) return;
    const std::size_t bytes = blocks * block_stride;
    glBindBuffer(GL_UNIFORM_BUFFER, palette_ubo);
    if (bytes > palette_capacity) {
      palette_capacity = std::max(bytes, palette_capacity * 2);
      glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(palette_capacity), nullptr, GL_DYNAMIC_DRAW);
    }
    glBufferSubData(GL_UNIFORM_BUFFER, 0, static_cast<GLsizeiptr>(bytes), palette_staging.data());
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
  }

  void bind_block(std::size_t block) const {
    glBindBufferRange(GL_UNIFORM_BUFFER, kPaletteBinding, palette_ubo, static_cast<GLintptr>(block * block_stride),
                      static_cast<GLsizeiptr>(kPaletteBlockBytes));
  }

  ~Impl() {
    if (palette_ubo) glDeleteBuffers(1, &palette_ubo);
    if (tf_prog) glDeleteProgram(tf_prog);
    if (mesh_prog) glDeleteProgram(mesh_prog);
    if (line_prog) glDeleteProgram(line_prog);
    if (line_vbo) glDeleteBuffers(1, &line_vbo);
    if (line_vao) glDeleteVertexArrays(1, &line_vao);
  }

  void draw_lines(const std::vector<LineVertex>& v) {
    if (v.empty()) return;
    glBindVertexArray(line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    if (v.size() > line_capacity) {
      line_capacity = std::max(v.size(), line_capacity * 2);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(line_capacity * sizeof(LineVertex)), nullptr,
                   GL_DYNAMIC_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(v.size() * sizeof(LineVertex)), v.data());
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(v.size()));
  }
};

std::unique_ptr<Renderer> Renderer::create(std::string* error) {
  std::unique_ptr<Renderer> r(new Renderer());
  r->impl_ = std::make_unique<Impl>();
  Impl& m = *r->impl_;
  const std::string vs = mesh_vs_source();
  m.mesh_prog = link(vs.c_str(), kMeshFs, error);
  m.line_prog = link(kLineVs, kLineFs, error);
  m.tf_prog = link(vs.c_str(), nullptr, error, {"v_pos", "v_nrm"});
  if (!m.mesh_prog || !m.line_prog || !m.tf_prog) return nullptr;
  for (GLuint prog : {m.mesh_prog, m.tf_prog}) {
    const GLuint block = glGetUniformBlockIndex(prog, "Palette");
    if (block != GL_INVALID_INDEX) glUniformBlockBinding(prog, block, kPaletteBinding);
  }
  m.u_skinned = glGetUniformLocation(m.mesh_prog, "u_skinned");
  m.u_weight_slot = glGetUniformLocation(m.mesh_prog, "u_weight_slot");
  m.u_weight_mode = glGetUniformLocation(m.mesh_prog, "u_weight_mode");
  m.tf_model = glGetUniformLocation(m.tf_prog, "u_model");
  m.tf_normal_matrix = glGetUniformLocation(m.tf_prog, "u_normal_matrix");
  m.tf_view_proj = glGetUniformLocation(m.tf_prog, "u_view_proj");
  m.tf_skinned = glGetUniformLocation(m.tf_prog, "u_skinned");
  m.tf_weight_slot = glGetUniformLocation(m.tf_prog, "u_weight_slot");
  GLint align = 16;
  glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &align);
  const auto a = static_cast<std::size_t>(std::max(16, align));
  m.block_stride = (kPaletteBlockBytes + a - 1) / a * a;
  // Always something bound at the palette binding (a block of identities is
  // written on first use); sized for a few blocks up front.
  glGenBuffers(1, &m.palette_ubo);
  glBindBuffer(GL_UNIFORM_BUFFER, m.palette_ubo);
  m.palette_capacity = 4 * m.block_stride;
  glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(m.palette_capacity), nullptr, GL_DYNAMIC_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  const GLuint p = m.mesh_prog;
  auto loc = [p](const char* name) { return glGetUniformLocation(p, name); };
  m.u = {loc("u_model"), loc("u_normal_matrix"), loc("u_view_proj"), loc("u_ambient"), loc("u_diffuse"),
         loc("u_specular"), loc("u_emissive"), loc("u_shine_exp"), loc("u_shine_strength"), loc("u_self_illum"), loc("u_opacity"),
         loc("u_use_vertex_color"), loc("u_has_tex"), loc("u_tex"), loc("u_tex_amount"), loc("u_uv_tiling"),
         loc("u_uv_offset"), loc("u_eye"), loc("u_ambient_light"), loc("u_light_count"), loc("u_light_pos"),
         loc("u_light_color"), loc("u_light_spot"), loc("u_light_hot"), loc("u_flat_color"),
         loc("u_encode_srgb")};
  m.line_view_proj = glGetUniformLocation(m.line_prog, "u_view_proj");
  m.line_encode = glGetUniformLocation(m.line_prog, "u_encode_srgb");
  glGenVertexArrays(1, &m.line_vao);
  glBindVertexArray(m.line_vao);
  glGenBuffers(1, &m.line_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.line_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                        reinterpret_cast<const void*>(offsetof(LineVertex, c)));
  glBindVertexArray(0);
  return r;
}

Renderer::~Renderer() = default;

namespace {

void update_dynamic(InstanceGpu& d, const SceneGpu& model, double time_s, std::vector<Vec3>& pos,
                    std::vector<Vec3>& nrm, std::vector<InstanceGpu::Dynamic>& dyn) {
  const Scene& scene = model.scene();
  for (std::size_t i = 0; i < scene.meshes.size() && i < dyn.size(); ++i) {
    if (!dyn[i].pos_nrm) continue;
    const Mesh& mesh = scene.meshes[i];
    const std::size_t n = mesh.positions.size();
    if (pos.size() < n || nrm.size() < n) continue;
    if (!anim::blend_snapshots(mesh, time_s, std::span<Vec3>(pos.data(), n), std::span<Vec3>(nrm.data(), n))) {
      continue;
    }
    glBindBuffer(GL_ARRAY_BUFFER, dyn[i].pos_nrm);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(n * sizeof(Vec3)), pos.data());
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(n * sizeof(Vec3)),
                    static_cast<GLsizeiptr>(n * sizeof(Vec3)), nrm.data());
  }
  (void)d;
}

}  // namespace

void Renderer::render(Context& ctx, const FrameSettings& s, std::span<const DrawInstance> instances) {
  Impl& m = *impl_;
  stats_ = {};
  const int w = ctx.width(), h = ctx.height();
  const float aspect = static_cast<float>(w) / static_cast<float>(std::max(1, h));
  const bool encode = !ctx.srgb_framebuffer();

  glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer());
  glViewport(0, 0, w, h);
  if (!encode) glEnable(GL_FRAMEBUFFER_SRGB);
  // With GL_FRAMEBUFFER_SRGB the clear colour is linear and gets encoded.
  const Vec3 bg = encode ? s.background
                         : Vec3(srgb_to_linear(s.background.r), srgb_to_linear(s.background.g),
                                srgb_to_linear(s.background.b));
  glClearColor(bg.r, bg.g, bg.b, 1.f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_BLEND);
  glEnable(GL_MULTISAMPLE);

  const Mat4 proj = s.camera.projection(aspect);
  const Mat4 view_proj = proj * s.camera.view;
  const Vec3 eye = s.camera.eye;
  const Vec3 view_axis = -Vec3(glm::inverse(s.camera.view)[2]);

  // Vertex animation: one upload per instance per frame, into buffers
  // allocated when the instance was created.
  for (const DrawInstance& di : instances) {
    if (di.model && di.dynamic && di.dynamic->model_ == di.model && di.model->has_vertex_animation() &&
        di.dynamic->uploaded_time_s_ != di.time_s) {
      update_dynamic(*di.dynamic, *di.model, di.time_s, di.dynamic->scratch_positions_,
                     di.dynamic->scratch_normals_, di.dynamic->meshes_);
      di.dynamic->uploaded_time_s_ = di.time_s;
    }
  }

  // Lights: the file's, else a head light and a fill that move with the camera.
  m.lights.clear();
  Vec3 ambient_light(0.12f);
  if (s.file_lights) {
    for (const DrawInstance& di : instances) {
      if (!di.model) continue;
      const Scene& sc = di.model->scene();
      for (std::size_t i = 0; i < sc.nodes.size() && m.lights.size() < kMaxLights; ++i) {
        const Node& n = sc.nodes[i];
        if (n.light == kNone || i >= di.worlds.size()) continue;
        const Light& l = sc.lights[static_cast<std::size_t>(n.light)];
        if (!l.enabled) continue;
        Mat4 wm = di.placement * di.worlds[i];
        if (l.has_target && l.target_node != kNone && static_cast<std::size_t>(l.target_node) < di.worlds.size()) {
          wm = anim::look_at_target(wm, di.placement * di.worlds[static_cast<std::size_t>(l.target_node)], sc.axes);
        }
        LightData ld;
        const Vec3 dir = anim::view_direction(wm, sc.axes);
        ld.color = Vec3(srgb_to_linear(l.color.r), srgb_to_linear(l.color.g), srgb_to_linear(l.color.b)) *
                   std::max(0.f, l.intensity);
        if (l.type == LightType::kDirectional) {
          ld.pos = Vec4(dir, 0.f);
        } else {
          ld.pos = Vec4(Vec3(wm[3]), 1.f);
          if (l.type == LightType::kSpot) {
            ld.spot = Vec4(dir, std::cos(std::clamp(l.falloff, 0.01f, 3.1f) * 0.5f));
            ld.hot = std::cos(std::clamp(std::min(l.hotspot, l.falloff), 0.f, 3.1f) * 0.5f);
          }
        }
        m.lights.push_back(ld);
      }
    }
    ambient_light = Vec3(0.08f);
  }
  if (m.lights.empty()) {
    const Mat4 inv_view = glm::inverse(s.camera.view);
    const Vec3 right(inv_view[0]), up(inv_view[1]);
    LightData head;
    // From above and left of the eye, so faces turned differently get
    // different shades (a pure head light makes boxes look flat); the fill
    // from the right keeps the far sides readable.
    head.pos = Vec4(glm::normalize(view_axis - 0.5f * up + 0.35f * right), 0.f);
    head.color = Vec3(0.9f);
    LightData fill;
    fill.pos = Vec4(glm::normalize(view_axis * 0.5f + up * 0.3f - right * 0.8f), 0.f);
    fill.color = Vec3(0.35f);
    m.lights = {head, fill};
    ambient_light = Vec3(0.12f);
  }

  // Collect submesh draws (and the skinned ones' palettes).
  m.blocks = 0;
  m.opaque.clear();
  m.transparent.clear();
  for (const DrawInstance& di : instances) {
    if (!di.model) continue;
    const Scene& sc = di.model->scene();
    if (di.worlds.size() < sc.nodes.size()) continue;
    for (std::size_t i = 0; i < sc.nodes.size(); ++i) {
      const Node& n = sc.nodes[i];
      if (n.mesh == kNone) continue;
      const auto mi = static_cast<std::size_t>(n.mesh);
      const Mesh& mesh = sc.meshes[mi];
      const Mat4 wm = di.placement * di.worlds[i];
      const SceneGpu::MeshBuffers& mb = di.model->meshes_[mi];
      const bool skinned = mb.skin >= 0 && !mb.batches.empty();
      // A skinned mesh is in world space already (its node matrix is not applied).
      const Vec3 center = transform_point(skinned ? di.placement : wm,
                                          mesh.bounds.empty() ? Vec3(0.f) : (mesh.bounds.min + mesh.bounds.max) * 0.5f);
      const float depth = glm::dot(center - eye, view_axis);
      std::int32_t block = -1;
      if (skinned) block = m.add_palette(sc, mb, di.worlds, !di.skinning);
      for (const Submesh& sub : mesh.submeshes) {
        if (sub.index_count == 0) continue;
        const bool transparent = sub.material != kNone &&
                                 sc.materials[static_cast<std::size_t>(sub.material)].opacity < 0.999f;
        (transparent ? m.transparent : m.opaque)
            .push_back({&di, i, mi, &sub, depth, block, di.skinning ? 1u : 0u});
      }
    }
  }
  std::stable_sort(m.transparent.begin(), m.transparent.end(),
                   [](const DrawCmd& a, const DrawCmd& b) { return a.depth > b.depth; });

  m.upload_palettes();
  m.bind_block(0);

  glUseProgram(m.mesh_prog);
  glUniform1i(m.u_weight_mode, s.weight_joint != kNone ? 1 : 0);
  glUniform1i(m.u_weight_slot, -1);
  glUniformMatrix4fv(m.u.view_proj, 1, GL_FALSE, glm::value_ptr(view_proj));
  glUniform3fv(m.u.eye, 1, glm::value_ptr(eye));
  glUniform3fv(m.u.ambient_light, 1, glm::value_ptr(ambient_light));
  glUniform1i(m.u.encode_srgb, encode ? 1 : 0);
  glUniform1i(m.u.tex, 0);
  const int nl = static_cast<int>(m.lights.size());
  glUniform1i(m.u.light_count, nl);
  for (int i = 0; i < nl; ++i) {
    const LightData& l = m.lights[static_cast<std::size_t>(i)];
    glUniform4fv(m.u.light_pos + i, 1, glm::value_ptr(l.pos));
    glUniform3fv(m.u.light_color + i, 1, glm::value_ptr(l.color));
    glUniform4fv(m.u.light_spot + i, 1, glm::value_ptr(l.spot));
    glUniform1f(m.u.light_hot + i, l.hot);
  }
  glActiveTexture(GL_TEXTURE0);

  // flat: a > 0 draws unlit edges / highlight in that colour.
  auto draw_cmd = [&](const DrawCmd& c, const Vec4& flat) {
    const DrawInstance& di = *c.inst;
    const SceneGpu& g = *di.model;
    const Scene& sc = g.scene();
    const Node& n = sc.nodes[c.node];
    const SceneGpu::MeshBuffers& mb = g.meshes_[c.mesh];
    const bool skinned = c.palette_block >= 0;
    const Mat4 wm = skinned ? di.placement : di.placement * di.worlds[c.node];
    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(wm)));
    glUniformMatrix4fv(m.u.model, 1, GL_FALSE, glm::value_ptr(wm));
    glUniformMatrix3fv(m.u.normal_matrix, 1, GL_FALSE, glm::value_ptr(nm));
    glUniform4fv(m.u.flat_color, 1, glm::value_ptr(flat));
    bool two_sided = false;
    if (flat.a <= 0.f) {
      Vec3 amb(0.f), dif(0.7f), spec(0.f), emi(0.f);
      float shine = 0.f, strength = 0.f, self = 0.f, opacity = 1.f;
      const SceneGpu::Texture* tex = nullptr;
      if (c.sub->material != kNone) {
        const auto mi = static_cast<std::size_t>(c.sub->material);
        const Material& mat = sc.materials[mi];
        amb = mat.ambient;
        dif = mat.diffuse;
        spec = mat.specular;
        emi = glm::clamp(mat.emissive, Vec3(0.f), Vec3(1.f));
        shine = mat.shine;
        strength = mat.shine_strength;
        self = mat.self_illum;
        opacity = std::clamp(mat.opacity, 0.f, 1.f);
        two_sided = mat.two_sided;
        if (mi < g.textures_.size() && g.textures_[mi].id) tex = &g.textures_[mi];
      } else if (n.wireframe_color) {
        // Objects without a material show their wire colour, as in Max.
        dif = *n.wireframe_color;
        amb = dif;
      }
      glUniform3fv(m.u.ambient, 1, glm::value_ptr(amb));
      glUniform3fv(m.u.diffuse, 1, glm::value_ptr(dif));
      glUniform3fv(m.u.specular, 1, glm::value_ptr(spec));
      glUniform3fv(m.u.emissive, 1, glm::value_ptr(emi));
      // Max's glossiness (0..1) as a Blinn exponent: 0 → 2, 1 → 1024.
      glUniform1f(m.u.shine_exp, std::pow(2.f, 1.f + 9.f * std::clamp(shine, 0.f, 1.f)));
      glUniform1f(m.u.shine_strength, std::max(0.f, strength));
      glUniform1f(m.u.self_illum, std::clamp(self, 0.f, 1.f));
      glUniform1f(m.u.opacity, opacity);
      glUniform1i(m.u.has_tex, tex ? 1 : 0);
      glUniform1i(m.u.use_vertex_color, g.meshes_[c.mesh].has_color ? 1 : 0);
      if (tex) {
        glBindTexture(GL_TEXTURE_2D, tex->id);
        glUniform1f(m.u.tex_amount, tex->checker ? 1.f : tex->amount);
        glUniform2fv(m.u.uv_tiling, 1, glm::value_ptr(tex->tiling));
        glUniform2fv(m.u.uv_offset, 1, glm::value_ptr(tex->offset));
      }
    }
    if (two_sided || !s.backface_culling || flat.a > 0.f) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
    }
    GLuint vao = mb.vao;
    if (mb.animated && di.dynamic && di.dynamic->model_ == &g && c.mesh < di.dynamic->meshes_.size() &&
        di.dynamic->meshes_[c.mesh].vao) {
      vao = di.dynamic->meshes_[c.mesh].vao;
    }
    glBindVertexArray(vao);
    if (!mb.has_uv) glVertexAttrib2f(kAttrUv, 0.f, 0.f);
    if (!mb.has_color) glVertexAttrib4f(kAttrColor, 1.f, 1.f, 1.f, 1.f);
    glUniform1i(m.u_skinned, skinned ? 1 : 0);
    if (!skinned) {
      glUniform1i(m.u_weight_slot, -1);
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(c.sub->index_count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<std::size_t>(c.sub->first_index) * sizeof(std::uint32_t)));
      ++stats_.draw_calls;
      stats_.triangles += c.sub->index_count / 3;
      return;
    }
    const auto si = static_cast<std::size_t>(c.sub - sc.meshes[c.mesh].submeshes.data());
    if (si + 1 >= mb.sub_batches.size()) return;
    const Skin& skin = sc.skins[static_cast<std::size_t>(mb.skin)];
    for (std::uint32_t b = mb.sub_batches[si]; b < mb.sub_batches[si + 1]; ++b) {
      const SkinBatch& batch = mb.batches[b];
      m.bind_block(static_cast<std::size_t>(c.palette_block) + b * c.block_step);
      std::int32_t slot = -1;
      if (s.weight_joint != kNone) {
        for (std::size_t k = 0; k < batch.joints.size(); ++k) {
          if (skin.joints[batch.joints[k]] == s.weight_joint) slot = static_cast<std::int32_t>(k);
        }
      }
      glUniform1i(m.u_weight_slot, slot);
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(batch.index_count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<std::size_t>(batch.first_index) * sizeof(std::uint32_t)));
      ++stats_.draw_calls;
      stats_.triangles += batch.index_count / 3;
    }
  };

  if (s.shaded) {
    // Push filled surfaces back a little so edges drawn on top are not hidden.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.f, 1.f);
    for (const DrawCmd& c : m.opaque) draw_cmd(c, Vec4(0.f));
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const DrawCmd& c : m.transparent) draw_cmd(c, Vec4(0.f));
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }
  if (s.overlays.wireframe || !s.shaded) {
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    auto edges = [&](const std::vector<DrawCmd>& cmds) {
      for (const DrawCmd& c : cmds) {
        const Node& n = c.inst->model->scene().nodes[c.node];
        const Vec3 wc = n.wireframe_color.value_or(Vec3(0.85f, 0.9f, 1.f));
        draw_cmd(c, s.shaded ? Vec4(0.05f, 0.05f, 0.05f, 1.f) : Vec4(wc, 1.f));
      }
    };
    edges(m.opaque);
    edges(m.transparent);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }
  if (s.overlays.selected != kNone) {
    // The selected node's edges in orange, over everything.
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glDisable(GL_DEPTH_TEST);
    for (const std::vector<DrawCmd>* list : {&m.opaque, &m.transparent}) {
      for (const DrawCmd& c : *list) {
        if (static_cast<std::int32_t>(c.node) == s.overlays.selected) draw_cmd(c, Vec4(1.f, 0.55f, 0.1f, 1.f));
      }
    }
    glEnable(GL_DEPTH_TEST);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }

  // Line overlays.
  Bounds box = s.scene_box;
  if (box.empty()) {
    for (const DrawInstance& di : instances) {
      if (!di.model) continue;
      Bounds b = posed_bounds(di.model->scene(), di.worlds);
      if (b.empty()) continue;
      for (int c = 0; c < 8; ++c) {
        box.add(transform_point(di.placement, Vec3((c & 1) ? b.max.x : b.min.x, (c & 2) ? b.max.y : b.min.y,
                                                   (c & 4) ? b.max.z : b.min.z)));
      }
    }
  }
  build_overlays(s, instances, box, m.lines);
  glDisable(GL_CULL_FACE);
  glUseProgram(m.line_prog);
  glUniformMatrix4fv(m.line_view_proj, 1, GL_FALSE, glm::value_ptr(view_proj));
  glUniform1i(m.line_encode, encode ? 1 : 0);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  m.draw_lines(m.lines.depth_tested);
  glDisable(GL_DEPTH_TEST);
  m.draw_lines(m.lines.on_top);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  stats_.draw_calls += (m.lines.depth_tested.empty() ? 0 : 1) + (m.lines.on_top.empty() ? 0 : 1);

  glBindVertexArray(0);
  glUseProgram(0);
  if (!encode) glDisable(GL_FRAMEBUFFER_SRGB);
}

bool Renderer::skin_on_gpu(Context& ctx, const SceneGpu& model, std::size_t mesh, std::span<const Mat4> worlds,
                           std::span<Vec3> out_positions, std::span<Vec3> out_normals, float* copies_max_diff) {
  Impl& m = *impl_;
  const Scene& sc = model.scene();
  if (mesh >= model.meshes_.size() || mesh >= sc.meshes.size()) return false;
  const SceneGpu::MeshBuffers& mb = model.meshes_[mesh];
  const std::size_t n = sc.meshes[mesh].positions.size();
  if (mb.skin < 0 || mb.batches.empty() || out_positions.size() != n || (!out_normals.empty() && out_normals.size() != n) ||
      worlds.size() < sc.nodes.size()) {
    return false;
  }
  // Draws need a complete framebuffer even with rasterisation off.
  glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer());
  m.blocks = 0;
  m.add_palette(sc, mb, worlds, false);
  m.upload_palettes();
  const auto uploaded = static_cast<std::size_t>(mb.vertex_count);
  GLuint tf = 0;
  glGenBuffers(1, &tf);
  glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, tf);
  glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(uploaded * 6 * sizeof(float)), nullptr,
               GL_STATIC_READ);
  glUseProgram(m.tf_prog);
  const Mat4 id(1.f);
  const glm::mat3 id3(1.f);
  glUniformMatrix4fv(m.tf_model, 1, GL_FALSE, glm::value_ptr(id));
  glUniformMatrix4fv(m.tf_view_proj, 1, GL_FALSE, glm::value_ptr(id));
  glUniformMatrix3fv(m.tf_normal_matrix, 1, GL_FALSE, glm::value_ptr(id3));
  glUniform1i(m.tf_skinned, 1);
  glUniform1i(m.tf_weight_slot, -1);
  glEnable(GL_RASTERIZER_DISCARD);
  glBindVertexArray(mb.vao);
  // Unsplit: every batch covers all vertices with the same joints, one pass.
  const std::size_t passes = mb.source_vertex.empty() ? 1 : mb.batches.size();
  for (std::size_t b = 0; b < passes; ++b) {
    const SkinBatch& batch = mb.batches[b];
    if (batch.vertex_count == 0) continue;
    m.bind_block(b);
    glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, tf,
                      static_cast<GLintptr>(std::size_t{batch.first_vertex} * 6 * sizeof(float)),
                      static_cast<GLsizeiptr>(std::size_t{batch.vertex_count} * 6 * sizeof(float)));
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, static_cast<GLint>(batch.first_vertex), static_cast<GLsizei>(batch.vertex_count));
    glEndTransformFeedback();
  }
  glDisable(GL_RASTERIZER_DISCARD);
  glBindVertexArray(0);
  glUseProgram(0);
  std::vector<float> back(uploaded * 6);
  glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, tf);
  glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, static_cast<GLsizeiptr>(back.size() * sizeof(float)),
                     back.data());
  glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
  glDeleteBuffers(1, &tf);
  std::vector<char> seen(n, 0);
  float worst = 0.f;
  for (std::size_t v = 0; v < uploaded; ++v) {
    const std::size_t src = mb.source_vertex.empty() ? v : mb.source_vertex[v];
    if (src >= n) continue;
    const Vec3 p(back[v * 6], back[v * 6 + 1], back[v * 6 + 2]);
    Vec3 nr(back[v * 6 + 3], back[v * 6 + 4], back[v * 6 + 5]);
    const float l = glm::length(nr);
    if (l > 1e-15f) nr /= l;
    if (seen[src]) worst = std::max(worst, glm::length(p - out_positions[src]));
    seen[src] = 1;
    out_positions[src] = p;
    if (!out_normals.empty()) out_normals[src] = nr;
  }
  if (copies_max_diff) *copies_max_diff = worst;
  return true;
}

}  // namespace asekit::render
