// ImportOptions: what every importer (ASE, X, glTF) and load_model_file() take.
// Axes: the Scene is built in `axes`, except its animation tracks, which are
// in the Max convention for every format (asekit/scene/scene.h "Axes",
// docs/architecture.md "Axes"); paths the file names are resolved only inside
// the model's folder and `search_paths`.
#pragma once

#include <string>
#include <vector>

#include "asekit/core/axes.h"

namespace asekit {

struct ImportOptions {
  Axes axes = Axes::kMax;
  // load_model_file() only: ignore `axes` and keep the file's own convention
  // (max for ASE, d3d for X, gl for glTF), as the CLI does without --axes.
  bool axes_from_format = false;
  std::string model_path;                 // the file's path, for resolving textures
  std::vector<std::string> search_paths;  // extra folders for textures (never read outside these and the model's folder)
  // The code page of the file's strings (an iconv name, e.g. "CP949"); empty:
  // detected (docs/encodings.md). Ignored for UTF-16 / BOM files and glTF.
  std::string encoding;
  bool resolve_textures = true;
  // X only: ticks per second for every key, overriding AnimTicksPerSecond and
  // the frame-keyed rule (docs/x-notes.md "Time"); 0 = from the file.
  double ticks_per_second = 0.0;
};

}  // namespace asekit
