// glTF 2.0 (.gltf / .glb) → Scene (asekit/import/import_gltf.h): the entry,
// the stages in order, the timeline and the finishing of nodes. The bytes are
// read by gltf::Reader (asekit/gltf/reader.h); the other import_gltf_*.cpp
// files map its document to the Scene, one responsibility each.
#include "asekit/import/import_gltf.h"

#include <cstring>
#include <filesystem>

#include "import_gltf_importer.h"

namespace asekit {
namespace gltf_import {

namespace fs = std::filesystem;

void Importer::import_time() {
  TimeInfo& t = scene_.time;
  double end_s = 0.0;
  for (const Clip& c : scene_.animation.clips) end_s = std::max(end_s, c.end_s);
  for (const Mesh& m : scene_.meshes)
    for (const Mesh::Snapshot& s : m.snapshots) end_s = std::max(end_s, s.time_s);
  t.last_frame = static_cast<int>(std::clamp(std::ceil(end_s * t.frames_per_second - 1e-6), 0.0, 2e9));
  const Json* asset = member(reader_.json(), "asset");
  const Json* ax = asset ? asekit_extras(*asset) : nullptr;
  if (!ax) return;
  const double fps = as_num(member(*ax, "frames_per_second"), 0.0);
  const double tpf = as_num(member(*ax, "ticks_per_frame"), 0.0);
  const double first = as_num(member(*ax, "first_frame"), 0.0), lastf = as_num(member(*ax, "last_frame"), -1.0);
  if (fps > 0.0 && fps < 1e6) t.frames_per_second = fps;
  if (tpf >= 1.0 && tpf < 1e6) t.ticks_per_frame = static_cast<int>(tpf);
  if (std::abs(first) < 2e9) t.first_frame = static_cast<int>(first);
  if (lastf >= first && lastf < 2e9) t.last_frame = static_cast<int>(lastf);
  else t.last_frame = static_cast<int>(std::clamp(std::ceil(end_s * t.frames_per_second - 1e-6), 0.0, 2e9));
}

void Importer::finish_nodes() {
  const std::size_t n = scene_.nodes.size();
  std::vector<std::vector<std::int32_t>> kids(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = scene_.nodes[i].parent;
    if (p == kNone) scene_.roots.push_back(static_cast<std::int32_t>(i));
    else kids[static_cast<std::size_t>(p)].push_back(static_cast<std::int32_t>(i));
  }
  // Breadth-first from the roots: parents before children, no recursion.
  scene_.order = scene_.roots;
  for (std::size_t k = 0; k < scene_.order.size(); ++k)
    for (const std::int32_t c : kids[static_cast<std::size_t>(scene_.order[k])]) scene_.order.push_back(c);
  for (const std::int32_t oi : scene_.order) {
    Node& node = scene_.nodes[static_cast<std::size_t>(oi)];
    node.world = node.parent == kNone ? node.local : scene_.nodes[static_cast<std::size_t>(node.parent)].world * node.local;
    node.mirrored = det3(node.world) < 0.f;
    if (node.mesh != kNone) {
      node.source_vertices = scene_.meshes[static_cast<std::size_t>(node.mesh)].source_vertices;
      node.source_faces = scene_.meshes[static_cast<std::size_t>(node.mesh)].source_faces;
    }
  }
}

// The default scene's extras (a character export's masks and transitions),
// asekit's own "asekit" key left out.
void Importer::read_scene_extras() {
  const Json& scenes = array("scenes");
  std::uint64_t index = 0;
  if (const Json* s = member(reader_.json(), "scene")) as_uint(s, index);
  if (index >= scenes.size()) return;
  const Json* ex = member(scenes[static_cast<std::size_t>(index)], "extras");
  if (!ex || !ex->is_object()) return;
  Json other = *ex;
  other.erase("asekit");
  if (!other.empty()) scene_.extras_json = other.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Scene Importer::run() {
  axes_ = opt_.axes;
  scene_.format = SourceFormat::kGltf;
  scene_.axes = axes_;
  if (!opt_.model_path.empty()) {
    scene_.source_path = opt_.model_path;
    model_dir_ = fs::path(opt_.model_path).parent_path().string();
    if (model_dir_.empty()) model_dir_ = ".";
  }
  if (!reader_.read_json(bytes_)) return std::move(scene_);
  const Json* asset = member(reader_.json(), "asset");
  const std::string version = asset ? str(member(*asset, "version")) : std::string();
  if (version.empty()) error("gltf.asset", "/asset/version", "missing; read as glTF 2.0");
  else if (version.rfind("2.", 0) != 0) error("gltf.asset", "/asset/version", "version " + show(version) + " is not 2.x; read as 2.0");
  static const std::set<std::string> kKnown = {"KHR_lights_punctual", "KHR_materials_specular", "KHR_texture_transform",
                                               "KHR_mesh_quantization"};
  if (const Json* req = member(reader_.json(), "extensionsRequired"); req && req->is_array())
    for (const Json& e : *req)
      if (e.is_string() && !kKnown.count(e.get<std::string>()))
        warning("gltf.extension", "/extensionsRequired", "required extension " + show(e.get<std::string>()) +
                                                             " is not supported; what it changes is read wrongly or dropped");
  reader_.read_buffers({model_dir_});
  for (const std::string& file : reader_.document().external_files) scene_.source_files.push_back(file);
  import_materials();
  read_nodes();
  build_hierarchy();
  attach_content();
  import_cameras_lights();
  import_animations();
  for (std::size_t m = 0; m < scene_.meshes.size(); ++m)
    if (morph_count_[m] > 0 && scene_.meshes[m].snapshots.empty())
      diags_.warning("gltf.morph", SourceLoc{},
                     "mesh " + std::to_string(m) + ": morph targets without a weights channel; the rest shape (default "
                                                   "weights applied) is kept");
  import_time();
  read_scene_extras();
  finish_nodes();
  for (const FileBytes& file : reader_.document().files)
    if (file.truncated())
      error("gltf.buffer-truncated", "/buffers", "an external buffer shrank while it was read; its data is not the file's");
  return std::move(scene_);
}

}  // namespace gltf_import

bool looks_like_gltf(std::string_view bytes) {
  if (bytes.size() >= 4) {
    std::uint32_t magic = 0;
    std::memcpy(&magic, bytes.data(), 4);
    if (magic == gltf::kGlbMagic) return true;
  }
  std::size_t i = bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
  if (i >= bytes.size() || bytes[i] != '{') return false;
  return bytes.find("\"asset\"", i) != std::string_view::npos;
}

Scene import_gltf(std::string_view bytes, const ImportOptions& options, Diagnostics& diags) {
  try {
    return gltf_import::Importer(bytes, options, diags).run();
  } catch (const std::exception& e) {
    // Allocation failures, or a nlohmann type error this file failed to guard.
    diags.error("gltf.internal", SourceLoc{}, std::string("glTF import stopped: ") + e.what());
    Scene s;
    s.format = SourceFormat::kGltf;
    s.axes = options.axes;
    return s;
  }
}

}  // namespace asekit
