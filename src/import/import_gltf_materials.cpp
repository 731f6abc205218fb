// glTF materials, textures and images → Scene materials (import_gltf_importer.h).
#include "import_gltf_importer.h"

#include "asekit/import/resolve.h"

namespace asekit::gltf_import {

const ImageData& Importer::image(std::uint64_t index) {
  ImageData& img = images_[static_cast<std::size_t>(index)];
  if (img.done) return img;
  img.done = true;
  gltf::ImageSource src = reader_.image_source(index);
  img.mime = std::move(src.mime);
  if (src.embedded) {
    img.path = "embedded:" + std::to_string(index);
    img.embedded = std::move(src.bytes);
    return img;
  }
  img.path = src.uri;
  if (src.path.empty()) return img;  // no uri, or refused (reported)
  // The Scene keeps the name the URI stands for (UTF-8, docs/encodings.md).
  if (is_valid_utf8(src.path)) img.path = src.path;
  if (!opt_.resolve_textures) return img;
  resolve_image(src, "/images/" + std::to_string(index), img);
  return img;
}

// As for buffers: without the model's path only the search folders are tried.
void Importer::resolve_image(const gltf::ImageSource& src, const std::string& path, ImageData& img) {
  std::string refused;
  img.resolved = resolve_texture(src.path, model_dir_, opt_.search_paths, &refused);
  if (!img.resolved.empty()) return;
  const std::string uri = show(src.uri);
  if (!refused.empty())
    warning("scene.texture-outside", path + "/uri",
            "image " + uri + " leads outside the allowed folders (" + show(refused) + "); refused");
  else if (model_dir_.empty())
    warning("gltf.external", path + "/uri", "external image " + uri + " not read: the model's path is not known");
  else
    warning("scene.texture-not-found", path + "/uri", "image " + uri + " not found");
}

bool Importer::texture_map(const Json* info, MapKind kind, const std::string& path, TextureMap& out) {
  if (!info) return false;
  const Json& textures = array("textures");
  std::uint64_t ti = 0, source = 0;
  if (!as_uint(member(*info, "index"), ti) || ti >= textures.size()) {
    error("gltf.index", path + "/index", "not a texture index; map dropped");
    return false;
  }
  const Json& tex = textures[static_cast<std::size_t>(ti)];
  if (!as_uint(member(tex, "source"), source) || source >= images_.size()) {
    warning("gltf.texture", "/textures/" + std::to_string(ti),
            "no core image source (extension-only textures are not read); map dropped");
    return false;
  }
  const ImageData& img = image(source);
  out.kind = kind;
  out.path = img.path;
  out.resolved = img.resolved;
  out.matched = img.resolved.empty() ? TextureMatch::kNotFound : TextureMatch::kDecodedName;
  if (!img.embedded.empty() && charge(img.embedded.size(), path)) out.embedded = img.embedded;
  out.mime = img.mime;
  std::uint64_t texcoord = 0;
  if (as_uint(member(*info, "texCoord"), texcoord) && texcoord != 0)
    warn_once("gltf.texcoord", path, path + ": texCoord " + std::to_string(texcoord) + " not supported; channel 0 used");
  if (const Json* ext = member(*info, "extensions")) {
    if (const Json* tt = member(*ext, "KHR_texture_transform")) {
      float v[2];
      if (num_array(member(*tt, "offset"), 2, v)) out.offset = Vec2(v[0], v[1]);
      if (num_array(member(*tt, "scale"), 2, v)) out.tiling = Vec2(v[0], v[1]);
      out.angle = static_cast<float>(as_num(member(*tt, "rotation"), 0.0));
    }
  }
  return true;
}

void Importer::import_materials() {
  images_.assign(array("images").size(), {});
  const Json& mats = array("materials");
  wire_material_.assign(mats.size(), false);
  for (std::size_t i = 0; i < mats.size(); ++i) {
    const Json& m = mats[i];
    const std::string path = "/materials/" + std::to_string(i);
    Material out;
    out.name = str(member(m, "name"));
    if (out.name.empty()) out.name = "material" + std::to_string(i);
    out.material_class = "glTF";
    if (const Json* ax = asekit_extras(m); ax && str(member(*ax, "role")) == "wire_color") wire_material_[i] = true;
    float v[4];
    const Json* pbr = member(m, "pbrMetallicRoughness");
    if (pbr && num_array(member(*pbr, "baseColorFactor"), 4, v)) {
      out.diffuse = Vec3(v[0], v[1], v[2]);
      out.opacity = v[3];
    } else {
      out.diffuse = Vec3(1.f);
    }
    out.ambient = out.diffuse;
    const double roughness = pbr ? as_num(member(*pbr, "roughnessFactor"), 1.0) : 1.0;
    out.shine = static_cast<float>(std::clamp(1.0 - roughness, 0.0, 1.0));
    if (num_array(member(m, "emissiveFactor"), 3, v)) out.emissive = Vec3(v[0], v[1], v[2]);
    if (const Json* ds = member(m, "doubleSided"); ds && ds->is_boolean()) out.two_sided = ds->get<bool>();
    if (const Json* ext = member(m, "extensions")) {
      if (const Json* sp = member(*ext, "KHR_materials_specular")) {
        out.shine_strength = static_cast<float>(as_num(member(*sp, "specularFactor"), 1.0));
        out.specular = Vec3(1.f);
        if (num_array(member(*sp, "specularColorFactor"), 3, v)) out.specular = Vec3(v[0], v[1], v[2]);
      }
    }
    // asekit's own exports keep the Max / D3D material itself in extras: the
    // PBR approximation above is then replaced by the exact values.
    if (const Json* ax = asekit_extras(m); ax && member(*ax, "diffuse")) {
      if (const std::string c = str(member(*ax, "class")); !c.empty()) out.material_class = c;
      if (num_array(member(*ax, "ambient"), 3, v)) out.ambient = Vec3(v[0], v[1], v[2]);
      if (num_array(member(*ax, "diffuse"), 3, v)) out.diffuse = Vec3(v[0], v[1], v[2]);
      if (num_array(member(*ax, "specular"), 3, v)) out.specular = Vec3(v[0], v[1], v[2]);
      if (num_array(member(*ax, "emissive"), 3, v)) out.emissive = Vec3(v[0], v[1], v[2]);
      out.shine = static_cast<float>(as_num(member(*ax, "shine"), out.shine));
      out.shine_strength = static_cast<float>(as_num(member(*ax, "shine_strength"), out.shine_strength));
      out.self_illum = static_cast<float>(as_num(member(*ax, "self_illum"), out.self_illum));
      out.opacity = static_cast<float>(as_num(member(*ax, "opacity"), out.opacity));
    }
    TextureMap t;
    if (pbr && texture_map(member(*pbr, "baseColorTexture"), MapKind::kDiffuse, path + "/pbrMetallicRoughness/baseColorTexture", t))
      out.maps.push_back(std::move(t));
    if (texture_map(member(m, "normalTexture"), MapKind::kBump, path + "/normalTexture", t = TextureMap{}))
      out.maps.push_back(std::move(t));
    if (texture_map(member(m, "emissiveTexture"), MapKind::kSelfIllum, path + "/emissiveTexture", t = TextureMap{}))
      out.maps.push_back(std::move(t));
    if (member(m, "occlusionTexture") || (pbr && member(*pbr, "metallicRoughnessTexture")))
      warn_once("gltf.map-unsupported", path,
                path + ": occlusion / metallic-roughness textures have no asekit equivalent; not read");
    scene_.materials.push_back(std::move(out));
  }
  scene_.top_level_materials = scene_.materials.size();
}

}  // namespace asekit::gltf_import
