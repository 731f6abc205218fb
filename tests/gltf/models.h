// What the glTF tests share: the models they convert (every ASE / X file of the
// corpus, the desk lamp sample and the animation fixtures), a whole-file reader
// for ExportOptions::read_file, and a URI-safe output stem per model.
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/core/file.h"
#include "test_paths.h"

namespace asekit::test {

inline std::vector<std::string> gltf_test_models() {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(fs::path(ASEKIT_CORPUS_DIR), ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    std::string e = it->path().extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (e == ".ase" || e == ".x") out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  out.push_back(source("samples/desk_lamp.ase"));
  out.push_back(fixture("anim/mesh_anim.ase"));      // MESH_ANIMATION → morph targets
  out.push_back(fixture("anim/settings_anim.ase"));  // camera / light settings, a shape
  out.push_back(fixture("anim/stretch_axis.ase"));   // stretch axes: rotation tracks, mirrored, animated axis
  return out;
}

// An export's diagnostics as "severity: message [code]" lines, for failure messages.
inline std::string diagnostics_text(const Diagnostics& d) {
  std::string s;
  for (const Diagnostic& x : d.entries()) s += std::string(to_string(x.severity)) + ": " + x.message + " [" + x.code + "]\n";
  return s;
}

inline bool read_whole(const std::string& path, std::string& bytes) { return read_file(path, bytes); }

// "<folder>_<stem>" with every other character than [A-Za-z0-9] as '_'.
inline std::string model_stem(const std::string& path) {
  namespace fs = std::filesystem;
  std::string s = fs::path(path).parent_path().filename().string() + "_" + fs::path(path).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace asekit::test
