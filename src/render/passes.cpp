// The frame's passes over the draw list (shaded surfaces, edges, the
// selection) and the line overlays; the GL state each draw needs.
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

#include "renderer_impl.h"

namespace asekit::render {

namespace {

void draw_range(std::uint32_t first_index, std::uint32_t index_count, std::uint32_t instances, FrameStats& stats) {
  const void* offset = reinterpret_cast<const void*>(static_cast<std::size_t>(first_index) * sizeof(std::uint32_t));
  if (instances > 0) {
    glDrawElementsInstanced(GL_TRIANGLES, static_cast<GLsizei>(index_count), GL_UNSIGNED_INT, offset,
                            static_cast<GLsizei>(instances));
  } else {
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(index_count), GL_UNSIGNED_INT, offset);
  }
  ++stats.draw_calls;
  stats.triangles += std::uint64_t{index_count / 3} * std::max(1u, instances);
}

}  // namespace

// The material uniforms of a shaded draw; true when the material is two-sided.
bool Renderer::Impl::set_material(const MeshProgram& p, const SceneGpu& g, const DrawCmd& c) {
  const Scene& sc = g.scene();
  Vec3 amb(0.f), dif(0.7f), spec(0.f), emi(0.f);
  float shine = 0.f, strength = 0.f, self = 0.f, opacity = 1.f;
  bool two_sided = false;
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
  } else if (const auto& wire = sc.nodes[c.node].wireframe_color) {
    // Objects without a material show their wire colour, as in Max.
    dif = *wire;
    amb = dif;
  }
  glUniform3fv(p.ambient, 1, glm::value_ptr(amb));
  glUniform3fv(p.diffuse, 1, glm::value_ptr(dif));
  glUniform3fv(p.specular, 1, glm::value_ptr(spec));
  glUniform3fv(p.emissive, 1, glm::value_ptr(emi));
  // Max's glossiness (0..1) as a Blinn exponent: 0 → 2, 1 → 1024.
  glUniform1f(p.shine_exp, std::pow(2.f, 1.f + 9.f * std::clamp(shine, 0.f, 1.f)));
  glUniform1f(p.shine_strength, std::max(0.f, strength));
  glUniform1f(p.self_illum, std::clamp(self, 0.f, 1.f));
  glUniform1f(p.opacity, opacity);
  glUniform1i(p.has_tex, tex ? 1 : 0);
  glUniform1i(p.use_vertex_color, g.meshes_[c.mesh].has_color ? 1 : 0);
  if (tex) {
    glBindTexture(GL_TEXTURE_2D, tex->id);
    glUniform1f(p.tex_amount, tex->checker ? 1.f : tex->amount);
    glUniform2fv(p.uv_tiling, 1, glm::value_ptr(tex->tiling));
    glUniform2fv(p.uv_offset, 1, glm::value_ptr(tex->offset));
  }
  return two_sided;
}

void Renderer::Impl::use(const MeshProgram& p) {
  if (bound_program == p.id) return;
  glUseProgram(p.id);
  bound_program = p.id;
}

void Renderer::Impl::set_frame_uniforms(const MeshProgram& p, const FrameSettings& s, const FrameView& v) {
  use(p);
  glUniform1i(p.weight_mode, s.weight_joint != kNone ? 1 : 0);
  glUniform1i(p.weight_slot, -1);
  glUniformMatrix4fv(p.view_proj, 1, GL_FALSE, glm::value_ptr(v.view_proj));
  glUniform3fv(p.eye, 1, glm::value_ptr(v.eye));
  glUniform3fv(p.ambient_light, 1, glm::value_ptr(v.ambient_light));
  glUniform1i(p.encode_srgb, v.encode ? 1 : 0);
  glUniform1i(p.tex, 0);
  if (p.instances >= 0) glUniform1i(p.instances, kInstanceTextureUnit);
  const int nl = static_cast<int>(lights.size());
  glUniform1i(p.light_count, nl);
  for (int i = 0; i < nl; ++i) {
    const LightData& l = lights[static_cast<std::size_t>(i)];
    glUniform4fv(p.light_pos + i, 1, glm::value_ptr(l.pos));
    glUniform3fv(p.light_color + i, 1, glm::value_ptr(l.color));
    glUniform4fv(p.light_spot + i, 1, glm::value_ptr(l.spot));
    glUniform1f(p.light_hot + i, l.hot);
  }
}

// flat: a > 0 draws unlit edges / highlight in that colour.
void Renderer::Impl::draw_cmd(const DrawCmd& c, const Vec4& flat, const FrameSettings& s, FrameStats& stats) {
  const DrawInstance& di = *c.inst;
  const SceneGpu& g = *di.model;
  const Scene& sc = g.scene();
  const SceneGpu::MeshBuffers& mb = g.meshes_[c.mesh];
  const bool is_instanced = c.instance_count > 0;
  const MeshProgram& p = is_instanced ? instanced_prog : separate_prog;
  use(p);
  const bool skinned = is_instanced ? is_skinned(mb) : c.palette_block >= 0;
  if (!is_instanced) {
    const Mat4 wm = skinned ? di.placement : di.placement * di.worlds[c.node];
    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(wm)));
    glUniformMatrix4fv(p.model, 1, GL_FALSE, glm::value_ptr(wm));
    glUniformMatrix3fv(p.normal_matrix, 1, GL_FALSE, glm::value_ptr(nm));
  }
  glUniform4fv(p.flat_color, 1, glm::value_ptr(flat));
  const bool two_sided = flat.a <= 0.f && set_material(p, g, c);
  if (two_sided || !s.backface_culling || flat.a > 0.f) {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  }
  GLuint vao = mb.vao;
  if (!is_instanced && mb.animated && di.dynamic && di.dynamic->model_ == &g && c.mesh < di.dynamic->meshes_.size() &&
      di.dynamic->meshes_[c.mesh].vao) {
    vao = di.dynamic->meshes_[c.mesh].vao;
  }
  glBindVertexArray(vao);
  if (!mb.has_uv) glVertexAttrib2f(kAttrUv, 0.f, 0.f);
  if (!mb.has_color) glVertexAttrib4f(kAttrColor, 1.f, 1.f, 1.f, 1.f);
  glUniform1i(p.skinned, skinned ? 1 : 0);
  if (!skinned) {
    glUniform1i(p.weight_slot, -1);
    if (is_instanced) {
      glUniform1i(p.instance_base, static_cast<GLint>(regions[c.region].base));
      glUniform1i(p.instance_stride, static_cast<GLint>(regions[c.region].stride));
    }
    draw_range(c.sub->first_index, c.sub->index_count, c.instance_count, stats);
    return;
  }
  const auto si = static_cast<std::size_t>(c.sub - sc.meshes[c.mesh].submeshes.data());
  if (si + 1 >= mb.sub_batches.size()) return;
  const Skin& skin = sc.skins[static_cast<std::size_t>(mb.skin)];
  for (std::uint32_t b = mb.sub_batches[si]; b < mb.sub_batches[si + 1]; ++b) {
    const SkinBatch& batch = mb.batches[b];
    if (is_instanced) {
      glUniform1i(p.instance_base, static_cast<GLint>(regions[c.region + b].base));
      glUniform1i(p.instance_stride, static_cast<GLint>(regions[c.region + b].stride));
    } else {
      bind_block(static_cast<std::size_t>(c.palette_block) + b * c.block_step);
    }
    std::int32_t slot = -1;
    if (s.weight_joint != kNone) {
      for (std::size_t k = 0; k < batch.joints.size(); ++k) {
        if (skin.joints[batch.joints[k]] == s.weight_joint) slot = static_cast<std::int32_t>(k);
      }
    }
    glUniform1i(p.weight_slot, slot);
    draw_range(batch.first_index, batch.index_count, c.instance_count, stats);
  }
}

void Renderer::Impl::draw_surfaces(const FrameSettings& s, FrameStats& stats) {
  if (!s.shaded) return;
  // Push filled surfaces back a little so edges drawn on top are not hidden.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.f, 1.f);
  for (const DrawCmd& c : opaque) draw_cmd(c, Vec4(0.f), s, stats);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (const DrawCmd& c : transparent) draw_cmd(c, Vec4(0.f), s, stats);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_POLYGON_OFFSET_FILL);
}

void Renderer::Impl::draw_edges(const FrameSettings& s, FrameStats& stats) {
  if (!s.overlays.wireframe && s.shaded) return;
  glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
  for (const std::vector<DrawCmd>* list : {&opaque, &transparent}) {
    for (const DrawCmd& c : *list) {
      const Node& n = c.inst->model->scene().nodes[c.node];
      const Vec3 wc = n.wireframe_color.value_or(Vec3(0.85f, 0.9f, 1.f));
      draw_cmd(c, s.shaded ? Vec4(0.05f, 0.05f, 0.05f, 1.f) : Vec4(wc, 1.f), s, stats);
    }
  }
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
}

// The selected node's edges in orange, over everything.
void Renderer::Impl::draw_selection(const FrameSettings& s, FrameStats& stats) {
  if (s.overlays.selected == kNone) return;
  glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
  glDisable(GL_DEPTH_TEST);
  for (const std::vector<DrawCmd>* list : {&opaque, &transparent}) {
    for (const DrawCmd& c : *list) {
      if (static_cast<std::int32_t>(c.node) == s.overlays.selected) draw_cmd(c, Vec4(1.f, 0.55f, 0.1f, 1.f), s, stats);
    }
  }
  glEnable(GL_DEPTH_TEST);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
}

void Renderer::Impl::draw_line_overlays(const FrameSettings& s, std::span<const DrawInstance> instances,
                                        const FrameView& v, FrameStats& stats) {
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
  build_overlays(s, instances, box, lines);
  glDisable(GL_CULL_FACE);
  glUseProgram(line_prog);
  bound_program = line_prog;
  glUniformMatrix4fv(line_view_proj, 1, GL_FALSE, glm::value_ptr(v.view_proj));
  glUniform1i(line_encode, v.encode ? 1 : 0);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  draw_lines(lines.depth_tested);
  glDisable(GL_DEPTH_TEST);
  draw_lines(lines.on_top);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  stats.draw_calls += (lines.depth_tested.empty() ? 0 : 1) + (lines.on_top.empty() ? 0 : 1);
}

void Renderer::Impl::draw_lines(const std::vector<LineVertex>& v) {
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

}  // namespace asekit::render
