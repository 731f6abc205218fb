// Scene clips → glTF animations, resampled through asekit's PoseJob (export_builder.h).
#include "export_builder.h"

namespace asekit::gltf::export_detail {

// Key times, plus for sampled tracks the start of the last step before each
// wide gap (the value holds until there: anim's sampled_u), so LINEAR output
// at these times alone reproduces the track.
template <class Track>
void collect_times(const Track& tr, std::vector<double>& out) {
  out.insert(out.end(), tr.times_s.begin(), tr.times_s.end());
  if (tr.interp != Interp::kSampled || !(tr.step_s > 0.f)) return;
  for (std::size_t k = 1; k < tr.times_s.size(); ++k)
    if (tr.times_s[k] - tr.times_s[k - 1] > 1.5f * tr.step_s) out.push_back(double(tr.times_s[k]) - tr.step_s);
}

// The uniform sample grid costs (samples × animated nodes) for each clip; the
// whole export shares one budget proportional to the input (its key count),
// so a file with a few keys far apart cannot ask for gigabytes.
std::size_t sample_budget(const Scene& scene) {
  std::size_t keys = 0;
  for (const Clip& c : scene.animation.clips)
    for (const NodeTracks& t : c.tracks)
      keys += t.position.times_s.size() + t.rotation.times_s.size() + t.scale.times_s.size() +
              t.scale_axis.times_s.size();
  return std::max<std::size_t>(kMinSampleBudget, kSamplesPerKey * keys);
}

// Whether a track's keys alone, played LINEAR, miss its curve: only such
// channels need the uniform grid (linear / sampled keys are exact at the keys).
bool needs_grid(const NodeTracks& t) {
  const auto curved = [](Interp i) { return i == Interp::kTcb || i == Interp::kBezier; };
  return curved(t.position.interp) || curved(t.rotation.interp) || curved(t.scale.interp) || !t.scale_axis.empty();
}

// Sample times of a clip in [t0, t1]: every key inside it (linear keys are
// then exact), a sample just before each held key, the settings keys, and a
// uniform grid at `rate` for the curves between (TCB, Bezier, scale axes) as
// far as `budget` (spent here) allows; sorted, times closer than the output's
// float precision merged.
std::vector<double> Builder::clip_times(const Clip& clip, double t0, double t1, double rate, std::size_t& budget) {
  std::vector<double> times = {t0, t1};
  bool grid_wanted = false;
  for (const NodeTracks& tr : clip.tracks) {
    collect_times(tr.position, times);
    collect_times(tr.rotation, times);
    collect_times(tr.scale, times);
    collect_times(tr.scale_axis, times);
    grid_wanted = grid_wanted || needs_grid(tr);
    // Held keys jump: a sample just before each key keeps the step sharp.
    if (tr.position.interp == Interp::kStep || tr.rotation.interp == Interp::kStep ||
        tr.scale.interp == Interp::kStep) {
      for (float k : tr.position.times_s) times.push_back(double(k) - 1e-4);
      for (float k : tr.rotation.times_s) times.push_back(double(k) - 1e-4);
      for (float k : tr.scale.times_s) times.push_back(double(k) - 1e-4);
    }
  }
  for (const SettingsTrack& st : clip.settings)
    for (const SettingsKey& k : st.keys) times.push_back(k.time_s);
  const double span = t1 - t0;
  std::size_t grid = grid_wanted ? static_cast<std::size_t>(std::min(1e9, std::floor(span * rate))) : 0;
  const std::size_t per_sample = std::max<std::size_t>(1, clip.tracks.size());
  const std::size_t affordable = budget / per_sample > times.size() ? budget / per_sample - times.size() : 0;
  double step = 1.0 / rate;
  if (grid > affordable) {
    warn("gltf.resample-budget", "clip \"" + printable(clip.name) + "\": resampling grid limited to " + std::to_string(affordable) +
         " samples (input-proportional budget); curves between keys are coarser");
    grid = affordable;
    step = grid > 0 ? span / static_cast<double>(grid) : span;
  }
  budget -= std::min(budget, (times.size() + grid) * per_sample);
  for (std::size_t k = 1; k < grid; ++k) times.push_back(t0 + double(k) * step);
  std::erase_if(times, [&](double t) { return !(t >= t0 && t <= t1); });
  std::sort(times.begin(), times.end());
  // Merge times closer than float precision of the output.
  std::vector<double> merged;
  for (double t : times)
    if (merged.empty() || float(t - t0) > float(merged.back() - t0)) merged.push_back(t);
  return merged;
}

// The clip's pose at each time (PoseJob), decomposed per animated node: TRS,
// or the stretch chain's parts for a node with a chain.
ClipSamples Builder::sample_clip(const Clip& clip, const std::vector<double>& times, std::vector<Mat4>& locals,
                                 std::vector<Mat4>& worlds) {
  ClipSamples s;
  const anim::PoseBindings bindings = anim::PoseBindings::build(scene_, &clip);
  std::vector<std::uint32_t> cache(bindings.cache_size(), 0u);
  for (std::size_t i = 0; i < scene_.nodes.size(); ++i)
    if (bindings.track_of_node(i) >= 0) s.animated.push_back(static_cast<std::int32_t>(i));
  const std::size_t nt = s.nt = times.size();
  s.tv.resize(s.animated.size() * nt), s.sv.resize(s.animated.size() * nt);
  s.rv.resize(s.animated.size() * nt), s.av.resize(s.animated.size() * nt);
  for (std::size_t k = 0; k < nt; ++k) {
    anim::PoseJob job{&scene_, &clip, &bindings, times[k], cache, locals, worlds};
    if (!job.Run()) break;
    for (std::size_t a = 0; a < s.animated.size(); ++a) {
      const std::size_t ni = static_cast<std::size_t>(s.animated[a]);
      Trs trs;
      if (stretch_tip_[ni] >= 0) {
        const Chain c = decompose_chain(locals[ni], k > 0 ? s.av[a * nt + k - 1] : Quat(1.f, 0.f, 0.f, 0.f));
        trs = Trs{c.t, c.r, c.s, 0.f};
        s.av[a * nt + k] = c.v;
      } else {
        trs = decompose_trs(locals[ni]);
      }
      s.tv[a * nt + k] = trs.t;
      s.sv[a * nt + k] = trs.s;
      Quat q = trs.r;
      // Keep consecutive quaternions in one hemisphere so LINEAR slerp takes
      // the short way, as asekit's own slerp does.
      if (k > 0 && glm::dot(q, s.rv[a * nt + k - 1]) < 0.f) q = -q;
      s.rv[a * nt + k] = q;
    }
  }
  return s;
}

// The clip's time accessor, added on first use.
int Builder::time_input(ChannelSet& cs) {
  if (cs.input < 0)
    cs.input = add_accessor(add_view(cs.times.data(), cs.times.size() * 4, 0), kFloat, cs.times.size(), "SCALAR",
                            vec({cs.times.front()}), vec({cs.times.back()}));
  return cs.input;
}

void Builder::add_channel(ChannelSet& cs, int node, const char* path, const void* data, std::size_t bytes,
                          std::size_t count, const char* type, int input) {
  const int out = add_accessor(add_view(data, bytes, 0), kFloat, count, type);
  cs.samplers.push_back({{"input", input}, {"interpolation", "LINEAR"}, {"output", out}});
  cs.channels.push_back({{"sampler", cs.samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
}

// A rotation channel of animated node `a`'s quaternions (conjugated: the
// stretch chain's Vᵀ).
void Builder::quat_channel(ChannelSet& cs, int node, const std::vector<Quat>& values, std::size_t a, bool conjugate) {
  const std::size_t nt = cs.times.size();
  std::vector<float> q(nt * 4);
  for (std::size_t k = 0; k < nt; ++k) {
    const Quat r = conjugate ? glm::conjugate(values[a * nt + k]) : values[a * nt + k];
    q[k * 4] = r.x, q[k * 4 + 1] = r.y, q[k * 4 + 2] = r.z, q[k * 4 + 3] = r.w;
  }
  add_channel(cs, node, "rotation", q.data(), q.size() * 4, nt, "VEC4", time_input(cs));
}

// The animated nodes' channels: a stretch chain gets every part animated; a
// plain node only the channels that differ from its static TRS.
void Builder::node_channels(const ClipSamples& s, ChannelSet& cs) {
  const std::size_t nt = s.nt;
  for (std::size_t a = 0; a < s.animated.size(); ++a) {
    const int node = s.animated[a];
    if (const int mid = stretch_mid_[static_cast<std::size_t>(node)]; mid >= 0) {
      add_channel(cs, node, "translation", &s.tv[a * nt], nt * 12, nt, "VEC3", time_input(cs));
      quat_channel(cs, node, s.rv, a, false);
      add_channel(cs, mid, "scale", &s.sv[a * nt], nt * 12, nt, "VEC3", time_input(cs));
      quat_channel(cs, mid, s.av, a, false);
      quat_channel(cs, stretch_tip_[static_cast<std::size_t>(node)], s.av, a, true);
      continue;
    }
    const Trs rest = decompose_trs(scene_.nodes[static_cast<std::size_t>(node)].local);
    const auto constant3 = [&](const std::vector<Vec3>& v, const Vec3& r) {
      for (std::size_t k = 0; k < nt; ++k)
        if (glm::any(glm::greaterThan(glm::abs(v[a * nt + k] - r), Vec3(1e-6f * std::max(1.f, glm::length(r))))))
          return false;
      return true;
    };
    bool rconst = true;
    for (std::size_t k = 0; k < nt && rconst; ++k) rconst = std::abs(glm::dot(s.rv[a * nt + k], rest.r)) > 1.f - 1e-7f;
    // Channels equal to the static node TRS for the whole clip add nothing.
    if (!constant3(s.tv, rest.t)) add_channel(cs, node, "translation", &s.tv[a * nt], nt * 12, nt, "VEC3", time_input(cs));
    if (!rconst) quat_channel(cs, node, s.rv, a, false);
    if (!constant3(s.sv, rest.s)) add_channel(cs, node, "scale", &s.sv[a * nt], nt * 12, nt, "VEC3", time_input(cs));
  }
}

// Morph weights (ASE MESH_ANIMATION, on the first clip): one-hot at each
// snapshot time, linear in between, held before the first / after the last;
// each mesh on its own time input.
void Builder::morph_channels(double t0, ChannelSet& cs) {
  for (std::size_t mi = 0; mi < scene_.meshes.size(); ++mi) {
    const int node = morph_node_[mi];
    const int count = morph_targets_[mi];
    if (node < 0 || count <= 0) continue;
    const Mesh& m = scene_.meshes[mi];
    std::vector<float> st, w;
    for (std::size_t k = 0; k < m.snapshots.size(); ++k) {
      const float t = static_cast<float>(std::max(0.0, m.snapshots[k].time_s - t0));
      if (!st.empty() && !(t > st.back())) continue;
      st.push_back(t);
      for (std::size_t q = 0; q < m.snapshots.size(); ++q) w.push_back(q == k ? 1.f : 0.f);
    }
    if (st.empty()) continue;
    const int in = add_accessor(add_view(st.data(), st.size() * 4, 0), kFloat, st.size(), "SCALAR", vec({st.front()}),
                                vec({st.back()}));
    add_channel(cs, node, "weights", w.data(), w.size() * 4, w.size(), "SCALAR", in);
  }
}

void Builder::animations() {
  const double rate = opt_.sample_rate > 0.0 ? opt_.sample_rate
                      : scene_.time.frames_per_second > 0.0 ? scene_.time.frames_per_second
                                                            : 30.0;
  std::size_t budget = sample_budget(scene_);
  std::vector<Mat4> locals(scene_.nodes.size()), worlds(scene_.nodes.size());
  for (std::size_t ci = 0; ci < scene_.animation.clips.size(); ++ci) {
    const Clip& clip = scene_.animation.clips[ci];
    const double t0 = std::isfinite(clip.start_s) ? clip.start_s : 0.0;
    const double t1 = std::isfinite(clip.end_s) && clip.end_s > t0 ? clip.end_s : t0;
    const std::vector<double> times = clip_times(clip, t0, t1, rate, budget);
    const ClipSamples samples = sample_clip(clip, times, locals, worlds);
    ChannelSet cs;
    for (double t : times) cs.times.push_back(static_cast<float>(t - t0));
    node_channels(samples, cs);
    if (ci == 0) morph_channels(t0, cs);
    settings_channels(clip, times, [&] { return time_input(cs); }, cs.samplers, cs.channels);
    if (cs.channels.empty()) {
      // glTF requires at least one channel: a clip that moves nothing keeps its
      // name and length through a constant channel on the first animated node,
      // or on node 0.
      const int node = samples.animated.empty() ? 0 : samples.animated.front();
      if (scene_.nodes.empty()) continue;
      const Trs rest = decompose_trs(scene_.nodes[static_cast<std::size_t>(node)].local);
      std::vector<Vec3> v(times.size(), rest.t);
      add_channel(cs, node, "translation", v.data(), v.size() * 12, v.size(), "VEC3", time_input(cs));
    }
    Json anim = {{"name", clip.name}, {"channels", std::move(cs.channels)}, {"samplers", std::move(cs.samplers)}};
    anim["extras"] = {{"asekit", {{"start_s", t0}, {"end_s", t1}}}};
    add_extras(anim, ci < opt_.animation_extras.size() ? opt_.animation_extras[ci] : clip.extras_json);
    animations_.push_back(std::move(anim));
  }
}

// Camera / light settings over time (ASE CAMERA_ANIMATION / LIGHT_ANIMATION)
// as KHR_animation_pointer channels on the glTF camera / light properties,
// sampled at the clip's times like the node channels: yfov (from asekit's
// horizontal FOV and the exported aspect ratio), light colour, intensity and
// spot cone half-angles.
// `input` is the clip's time accessor, shared with the node channels.
void Builder::settings_channels(const Clip& clip, const std::vector<double>& times, const std::function<int()>& input,
                                Json& samplers, Json& channels) {
  const auto add = [&](const std::string& pointer, const std::vector<float>& values, int comps) {
    const int in = input();
    const int out = add_accessor(add_view(values.data(), values.size() * 4, 0), kFloat, values.size() / comps,
                                 comps == 1 ? "SCALAR" : "VEC3");
    samplers.push_back({{"input", in}, {"interpolation", "LINEAR"}, {"output", out}});
    channels.push_back({{"sampler", samplers.size() - 1},
                        {"target", {{"path", "pointer"},
                                    {"extensions", {{"KHR_animation_pointer", {{"pointer", pointer}}}}}}}});
    extensions_.insert("KHR_animation_pointer");
  };
  if (times.empty()) return;
  for (const SettingsTrack& st : clip.settings) {
    if (st.keys.empty()) continue;
    if (auto c = camera_of_node_.find(st.node); c != camera_of_node_.end()) {
      const Json& persp = cameras_[static_cast<std::size_t>(c->second)]["perspective"];
      const float aspect = persp.contains("aspectRatio") ? persp["aspectRatio"].get<float>() : 1.f;
      std::vector<float> yfov;
      bool varies = false;
      for (double t : times) {
        const float fx = anim::sample(st, static_cast<float>(t)).fov;
        float fy = (fx > 1e-4f && fx < 3.14f) ? 2.f * std::atan(std::tan(fx * 0.5f) / aspect) : persp["yfov"].get<float>();
        if (!(fy > 1e-4f && fy < 3.14f)) fy = persp["yfov"].get<float>();
        varies = varies || (!yfov.empty() && yfov.back() != fy);
        yfov.push_back(fy);
      }
      if (varies) add("/cameras/" + std::to_string(c->second) + "/perspective/yfov", yfov, 1);
    } else if (auto l = light_of_node_.find(st.node); l != light_of_node_.end()) {
      const Json& lj = lights_[static_cast<std::size_t>(l->second)];
      const std::string base = "/extensions/KHR_lights_punctual/lights/" + std::to_string(l->second);
      std::vector<float> color, intensity, inner, outer;
      for (double t : times) {
        const SettingsKey k = anim::sample(st, static_cast<float>(t));
        for (int i = 0; i < 3; ++i) color.push_back(std::isfinite(k.color[i]) ? std::max(0.f, k.color[i]) : 0.f);
        intensity.push_back(std::isfinite(k.intensity) ? std::max(0.f, k.intensity) : 0.f);
        const float o = std::clamp(std::isfinite(k.falloff) ? k.falloff * 0.5f : 0.f, 1e-3f, glm::half_pi<float>());
        outer.push_back(o);
        inner.push_back(std::clamp(std::isfinite(k.hotspot) ? k.hotspot * 0.5f : 0.f, 0.f, o * 0.999f));
      }
      // Whether any sample differs from the first (vectors of `comps` floats).
      const auto varies = [](const std::vector<float>& v, std::size_t comps) {
        for (std::size_t i = comps; i < v.size(); ++i)
          if (v[i] != v[i % comps]) return true;
        return false;
      };
      if (varies(color, 3)) add(base + "/color", color, 3);
      if (varies(intensity, 1)) add(base + "/intensity", intensity, 1);
      if (lj.contains("spot") && varies(outer, 1)) add(base + "/spot/outerConeAngle", outer, 1);
      if (lj.contains("spot") && varies(inner, 1)) add(base + "/spot/innerConeAngle", inner, 1);
    }
  }
}

}  // namespace asekit::gltf::export_detail
