// asekit/import/load.h — reading a model file of any supported format.
//
// load_model_file() maps the file once, detects the format by CONTENT (never by
// extension, docs/cli.md), parses it and imports it into a Scene. It returns
// false — with an error diagnostic "scene.open" or "scene.format" — only when
// the file cannot be read (a FIFO, device or socket is refused: "scene.open")
// or is not a model asekit knows, or — "scene.truncated" — when the file shrank
// while it was read (the Scene then holds what was imported); parse and import
// errors do not make it fail: what could be kept is returned with diagnostics.
// load_ase_file() / load_x_file() / load_gltf_file() (import_ase.h, import_x.h,
// here) are the same with the format fixed: they fail on a file of another format.
// Thread safety: reentrant.
#pragma once

#include <string>
#include <string_view>

#include "asekit/core/diagnostics.h"
#include "asekit/import/options.h"
#include "asekit/scene/scene.h"

namespace asekit {

enum class ModelFormat : std::uint8_t { kUnknown, kAse, kX, kGltf };
const char* to_string(ModelFormat f);  // "unknown", "ase", "x", "gltf"

// By content: an X header ("xof 03.."), ASE text (asekit/ase/parser.h
// looks_like_ase), else glTF (asekit/import/import_gltf.h looks_like_gltf: GLB
// magic, or a JSON object naming "asset").
ModelFormat detect_model_format(std::string_view bytes);

// The convention a format's data is in: Max (ASE), Direct3D (X) or GL (glTF:
// right-handed, Y up). The CLI's default output convention is the file's own
// (docs/cli.md).
Axes native_axes(ModelFormat f);

// `expect` = kUnknown accepts any format; otherwise a file of another format is
// refused. `detected` (optional) receives the format found.
bool load_model_file(const std::string& path, const ImportOptions& options, Scene& out, Diagnostics& diags,
                     ModelFormat expect = ModelFormat::kUnknown, ModelFormat* detected = nullptr);

// load_model_file() with the format fixed to glTF (.gltf or .glb); external
// buffers and images are read next to `path`.
bool load_gltf_file(const std::string& path, const ImportOptions& options, Scene& out, Diagnostics& diags);

}  // namespace asekit
