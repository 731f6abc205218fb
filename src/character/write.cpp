// Stable JSON for a character (asekit/character/character.h to_json / save_character).
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "asekit/character/character.h"
#include "asekit/core/file.h"

namespace asekit::character {

namespace {

using Json = nlohmann::ordered_json;

// A known key: its value, and whether that value is the default (then it is
// written only when the file had the key).
struct Field {
  std::string key;
  Json value;
  bool is_default = false;
};

// Whole numbers are written without a fraction ("30", not "30.0"), as people write them.
Json num(double v) {
  if (v == std::floor(v) && std::abs(v) < 9007199254740992.0) return Json(static_cast<std::int64_t>(v));
  return Json(v);
}

Json vec3(const Vec3& v) { return Json::array({num(v.x), num(v.y), num(v.z)}); }

// The object in the file's key order (unknown keys in place), then the known
// keys it gained, in `fields` order.
Json emit(const KeptKeys& kept, const std::vector<Field>& fields) {
  Json out = Json::object();
  for (const std::string& key : kept.order) {
    bool done = false;
    for (const Field& f : fields) {
      if (f.key == key) {
        out[key] = f.value;
        done = true;
      }
    }
    for (const auto& [k, text] : kept.unknown) {
      if (!done && k == key) {
        out[key] = Json::parse(text, nullptr, false);
        done = true;
      }
    }
  }
  for (const Field& f : fields) {
    if (!f.is_default && !out.contains(f.key)) out[f.key] = f.value;
  }
  return out;
}

template <typename T, typename Fn>
Json list(const std::vector<T>& items, Fn fn) {
  Json out = Json::array();
  for (const T& x : items) out.push_back(fn(x));
  return out;
}

Json event_json(const Event& e) {
  return emit(e.kept, {{"frame", num(e.frame)},
                       {"name", e.name},
                       {"bone", e.bone, e.bone.empty()},
                       {"data", e.data_json.empty() ? Json::object() : Json::parse(e.data_json, nullptr, false),
                        e.data_json.empty()}});
}

Json clip_json(const Clip& c) {
  return emit(c.kept, {{"name", c.name},
                       {"source", c.source, c.source.empty()},
                       {"start_frame", c.start_frame ? num(*c.start_frame) : Json(), !c.start_frame},
                       {"end_frame", c.end_frame ? num(*c.end_frame) : Json(), !c.end_frame},
                       {"loop", c.loop},
                       {"speed", num(c.speed), c.speed == 1.0},
                       {"root_motion", c.root_motion == RootMotion::kInPlace ? "in_place" : "keep",
                        c.root_motion == RootMotion::kKeep},
                       {"events", list(c.events, event_json), c.events.empty()}});
}

Json attachment_json(const Attachment& a) {
  return emit(a.kept, {{"name", a.name},
                       {"model", a.model},
                       {"bone", a.bone},
                       {"translation", vec3(a.translation)},
                       {"rotation_deg", vec3(a.rotation_deg)},
                       {"scale", num(a.scale)}});
}

Json hit_volume_json(const HitVolume& h) {
  const bool box = h.shape == Shape::kBox, capsule = h.shape == Shape::kCapsule;
  return emit(h.kept, {{"name", h.name},
                       {"bone", h.bone},
                       {"shape", to_string(h.shape)},
                       {"center", vec3(h.center), capsule},
                       {"radius", num(h.radius), box},
                       {"half_extents", vec3(h.half_extents), !box},
                       {"rotation_deg", vec3(h.rotation_deg), !box},
                       {"a", vec3(h.a), !capsule},
                       {"b", vec3(h.b), !capsule}});
}

Json document_json(const Character& c) {
  return emit(c.kept,
              {{"asekit_character", c.version},
               {"name", c.name, c.name.empty()},
               {"model", c.model},
               {"animation_sources",
                list(c.animation_sources,
                     [](const AnimationSource& s) {
                       return emit(s.kept, {{"file", s.file}, {"prefix", s.prefix, s.prefix.empty()}});
                     }),
                c.animation_sources.empty()},
               {"root_bone", c.root_bone, c.root_bone.empty()},
               {"clips", list(c.clips, clip_json)},
               {"masks",
                list(c.masks,
                     [](const Mask& m) {
                       return emit(m.kept, {{"name", m.name}, {"include", m.include}, {"exclude", m.exclude}});
                     }),
                c.masks.empty()},
               {"transitions",
                list(c.transitions,
                     [](const Transition& t) {
                       return emit(t.kept, {{"from", t.from}, {"to", t.to}, {"duration_s", num(t.duration_s)}});
                     }),
                c.transitions.empty()},
               {"attachments", list(c.attachments, attachment_json), c.attachments.empty()},
               {"hit_volumes", list(c.hit_volumes, hit_volume_json), c.hit_volumes.empty()}});
}

bool is_scalar(const Json& j) { return !j.is_object() && !j.is_array(); }

// Two-space indentation; arrays of scalars that fit in 80 columns on one
// line. Depth is bounded by the parser's limit, so recursion is safe here.
void pretty(const Json& j, int indent, std::string& out) {
  const auto pad = [&](int n) { out.append(static_cast<std::size_t>(n), ' '); };
  if (is_scalar(j)) {
    out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
    return;
  }
  if (j.empty()) {
    out += j.is_object() ? "{}" : "[]";
    return;
  }
  if (j.is_array()) {
    bool flat = true;
    for (const Json& x : j) flat &= is_scalar(x);
    const std::string one = j.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (flat && one.size() + static_cast<std::size_t>(indent) < 80) {
      std::string spaced;
      for (std::size_t i = 0; i < j.size(); ++i) {
        if (i) spaced += ", ";
        spaced += j[i].dump(-1, ' ', false, Json::error_handler_t::replace);
      }
      out += "[" + spaced + "]";
      return;
    }
  }
  out += j.is_object() ? "{\n" : "[\n";
  std::size_t i = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++i) {
    pad(indent + 2);
    if (j.is_object()) out += Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) + ": ";
    pretty(it.value(), indent + 2, out);
    out += i + 1 < j.size() ? ",\n" : "\n";
  }
  pad(indent);
  out += j.is_object() ? "}" : "]";
}

}  // namespace

std::string to_json(const Character& c) {
  std::string out;
  pretty(document_json(c), 0, out);
  out.push_back('\n');
  return out;
}

bool save_character(const std::string& path, const Character& c, std::string* error) {
  return write_file_atomic(path, to_json(c), error);
}

}  // namespace asekit::character
