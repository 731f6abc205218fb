#include "asekit/anim/sampling.h"

#include <algorithm>
#include <cmath>

#include "track_eval.h"

namespace asekit::anim {
namespace {

std::uint32_t find_segment(const std::vector<float>& times, float t, std::uint32_t* hint) {
  return detail::find_segment(times.data(), static_cast<std::uint32_t>(times.size()), t, hint);
}

using detail::sampled_u;

Quat quat_log(const Quat& q) {
  const Vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  if (s < 1e-7f) return Quat(0.f, v.x, v.y, v.z);
  const float half = std::atan2(s, q.w);
  const Vec3 r = v * (half / s);
  return Quat(0.f, r.x, r.y, r.z);
}

Quat quat_exp(const Quat& l) {
  const Vec3 v(l.x, l.y, l.z);
  const float a = glm::length(v);
  if (a < 1e-7f) return glm::normalize(Quat(1.f, v.x, v.y, v.z));
  const Vec3 r = v * (std::sin(a) / a);
  return Quat(std::cos(a), r.x, r.y, r.z);
}

Quat align(const Quat& q, const Quat& to) { return glm::dot(q, to) < 0.f ? -q : q; }

// Kochanek–Bartels tangent weights of one key: (out from prev chord, out from
// next chord, in from prev chord, in from next chord), times the uneven-spacing
// factors.
struct TcbWeights {
  float out_prev, out_next, in_prev, in_next;
};

TcbWeights tcb_weights(const TcbParams& p, float dt_prev, float dt_next) {
  const float t = 1.f - p.tension;
  const float c = p.continuity, b = p.bias;
  TcbWeights w{t * (1.f - c) * (1.f + b) * 0.5f, t * (1.f + c) * (1.f - b) * 0.5f,
               t * (1.f + c) * (1.f + b) * 0.5f, t * (1.f - c) * (1.f - b) * 0.5f};
  const float sum = dt_prev + dt_next;
  if (sum > 0.f) {
    const float out_scale = 2.f * dt_next / sum, in_scale = 2.f * dt_prev / sum;
    w.out_prev *= out_scale;
    w.out_next *= out_scale;
    w.in_prev *= in_scale;
    w.in_next *= in_scale;
  }
  return w;
}

const TcbParams& tcb_at(const std::vector<TcbParams>& tcb, std::size_t k) {
  static const TcbParams kDefault{};
  return k < tcb.size() ? tcb[k] : kDefault;
}

// Outgoing (is_out) or incoming tangent of vector key k, per unit of the
// adjacent segment's parameter.
Vec3 tcb_tangent(const Vec3Track& tr, std::size_t k, bool is_out) {
  const std::size_t n = tr.values.size();
  const TcbParams& p = tcb_at(tr.tcb, k);
  if (k == 0) return (tr.values[1] - tr.values[0]) * (1.f - p.tension);
  if (k + 1 == n) return (tr.values[n - 1] - tr.values[n - 2]) * (1.f - p.tension);
  const Vec3 g1 = tr.values[k] - tr.values[k - 1];
  const Vec3 g2 = tr.values[k + 1] - tr.values[k];
  const TcbWeights w = tcb_weights(p, tr.times_s[k] - tr.times_s[k - 1], tr.times_s[k + 1] - tr.times_s[k]);
  return is_out ? w.out_prev * g1 + w.out_next * g2 : w.in_prev * g1 + w.in_next * g2;
}

// Squad control quaternion of key k (outgoing: a_k, incoming: b_k), with the
// key's neighbours aligned to it.
Quat tcb_control(const QuatTrack& tr, std::size_t k, bool is_out) {
  const std::size_t n = tr.values.size();
  const Quat qk = tr.values[k];
  const TcbParams& p = tcb_at(tr.tcb, k);
  Quat g1(0.f, 0.f, 0.f, 0.f), g2(0.f, 0.f, 0.f, 0.f);
  float dt_prev = 0.f, dt_next = 0.f;
  if (k > 0) {
    g1 = quat_log(glm::conjugate(align(tr.values[k - 1], qk)) * qk);
    dt_prev = tr.times_s[k] - tr.times_s[k - 1];
  }
  if (k + 1 < n) {
    g2 = quat_log(glm::conjugate(qk) * align(tr.values[k + 1], qk));
    dt_next = tr.times_s[k + 1] - tr.times_s[k];
  }
  // End keys: mirror the single chord, which makes the tangent that chord.
  if (k == 0) g1 = g2, dt_prev = dt_next;
  if (k + 1 == n) g2 = g1, dt_next = dt_prev;
  const TcbWeights w = tcb_weights(p, dt_prev, dt_next);
  if (is_out) {
    const Quat tangent = w.out_prev * g1 + w.out_next * g2;
    return qk * quat_exp((tangent - g2) * 0.5f);
  }
  const Quat tangent = w.in_prev * g1 + w.in_next * g2;
  return qk * quat_exp((g1 - tangent) * 0.5f);
}

Vec3 hermite(const Vec3& p0, const Vec3& m0, const Vec3& p1, const Vec3& m1, float u) {
  const float u2 = u * u, u3 = u2 * u;
  return (2.f * u3 - 3.f * u2 + 1.f) * p0 + (u3 - 2.f * u2 + u) * m0 + (-2.f * u3 + 3.f * u2) * p1 +
         (u3 - u2) * m1;
}

Vec3 bezier(const Vec3& b0, const Vec3& b1, const Vec3& b2, const Vec3& b3, float u) {
  const float v = 1.f - u;
  return (v * v * v) * b0 + (3.f * v * v * u) * b1 + (3.f * v * u * u) * b2 + (u * u * u) * b3;
}

template <class Track>
bool clamp_to_ends(const Track& tr, float t, std::size_t& key) {
  if (tr.times_s.size() == 1 || t <= tr.times_s.front()) {
    key = 0;
    return true;
  }
  if (t >= tr.times_s.back()) {
    key = tr.times_s.size() - 1;
    return true;
  }
  return false;
}

}  // namespace

Quat slerp_shortest(const Quat& a, const Quat& b, float u) { return detail::slerp_shortest(a, b, u); }

float tcb_ease(float u, float a, float b) {
  a = std::clamp(a, 0.f, 1.f);
  b = std::clamp(b, 0.f, 1.f);
  const float s = a + b;
  if (u <= 0.f || u >= 1.f || s <= 0.f) return u;
  if (s > 1.f) a /= s, b /= s;
  const float k = 1.f / (2.f - a - b);
  if (u < a) return (k / a) * u * u;
  if (u < 1.f - b) return k * (2.f * u - a);
  const float v = 1.f - u;
  return 1.f - (k / b) * v * v;
}

Vec3 sample(const Vec3Track& tr, float t, std::uint32_t* hint) {
  std::size_t end_key = 0;
  if (clamp_to_ends(tr, t, end_key)) return tr.values[end_key];
  const std::uint32_t i = find_segment(tr.times_s, t, hint);
  const float t0 = tr.times_s[i], t1 = tr.times_s[i + 1];
  const Vec3& v0 = tr.values[i];
  const Vec3& v1 = tr.values[i + 1];
  switch (tr.interp) {
    case Interp::kStep:
      return v0;
    case Interp::kSampled:
      return glm::mix(v0, v1, sampled_u(t0, t1, tr.step_s, t));
    case Interp::kLinear:
      return glm::mix(v0, v1, (t - t0) / (t1 - t0));
    case Interp::kTcb: {
      float u = (t - t0) / (t1 - t0);
      u = tcb_ease(u, tcb_at(tr.tcb, i).ease_out, tcb_at(tr.tcb, i + 1).ease_in);
      return hermite(v0, tcb_tangent(tr, i, true), v1, tcb_tangent(tr, i + 1, false), u);
    }
    case Interp::kBezier: {
      const float third = (t1 - t0) / 3.f;
      const Vec3 out0 = i < tr.out_tangents.size() ? tr.out_tangents[i] : Vec3(0.f);
      const Vec3 in1 = i + 1 < tr.in_tangents.size() ? tr.in_tangents[i + 1] : Vec3(0.f);
      return bezier(v0, v0 + out0 * third, v1 + in1 * third, v1, (t - t0) / (t1 - t0));
    }
  }
  return v0;
}

Quat sample(const QuatTrack& tr, float t, std::uint32_t* hint) {
  std::size_t end_key = 0;
  if (clamp_to_ends(tr, t, end_key)) return tr.values[end_key];
  const std::uint32_t i = find_segment(tr.times_s, t, hint);
  const float t0 = tr.times_s[i], t1 = tr.times_s[i + 1];
  const Quat& q0 = tr.values[i];
  const Quat& q1 = tr.values[i + 1];
  switch (tr.interp) {
    case Interp::kStep:
      return q0;
    case Interp::kSampled:
      return slerp_shortest(q0, q1, sampled_u(t0, t1, tr.step_s, t));
    case Interp::kLinear:
    case Interp::kBezier:
      return slerp_shortest(q0, q1, (t - t0) / (t1 - t0));
    case Interp::kTcb: {
      float u = (t - t0) / (t1 - t0);
      u = tcb_ease(u, tcb_at(tr.tcb, i).ease_out, tcb_at(tr.tcb, i + 1).ease_in);
      const Quat q1a = align(q1, q0);
      const Quat a = tcb_control(tr, i, true);
      const Quat b = align(tcb_control(tr, i + 1, false), q0);
      return glm::normalize(slerp_shortest(slerp_shortest(q0, q1a, u), slerp_shortest(a, b, u), 2.f * u * (1.f - u)));
    }
  }
  return q0;
}

Mat4 sample_local(const NodeTracks& nt, float t, std::uint32_t* hints) {
  const Vec3 p = nt.position.empty() ? nt.rest_position : sample(nt.position, t, hints ? hints + 0 : nullptr);
  const Quat r = nt.rotation.empty() ? nt.rest_rotation : sample(nt.rotation, t, hints ? hints + 1 : nullptr);
  const Vec3 s = nt.scale.empty() ? nt.rest_scale : sample(nt.scale, t, hints ? hints + 2 : nullptr);
  const Quat sa =
      nt.scale_axis.empty() ? nt.rest_scale_axis : sample(nt.scale_axis, t, hints ? hints + 3 : nullptr);
  return detail::has_scale_axis(sa) ? compose_local(p, r, s, sa) : detail::compose_srt(p, r, s);
}

SettingsKey sample(const SettingsTrack& track, float t) {
  const auto& k = track.keys;
  if (k.size() == 1 || t <= k.front().time_s) return k.front();
  if (t >= k.back().time_s) return k.back();
  auto it = std::upper_bound(k.begin(), k.end(), t, [](float v, const SettingsKey& key) { return v < key.time_s; });
  const SettingsKey& a = *(it - 1);
  const SettingsKey& b = *it;
  const float u = (t - a.time_s) / (b.time_s - a.time_s);
  SettingsKey r;
  r.time_s = t;
  r.fov = glm::mix(a.fov, b.fov, u);
  r.near_clip = glm::mix(a.near_clip, b.near_clip, u);
  r.far_clip = glm::mix(a.far_clip, b.far_clip, u);
  r.color = glm::mix(a.color, b.color, u);
  r.intensity = glm::mix(a.intensity, b.intensity, u);
  r.hotspot = glm::mix(a.hotspot, b.hotspot, u);
  r.falloff = glm::mix(a.falloff, b.falloff, u);
  return r;
}

}  // namespace asekit::anim
