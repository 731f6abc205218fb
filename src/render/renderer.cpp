#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>

#include "asekit/anim/pose.h"
#include "asekit/anim/vertex_anim.h"
#include "gl_internal.h"

namespace asekit::render {

namespace {

constexpr int kMaxLights = 8;

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_col;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
out vec3 v_pos;
out vec3 v_nrm;
out vec2 v_uv;
out vec4 v_col;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_pos = w.xyz;
  v_nrm = u_normal_matrix * a_nrm;
  v_uv = a_uv;
  v_col = a_col;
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
uniform vec3 u_ambient, u_diffuse, u_specular;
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
  if (u_has_tex != 0) {
    vec3 t = texture(u_tex, v_uv * u_uv_tiling + u_uv_offset).rgb;
    kd = mix(kd, t, u_tex_amount);
    ka = mix(ka, t, u_tex_amount);
  }
  if (u_use_vertex_color != 0) {
    kd *= to_linear(v_col.rgb);
    ka *= to_linear(v_col.rgb);
  }
  vec3 ks = to_linear(u_specular) * u_shine_strength;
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
  c += kd * u_self_illum;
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

GLuint link(const char* vs, const char* fs, std::string* log) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, log);
  if (!v) return 0;
  const GLuint f = compile(GL_FRAGMENT_SHADER, fs, log);
  if (!f) {
    glDeleteShader(v);
    return 0;
  }
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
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
};

}  // namespace

struct Renderer::Impl {
  GLuint mesh_prog = 0, line_prog = 0;
  GLuint line_vao = 0, line_vbo = 0;
  std::size_t line_capacity = 0;  // in vertices; grows, never shrinks
  LineBatch lines;
  std::vector<DrawCmd> opaque, transparent;
  std::vector<LightData> lights;
  struct {
    GLint model, normal_matrix, view_proj, ambient, diffuse, specular, shine_exp, shine_strength, self_illum,
        opacity, use_vertex_color, has_tex, tex, tex_amount, uv_tiling, uv_offset, eye, ambient_light,
        light_count, light_pos, light_color, light_spot, light_hot, flat_color, encode_srgb;
  } u{};
  GLint line_view_proj = -1, line_encode = -1;

  ~Impl() {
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
  m.mesh_prog = link(kMeshVs, kMeshFs, error);
  m.line_prog = link(kLineVs, kLineFs, error);
  if (!m.mesh_prog || !m.line_prog) return nullptr;
  const GLuint p = m.mesh_prog;
  auto loc = [p](const char* name) { return glGetUniformLocation(p, name); };
  m.u = {loc("u_model"), loc("u_normal_matrix"), loc("u_view_proj"), loc("u_ambient"), loc("u_diffuse"),
         loc("u_specular"), loc("u_shine_exp"), loc("u_shine_strength"), loc("u_self_illum"), loc("u_opacity"),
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

  // Collect submesh draws.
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
      const Vec3 center = transform_point(wm, mesh.bounds.empty() ? Vec3(0.f) : (mesh.bounds.min + mesh.bounds.max) * 0.5f);
      const float depth = glm::dot(center - eye, view_axis);
      for (const Submesh& sub : mesh.submeshes) {
        if (sub.index_count == 0) continue;
        const bool transparent = sub.material != kNone &&
                                 sc.materials[static_cast<std::size_t>(sub.material)].opacity < 0.999f;
        (transparent ? m.transparent : m.opaque).push_back({&di, i, mi, &sub, depth});
      }
    }
  }
  std::stable_sort(m.transparent.begin(), m.transparent.end(),
                   [](const DrawCmd& a, const DrawCmd& b) { return a.depth > b.depth; });

  glUseProgram(m.mesh_prog);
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
    const Mat4 wm = di.placement * di.worlds[c.node];
    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(wm)));
    glUniformMatrix4fv(m.u.model, 1, GL_FALSE, glm::value_ptr(wm));
    glUniformMatrix3fv(m.u.normal_matrix, 1, GL_FALSE, glm::value_ptr(nm));
    glUniform4fv(m.u.flat_color, 1, glm::value_ptr(flat));
    bool two_sided = false;
    if (flat.a <= 0.f) {
      Vec3 amb(0.f), dif(0.7f), spec(0.f);
      float shine = 0.f, strength = 0.f, self = 0.f, opacity = 1.f;
      const SceneGpu::Texture* tex = nullptr;
      if (c.sub->material != kNone) {
        const auto mi = static_cast<std::size_t>(c.sub->material);
        const Material& mat = sc.materials[mi];
        amb = mat.ambient;
        dif = mat.diffuse;
        spec = mat.specular;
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
    const SceneGpu::MeshBuffers& mb = g.meshes_[c.mesh];
    GLuint vao = mb.vao;
    if (mb.animated && di.dynamic && di.dynamic->model_ == &g && c.mesh < di.dynamic->meshes_.size() &&
        di.dynamic->meshes_[c.mesh].vao) {
      vao = di.dynamic->meshes_[c.mesh].vao;
    }
    glBindVertexArray(vao);
    if (!mb.has_uv) glVertexAttrib2f(kAttrUv, 0.f, 0.f);
    if (!mb.has_color) glVertexAttrib4f(kAttrColor, 1.f, 1.f, 1.f, 1.f);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(c.sub->index_count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<std::size_t>(c.sub->first_index) * sizeof(std::uint32_t)));
    ++stats_.draw_calls;
    stats_.triangles += c.sub->index_count / 3;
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

}  // namespace asekit::render
