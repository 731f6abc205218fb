// glTF animations → Scene clips (import_gltf_importer.h).
#include "import_gltf_importer.h"

namespace asekit::gltf_import {

void Importer::import_animations() {
  const Json& anims = array("animations");
  for (std::size_t ai = 0; ai < anims.size(); ++ai) import_animation(anims[ai], ai);
}

// One animation → one Clip (dropped when it has no channels / samplers).
void Importer::import_animation(const Json& an, std::size_t ai) {
  const std::string apath = "/animations/" + std::to_string(ai);
  Clip clip;
  // A name written as "" is kept (asekit's exports of unnamed ASE clips).
  clip.name = member(an, "name") ? str(member(an, "name")) : "animation" + std::to_string(ai);
  if (const Json* ex = member(an, "extras"); ex && ex->is_object()) {
    Json other = *ex;
    other.erase("asekit");
    if (!other.empty()) clip.extras_json = other.dump(-1, ' ', false, Json::error_handler_t::replace);
    read_clip_extras(*ex, apath + "/extras", clip);
  }
  double start = 0.0, end = -1.0;
  if (const Json* ax = asekit_extras(an)) {
    // A timeline beyond ~30 years is not a real clip: ignored.
    start = as_num(member(*ax, "start_s"), 0.0);
    end = as_num(member(*ax, "end_s"), -1.0);
    if (!(std::abs(start) < 1e9)) start = 0.0;
    if (!(std::abs(end) < 1e9)) end = -1.0;
  }
  double last = 0.0;
  const Json* samplers = member(an, "samplers");
  const Json* channels = member(an, "channels");
  if (!samplers || !samplers->is_array() || !channels || !channels->is_array()) {
    error("gltf.animation", apath, "channels / samplers missing; animation dropped");
    return;
  }
  std::unordered_map<std::int32_t, std::size_t> track_of;
  Curves curves;
  for (std::size_t ci = 0; ci < channels->size(); ++ci) {
    Channel c;
    c.path = apath + "/channels/" + std::to_string(ci);
    std::uint64_t si = 0;
    if (!channel_target((*channels)[ci], *samplers, c, si)) continue;
    c.sampler_path = apath + "/samplers/" + std::to_string(si);
    if (!channel_samples((*samplers)[static_cast<std::size_t>(si)], c, last)) continue;
    if (c.is_pointer) settings_channel(c, start, curves);
    else if (c.target == "weights") weights_channel(c, start);
    else node_channel(c, start, clip, track_of);
  }
  settings_tracks(curves, clip);
  clip.start_s = start;
  clip.end_s = end >= start ? end : start + last;
  scene_.animation.clips.push_back(std::move(clip));
}

// The channel's sampler index and target: a node's translation / rotation /
// scale / weights, or a KHR_animation_pointer setting; false when dropped.
bool Importer::channel_target(const Json& ch, const Json& samplers, Channel& c, std::uint64_t& si) {
  const Json* target = member(ch, "target");
  if (!as_uint(member(ch, "sampler"), si) || si >= samplers.size()) {
    error("gltf.index", c.path + "/sampler", "not a sampler index; channel dropped");
    return false;
  }
  c.target = target ? str(member(*target, "path")) : std::string();
  // KHR_animation_pointer: camera / light settings (what asekit's exporter writes).
  if (c.target == "pointer") {
    const Json* ext = member(*target, "extensions");
    const Json* kp = ext ? member(*ext, "KHR_animation_pointer") : nullptr;
    const std::string pointer = kp ? str(member(*kp, "pointer")) : std::string();
    c.setting = parse_pointer(pointer);
    if (c.setting.field == SettingField::kNone) {
      warning("gltf.animation", c.path + "/target", "pointer " + show(pointer) + " not supported; channel dropped");
      return false;
    }
  } else if (!target || !as_uint(member(*target, "node"), c.gnode) || c.gnode >= gcount_) {
    warning("gltf.animation", c.path + "/target", "no target node; channel dropped");
    return false;
  }
  c.is_pointer = c.target == "pointer";
  const std::string& tp = c.target;
  c.comps = tp == "translation" || tp == "scale" ? 3
            : tp == "rotation"                   ? 4
            : tp == "weights"                    ? 1
            : c.is_pointer                       ? (c.setting.field == SettingField::kColor ? 3 : 1)
                                                 : 0;
  if (c.comps == 0) {
    warning("gltf.animation", c.path + "/target/path", "path " + show(tp) + " not supported; channel dropped");
    return false;
  }
  c.node = c.is_pointer ? kNone : scene_of_[static_cast<std::size_t>(c.gnode)];
  if (c.node == kNone && tp != "weights" && !c.is_pointer) {
    warning("gltf.animation", c.path, "targets a folded asekit helper node; channel dropped");
    return false;
  }
  return true;
}

// Morph targets of the node a weights channel drives (0: none readable).
std::size_t Importer::weights_per_key(std::uint64_t gnode) const {
  if (gmesh_of_node_.empty() || gmesh_of_node_[static_cast<std::size_t>(gnode)] < 0 ||
      mesh_of_node_[static_cast<std::size_t>(gnode)] == kNone)
    return 0;
  return morph_count_[static_cast<std::size_t>(mesh_of_node_[static_cast<std::size_t>(gnode)])];
}

// The sampler's keys, checked, as sample times and values (CUBICSPLINE
// resampled); `last` grows to the last key time. False when dropped.
bool Importer::channel_samples(const Json& s, Channel& c, double& last) {
  const std::string& spath = c.sampler_path;
  const std::string interp = member(s, "interpolation") ? str(member(s, "interpolation")) : "LINEAR";
  if (interp != "LINEAR" && interp != "STEP" && interp != "CUBICSPLINE") {
    error("gltf.animation", spath + "/interpolation", "not LINEAR, STEP or CUBICSPLINE; channel dropped");
    return false;
  }
  c.cubic = interp == "CUBICSPLINE";
  c.mode = interp == "STEP" ? Interp::kStep : Interp::kLinear;
  std::vector<float> times, values;
  int tc = 0, vc = 0;
  std::size_t nt = 0, nv = 0;
  if (!read_accessor(member(s, "input"), spath + "/input", times, tc, nt) ||
      !read_accessor(member(s, "output"), spath + "/output", values, vc, nv))
    return false;
  bool increasing = tc == 1;
  for (std::size_t k = 0; increasing && k < nt; ++k)
    increasing = std::abs(times[k]) < 1e9f && (k == 0 || times[k] >= times[k - 1]);
  if (!increasing) {
    error("gltf.animation", spath + "/input", "times not scalar, finite and increasing; channel dropped");
    return false;
  }
  if (c.target == "weights") {
    c.per_key = weights_per_key(c.gnode);
    if (c.per_key == 0) {
      warning("gltf.morph", c.path, "weights channel on a node without (readable) morph targets; dropped");
      return false;
    }
  }
  const std::size_t need = nt * c.per_key * (c.cubic ? 3 : 1);
  if (vc != c.comps || nv != need) {
    error("gltf.animation", spath + "/output",
          std::to_string(nv) + " outputs of " + std::to_string(vc) + " components for " + std::to_string(nt) +
              " keys; expected " + std::to_string(need) + " of " + std::to_string(c.comps) + "; channel dropped");
    return false;
  }
  last = std::max(last, static_cast<double>(times[nt - 1]));
  c.stride = c.per_key * static_cast<std::size_t>(c.comps);
  return resample(times, values, c);
}

// Sample times and values per element: the keys as they are, or for
// CUBICSPLINE ([in-tangent, value, out-tangent] per key, tangents × key
// interval) kCubicSteps Hermite samples per interval.
bool Importer::resample(const std::vector<float>& times, const std::vector<float>& values, Channel& c) {
  const std::size_t nt = times.size(), stride = c.stride;
  const bool cubic = c.cubic;
  auto at = [&](std::size_t k, int part, std::size_t e) {
    return values[(k * (cubic ? 3u : 1u) + (cubic ? static_cast<std::size_t>(part) : 0u)) * stride + e];
  };
  if (!cubic) {
    c.st = times;
    c.sv.resize(nt * stride);
    for (std::size_t k = 0; k < nt; ++k)
      for (std::size_t e = 0; e < stride; ++e) c.sv[k * stride + e] = at(k, 1, e);
    return true;
  }
  if (!charge(nt * kCubicSteps * (stride + 1) * 4, c.sampler_path)) return false;
  for (std::size_t k = 0; k + 1 < nt; ++k) {
    const float dt = times[k + 1] - times[k];
    for (int q = 0; q < kCubicSteps; ++q) {
      const float u = static_cast<float>(q) / kCubicSteps, u2 = u * u, u3 = u2 * u;
      c.st.push_back(times[k] + u * dt);
      for (std::size_t e = 0; e < stride; ++e)
        c.sv.push_back((2 * u3 - 3 * u2 + 1) * at(k, 1, e) + (u3 - 2 * u2 + u) * dt * at(k, 2, e) +
                       (-2 * u3 + 3 * u2) * at(k + 1, 1, e) + (u3 - u2) * dt * at(k + 1, 0, e));
    }
  }
  c.st.push_back(times[nt - 1]);
  for (std::size_t e = 0; e < stride; ++e) c.sv.push_back(at(nt - 1, 1, e));
  return true;
}

// A camera / light setting: a curve for settings_tracks().
void Importer::settings_channel(Channel& c, double start, Curves& curves) {
  if (c.mode == Interp::kStep) warning("gltf.animation", c.path, "STEP settings are interpolated linearly");
  Curve& curve = curves[{c.setting.light, c.setting.index}][static_cast<std::size_t>(c.setting.field)];
  curve.times.clear();
  for (const float t : c.st) curve.times.push_back(static_cast<float>(t + start));
  curve.values = std::move(c.sv);
  curve.comps = c.comps;
}

// Morph weights → Mesh::snapshots at the sample times.
void Importer::weights_channel(const Channel& c, double start) {
  const auto mi = static_cast<std::size_t>(mesh_of_node_[static_cast<std::size_t>(c.gnode)]);
  Mesh& mesh = scene_.meshes[mi];
  if (!mesh.snapshots.empty()) {
    warning("gltf.morph", c.path, "the mesh already has snapshots from another weights channel; dropped");
    return;
  }
  if (c.cubic) warning("gltf.morph", c.path, "CUBICSPLINE weights: snapshots at the resampled times");
  if (c.mode == Interp::kStep) warning("gltf.morph", c.path, "STEP weights: snapshots are blended linearly");
  const std::size_t nvtx = mesh.positions.size();
  if (!charge(c.st.size() * nvtx * sizeof(Vec3) * 2, c.path)) return;
  const Morph& m = morph_[mi];
  for (std::size_t k = 0; k < c.st.size(); ++k) {
    Mesh::Snapshot snap;
    snap.time_s = c.st[k] + start;
    snap.positions = mesh.positions;
    snap.normals = mesh.normals;
    std::vector<Vec3> dn(nvtx, Vec3(0.f));
    bool any_normal = false;
    for (std::size_t t = 0; t < c.per_key; ++t) {
      const float w = c.sv[k * c.stride + t];
      if (w == 0.f || !std::isfinite(w)) continue;
      for (std::size_t v = 0; v < nvtx && v < m.dpos[t].size(); ++v) snap.positions[v] += w * m.dpos[t][v];
      for (std::size_t v = 0; v < nvtx && v < m.dnor[t].size(); ++v) {
        dn[v] += w * m.dnor[t][v];
        any_normal = true;
      }
    }
    if (any_normal)
      for (std::size_t v = 0; v < nvtx; ++v) snap.normals[v] = normalize_or(mesh.normals[v] + dn[v], mesh.normals[v]);
    mesh.snapshots.push_back(std::move(snap));
  }
}

// The rest values of a node's tracks (Max convention) from its glTF TRS, and
// its stretch chain's scale and axis.
NodeTracks Importer::new_track(std::int32_t node, std::size_t gtop, const std::string& cpath) {
  NodeTracks t;
  t.node = node;
  const NodeTrs& trs = trs_[gtop];
  if (trs.from_matrix) {
    const TransformParts p = decompose(to_max_matrix(Axes::kGL, glocal_[gtop]));
    t.rest_position = p.position, t.rest_rotation = p.rotation, t.rest_scale = p.scale;
    warning("gltf.animation", cpath, "animated node has a matrix (glTF requires TRS); rest values decomposed");
  } else {
    t.rest_position = max_point(trs.t);
    t.rest_rotation = max_rotation(trs.r);
    t.rest_scale = max_scale(trs.s);
  }
  if (const std::int32_t mid = chain_stretch_[gtop]; mid != kNone) {
    const NodeTrs& m = trs_[static_cast<std::size_t>(mid)];
    t.rest_scale = max_scale(m.s);
    t.rest_scale_axis = max_rotation(m.r);
  }
  return t;
}

// A node's translation / rotation / scale → its track (Max convention). A
// stretch chain's parts animate one node: ".stretch" carries the scale and
// its axis, ".unstretch" only that axis's inverse.
void Importer::node_channel(const Channel& c, double start, Clip& clip,
                            std::unordered_map<std::int32_t, std::size_t>& track_of) {
  const Kind part = role_[static_cast<std::size_t>(c.gnode)];
  if (part == Kind::kUnstretch) return;
  const std::size_t gtop = part == Kind::kStretch ? static_cast<std::size_t>(chain_top_[static_cast<std::size_t>(c.gnode)])
                                                  : static_cast<std::size_t>(c.gnode);
  auto [it, inserted] = track_of.try_emplace(c.node, clip.tracks.size());
  if (inserted) clip.tracks.push_back(new_track(c.node, gtop, c.path));
  NodeTracks& t = clip.tracks[it->second];
  const std::size_t ns = c.st.size();
  if (c.target == "rotation") {
    QuatTrack q;
    q.interp = c.mode;
    q.times_s.reserve(ns);
    Quat prev(1.f, 0.f, 0.f, 0.f);
    for (std::size_t k = 0; k < ns; ++k) {
      const float* v = &c.sv[k * 4];
      Quat g(v[3], v[0], v[1], v[2]);
      g = glm::length(g) > 1e-12f ? glm::normalize(g) : Quat(1.f, 0.f, 0.f, 0.f);
      Quat r = max_rotation(g);
      if (k > 0 && glm::dot(r, prev) < 0.f) r = -r;
      prev = r;
      q.times_s.push_back(static_cast<float>(c.st[k] + start));
      q.values.push_back(r);
    }
    (part == Kind::kStretch ? t.scale_axis : t.rotation) = std::move(q);
    return;
  }
  if (part == Kind::kStretch && c.target == "translation") return;
  Vec3Track tr;
  tr.interp = c.mode;
  for (std::size_t k = 0; k < ns; ++k) {
    const Vec3 v(c.sv[k * 3], c.sv[k * 3 + 1], c.sv[k * 3 + 2]);
    tr.times_s.push_back(static_cast<float>(c.st[k] + start));
    tr.values.push_back(c.target == "translation" ? max_point(v) : max_scale(v));
  }
  (c.target == "translation" ? t.position : t.scale) = std::move(tr);
}

// A character export's play settings and events (docs/gltf.md "Characters"):
// extras.loop (bool), extras.speed (> 0), extras.events [{time_s, name, bone, data}].
void Importer::read_clip_extras(const Json& extras, const std::string& path, Clip& clip) {
  if (const Json* loop = member(extras, "loop")) {
    if (loop->is_boolean()) clip.loop = loop->get<bool>();
    else warning("gltf.clip-extras", path + "/loop", "not a boolean; loop kept");
  }
  if (const Json* speed = member(extras, "speed")) {
    const double s = as_num(speed, -1.0);
    if (s > 0.0) clip.speed = s;
    else warning("gltf.clip-extras", path + "/speed", "not a positive number; speed 1 kept");
  }
  const Json* events = member(extras, "events");
  if (!events) return;
  if (!events->is_array()) {
    warning("gltf.clip-extras", path + "/events", "not an array; no events read");
    return;
  }
  for (std::size_t k = 0; k < events->size(); ++k) {
    const Json& e = (*events)[k];
    const Json* time = member(e, "time_s");
    const Json* bone = member(e, "bone");
    const Json* data = member(e, "data");
    if (!time || !time->is_number() || !std::isfinite(time->get<double>()) || !member(e, "name") ||
        !member(e, "name")->is_string() || (bone && !bone->is_null() && !bone->is_string())) {
      warning("gltf.clip-extras", path + "/events/" + std::to_string(k),
              "needs a number time_s, a string name and a string or null bone; event dropped");
      continue;
    }
    ClipEvent ce;
    ce.time_s = time->get<double>();
    ce.name = str(member(e, "name"));
    ce.bone = str(bone);
    if (data && !data->is_null()) ce.data_json = data->dump(-1, ' ', false, Json::error_handler_t::replace);
    clip.events.push_back(std::move(ce));
  }
  std::stable_sort(clip.events.begin(), clip.events.end(),
                   [](const ClipEvent& a, const ClipEvent& b) { return a.time_s < b.time_s; });
}

Setting Importer::parse_pointer(const std::string& p) const {
  Setting s;
  const auto index_then = [&](std::string_view prefix, std::size_t count, std::string& rest) {
    if (p.compare(0, prefix.size(), prefix) != 0) return false;
    std::size_t i = prefix.size(), n = 0;
    const std::size_t digits = i;
    while (i < p.size() && p[i] >= '0' && p[i] <= '9' && i - digits < 9) n = n * 10 + static_cast<std::size_t>(p[i++] - '0');
    if (i == digits || n >= count) return false;
    s.index = n;
    rest = p.substr(i);
    return true;
  };
  std::string rest;
  if (index_then("/cameras/", camera_nodes_.size(), rest)) {
    if (rest == "/perspective/yfov") s.field = SettingField::kYfov;
  } else if (index_then("/extensions/KHR_lights_punctual/lights/", light_nodes_.size(), rest)) {
    s.light = true;
    if (rest == "/color") s.field = SettingField::kColor;
    else if (rest == "/intensity") s.field = SettingField::kIntensity;
    else if (rest == "/spot/innerConeAngle") s.field = SettingField::kInner;
    else if (rest == "/spot/outerConeAngle") s.field = SettingField::kOuter;
  }
  return s;
}

// One SettingsTrack per node carrying an animated camera / light: a key at
// every time any of its curves has, the other settings at their static values.
void Importer::settings_tracks(const Curves& curves, Clip& clip) {
  for (const auto& entry : curves) {
    // Named references, not a structured binding: lambdas below capture them.
    const auto& key = entry.first;
    const auto& fields = entry.second;
    std::vector<float> times;
    for (const Curve& c : fields) times.insert(times.end(), c.times.begin(), c.times.end());
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    if (times.empty() || !charge(times.size() * sizeof(SettingsKey), "/animations")) continue;
    const auto& nodes = key.first ? light_nodes_[key.second] : camera_nodes_[key.second];
    for (const std::int32_t n : nodes) {
      const Node& node = scene_.nodes[static_cast<std::size_t>(n)];
      SettingsTrack track;
      track.node = n;
      for (const float t : times) {
        SettingsKey k;
        k.time_s = t;
        const auto has = [&](SettingField f) { return !fields[static_cast<std::size_t>(f)].times.empty(); };
        const auto get = [&](SettingField f, int c) { return curve_at(fields[static_cast<std::size_t>(f)], t, c); };
        if (!key.first && node.camera != kNone) {
          const Camera& cam = scene_.cameras[static_cast<std::size_t>(node.camera)];
          k.fov = cam.fov_x;
          if (has(SettingField::kYfov)) {
            // asekit's setting is the horizontal field of view.
            const double aspect = camera_aspect_[key.second];
            const float yfov = get(SettingField::kYfov, 0);
            k.fov = aspect > 0.0 ? static_cast<float>(2.0 * std::atan(std::tan(yfov * 0.5) * aspect)) : yfov;
          }
          k.near_clip = cam.near_clip;
          k.far_clip = cam.far_clip;
        } else if (key.first && node.light != kNone) {
          const Light& l = scene_.lights[static_cast<std::size_t>(node.light)];
          k.color = has(SettingField::kColor) ? Vec3(get(SettingField::kColor, 0), get(SettingField::kColor, 1),
                                                     get(SettingField::kColor, 2))
                                              : l.color;
          k.intensity = has(SettingField::kIntensity) ? get(SettingField::kIntensity, 0) : l.intensity;
          k.hotspot = has(SettingField::kInner) ? 2.f * get(SettingField::kInner, 0) : l.hotspot;
          k.falloff = has(SettingField::kOuter) ? 2.f * get(SettingField::kOuter, 0) : l.falloff;
        }
        track.keys.push_back(k);
      }
      clip.settings.push_back(std::move(track));
    }
  }
}

}  // namespace asekit::gltf_import
