// asekit/gltf/export.h — Scene → glTF 2.0 (.gltf + .bin, or .glb), bytes out.
//
//   gltf::ExportOptions opt;  opt.binary = true;  opt.read_file = my_reader;
//   gltf::ExportResult r = gltf::export_gltf(scene, opt);
//   for (const gltf::OutputFile& f : r.files) write f.bytes to <output dir>/<f.name>
//
// Preconditions: the Scene was imported with Axes::kGL (right-handed, Y up,
// metres are whatever the file used), which is glTF's convention, so nothing is
// converted here; any other Scene::axes is refused (ok = false). Mesh data,
// matrices and UVs are written as the Scene holds them: Scene's glm matrices
// (m[i] = row i of the row-vector matrix) are exactly glTF's column-major
// column-vector matrices.
// What is written (docs/gltf.md has the mapping and its tolerances):
//   - nodes 0..N−1 are Scene::nodes in order (same names, same hierarchy, TRS of
//     Node::local, degenerate axes as zero scale; glTF cannot hold shear at
//     all, so a sheared local becomes its nearest TRS with a warning);
//     extra nodes follow: one per camera / light (glTF looks down −Z, asekit's
//     GL-converted Max nodes look down −Y), one root node per skinned mesh (glTF
//     ignores a skinned mesh node's transform, as asekit does), and a rest joint
//     for skins that need one;
//   - meshes: one primitive per Submesh, POSITION (min/max), NORMAL, TEXCOORD_n,
//     COLOR_0, JOINTS_0 / WEIGHTS_0, smallest index type; mirrored nodes get
//     their triangles rewound (glTF flips the front face itself for a negative
//     determinant); MESH_ANIMATION snapshots → morph targets + a weights channel;
//   - materials (used ones only) as metallic-roughness approximations, plus
//     KHR_materials_specular where the material has a highlight;
//   - textures: only TextureMap::resolved files, read through `read_file`;
//     PNG / JPEG kept as they are, BMP / TGA / PSD / GIF / HDR re-encoded as
//     PNG, anything else (DDS) skipped with a warning;
//   - cameras (perspective, yfov), lights (KHR_lights_punctual);
//   - every Clip → one animation, resampled from asekit's own PoseJob (times in
//     seconds from the clip's start, so each animation starts at 0).
// Errors: never throws. Problems are diagnostics with codes, as the importers
// report them, in ExportResult::diagnostics (no file position: they are about
// Scene data), each distinct message once:
//   error   "gltf.axes"             Scene::axes is not kGL (ok = false, no files);
//   error   "gltf.glb-size"         the .glb would be over max_glb_bytes or 4 GiB − 1
//                                   (ok = false, no files: write .gltf instead);
//   error   "gltf.internal"         an allocation failed (ok = false, no files);
//   warning "gltf.map-kind"         a map other than the material's diffuse one
//                                   (no glTF core equivalent): not exported;
//   warning "gltf.uv-angle"         a map's UVW angle: not exported (the map is);
//   warning "gltf.texture-read"     a resolved texture with no read_file, or one
//                                   read_file cannot read: not exported;
//   warning "gltf.texture-decode"   image bytes that cannot be decoded (DDS, ...),
//                                   embedded or read: not exported;
//   warning "gltf.position"         non-finite vertex positions: written at the origin;
//   warning "gltf.vertex-animation" snapshots of a skinned mesh, or more than 1024:
//                                   no morph targets (the rest mesh is written);
//   warning "gltf.submesh-index"    a submesh with an index past its mesh's vertices:
//                                   that primitive is not written;
//   warning "gltf.shear"            a sheared local that is singular: its nearest TRS
//                                   is written;
//   warning "gltf.shape"            a node with both a mesh and a shape: the shape is
//                                   not exported;
//   warning "gltf.resample-budget"  a clip whose grid would exceed the sample budget
//                                   (sample_rate): a coarser grid;
//   warning "gltf.extras"           extras text that is not a JSON object: dropped;
//   warning "gltf.utf8"             a string that is not UTF-8: its bad bytes are
//                                   written as U+FFFD.
// Thread safety: reentrant; `read_file` is called from the calling thread only.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/scene/scene.h"

namespace asekit::gltf {

// Reads a whole file (a resolved texture). False when it cannot.
using ReadFileFn = std::function<bool(const std::string& path, std::string& bytes)>;

struct ExportOptions {
  bool binary = true;             // .glb (everything embedded) or .gltf + .bin + images
  std::string stem = "model";     // .gltf: names "<stem>.bin" and "<stem>_<k>.<ext>" for images
  ReadFileFn read_file;           // null: textures are not exported ("gltf.texture-read" per texture)
  // Animation resampling: samples per second on top of every key time (0: the
  // scene's frames_per_second). Linear / sampled keys are reproduced exactly;
  // TCB / Bezier curves within the tolerance of docs/gltf.md at the default.
  // The whole export's resampling shares one budget proportional to the input
  // (256 node samples per key, at least 2^20): a clip whose grid would exceed
  // it gets a coarser grid and a warning. Only clips with curves (TCB,
  // Bezier, scale axes) get a grid at all.
  double sample_rate = 0.0;
  std::string generator = "asekit";
  // .glb: a file larger than this (and always than 4 GiB − 1, GLB's 32-bit
  // lengths) is refused ("gltf.glb-size") rather than written with a wrapped header.
  std::size_t max_glb_bytes = 0xFFFFFFFFu;
  // Extra keys for the output, each a JSON object's text whose members are
  // added to that element's `extras` beside asekit's own "asekit" key (a
  // character's data, asekit/gltf/export_character.h). Empty texts and missing
  // entries add nothing; text that is not a JSON object is dropped ("gltf.extras").
  std::vector<std::string> node_extras;       // per Scene::nodes index
  std::vector<std::string> animation_extras;  // per Scene::animation.clips index (else Clip::extras_json)
  std::string scene_extras;                   // the glTF scene's extras
};

struct OutputFile {
  std::string name;   // relative to the output folder; files[0] is the .gltf / .glb itself
  std::string bytes;
};

struct ExportResult {
  bool ok = false;
  std::vector<OutputFile> files;     // main file first, then .bin and images
  Diagnostics diagnostics;           // codes "gltf.*" (above)
};

ExportResult export_gltf(const Scene& scene, const ExportOptions& opt);

// Image bytes as glTF core allows them: PNG / JPEG unchanged (mime set),
// decodable others (BMP, TGA, ...) re-encoded as PNG. False for anything stb
// cannot decode (DDS).
bool to_gltf_image(std::string_view bytes, std::string& out, std::string& mime);

}  // namespace asekit::gltf
