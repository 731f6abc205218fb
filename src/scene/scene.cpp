// Scene helpers: names of node kinds, lookups and bounds.
#include "asekit/scene/scene.h"

#include <cmath>

namespace asekit {

const char* to_string(NodeKind k) {
  switch (k) {
    case NodeKind::kMesh: return "mesh";
    case NodeKind::kHelper: return "helper";
    case NodeKind::kShape: return "shape";
    case NodeKind::kCamera: return "camera";
    case NodeKind::kLight: return "light";
    case NodeKind::kTarget: return "target";
    case NodeKind::kFrame: return "frame";
    case NodeKind::kBone: return "bone";
  }
  return "unknown";
}

const char* to_string(TextureMatch m) {
  switch (m) {
    case TextureMatch::kNotFound: return "none";
    case TextureMatch::kDecodedName: return "decoded-name";
    case TextureMatch::kRawBytes: return "raw-bytes";
  }
  return "none";
}

const char* to_string(MapKind k) {
  switch (k) {
    case MapKind::kDiffuse: return "diffuse";
    case MapKind::kAmbient: return "ambient";
    case MapKind::kSpecular: return "specular";
    case MapKind::kShine: return "shine";
    case MapKind::kShineStrength: return "shinestrength";
    case MapKind::kSelfIllum: return "selfillum";
    case MapKind::kOpacity: return "opacity";
    case MapKind::kFilterColor: return "filtercolor";
    case MapKind::kBump: return "bump";
    case MapKind::kReflect: return "reflect";
    case MapKind::kRefract: return "refract";
    case MapKind::kGeneric: return "generic";
  }
  return "generic";
}

std::optional<MapKind> parse_map_kind(std::string_view name) {
  if (name == "self_illum") return MapKind::kSelfIllum;
  for (int i = 0; i <= static_cast<int>(MapKind::kGeneric); ++i) {
    const auto k = static_cast<MapKind>(i);
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

const char* to_string(SourceFormat f) {
  switch (f) {
    case SourceFormat::kAse: return "ase";
    case SourceFormat::kX: return "x";
    case SourceFormat::kGltf: return "gltf";
  }
  return "unknown";
}

Axes native_axes(SourceFormat f) {
  switch (f) {
    case SourceFormat::kX: return Axes::kD3D;
    case SourceFormat::kGltf: return Axes::kGL;
    case SourceFormat::kAse: break;
  }
  return Axes::kMax;
}

std::int32_t Scene::find_node(std::string_view name) const {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].name == name) return static_cast<std::int32_t>(i);
  }
  return kNone;
}

Bounds Scene::world_bounds() const {
  Bounds b;
  for (const Node& n : nodes) {
    if (n.mesh < 0 || static_cast<std::size_t>(n.mesh) >= meshes.size()) continue;
    const Mesh& m = meshes[static_cast<std::size_t>(n.mesh)];
    for (const Vec3& p : m.positions) {
      // NaN coordinates are kept in the data but must not poison the bounds.
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Vec3 w = transform_point(n.world, p);
      if (is_finite(w)) b.add(w);
    }
  }
  return b;
}

}  // namespace asekit
