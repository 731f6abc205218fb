// A loaded character → glTF: the model with its character clips baked into
// plain sampled clips, attachments and hit volumes as extra nodes, and the
// character's data as extras; export_gltf does the rest.
#include "asekit/gltf/export_character.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace asekit::gltf {

namespace {

using Json = nlohmann::json;

Json vec3(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

// Clip times of view `ci` to sample at: both ends, the source's frames and
// every source key inside the range (so linear keys are reproduced exactly).
std::vector<double> bake_times(const anim::ClipSet& set, std::size_t ci) {
  const anim::ClipView& v = set.clips()[ci];
  const double dur = v.duration_s();
  std::vector<double> t = {0.0, dur};
  double fps = set.model().time.frames_per_second;
  if (v.source >= 0 && static_cast<std::size_t>(v.source) < set.sources().size())
    fps = set.sources()[static_cast<std::size_t>(v.source)].scene->time.frames_per_second;
  // Frames cost one pose each: a very long clip gets every step-th frame, so the
  // baked samples stay within kMaxNodeSamples (keys are always kept).
  constexpr double kMaxNodeSamples = double(1u << 22);
  if (fps > 0.0 && std::isfinite(fps)) {
    const double frames = std::floor(dur * fps);
    const double step = std::max(1.0, std::ceil(frames * double(std::max<std::size_t>(1, set.node_count())) / kMaxNodeSamples));
    for (double k = step; k / fps < dur; k += step) t.push_back(k / fps);
  }
  if (const Clip* src = set.source_clip(ci)) {
    const auto add = [&](const std::vector<float>& keys) {
      for (float k : keys) t.push_back(double(k) - v.start_s);
    };
    for (const NodeTracks& tr : src->tracks) {
      add(tr.position.times_s);
      add(tr.rotation.times_s);
      add(tr.scale.times_s);
      add(tr.scale_axis.times_s);
    }
  }
  std::erase_if(t, [&](double x) { return !(x >= 0.0 && x <= dur); });
  std::sort(t.begin(), t.end());
  std::vector<double> merged;
  for (double x : t)
    if (merged.empty() || float(x) > float(merged.back())) merged.push_back(x);
  return merged;
}

// View `ci` as a Clip of sampled linear tracks on the model's animated nodes.
Clip bake_clip(const anim::ClipSet& set, std::size_t ci) {
  const anim::ClipView& v = set.clips()[ci];
  Clip out;
  out.name = v.name;
  out.start_s = 0.0;
  out.end_s = v.duration_s();
  const std::vector<double> times = bake_times(set, ci);
  const std::size_t n = set.node_count();
  std::vector<anim::NodeTransform> pose(n);
  std::vector<std::uint32_t> cache(set.cache_size(ci), 0u);
  std::vector<std::vector<anim::NodeTransform>> samples(times.size());
  std::vector<bool> animated(n, false);
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!set.sample_local(ci, times[k], pose, cache)) return out;
    samples[k] = pose;
    for (std::size_t i = 0; i < n; ++i) animated[i] = animated[i] || pose[i].animated;
  }
  const std::span<const TransformParts> rest = set.model_rest();
  for (std::size_t i = 0; i < n; ++i) {
    if (!animated[i]) continue;
    NodeTracks tr;
    tr.node = static_cast<std::int32_t>(i);
    tr.rest_position = rest[i].position;
    tr.rest_rotation = rest[i].rotation;
    tr.rest_scale = rest[i].scale;
    tr.rest_scale_axis = rest[i].scale_axis;
    bool axis_used = false;
    for (Vec3Track* t : {&tr.position, &tr.scale}) t->interp = Interp::kLinear;
    tr.rotation.interp = Interp::kLinear;
    tr.scale_axis.interp = Interp::kLinear;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const anim::NodeTransform& p = samples[k][i];
      const float t = static_cast<float>(times[k]);
      tr.position.times_s.push_back(t);
      tr.position.values.push_back(p.translation);
      tr.rotation.times_s.push_back(t);
      tr.rotation.values.push_back(p.rotation);
      tr.scale.times_s.push_back(t);
      tr.scale.values.push_back(p.scale);
      tr.scale_axis.times_s.push_back(t);
      tr.scale_axis.values.push_back(p.scale_axis);
      axis_used = axis_used || std::abs(p.scale_axis.w) < 1.f - 1e-7f;
    }
    if (!axis_used) tr.scale_axis = QuatTrack{};
    out.tracks.push_back(std::move(tr));
  }
  return out;
}

std::int32_t append_node(Scene& s, Node n) {
  const auto i = static_cast<std::int32_t>(s.nodes.size());
  const Mat4 parent = n.parent >= 0 ? s.nodes[static_cast<std::size_t>(n.parent)].world : Mat4(1.f);
  n.world = parent * n.local;
  n.mirrored = glm::determinant(glm::mat3(n.world)) < 0.f;
  s.nodes.push_back(std::move(n));
  s.order.push_back(i);
  if (s.nodes.back().parent < 0) s.roots.push_back(i);
  return i;
}

// The attached model's nodes under a node at the bone (local = offset), with
// its meshes, skins and materials; cameras, lights, helpers and shapes are left out.
std::int32_t merge_attachment(Scene& s, const character::LoadedAttachment& a) {
  Node top;
  top.name = a.name;
  top.parent = a.bone;
  top.local = a.offset;
  const std::int32_t anchor = append_node(s, std::move(top));
  const Scene& m = *a.model;
  const auto node_base = static_cast<std::int32_t>(s.nodes.size());
  const auto mesh_base = static_cast<std::int32_t>(s.meshes.size());
  const auto mat_base = static_cast<std::int32_t>(s.materials.size());
  const auto skin_base = static_cast<std::int32_t>(s.skins.size());
  const auto shift = [](std::int32_t i, std::int32_t base) { return i >= 0 ? i + base : i; };
  for (Material mat : m.materials) {
    mat.parent = shift(mat.parent, mat_base);
    for (std::int32_t& c : mat.submaterials) c = shift(c, mat_base);
    s.materials.push_back(std::move(mat));
  }
  for (Mesh mesh : m.meshes) {
    for (Submesh& sm : mesh.submeshes) sm.material = shift(sm.material, mat_base);
    mesh.skin = shift(mesh.skin, skin_base);
    s.meshes.push_back(std::move(mesh));
  }
  for (Skin sk : m.skins) {
    sk.mesh = shift(sk.mesh, mesh_base);
    for (std::int32_t& j : sk.joints) j = shift(j, node_base);
    s.skins.push_back(std::move(sk));
  }
  // Parents come first in Scene::order, so each parent's world is known.
  std::vector<std::int32_t> order = m.order;
  if (order.size() != m.nodes.size()) {
    order.clear();
    for (std::size_t i = 0; i < m.nodes.size(); ++i) order.push_back(static_cast<std::int32_t>(i));
  }
  // Nodes keep their own indices relative to node_base, so skins' joints stay right.
  for (std::size_t i = 0; i < m.nodes.size(); ++i) s.nodes.push_back({});
  for (std::int32_t oi : order) {
    if (oi < 0 || static_cast<std::size_t>(oi) >= m.nodes.size()) continue;
    Node n = m.nodes[static_cast<std::size_t>(oi)];
    n.parent = n.parent >= 0 ? n.parent + node_base : anchor;
    n.mesh = shift(n.mesh, mesh_base);
    n.material = shift(n.material, mat_base);
    if (n.kind == NodeKind::kCamera || n.kind == NodeKind::kLight) n.kind = NodeKind::kHelper;
    n.camera = n.light = n.helper = n.shape = kNone;
    n.target_of = kNone;
    const Mat4 parent = s.nodes[static_cast<std::size_t>(n.parent)].world;
    n.world = parent * n.local;
    n.mirrored = glm::determinant(glm::mat3(n.world)) < 0.f;
    const std::int32_t i = node_base + oi;
    s.nodes[static_cast<std::size_t>(i)] = std::move(n);
    s.order.push_back(i);
  }
  return anchor;
}

Json event_json(const character::LoadedCharacter& c, std::size_t ci) {
  Json events = Json::array();
  const anim::ClipView& v = c.clips->clips()[ci];
  for (std::size_t id = 0; id < v.event_times_s.size() && ci < c.event_ids.size() && id < c.event_ids[ci].size(); ++id) {
    const character::Event& e = c.event(ci, static_cast<std::uint32_t>(id));
    Json data = e.data_json.empty() ? Json() : Json::parse(e.data_json, nullptr, false);
    if (data.is_discarded()) data = Json();
    events.push_back({{"time_s", v.event_times_s[id]},
                      {"name", e.name},
                      {"bone", e.bone.empty() ? Json() : Json(e.bone)},
                      {"data", std::move(data)}});
  }
  return events;
}

Json hit_volume_json(const character::HitVolume& h) {
  return {{"name", h.name},         {"shape", character::to_string(h.shape)}, {"center", vec3(h.center)},
          {"radius", h.radius},     {"half_extents", vec3(h.half_extents)},   {"rotation_deg", vec3(h.rotation_deg)},
          {"a", vec3(h.a)},         {"b", vec3(h.b)}};
}

Json scene_json(const character::Character& d) {
  Json masks = Json::array(), transitions = Json::array();
  for (const character::Mask& m : d.masks) masks.push_back({{"name", m.name}, {"include", m.include}, {"exclude", m.exclude}});
  for (const character::Transition& t : d.transitions)
    transitions.push_back({{"from", t.from}, {"to", t.to}, {"duration_s", t.duration_s}});
  return {{"asekit_character", {{"name", d.name}, {"masks", std::move(masks)}, {"transitions", std::move(transitions)}}}};
}

std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace

Scene character_scene(const character::LoadedCharacter& c) {
  Scene s = *c.model;
  s.animation.clips.clear();
  for (std::size_t ci = 0; ci < c.clips->clips().size(); ++ci) s.animation.clips.push_back(bake_clip(*c.clips, ci));
  for (const character::LoadedAttachment& a : c.attachments)
    if (a.model && a.bone >= 0 && static_cast<std::size_t>(a.bone) < c.model->nodes.size()) merge_attachment(s, a);
  for (const character::LoadedHitVolume& h : c.hit_volumes) {
    if (h.bone < 0 || static_cast<std::size_t>(h.bone) >= c.model->nodes.size() || h.index >= c.doc.hit_volumes.size())
      continue;
    // The volume's numbers stay the file's (in the model file's own axes); the
    // node's local is the change of basis from those axes to the Scene's, so a
    // reader applying them in the node's space places them as asekit does.
    Node n;
    n.name = c.doc.hit_volumes[h.index].name;
    n.parent = h.bone;
    n.local = character::native_basis(*c.model);
    append_node(s, std::move(n));
  }
  return s;
}

ExportResult export_character(const character::LoadedCharacter& c, const ExportOptions& opt) {
  ExportResult bad;
  if (!c.model || !c.clips) {
    bad.diagnostics.error("gltf.character", {}, "the character has no model");
    return bad;
  }
  for (const character::LoadedAttachment& a : c.attachments)
    if (a.model && a.model->axes != c.model->axes) {
      bad.diagnostics.error("gltf.axes", {}, "attachment \"" + a.name + "\" is not in the model's axes");
      return bad;
    }
  try {
    const Scene s = character_scene(c);
    ExportOptions o = opt;
    o.node_extras.assign(s.nodes.size(), {});
    std::size_t next = c.model->nodes.size();
    for (const character::LoadedAttachment& a : c.attachments) {
      if (!a.model || a.bone < 0 || static_cast<std::size_t>(a.bone) >= c.model->nodes.size()) continue;
      o.node_extras[next] = dump({{"asekit_attachment", {{"name", a.name}}}});
      next += 1 + a.model->nodes.size();
    }
    for (const character::LoadedHitVolume& h : c.hit_volumes) {
      if (h.bone < 0 || static_cast<std::size_t>(h.bone) >= c.model->nodes.size() || h.index >= c.doc.hit_volumes.size())
        continue;
      o.node_extras[next++] = dump({{"asekit_hit_volume", hit_volume_json(c.doc.hit_volumes[h.index])}});
    }
    o.animation_extras.clear();
    for (std::size_t ci = 0; ci < c.clips->clips().size(); ++ci) {
      const anim::ClipView& v = c.clips->clips()[ci];
      o.animation_extras.push_back(dump({{"loop", v.loop}, {"speed", v.speed}, {"events", event_json(c, ci)}}));
    }
    o.scene_extras = dump(scene_json(c.doc));
    return export_gltf(s, o);
  } catch (const std::exception& e) {
    bad.diagnostics.error("gltf.internal", {}, std::string("glTF export failed: ") + e.what());
    return bad;
  }
}

}  // namespace asekit::gltf
