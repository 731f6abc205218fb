// Edit commands and the undo history (asekit/character/edit.h): every command
// applied, undone and redone on a document full of keys asekit does not know.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "asekit/character/edit.h"
#include "asekit/core/file.h"

namespace asekit::character {
namespace {

using Json = nlohmann::ordered_json;

// Every list holds an element with an unknown key; key order differs from the contract's.
const char* kDoc = R"({
  "asekit_character": 1,
  "model": "tiny.x",
  "x_top": {"keep": [1, 2]},
  "clips": [
    {"source": "Walk", "name": "walk", "start_frame": 0, "end_frame": 30, "loop": true, "x_clip": 7,
     "events": [{"name": "step", "frame": 7, "bone": "Foot", "data": {"side": "left"}, "x_ev": true}]},
    {"name": "wave", "start_frame": 0, "end_frame": 90, "loop": false, "speed": 2}
  ],
  "masks": [{"name": "upper", "include": ["Spine"], "exclude": [], "x_mask": null}],
  "transitions": [{"from": "walk", "to": "wave", "duration_s": 0.5, "x_tr": "t"},
                  {"from": "wave", "to": "walk", "duration_s": 0.25}],
  "attachments": [{"name": "gun", "bone": "Hand", "model": "pistol.x", "translation": [1, 2, 3],
                   "rotation_deg": [0, 90, 0], "scale": 1, "x_att": 1}],
  "hit_volumes": [{"name": "head", "bone": "Head", "shape": "sphere", "center": [0, 0, 0], "radius": 8, "x_hv": 2}]
}
)";

Character parsed(const char* text = kDoc) {
  Character c;
  Diagnostics d("c.json");
  EXPECT_TRUE(parse_character(text, c, d));
  EXPECT_FALSE(d.has_errors());
  return c;
}

// Applies `cmd`, checks undo gives the first bytes and the first document and
// redo the applied ones; returns the applied JSON, parsed.
Json exercise(Character& c, const std::optional<Command>& cmd) {
  EXPECT_TRUE(cmd.has_value());
  if (!cmd) return Json();
  const Character first = c;
  const std::string before = to_json(c);
  EditHistory h;
  h.push(c, *cmd);
  const std::string after = to_json(c);
  EXPECT_NE(after, before) << "the command changed nothing: " << cmd->label;
  EXPECT_TRUE(h.dirty());
  EXPECT_TRUE(h.undo(c));
  EXPECT_EQ(to_json(c), before) << cmd->label;
  EXPECT_TRUE(c == first) << cmd->label;
  EXPECT_FALSE(h.dirty());
  EXPECT_TRUE(h.redo(c));
  EXPECT_EQ(to_json(c), after) << cmd->label;
  const Json j = Json::parse(after);
  // Unknown keys survive every edit (unless the element holding them was deleted).
  if (!first.kept.unknown.empty()) {
    EXPECT_EQ(j["x_top"], Json::parse(R"({"keep": [1, 2]})"));
  }
  return j;
}

TEST(CharacterEdit, AddClip) {
  Character c = parsed();
  Clip k;
  k.name = "run";
  k.source = "Run";
  k.start_frame = 3;
  k.end_frame = 12.5;
  const Json j = exercise(c, add_clip(c, k));
  ASSERT_EQ(j["clips"].size(), 3u);
  EXPECT_EQ(j["clips"][2], Json::parse(R"({"name": "run", "source": "Run", "start_frame": 3, "end_frame": 12.5, "loop": true})"));
  EXPECT_FALSE(add_clip(c, k)) << "a used name";
  k.name.clear();
  EXPECT_FALSE(add_clip(c, k)) << "no name";
}

TEST(CharacterEdit, RenameClipRenamesItsTransitions) {
  Character c = parsed();
  const Json j = exercise(c, rename_clip(c, 0, "stroll"));
  EXPECT_EQ(j["clips"][0]["name"], "stroll");
  EXPECT_EQ(j["clips"][0]["x_clip"], 7);
  EXPECT_EQ(j["transitions"][0]["from"], "stroll");
  EXPECT_EQ(j["transitions"][1]["to"], "stroll");
  EXPECT_EQ(j["transitions"][0]["x_tr"], "t");
  EXPECT_FALSE(rename_clip(c, 0, "wave")) << "a used name";
  EXPECT_FALSE(rename_clip(c, 9, "x")) << "no such clip";
}

TEST(CharacterEdit, DeleteClipDeletesItsTransitions) {
  Character c = parsed();
  const Json j = exercise(c, delete_clip(c, 1));
  ASSERT_EQ(j["clips"].size(), 1u);
  EXPECT_EQ(j["clips"][0]["name"], "walk");
  // The file had the key: it stays, empty (save keeps the file's keys).
  EXPECT_EQ(j["transitions"], Json::array()) << "both transitions named wave";
  Diagnostics d("c.json");
  validate(c, d);
  EXPECT_FALSE(d.has_errors());
  EXPECT_FALSE(delete_clip(c, 5));
}

TEST(CharacterEdit, SplitClipAtAFrame) {
  Character c = parsed();
  EXPECT_FALSE(split_clip(c, 0, 0, "b", 0, 100)) << "at the start";
  EXPECT_FALSE(split_clip(c, 0, 30, "b", 0, 100)) << "at the end";
  EXPECT_FALSE(split_clip(c, 0, 10, "wave", 0, 100)) << "a used name";
  const Json j = exercise(c, split_clip(c, 0, 7, "walk_b", 0, 100));
  ASSERT_EQ(j["clips"].size(), 3u);
  EXPECT_EQ(j["clips"][0]["end_frame"], 7);
  EXPECT_EQ(j["clips"][0]["x_clip"], 7);
  EXPECT_EQ(j["clips"][0]["events"], Json::array()) << "the event at the split frame goes to the second part";
  EXPECT_EQ(j["clips"][1]["name"], "walk_b");
  EXPECT_EQ(j["clips"][1]["source"], "Walk");
  EXPECT_EQ(j["clips"][1]["start_frame"], 7);
  EXPECT_EQ(j["clips"][1]["end_frame"], 30);
  EXPECT_EQ(j["clips"][1]["events"][0]["name"], "step");
  EXPECT_EQ(j["clips"][2]["name"], "wave");
}

TEST(CharacterEdit, SplitAClipWithoutFramesUsesTheResolvedRange) {
  Character c = parsed(R"({"asekit_character": 1, "model": "m.x", "clips": [{"name": "all"}]})");
  const Json j = exercise(c, split_clip(c, 0, 40, "second", 0, 100));
  EXPECT_EQ(j["clips"][0]["end_frame"], 40);
  EXPECT_FALSE(j["clips"][0].contains("start_frame"));
  EXPECT_EQ(j["clips"][1]["start_frame"], 40);
  EXPECT_FALSE(j["clips"][1].contains("end_frame"));
}

TEST(CharacterEdit, ClipSettings) {
  Character c = parsed();
  EXPECT_EQ(exercise(c, set_clip_loop(c, 0, false))["clips"][0]["loop"], false);
  EXPECT_EQ(exercise(c, set_clip_speed(c, 0, 0.5))["clips"][0]["speed"], 0.5);
  EXPECT_EQ(exercise(c, set_clip_root_motion(c, 0, RootMotion::kInPlace))["clips"][0]["root_motion"], "in_place");
  EXPECT_EQ(exercise(c, set_clip_source(c, 0, "4anim/Jog"))["clips"][0]["source"], "4anim/Jog");
  Json j = exercise(c, set_clip_range(c, 0, 2.5, 20));
  EXPECT_EQ(j["clips"][0]["start_frame"], 2.5);
  EXPECT_EQ(j["clips"][0]["end_frame"], 20);
  j = exercise(c, set_clip_range(c, 1, std::nullopt, std::nullopt));
  EXPECT_FALSE(j["clips"][1].contains("start_frame"));
  EXPECT_FALSE(j["clips"][1].contains("end_frame"));
  j = exercise(c, set_clip_source(c, 0, ""));
  EXPECT_FALSE(j["clips"][0].contains("source"));
  EXPECT_FALSE(set_clip_loop(c, 1, false)) << "wave already is one-shot: no step";
  EXPECT_FALSE(set_clip_speed(c, 0, std::nan(""))) << "not finite";
  EXPECT_FALSE(set_clip_speed(c, 4, 1.0)) << "no such clip";
}

TEST(CharacterEdit, Events) {
  Character c = parsed();
  Event e;
  e.frame = 20;
  e.name = "land";
  Json j = exercise(c, add_event(c, 0, e));
  EXPECT_EQ(j["clips"][0]["events"][1], Json::parse(R"({"frame": 20, "name": "land"})"));
  j = exercise(c, move_event(c, 0, 0, 9.5));
  EXPECT_EQ(j["clips"][0]["events"][0]["frame"], 9.5);
  EXPECT_EQ(j["clips"][0]["events"][0]["x_ev"], true);
  EXPECT_EQ(exercise(c, set_event_name(c, 0, 0, "stomp"))["clips"][0]["events"][0]["name"], "stomp");
  EXPECT_EQ(exercise(c, set_event_bone(c, 0, 0, "Toe"))["clips"][0]["events"][0]["bone"], "Toe");
  j = exercise(c, set_event_bone(c, 0, 0, ""));
  EXPECT_FALSE(j["clips"][0]["events"][0].contains("bone"));
  j = exercise(c, set_event_data(c, 0, 0, R"({ "side" : "right", "n": [1, 2] })"));
  EXPECT_EQ(j["clips"][0]["events"][0]["data"], Json::parse(R"({"side": "right", "n": [1, 2]})"));
  j = exercise(c, set_event_data(c, 0, 0, ""));
  EXPECT_FALSE(j["clips"][0]["events"][0].contains("data"));
  EXPECT_FALSE(set_event_data(c, 0, 0, "[1, 2]")) << "not an object";
  EXPECT_FALSE(set_event_data(c, 0, 0, "{broken")) << "not JSON";
  j = exercise(c, delete_event(c, 0, 0));
  EXPECT_EQ(j["clips"][0]["events"].size(), 1u);
  EXPECT_EQ(j["clips"][0]["events"][0]["name"], "land");
  EXPECT_FALSE(delete_event(c, 0, 3));
  EXPECT_FALSE(add_event(c, 0, Event{})) << "no name";
}

TEST(CharacterEdit, MaskToggles) {
  Character c = parsed();
  Json j = exercise(c, toggle_mask_node(c, 0, MaskList::kInclude, "Neck"));
  EXPECT_EQ(j["masks"][0]["include"], Json::parse(R"(["Spine", "Neck"])"));
  EXPECT_TRUE(j["masks"][0].contains("x_mask"));
  j = exercise(c, toggle_mask_node(c, 0, MaskList::kInclude, "Spine"));
  EXPECT_EQ(j["masks"][0]["include"], Json::parse(R"(["Neck"])"));
  j = exercise(c, toggle_mask_node(c, 0, MaskList::kExclude, "L_Arm"));
  EXPECT_EQ(j["masks"][0]["exclude"], Json::parse(R"(["L_Arm"])"));
  Mask m;
  m.name = "legs";
  m.include = {"Pelvis"};
  j = exercise(c, add_mask(c, m));
  EXPECT_EQ(j["masks"][1]["name"], "legs");
  EXPECT_FALSE(add_mask(c, parsed().masks[0])) << "a used name";
  j = exercise(c, delete_mask(c, 0));
  ASSERT_EQ(j["masks"].size(), 1u);
  EXPECT_EQ(j["masks"][0]["name"], "legs");
}

TEST(CharacterEdit, Transitions) {
  Character c = parsed();
  Transition t = c.transitions[0];
  t.duration_s = 1.5;
  t.kept = {};
  Json j = exercise(c, set_transition(c, 0, t));
  EXPECT_EQ(j["transitions"][0]["duration_s"], 1.5);
  EXPECT_EQ(j["transitions"][0]["x_tr"], "t") << "the value's own kept keys are ignored";
  t.from = "wave";
  t.to = "wave";
  j = exercise(c, add_transition(c, t));
  EXPECT_EQ(j["transitions"][2], Json::parse(R"({"from": "wave", "to": "wave", "duration_s": 1.5})"));
  j = exercise(c, delete_transition(c, 0));
  ASSERT_EQ(j["transitions"].size(), 2u);
  EXPECT_EQ(j["transitions"][0], Json::parse(R"({"from": "wave", "to": "walk", "duration_s": 0.25})"));
}

TEST(CharacterEdit, Attachments) {
  Character c = parsed();
  Json j = exercise(c, set_attachment_bone(c, 0, "L_Hand"));
  EXPECT_EQ(j["attachments"][0]["bone"], "L_Hand");
  EXPECT_EQ(j["attachments"][0]["x_att"], 1);
  EXPECT_EQ(exercise(c, set_attachment_model(c, 0, "sword.x"))["attachments"][0]["model"], "sword.x");
  j = exercise(c, set_attachment_offset(c, 0, Vec3(0.5f, 0, -1), Vec3(10, 20, 30), 2.f));
  EXPECT_EQ(j["attachments"][0]["translation"], Json::parse("[0.5, 0, -1]"));
  EXPECT_EQ(j["attachments"][0]["rotation_deg"], Json::parse("[10, 20, 30]"));
  EXPECT_EQ(j["attachments"][0]["scale"], 2);
  Attachment a;
  a.name = "hat";
  a.model = "hat.x";
  a.bone = "Head";
  j = exercise(c, add_attachment(c, a));
  EXPECT_EQ(j["attachments"][1], Json::parse(R"({"name": "hat", "model": "hat.x", "bone": "Head",
      "translation": [0, 0, 0], "rotation_deg": [0, 0, 0], "scale": 1})"));
  a.name = "gun";
  EXPECT_FALSE(add_attachment(c, a)) << "a used name";
  j = exercise(c, delete_attachment(c, 0));
  ASSERT_EQ(j["attachments"].size(), 1u);
  EXPECT_EQ(j["attachments"][0]["name"], "hat");
}

TEST(CharacterEdit, HitVolumes) {
  Character c = parsed();
  HitVolume g = c.hit_volumes[0];
  g.center = Vec3(1, 2, 3);
  g.radius = 4.5f;
  Json j = exercise(c, set_hit_volume_geometry(c, 0, g));
  EXPECT_EQ(j["hit_volumes"][0]["center"], Json::parse("[1, 2, 3]"));
  EXPECT_EQ(j["hit_volumes"][0]["radius"], 4.5);
  EXPECT_EQ(exercise(c, set_hit_volume_bone(c, 0, "Neck"))["hit_volumes"][0]["bone"], "Neck");
  // A sphere made a box: the box's keys, not the sphere's radius.
  j = exercise(c, set_hit_volume_shape(c, 0, Shape::kBox));
  const Json& box = j["hit_volumes"][0];
  EXPECT_EQ(box["shape"], "box");
  EXPECT_FALSE(box.contains("radius"));
  EXPECT_TRUE(box.contains("center") && box.contains("half_extents") && box.contains("rotation_deg"));
  EXPECT_EQ(box["x_hv"], 2);
  j = exercise(c, set_hit_volume_shape(c, 0, Shape::kCapsule));
  const Json& cap = j["hit_volumes"][0];
  EXPECT_FALSE(cap.contains("center"));
  EXPECT_TRUE(cap.contains("a") && cap.contains("b") && cap.contains("radius"));
  HitVolume h;
  h.name = "chest";
  h.bone = "Spine";
  h.shape = Shape::kCapsule;
  h.b = Vec3(0, 10, 0);
  h.radius = 3;
  j = exercise(c, add_hit_volume(c, h));
  EXPECT_EQ(j["hit_volumes"][1], Json::parse(R"({"name": "chest", "bone": "Spine", "shape": "capsule",
      "radius": 3, "a": [0, 0, 0], "b": [0, 10, 0]})"));
  j = exercise(c, delete_hit_volume(c, 0));
  ASSERT_EQ(j["hit_volumes"].size(), 1u);
  EXPECT_EQ(j["hit_volumes"][0]["name"], "chest");
}

TEST(CharacterEditHistory, UndoRedoWalkTheStack) {
  Character c = parsed();
  const std::string s0 = to_json(c);
  EditHistory h;
  h.push(c, *set_clip_loop(c, 0, false));
  const std::string s1 = to_json(c);
  h.push(c, *rename_clip(c, 1, "hello"));
  const std::string s2 = to_json(c);
  EXPECT_EQ(h.undo_label(), "rename clip wave to hello");
  ASSERT_TRUE(h.undo(c));
  EXPECT_EQ(to_json(c), s1);
  ASSERT_TRUE(h.undo(c));
  EXPECT_EQ(to_json(c), s0);
  EXPECT_FALSE(h.undo(c));
  ASSERT_TRUE(h.redo(c));
  ASSERT_TRUE(h.redo(c));
  EXPECT_EQ(to_json(c), s2);
  EXPECT_FALSE(h.redo(c));
  // A new edit after an undo drops the redo tail.
  h.undo(c);
  h.push(c, *set_clip_speed(c, 0, 3.0));
  EXPECT_FALSE(h.can_redo());
  EXPECT_EQ(h.size(), 2u);
}

TEST(CharacterEditHistory, CleanMarkerFollowsSaves) {
  Character c = parsed();
  EditHistory h;
  EXPECT_FALSE(h.dirty());
  h.push(c, *set_clip_loop(c, 0, false));
  EXPECT_TRUE(h.dirty());
  h.mark_clean();
  EXPECT_FALSE(h.dirty());
  h.undo(c);
  EXPECT_TRUE(h.dirty()) << "undoing past the save";
  h.redo(c);
  EXPECT_FALSE(h.dirty()) << "back at the saved state";
  h.undo(c);
  h.push(c, *set_clip_speed(c, 0, 3.0));
  EXPECT_TRUE(h.dirty());
  h.undo(c);
  EXPECT_TRUE(h.dirty()) << "the saved state was on the dropped redo tail: it cannot be reached";
}

TEST(CharacterEditHistory, ADragIsOneStep) {
  Character c = parsed();
  const std::string s0 = to_json(c);
  EditHistory h;
  h.begin_coalescing();
  for (double f : {8.0, 9.0, 10.0, 11.5}) h.push(c, *move_event(c, 0, 0, f));
  h.end_coalescing();
  EXPECT_EQ(h.size(), 1u);
  EXPECT_EQ(c.clips[0].events[0].frame, 11.5);
  const std::string moved = to_json(c);
  h.undo(c);
  EXPECT_EQ(to_json(c), s0);
  h.redo(c);
  EXPECT_EQ(to_json(c), moved);
  // Outside a drag, equal keys stay separate steps; different keys never merge.
  h.push(c, *move_event(c, 0, 0, 12));
  h.push(c, *move_event(c, 0, 0, 13));
  h.begin_coalescing();
  h.push(c, *move_event(c, 0, 0, 14));
  h.push(c, *set_attachment_offset(c, 0, Vec3(0.f), Vec3(0.f), 1.f));
  h.end_coalescing();
  EXPECT_EQ(h.size(), 5u);
}

TEST(CharacterEditHistory, ADragAfterASaveMakesItDirty) {
  Character c = parsed();
  EditHistory h;
  h.begin_coalescing();
  h.push(c, *move_event(c, 0, 0, 8));
  h.mark_clean();
  h.push(c, *move_event(c, 0, 0, 9));
  h.end_coalescing();
  EXPECT_TRUE(h.dirty());
  EXPECT_EQ(h.size(), 2u) << "a save closes the merge: the saved state stays reachable";
  h.undo(c);
  EXPECT_FALSE(h.dirty());
}

TEST(CharacterEdit, SaveAndReloadKeepUnknownKeysAfterEdits) {
  Character c = parsed();
  EditHistory h;
  h.push(c, *rename_clip(c, 0, "stroll"));
  h.push(c, *set_attachment_offset(c, 0, Vec3(4, 5, 6), Vec3(0.f), 1.f));
  h.push(c, *toggle_mask_node(c, 0, MaskList::kExclude, "Neck"));
  const auto dir = std::filesystem::temp_directory_path() / "asekit_test_edit";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "edited.character.json").string();
  std::string err;
  ASSERT_TRUE(save_character(path, c, &err)) << err;
  FileBytes bytes;
  ASSERT_TRUE(bytes.open(path, &err)) << err;
  Character back;
  Diagnostics d(path);
  ASSERT_TRUE(parse_character(bytes.view(), back, d));
  const Json j = Json::parse(std::string(bytes.view()));
  EXPECT_EQ(j["x_top"], Json::parse(R"({"keep": [1, 2]})"));
  EXPECT_EQ(j["clips"][0]["x_clip"], 7);
  EXPECT_EQ(j["clips"][0]["events"][0]["x_ev"], true);
  EXPECT_EQ(j["masks"][0]["x_mask"], nullptr);
  EXPECT_EQ(j["transitions"][0]["x_tr"], "t");
  EXPECT_EQ(j["attachments"][0]["x_att"], 1);
  EXPECT_EQ(j["hit_volumes"][0]["x_hv"], 2);
  // Key order as in the file: "source" before "name" in the first clip.
  EXPECT_EQ(j["clips"][0].begin().key(), "source");
  EXPECT_EQ(to_json(back), to_json(c)) << "the reloaded document saves the same bytes";
  EXPECT_EQ(back.clips[0].name, "stroll");
  EXPECT_EQ(back.attachments[0].translation, Vec3(4, 5, 6));
  std::filesystem::remove_all(dir);
}

}  // namespace
// "Save as" into a parent folder: the paths name the same files from there;
// into a sibling folder they would leave it, and nothing changes.
TEST(CharacterEdit, RebasePathsToAnotherFolder) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / "asekit_rebase_test";
  fs::create_directories(root / "chars" / "sub");
  fs::create_directories(root / "other");
  Character c;
  c.model = "models/tiny.x";
  c.animation_sources.push_back({});
  c.animation_sources.back().file = "../sub/anims.x";
  c.attachments.push_back({});
  c.attachments.back().model = "/abs/gun.x";
  Character up = c;
  std::string err;
  ASSERT_TRUE(rebase_paths(up, root / "chars" / "sub", root / "chars", &err)) << err;
  EXPECT_EQ(up.model, "sub/models/tiny.x");
  EXPECT_EQ(up.animation_sources[0].file, "sub/anims.x");
  EXPECT_EQ(up.attachments[0].model, "/abs/gun.x");
  Character same = c;
  ASSERT_TRUE(rebase_paths(same, root / "chars" / "sub", root / "chars" / "sub" / "." , &err));
  EXPECT_EQ(same, c);
  Character away = c;
  EXPECT_FALSE(rebase_paths(away, root / "chars" / "sub", root / "other", &err));
  EXPECT_NE(err.find("models/tiny.x"), std::string::npos) << err;
  EXPECT_EQ(away, c);
}

}  // namespace asekit::character
