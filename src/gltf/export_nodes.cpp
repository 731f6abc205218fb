// Scene nodes → glTF nodes: TRS, stretch chains for what TRS cannot hold,
// cameras and lights (export_builder.h).
#include "export_builder.h"

namespace asekit::gltf::export_detail {

void put_trs(Json& j, const Trs& t) {
  if (t.t != Vec3(0.f)) j["translation"] = vec({t.t.x, t.t.y, t.t.z});
  if (t.r != Quat(1.f, 0.f, 0.f, 0.f)) j["rotation"] = vec({t.r.x, t.r.y, t.r.z, t.r.w});
  if (t.s != Vec3(1.f)) j["scale"] = vec({t.s.x, t.s.y, t.s.z});
}

// A node needs the stretch chain when its local has shear TRS cannot hold
// (beyond rounding), or a track carries a scale axis. A singular local
// cannot be split so: it keeps its nearest TRS, with a warning.
bool Builder::needs_chain(std::int32_t i) {
  const Node& n = scene_.nodes[static_cast<std::size_t>(i)];
  const bool singular = !(std::abs(det3(n.local)) > 1e-20f);
  const Trs trs = decompose_trs(n.local);
  const glm::mat3 l3(n.local);
  const float scale_sum = glm::length(l3[0]) + glm::length(l3[1]) + glm::length(l3[2]);
  if (trs.residual > kTrsResidual * std::max(1.f, scale_sum)) {
    if (!singular) return true;
    warn("gltf.shear", "node \"" + printable(n.name) + "\": sheared transform written as its nearest TRS");
    return false;
  }
  if (singular) return false;
  for (const Clip& c : scene_.animation.clips)
    for (const NodeTracks& t : c.tracks)
      if (t.node == i && !t.scale_axis.empty()) return true;
  return false;
}

Json Builder::node_json(std::int32_t i) {
  const Node& n = scene_.nodes[static_cast<std::size_t>(i)];
  Json j = {{"name", n.name}};
  Json extras = {{"kind", to_string(n.kind)}};
  if (n.wireframe_color && is_finite(*n.wireframe_color))
    extras["wireframe_color"] = vec({n.wireframe_color->r, n.wireframe_color->g, n.wireframe_color->b});
  // glTF nodes hold only TRS-decomposable transforms (a sheared `matrix` is
  // invalid too): a local TRS cannot hold becomes the stretch chain (below).
  const Trs trs = decompose_trs(n.local);
  // Helper objects (Max dummies) have a class and a box that asekit's overlay
  // draws; glTF has neither, so they travel in extras.
  if (n.helper >= 0 && static_cast<std::size_t>(n.helper) < scene_.helpers.size()) {
    const Helper& h = scene_.helpers[static_cast<std::size_t>(n.helper)];
    Json hj = {{"class", h.helper_class}};
    if (!h.bounds.empty() && is_finite(h.bounds.min) && is_finite(h.bounds.max)) {
      hj["min"] = vec({h.bounds.min.x, h.bounds.min.y, h.bounds.min.z});
      hj["max"] = vec({h.bounds.max.x, h.bounds.max.y, h.bounds.max.z});
    }
    extras["helper"] = std::move(hj);
  }
  j["extras"] = {{"asekit", std::move(extras)}};
  if (static_cast<std::size_t>(i) < opt_.node_extras.size()) add_extras(j, opt_.node_extras[static_cast<std::size_t>(i)]);
  put_trs(j, trs);
  if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < scene_.meshes.size()) {
    const Mesh& m = scene_.meshes[static_cast<std::size_t>(n.mesh)];
    const bool skinned = m.skin >= 0 && static_cast<std::size_t>(m.skin) < scene_.skins.size();
    if (!skinned) {
      // asekit keeps mirrored nodes' triangles facing outward in WORLD space;
      // glTF reverses the front face of negative-determinant nodes itself, so
      // the local order must be counter-clockwise: rewind once here.
      const std::int32_t wire = n.wireframe_color ? i : kNone;
      const int k = mesh(n.mesh, det3(n.world) < 0.f, false, nullptr, -1, wire);
      if (k >= 0) {
        j["mesh"] = k;
        if (morph_targets_[static_cast<std::size_t>(n.mesh)] > 0 && morph_node_[static_cast<std::size_t>(n.mesh)] < 0)
          morph_node_[static_cast<std::size_t>(n.mesh)] = tip(i);
      }
    }
  }
  if (n.shape >= 0 && static_cast<std::size_t>(n.shape) < scene_.shapes.size()) {
    if (j.contains("mesh")) {
      warn("gltf.shape", "node \"" + printable(n.name) + "\": has a mesh and a shape; the shape is not exported");
    } else {
      const int k = shape_mesh(n.shape, n);
      if (k >= 0) j["mesh"] = k;
    }
  }
  if (!children_[static_cast<std::size_t>(i)].empty()) j["children"] = children_[static_cast<std::size_t>(i)];
  if (stretch_tip_[static_cast<std::size_t>(i)] >= 0) {
    const Chain c = decompose_chain(n.local, Quat(1.f, 0.f, 0.f, 0.f));
    Json tip_node = {{"name", n.name + ".unstretch"}, {"extras", {{"asekit", {{"role", "unstretch"}}}}}};
    const Quat vt = glm::conjugate(c.v);
    if (vt != Quat(1.f, 0.f, 0.f, 0.f)) tip_node["rotation"] = vec({vt.x, vt.y, vt.z, vt.w});
    for (const char* key : {"mesh", "children"})
      if (j.contains(key)) tip_node[key] = j[key], j.erase(key);
    Json mid = {{"name", n.name + ".stretch"},
                {"children", Json::array({stretch_tip_[static_cast<std::size_t>(i)]})},
                {"extras", {{"asekit", {{"role", "stretch"}}}}}};
    put_trs(mid, Trs{Vec3(0.f), c.v, c.s, 0.f});
    j.erase("translation"), j.erase("rotation"), j.erase("scale");
    put_trs(j, Trs{c.t, c.r, Vec3(1.f), 0.f});
    j["children"] = Json::array({stretch_mid_[static_cast<std::size_t>(i)]});
    chain_nodes_.push_back(std::move(mid));
    chain_nodes_.push_back(std::move(tip_node));
  }
  return j;
}

// glTF cameras and lights look down their node's −Z with +Y up; a Max node
// converted to GL axes looks down local −Y with −Z up. A child node turned by
// −90° about X carries the camera / light.
const Quat kViewFix = glm::angleAxis(-glm::half_pi<float>(), Vec3(1.f, 0.f, 0.f));

void Builder::cameras_and_lights() {
  for (std::size_t i = 0; i < scene_.nodes.size(); ++i) {
    const Node& n = scene_.nodes[i];
    Json child = {{"name", n.name + ".view"}, {"rotation", vec({kViewFix.x, kViewFix.y, kViewFix.z, kViewFix.w})}};
    if (n.camera >= 0 && static_cast<std::size_t>(n.camera) < scene_.cameras.size()) {
      const Camera& c = scene_.cameras[static_cast<std::size_t>(n.camera)];
      float yfov = c.fov_y;
      if (!(yfov > 1e-4f && yfov < 3.14f)) yfov = 0.7854f;
      float znear = c.near_clip > 1e-6f ? c.near_clip : 0.01f;
      float zfar = c.far_clip > znear ? c.far_clip : znear * 1000.f;
      Json persp = {{"yfov", num(yfov)}, {"znear", num(znear)}, {"zfar", num(zfar)}};
      if (c.fov_x > 1e-4f && c.fov_x < 3.14f)
        persp["aspectRatio"] = num(std::tan(c.fov_x * 0.5f) / std::tan(yfov * 0.5f));
      cameras_.push_back({{"name", n.name}, {"type", "perspective"}, {"perspective", persp}});
      camera_of_node_[static_cast<std::int32_t>(i)] = static_cast<int>(cameras_.size() - 1);
      child["camera"] = cameras_.size() - 1;
      child["extras"] = {{"asekit", {{"source_node", i}, {"role", "camera"}}}};
    } else if (n.light >= 0 && static_cast<std::size_t>(n.light) < scene_.lights.size()) {
      const Light& l = scene_.lights[static_cast<std::size_t>(n.light)];
      Json lj = {{"name", n.name},
                 {"color", vec({std::max(0.f, l.color.r), std::max(0.f, l.color.g), std::max(0.f, l.color.b)})},
                 {"intensity", num(std::isfinite(l.intensity) ? std::max(0.f, l.intensity) : 1.f)}};
      if (l.type == LightType::kOmni) {
        lj["type"] = "point";
      } else if (l.type == LightType::kDirectional) {
        lj["type"] = "directional";
      } else {
        lj["type"] = "spot";
        // Max's hotspot / falloff are full cone angles; glTF wants half angles
        // with 0 ≤ inner < outer ≤ π/2.
        const float outer = std::clamp(l.falloff * 0.5f, 1e-3f, glm::half_pi<float>());
        const float inner = std::clamp(l.hotspot * 0.5f, 0.f, outer * 0.999f);
        lj["spot"] = {{"innerConeAngle", num(inner)}, {"outerConeAngle", num(outer)}};
      }
      if (!l.enabled) lj["extras"] = {{"enabled", false}};
      lights_.push_back(std::move(lj));
      light_of_node_[static_cast<std::int32_t>(i)] = static_cast<int>(lights_.size() - 1);
      child["extensions"] = {{"KHR_lights_punctual", {{"light", lights_.size() - 1}}}};
      child["extras"] = {{"asekit", {{"source_node", i}, {"role", "light"}}}};
      extensions_.insert("KHR_lights_punctual");
    } else {
      continue;
    }
    nodes_.push_back(std::move(child));
    nodes_[static_cast<std::size_t>(tip(static_cast<std::int32_t>(i)))]["children"].push_back(nodes_.size() - 1);
  }
}

}  // namespace asekit::gltf::export_detail
