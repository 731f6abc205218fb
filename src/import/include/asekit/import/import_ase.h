// asekit/import/import_ase.h — ase::Document → Scene.
//
// The only code that knows both the ASE document and the Scene. It never
// modifies the document. What it does (docs/ase-format.md has the facts):
//   - nodes in file order, target cameras/lights get a second "<name>.Target"
//     node; parents resolved by name after reading (unknown parent → root with
//     warning "scene.unknown-parent"; cycles broken with warning "scene.cycle");
//     local = world · inverse(parent world);
//   - meshes into the node's local space (world vertex · inverse(NODE_TM)),
//     normals from the file (object space) or computed from smoothing groups,
//     one render vertex per distinct corner, triangles grouped by material
//     (MTLID modulo the sub-material count), mirrored nodes rewound;
//   - faces with out-of-range vertex indices: error "scene.face-index" at the
//     face, face dropped; out-of-range texture / colour indices: error at the
//     tface, that face's UVs (colours) set to 0 and kept;
//   - materials with texture paths resolved (asekit/import/resolve.h);
//   - every string converted to UTF-8 at the end, from the code page chosen
//     once for the whole file (text_import.h, docs/encodings.md): warning
//     "scene.encoding" for each string with bytes that do not convert;
//   - cameras, lights, helpers, shapes; the animation (asekit/scene/animation.h);
//   - the axis convention applied once, at the end of each conversion, through
//     asekit/core/axes.h: the Scene is in ImportOptions::axes, its animation
//     tracks in Max, the file's own convention (scene.h "Axes").
//
// Decisions (checked against the corpus, see tests/scene/):
//   - Sub-materials: MESH_MTLID m of a face picks a child of its node's
//     MATERIAL_REF. When the SUBMATERIAL numbers are 0..n-1 in file order (every
//     real file seen), the child is m mod n in file order. When the numbering has
//     gaps, Max's rule is followed: slot s = m mod N, N = max(NUMSUBMTLS, highest
//     SUBMATERIAL number + 1, at least 1), and the child written as SUBMATERIAL s
//     is used (a negative number is never selected); an empty slot gives those
//     faces no material (kNone) with one warning "scene.empty-submaterial" per
//     material. A chosen child that is itself
//     multi/sub-object is resolved again with the same m. Faces of one material
//     form one Submesh; submeshes are ordered by Scene::materials index (kNone
//     first), faces keep file order inside a submesh. MATERIAL_REF past the
//     material list: warning "scene.material-ref", no material.
//   - Mirrored nodes (det(NODE_TM) < 0): the exporter has already reversed the
//     corner order, so the file's order faces outward in WORLD space (verified on
//     janctf1support1.ase "Cylinder39"); it is kept. Normals are stored so that
//     the normal matrix (inverse transpose of Node::world) maps them outward:
//     computed normals are the local cross product times sign(det); file normals
//     (object space, used as-is in local space: they agree with the local
//     geometry, verified on MotionCaptureROM.ase) are negated as a whole only if
//     they disagree with that on a mirrored node.
//   - Normals without MESH_NORMALS (or for faces whose normals are unusable):
//     area-weighted face normals averaged over the faces sharing the vertex and
//     at least one smoothing group with the face (not transitively);
//     smoothing 0 = flat.
//   - Bad texture / colour face indices: the face's corners use (0, 0) as the
//     texture coordinate (then converted like any UV) and black as the colour.
//   - Nodes with a singular or non-finite NODE_TM: warning "scene.singular-tm";
//     their inverse keeps only the translation (no NaN in local data).
//   - Cameras: ASE's CAMERA_FOV (first CAMERA_SETTINGS) is Max's horizontal
//     field of view: Camera::fov_x = CAMERA_FOV, fov_y is derived for an aspect
//     ratio of kAseCameraAspect (4:3, Max's default render size 640x480);
//     renderers with another aspect should derive fov_y from fov_x themselves.
//   - Lights: LIGHT_TYPE Omni → kOmni; Target / Free (spots) → kSpot;
//     Directional / TargetDirect / FreeDirect → kDirectional; other → kOmni with
//     warning "scene.light-type". Hotspot / falloff degrees → radians.
//   - MESH_ANIMATION snapshots are brought into local space with the node's bind
//     NODE_TM (the one the base mesh used); normals as for the base mesh.
//   - Texture paths that cannot be found: warning "scene.texture-not-found"
//     once per distinct path; "None" and empty paths are silently unresolved.
// Thread safety: reentrant.
#pragma once

#include <string>
#include <vector>

#include "asekit/ase/document.h"
#include "asekit/core/diagnostics.h"
#include "asekit/import/options.h"
#include "asekit/scene/scene.h"

namespace asekit {

// Aspect ratio (width / height) used to derive Camera::fov_y from CAMERA_FOV.
inline constexpr float kAseCameraAspect = 4.f / 3.f;

Scene import_ase(const ase::Document& doc, const ImportOptions& options, Diagnostics& diags);

// Convenience: read, parse and import a file (asekit/import/load.h has the
// format-detecting version). Returns false (with a diagnostic) when the file
// cannot be read or is not ASE. Parse errors do not make it fail: what could be
// kept is returned.
bool load_ase_file(const std::string& path, const ImportOptions& options, Scene& out,
                   Diagnostics& diags);

}  // namespace asekit
