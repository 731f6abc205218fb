// asekit/import/import_gltf.h — glTF 2.0 (.gltf + buffers, or .glb) → Scene.
//
// The bytes are read by gltf::Reader (asekit/gltf/reader.h) into a
// gltf::Document (the JSON plus its buffers, every view and accessor checked);
// this importer maps that document to the Scene and is the only code that
// knows both. It reads
// any valid glTF 2.0 file, and reads asekit's own exports back to the Scene
// they came from (docs/gltf.md "Reading glTF").
//
// What it does:
//   - buffers: the GLB BIN chunk, data: URIs (base64), or files next to the
//     model (relative URIs only, percent-decoded, never outside the model's
//     folder — the containment check of asekit/core/path.h); every accessor and
//     bufferView is checked against the bytes present before it is read
//     (offset, stride, count · element size, sparse indices); a bad one is an
//     error at its JSON path and the primitive / channel using it is dropped;
//     everything decoded (accessors, vertices, snapshots, resampled keys,
//     image copies) shares a budget of 64 MiB + 32 × the bytes of the file
//     and its buffers ("gltf.budget": the rest is dropped), so repeated
//     references cannot blow memory up; JSON nested deeper than 512 levels is
//     refused before parsing ("gltf.json-depth");
//   - nodes in glTF order (names kept; unnamed → "node<i>"), hierarchy from
//     `children` (a node with two parents or a cycle: error, the later link
//     dropped), Node::local from TRS or `matrix`, Node::world composed;
//     Node::kind from extras.asekit.kind when present, else mesh / shape /
//     camera / light by content, bone (a skin joint), helper;
//   - meshes: one Mesh per (glTF mesh, skin, rewound) combination — a mesh
//     under a negative-determinant node is rewound, since glTF flips the
//     front face there and asekit keeps world-space outward winding — one
//     Submesh per triangle primitive in file order (TRIANGLES,
//     TRIANGLE_STRIP, TRIANGLE_FAN; POINTS dropped with a warning; LINES /
//     LINE_STRIP / LINE_LOOP become a Shape on the node), POSITION, NORMAL
//     (when absent: flat normals, every corner its own vertex, as glTF
//     requires), TEXCOORD_0..7, COLOR_0 (vec3 → alpha 1), JOINTS_n /
//     WEIGHTS_n (normalised integer types decoded as the spec says),
//     non-indexed primitives indexed 0..n-1; primitives with the same
//     attribute accessors share their render vertices (as asekit writes);
//   - morph targets with a weights channel → Mesh::snapshots at each key time
//     of the first such channel (exact for LINEAR weights; CUBICSPLINE at the
//     resampled times); other morph targets → the base mesh with the mesh's
//     default weights applied, with a warning;
//   - materials: baseColorFactor → diffuse + opacity, baseColorTexture →
//     MapKind::kDiffuse map (KHR_texture_transform offset → offset, scale → tiling,
//     rotation → angle: the renderer's uv · tiling + offset is the KHR
//     transform when the rotation is 0),
//     emissive → emissive, doubleSided → two_sided, roughness → shine
//     (= 1 − roughness), KHR_materials_specular → specular / shine_strength;
//     normalTexture → MapKind::kBump, emissiveTexture → kSelfIllum maps;
//     a primitive without material → Submesh::material kNone;
//   - images: bufferView / data: URI images → TextureMap::embedded (+ mime,
//     path "embedded:<image index>"); URI images through resolve_texture();
//   - skins → Skin (joints, offsets = inverseBindMatrices, 4 influences
//     renormalised as Skin documents); the mesh node's transform is ignored, as
//     glTF says and asekit's Skin rule does;
//   - cameras (perspective; orthographic read as perspective with a warning)
//     and KHR_lights_punctual lights; asekit's own "camera" / "light" helper
//     children (extras.asekit.role) are folded back into their parent; a
//     camera / light on any other node gets a child node "<name>.view" turned
//     +90° about X, because asekit's camera nodes look down local −Y (GL) and
//     glTF's down −Z; KHR_animation_pointer channels on yfov, light colour,
//     intensity and cone angles → Clip::settings;
//     asekit's "skinned_mesh" / "rest_joint" helper nodes are folded away;
//   - animations → one Clip each (name; times from extras.asekit.start_s when
//     present so the timeline comes back, else from 0); LINEAR → Interp::kLinear,
//     STEP → kStep, CUBICSPLINE → kLinear keys at 8 sub-steps per key
//     interval (exact at the keys and at the interval midpoints); tracks
//     are stored in the Max convention, as for every format (scene.h "Axes"),
//     by to_max_* of asekit/core/axes.h;
//   - a character export's extras (docs/gltf.md "Characters"): each
//     animation's loop / speed / events → Clip::loop, speed, events (and the
//     whole as Clip::extras_json); nodes with extras.asekit_attachment /
//     asekit_hit_volume → Node::role (+ role_json); the scene's extras →
//     Scene::extras_json; a malformed entry is dropped ("gltf.clip-extras");
//   - TimeInfo from asset.extras.asekit when present, else 30 fps and the
//     animations' length.
// The result is in ImportOptions::axes (kGL is glTF's own and needs no change),
// its animation tracks in Max (scene.h "Axes").
// Errors are diagnostics ("gltf.*" codes): JSON syntax errors carry the
// file:line:column of the byte (.gltf) or its file byte offset (.glb, as GLB
// header / chunk errors do); semantic ones name the JSON path
// ("/meshes/0/primitives/1/attributes/POSITION: ..."). What can be kept is.
// Thread safety: reentrant.
#pragma once

#include <string_view>

#include "asekit/core/diagnostics.h"
#include "asekit/import/options.h"
#include "asekit/scene/scene.h"

namespace asekit {

// True when `bytes` is a GLB ("glTF" magic) or looks like a glTF JSON object:
// after an optional BOM and whitespace a '{', and the key "asset" somewhere
// (a cheap check: the JSON is not parsed).
bool looks_like_gltf(std::string_view bytes);

// `bytes` is the whole .gltf or .glb; ImportOptions::model_path locates
// external buffers and images (empty: external buffers are not read, with a
// warning "gltf.external"). Never throws.
Scene import_gltf(std::string_view bytes, const ImportOptions& options, Diagnostics& diags);

}  // namespace asekit
