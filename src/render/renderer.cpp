// Renderer: its programs, and the order of a frame (draw list, passes,
// overlays; renderer_impl.h names the steps and where each lives).
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

#include "asekit/anim/vertex_anim.h"
#include "asekit/render/testing.h"
#include "renderer_impl.h"
#include "shaders.h"

namespace asekit::render {

namespace {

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

// The mesh vertex shader with the palette size (and the instanced switch) filled in.
std::string mesh_vs_source(bool instanced) {
  std::string src = shaders::kMeshVert;
  const std::size_t eol = src.find('\n');
  src.insert(eol + 1, "#define PALETTE " + std::to_string(kPaletteCapacity) + "\n" +
                          (instanced ? "#define INSTANCED 1\n" : ""));
  return src;
}

// Vertex animation: one upload per instance per frame, into buffers
// allocated when the instance was created.
void update_dynamic(const SceneGpu& model, double time_s, std::vector<Vec3>& pos, std::vector<Vec3>& nrm,
                    std::vector<InstanceGpu::Dynamic>& dyn) {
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
}


}  // namespace

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

void MeshProgram::locate() {
  auto loc = [this](const char* name) { return glGetUniformLocation(id, name); };
  model = loc("u_model");
  normal_matrix = loc("u_normal_matrix");
  view_proj = loc("u_view_proj");
  ambient = loc("u_ambient");
  diffuse = loc("u_diffuse");
  specular = loc("u_specular");
  emissive = loc("u_emissive");
  shine_exp = loc("u_shine_exp");
  shine_strength = loc("u_shine_strength");
  self_illum = loc("u_self_illum");
  opacity = loc("u_opacity");
  use_vertex_color = loc("u_use_vertex_color");
  has_tex = loc("u_has_tex");
  tex = loc("u_tex");
  tex_amount = loc("u_tex_amount");
  uv_tiling = loc("u_uv_tiling");
  uv_offset = loc("u_uv_offset");
  eye = loc("u_eye");
  ambient_light = loc("u_ambient_light");
  light_count = loc("u_light_count");
  light_pos = loc("u_light_pos");
  light_color = loc("u_light_color");
  light_spot = loc("u_light_spot");
  light_hot = loc("u_light_hot");
  flat_color = loc("u_flat_color");
  encode_srgb = loc("u_encode_srgb");
  skinned = loc("u_skinned");
  weight_slot = loc("u_weight_slot");
  weight_mode = loc("u_weight_mode");
  instances = loc("u_instances");
  instance_base = loc("u_instance_base");
  instance_stride = loc("u_instance_stride");
}

Renderer::Impl::~Impl() {
  if (instance_tex) glDeleteTextures(1, &instance_tex);
  if (instance_tbo) glDeleteBuffers(1, &instance_tbo);
  if (palette_ubo) glDeleteBuffers(1, &palette_ubo);
  if (tf_prog) glDeleteProgram(tf_prog);
  if (separate_prog.id) glDeleteProgram(separate_prog.id);
  if (instanced_prog.id) glDeleteProgram(instanced_prog.id);
  if (line_prog) glDeleteProgram(line_prog);
  if (line_vbo) glDeleteBuffers(1, &line_vbo);
  if (line_vao) glDeleteVertexArrays(1, &line_vao);
}

namespace {

bool link_programs(Renderer::Impl& m, std::string* error) {
  const std::string vs = mesh_vs_source(false), ivs = mesh_vs_source(true);
  m.separate_prog.id = link(vs.c_str(), shaders::kMeshFrag, error);
  m.instanced_prog.id = link(ivs.c_str(), shaders::kMeshFrag, error);
  m.line_prog = link(shaders::kLineVert, shaders::kLineFrag, error);
  m.tf_prog = link(vs.c_str(), nullptr, error, {"v_pos", "v_nrm"});
  if (!m.separate_prog.id || !m.instanced_prog.id || !m.line_prog || !m.tf_prog) return false;
  for (GLuint prog : {m.separate_prog.id, m.tf_prog}) {
    const GLuint block = glGetUniformBlockIndex(prog, "Palette");
    if (block != GL_INVALID_INDEX) glUniformBlockBinding(prog, block, kPaletteBinding);
  }
  m.separate_prog.locate();
  m.instanced_prog.locate();
  m.tf_model = glGetUniformLocation(m.tf_prog, "u_model");
  m.tf_normal_matrix = glGetUniformLocation(m.tf_prog, "u_normal_matrix");
  m.tf_view_proj = glGetUniformLocation(m.tf_prog, "u_view_proj");
  m.tf_skinned = glGetUniformLocation(m.tf_prog, "u_skinned");
  m.tf_weight_slot = glGetUniformLocation(m.tf_prog, "u_weight_slot");
  m.line_view_proj = glGetUniformLocation(m.line_prog, "u_view_proj");
  m.line_encode = glGetUniformLocation(m.line_prog, "u_encode_srgb");
  return true;
}

// The palette uniform buffer, the instance buffer texture and the line buffers.
void create_buffers(Renderer::Impl& m) {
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
  GLint max_texels = 65536;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
  m.max_texels = static_cast<std::size_t>(std::max(65536, max_texels));
  glGenBuffers(1, &m.instance_tbo);
  glBindBuffer(GL_TEXTURE_BUFFER, m.instance_tbo);
  m.instance_capacity = 4096 * 4 * sizeof(float);
  glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(m.instance_capacity), nullptr, GL_DYNAMIC_DRAW);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  glGenTextures(1, &m.instance_tex);
  glBindTexture(GL_TEXTURE_BUFFER, m.instance_tex);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, m.instance_tbo);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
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
}

// Binds the framebuffer and clears it; returns the camera as the passes use it.
FrameView begin_frame(Context& ctx, const FrameSettings& s) {
  const int w = ctx.width(), h = ctx.height();
  const float aspect = static_cast<float>(w) / static_cast<float>(std::max(1, h));
  FrameView v;
  v.encode = !ctx.srgb_framebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer());
  glViewport(0, 0, w, h);
  if (!v.encode) glEnable(GL_FRAMEBUFFER_SRGB);
  // With GL_FRAMEBUFFER_SRGB the clear colour is linear and gets encoded.
  const Vec3 bg = v.encode ? s.background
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
  v.view_proj = s.camera.projection(aspect) * s.camera.view;
  v.eye = s.camera.eye;
  v.view_axis = -Vec3(glm::inverse(s.camera.view)[2]);
  return v;
}

}  // namespace

void Renderer::Impl::update_vertex_animation(std::span<const DrawInstance> instances) {
  for (const DrawInstance& di : instances) {
    if (di.model && di.dynamic && di.dynamic->model_ == di.model && di.model->has_vertex_animation() &&
        di.dynamic->uploaded_time_s_ != di.time_s) {
      update_dynamic(*di.model, di.time_s, di.dynamic->scratch_positions_, di.dynamic->scratch_normals_,
                     di.dynamic->meshes_);
      di.dynamic->uploaded_time_s_ = di.time_s;
    }
  }
}

std::unique_ptr<Renderer> Renderer::create(std::string* error) {
  std::unique_ptr<Renderer> r(new Renderer());
  r->impl_ = std::make_unique<Impl>();
  if (!link_programs(*r->impl_, error)) return nullptr;
  create_buffers(*r->impl_);
  return r;
}

Renderer::~Renderer() = default;

void Renderer::render(Context& ctx, const FrameSettings& s, std::span<const DrawInstance> instances) {
  Impl& m = *impl_;
  stats_ = {};
  m.bound_program = 0;
  FrameView v = begin_frame(ctx, s);
  m.update_vertex_animation(instances);
  m.collect_lights(s, instances, v);
  m.build_draw_list(s, instances, v);
  m.upload_palettes();
  m.bind_block(0);
  m.upload_instances();
  glActiveTexture(GL_TEXTURE0 + kInstanceTextureUnit);
  glBindTexture(GL_TEXTURE_BUFFER, m.instance_tex);
  glActiveTexture(GL_TEXTURE0);
  m.set_frame_uniforms(m.instanced_prog, s, v);
  m.set_frame_uniforms(m.separate_prog, s, v);

  m.draw_surfaces(s, stats_);
  m.draw_edges(s, stats_);
  m.draw_selection(s, stats_);
  m.draw_line_overlays(s, instances, v, stats_);

  glBindVertexArray(0);
  glUseProgram(0);
  glActiveTexture(GL_TEXTURE0 + kInstanceTextureUnit);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glActiveTexture(GL_TEXTURE0);
  if (!v.encode) glDisable(GL_FRAMEBUFFER_SRGB);
}

bool RendererTesting::skin_on_gpu(Renderer& renderer, Context& ctx, const SceneGpu& model, std::size_t mesh,
                                  std::span<const Mat4> worlds, std::span<Vec3> out_positions,
                                  std::span<Vec3> out_normals, float* copies_max_diff) {
  Renderer::Impl& m = *renderer.impl_;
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
  m.bound_program = m.tf_prog;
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
  m.bound_program = 0;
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

void RendererTesting::set_max_instance_texels(Renderer& renderer, std::size_t texels) {
  renderer.impl_->max_texels = texels;
}

}  // namespace asekit::render
