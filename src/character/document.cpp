// The character file as a document: parse with positions (asekit/character/character.h).
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>

#include "asekit/character/character.h"
#include "asekit/core/text.h"
#include "json_positions.h"

namespace asekit::character {

namespace {

using Json = nlohmann::ordered_json;

// Deeper nesting than this is refused: no character needs it, and the writer recurses.
constexpr std::size_t kMaxDepth = 64;

std::string show(std::string_view s) { return "\"" + printable(s) + "\""; }

// Reads typed values out of JSON objects, reporting at the value's position.
class Reader {
 public:
  Reader(const Positions& pos, Diagnostics& diags) : pos_(pos), diags_(diags) {}

  void error(std::string_view code, const std::string& ptr, std::string msg) {
    diags_.error(code, pos_.at(ptr), std::move(msg));
  }

  // The object at `ptr`, or null (with an error) when `j` is not one.
  const Json* object(const Json& j, const std::string& ptr, const char* what) {
    if (j.is_object()) return &j;
    error("character.type", ptr, std::string(what) + " must be an object");
    return nullptr;
  }

  // Present and of the right type: true, value set. Absent: false, silent
  // unless required. Wrong type: false with an error.
  bool string(const Json& obj, const char* key, const std::string& ptr, std::string& out, bool required = false) {
    const Json* v = find(obj, key, ptr, required);
    if (!v) return false;
    if (!v->is_string()) return type_error(ptr, key, "a string");
    out = v->get<std::string>();
    return true;
  }
  bool number(const Json& obj, const char* key, const std::string& ptr, double& out, bool required = false) {
    const Json* v = find(obj, key, ptr, required);
    if (!v) return false;
    if (!v->is_number() || !std::isfinite(v->get<double>())) return type_error(ptr, key, "a finite number");
    out = v->get<double>();
    return true;
  }
  bool number(const Json& obj, const char* key, const std::string& ptr, float& out) {
    double d = out;
    if (!number(obj, key, ptr, d)) return false;
    if (std::abs(d) > 1e30) return type_error(ptr, key, "a number of float range");
    out = static_cast<float>(d);
    return true;
  }
  bool boolean(const Json& obj, const char* key, const std::string& ptr, bool& out) {
    const Json* v = find(obj, key, ptr, false);
    if (!v) return false;
    if (!v->is_boolean()) return type_error(ptr, key, "true or false");
    out = v->get<bool>();
    return true;
  }
  bool vec3(const Json& obj, const char* key, const std::string& ptr, Vec3& out) {
    const Json* v = find(obj, key, ptr, false);
    if (!v) return false;
    bool ok = v->is_array() && v->size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) {
      ok = (*v)[i].is_number() && std::isfinite((*v)[i].get<double>()) && std::abs((*v)[i].get<double>()) < 1e30;
    }
    if (!ok) return type_error(ptr, key, "an array of three finite numbers");
    for (int i = 0; i < 3; ++i) out[i] = (*v)[static_cast<std::size_t>(i)].get<float>();
    return true;
  }
  bool strings(const Json& obj, const char* key, const std::string& ptr, std::vector<std::string>& out) {
    const Json* v = find(obj, key, ptr, false);
    if (!v) return false;
    if (!v->is_array()) return type_error(ptr, key, "an array of strings");
    for (std::size_t i = 0; i < v->size(); ++i) {
      if ((*v)[i].is_string()) out.push_back((*v)[i].get<std::string>());
      else error("character.type", ptr + "/" + key + "/" + std::to_string(i), std::string(key) + " entries must be strings");
    }
    return true;
  }
  // The array at obj[key] (empty when absent; error when not an array).
  const Json* array(const Json& obj, const char* key, const std::string& ptr) {
    const Json* v = find(obj, key, ptr, false);
    if (!v) return nullptr;
    if (!v->is_array()) {
      type_error(ptr, key, "an array");
      return nullptr;
    }
    return v;
  }

 private:
  const Json* find(const Json& obj, const char* key, const std::string& ptr, bool required) {
    const auto it = obj.find(key);
    if (it != obj.end()) return &*it;
    if (required) error("character.missing", ptr, std::string("missing required key \"") + key + "\"");
    return nullptr;
  }
  bool type_error(const std::string& ptr, const char* key, const char* what) {
    error("character.type", ptr + "/" + detail::pointer_token(key), std::string("\"") + key + "\" must be " + what);
    return false;
  }

  const Positions& pos_;
  Diagnostics& diags_;
};

KeptKeys keep(const Json& obj, std::initializer_list<std::string_view> known) {
  KeptKeys k;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    k.order.push_back(it.key());
    bool is_known = false;
    for (std::string_view n : known) is_known |= n == it.key();
    if (!is_known) k.unknown.emplace_back(it.key(), it.value().dump());
  }
  return k;
}

std::string item(const std::string& ptr, const char* key, std::size_t i) {
  return ptr + "/" + key + "/" + std::to_string(i);
}

Event parse_event(Reader& r, const Json& j, const std::string& ptr) {
  Event e;
  r.number(j, "frame", ptr, e.frame, true);
  r.string(j, "name", ptr, e.name, true);
  r.string(j, "bone", ptr, e.bone);
  if (const auto it = j.find("data"); it != j.end()) {
    if (it->is_object()) e.data_json = it->dump();
    else r.error("character.type", ptr + "/data", "\"data\" must be an object");
  }
  e.kept = keep(j, {"frame", "name", "bone", "data"});
  return e;
}

Clip parse_clip(Reader& r, const Json& j, const std::string& ptr) {
  Clip c;
  r.string(j, "name", ptr, c.name, true);
  r.string(j, "source", ptr, c.source);
  double f = 0.0;
  if (r.number(j, "start_frame", ptr, f)) c.start_frame = f;
  if (r.number(j, "end_frame", ptr, f)) c.end_frame = f;
  r.boolean(j, "loop", ptr, c.loop);
  if (r.number(j, "speed", ptr, c.speed) && !(c.speed > 0.0)) {
    r.error("character.range", ptr + "/speed", "\"speed\" must be greater than 0");
    c.speed = 1.0;
  }
  std::string rm;
  if (r.string(j, "root_motion", ptr, rm)) {
    if (rm == "in_place") c.root_motion = RootMotion::kInPlace;
    else if (rm != "keep") r.error("character.value", ptr + "/root_motion", "\"root_motion\" must be \"keep\" or \"in_place\", not " + show(rm));
  }
  if (const Json* events = r.array(j, "events", ptr)) {
    for (std::size_t i = 0; i < events->size(); ++i) {
      const std::string p = item(ptr, "events", i);
      if (const Json* e = r.object((*events)[i], p, "an event")) c.events.push_back(parse_event(r, *e, p));
    }
  }
  c.kept = keep(j, {"name", "source", "start_frame", "end_frame", "loop", "speed", "root_motion", "events"});
  return c;
}

bool parse_shape(Reader& r, const Json& j, const std::string& ptr, HitVolume& h) {
  std::string shape;
  if (!r.string(j, "shape", ptr, shape, true)) return false;
  if (shape == "sphere") h.shape = Shape::kSphere;
  else if (shape == "box") h.shape = Shape::kBox;
  else if (shape == "capsule") h.shape = Shape::kCapsule;
  else {
    r.error("character.value", ptr + "/shape", "\"shape\" must be \"sphere\", \"box\" or \"capsule\", not " + show(shape));
    return false;
  }
  return true;
}

HitVolume parse_hit_volume(Reader& r, const Json& j, const std::string& ptr) {
  HitVolume h;
  r.string(j, "name", ptr, h.name, true);
  r.string(j, "bone", ptr, h.bone, true);
  parse_shape(r, j, ptr, h);
  r.vec3(j, "center", ptr, h.center);
  r.number(j, "radius", ptr, h.radius);
  r.vec3(j, "half_extents", ptr, h.half_extents);
  r.vec3(j, "rotation_deg", ptr, h.rotation_deg);
  r.vec3(j, "a", ptr, h.a);
  r.vec3(j, "b", ptr, h.b);
  h.kept = keep(j, {"name", "bone", "shape", "center", "radius", "half_extents", "rotation_deg", "a", "b"});
  return h;
}

Attachment parse_attachment(Reader& r, const Json& j, const std::string& ptr) {
  Attachment a;
  r.string(j, "name", ptr, a.name, true);
  r.string(j, "model", ptr, a.model, true);
  r.string(j, "bone", ptr, a.bone, true);
  r.vec3(j, "translation", ptr, a.translation);
  r.vec3(j, "rotation_deg", ptr, a.rotation_deg);
  r.number(j, "scale", ptr, a.scale);
  a.kept = keep(j, {"name", "model", "bone", "translation", "rotation_deg", "scale"});
  return a;
}

// Parses each object of the array obj[key] with `fn` into `out`.
template <typename T, typename Fn>
void parse_list(Reader& r, const Json& obj, const char* key, const char* what, std::vector<T>& out, Fn fn) {
  const Json* list = r.array(obj, key, "");
  if (!list) return;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string p = item("", key, i);
    if (const Json* o = r.object((*list)[i], p, what)) out.push_back(fn(r, *o, p));
  }
}

void parse_top(Reader& r, const Json& j, Character& c) {
  double version = 0.0;
  if (r.number(j, "asekit_character", "", version) && version != kFormatVersion) {
    r.error("character.version", "/asekit_character",
            "unsupported character format version " + Json(version).dump() + " (this asekit reads 1)");
  }
  r.string(j, "name", "", c.name);
  r.string(j, "model", "", c.model, true);
  r.string(j, "root_bone", "", c.root_bone);
  parse_list(r, j, "animation_sources", "an animation source", c.animation_sources,
             [](Reader& rr, const Json& o, const std::string& p) {
               AnimationSource s;
               rr.string(o, "file", p, s.file, true);
               rr.string(o, "prefix", p, s.prefix);
               s.kept = keep(o, {"file", "prefix"});
               return s;
             });
  parse_list(r, j, "clips", "a clip", c.clips, parse_clip);
  parse_list(r, j, "masks", "a mask", c.masks, [](Reader& rr, const Json& o, const std::string& p) {
    Mask m;
    rr.string(o, "name", p, m.name, true);
    rr.strings(o, "include", p, m.include);
    rr.strings(o, "exclude", p, m.exclude);
    m.kept = keep(o, {"name", "include", "exclude"});
    return m;
  });
  parse_list(r, j, "transitions", "a transition", c.transitions, [](Reader& rr, const Json& o, const std::string& p) {
    Transition t;
    rr.string(o, "from", p, t.from, true);
    rr.string(o, "to", p, t.to, true);
    rr.number(o, "duration_s", p, t.duration_s);
    t.kept = keep(o, {"from", "to", "duration_s"});
    return t;
  });
  parse_list(r, j, "attachments", "an attachment", c.attachments, parse_attachment);
  parse_list(r, j, "hit_volumes", "a hit volume", c.hit_volumes, parse_hit_volume);
  c.kept = keep(j, {"asekit_character", "name", "model", "animation_sources", "root_bone", "clips", "masks",
                    "transitions", "attachments", "hit_volumes"});
}

}  // namespace

const char* to_string(Shape s) {
  switch (s) {
    case Shape::kSphere: return "sphere";
    case Shape::kBox: return "box";
    case Shape::kCapsule: return "capsule";
  }
  return "sphere";
}

bool Positions::operator==(const Positions& o) const {
  return std::equal(locs_.begin(), locs_.end(), o.locs_.begin(), o.locs_.end(), [](const auto& a, const auto& b) {
    return a.first == b.first && a.second.line == b.second.line && a.second.column == b.second.column;
  });
}

SourceLoc Positions::at(std::string_view pointer) const {
  std::string p(pointer);
  while (true) {
    if (const auto it = locs_.find(p); it != locs_.end()) return it->second;
    if (p.empty()) return {1, 1};
    p.erase(p.rfind('/'));
  }
}

std::int32_t Character::find_clip(std::string_view clip_name) const {
  for (std::size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].name == clip_name) return static_cast<std::int32_t>(i);
  }
  return -1;
}

std::int32_t Character::find_mask(std::string_view mask_name) const {
  for (std::size_t i = 0; i < masks.size(); ++i) {
    if (masks[i].name == mask_name) return static_cast<std::int32_t>(i);
  }
  return -1;
}

bool looks_like_character(std::string_view bytes) {
  bytes = bytes.substr(0, 65536);
  std::size_t i = 0;
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF") i = 3;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\n' || bytes[i] == '\r')) ++i;
  return i < bytes.size() && bytes[i] == '{' && bytes.find("\"asekit_character\"", i) != std::string_view::npos;
}

bool parse_character(std::string_view bytes, Character& out, Diagnostics& diags) {
  out = Character{};
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
  const detail::LineIndex lines(bytes);
  Json j;
  try {
    j = Json::parse(bytes.begin(), bytes.end());
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based: the byte after the last one read.
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    std::string msg = e.what();
    if (const std::size_t p = msg.find("syntax error"); p != std::string::npos) msg = msg.substr(p);
    diags.error("character.json", lines.at(at), "not valid JSON: " + msg);
    return false;
  } catch (const Json::exception& e) {
    // Number overflow: nlohmann gives no position, but names the token.
    const std::string msg = e.what();
    const std::size_t at = quoted_token_offset(msg, bytes);
    diags.error("character.json", at == std::string::npos ? SourceLoc{1, 1} : lines.at(at), "not valid JSON: " + msg);
    return false;
  }
  if (!detail::index_positions(bytes, lines, kMaxDepth, out.positions)) {
    diags.error("character.json", {1, 1}, "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
    out.positions = Positions{};
    return false;
  }
  if (!j.is_object() || !j.contains("asekit_character")) {
    diags.error("character.format", {1, 1}, "not a character file: a JSON object with the key \"asekit_character\" expected");
    return false;
  }
  Reader r(out.positions, diags);
  parse_top(r, j, out);
  validate(out, diags);
  return true;
}

}  // namespace asekit::character
