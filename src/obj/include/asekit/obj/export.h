// asekit/obj/export.h — Scene → Wavefront OBJ + MTL (a static mesh), bytes out.
//
// Every mesh node becomes an `o` group in WORLD space: the rest pose (Node
// worlds, skinned meshes skinned with them), or the pose of `clip` at `time_s`
// (PoseJob, vertex animation blended, skins applied) when `posed` is set.
// Positions and normals are written in Scene::axes (import with Axes::kGL for
// the usual Y-up OBJ), triangles counter-clockwise (kD3D scenes are rewound),
// UVs with OBJ's bottom-left origin. One `usemtl` per Submesh; materials in
// the .mtl (Kd, Ka, Ks, Ns, d, Ke, illum, map_Kd, map_Ks, map_d, map_bump ...)
// with texture maps copied next to the output under sanitised names: only
// TextureMap::resolved files, read through `read_file`, bytes unchanged.
// Errors: never throws. Problems are diagnostics with codes, as the importers
// report them, in ExportResult::diagnostics (no file position: they are about
// Scene data), each distinct message once:
//   error   "obj.pose"         the pose cannot be evaluated (ok = false, no files);
//   warning "obj.map-kind"     a resolved map whose kind has no MTL key: not exported;
//   warning "obj.texture-read" a resolved texture that read_file cannot read: not exported;
//   warning "obj.skin"         a skin that cannot be applied: the rest mesh is written.
// Thread safety: reentrant.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/scene/scene.h"

namespace asekit::obj {

using ReadFileFn = std::function<bool(const std::string& path, std::string& bytes)>;

struct ExportOptions {
  std::string stem = "model";  // names "<stem>.obj", "<stem>.mtl", "<stem>_<k>_<name>" for maps
  ReadFileFn read_file;        // null: maps are referenced by their resolved path instead of copied
  bool posed = false;
  const Clip* clip = nullptr;  // with posed: the clip (null: rest pose)
  double time_s = 0.0;
};

struct OutputFile {
  std::string name;  // relative to the output folder; files[0] is the .obj
  std::string bytes;
};

struct ExportResult {
  bool ok = false;
  std::vector<OutputFile> files;
  Diagnostics diagnostics;  // codes "obj.*" (above)
};

ExportResult export_obj(const Scene& scene, const ExportOptions& opt);

}  // namespace asekit::obj
