// asekit/character/loaded.h — a character file bound to its models: clips, events,
// masks, attachments and hit volumes ready to play and draw (docs/character.md).
//
//   character::ModelCache cache;                      // optional, shared between characters
//   character::LoadedCharacter c;
//   if (character::load_character("tiny.character.json", {.cache = &cache}, c, diags)) {
//     c.clips->sample(clip, clip_time_s, locals, worlds);     // asekit/anim/clip_set.h
//     Mat4 pistol = character::attachment_world(c.attachments[0], worlds);
//   }
//
// Loading reads the model and every animation source through load_model_file
// (format by content), binds source tracks to model nodes BY NAME
// (anim::ClipSet::map_nodes_by_name) and makes one anim::ClipView per character
// clip, in the file's order: a view of its source clip's range, no key data
// copied. Frames convert to seconds with the SOURCE scene's frames_per_second.
//
// Paths the file names are relative to its folder and must stay inside it or
// one of LoadOptions::search_dirs (the CLI's --texture-dir folders) once
// symlinks are resolved (scene/resolve.h resolve_contained).
//
// Bad input: every problem is a diagnostic "PATH:LINE:COLUMN" into the JSON
// (codes "character.*"), the source files' own diagnostics are appended under
// their paths. What fails is left out and the rest kept: a clip whose source or
// frames are wrong plays the rest pose, an attachment or hit volume on an unknown
// bone is dropped, a source that fails to load contributes no clips. Tracks of
// a source whose nodes the model lacks are reported once per source (warning
// "character.unbound-tracks") and ignored.
//
// Matrices: Scene::axes of the model (LoadOptions::axes), row-vector meaning
// of core/math.h, i.e. world = parent * local in glm terms.
// Thread safety: a LoadedCharacter is immutable after loading and may be
// shared; ModelCache is synchronised.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "asekit/anim/clip_set.h"
#include "asekit/character/character.h"
#include "asekit/core/axes.h"
#include "asekit/scene/reorient.h"
#include "asekit/scene/scene.h"

namespace asekit::character {

// Models loaded once and shared: by canonical path and axes. Diagnostics of a
// load are reported to the caller that loaded it first.
struct LoadOptions;

class ModelCache {
 public:
  // The scene of `canonical_path` as `options` ask (axes, or the file's own with
  // axes_from_format; encoding; ticks per second), loaded on first use with
  // textures resolved next to it and in `options.search_dirs`; one entry per
  // path and options (turned by options.up if set). Null when the file cannot be read or is not a model.
  std::shared_ptr<const Scene> get(const std::string& canonical_path, const LoadOptions& options,
                                   Diagnostics& diags);
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const Scene>> scenes_;
};

struct LoadOptions {
  Axes axes = Axes::kMax;
  bool axes_from_format = false;          // the model file's own convention (as the CLI without --axes)
  std::vector<std::string> search_dirs;   // also allowed for paths the file names, and for textures
  std::string encoding;                   // code page of the models' names (empty: detected, docs/encodings.md)
  double ticks_per_second = 0.0;          // X keys' rate override (0: the file's, docs/x-notes.md)
  ModelCache* cache = nullptr;            // null: one private to this load
  // The content's up axis in each file's own coordinates when it is not the
  // format's (the CLI's --up): the model and the animation sources are turned to
  // stand up (asekit/scene/reorient.h reorient_up), so clips, root motion,
  // attachments and hit volumes follow their bones. Attached models are not
  // turned: their offsets place them. Empty: as stored.
  std::optional<UpAxis> up;
};

struct LoadedAttachment {
  std::string name;
  std::int32_t bone = kNone;       // model node
  Mat4 offset{1.f};                // offset_matrix() of the attachment, in the model's loaded axes
  std::shared_ptr<const Scene> model;               // shared through the ModelCache
  std::shared_ptr<const anim::ClipSet> clips;       // the attached model's own clips
};

// A hit volume in world space (model axes): sphere (center, radius), box
// (center, axes[i] = half extent i along the box's i-th axis) or capsule
// (segment a..b, radius). Radii scale by the largest axis scale of the bone's world.
struct WorldShape {
  Shape shape = Shape::kSphere;
  Vec3 center{0.f};
  std::array<Vec3, 3> axes{};
  Vec3 a{0.f}, b{0.f};
  float radius = 0.f;
};

struct LoadedHitVolume {
  std::size_t index = 0;           // into Character::hit_volumes
  std::int32_t bone = kNone;       // model node
};

struct LoadedCharacter {
  Character doc;
  std::string path;                // the character file as given
  std::string folder;              // its folder (canonical)
  std::shared_ptr<const Scene> model;
  std::shared_ptr<const anim::ClipSet> clips;  // view i = doc.clips[i]
  // Per clip: the doc event index of each event id (ClipView::event_times_s order).
  std::vector<std::vector<std::size_t>> event_ids;
  std::vector<std::vector<std::int32_t>> masks;  // per doc mask: its model nodes, ascending
  std::vector<LoadedAttachment> attachments;     // those whose model and bone bound
  std::vector<LoadedHitVolume> hit_volumes;      // those whose bone bound

  const Event& event(std::size_t clip, std::uint32_t id) const { return doc.clips[clip].events[event_ids[clip][id]]; }
};

// Reads and binds a character file. False (with an error) only when the file
// cannot be read, is not a character, or its model cannot be loaded.
bool load_character(const std::string& path, const LoadOptions& options, LoadedCharacter& out, Diagnostics& diags);

// Binds a document held in memory (e.g. one being edited, asekit/character/edit.h)
// as if it were the file at `path`: the paths it names are relative to that
// file's folder. The same results and failures as load_character() after parsing;
// positions in diagnostics are those of doc.positions (stale after edits).
bool bind_character(Character doc, const std::string& path, const LoadOptions& options, LoadedCharacter& out,
                    Diagnostics& diags);

// scale, then rotation (X, Y, Z Euler degrees, docs/character.md), then translation,
// in whatever axes the components are in (a positive X angle turns +Y toward +Z).
Mat4 offset_matrix(const Vec3& translation, const Vec3& rotation_deg, float scale);

// Offsets and hit volumes are written in the CHARACTER MODEL FILE's own axes
// (Max for ASE, Direct3D for X, GL for glTF: native_axes), whatever axes it was
// loaded in. native_basis is the change of basis B from those axes to
// Scene::axes (a signed permutation, column-vector glm terms: v_loaded = B · v_native);
// LoadedAttachment::offset is B · offset_matrix(...) · B⁻¹, so an attachment poses
// the same for every load axes.
Axes native_axes(const Scene& model);
Mat4 native_basis(const Scene& model);

// The attached model's root: bone world × offset. `worlds`: one per model node.
Mat4 attachment_world(const LoadedAttachment& a, std::span<const Mat4> worlds);

// A hit volume posed with `bone_world`, its values taken in the axes that matrix
// maps from (pass bone world × native_basis for a file's values; the overload below).
WorldShape pose_hit_volume(const HitVolume& h, const Mat4& bone_world);
// Hit volume `h` of `c` (values in the model file's own axes) at the pose `worlds`.
WorldShape pose_hit_volume(const LoadedCharacter& c, const LoadedHitVolume& h, std::span<const Mat4> worlds);

// A wireframe of a world shape as line segments appended to `out`: a box's 12
// edges; a sphere's three great circles (24 segments each) in the world axes'
// planes; a capsule's end circles and four side lines. What the renderer draws.
void hit_volume_lines(const WorldShape& w, std::vector<std::pair<Vec3, Vec3>>& out);

}  // namespace asekit::character
