// The frame's draw list: which submeshes are drawn, in which order, with what
// per-draw data (bone palette blocks for separate draws, instance records for
// instanced ones), and the lights.
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "renderer_impl.h"

namespace asekit::render {

namespace {

constexpr std::size_t kNormalsOffset = kPaletteCapacity * 16;  // floats: where the block's mat3 array starts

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

// Writes a matrix as texels (4 for a mat4, 3 for a mat3: its columns), returns the end.
float* put(float* dst, const Mat4& m) { return std::copy(glm::value_ptr(m), glm::value_ptr(m) + 16, dst); }
float* put(float* dst, const glm::mat3& m) {
  for (int c = 0; c < 3; ++c) {
    *dst++ = m[c][0];
    *dst++ = m[c][1];
    *dst++ = m[c][2];
    *dst++ = 0.f;
  }
  return dst;
}

bool is_transparent(const Scene& sc, const Submesh& sub) {
  return sub.material != kNone && sc.materials[static_cast<std::size_t>(sub.material)].opacity < 0.999f;
}

std::uint32_t batch_joints(const SkinBatch& b) {
  return static_cast<std::uint32_t>(std::min<std::size_t>(b.joints.size(), kPaletteCapacity));
}

bool drawable(const DrawInstance& di) { return di.model && di.worlds.size() >= di.model->scene().nodes.size(); }

}  // namespace

bool instanceable(const Scene& sc, const SceneGpu::MeshBuffers& mb, const Submesh& sub) {
  return !mb.animated && !is_transparent(sc, sub);
}

void Renderer::Impl::collect_lights(const FrameSettings& s, std::span<const DrawInstance> instances, FrameView& v) {
  lights.clear();
  v.ambient_light = Vec3(0.12f);
  if (s.file_lights) {
    for (const DrawInstance& di : instances) {
      if (!di.model) continue;
      const Scene& sc = di.model->scene();
      for (std::size_t i = 0; i < sc.nodes.size() && lights.size() < kMaxLights; ++i) {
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
        lights.push_back(ld);
      }
    }
    v.ambient_light = Vec3(0.08f);
  }
  if (lights.empty()) {
    const Mat4 inv_view = glm::inverse(s.camera.view);
    const Vec3 right(inv_view[0]), up(inv_view[1]);
    LightData head;
    // From above and left of the eye, so faces turned differently get
    // different shades (a pure head light makes boxes look flat); the fill
    // from the right keeps the far sides readable.
    head.pos = Vec4(glm::normalize(v.view_axis - 0.5f * up + 0.35f * right), 0.f);
    head.color = Vec3(0.9f);
    LightData fill;
    fill.pos = Vec4(glm::normalize(v.view_axis * 0.5f + up * 0.3f - right * 0.8f), 0.f);
    fill.color = Vec3(0.35f);
    lights = {head, fill};
    v.ambient_light = Vec3(0.12f);
  }
}

void Renderer::Impl::build_draw_list(const FrameSettings& s, std::span<const DrawInstance> instances,
                                     const FrameView& v) {
  auto reset = [this] {
    blocks = 0;
    texels = 0;
    regions.clear();
    opaque.clear();
    transparent.clear();
  };
  reset();
  bool fits = s.instancing == InstanceDrawing::kInstanced;
  // Instanced: each run of consecutive instances of one model shares its draws.
  for (std::size_t first = 0; fits && first < instances.size();) {
    std::size_t end = first + 1;
    if (!drawable(instances[first])) {
      first = end;
      continue;
    }
    while (end < instances.size() && drawable(instances[end]) && instances[end].model == instances[first].model) ++end;
    const std::span<const DrawInstance> run = instances.subspan(first, end - first);
    const Scene& sc = run[0].model->scene();
    for (std::size_t i = 0; fits && i < sc.nodes.size(); ++i) {
      if (sc.nodes[i].mesh == kNone) continue;
      fits = add_instanced(run, i);
      for (const DrawInstance& di : run) add_separate(di, i, true, v);
    }
    first = end;
  }
  if (!fits) {
    reset();
    for (const DrawInstance& di : instances) {
      if (!drawable(di)) continue;
      for (std::size_t i = 0; i < di.model->scene().nodes.size(); ++i) add_separate(di, i, false, v);
    }
  }
  std::stable_sort(transparent.begin(), transparent.end(),
                   [](const DrawCmd& a, const DrawCmd& b) { return a.depth > b.depth; });
}

void Renderer::Impl::add_separate(const DrawInstance& di, std::size_t node, bool only_uninstanced,
                                  const FrameView& v) {
  const Scene& sc = di.model->scene();
  const Node& n = sc.nodes[node];
  if (n.mesh == kNone) return;
  const auto mi = static_cast<std::size_t>(n.mesh);
  const Mesh& mesh = sc.meshes[mi];
  const SceneGpu::MeshBuffers& mb = di.model->meshes_[mi];
  const Mat4 wm = di.placement * di.worlds[node];
  // A skinned mesh is in world space already (its node matrix is not applied).
  const Vec3 center = transform_point(is_skinned(mb) ? di.placement : wm,
                                      mesh.bounds.empty() ? Vec3(0.f) : (mesh.bounds.min + mesh.bounds.max) * 0.5f);
  const float depth = glm::dot(center - v.eye, v.view_axis);
  std::int32_t block = -1;
  for (const Submesh& sub : mesh.submeshes) {
    if (sub.index_count == 0 || (only_uninstanced && instanceable(sc, mb, sub))) continue;
    if (is_skinned(mb) && block < 0) block = add_palette(sc, mb, di.worlds, !di.skinning);
    (is_transparent(sc, sub) ? transparent : opaque)
        .push_back({&di, node, mi, &sub, depth, block, di.skinning ? 1u : 0u});
  }
}

// Records for every instance of `run` (one region per skin batch, or one when
// rigid) and one draw per instanceable submesh. False when the records would
// not fit the instance buffer texture.
bool Renderer::Impl::add_instanced(std::span<const DrawInstance> run, std::size_t node) {
  const SceneGpu& g = *run[0].model;
  const Scene& sc = g.scene();
  const auto mi = static_cast<std::size_t>(sc.nodes[node].mesh);
  const SceneGpu::MeshBuffers& mb = g.meshes_[mi];
  const Mesh& mesh = sc.meshes[mi];
  if (std::none_of(mesh.submeshes.begin(), mesh.submeshes.end(),
                   [&](const Submesh& sub) { return sub.index_count > 0 && instanceable(sc, mb, sub); })) {
    return true;
  }
  const auto first_region = static_cast<std::uint32_t>(regions.size());
  const std::size_t batches = is_skinned(mb) ? mb.batches.size() : 1;
  for (std::size_t b = 0; b < batches; ++b) {
    const std::uint32_t joints = is_skinned(mb) ? batch_joints(mb.batches[b]) : 0;
    const std::uint32_t stride = kRecordHeaderTexels + kJointTexels * joints;
    regions.push_back({static_cast<std::uint32_t>(texels), stride});
    texels += std::size_t{stride} * run.size();
  }
  if (texels > max_texels) return false;
  if (instance_staging.size() < texels * 4) instance_staging.resize(texels * 4 * 2);
  for (std::size_t k = 0; k < run.size(); ++k) {
    const DrawInstance& di = run[k];
    const Mat4 wm = is_skinned(mb) ? di.placement : di.placement * di.worlds[node];
    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(wm)));
    if (is_skinned(mb)) compute_palette(sc, mb, di.worlds, !di.skinning);
    for (std::size_t b = 0; b < batches; ++b) {
      const InstanceRegion& r = regions[first_region + b];
      float* dst = put(put(instance_staging.data() + (r.base + k * r.stride) * 4, wm), nm);
      if (!is_skinned(mb)) continue;
      const SkinBatch& batch = mb.batches[b];
      for (std::uint32_t q = 0; q < batch_joints(batch); ++q) {
        const std::uint32_t j = batch.joints[q];
        dst = put(put(dst, j < palette.size() ? palette[j] : Mat4(1.f)),
                  j < normal_palette.size() ? normal_palette[j] : glm::mat3(1.f));
      }
    }
  }
  for (const Submesh& sub : mesh.submeshes) {
    if (sub.index_count == 0 || !instanceable(sc, mb, sub)) continue;
    opaque.push_back({&run[0], node, mi, &sub, 0.f, -1, 1, static_cast<std::uint32_t>(run.size()), first_region});
  }
  return true;
}

void Renderer::Impl::compute_palette(const Scene& sc, const SceneGpu::MeshBuffers& mb, std::span<const Mat4> worlds,
                                     bool bind) {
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
}

std::int32_t Renderer::Impl::add_palette(const Scene& sc, const SceneGpu::MeshBuffers& mb,
                                         std::span<const Mat4> worlds, bool bind) {
  compute_palette(sc, mb, worlds, bind);
  const std::size_t nj = sc.skins[static_cast<std::size_t>(mb.skin)].joints.size();
  const std::span<const Mat4> pal(palette.data(), nj);
  const std::span<const glm::mat3> npal(normal_palette.data(), nj);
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

void Renderer::Impl::upload_palettes() {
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

void Renderer::Impl::upload_instances() {
  if (texels == 0) return;
  const std::size_t bytes = texels * 4 * sizeof(float);
  glBindBuffer(GL_TEXTURE_BUFFER, instance_tbo);
  if (bytes > instance_capacity) {
    instance_capacity = std::max(bytes, instance_capacity * 2);
    glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(instance_capacity), nullptr, GL_DYNAMIC_DRAW);
  }
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(bytes), instance_staging.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
}

void Renderer::Impl::bind_block(std::size_t block) const {
  glBindBufferRange(GL_UNIFORM_BUFFER, kPaletteBinding, palette_ubo, static_cast<GLintptr>(block * block_stride),
                    static_cast<GLsizeiptr>(kPaletteBlockBytes));
}

}  // namespace asekit::render
