// The checks of a character that need no model (asekit/character/character.h validate()).
#include <set>

#include "asekit/character/character.h"

namespace asekit::character {

namespace {

std::string show(std::string_view s) { return "\"" + printable(s) + "\""; }

// Reports the second and later uses of a name in `list` (name read by `get`).
template <typename T, typename Get>
void check_unique(const Character& c, Diagnostics& diags, const std::vector<T>& list, const char* key,
                  const char* field, const char* what, Get get) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string& name = get(list[i]);
    if (name.empty() && std::string_view(field) != "prefix") continue;
    if (!seen.insert(name).second) {
      const std::string ptr = "/" + std::string(key) + "/" + std::to_string(i) + "/" + field;
      diags.error("character.duplicate", c.positions.at(ptr), std::string("duplicate ") + what + " " + show(name));
    }
  }
}

void check_clip_frames(const Character& c, std::size_t ci, Diagnostics& diags) {
  const Clip& clip = c.clips[ci];
  const std::string ptr = "/clips/" + std::to_string(ci);
  if (clip.start_frame && clip.end_frame && *clip.end_frame < *clip.start_frame) {
    diags.error("character.range", c.positions.at(ptr + "/end_frame"),
                "end_frame " + std::to_string(*clip.end_frame) + " is before start_frame " +
                    std::to_string(*clip.start_frame));
  }
  for (std::size_t e = 0; e < clip.events.size(); ++e) {
    const double f = clip.events[e].frame;
    const bool below = clip.start_frame && f < *clip.start_frame;
    const bool above = clip.end_frame && f > *clip.end_frame;
    if (below || above) {
      diags.error("character.range", c.positions.at(ptr + "/events/" + std::to_string(e) + "/frame"),
                  "event frame " + std::to_string(f) + " is outside the clip's frames");
    }
  }
}

void check_volume(const Character& c, std::size_t i, Diagnostics& diags) {
  const HitVolume& h = c.hit_volumes[i];
  const std::string ptr = "/hit_volumes/" + std::to_string(i);
  if (h.shape != Shape::kBox && !(h.radius > 0.f))
    diags.error("character.range", c.positions.at(ptr + "/radius"), "\"radius\" must be greater than 0");
  if (h.shape == Shape::kBox && !(h.half_extents.x >= 0.f && h.half_extents.y >= 0.f && h.half_extents.z >= 0.f))
    diags.error("character.range", c.positions.at(ptr + "/half_extents"), "\"half_extents\" must not be negative");
}

}  // namespace

void validate(const Character& c, Diagnostics& diags) {
  check_unique(c, diags, c.clips, "clips", "name", "clip name", [](const Clip& x) -> const std::string& { return x.name; });
  check_unique(c, diags, c.masks, "masks", "name", "mask name", [](const Mask& x) -> const std::string& { return x.name; });
  check_unique(c, diags, c.attachments, "attachments", "name", "attachment name",
               [](const Attachment& x) -> const std::string& { return x.name; });
  check_unique(c, diags, c.hit_volumes, "hit_volumes", "name", "hit volume name",
               [](const HitVolume& x) -> const std::string& { return x.name; });
  check_unique(c, diags, c.animation_sources, "animation_sources", "prefix", "animation source prefix",
               [](const AnimationSource& x) -> const std::string& { return x.prefix; });
  for (std::size_t i = 0; i < c.clips.size(); ++i) check_clip_frames(c, i, diags);
  for (std::size_t i = 0; i < c.transitions.size(); ++i) {
    const Transition& t = c.transitions[i];
    const std::string ptr = "/transitions/" + std::to_string(i);
    if (!t.from.empty() && c.find_clip(t.from) < 0)
      diags.error("character.unknown-clip", c.positions.at(ptr + "/from"), "no clip named " + show(t.from));
    if (!t.to.empty() && c.find_clip(t.to) < 0)
      diags.error("character.unknown-clip", c.positions.at(ptr + "/to"), "no clip named " + show(t.to));
    if (!(t.duration_s >= 0.0))
      diags.error("character.range", c.positions.at(ptr + "/duration_s"), "\"duration_s\" must not be negative");
  }
  for (std::size_t i = 0; i < c.hit_volumes.size(); ++i) check_volume(c, i, diags);
  for (std::size_t i = 0; i < c.attachments.size(); ++i) {
    if (!(c.attachments[i].scale > 0.f))
      diags.error("character.range", c.positions.at("/attachments/" + std::to_string(i) + "/scale"),
                  "\"scale\" must be greater than 0");
  }
}

}  // namespace asekit::character
