// glTF nodes → Scene nodes: hierarchy, asekit's helper nodes folded back
// (.stretch / .unstretch chains, skinned-mesh and rest-joint helpers), content
// attached, cameras and lights (import_gltf_importer.h).
#include "import_gltf_importer.h"

namespace asekit::gltf_import {

void Importer::read_nodes() {
  const Json& nodes = array("nodes");
  gcount_ = nodes.size();
  gparent_.assign(gcount_, kNone);
  role_.assign(gcount_, Kind::kNone);
  source_node_.assign(gcount_, -1);
  trs_.assign(gcount_, {});
  glocal_.assign(gcount_, Mat4(1.f));
  gworld_.assign(gcount_, Mat4(1.f));
  for (std::size_t i = 0; i < gcount_; ++i) {
    const Json& n = nodes[i];
    const std::string path = "/nodes/" + std::to_string(i);
    NodeTrs& t = trs_[i];
    float v[16];
    if (const Json* mj = member(n, "matrix")) {
      if (num_array(mj, 16, v)) {
        Mat4 m;
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) m[c][r] = v[c * 4 + r];
        glocal_[i] = m;
        t.from_matrix = true;
        if (member(n, "translation") || member(n, "rotation") || member(n, "scale"))
          warning("gltf.node-transform", path, "both matrix and TRS; the matrix is used");
      } else {
        error("gltf.node-transform", path + "/matrix", "not 16 finite numbers; identity used");
      }
    } else {
      if (const Json* tj = member(n, "translation")) {
        if (num_array(tj, 3, v)) t.t = Vec3(v[0], v[1], v[2]);
        else error("gltf.node-transform", path + "/translation", "not 3 finite numbers; ignored");
      }
      if (const Json* rj = member(n, "rotation")) {
        const Quat q = num_array(rj, 4, v) ? Quat(v[3], v[0], v[1], v[2]) : Quat(0.f, 0.f, 0.f, 0.f);
        if (glm::length(q) > 1e-6f) t.r = glm::normalize(q);
        else error("gltf.node-transform", path + "/rotation", "not a non-zero quaternion; identity used");
      }
      if (const Json* sj = member(n, "scale")) {
        if (num_array(sj, 3, v)) t.s = Vec3(v[0], v[1], v[2]);
        else error("gltf.node-transform", path + "/scale", "not 3 finite numbers; ignored");
      }
      glocal_[i] = glm::translate(Mat4(1.f), t.t) * glm::mat4_cast(t.r) * glm::scale(Mat4(1.f), t.s);
    }
    if (!is_finite(glocal_[i])) {
      error("gltf.node-transform", path, "non-finite transform; identity used");
      glocal_[i] = Mat4(1.f);
      t = NodeTrs{};
    }
    if (const Json* ax = asekit_extras(n)) {
      const std::string role = str(member(*ax, "role"));
      if (role == "camera") role_[i] = Kind::kCamera;
      else if (role == "light") role_[i] = Kind::kLight;
      else if (role == "skinned_mesh") role_[i] = Kind::kSkinnedMesh;
      else if (role == "rest_joint") role_[i] = Kind::kRestJoint;
      else if (role == "skeleton_root") role_[i] = Kind::kSkeletonRoot;
      else if (role == "stretch") role_[i] = Kind::kStretch;
      else if (role == "unstretch") role_[i] = Kind::kUnstretch;
      std::uint64_t src = 0;
      if (as_uint(member(*ax, "source_node"), src) && src < gcount_) source_node_[i] = static_cast<std::int64_t>(src);
    }
  }
}

// gparent_ from the nodes' children, each link checked: a bad index, a second
// parent or a cycle drops the link (an error).
void Importer::link_children() {
  const Json& nodes = array("nodes");
  // Union–find over trees whose representative knows the tree's root: linking
  // c (a root) under p closes a cycle exactly when p's root is c.
  std::vector<std::int32_t> dsu(gcount_), top(gcount_);
  for (std::size_t i = 0; i < gcount_; ++i) dsu[i] = top[i] = static_cast<std::int32_t>(i);
  auto find = [&](std::int32_t x) {
    std::int32_t r = x;
    while (dsu[static_cast<std::size_t>(r)] != r) r = dsu[static_cast<std::size_t>(r)];
    while (dsu[static_cast<std::size_t>(x)] != r) {
      const std::int32_t next = dsu[static_cast<std::size_t>(x)];
      dsu[static_cast<std::size_t>(x)] = r;
      x = next;
    }
    return r;
  };
  for (std::size_t p = 0; p < gcount_; ++p) {
    const Json* ch = member(nodes[p], "children");
    if (!ch) continue;
    const std::string path = "/nodes/" + std::to_string(p) + "/children";
    if (!ch->is_array()) {
      error("gltf.type", path, "not an array; ignored");
      continue;
    }
    for (std::size_t k = 0; k < ch->size(); ++k) {
      std::uint64_t c = 0;
      if (!as_uint(&(*ch)[k], c) || c >= gcount_) {
        error("gltf.index", path + "/" + std::to_string(k), "not a node index; link dropped");
        continue;
      }
      const auto ci = static_cast<std::size_t>(c);
      if (gparent_[ci] != kNone) {
        error("gltf.two-parents", path + "/" + std::to_string(k),
              "node " + std::to_string(c) + " already has parent " + std::to_string(gparent_[ci]) + "; link dropped");
        continue;
      }
      const std::int32_t rp = find(static_cast<std::int32_t>(p));
      if (ci == p || top[static_cast<std::size_t>(rp)] == static_cast<std::int32_t>(ci)) {
        error("gltf.cycle", path + "/" + std::to_string(k),
              "linking node " + std::to_string(c) + " under node " + std::to_string(p) + " closes a cycle; link dropped");
        continue;
      }
      gparent_[ci] = static_cast<std::int32_t>(p);
      dsu[static_cast<std::size_t>(find(static_cast<std::int32_t>(ci)))] = rp;
    }
  }
}

// gworld_ in an iterative parents-first walk; returns each node's children.
std::vector<std::vector<std::int32_t>> Importer::children_and_worlds() {
  std::vector<std::vector<std::int32_t>> kids(gcount_);
  std::vector<std::int32_t> stack;
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (gparent_[i] == kNone) stack.push_back(static_cast<std::int32_t>(i));
    else kids[static_cast<std::size_t>(gparent_[i])].push_back(static_cast<std::int32_t>(i));
  }
  while (!stack.empty()) {
    const auto i = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    gworld_[i] = gparent_[i] == kNone ? glocal_[i] : gworld_[static_cast<std::size_t>(gparent_[i])] * glocal_[i];
    for (const std::int32_t c : kids[i]) stack.push_back(c);
  }
  return kids;
}

// asekit's own helper nodes are folded away when they look as asekit writes
// them: role_ keeps the kind of those that fold, kNone elsewhere.
void Importer::fold_helpers(const std::vector<std::vector<std::int32_t>>& kids) {
  const Json& nodes = array("nodes");
  for (std::size_t i = 0; i < gcount_; ++i) {
    const Json& n = nodes[i];
    const bool leaf = kids[i].empty();
    bool fold = false;
    switch (role_[i]) {
      case Kind::kCamera:
      case Kind::kLight:
        fold = leaf && gparent_[i] != kNone && !member(n, "mesh");
        break;
      case Kind::kSkinnedMesh:
        fold = leaf && gparent_[i] == kNone && member(n, "mesh") && source_node_[i] >= 0 &&
               role_[static_cast<std::size_t>(source_node_[i])] == Kind::kNone &&
               !member(nodes[static_cast<std::size_t>(source_node_[i])], "mesh");
        break;
      case Kind::kRestJoint:
        fold = leaf && !member(n, "mesh") && !member(n, "camera");
        break;
      case Kind::kSkeletonRoot:  // an identity root above a skeleton: its children become roots
        fold = gparent_[i] == kNone && !member(n, "mesh") && !member(n, "camera") && !member(n, "skin") &&
               glocal_[i] == Mat4(1.f);
        break;
      case Kind::kStretch:  // only rotation and scale, one child: the ".unstretch"
        fold = gparent_[i] != kNone && kids[i].size() == 1 && !member(n, "mesh") && !member(n, "translation") &&
               !member(n, "matrix") && role_[static_cast<std::size_t>(kids[i][0])] == Kind::kUnstretch;
        break;
      case Kind::kUnstretch:
        fold = gparent_[i] != kNone && role_[static_cast<std::size_t>(gparent_[i])] == Kind::kStretch &&
               !member(n, "translation") && !member(n, "scale") && !member(n, "matrix");
        break;
      case Kind::kNone: break;
    }
    if (!fold) role_[i] = Kind::kNone;
  }
}

// A stretch chain folds only whole: both parts, under a node of its own
// (chain_top_, chain_stretch_); a part of a broken chain is kept as a node.
void Importer::fold_chains(const std::vector<std::vector<std::int32_t>>& kids) {
  chain_top_.assign(gcount_, kNone);
  chain_stretch_.assign(gcount_, kNone);
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (role_[i] != Kind::kStretch) continue;
    const auto tip = static_cast<std::size_t>(kids[i][0]);
    const auto head = static_cast<std::size_t>(gparent_[i]);
    if (role_[tip] != Kind::kUnstretch || role_[head] != Kind::kNone) {
      role_[i] = Kind::kNone;
      if (role_[tip] == Kind::kUnstretch) role_[tip] = Kind::kNone;
      continue;
    }
    chain_top_[i] = chain_top_[tip] = static_cast<std::int32_t>(head);
    chain_stretch_[head] = static_cast<std::int32_t>(i);
  }
  for (std::size_t i = 0; i < gcount_; ++i)
    if (role_[i] == Kind::kUnstretch && chain_top_[i] == kNone) role_[i] = Kind::kNone;
}

// The Scene nodes of the glTF nodes that are not folded (scene_of_), a folded
// chain's parts mapped to its top.
void Importer::make_nodes(const std::vector<std::vector<std::int32_t>>& kids) {
  const Json& nodes = array("nodes");
  scene_of_.assign(gcount_, kNone);
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (role_[i] != Kind::kNone) continue;
    scene_of_[i] = static_cast<std::int32_t>(scene_.nodes.size());
    Node node;
    node.name = str(member(nodes[i], "name"));
    if (node.name.empty()) node.name = "node" + std::to_string(i);
    node.local = cm(glocal_[i]);
    scene_.nodes.push_back(std::move(node));
  }
  // A folded chain is its top node: local = top · stretch · unstretch, and
  // what hangs below the chain hangs below the top.
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (role_[i] != Kind::kStretch) continue;
    const auto head = static_cast<std::size_t>(chain_top_[i]);
    const auto tip = static_cast<std::size_t>(kids[i][0]);
    scene_of_[i] = scene_of_[tip] = scene_of_[head];
    scene_.nodes[static_cast<std::size_t>(scene_of_[head])].local = cm(glocal_[head] * glocal_[i] * glocal_[tip]);
  }
}

// extras.asekit of a glTF node: its kind, wireframe colour and helper object.
void Importer::read_node_extras(const Json& gnode, std::size_t scene_index) {
  Node& node = scene_.nodes[scene_index];
  const Json* ax = asekit_extras(gnode);
  if (!ax) return;
  static constexpr NodeKind kKinds[] = {NodeKind::kMesh,  NodeKind::kHelper, NodeKind::kShape, NodeKind::kCamera,
                                        NodeKind::kLight, NodeKind::kTarget, NodeKind::kFrame, NodeKind::kBone};
  const std::string kind = str(member(*ax, "kind"));
  for (const NodeKind k : kKinds)
    if (kind == to_string(k)) node.kind = k, explicit_kind_[scene_index] = true;
  float wc[3];
  if (num_array(member(*ax, "wireframe_color"), 3, wc)) node.wireframe_color = Vec3(wc[0], wc[1], wc[2]);
  // asekit's helper objects: class and local box (docs/gltf.md "Conventions").
  if (const Json* hj = member(*ax, "helper"); hj && hj->is_object()) {
    Helper h;
    h.helper_class = str(member(*hj, "class"));
    float lo[3], hi[3];
    if (num_array(member(*hj, "min"), 3, lo) && num_array(member(*hj, "max"), 3, hi)) {
      h.bounds.add(cp(Vec3(lo[0], lo[1], lo[2])));
      h.bounds.add(cp(Vec3(hi[0], hi[1], hi[2])));
    }
    node.helper = static_cast<std::int32_t>(scene_.helpers.size());
    scene_.helpers.push_back(std::move(h));
  }
}

void Importer::build_hierarchy() {
  link_children();
  const std::vector<std::vector<std::int32_t>> kids = children_and_worlds();
  fold_helpers(kids);
  fold_chains(kids);
  make_nodes(kids);
  const Json& nodes = array("nodes");
  explicit_kind_.assign(scene_.nodes.size(), false);
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (scene_of_[i] == kNone || chain_top_[i] != kNone) continue;
    Node& node = scene_.nodes[static_cast<std::size_t>(scene_of_[i])];
    if (gparent_[i] != kNone) node.parent = scene_of_[static_cast<std::size_t>(gparent_[i])];
    read_role(nodes[i], node);
    read_node_extras(nodes[i], static_cast<std::size_t>(scene_of_[i]));
  }
}

// A character export's attachment / hit-volume node (extras.asekit_attachment,
// extras.asekit_hit_volume): marked, its object kept as text.
void Importer::read_role(const Json& gnode, Node& node) {
  const Json* ex = member(gnode, "extras");
  if (!ex) return;
  const std::pair<const char*, NodeRole> kRoles[] = {{"asekit_attachment", NodeRole::kAttachment},
                                                     {"asekit_hit_volume", NodeRole::kHitVolume}};
  for (const auto& [key, role] : kRoles)
    if (const Json* r = member(*ex, key); r && r->is_object()) {
      node.role = role;
      node.role_json = r->dump(-1, ' ', false, Json::error_handler_t::replace);
      return;
    }
}

void Importer::attach_content() {
  const Json& nodes = array("nodes");
  const std::size_t mesh_count = array("meshes").size(), skin_count = array("skins").size();
  // Skin joints are bones unless extras say otherwise.
  for (const Json& skin : array("skins")) {
    const Json* joints = member(skin, "joints");
    if (!joints || !joints->is_array()) continue;
    for (const Json& j : *joints) {
      std::uint64_t g = 0;
      if (!as_uint(&j, g) || g >= gcount_ || scene_of_[static_cast<std::size_t>(g)] == kNone) continue;
      const auto si = static_cast<std::size_t>(scene_of_[static_cast<std::size_t>(g)]);
      if (!explicit_kind_[si]) scene_.nodes[si].kind = NodeKind::kBone;
    }
  }
  mesh_of_node_.assign(gcount_, kNone);
  gmesh_of_node_.assign(gcount_, -1);
  for (std::size_t g = 0; g < gcount_; ++g) {
    const Json* mj = member(nodes[g], "mesh");
    if (!mj) continue;
    const std::string path = "/nodes/" + std::to_string(g);
    std::uint64_t gm = 0, gs = 0;
    if (!as_uint(mj, gm) || gm >= mesh_count) {
      error("gltf.index", path + "/mesh", "not a mesh index; ignored");
      continue;
    }
    std::int64_t skin = -1;
    if (const Json* sj = member(nodes[g], "skin")) {
      if (as_uint(sj, gs) && gs < skin_count) skin = static_cast<std::int64_t>(gs);
      else error("gltf.index", path + "/skin", "not a skin index; mesh kept unskinned");
    }
    std::int32_t target = scene_of_[g];
    if (role_[g] == Kind::kSkinnedMesh) target = scene_of_[static_cast<std::size_t>(source_node_[g])];
    if (target == kNone) continue;
    const bool flip = skin < 0 && det3(gworld_[g]) < 0.f;
    const auto [mesh, shape] = build_mesh(gm, skin, flip);
    Node& node = scene_.nodes[static_cast<std::size_t>(target)];
    const bool explicit_kind = explicit_kind_[static_cast<std::size_t>(target)];
    if (mesh != kNone) {
      node.mesh = mesh;
      if (!explicit_kind) node.kind = NodeKind::kMesh;
    }
    if (shape != kNone) {
      node.shape = shape;
      // asekit draws shapes in the node's wireframe colour (its exports: an unlit line material).
      if (const std::int32_t lm = shape_material_[static_cast<std::size_t>(shape)]; lm != kNone && !node.wireframe_color)
        node.wireframe_color = scene_.materials[static_cast<std::size_t>(lm)].diffuse;
      if (!explicit_kind && mesh == kNone) node.kind = NodeKind::kShape;
    }
    mesh_of_node_[g] = mesh;
    gmesh_of_node_[g] = static_cast<std::int64_t>(gm);
  }
}

// ---- cameras and lights ----------------------------------------------------------

Camera Importer::read_camera(const Json& c, std::size_t index) {
  Camera cam;
  const std::string type = str(member(c, "type"));
  if (const Json* pj = member(c, "perspective"); pj && type != "orthographic") {
    const double yfov = as_num(member(*pj, "yfov"), 0.7854);
    cam.fov_y = static_cast<float>(yfov > 1e-4 && yfov < 3.14 ? yfov : 0.7854);
    const double aspect = as_num(member(*pj, "aspectRatio"), 0.0);
    camera_aspect_[index] = aspect > 0.0 ? aspect : 0.0;
    cam.fov_x = aspect > 0.0 ? static_cast<float>(2.0 * std::atan(std::tan(cam.fov_y * 0.5) * aspect)) : cam.fov_y;
    const double znear = as_num(member(*pj, "znear"), 0.1);
    cam.near_clip = static_cast<float>(znear > 0.0 && znear < 1e30 ? znear : 0.1);
    // No zfar is an infinite projection: a far plane well beyond the near one.
    const double zfar = as_num(member(*pj, "zfar"), std::max(1000.0, cam.near_clip * 1e6));
    cam.far_clip = static_cast<float>(zfar > cam.near_clip && zfar < 1e30 ? zfar : std::max(1000.0, cam.near_clip * 1e6));
  } else if (const Json* oj = member(c, "orthographic")) {
    warning("gltf.orthographic", "/cameras/" + std::to_string(index),
            "orthographic camera read as a perspective one (asekit cameras are perspective)");
    cam.near_clip = static_cast<float>(as_num(member(*oj, "znear"), 0.1));
    cam.far_clip = static_cast<float>(as_num(member(*oj, "zfar"), 1000.0));
  } else {
    error("gltf.camera", "/cameras/" + std::to_string(index), "neither perspective nor orthographic; defaults used");
  }
  return cam;
}

Light Importer::read_light(const Json& l, std::size_t index) {
  Light out;
  const std::string type = str(member(l, "type"));
  if (type == "directional") out.type = LightType::kDirectional;
  else if (type == "spot") out.type = LightType::kSpot;
  else if (type != "point")
    warning("gltf.light", "/extensions/KHR_lights_punctual/lights/" + std::to_string(index), "unknown type; point used");
  float v[3];
  if (num_array(member(l, "color"), 3, v)) out.color = Vec3(v[0], v[1], v[2]);
  out.intensity = static_cast<float>(as_num(member(l, "intensity"), 1.0));
  if (const Json* sp = member(l, "spot")) {
    out.hotspot = static_cast<float>(2.0 * as_num(member(*sp, "innerConeAngle"), 0.0));
    out.falloff = static_cast<float>(2.0 * as_num(member(*sp, "outerConeAngle"), glm::quarter_pi<double>()));
  } else if (out.type == LightType::kSpot) {
    out.hotspot = 0.f;
    out.falloff = glm::half_pi<float>();
  }
  if (const Json* ex = member(l, "extras"))
    if (const Json* en = member(*ex, "enabled"); en && en->is_boolean()) out.enabled = en->get<bool>();
  return out;
}

std::int32_t Importer::view_node(std::size_t g, const Mat4& view_fix) {
  if (role_[g] == Kind::kCamera || role_[g] == Kind::kLight) return scene_of_[static_cast<std::size_t>(gparent_[g])];
  if (scene_of_[g] == kNone) return kNone;
  Node child;
  child.name = scene_.nodes[static_cast<std::size_t>(scene_of_[g])].name + ".view";
  child.parent = scene_of_[g];
  child.local = view_fix;
  scene_.nodes.push_back(std::move(child));
  explicit_kind_.push_back(false);
  return static_cast<std::int32_t>(scene_.nodes.size()) - 1;
}

void Importer::import_cameras_lights() {
  const Json& nodes = array("nodes");
  const Json& cams = array("cameras");
  const Json* lights = nullptr;
  if (const Json* ext = member(reader_.json(), "extensions"))
    if (const Json* lp = member(*ext, "KHR_lights_punctual")) lights = member(*lp, "lights");
  if (lights && !lights->is_array()) lights = nullptr;
  // glTF cameras / lights look down their node's −Z; asekit's (converted Max)
  // nodes look down −Y with −Z up: a node of glTF's own gets a child turned by
  // +90° about X (asekit's exports already carry that child, folded back here).
  const Mat4 view_fix = cm(glm::mat4_cast(glm::angleAxis(glm::half_pi<float>(), Vec3(1.f, 0.f, 0.f))));
  camera_nodes_.assign(cams.size(), {});
  camera_aspect_.assign(cams.size(), 0.0);
  light_nodes_.assign(lights ? lights->size() : 0, {});
  for (std::size_t g = 0; g < gcount_; ++g) {
    const Json& n = nodes[g];
    const std::string path = "/nodes/" + std::to_string(g);
    std::int32_t camera = kNone, light = kNone;
    std::uint64_t ci = 0, li = 0;
    if (const Json* cj = member(n, "camera")) {
      if (!as_uint(cj, ci) || ci >= cams.size()) {
        error("gltf.index", path + "/camera", "not a camera index; ignored");
      } else {
        camera = static_cast<std::int32_t>(scene_.cameras.size());
        scene_.cameras.push_back(read_camera(cams[static_cast<std::size_t>(ci)], static_cast<std::size_t>(ci)));
      }
    }
    if (const Json* ext = member(n, "extensions"))
      if (const Json* lp = member(*ext, "KHR_lights_punctual")) {
        if (!lights || !as_uint(member(*lp, "light"), li) || li >= lights->size()) {
          error("gltf.index", path + "/extensions/KHR_lights_punctual/light", "not a light index; ignored");
        } else {
          light = static_cast<std::int32_t>(scene_.lights.size());
          scene_.lights.push_back(read_light((*lights)[static_cast<std::size_t>(li)], static_cast<std::size_t>(li)));
        }
      }
    if (camera == kNone && light == kNone) continue;
    const std::int32_t target = view_node(g, view_fix);
    if (target == kNone) continue;
    Node& node = scene_.nodes[static_cast<std::size_t>(target)];
    if (camera != kNone) node.camera = camera, camera_nodes_[static_cast<std::size_t>(ci)].push_back(target);
    if (light != kNone) node.light = light, light_nodes_[static_cast<std::size_t>(li)].push_back(target);
    if (!explicit_kind_[static_cast<std::size_t>(target)]) node.kind = camera != kNone ? NodeKind::kCamera : NodeKind::kLight;
  }
}

}  // namespace asekit::gltf_import
