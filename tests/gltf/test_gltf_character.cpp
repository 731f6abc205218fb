// Character → glTF (asekit_gltf export_character) → Scene (import_gltf): one
// animation per character clip with its name and extras (loop, speed, events
// against the character file's own numbers), attachments and hit volumes as
// child nodes of their bones, masks and transitions in the scene's extras; the
// poses read back equal ClipSet::sample clip by clip within docs/gltf.md's
// round-trip tolerance, and so do their extras (events); the Khronos validator reports no error and no warning.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "asekit/anim/clip_set.h"
#include "asekit/anim/pose.h"
#include "asekit/character/loaded.h"
#include "asekit/core/file.h"
#include "asekit/gltf/export_character.h"
#include "asekit/import/import_gltf.h"
#include "character/character_test_util.h"
#include "models.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace asekit;
using Json = nlohmann::json;

namespace {

constexpr float kMatrixTol = 2e-3f;  // docs/gltf.md "Animation" (translations relative to max(1, extent))
constexpr double kTimeTol = 1e-6;    // seconds: float accessors / extras of clip times

const std::string kTinyDir = test::corpus("directx-sdk/Media/Tiny");
const std::string kAnimDir = test::corpus("directx-sdk/Direct3D/MultiAnimation");
const std::string kPistolDir = test::corpus("blitz3d/zenith/scare/models/pistol");

class CharacterExport : public character::test_util::TempDirTest {};

bool load(const std::string& path, const std::vector<std::string>& dirs, character::LoadedCharacter& c) {
  character::LoadOptions o;
  o.axes = Axes::kGL;
  o.search_dirs = dirs;
  Diagnostics d;
  const bool ok = character::load_character(path, o, c, d);
  EXPECT_FALSE(d.has_errors()) << (d.entries().empty() ? "" : format(d.entries()[0]));
  return ok;
}

Json glb_json(const std::string& glb) {
  std::uint32_t n = 0;
  if (glb.size() < 20) return Json();
  std::memcpy(&n, glb.data() + 12, 4);
  return Json::parse(glb.substr(20, n), nullptr, false);
}

Json validate(const std::string& file) {
  const std::string cmd = "NODE_PATH='" + std::string(ASEKIT_NODE_MODULES) + "' node '" +
                          test::source("tests/gltf/validate.mjs") + "' '" + file + "'";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, k);
    pclose(p);
  }
  return Json::parse(out, nullptr, false);
}

float diff(const Mat4& a, const Mat4& b, float extent) {
  float d = 0.f;
  for (int col = 0; col < 4; ++col)
    for (int r = 0; r < 3; ++r) d = std::max(d, std::abs(a[col][r] - b[col][r]) / (col == 3 ? extent : 1.f));
  return d;
}

std::vector<Mat4> worlds_at(const Scene& s, const Clip* clip, double t) {
  const auto b = anim::PoseBindings::build(s, clip);
  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  anim::PoseJob job{&s, clip, &b, t, {}, locals, worlds};
  EXPECT_TRUE(job.Run());
  return worlds;
}

// Clip `ci` read back: loop, speed and each event (name, bone, data, clip
// time) equal the character's, event by event in the order of ClipView's ids.
void check_clip_data(const character::LoadedCharacter& c, std::size_t ci, const Clip& back) {
  const anim::ClipView& v = c.clips->clips()[ci];
  EXPECT_EQ(back.loop, v.loop) << back.name;
  EXPECT_DOUBLE_EQ(back.speed, v.speed) << back.name;
  ASSERT_EQ(back.events.size(), v.event_times_s.size()) << back.name;
  for (std::size_t id = 0; id < back.events.size(); ++id) {
    const character::Event& e = c.event(ci, static_cast<std::uint32_t>(id));
    const ClipEvent& be = back.events[id];
    EXPECT_EQ(be.name, e.name) << back.name;
    EXPECT_EQ(be.bone, e.bone) << back.name << " / " << e.name;
    EXPECT_EQ(be.data_json.empty() ? Json() : Json::parse(be.data_json), e.data_json.empty() ? Json() : Json::parse(e.data_json));
    EXPECT_NEAR(be.time_s, v.event_times_s[id], kTimeTol) << back.name << " / " << e.name;
  }
}

// Attachment and hit-volume nodes come back marked, the hit volume with its shape.
void check_roles(const character::LoadedCharacter& c, const Scene& back) {
  for (const character::LoadedAttachment& att : c.attachments) {
    const std::int32_t ai = back.find_node(att.name);
    ASSERT_GE(ai, 0) << att.name;
    EXPECT_EQ(back.nodes[static_cast<std::size_t>(ai)].role, NodeRole::kAttachment) << att.name;
  }
  for (const character::LoadedHitVolume& h : c.hit_volumes) {
    const character::HitVolume& hv = c.doc.hit_volumes[h.index];
    const std::int32_t hi = back.find_node(hv.name);
    ASSERT_GE(hi, 0) << hv.name;
    const Node& n = back.nodes[static_cast<std::size_t>(hi)];
    EXPECT_EQ(n.role, NodeRole::kHitVolume) << hv.name;
    const Json shape = Json::parse(n.role_json, nullptr, false);
    EXPECT_EQ(shape["shape"], character::to_string(hv.shape)) << hv.name;
    EXPECT_FLOAT_EQ(shape["radius"].get<float>(), hv.radius) << hv.name;
    // A reader applying the extras' numbers in the node's space puts the volume
    // where asekit poses it (the file's own axes, docs/character.md), at rest.
    std::vector<Mat4> rest;
    for (const Node& mn : c.model->nodes) rest.push_back(mn.world);
    const character::WorldShape want = character::pose_hit_volume(c, h, rest);
    const auto at = [&](const char* key) {
      const Json& v = shape[key];
      return Vec3(n.world * Vec4(v[0].get<float>(), v[1].get<float>(), v[2].get<float>(), 1.f));
    };
    const float tol = 1e-4f * (1.f + glm::length(want.center) + glm::length(want.a) + glm::length(want.b));
    if (hv.shape == character::Shape::kCapsule) {
      EXPECT_LT(glm::length(at("a") - want.a), tol) << hv.name;
      EXPECT_LT(glm::length(at("b") - want.b), tol) << hv.name;
    } else {
      EXPECT_LT(glm::length(at("center") - want.center), tol) << hv.name;
    }
  }
  std::size_t marked = 0;
  for (const Node& n : back.nodes) marked += n.role != NodeRole::kModel ? 1 : 0;
  EXPECT_EQ(marked, c.attachments.size() + c.hit_volumes.size());
}

// Animations: the clips in order, their flags and events from the file.
void check_animation_extras(const character::LoadedCharacter& c, const Json& doc) {
  const anim::ClipSet& set = *c.clips;
  ASSERT_EQ(doc["animations"].size(), c.doc.clips.size());
  for (std::size_t ci = 0; ci < c.doc.clips.size(); ++ci) {
    const character::Clip& cc = c.doc.clips[ci];
    const Json& a = doc["animations"][ci];
    EXPECT_EQ(a["name"], cc.name);
    EXPECT_EQ(a["extras"]["loop"], cc.loop);
    EXPECT_DOUBLE_EQ(a["extras"]["speed"].get<double>(), cc.speed);
    const anim::ClipView& v = set.clips()[ci];
    const double fps = set.sources()[static_cast<std::size_t>(v.source)].scene->time.frames_per_second;
    const double start_frame = cc.start_frame.value_or(v.start_s * fps);
    ASSERT_EQ(a["extras"]["events"].size(), cc.events.size()) << cc.name;
    for (const character::Event& e : cc.events) {
      bool found = false;
      for (const Json& je : a["extras"]["events"])
        if (je["name"] == e.name && std::abs(je["time_s"].get<double>() - (e.frame - start_frame) / fps) < kTimeTol) {
          found = true;
          EXPECT_EQ(je["bone"], e.bone.empty() ? Json() : Json(e.bone));
          EXPECT_EQ(je["data"], e.data_json.empty() ? Json() : Json::parse(e.data_json));
        }
      EXPECT_TRUE(found) << cc.name << " / " << e.name;
    }
  }
}

// Scene extras: masks and transitions as the file has them.
void check_scene_extras(const character::LoadedCharacter& c, const Json& doc) {
  const Json& ch = doc["scenes"][0]["extras"]["asekit_character"];
  ASSERT_EQ(ch["masks"].size(), c.doc.masks.size());
  for (std::size_t i = 0; i < c.doc.masks.size(); ++i) {
    EXPECT_EQ(ch["masks"][i]["name"], c.doc.masks[i].name);
    EXPECT_EQ(ch["masks"][i]["include"], Json(c.doc.masks[i].include));
  }
  ASSERT_EQ(ch["transitions"].size(), c.doc.transitions.size());
  for (std::size_t i = 0; i < c.doc.transitions.size(); ++i)
    EXPECT_DOUBLE_EQ(ch["transitions"][i]["duration_s"].get<double>(), c.doc.transitions[i].duration_s);
}

// Hit volumes: nodes under their bone, the shape in extras.
void check_hit_volume_nodes(const character::LoadedCharacter& c, const Json& doc) {
  for (const character::LoadedHitVolume& h : c.hit_volumes) {
    const character::HitVolume& hv = c.doc.hit_volumes[h.index];
    bool found = false;
    for (std::size_t i = 0; i < doc["nodes"].size(); ++i) {
      const Json& n = doc["nodes"][i];
      if (!n["extras"].contains("asekit_hit_volume") || n["name"] != hv.name) continue;
      found = true;
      EXPECT_EQ(n["extras"]["asekit_hit_volume"]["shape"], character::to_string(hv.shape));
      EXPECT_FLOAT_EQ(n["extras"]["asekit_hit_volume"]["radius"].get<float>(), hv.radius);
      const Json& parent_children = doc["nodes"][static_cast<std::size_t>(h.bone)]["children"];
      EXPECT_NE(std::find(parent_children.begin(), parent_children.end(), Json(i)), parent_children.end());
    }
    EXPECT_TRUE(found) << hv.name;
  }
}

// Read back: every clip by name, its extras and typed data, and the poses at
// 13 times of it equal the character's (bones and attachments).
void check_read_back_poses(const character::LoadedCharacter& c, const Json& doc, const Scene& back,
                           const std::string& glb_path) {
  const anim::ClipSet& set = *c.clips;
  const Bounds bounds = c.model->world_bounds();
  const float extent = std::max(1.f, bounds.empty() ? 0.f : glm::length(bounds.max - bounds.min));
  std::vector<Mat4> locals(set.node_count()), worlds(set.node_count());
  float worst = 0.f;
  int poses = 0;
  for (std::size_t ci = 0; ci < set.clips().size(); ++ci) {
    const Clip* clip = nullptr;
    for (const Clip& bc : back.animation.clips)
      if (bc.name == set.clips()[ci].name) clip = &bc;
    ASSERT_NE(clip, nullptr) << set.clips()[ci].name;
    // The extras (loop, speed, events; checked against the file above) come back.
    Json extras = doc["animations"][ci]["extras"];
    extras.erase("asekit");
    EXPECT_EQ(Json::parse(clip->extras_json, nullptr, false), extras) << clip->name;
    // ... and as typed clip data: the character's own play settings and events.
    check_clip_data(c, ci, *clip);
    const double dur = set.clips()[ci].duration_s();
    EXPECT_NEAR(clip->end_s - clip->start_s, dur, 1e-5) << clip->name;
    for (int k = 0; k <= 12; ++k) {
      const double t = dur * k / 12.0;
      ASSERT_TRUE(set.sample(ci, t, locals, worlds));
      const std::vector<Mat4> got = worlds_at(back, clip, clip->start_s + t);
      for (std::size_t i = 0; i < set.node_count(); ++i) {
        const std::int32_t bi = back.find_node(c.model->nodes[i].name);
        ASSERT_GE(bi, 0) << c.model->nodes[i].name;
        const float e = diff(got[static_cast<std::size_t>(bi)], worlds[i], extent);
        worst = std::max(worst, e);
        EXPECT_LE(e, kMatrixTol) << clip->name << " t=" << t << " " << c.model->nodes[i].name;
        ++poses;
      }
      // Attachments follow bone world × offset; their model's nodes come along.
      for (const character::LoadedAttachment& att : c.attachments) {
        const std::int32_t ai = back.find_node(att.name);
        ASSERT_GE(ai, 0) << att.name;
        EXPECT_LE(diff(got[static_cast<std::size_t>(ai)], character::attachment_world(att, worlds), extent), kMatrixTol);
        for (const Node& an : att.model->nodes) {
          const std::int32_t ni = back.find_node(an.name);
          ASSERT_GE(ni, 0) << an.name;
          if (an.mesh >= 0) {
            EXPECT_GE(back.nodes[static_cast<std::size_t>(ni)].mesh, 0) << an.name;
          }
        }
      }
    }
  }
  std::printf("%s: %d poses, worst world error %.2g (relative to extent)\n", glb_path.c_str(), poses, worst);
}

// A ClipSet of the read-back model plays the same events: ids are positions
// in Clip::events, in the character's order of time.
void check_read_back_clip_set(const character::LoadedCharacter& c, const Scene& back) {
  const anim::ClipSet& set = *c.clips;
  const auto back_set = anim::ClipSet::from_scene(std::make_shared<const Scene>(back));
  for (std::size_t ci = 0; ci < set.clips().size(); ++ci) {
    const std::int32_t bi = back_set->find_clip(set.clips()[ci].name);
    ASSERT_GE(bi, 0);
    const anim::ClipView& bv = back_set->clips()[static_cast<std::size_t>(bi)];
    EXPECT_EQ(bv.loop, set.clips()[ci].loop);
    EXPECT_DOUBLE_EQ(bv.speed, set.clips()[ci].speed);
    ASSERT_EQ(bv.event_times_s.size(), set.clips()[ci].event_times_s.size());
    for (std::size_t k = 0; k < bv.event_times_s.size(); ++k)
      EXPECT_NEAR(bv.event_times_s[k], set.clips()[ci].event_times_s[k], kTimeTol);
  }
}

void check_validator_clean(const std::string& glb_path) {
  if (!fs::exists(fs::path(ASEKIT_NODE_MODULES) / "gltf-validator")) ASEKIT_SKIP_UNLESS_CI("gltf-validator not installed");
  const Json report = validate(glb_path);
  ASSERT_TRUE(report.is_array() && report.size() == 1) << "validator did not run";
  EXPECT_EQ(report[0]["numErrors"].get<int>(), 0) << report.dump(1);
  EXPECT_EQ(report[0]["numWarnings"].get<int>(), 0) << report.dump(1);
}

// The whole check: export, extras against the file's numbers, poses back.
void check_character(const character::LoadedCharacter& c, const std::string& glb_path) {
  gltf::ExportOptions opt;
  opt.read_file = test::read_whole;
  const gltf::ExportResult r = gltf::export_character(c, opt);
  ASSERT_TRUE(r.ok) << test::diagnostics_text(r.diagnostics);
  EXPECT_TRUE(r.diagnostics.entries().empty()) << "export diagnostics: " << test::diagnostics_text(r.diagnostics);
  std::string err;
  ASSERT_TRUE(write_file_atomic(glb_path, r.files[0].bytes, &err)) << err;
  const Json doc = glb_json(r.files[0].bytes);
  ASSERT_TRUE(doc.is_object());
  check_animation_extras(c, doc);
  check_scene_extras(c, doc);
  check_hit_volume_nodes(c, doc);

  ImportOptions io;
  io.axes = Axes::kGL;
  Diagnostics d;
  const Scene back = import_gltf(r.files[0].bytes, io, d);
  EXPECT_FALSE(d.has_errors()) << (d.entries().empty() ? "" : format(d.entries()[0]));
  check_read_back_poses(c, doc, back, glb_path);
  check_roles(c, back);
  // Masks and transitions come back as the scene's extras text.
  EXPECT_EQ(Json::parse(back.extras_json, nullptr, false)["asekit_character"],
            doc["scenes"][0]["extras"]["asekit_character"]);
  check_read_back_clip_set(c, back);
  check_validator_clean(glb_path);
}

// What export_character refuses (asekit/gltf/export_character.h "Errors"):
// one error diagnostic with its code each, no files.
TEST(CharacterExportErrors, NoModelAndAttachmentInOtherAxes) {
  character::LoadedCharacter c;
  gltf::ExportResult r = gltf::export_character(c, {});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.files.empty());
  ASSERT_EQ(r.diagnostics.entries().size(), 1u);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.character");
  EXPECT_EQ(r.diagnostics.entries()[0].severity, Severity::kError);

  auto model = std::make_shared<Scene>();
  model->axes = Axes::kGL;
  c.model = model;
  c.clips = anim::ClipSet::from_scene(model);
  auto other = std::make_shared<Scene>();
  other->axes = Axes::kMax;
  character::LoadedAttachment att;
  att.name = "gun";
  att.model = other;
  c.attachments.push_back(att);
  r = gltf::export_character(c, {});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.files.empty());
  ASSERT_EQ(r.diagnostics.entries().size(), 1u);
  EXPECT_EQ(r.diagnostics.entries()[0].code, "gltf.axes");
  EXPECT_EQ(r.diagnostics.entries()[0].severity, Severity::kError);
  EXPECT_NE(r.diagnostics.entries()[0].message.find("gun"), std::string::npos);

  c.attachments.clear();  // the model alone exports
  r = gltf::export_character(c, {});
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.diagnostics.error_count(), 0u);
}

TEST_F(CharacterExport, DeskLampSample) {
  character::LoadedCharacter c;
  ASSERT_TRUE(load(test::source("samples/desk_lamp.character.json"), {}, c));
  ASSERT_EQ(c.attachments.size(), 1u);
  ASSERT_EQ(c.hit_volumes.size(), 2u);
  check_character(c, (dir_ / "lamp.glb").string());
}

// Clips from another file (tiny_4anim.x on tiny.x), a pistol in the hand.
TEST_F(CharacterExport, TinyWithClipsFromAnotherFile) {
  if (!fs::exists(kTinyDir + "/tiny.x") || !fs::exists(kAnimDir + "/tiny_4anim.x"))
    ASEKIT_SKIP_UNLESS_CI("corpus file missing");
  const std::string path = write("tiny.character.json", R"({"asekit_character": 1, "name": "Tiny", "model": "tiny.x",
  "animation_sources": [{"file": "tiny_4anim.x", "prefix": "4anim/"}],
  "root_bone": "Bip01",
  "clips": [
    {"name": "walk", "source": "4anim/Walk", "start_frame": 5, "end_frame": 25,
     "events": [{"frame": 7, "name": "footstep", "bone": "Bip01_L_Foot", "data": {"side": "left"}},
                {"frame": 25, "name": "end"}]},
    {"name": "jog", "source": "4anim/Jog", "start_frame": 10, "end_frame": 60, "loop": false, "speed": 1.5,
     "root_motion": "in_place"}],
  "masks": [{"name": "upper", "include": ["Bip01_Spine1"], "exclude": ["Bip01_L_Clavicle"]}],
  "transitions": [{"from": "walk", "to": "jog", "duration_s": 0.3}],
  "attachments": [{"name": "pistol", "model": "pistol.x", "bone": "Bip01_R_Hand",
                   "translation": [3, -2, 1], "rotation_deg": [90, 30, -45], "scale": 2.5}],
  "hit_volumes": [{"name": "head", "bone": "Bip01_Head", "shape": "capsule", "a": [0, 0, 0], "b": [0, 10, 0], "radius": 8},
                  {"name": "chest", "bone": "Bip01_Spine2", "shape": "sphere", "center": [3, -4, 12], "radius": 20}]})");
  character::LoadedCharacter c;
  ASSERT_TRUE(load(path, {kTinyDir, kAnimDir, kPistolDir}, c));
  ASSERT_EQ(c.clips->clips().size(), 2u);
  ASSERT_EQ(c.attachments.size(), 1u);
  check_character(c, (dir_ / "tiny.glb").string());
}

}  // namespace
