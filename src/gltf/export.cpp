// Scene → glTF 2.0: the stages and the container. The Scene is already in
// glTF's axes (kGL), so the exporter only re-packs data; the few places where glTF's rules differ from asekit's
// (camera view axis, mirrored winding, skinned mesh nodes) are commented where
// they are handled. Mapping and tolerances: docs/gltf.md.
#include "asekit/gltf/export.h"

#include "export_builder.h"

namespace asekit::gltf {
namespace export_detail {

ExportResult Builder::run() {
  if (scene_.axes != Axes::kGL) return fail("gltf.axes", "the scene must be imported with axes = gl for glTF export");
  result_.files.push_back({});  // the main file, filled last
  morph_node_.assign(scene_.meshes.size(), -1);
  morph_targets_.assign(scene_.meshes.size(), 0);
  children_.assign(scene_.nodes.size(), {});
  for (std::size_t c = 0; c < scene_.nodes.size(); ++c) {
    const std::int32_t p = scene_.nodes[c].parent;
    if (p >= 0 && static_cast<std::size_t>(p) < scene_.nodes.size()) children_[static_cast<std::size_t>(p)].push_back(static_cast<int>(c));
  }
  stretch_mid_.assign(scene_.nodes.size(), -1);
  stretch_tip_.assign(scene_.nodes.size(), -1);
  int next = static_cast<int>(scene_.nodes.size());
  for (std::size_t i = 0; i < scene_.nodes.size(); ++i)
    if (needs_chain(static_cast<std::int32_t>(i))) stretch_mid_[i] = next++, stretch_tip_[i] = next++;
  for (std::size_t i = 0; i < scene_.nodes.size(); ++i) nodes_.push_back(node_json(static_cast<std::int32_t>(i)));
  for (Json& c : chain_nodes_) nodes_.push_back(std::move(c));
  for (std::int32_t r : scene_.roots)
    if (r >= 0 && static_cast<std::size_t>(r) < scene_.nodes.size()) roots_.push_back(r);
  cameras_and_lights();
  skins();
  animations();

  // The timeline asekit read (glTF has no frame rate), so a re-import keeps it.
  const TimeInfo& ti = scene_.time;
  Json asset_extras = {{"frames_per_second", ti.frames_per_second},
                       {"ticks_per_frame", ti.ticks_per_frame},
                       {"first_frame", ti.first_frame},
                       {"last_frame", ti.last_frame},
                       {"source_format", scene_.format == SourceFormat::kX     ? "x"
                                          : scene_.format == SourceFormat::kAse ? "ase"
                                                                                : "gltf"}};
  Json doc = {{"asset", {{"version", "2.0"}, {"generator", opt_.generator}, {"extras", {{"asekit", asset_extras}}}}}};
  if (!extensions_.empty()) doc["extensionsUsed"] = std::vector<std::string>(extensions_.begin(), extensions_.end());
  if (!roots_.empty()) {
    doc["scene"] = 0;
    doc["scenes"] = Json::array({{{"name", "Scene"}, {"nodes", roots_}}});
    add_extras(doc["scenes"][0], opt_.scene_extras);
  }
  const auto put = [&](const char* key, Json& arr) {
    if (!arr.empty()) doc[key] = std::move(arr);
  };
  put("nodes", nodes_);
  put("meshes", meshes_);
  put("materials", materials_);
  if (!textures_.empty()) {
    doc["samplers"] = Json::array({{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}}});
  }
  put("textures", textures_);
  put("images", images_);
  put("cameras", cameras_);
  put("skins", skins_);
  put("animations", animations_);
  put("accessors", writer_.accessors());
  put("bufferViews", writer_.views());
  if (!lights_.empty()) doc["extensions"] = {{"KHR_lights_punctual", {{"lights", std::move(lights_)}}}};
  std::string& bin = writer_.finish_bin();
  if (!bin.empty()) {
    Json buf = {{"byteLength", bin.size()}};
    if (!opt_.binary) buf["uri"] = percent_encode_uri(opt_.stem + ".bin");
    doc["buffers"] = Json::array({buf});
  }
  // Scene strings are UTF-8 (docs/encodings.md); should one not be, it is
  // replaced by U+FFFD, never silently.
  std::string json;
  try {
    json = doc.dump(-1, ' ', false, Json::error_handler_t::strict);
  } catch (const Json::type_error&) {
    warn("gltf.utf8", "a string is not valid UTF-8: its bad bytes are written as U+FFFD");
    json = doc.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
  if (opt_.binary) {
    const std::size_t total = glb_size(json.size(), bin.size());
    if (total > std::min(kMaxGlbBytes, opt_.max_glb_bytes))
      return fail("gltf.glb-size", "the GLB would be " + std::to_string(total) +
                                       " bytes, over the format's 4 GiB limit (its lengths are 32-bit); write .gltf instead");
    result_.files[0] = {opt_.stem + ".glb", assemble_glb(std::move(json), std::move(bin))};
  } else {
    result_.files[0] = {opt_.stem + ".gltf", std::move(json)};
    if (!bin.empty()) result_.files.insert(result_.files.begin() + 1, OutputFile{opt_.stem + ".bin", std::move(bin)});
  }
  result_.ok = true;
  return std::move(result_);
}

}  // namespace export_detail

ExportResult export_gltf(const Scene& scene, const ExportOptions& opt) {
  try {
    return export_detail::Builder(scene, opt).run();
  } catch (const std::exception& e) {
    // Only allocation failures can get here (invalid UTF-8 is handled at the dump).
    ExportResult r;
    r.diagnostics.error("gltf.internal", {}, std::string("glTF export failed: ") + e.what());
    return r;
  }
}

}  // namespace asekit::gltf
