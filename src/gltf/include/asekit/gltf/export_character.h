// asekit/gltf/export_character.h — a loaded character → glTF 2.0 (docs/gltf.md "Characters").
//
//   character::LoadedCharacter c;   // loaded with LoadOptions::axes = Axes::kGL
//   gltf::ExportResult r = gltf::export_character(c, opt);   // as export_gltf
//
// What is written, on top of export_gltf's mapping of the model:
//   - one animation per character clip, in the file's order, named as the clip,
//     starting at 0 and lasting the clip's duration: ClipSet::sample_local baked
//     at the clip's source key times inside its range, its frames (source fps)
//     and both ends, so linear keys stay exact; root motion as the clip asks.
//     extras: {"loop", "speed", "events": [{"time_s" (clip time), "name",
//     "bone" (null: none), "data" (null: none)}]};
//   - each attachment: a node "NAME" under its bone's node with the offset as
//     TRS, extras.asekit_attachment {"name"}; under it the attached
//     model's nodes, meshes (skins included), materials and textures (its
//     cameras and lights are left out; its own clips are not exported);
//   - each hit volume: a node "NAME" under its bone's node (identity local),
//     extras.asekit_hit_volume {"name", "shape", "center", "radius",
//     "half_extents", "rotation_deg", "a", "b"} in the bone's space;
//   - the scene's extras: {"asekit_character": {"name", "masks": [{"name",
//     "include", "exclude"}], "transitions": [{"from", "to", "duration_s"}]}}.
// `opt`'s node_extras / animation_extras / scene_extras are replaced.
// Precondition: the character's model (and attachments) in Axes::kGL; other
// axes are refused (ok = false), as export_gltf does.
// Errors: never throws; diagnostics as export_gltf's, and the errors (ok =
// false, no files) "gltf.character" (no model or clips loaded) and "gltf.axes"
// (an attachment in other axes than the model's).
// Thread safety: reentrant; the character is only read.
#pragma once

#include "asekit/character/loaded.h"
#include "asekit/gltf/export.h"

namespace asekit::gltf {

ExportResult export_character(const character::LoadedCharacter& c, const ExportOptions& opt);

// The Scene export_character writes: the model with one baked Clip per
// character clip (start 0) and the attachment and hit-volume nodes appended
// after the model's nodes. Exposed for tests.
Scene character_scene(const character::LoadedCharacter& c);

}  // namespace asekit::gltf
