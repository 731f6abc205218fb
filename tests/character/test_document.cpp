// The character document: parse with positions, validation, stable save.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "asekit/character/character.h"
#include "asekit/core/file.h"
#include "character_test_util.h"

namespace asekit::character {
namespace {

const char* kFull = R"({
  "asekit_character": 1,
  "name": "Tiny",
  "model": "tiny.x",
  "animation_sources": [{"file": "tiny_4anim.x", "prefix": "4anim/"}],
  "root_bone": "Bip01",
  "x_editor": {"zoom": 2, "layout": [1, 2, 3]},
  "clips": [
    {"name": "walk", "source": "4anim/Walk", "start_frame": 0, "end_frame": 30,
     "loop": true, "speed": 1.5, "root_motion": "in_place", "my_tag": "x",
     "events": [{"frame": 7, "name": "footstep", "bone": "Bip01_L_Foot", "data": {"side": "left", "n": [1, 2]}}]},
    {"name": "wave", "source": "4anim/Wave", "start_frame": 0, "end_frame": 91, "loop": false}
  ],
  "masks": [{"name": "upper_body", "include": ["Bip01_Spine1"], "exclude": []}],
  "transitions": [{"from": "walk", "to": "wave", "duration_s": 0.25}],
  "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01_R_Hand",
                   "translation": [1, 2, 3], "rotation_deg": [0, 90, 0], "scale": 2.0}],
  "hit_volumes": [{"name": "head", "bone": "Bip01_Head", "shape": "sphere", "center": [0, 0, 0], "radius": 8.0},
                  {"name": "chest", "bone": "Bip01_Spine1", "shape": "box", "center": [0, 1, 0],
                   "half_extents": [4, 5, 6], "rotation_deg": [10, 0, 0]},
                  {"name": "arm", "bone": "Bip01_L_UpperArm", "shape": "capsule", "a": [0, 0, 0], "b": [10, 0, 0], "radius": 2}]
}
)";

struct Parsed {
  Character c;
  Diagnostics d{"c.json"};
  bool ok = false;
};

Parsed parse(std::string_view text) {
  Parsed p;
  p.ok = parse_character(text, p.c, p.d);
  return p;
}

std::string all(const Diagnostics& d) {
  std::string s;
  for (const Diagnostic& x : d.entries()) s += format(x) + "\n";
  return s;
}

TEST(CharacterDocument, ParsesEveryKeyOfTheContract) {
  const Parsed p = parse(kFull);
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.d.entries().size(), 0u) << all(p.d);
  const Character& c = p.c;
  EXPECT_EQ(c.name, "Tiny");
  EXPECT_EQ(c.model, "tiny.x");
  ASSERT_EQ(c.animation_sources.size(), 1u);
  EXPECT_EQ(c.animation_sources[0].prefix, "4anim/");
  EXPECT_EQ(c.root_bone, "Bip01");
  ASSERT_EQ(c.clips.size(), 2u);
  EXPECT_EQ(c.clips[0].source, "4anim/Walk");
  EXPECT_EQ(*c.clips[0].end_frame, 30.0);
  EXPECT_EQ(c.clips[0].speed, 1.5);
  EXPECT_EQ(c.clips[0].root_motion, RootMotion::kInPlace);
  ASSERT_EQ(c.clips[0].events.size(), 1u);
  EXPECT_EQ(c.clips[0].events[0].bone, "Bip01_L_Foot");
  EXPECT_EQ(c.clips[0].events[0].data_json, R"({"side":"left","n":[1,2]})");
  EXPECT_FALSE(c.clips[1].loop);
  ASSERT_EQ(c.masks.size(), 1u);
  EXPECT_EQ(c.masks[0].include, std::vector<std::string>{"Bip01_Spine1"});
  EXPECT_EQ(c.transitions[0].duration_s, 0.25);
  EXPECT_EQ(c.attachments[0].translation, Vec3(1, 2, 3));
  EXPECT_EQ(c.attachments[0].scale, 2.f);
  ASSERT_EQ(c.hit_volumes.size(), 3u);
  EXPECT_EQ(c.hit_volumes[1].shape, Shape::kBox);
  EXPECT_EQ(c.hit_volumes[1].half_extents, Vec3(4, 5, 6));
  EXPECT_EQ(c.hit_volumes[2].b, Vec3(10, 0, 0));
}

using test_util::find_loc;

TEST(CharacterDocument, PositionsPointAtValues) {
  const Parsed p = parse(kFull);
  const SourceLoc src = p.c.positions.at("/clips/0/source");
  const SourceLoc want = find_loc(kFull, "\"4anim/Walk\"");
  EXPECT_EQ(src.line, want.line);
  EXPECT_EQ(src.column, want.column);
  const SourceLoc bone = p.c.positions.at("/clips/0/events/0/bone");
  const SourceLoc want_bone = find_loc(kFull, "\"Bip01_L_Foot\"");
  EXPECT_EQ(bone.line, want_bone.line);
  EXPECT_EQ(bone.column, want_bone.column);
  // An absent key falls back to its object.
  const SourceLoc missing = p.c.positions.at("/clips/1/events");
  EXPECT_EQ(missing.line, find_loc(kFull, "{\"name\": \"wave\"").line);
}

TEST(CharacterDocument, SaveKeepsUnknownKeysAndOrderAndIsStable) {
  const Parsed p = parse(kFull);
  const std::string once = to_json(p.c);
  // Unknown keys survive, in place.
  EXPECT_NE(once.find("\"x_editor\""), std::string::npos);
  EXPECT_NE(once.find("\"my_tag\": \"x\""), std::string::npos);
  EXPECT_LT(once.find("\"root_bone\""), once.find("\"x_editor\""));
  EXPECT_LT(once.find("\"x_editor\""), once.find("\"clips\""));
  EXPECT_NE(once.find("\"translation\": [1, 2, 3]"), std::string::npos) << once;
  // Re-parsing gives the same document, and writing it again the same bytes.
  const Parsed q = parse(once);
  ASSERT_TRUE(q.ok);
  EXPECT_EQ(q.d.entries().size(), 0u) << all(q.d);
  EXPECT_EQ(to_json(q.c), once);
  EXPECT_EQ(q.c.clips[0].events[0].data_json, p.c.clips[0].events[0].data_json);
  EXPECT_EQ(q.c.hit_volumes[2].radius, 2.f);
}

TEST(CharacterDocument, NewKeysAndDefaults) {
  Character c;
  c.model = "m.ase";
  Clip clip;
  clip.name = "idle";
  c.clips.push_back(clip);
  const std::string text = to_json(c);
  EXPECT_EQ(text.find("\"speed\""), std::string::npos) << text;  // default, not in a file: left out
  EXPECT_EQ(text.find("\"masks\""), std::string::npos);
  EXPECT_LT(text.find("\"asekit_character\": 1"), text.find("\"model\""));
  const Parsed p = parse(text);
  ASSERT_TRUE(p.ok);
  EXPECT_TRUE(p.c.clips[0].loop);
  EXPECT_FALSE(p.c.clips[0].start_frame.has_value());
}

TEST(CharacterDocument, SaveIsAtomic) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "asekit_char_save";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.character.json").string();
  const Parsed p = parse(kFull);
  std::string err;
  ASSERT_TRUE(save_character(path, p.c, &err)) << err;
  std::string back;
  ASSERT_TRUE(read_file(path, back));
  EXPECT_EQ(back, to_json(p.c));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);  // no temporary left behind
  // A folder that does not exist: an error, no crash.
  EXPECT_FALSE(save_character((dir / "no" / "such" / "x.json").string(), p.c, &err));
  std::filesystem::remove_all(dir);
}

TEST(CharacterDocument, Detection) {
  EXPECT_TRUE(looks_like_character("  {\"asekit_character\": 1}"));
  EXPECT_TRUE(looks_like_character("\xEF\xBB\xBF{\"model\": \"a\", \"asekit_character\": 1}"));
  EXPECT_FALSE(looks_like_character("{\"asset\": {\"version\": \"2.0\"}}"));
  EXPECT_FALSE(looks_like_character("*3DSMAX_ASCIIEXPORT 200"));
  EXPECT_FALSE(looks_like_character(""));
}

// Bad input: each case's code, and the line:column the diagnostic points at
// (the position of the marked text, counted independently).
struct BadCase {
  const char* name;
  const char* text;
  const char* code;
  const char* at;  // the text the diagnostic points at (first occurrence)
  bool parses;     // parse_character's result
};

const BadCase kBad[] = {
    {"syntax", "{\"asekit_character\": 1,\n \"model\": \"a.x\",,\n}", "character.json", ",\n}", false},
    {"not an object", "[1, 2]", "character.format", "[", false},
    {"version", "{\"asekit_character\": 2, \"model\": \"a.x\"}", "character.version", "2", true},
    {"missing model", "{\"asekit_character\": 1}", "character.missing", "{", true},
    {"model type", "{\"asekit_character\": 1, \"model\": 5}", "character.type", "5", true},
    {"clips type", "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": {}}", "character.type", "{}", true},
    {"clip not object", "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [3]}", "character.type", "3]", true},
    {"loop type", "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"loop\": \"yes\"}]}",
     "character.type", "\"yes\"", true},
    {"speed range", "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"speed\": -1}]}",
     "character.range", "-1", true},
    {"root motion", "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"root_motion\": \"fly\"}]}",
     "character.value", "\"fly\"", true},
    {"frames reversed",
     "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"start_frame\": 9, \"end_frame\": 3}]}",
     "character.range", "3}", true},
    {"event outside",
     "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"start_frame\": 0, \"end_frame\": 3,"
     " \"events\": [{\"frame\": 4, \"name\": \"e\"}]}]}",
     "character.range", "4,", true},
    {"event data", "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"events\": [{\"frame\": 0, \"name\": \"e\", \"data\": 7}]}]}",
     "character.type", "7}", true},
    {"duplicate clip",
     "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\"},\n {\"name\": \"w\"}]}",
     "character.duplicate", "\"w\"}]", true},
    {"duplicate attachment",
     "{\"asekit_character\": 1, \"model\": \"a\", \"attachments\": [{\"name\": \"p\", \"model\": \"m\", \"bone\": \"b\"},"
     " {\"name\": \"p\", \"model\": \"n\", \"bone\": \"b\"}]}",
     "character.duplicate", "\"p\", \"model\": \"n\"", true},
    {"transition clip",
     "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\"}], \"transitions\": [{\"from\": \"w\", \"to\": \"run\"}]}",
     "character.unknown-clip", "\"run\"", true},
    {"shape", "{\"asekit_character\": 1, \"model\": \"a\", \"hit_volumes\": [{\"name\": \"h\", \"bone\": \"b\", \"shape\": \"cone\"}]}",
     "character.value", "\"cone\"", true},
    {"radius", "{\"asekit_character\": 1, \"model\": \"a\", \"hit_volumes\": [{\"name\": \"h\", \"bone\": \"b\", \"shape\": \"sphere\", \"radius\": 0}]}",
     "character.range", "0}", true},
    {"vector", "{\"asekit_character\": 1, \"model\": \"a\", \"attachments\": [{\"name\": \"p\", \"model\": \"m\", \"bone\": \"b\", \"translation\": [1, 2]}]}",
     "character.type", "[1, 2]", true},
    {"huge number", "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"speed\": 1e999}]}",
     "character.json", "1e999", false},
};

TEST(CharacterDocument, BadInputTable) {
  for (const BadCase& b : kBad) {
    SCOPED_TRACE(b.name);
    const Parsed p = parse(b.text);
    EXPECT_EQ(p.ok, b.parses);
    ASSERT_TRUE(p.d.has_errors()) << all(p.d);
    const Diagnostic& d = *std::find_if(p.d.entries().begin(), p.d.entries().end(),
                                        [](const Diagnostic& x) { return x.severity == Severity::kError; });
    EXPECT_EQ(d.code, b.code) << all(p.d);
    const SourceLoc want = find_loc(b.text, b.at);
    EXPECT_EQ(d.line, want.line) << all(p.d);
    EXPECT_EQ(d.column, want.column) << all(p.d);
    EXPECT_EQ(d.file, "c.json");
  }
}

TEST(CharacterDocument, TheRestIsStillUsed) {
  const Parsed p = parse(
      "{\"asekit_character\": 1, \"model\": \"a\", \"clips\": [{\"name\": \"w\", \"loop\": 3, \"speed\": 2}, 7, {\"name\": \"x\"}]}");
  ASSERT_TRUE(p.ok);
  ASSERT_EQ(p.c.clips.size(), 2u);
  EXPECT_EQ(p.c.clips[0].speed, 2.0);
  EXPECT_TRUE(p.c.clips[0].loop);  // the wrongly typed key keeps its default
  EXPECT_EQ(p.c.clips[1].name, "x");
  EXPECT_EQ(p.d.error_count(), 2u) << all(p.d);
}

TEST(CharacterDocument, HostileNestingAndGarbageNeverCrash) {
  std::string deep = "{\"asekit_character\": 1, \"model\": \"a\", \"x\": ";
  for (int i = 0; i < 100000; ++i) deep += "[";
  for (int i = 0; i < 100000; ++i) deep += "]";
  deep += "}";
  Parsed p = parse(deep);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(p.d.has_errors());
  // Truncations of a valid file: every prefix parses or fails cleanly.
  const std::string full = kFull;
  for (std::size_t n = 0; n < full.size(); n += 7) {
    Parsed q = parse(full.substr(0, n));
    if (!q.ok) {
      EXPECT_TRUE(q.d.has_errors());
    }
  }
  // Escapes in keys map to the pointer nlohmann uses.
  Parsed e = parse("{\"asekit_character\": 1, \"model\": \"a\", \"cl\\u0069ps\": [{\"name\": 1}]}");
  ASSERT_EQ(e.d.entries().size(), 1u) << all(e.d);
  EXPECT_EQ(e.d.entries()[0].column, find_loc("{\"asekit_character\": 1, \"model\": \"a\", \"cl\\u0069ps\": [{\"name\": 1}]}", "1}]").column);
}

}  // namespace
}  // namespace asekit::character
