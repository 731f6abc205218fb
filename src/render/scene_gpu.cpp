#include <algorithm>
#include <array>
#include <span>
#include <cmath>
#include <map>

#include "asekit/anim/vertex_anim.h"
#include "asekit/core/file.h"
#include "gl_internal.h"

namespace asekit::render {

namespace {

GLuint upload_rgba(const image::Image& img) {
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Colour textures are sRGB encoded; the GL decodes them to linear on sampling.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, img.width, img.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               img.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  return tex;
}

GLuint upload_compressed(const image::CompressedImage& ci) {
  GLenum fmt = GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT1_EXT;
  if (ci.format == image::CompressedImage::Format::kDxt3) fmt = GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT3_EXT;
  if (ci.format == image::CompressedImage::Format::kDxt5) fmt = GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT5_EXT;
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  int w = ci.width, h = ci.height;
  for (std::size_t level = 0; level < ci.levels.size(); ++level) {
    glCompressedTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(level), fmt, w, h, 0,
                           static_cast<GLsizei>(ci.levels[level].size()), ci.levels[level].data());
    w = std::max(1, w / 2);
    h = std::max(1, h / 2);
  }
  // A file with fewer levels than the full chain: GL generates the rest only
  // for uncompressed data, so sampling is limited to what the file has.
  if (ci.levels.size() == 1) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  } else {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(ci.levels.size() - 1));
  }
  return tex;
}

void set_sampling(bool mipmapped) {
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, mipmapped ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, mipmapped ? GL_LINEAR : GL_NEAREST);
  if (mipmapped && epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic")) {
    GLfloat max_aniso = 1.f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT, &max_aniso);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, std::min(8.f, max_aniso));
  }
}

// Uploads one encoded image (DDS blocks stay compressed where the GPU takes
// them); 0 when it cannot be decoded.
GLuint load_texture_bytes(std::string_view bytes, std::string* error) {
  if (image::is_dds(bytes) && epoxy_has_gl_extension("GL_EXT_texture_compression_s3tc") &&
      epoxy_has_gl_extension("GL_EXT_texture_sRGB")) {
    image::CompressedImage ci;
    if (image::parse_dds_compressed(bytes, ci, nullptr)) {
      const GLuint t = upload_compressed(ci);
      set_sampling(true);
      return t;
    }
  }
  const image::Image img = image::decode_image(bytes, error);
  if (img.empty()) return 0;
  const GLuint t = upload_rgba(img);
  set_sampling(true);
  return t;
}

// The map's image: the bytes the model file held, else the resolved file.
GLuint load_texture(const TextureMap& map, std::string* error) {
  if (!map.embedded.empty()) return load_texture_bytes(map.embedded, error);
  if (map.resolved.empty()) return 0;
  FileBytes f;
  if (!f.open(map.resolved, error)) return 0;
  return load_texture_bytes(f.view(), error);
}

GLuint make_checker() {
  // Magenta / dark grey, 8 squares across: unmistakably "texture missing".
  image::Image img = image::make_image(64, 64);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool a = ((x / 8) + (y / 8)) % 2 == 0;
      std::uint8_t* p = img.pixel(x, y);
      p[0] = a ? 255 : 40;
      p[1] = a ? 0 : 40;
      p[2] = a ? 255 : 40;
      p[3] = 255;
    }
  }
  const GLuint t = upload_rgba(img);
  set_sampling(true);
  return t;
}

const TextureMap* diffuse_map(const Material& m) {
  for (const TextureMap& t : m.maps) {
    if (t.kind == MapKind::kDiffuse) return &t;
  }
  return nullptr;
}

}  // namespace

void setup_mesh_vao(const SceneGpu::MeshBuffers& mb, GLuint pos_nrm, bool planar) {
  glBindBuffer(GL_ARRAY_BUFFER, pos_nrm);
  glEnableVertexAttribArray(kAttrPosition);
  glEnableVertexAttribArray(kAttrNormal);
  if (planar) {
    glVertexAttribPointer(kAttrPosition, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glVertexAttribPointer(kAttrNormal, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float),
                          reinterpret_cast<const void*>(static_cast<std::size_t>(mb.vertex_count) * sizeof(Vec3)));
  } else {
    glVertexAttribPointer(kAttrPosition, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glVertexAttribPointer(kAttrNormal, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
  }
  if (mb.has_uv) {
    glBindBuffer(GL_ARRAY_BUFFER, mb.uv);
    glEnableVertexAttribArray(kAttrUv);
    glVertexAttribPointer(kAttrUv, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  } else {
    glDisableVertexAttribArray(kAttrUv);
  }
  if (mb.has_color) {
    glBindBuffer(GL_ARRAY_BUFFER, mb.color);
    glEnableVertexAttribArray(kAttrColor);
    glVertexAttribPointer(kAttrColor, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  } else {
    glDisableVertexAttribArray(kAttrColor);
  }
  if (mb.skin >= 0) {
    glBindBuffer(GL_ARRAY_BUFFER, mb.joints);
    glEnableVertexAttribArray(kAttrJoints);
    glVertexAttribIPointer(kAttrJoints, 4, GL_UNSIGNED_SHORT, 4 * sizeof(std::uint16_t), nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, mb.weights);
    glEnableVertexAttribArray(kAttrWeights);
    glVertexAttribPointer(kAttrWeights, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  } else {
    glDisableVertexAttribArray(kAttrJoints);
    glDisableVertexAttribArray(kAttrWeights);
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mb.ibo);
}

namespace {

using JointQuad = std::array<std::uint16_t, 4>;

// The skinning batches of one mesh and, when the skin has more joints than
// `palette`, the vertex copies they use (`src`: Scene mesh vertex per uploaded
// vertex, `joints`: batch-local joint numbers per uploaded vertex, `indices`:
// the new index buffer). Without a split the uploaded vertices are the mesh's
// own and only `joints` (sanitised) is filled.
struct SkinSplit {
  std::vector<SkinBatch> batches;
  std::vector<std::uint32_t> sub_batches;
  std::vector<std::uint32_t> src, indices;
  std::vector<JointQuad> joints;
  bool split = false;
};

// A skin's influences as the GPU path reads them: joint numbers clamped as
// SkinningJob clamps them, and a zero weight not counted as a use.
struct SkinInfluences {
  const Skin& skin;
  std::uint32_t joint_count;
  std::uint32_t joint(std::size_t v, int k) const {
    const std::uint32_t j = skin.joint_indices[v][static_cast<std::size_t>(k)];
    return j < joint_count ? j : 0u;
  }
  bool used(std::size_t v, int k) const { return skin.joint_weights[v][k] != 0.f; }
};

// The whole skin fits the palette: one batch per submesh over the mesh's own
// vertices, with every joint.
void whole_palette_batches(const Mesh& m, const SkinInfluences& in, SkinSplit& out) {
  const std::size_t n = m.positions.size();
  out.joints.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    for (int k = 0; k < 4; ++k) out.joints[v][static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(in.joint(v, k));
  }
  SkinBatch all;
  for (std::uint32_t j = 0; j < in.joint_count; ++j) all.joints.push_back(j);
  all.vertex_count = static_cast<std::uint32_t>(n);
  for (const Submesh& sub : m.submeshes) {
    SkinBatch b = all;
    b.first_index = sub.first_index;
    b.index_count = sub.index_count;
    out.batches.push_back(std::move(b));
    out.sub_batches.push_back(static_cast<std::uint32_t>(out.batches.size()));
  }
}

// Cuts a submesh's triangles into batches of at most `palette` joints, giving
// each batch its own copies of the vertices it uses.
class BatchSplitter {
 public:
  BatchSplitter(const Mesh& m, const SkinInfluences& in, std::uint32_t palette, SkinSplit& out)
      : m_(m), in_(in), palette_(palette), out_(out), local_(in.joint_count, -1),
        copy_(m.positions.size(), 0), stamp_(m.positions.size(), 0) {}

  void add_submesh(const Submesh& sub) {
    open();
    const std::size_t end = std::min<std::size_t>(m_.indices.size(), std::size_t{sub.first_index} + sub.index_count);
    for (std::size_t t = sub.first_index; t + 3 <= end; t += 3) add_triangle(t);
    close();
    out_.sub_batches.push_back(static_cast<std::uint32_t>(out_.batches.size()));
  }

 private:
  void open() {
    for (std::uint32_t j : cur_.joints) local_[j] = -1;
    cur_ = SkinBatch{};
    cur_.first_index = static_cast<std::uint32_t>(out_.indices.size());
    cur_.first_vertex = static_cast<std::uint32_t>(out_.src.size());
    ++batch_id_;
  }

  void close() {
    cur_.index_count = static_cast<std::uint32_t>(out_.indices.size()) - cur_.first_index;
    cur_.vertex_count = static_cast<std::uint32_t>(out_.src.size()) - cur_.first_vertex;
    if (cur_.index_count > 0) out_.batches.push_back(cur_);
  }

  // The triangle's joints not yet in the batch (≤ 12), into need_.
  void collect_fresh_joints(std::size_t t) {
    fresh_ = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t v = m_.indices[t + c];
      if (v >= copy_.size()) continue;
      for (int k = 0; k < 4; ++k) {
        if (!in_.used(v, k)) continue;
        const std::uint32_t j = in_.joint(v, k);
        if (local_[j] >= 0 || std::find(need_, need_ + fresh_, j) != need_ + fresh_) continue;
        need_[fresh_++] = j;
      }
    }
  }

  // A new batch when the triangle's joints do not fit the current one.
  void add_triangle(std::size_t t) {
    collect_fresh_joints(t);
    if (cur_.joints.size() + fresh_ > palette_) {
      close();
      open();
      collect_fresh_joints(t);
    }
    for (std::uint32_t i = 0; i < fresh_; ++i) {
      if (local_[need_[i]] >= 0) continue;
      local_[need_[i]] = static_cast<std::int32_t>(cur_.joints.size());
      cur_.joints.push_back(need_[i]);
    }
    if (cur_.joints.empty()) {
      local_[0] = 0;
      cur_.joints.push_back(0);
    }
    for (std::size_t c = 0; c < 3; ++c) add_corner(m_.indices[t + c]);
  }

  // The batch's copy of vertex v (made on first use, with batch-local joints)
  // appended to the index buffer.
  void add_corner(std::size_t v) {
    if (v >= copy_.size()) v = 0;  // out-of-range index: draw vertex 0 as the static path would read garbage
    if (stamp_[v] != batch_id_) {
      stamp_[v] = batch_id_;
      copy_[v] = static_cast<std::uint32_t>(out_.src.size());
      out_.src.push_back(static_cast<std::uint32_t>(v));
      JointQuad q{0, 0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        if (in_.used(v, k)) q[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(local_[in_.joint(v, k)]);
      }
      out_.joints.push_back(q);
    }
    out_.indices.push_back(copy_[v]);
  }

  const Mesh& m_;
  const SkinInfluences& in_;
  const std::uint32_t palette_;
  SkinSplit& out_;
  std::vector<std::int32_t> local_;           // batch-local number of a skin joint
  std::vector<std::uint32_t> copy_, stamp_;   // uploaded copy of a vertex in the current batch
  std::uint32_t batch_id_ = 0;
  SkinBatch cur_;
  std::uint32_t need_[12] = {};
  std::uint32_t fresh_ = 0;
};

SkinSplit split_skin(const Mesh& m, const Skin& skin, std::uint32_t palette) {
  SkinSplit out;
  const SkinInfluences in{skin, static_cast<std::uint32_t>(skin.joints.size())};
  out.sub_batches.push_back(0);
  if (in.joint_count <= palette) {
    whole_palette_batches(m, in, out);
    return out;
  }
  out.split = true;
  BatchSplitter splitter(m, in, palette, out);
  for (const Submesh& sub : m.submeshes) splitter.add_submesh(sub);
  return out;
}

}  // namespace

std::unique_ptr<SceneGpu> SceneGpu::create(const Scene& scene, Diagnostics& diags, bool warn_unresolved,
                                           std::uint32_t palette_size) {
  std::unique_ptr<SceneGpu> g(new SceneGpu());
  g->scene_ = &scene;
  g->meshes_.resize(scene.meshes.size());
  palette_size = std::clamp(palette_size, kMinPaletteSize, kPaletteCapacity);
  std::vector<float> interleaved;
  std::vector<Vec2> uvs;
  std::vector<Vec4> colors, weights;
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& m = scene.meshes[i];
    MeshBuffers& mb = g->meshes_[i];
    std::size_t n = m.positions.size();
    mb.animated = !m.snapshots.empty();
    // Skinned (and not vertex-animated): batches, and vertex copies when split.
    SkinSplit split;
    const Skin* skin = nullptr;
    if (!mb.animated && m.skin >= 0 && static_cast<std::size_t>(m.skin) < scene.skins.size()) {
      const Skin& sk = scene.skins[static_cast<std::size_t>(m.skin)];
      if (!sk.joints.empty() && sk.joint_indices.size() == n && sk.joint_weights.size() == n) skin = &sk;
    }
    if (skin) {
      split = split_skin(m, *skin, palette_size);
      mb.skin = m.skin;
      mb.batches = std::move(split.batches);
      mb.sub_batches = std::move(split.sub_batches);
      if (split.split) mb.source_vertex = split.src;
    }
    const std::span<const std::uint32_t> src_of = split.split ? std::span<const std::uint32_t>(split.src)
                                                              : std::span<const std::uint32_t>();
    auto source = [&](std::size_t v) { return src_of.empty() ? v : std::size_t{src_of[v]}; };
    if (split.split) n = src_of.size();
    mb.vertex_count = static_cast<GLsizei>(n);
    interleaved.assign(n * 6, 0.f);
    for (std::size_t v = 0; v < n; ++v) {
      const std::size_t sv = source(v);
      const Vec3 nr = sv < m.normals.size() ? m.normals[sv] : Vec3(0.f, 1.f, 0.f);
      const float src[6] = {m.positions[sv].x, m.positions[sv].y, m.positions[sv].z, nr.x, nr.y, nr.z};
      std::copy(src, src + 6, &interleaved[v * 6]);
    }
    glGenVertexArrays(1, &mb.vao);
    glBindVertexArray(mb.vao);
    glGenBuffers(1, &mb.pos_nrm);
    glBindBuffer(GL_ARRAY_BUFFER, mb.pos_nrm);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(),
                 GL_STATIC_DRAW);
    const std::size_t mn = m.positions.size();
    if (!m.uvs.empty() && m.uvs[0].size() == mn) {
      mb.has_uv = true;
      uvs.resize(n);
      for (std::size_t v = 0; v < n; ++v) uvs[v] = m.uvs[0][source(v)];
      glGenBuffers(1, &mb.uv);
      glBindBuffer(GL_ARRAY_BUFFER, mb.uv);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * sizeof(Vec2)), uvs.data(), GL_STATIC_DRAW);
    }
    if (m.colors.size() == mn && n > 0) {
      mb.has_color = true;
      colors.resize(n);
      for (std::size_t v = 0; v < n; ++v) colors[v] = m.colors[source(v)];
      glGenBuffers(1, &mb.color);
      glBindBuffer(GL_ARRAY_BUFFER, mb.color);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * sizeof(Vec4)), colors.data(), GL_STATIC_DRAW);
    }
    if (skin) {
      weights.resize(n);
      for (std::size_t v = 0; v < n; ++v) weights[v] = skin->joint_weights[source(v)];
      glGenBuffers(1, &mb.joints);
      glBindBuffer(GL_ARRAY_BUFFER, mb.joints);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * sizeof(JointQuad)), split.joints.data(),
                   GL_STATIC_DRAW);
      glGenBuffers(1, &mb.weights);
      glBindBuffer(GL_ARRAY_BUFFER, mb.weights);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * sizeof(Vec4)), weights.data(), GL_STATIC_DRAW);
    }
    const std::vector<std::uint32_t>& indices = split.split ? split.indices : m.indices;
    glGenBuffers(1, &mb.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mb.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                 indices.data(), GL_STATIC_DRAW);
    setup_mesh_vao(mb, mb.pos_nrm, false);
    glBindVertexArray(0);
  }

  // Textures: one GL texture per distinct file, shared by the materials using it.
  g->textures_.resize(scene.materials.size());
  std::map<std::string, GLuint> by_path;
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    const TextureMap* map = diffuse_map(scene.materials[i]);
    if (!map) continue;
    Texture& t = g->textures_[i];
    t.amount = std::clamp(map->amount, 0.f, 1.f);
    t.tiling = map->tiling;
    t.offset = map->offset;
    // Embedded images are named by their path ("embedded:<k>"), files by where they are.
    const std::string& key = map->resolved.empty() || !map->embedded.empty() ? map->path : map->resolved;
    if (key.empty() || key == "None") {
      t = Texture{};
      continue;
    }
    auto it = by_path.find(key);
    if (it == by_path.end()) {
      std::string err = "file not found";
      GLuint id = load_texture(*map, &err);
      if (id == 0) {
        if (!g->checker_) g->checker_ = make_checker();
        g->missing_.push_back(key);
        if (warn_unresolved || !map->resolved.empty() || !map->embedded.empty())
          diags.warning("render.texture", {},
                      "texture '" + printable(key) + "' cannot be loaded (" + err + "): showing a checker");
      }
      it = by_path.emplace(key, id).first;
    }
    t.id = it->second ? it->second : g->checker_;
    t.checker = it->second == 0;
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  return g;
}

SceneGpu::~SceneGpu() {
  for (MeshBuffers& mb : meshes_) {
    const GLuint bufs[] = {mb.pos_nrm, mb.uv, mb.color, mb.ibo, mb.joints, mb.weights};
    for (GLuint b : bufs) {
      if (b) glDeleteBuffers(1, &b);
    }
    if (mb.vao) glDeleteVertexArrays(1, &mb.vao);
  }
  std::vector<GLuint> done;
  for (const Texture& t : textures_) {
    if (t.id && t.id != checker_ && std::find(done.begin(), done.end(), t.id) == done.end()) {
      done.push_back(t.id);
      glDeleteTextures(1, &t.id);
    }
  }
  if (checker_) glDeleteTextures(1, &checker_);
}

std::size_t SceneGpu::skin_batch_count(std::size_t mesh) const {
  return mesh < meshes_.size() ? meshes_[mesh].batches.size() : 0;
}

std::size_t SceneGpu::uploaded_vertex_count(std::size_t mesh) const {
  return mesh < meshes_.size() ? static_cast<std::size_t>(meshes_[mesh].vertex_count) : 0;
}

bool SceneGpu::has_vertex_animation() const {
  return std::any_of(meshes_.begin(), meshes_.end(), [](const MeshBuffers& m) { return m.animated; });
}

std::unique_ptr<InstanceGpu> InstanceGpu::create(const SceneGpu& model) {
  std::unique_ptr<InstanceGpu> inst(new InstanceGpu());
  inst->model_ = &model;
  inst->meshes_.resize(model.meshes_.size());
  std::size_t most = 0;
  for (std::size_t i = 0; i < model.meshes_.size(); ++i) {
    const SceneGpu::MeshBuffers& mb = model.meshes_[i];
    if (!mb.animated) continue;
    Dynamic& d = inst->meshes_[i];
    glGenVertexArrays(1, &d.vao);
    glBindVertexArray(d.vao);
    glGenBuffers(1, &d.pos_nrm);
    glBindBuffer(GL_ARRAY_BUFFER, d.pos_nrm);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mb.vertex_count) * 6 * static_cast<GLsizeiptr>(sizeof(float)),
                 nullptr, GL_DYNAMIC_DRAW);
    setup_mesh_vao(mb, d.pos_nrm, true);
    glBindVertexArray(0);
    most = std::max(most, static_cast<std::size_t>(mb.vertex_count));
  }
  // Scratch for blending, sized once so per-frame updates never allocate.
  inst->scratch_positions_.resize(most);
  inst->scratch_normals_.resize(most);
  return inst;
}

InstanceGpu::~InstanceGpu() {
  for (Dynamic& d : meshes_) {
    if (d.pos_nrm) glDeleteBuffers(1, &d.pos_nrm);
    if (d.vao) glDeleteVertexArrays(1, &d.vao);
  }
}

}  // namespace asekit::render
