// The ASE animation import: TM_ANIMATION / CAMERA_ANIMATION / LIGHT_ANIMATION
// → Scene::animation (one clip spanning SCENE_FIRSTFRAME..SCENE_LASTFRAME).
// Facts relied on (docs/ase-format.md, Animation): samples are the LOCAL
// transform in Max convention; rotation samples and keys are relative to the
// previous one (the first relative to identity) and accumulate as
// q_k = q_{k-1} * d_k; omitted samples mean "unchanged"; sampled scale loses the
// sign of a mirrored node while keyed scale keeps it.
#include "import_animation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>


namespace asekit {
namespace {

std::string quoted(const std::string& s) { return "\"" + printable(s) + "\""; }

// Numbers after the tick that each (channel, controller) needs (document.h layouts).
std::size_t expected_stride(const ase::Track& t) {
  using C = ase::Controller;
  switch (t.channel) {
    case ase::Channel::kPosition:
      return t.controller == C::kTcb ? 8 : t.controller == C::kBezier ? 10 : 3;
    case ase::Channel::kRotation:
      return t.controller == C::kTcb ? 9 : 4;
    case ase::Channel::kScale:
      return t.controller == C::kTcb ? 12 : t.controller == C::kBezier ? 14 : 7;
  }
  return 3;
}

Interp interp_of(ase::Controller c) {
  switch (c) {
    case ase::Controller::kSampled: return Interp::kSampled;
    case ase::Controller::kLinear: return Interp::kLinear;
    case ase::Controller::kTcb: return Interp::kTcb;
    case ase::Controller::kBezier: return Interp::kBezier;
  }
  return Interp::kLinear;
}

const char* channel_name(ase::Channel c) {
  switch (c) {
    case ase::Channel::kPosition: return "position";
    case ase::Channel::kRotation: return "rotation";
    case ase::Channel::kScale: return "scale";
  }
  return "?";
}

void add_tcb(std::vector<TcbParams>& out, const float* p) { out.push_back(TcbParams{p[0], p[1], p[2], p[3], p[4]}); }

class AnimImporter {
 public:
  AnimImporter(const ase::Document& doc, Scene& scene, Diagnostics& diags)
      : doc_(doc), scene_(scene), diags_(diags) {}

  void run();

 private:
  void map_nodes();
  void compute_rest_locals();
  void infer_step();
  void import_tm_animation(const ase::TmAnimation& tm, std::int32_t node, Clip& clip);
  bool convert_track(const ase::Track& tr, NodeTracks& nt);
  bool convert_vector_track(const ase::Track& tr, std::size_t need, NodeTracks& nt);
  bool convert_rotation_track(const ase::Track& tr, std::size_t need, NodeTracks& nt);
  bool key_ok(const ase::Track& tr, std::size_t k, std::size_t need, bool have_last);
  static SourceLoc key_loc(const ase::Track& tr, std::size_t k);
  void import_settings(const ase::Object& obj, std::int32_t node, Clip& clip);

  float seconds(std::int64_t tick) const {
    return static_cast<float>(static_cast<double>(tick) / ticks_per_second_);
  }

  const ase::Document& doc_;
  Scene& scene_;
  Diagnostics& diags_;
  double ticks_per_second_ = 4800.0;
  std::int64_t start_tick_ = 0;             // 64-bit: SCENE_FIRSTFRAME · TICKSPERFRAME may pass 2^31
  float step_s_ = 0.f;
  std::vector<std::int32_t> object_node_;  // object → node
  std::vector<std::int32_t> object_target_;  // object → its ".Target" node or -1
  std::vector<glm::dmat4> max_world_;      // per node, Max convention (NODE_TM)
  std::vector<Mat4> rest_local_;           // per node, Max convention
  std::int32_t last_tick_ = 0;             // of the key last kept by convert_track
};

void AnimImporter::run() {
  const ase::SceneInfo& s = doc_.scene;
  const double fps = s.frame_speed > 0 ? s.frame_speed : 30.0;
  const int tpf = s.ticks_per_frame > 0 ? s.ticks_per_frame : 160;
  ticks_per_second_ = fps * tpf;
  start_tick_ = static_cast<std::int64_t>(s.first_frame) * tpf;

  Clip clip;
  clip.name = s.filename;
  clip.start_s = s.first_frame / fps;
  clip.end_s = std::max(s.first_frame, s.last_frame) / fps;
  if (s.last_frame < s.first_frame)
    diags_.warning("anim.scene-range", s.loc, "SCENE_LASTFRAME is before SCENE_FIRSTFRAME; the clip is empty");

  map_nodes();
  compute_rest_locals();
  infer_step();
  for (std::size_t oi = 0; oi < doc_.objects.size(); ++oi) {
    const ase::Object& obj = doc_.objects[oi];
    for (std::size_t k = 0; k < obj.tm_animations.size(); ++k) {
      const ase::TmAnimation& tm = obj.tm_animations[k];
      // NODE_NAME inside TM_ANIMATION says which of the object's nodes it
      // animates; without one, the k-th block belongs to the k-th NODE_TM.
      std::int32_t node = kNone;
      const std::string target_name = obj.name + ".Target";
      if (tm.node_name.empty()) {
        node = k == 0 ? object_node_[oi] : object_target_[oi];
      } else if (tm.node_name == obj.name) {
        node = object_node_[oi];
      } else if (tm.node_name == target_name) {
        node = object_target_[oi];
      } else {
        node = scene_.find_node(tm.node_name);
      }
      if (node == kNone) {
        diags_.warning("anim.unknown-node", tm.loc,
                       "TM_ANIMATION for unknown node " + quoted(tm.node_name) + "; ignored");
        continue;
      }
      import_tm_animation(tm, node, clip);
    }
    if (object_node_[oi] != kNone) import_settings(obj, object_node_[oi], clip);
  }
  scene_.animation.clips.clear();
  scene_.animation.clips.push_back(std::move(clip));
}

// Rebuilds the object → node mapping of the scene import (one node per object,
// then "<name>.Target" for target cameras / lights), checking names.
void AnimImporter::map_nodes() {
  const auto& nodes = scene_.nodes;
  object_node_.assign(doc_.objects.size(), kNone);
  object_target_.assign(doc_.objects.size(), kNone);
  std::size_t next = 0;
  for (std::size_t oi = 0; oi < doc_.objects.size(); ++oi) {
    const ase::Object& obj = doc_.objects[oi];
    if (next < nodes.size() && nodes[next].name == obj.name) {
      object_node_[oi] = static_cast<std::int32_t>(next++);
    } else {
      object_node_[oi] = scene_.find_node(obj.name);
    }
    const std::string target_name = obj.name + ".Target";
    if (next < nodes.size() && nodes[next].kind == NodeKind::kTarget && nodes[next].name == target_name) {
      object_target_[oi] = static_cast<std::int32_t>(next++);
    } else if (obj.tms.size() >= 2) {
      object_target_[oi] = scene_.find_node(target_name);
    }
  }
}

// Node::local may already be converted to Scene::axes; tracks need the Max one,
// so it is recomputed from the document's NODE_TMs.
void AnimImporter::compute_rest_locals() {
  const std::size_t n = scene_.nodes.size();
  max_world_.assign(n, glm::dmat4(1.0));
  std::vector<char> from_doc(n, 0);
  for (std::size_t oi = 0; oi < doc_.objects.size(); ++oi) {
    const ase::Object& obj = doc_.objects[oi];
    if (object_node_[oi] != kNone && !obj.tms.empty()) {
      max_world_[object_node_[oi]] = glm::dmat4(obj.tms[0].matrix());
      from_doc[object_node_[oi]] = 1;
    }
    if (object_target_[oi] != kNone && obj.tms.size() >= 2) {
      max_world_[object_target_[oi]] = glm::dmat4(obj.tms[1].matrix());
      from_doc[object_target_[oi]] = 1;
    }
  }
  rest_local_.assign(n, Mat4(1.f));
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = scene_.nodes[i];
    if (!from_doc[i]) {
      // Not from the file (should not happen for ASE): only usable as is in Max axes.
      rest_local_[i] = scene_.axes == Axes::kMax ? node.local : Mat4(1.f);
      continue;
    }
    glm::dmat4 local = max_world_[i];
    if (node.parent >= 0 && static_cast<std::size_t>(node.parent) < n)
      local = glm::inverse(max_world_[node.parent]) * max_world_[i];
    rest_local_[i] = Mat4(local);
  }
}

// The exporter samples every track with one key step; the smallest spacing in
// the whole file is the best estimate of it (a single track may have only a
// couple of samples far apart).
void AnimImporter::infer_step() {
  std::int32_t best = std::numeric_limits<std::int32_t>::max();
  for (const ase::Object& obj : doc_.objects)
    for (const ase::TmAnimation& tm : obj.tm_animations)
      for (const ase::Track& tr : tm.tracks) {
        if (tr.controller != ase::Controller::kSampled) continue;
        for (std::size_t k = 1; k < tr.ticks.size(); ++k) {
          const std::int64_t d = static_cast<std::int64_t>(tr.ticks[k]) - tr.ticks[k - 1];
          if (d > 0 && d < best) best = static_cast<std::int32_t>(d);
        }
      }
  step_s_ = best == std::numeric_limits<std::int32_t>::max() ? 0.f : seconds(best);
}

void AnimImporter::import_tm_animation(const ase::TmAnimation& tm, std::int32_t node, Clip& clip) {
  NodeTracks nt;
  nt.node = node;
  const TransformParts rest = decompose(rest_local_[node]);
  nt.rest_position = rest.position;
  nt.rest_rotation = rest.rotation;
  nt.rest_scale = rest.scale;
  nt.rest_scale_axis = rest.scale_axis;
  bool seen[3] = {false, false, false};
  for (const ase::Track& tr : tm.tracks) {
    const auto c = static_cast<std::size_t>(tr.channel);
    if (seen[c])
      diags_.warning("anim.duplicate-track", tr.loc,
                     std::string("second ") + channel_name(tr.channel) + " track for " +
                         quoted(scene_.nodes[node].name) + "; it replaces the first");
    if (convert_track(tr, nt)) seen[c] = true;
  }
  if (!seen[0] && !seen[1] && !seen[2]) return;
  // Components without a track are rebuilt from the rest decomposition (a
  // polar one, exact for every nonsingular local): say so when it is not.
  const float magnitude = std::max({1.f, std::abs(rest.scale.x), std::abs(rest.scale.y), std::abs(rest.scale.z)});
  if ((!seen[1] || !seen[2]) && rest.residual > 1e-3f * magnitude)
    diags_.warning("anim.rest-shear", tm.loc,
                   "local transform of " + quoted(scene_.nodes[node].name) +
                       " cannot be decomposed exactly (a zero scale); its untracked components approximate it");
  clip.tracks.push_back(std::move(nt));
}

bool AnimImporter::convert_track(const ase::Track& tr, NodeTracks& nt) {
  const std::size_t need = expected_stride(tr);
  if (tr.stride < need || tr.values.size() < tr.ticks.size() * tr.stride) {
    diags_.warning("anim.track-layout", tr.loc,
                   tr.block + ": keys have " + std::to_string(tr.stride) + " numbers, " + std::to_string(need) +
                       " expected; track ignored");
    return false;
  }
  if (tr.ticks.empty()) {
    diags_.warning("anim.empty-track", tr.loc, tr.block + " has no keys; ignored");
    return false;
  }
  if (tr.channel == ase::Channel::kRotation && tr.controller == ase::Controller::kBezier)
    diags_.warning("anim.unsupported-controller", tr.loc,
                   tr.block + ": Bezier rotation keys carry no tangents here; interpolated as linear (slerp)");
  if (tr.channel == ase::Channel::kPosition || tr.channel == ase::Channel::kScale)
    return convert_vector_track(tr, need, nt);
  return convert_rotation_track(tr, need, nt);
}

SourceLoc AnimImporter::key_loc(const ase::Track& tr, std::size_t k) {
  return k < tr.key_locs.size() ? tr.key_locs[k] : tr.loc;
}

// Checks of a position / scale key: finite values and a tick after the last
// kept key's (when there is one); a dropped key gets a warning at its line.
bool AnimImporter::key_ok(const ase::Track& tr, std::size_t k, std::size_t need, bool have_last) {
  const std::int32_t last_tick = last_tick_;
  const float* v = tr.key(k);
  for (std::size_t j = 0; j < need; ++j)
    if (!std::isfinite(v[j])) {
      diags_.warning("anim.non-finite-key", key_loc(tr, k), tr.block + ": key with a non-finite value dropped");
      return false;
    }
  if (have_last && tr.ticks[k] <= last_tick) {
    diags_.warning("anim.key-order", key_loc(tr, k),
                   tr.block + ": key at tick " + std::to_string(tr.ticks[k]) + " is not after tick " +
                       std::to_string(last_tick) + "; dropped");
    return false;
  }
  return true;
}

// CONTROL_POS_* / CONTROL_SCALE_* → nt.position or nt.scale (+ scale_axis):
// absolute values, TCB parameters or Bezier tangents per key.
bool AnimImporter::convert_vector_track(const ase::Track& tr, std::size_t need, NodeTracks& nt) {
  const Interp interp = interp_of(tr.controller);
  const bool sampled = tr.controller == ase::Controller::kSampled;
  const bool is_scale = tr.channel == ase::Channel::kScale;
  Vec3Track vt;
  QuatTrack axis;
  vt.interp = interp;
  axis.interp = interp == Interp::kSampled ? Interp::kSampled : Interp::kLinear;
  vt.step_s = axis.step_s = sampled ? step_s_ : 0.f;
  // Sampled scale is written without the sign of a mirrored node (keyed scale keeps it).
  const float sign = (is_scale && sampled && nt.rest_scale.x < 0.f) ? -1.f : 1.f;
  const float per_second = static_cast<float>(ticks_per_second_);
  for (std::size_t k = 0; k < tr.key_count(); ++k) {
    if (!key_ok(tr, k, need, !vt.times_s.empty())) continue;
    last_tick_ = tr.ticks[k];
    const float* v = tr.key(k);
    Vec3 value(v[0], v[1], v[2]);
    if (sign < 0.f && value.x > 0.f && value.y > 0.f && value.z > 0.f) value = -value;
    vt.times_s.push_back(seconds(tr.ticks[k]));
    vt.values.push_back(value);
    const std::size_t extra = is_scale ? 7 : 3;  // where TCB / tangents start
    if (is_scale) {
      axis.times_s.push_back(vt.times_s.back());
      axis.values.push_back(quat_from_axis_angle(Vec3(v[3], v[4], v[5]), v[6]));
    }
    if (tr.controller == ase::Controller::kTcb) add_tcb(vt.tcb, v + extra);
    if (tr.controller == ase::Controller::kBezier) {
      // Written as value units per tick (3ds Max's internal time unit).
      vt.in_tangents.push_back(Vec3(v[extra], v[extra + 1], v[extra + 2]) * per_second);
      vt.out_tangents.push_back(Vec3(v[extra + 3], v[extra + 4], v[extra + 5]) * per_second);
    }
  }
  if (vt.times_s.empty()) return false;
  // Before a late first sample the node keeps its static value.
  if (sampled && tr.ticks.front() > start_tick_ && vt.times_s.front() > seconds(start_tick_)) {
    vt.times_s.insert(vt.times_s.begin(), seconds(start_tick_));
    vt.values.insert(vt.values.begin(), is_scale ? nt.rest_scale : nt.rest_position);
    if (is_scale) {
      axis.times_s.insert(axis.times_s.begin(), seconds(start_tick_));
      axis.values.insert(axis.values.begin(), nt.rest_scale_axis);
    }
  }
  if (is_scale) {
    nt.scale = std::move(vt);
    const bool all_identity = std::all_of(axis.values.begin(), axis.values.end(),
                                          [](const Quat& q) { return std::abs(q.w) > 1.f - 1e-7f; });
    nt.scale_axis = all_identity ? QuatTrack{} : std::move(axis);
    if (all_identity) nt.rest_scale_axis = Quat(1.f, 0.f, 0.f, 0.f);
  } else {
    nt.position = std::move(vt);
  }
  return true;
}

// CONTROL_ROT_* → nt.rotation: every sample / key is a delta on the previous
// one, accumulated into absolute keys.
bool AnimImporter::convert_rotation_track(const ase::Track& tr, std::size_t need, NodeTracks& nt) {
  const Interp interp = interp_of(tr.controller);
  const bool sampled = tr.controller == ase::Controller::kSampled;
  QuatTrack qt;
  qt.interp = interp == Interp::kBezier ? Interp::kLinear : interp;
  qt.step_s = sampled ? step_s_ : 0.f;
  Quat acc(1.f, 0.f, 0.f, 0.f);
  for (std::size_t k = 0; k < tr.key_count(); ++k) {
    const float* v = tr.key(k);
    bool finite = true;
    for (std::size_t j = 0; j < need; ++j) finite = finite && std::isfinite(v[j]);
    if (!finite) {
      diags_.warning("anim.non-finite-key", key_loc(tr, k), tr.block + ": key with a non-finite value dropped");
      continue;
    }
    acc = glm::normalize(acc * quat_from_axis_angle(Vec3(v[0], v[1], v[2]), v[3]));
    if (!qt.times_s.empty() && tr.ticks[k] <= last_tick_) {
      // The delta still happened; the key's time is unusable.
      diags_.warning("anim.key-order", key_loc(tr, k),
                     tr.block + ": key at tick " + std::to_string(tr.ticks[k]) + " is not after tick " +
                         std::to_string(last_tick_) + "; its rotation is folded into the previous key");
      qt.values.back() = acc;
      continue;
    }
    last_tick_ = tr.ticks[k];
    qt.times_s.push_back(seconds(tr.ticks[k]));
    qt.values.push_back(acc);
    if (tr.controller == ase::Controller::kTcb) add_tcb(qt.tcb, v + 4);
  }
  if (qt.times_s.empty()) return false;
  if (sampled && tr.ticks.front() > start_tick_ && qt.times_s.front() > seconds(start_tick_)) {
    qt.times_s.insert(qt.times_s.begin(), seconds(start_tick_));
    qt.values.insert(qt.values.begin(), nt.rest_rotation);
  }
  nt.rotation = std::move(qt);
  return true;
}

void AnimImporter::import_settings(const ase::Object& obj, std::int32_t node, Clip& clip) {
  SettingsTrack st;
  st.node = node;
  constexpr float kDegToRad = 3.14159265358979f / 180.f;
  if (obj.kind == ase::ObjectKind::kCamera && obj.camera.size() >= 2) {
    for (const ase::CameraSettings& c : obj.camera) {
      SettingsKey k;
      k.time_s = seconds(c.timevalue);
      k.fov = c.fov;
      k.near_clip = c.near_clip;
      k.far_clip = c.far_clip;
      if (!st.keys.empty() && k.time_s <= st.keys.back().time_s) {
        diags_.warning("anim.key-order", c.loc, "CAMERA_SETTINGS not after the previous one; dropped");
        continue;
      }
      st.keys.push_back(k);
    }
  } else if (obj.kind == ase::ObjectKind::kLight && obj.light.size() >= 2) {
    for (const ase::LightSettings& l : obj.light) {
      SettingsKey k;
      k.time_s = seconds(l.timevalue);
      k.color = l.color;
      k.intensity = l.intensity;
      k.hotspot = l.hotspot * kDegToRad;
      k.falloff = l.falloff * kDegToRad;
      if (!st.keys.empty() && k.time_s <= st.keys.back().time_s) {
        diags_.warning("anim.key-order", l.loc, "LIGHT_SETTINGS not after the previous one; dropped");
        continue;
      }
      st.keys.push_back(k);
    }
  }
  if (st.keys.size() >= 2) clip.settings.push_back(std::move(st));
}

}  // namespace

void import_ase_animation(const ase::Document& doc, Scene& scene, Diagnostics& diags) {
  AnimImporter(doc, scene, diags).run();
}

}  // namespace asekit
