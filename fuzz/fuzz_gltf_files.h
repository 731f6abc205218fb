// fuzz_gltf_files.h — the scratch folder the glTF fuzz targets write an
// input's external files into: the input is the glTF, then any number of
// sections "\0ASEKIT-FILE:name\0bytes" (seeds: fuzz/pack_gltf_seeds.py), each
// written as model/name (names of [A-Za-z0-9._-] only, at most 8). model/ also
// holds a file symlink and a folder symlink that lead out of it, so the
// containment check is exercised; nothing outside the scratch folder is opened.
#pragma once

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace asekit_fuzz {

namespace fs = std::filesystem;
inline constexpr std::string_view kSection("\0ASEKIT-FILE:", 13);

// scratch/model (the model's folder) and scratch/outside, made once per process.
inline const fs::path& model_dir() {
  static const fs::path root = fs::temp_directory_path() / ("asekit_fuzz_gltf_" + std::to_string(::getpid()));
  static const fs::path dir = [] {
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(root, ec);
    });
    fs::create_directories(root / "model");
    fs::create_directories(root / "outside");
    std::ofstream(root / "outside" / "secret.bin") << "outside";
    std::error_code ec;
    fs::create_symlink(root / "outside" / "secret.bin", root / "model" / "link.bin", ec);
    fs::create_directory_symlink(root / "outside", root / "model" / "out", ec);
    return root / "model";
  }();
  return dir;
}

inline bool safe_name(std::string_view n) {
  if (n.empty() || n.size() > 32 || n == "." || n == ".." || n == "link.bin" || n == "out") return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

// Writes the sections after the glTF into the model's folder (replacing the
// previous input's files) and returns the glTF part.
inline std::string_view write_sections(std::string_view input) {
  static std::vector<fs::path> written;
  std::error_code ec;
  for (const fs::path& p : written) fs::remove(p, ec);
  written.clear();
  std::size_t at = input.find(kSection);
  const std::string_view gltf = input.substr(0, at);
  while (at != std::string_view::npos && written.size() < 8) {
    const std::size_t name_at = at + kSection.size();
    const std::size_t name_end = input.find('\0', name_at);
    if (name_end == std::string_view::npos) break;
    const std::size_t next = input.find(kSection, name_end + 1);
    const std::string_view name = input.substr(name_at, name_end - name_at);
    const std::string_view body =
        input.substr(name_end + 1, next == std::string_view::npos ? std::string_view::npos : next - name_end - 1);
    if (safe_name(name)) {
      written.push_back(model_dir() / std::string(name));
      std::ofstream(written.back(), std::ios::binary).write(body.data(), static_cast<std::streamsize>(body.size()));
    }
    at = next;
  }
  return gltf;
}

}  // namespace asekit_fuzz
