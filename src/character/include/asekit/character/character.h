// asekit/character/character.h — the character file (docs/character.md), as a document.
//
// A character is a small JSON file next to the models it names: the model, more
// animation sources, named clips cut from source timelines, events on frames,
// body masks, transitions, attachments on bones and hit volumes. This header is
// the faithful document: what the file says, with the position of every value,
// plus the keys asekit does not know (kept, in order, and written back by save).
// Binding it to models is asekit/character/loaded.h.
//
// Units: frames on the source clip's timeline (fractional allowed), seconds for
// durations, degrees for rotation_deg, lengths in the character model's own
// units and axes (the bone's local space).
// Bad input: parse_character() never throws and never crashes; every problem is
// a "PATH:LINE:COLUMN: error: ..." diagnostic (code "character.*") pointing into
// the JSON, and what is still usable is kept (a clip with a wrongly typed key is
// kept with that key's default). Syntax errors leave an empty document.
// Thread safety: the functions are reentrant; a Character is a plain value.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "asekit/anim/clip_set.h"
#include "asekit/core/diagnostics.h"
#include "asekit/core/math.h"

namespace asekit::character {

inline constexpr int kFormatVersion = 1;

// Keys of one JSON object asekit does not know, kept verbatim (compact JSON
// text) in file order, and the order of all keys as written, so that save()
// writes the object back in the same order.
struct KeptKeys {
  std::vector<std::string> order;
  std::vector<std::pair<std::string, std::string>> unknown;  // key, JSON text
  bool operator==(const KeptKeys&) const = default;
};

struct AnimationSource {
  std::string file;    // relative to the character's folder
  std::string prefix;  // prepended to the source's clip names
  KeptKeys kept;
  bool operator==(const AnimationSource&) const = default;
};

struct Event {
  double frame = 0.0;     // on the clip's source timeline, inside [start_frame, end_frame]
  std::string name;
  std::string bone;       // empty: none
  std::string data_json;  // the "data" object as compact JSON text; empty when absent
  KeptKeys kept;
  bool operator==(const Event&) const = default;
};

// keep (default) or in_place: the one definition is the runtime's.
using RootMotion = anim::RootMotion;

struct Clip {
  std::string name;
  std::string source;                 // empty: the model's first clip
  std::optional<double> start_frame;  // absent: the source clip's first frame
  std::optional<double> end_frame;    // absent: the source clip's last frame
  bool loop = true;
  double speed = 1.0;
  RootMotion root_motion = RootMotion::kKeep;
  std::vector<Event> events;
  KeptKeys kept;
  bool operator==(const Clip&) const = default;
};

struct Mask {
  std::string name;
  std::vector<std::string> include, exclude;  // node names: roots of subtrees
  KeptKeys kept;
  bool operator==(const Mask&) const = default;
};

struct Transition {
  std::string from, to;  // clip names
  double duration_s = 0.25;
  KeptKeys kept;
  bool operator==(const Transition&) const = default;
};

struct Attachment {
  std::string name;
  std::string model;  // relative to the character's folder
  std::string bone;
  Vec3 translation{0.f};
  Vec3 rotation_deg{0.f};  // X, then Y, then Z (docs/character.md)
  float scale = 1.f;
  KeptKeys kept;
  bool operator==(const Attachment&) const = default;
};

enum class Shape : std::uint8_t { kSphere, kBox, kCapsule };
const char* to_string(Shape s);  // "sphere", "box", "capsule"

struct HitVolume {
  std::string name;
  std::string bone;
  Shape shape = Shape::kSphere;
  Vec3 center{0.f};            // sphere, box
  float radius = 1.f;          // sphere, capsule
  Vec3 half_extents{1.f};      // box
  Vec3 rotation_deg{0.f};      // box
  Vec3 a{0.f}, b{0.f};         // capsule segment
  KeptKeys kept;
  bool operator==(const HitVolume&) const = default;
};

// Where each value starts in the file, by JSON pointer ("/clips/0/source").
class Positions {
 public:
  void set(std::string pointer, SourceLoc loc) { locs_[std::move(pointer)] = loc; }
  // The value at `pointer`, else its nearest ancestor that has a position, else 1:1.
  SourceLoc at(std::string_view pointer) const;
  bool operator==(const Positions& o) const;

 private:
  std::map<std::string, SourceLoc, std::less<>> locs_;
};

struct Character {
  int version = kFormatVersion;
  std::string name;
  std::string model;
  std::vector<AnimationSource> animation_sources;
  std::string root_bone;  // empty: the default (docs/character.md)
  std::vector<Clip> clips;
  std::vector<Mask> masks;
  std::vector<Transition> transitions;
  std::vector<Attachment> attachments;
  std::vector<HitVolume> hit_volumes;
  KeptKeys kept;
  Positions positions;  // of the parsed file; empty for a document built in code

  std::int32_t find_clip(std::string_view clip_name) const;  // -1 when absent
  std::int32_t find_mask(std::string_view mask_name) const;
  bool operator==(const Character&) const = default;
};

// By content: a JSON object whose first bytes (after white space) open an
// object holding the key "asekit_character" (docs/character.md). Cheap: looks
// at the first 64 KiB only.
bool looks_like_character(std::string_view bytes);

// Parses `bytes` (diagnostics are filed under diags.file()). Returns false only
// when the bytes are not JSON or not a character object (error "character.json"
// / "character.format"); type errors, missing keys and the checks of
// validate() are diagnostics, with the rest kept.
bool parse_character(std::string_view bytes, Character& out, Diagnostics& diags);

// The checks that need no model: duplicate names (clips, masks, attachments,
// hit volumes, source prefixes), transitions naming unknown clips, masks and
// events out of range of their clip's frames, negative durations and sizes.
// parse_character() runs it; call it again after editing a document in code.
void validate(const Character& c, Diagnostics& diags);

// Stable, diff-friendly JSON: two-space indentation, keys in the order they
// were read (unknown keys kept), then keys the document gained in a fixed
// order; keys left at their default are written only when the file had them.
// Short arrays of numbers stay on one line. Ends with a newline.
std::string to_json(const Character& c);

// to_json() written atomically (core/file.h). False with a reason.
bool save_character(const std::string& path, const Character& c, std::string* error);

}  // namespace asekit::character
