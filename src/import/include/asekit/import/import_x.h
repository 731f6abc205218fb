// asekit/import/import_x.h — x::Document → Scene.
//
// The only code that knows both the X document and the Scene; it never modifies
// the document. What it does (docs: ../shared/docs/x-format.md):
//   - Axes: X files are Direct3D's convention (left-handed, Y up, row vectors,
//     clockwise front faces, UV origin top left). The file is read as Max
//     convention by the y/z swap (asekit/core/axes.h kD3D is its own inverse),
//     then converted to ImportOptions::axes like ASE. With axes = kD3D the Scene
//     holds the file's numbers exactly (matrices, positions, UVs, winding).
//     Animation tracks are stored in the Max convention (scene.h "Axes"), so
//     the pose job's single conversion gives the same result.
//   - Frames → nodes, one per Frame in file order (Scene::nodes[i] is
//     Document::frames[i]); kind kBone for frames named by any SkinWeights,
//     else kFrame; unnamed frames are called "frame<i>". local =
//     FrameTransformMatrix (identity when absent); world = parent world · local.
//   - Meshes: the first Mesh of a frame attaches to the frame's node; further
//     meshes of that frame, and top-level meshes (and `{ Name }` references
//     from a frame to a top-level mesh, whose Scene mesh is then shared), get a
//     kMesh node of their own (name: the mesh's, else "<frame>.mesh<k>" /
//     "mesh<i>") with identity local under the frame. Top-level meshes that no
//     frame references become root kMesh nodes.
//   - Render vertices: one per distinct (vertex, MeshNormals corner) pair; UVs
//     (MeshTextureCoords, or DeclData TEXCOORD FLOAT2 when absent) and colours
//     (MeshVertexColors; white where a vertex has none) are per vertex. N-gons
//     become fans (0, i, i+1). Faces with fewer than 3 corners or out-of-range
//     indices: error "scene.face-index", face dropped. Normals: MeshNormals
//     where its faces match the mesh's, else (per face) area-weighted vertex
//     normals of the mesh (smooth). No mirrored-node rewinding: the winding is
//     the file's, converted (D3D draws X meshes as written).
//   - Materials: Document::materials (top level / frame level) first, then the
//     inline materials of each mesh's list in file order; references `{ Name }`
//     resolve to a named material (exact, then ASCII case-insensitive), else
//     warning "scene.material-ref" and no material. faceColor → diffuse +
//     opacity (alpha); ambient = diffuse (X has none; as D3DX samples do);
//     power → shine = clamp(power / 100, 0, 1) (the glossiness scale of ASE's
//     MATERIAL_SHINE), shine_strength = 1 when power > 0 and specular is not
//     black; specular; emissive → Material::emissive. TextureFilename → a
//     "diffuse" TextureMap resolved with asekit/import/resolve.h (warning
//     "scene.texture-not-found" once per path). Face material indexes: a list
//     shorter than the faces repeats its last entry (one entry = whole mesh);
//     out of range → error "scene.material-index", no material.
//   - Skins (Scene::skins, see scene.h Skin): bones by frame name (exact, then
//     case-insensitive; unknown → warning "scene.unknown-bone", that SkinWeights
//     ignored, as in anim_test.x); vertex indices out of range → error "scene.skin-index", that
//     influence dropped; the reduction to 4 influences is documented in scene.h.
//   - Animation: each AnimationSet → a Clip named as the set, or "clip<N>" (N =
//     the set's 0-based position in the file) when unnamed. Times = tick /
//     AnimTicksPerSecond (4800 when absent, as D3DX plays). Keys: type 0
//     quaternion (w, x, y, z), type 1 scale, 2 position, 3/4 matrices decomposed
//     by a polar decomposition into S/R/T keys plus scale-axis keys where they
//     carry shear (exact; warning "scene.matrix-key-shear" for a zero scale);
//     interpolation linear / shortest-arc slerp (AnimationOptions spline:
//     warning "scene.spline", linear used). A clip spans the first to the last
//     key time of its tracks. Frames without keys keep FrameTransformMatrix.
//     Animations naming an unknown frame: warning "scene.unknown-frame", skipped.
//   - Scene::time (X has no frame rate): display rate 30 frames per second of
//     ticks_per_frame = round(ticks per second / 30) ticks (≥ 1), with
//     frames_per_second = ticks per second / ticks_per_frame, so that
//     ticks_per_second() is exactly AnimTicksPerSecond (4800 → 30 fps × 160).
// Thread safety: reentrant.
#pragma once

#include <string>

#include "asekit/core/diagnostics.h"
#include "asekit/import/options.h"
#include "asekit/scene/scene.h"
#include "asekit/x/document.h"

namespace asekit {

Scene import_x(const x::Document& doc, const ImportOptions& options, Diagnostics& diags);

// Convenience: read, parse and import a file. Returns false (with a diagnostic)
// when the file cannot be read or is not an X file. Parse errors do not make it
// fail: what could be kept is returned.
bool load_x_file(const std::string& path, const ImportOptions& options, Scene& out, Diagnostics& diags);

}  // namespace asekit
