// Scene materials and textures → glTF materials, textures, images (export_builder.h).
#include "export_builder.h"

namespace asekit::gltf::export_detail {

// Max / D3D material → metallic-roughness (docs/gltf.md "Materials").
int Builder::material(std::int32_t index) {
  if (index < 0 || static_cast<std::size_t>(index) >= scene_.materials.size()) return -1;
  if (auto it = material_of_.find(index); it != material_of_.end()) return it->second;
  const Material& m = scene_.materials[static_cast<std::size_t>(index)];
  const float alpha = unit(m.opacity);
  Json pbr = {{"baseColorFactor", vec({unit(m.diffuse.r), unit(m.diffuse.g), unit(m.diffuse.b), alpha})},
              {"metallicFactor", 0.0}};
  // Glossiness (shine) only matters when the highlight is visible at all.
  const float level = unit(m.shine_strength);
  const bool has_specular = level > 0.f && (m.specular.r + m.specular.g + m.specular.b) > 0.f;
  const float roughness = has_specular ? std::clamp(1.f - unit(m.shine), 0.f, 1.f) : 1.f;
  pbr["roughnessFactor"] = num(roughness);
  Json out = {{"name", m.name}};
  Json ext = Json::object();
  for (const TextureMap& map : m.maps) {
    if (map.resolved.empty() && map.embedded.empty()) continue;
    if (map.kind == MapKind::kDiffuse && !pbr.contains("baseColorTexture")) {
      const int t = texture(map);
      if (t >= 0) pbr["baseColorTexture"] = texture_info(t, map, m.name);
    } else {
      warn("gltf.map-kind", "material \"" + printable(m.name) + "\": " + to_string(map.kind) + " map not exported (no glTF core equivalent)");
    }
  }
  out["pbrMetallicRoughness"] = std::move(pbr);
  Vec3 emissive = m.emissive;
  if (emissive == Vec3(0.f) && m.self_illum > 0.f) emissive = m.diffuse * unit(m.self_illum);
  if (emissive != Vec3(0.f))
    out["emissiveFactor"] = vec({unit(emissive.r), unit(emissive.g), unit(emissive.b)});
  if (alpha < 1.f) out["alphaMode"] = "BLEND";
  if (m.two_sided) out["doubleSided"] = true;
  // KHR_materials_specular keeps the coloured specular of Max / D3D, which the
  // core model (a fixed dielectric F0 of 0.04) cannot express.
  if (has_specular) {
    ext["KHR_materials_specular"] = {
        {"specularFactor", num(level)},
        {"specularColorFactor", vec({unit(m.specular.r), unit(m.specular.g), unit(m.specular.b)})}};
    extensions_.insert("KHR_materials_specular");
  }
  if (!ext.empty()) out["extensions"] = std::move(ext);
  // The source material as asekit holds it, so asekit's importer gets the
  // same material back (the PBR factors above are approximations).
  const auto v3 = [](const Vec3& c) { return vec({c.r, c.g, c.b}); };
  out["extras"] = {{"asekit",
                    {{"class", m.material_class},
                     {"ambient", v3(m.ambient)},
                     {"diffuse", v3(m.diffuse)},
                     {"specular", v3(m.specular)},
                     {"emissive", v3(m.emissive)},
                     {"shine", num(m.shine)},
                     {"shine_strength", num(m.shine_strength)},
                     {"self_illum", num(m.self_illum)},
                     {"opacity", num(m.opacity)}}}};
  materials_.push_back(std::move(out));
  const int k = static_cast<int>(materials_.size() - 1);
  material_of_[index] = k;
  return k;
}

// A texture reference with asekit's UV transform (the renderer samples at
// uv · tiling + offset, in Scene UVs) as KHR_texture_transform, which applies
// offset + rotation · (scale · uv): the same map with rotation 0.
Json Builder::texture_info(int texture, const TextureMap& map, const std::string& material_name) {
  Json info = {{"index", texture}};
  const bool finite = std::isfinite(map.offset.x) && std::isfinite(map.offset.y) && std::isfinite(map.tiling.x) &&
                      std::isfinite(map.tiling.y);
  if (finite && (map.offset != Vec2(0.f) || map.tiling != Vec2(1.f))) {
    Json tt = Json::object();
    if (map.offset != Vec2(0.f)) tt["offset"] = vec({map.offset.x, map.offset.y});
    if (map.tiling != Vec2(1.f)) tt["scale"] = vec({map.tiling.x, map.tiling.y});
    info["extensions"] = {{"KHR_texture_transform", std::move(tt)}};
    extensions_.insert("KHR_texture_transform");
  }
  if (std::isfinite(map.angle) && map.angle != 0.f)
    warn("gltf.uv-angle", "material \"" + printable(material_name) +
         "\": UVW angle not exported (asekit does not apply it when rendering either)");
  return info;
}

int Builder::texture(const TextureMap& map) {
  // Images the model file held itself are keyed apart from file paths.
  const std::string key = map.embedded.empty() ? map.resolved : std::string("\x01") + map.path;
  const std::string& label = map.embedded.empty() ? map.resolved : map.path;
  if (auto it = texture_of_.find(key); it != texture_of_.end()) return it->second;
  int result = -1;
  std::string bytes, png, mime;
  if (!map.embedded.empty()) {
    if (!to_gltf_image(map.embedded, png, mime))
      warn("gltf.texture-decode", "texture \"" + printable(label) + "\": image data not decodable: not exported");
  } else if (!opt_.read_file) {
    warn("gltf.texture-read", "texture \"" + printable(map.resolved) + "\" not exported (no file reader)");
  } else if (!opt_.read_file(map.resolved, bytes)) {
    warn("gltf.texture-read", "texture \"" + printable(map.resolved) + "\" cannot be read: not exported");
  } else if (!to_gltf_image(bytes, png, mime)) {
    warn("gltf.texture-decode", "texture \"" + printable(map.resolved) + "\": not an image asekit can decode: not exported");
  }
  if (!png.empty()) {
    Json image = Json::object();
    const std::size_t k = images_.size();
    if (opt_.binary) {
      image["bufferView"] = add_view(png.data(), png.size(), 0);
      image["mimeType"] = mime;
    } else {
      const std::string name = opt_.stem + "_" + std::to_string(k) + (mime == "image/png" ? ".png" : ".jpg");
      image["uri"] = percent_encode_uri(name);  // the stem may be UTF-8 (docs/gltf.md)
      result_.files.push_back({name, std::move(png)});
    }
    // The name as the model wrote it (UTF-8), not the file found on disk,
    // whose bytes may be a legacy code page.
    const std::size_t slash = map.path.find_last_of("/\\");
    image["name"] = slash == std::string::npos ? map.path : map.path.substr(slash + 1);
    images_.push_back(std::move(image));
    textures_.push_back({{"sampler", 0}, {"source", k}});
    result = static_cast<int>(textures_.size() - 1);
  }
  texture_of_[key] = result;
  return result;
}

}  // namespace asekit::gltf::export_detail
